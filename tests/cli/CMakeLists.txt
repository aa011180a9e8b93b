# The cdhm command line, run as a process: output contract and exit statuses.
cdhm_add_test(cli_test SOURCES cli_test.cpp calibrate_test.cpp replay_test.cpp LIBS Qt6::Core)
add_dependencies(cli_test cdhm cdhm-plot)
