#pragma once
// The figures of docs/performance.md: for each benchmark of cdhm-bench, what it measures, its
// goal, how its result reads and whether it meets the goal. The one place the goals live: the
// table that cdhm-bench prints (bench_main.cpp) is made from it.

#include <benchmark/benchmark.h>

#include <functional>
#include <string>
#include <vector>

namespace cdhm::bench {

using Run = benchmark::BenchmarkReporter::Run;

struct Figure {
  /// The benchmark's name without Google Benchmark's suffixes (/iterations:, /real_time,
  /// /manual_time, /min_time:): the function name, then the arguments, e.g. "BM_LoopJitter/1000".
  std::string benchmark;
  std::string what;
  std::string goal;  ///< "—" where there is none
  std::function<std::string(const Run&)> measured;
  /// 1 when the result meets the goal, 0 when not, -1 when there is nothing to check.
  std::function<int(const Run&)> met;
};

const std::vector<Figure>& figures();
/// The key figures() uses for a run: function name and arguments.
std::string figureKey(const Run& run);
/// A counter of the run, or NaN.
double counter(const Run& run, const std::string& name);
/// The run's time per iteration in seconds (real time for real- and manual-time benchmarks, CPU
/// time otherwise).
double seconds(const Run& run);
/// "1.9 µs", "23.5 ms", …
std::string duration(double seconds);
/// Every counter of the run, "name value" comma-separated (for benchmarks without a figure).
std::string allCounters(const Run& run);

}  // namespace cdhm::bench
