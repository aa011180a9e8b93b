cdhm_add_test(runtime_test SOURCES experiment_test.cpp experiment_runner_test.cpp control_cycle_test.cpp control_loop_test.cpp recorder_test.cpp LIBS cdhm::runtime)
add_dependencies(runtime_test cdhm)
