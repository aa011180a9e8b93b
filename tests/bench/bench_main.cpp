// cdhm-bench: every figure of docs/performance.md (scripts/bench.sh runs it and prints the table).
#include <benchmark/benchmark.h>

BENCHMARK_MAIN();
