# The cdhm command line, run as a process: output contract and exit statuses.
cdhm_add_test(cli_test SOURCES cli_test.cpp calibrate_test.cpp replay_test.cpp version_test.cpp doctor_test.cpp can_map_test.cpp sweep_test.cpp LIBS Qt6::Core cdhm::io)
add_dependencies(cli_test cdhm cdhm-plot cdhm-console cdhm-armsim)
target_compile_definitions(cli_test PRIVATE CDHM_SOURCE_DIR="${PROJECT_SOURCE_DIR}" CDHM_PROJECT_VERSION="${PROJECT_VERSION}")

# Bad input everywhere: every file the programs read and every argument, as a process; exit status
# 2, the message, and nothing changed on disk (tests/support/run_program.h).
cdhm_add_test(bad_input_test SOURCES bad_input_test.cpp LIBS Qt6::Core)
add_dependencies(bad_input_test cdhm cdhm-plot cdhm-console cdhm-armsim)

# The MCAP recordings read by an independent reader from the npm registry (@mcap/core under Node,
# tests/node; scripts/setup.sh installs it).
cdhm_add_test(mcap_node_test SOURCES mcap_node_test.cpp LIBS cdhm::record cdhm::io)
target_compile_definitions(mcap_node_test PRIVATE CDHM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(mcap_node_test cdhm cdhm-plot)

# The live monitor (core/monitor) against an independent client from the npm registry
# (@foxglove/ws-protocol over ws under Node, tests/node), the console as a process. The load test
# measures the loop with twenty clients: it runs alone, with the real-time tests.
add_executable(monitor_node_test monitor_node_test.cpp)
target_link_libraries(monitor_node_test PRIVATE Qt6::Core GTest::gtest GTest::gtest_main)
target_include_directories(monitor_node_test PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(monitor_node_test PRIVATE CDHM_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}"
                                                     CDHM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(monitor_node_test cdhm-console)
cdhm_reuse_test_pch(monitor_node_test)
gtest_discover_tests(monitor_node_test DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 300 TEST_FILTER "-*LeaveTheLoop*")
add_test(NAME MonitorNode.TwentyClientsOneNeverReadingLeaveTheLoopAndMemoryAlone
         COMMAND monitor_node_test --gtest_filter=MonitorNode.TwentyClientsOneNeverReadingLeaveTheLoopAndMemoryAlone)
set_tests_properties(MonitorNode.TwentyClientsOneNeverReadingLeaveTheLoopAndMemoryAlone
                     PROPERTIES RUN_SERIAL TRUE TIMEOUT 180 LABELS realtime)
