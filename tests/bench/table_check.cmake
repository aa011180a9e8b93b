# ctest bench.table_smoke: runs two fast benchmarks of cdhm-bench briefly and checks that the table
# of figures comes out with its goal column, the goals of tests/bench/figures.cpp and the machine.
# Usage: cmake -DBENCH=<cdhm-bench> -P table_check.cmake
execute_process(
  COMMAND ${BENCH} "--benchmark_filter=^(BM_CablePathsAndTip|controllerUpdate/puller_follower)$"
          --benchmark_min_time=0.01
  OUTPUT_VARIABLE out ERROR_VARIABLE err RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "cdhm-bench failed (${rc}):\n${out}\n${err}")
endif()
foreach(expected
    "| figure | benchmark | goal | measured | goal met |"
    "Machine: "
    " cores seen"
    "| `BM_CablePathsAndTip` | ≪ 1 % of a 1 kHz period (< 10 µs) | "
    "| `controllerUpdate/puller_follower` | ≤ 10 µs | ")
  string(FIND "${out}" "${expected}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "the table lacks \"${expected}\":\n${out}")
  endif()
endforeach()
# Only the two benchmarks: the filter reached them, and each measured row has a time.
string(REGEX MATCHALL "\n\\| [^\n]*\\| `[^`]+` \\|[^\n]*" rows "${out}")
list(LENGTH rows n)
if(NOT n EQUAL 2)
  message(FATAL_ERROR "expected 2 rows in the table, found ${n}:\n${out}")
endif()
if(NOT out MATCHES "`BM_CablePathsAndTip` \\|[^\n]*\\| [0-9.]+ (ns|µs|ms) \\| (yes|\\*\\*no\\*\\*) \\|")
  message(FATAL_ERROR "BM_CablePathsAndTip's row has no measured time or verdict:\n${out}")
endif()
