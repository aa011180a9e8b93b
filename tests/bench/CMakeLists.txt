find_package(benchmark REQUIRED)
add_executable(cdhm-bench bench_main.cpp kinematics_bench.cpp sim_bench.cpp controller_bench.cpp loop_bench.cpp gui_bench.cpp)
target_link_libraries(cdhm-bench PRIVATE cdhm::model cdhm::io cdhm::sim cdhm::control cdhm::runtime cdhm::record cdhm::experiment cdhm::session cdhm::can_arm cdhm::console_ui Qt6::Test benchmark::benchmark)
target_include_directories(cdhm-bench PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(cdhm-bench PRIVATE CDHM_RESOURCE_DIR="${CDHM_RESOURCE_DIR}")
target_sources(cdhm-bench PRIVATE planning_bench.cpp)
target_link_libraries(cdhm-bench PRIVATE cdhm::planning)
# The console's CAN latency over virtualcan, against cdhm-armsim as a separate process.
find_package(Qt6 6.4 REQUIRED COMPONENTS Network)
target_sources(cdhm-bench PRIVATE can_bench.cpp)
target_link_libraries(cdhm-bench PRIVATE Qt6::Network)
target_compile_definitions(cdhm-bench PRIVATE CDHM_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")
add_dependencies(cdhm-bench cdhm-armsim)
# The table of figures (figures.cpp: the goals) that cdhm-bench prints at the end, with the
# machine; recording throughput and the live chart's refresh.
target_sources(cdhm-bench PRIVATE figures.cpp recorder_bench.cpp chart_bench.cpp)
target_link_libraries(cdhm-bench PRIVATE cdhm::widgets)
string(TOUPPER "${CMAKE_BUILD_TYPE}" _cdhm_bench_config)
string(STRIP "${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${_cdhm_bench_config}}" _cdhm_bench_flags)
target_compile_definitions(cdhm-bench PRIVATE CDHM_BUILD_TYPE="$<CONFIG>"
                                              CDHM_BUILD_FLAGS="${_cdhm_bench_flags}")
# Smoke test of the table code: two fast benchmarks, briefly; the table must come with its goals.
add_test(NAME bench.table_smoke
         COMMAND ${CMAKE_COMMAND} -DBENCH=$<TARGET_FILE:cdhm-bench> -P ${CMAKE_CURRENT_SOURCE_DIR}/table_check.cmake)
set_tests_properties(bench.table_smoke PROPERTIES TIMEOUT 60 LABELS bench)
# The sensor-model consistency monitor: one evaluation (docs/sensor-consistency.md).
target_sources(cdhm-bench PRIVATE consistency_bench.cpp)
# The state observer: one update, typical and deciding (docs/observer.md).
target_sources(cdhm-bench PRIVATE observer_bench.cpp)
# Cost against N (issue 31): arms of 6, 12, 24 and 36 joints; scripts/scaling.sh fits the exponents.
target_sources(cdhm-bench PRIVATE scaling_bench.cpp)
target_link_libraries(cdhm-bench PRIVATE cdhm::observer)
# One clearance cycle against each shipped environment (core/env, FCL).
target_sources(cdhm-bench PRIVATE clearance_bench.cpp)
# One frame of the simulated tip camera (widgets, OpenGL on Xvfb in a child process).
target_sources(cdhm-bench PRIVATE camera_bench.cpp)
target_link_libraries(cdhm-bench PRIVATE cdhm::env)
