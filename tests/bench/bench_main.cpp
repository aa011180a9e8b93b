// cdhm-bench: every figure of docs/performance.md (scripts/bench.sh runs it and prints the table).
// Google Benchmark's console output, then one Markdown table: every figure that ran, with its goal
// (tests/bench/figures.cpp), the measured value, whether it meets the goal, and the machine.
// --cdhm_table_out=FILE also writes the table to FILE. With --benchmark_format=json or csv the
// output is Google Benchmark's alone (no table).

#include <benchmark/benchmark.h>
#include <sys/utsname.h>
#include <unistd.h>

#include <QApplication>
#include <QDateTime>
#include <algorithm>
#include <cstring>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "tests/bench/bench_app.h"
#include "tests/bench/figures.h"

#ifndef CDHM_BUILD_TYPE
#define CDHM_BUILD_TYPE "unknown"
#endif
#ifndef CDHM_BUILD_FLAGS
#define CDHM_BUILD_FLAGS ""
#endif

namespace cdhm::bench {

namespace {
QApplication* g_app = nullptr;
QtMessageHandler g_default_handler = nullptr;
// The offscreen platform says this at every top-level show; it says nothing about the figures.
void quietHandler(QtMsgType type, const QMessageLogContext& context, const QString& message) {
  if (message.contains(QLatin1String("does not support propagateSizeHints"))) return;
  if (g_default_handler) g_default_handler(type, context, message);
}
}  // namespace

QApplication& app() {
  if (qEnvironmentVariableIsEmpty("QT_QPA_PLATFORM")) qputenv("QT_QPA_PLATFORM", "offscreen");
  static const bool quiet = [] {
    g_default_handler = qInstallMessageHandler(quietHandler);
    return true;
  }();
  (void)quiet;
  static int argc = 1;
  static char name[] = "cdhm-bench";
  static char* argv[] = {name, nullptr};
  // On the heap and deleted by main(): a static QApplication would be destroyed among the exit
  // handlers, after Qt's own statics, and crash there.
  if (!g_app) g_app = new QApplication(argc, argv);
  return *g_app;
}

namespace {

std::string firstLineWith(const char* path, const std::string& prefix) {
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line))
    if (line.rfind(prefix, 0) == 0) return line;
  return {};
}

std::string cpuModel() {
  std::string line = firstLineWith("/proc/cpuinfo", "model name");
  const auto colon = line.find(':');
  return colon == std::string::npos ? "unknown CPU" : line.substr(line.find_first_not_of(" \t", colon + 1));
}

std::string loadAverage() {
  std::ifstream in("/proc/loadavg");
  std::string one, five, fifteen;
  in >> one >> five >> fifteen;
  return one.empty() ? "?" : one + " " + five + " " + fifteen;
}

std::string compiler() {
#if defined(__clang__)
  return std::string("clang ") + __clang_version__;
#elif defined(__GNUC__)
  return std::string("g++ ") + __VERSION__;
#else
  return "unknown compiler";
#endif
}

std::string memory() {
  std::istringstream in(firstLineWith("/proc/meminfo", "MemTotal:"));
  std::string key;
  double kb = 0;
  in >> key >> kb;
  if (kb <= 0) return "? GiB";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.0f GiB", kb / (1024.0 * 1024.0));
  return buf;
}

std::string escapeCell(std::string s) {
  for (std::size_t k = 0; (k = s.find('|', k)) != std::string::npos; k += 2) s.replace(k, 1, "\\|");
  return s;
}

// Google Benchmark's console output as usual; the table of figures at the end.
class TableReporter : public benchmark::ConsoleReporter {
 public:
  TableReporter(OutputOptions options, std::string table_path)
      : ConsoleReporter(options), m_table_path(std::move(table_path)) {}

  bool ReportContext(const Context& context) override {
    m_load_start = loadAverage();
    m_started = QDateTime::currentDateTimeUtc().toString("yyyy-MM-dd HH:mm 'UTC'").toStdString();
    m_cpus = context.cpu_info.num_cpus;
    m_mhz = context.cpu_info.cycles_per_second / 1e6;
    return ConsoleReporter::ReportContext(context);
  }

  void ReportRuns(const std::vector<Run>& runs) override {
    ConsoleReporter::ReportRuns(runs);
    for (const Run& r : runs) {
      const std::string key = figureKey(r);
      if (r.run_type == Run::RT_Iteration) {
        m_order.try_emplace(key, m_order.size());
        ++m_repetitions[key];
        if (!m_median.count(key)) m_last[key] = r;
      } else if (r.aggregate_name == "median") {
        m_order.try_emplace(key, m_order.size());
        m_median.insert_or_assign(key, r);
      }
    }
  }

  void Finalize() override {
    ConsoleReporter::Finalize();
    const std::string table = render();
    GetOutputStream() << "\n" << table << std::flush;
    if (!m_table_path.empty()) {
      std::ofstream out(m_table_path);
      out << table;
      if (!out) GetErrorStream() << "cdhm-bench: " << m_table_path << ": cannot be written\n";
    }
  }

 private:
  std::string machine() const {
    utsname u{};
    uname(&u);
    std::ostringstream m;
    m << cpuModel() << " (" << std::thread::hardware_concurrency() << " cores seen, " << m_cpus
      << " CPUs, " << static_cast<int>(m_mhz) << " MHz), " << memory() << ", " << u.sysname << ' '
      << u.release << "; " << compiler() << ", " << CDHM_BUILD_TYPE << " build ("
      << CDHM_BUILD_FLAGS << "), Qt " << qVersion() << "; load average (1/5/15 min) "
      << m_load_start << " at the start, " << loadAverage() << " at the end";
    return m.str();
  }

  std::string render() const {
    // The rows in the order of figures(), then what has no figure, in the order it ran.
    std::map<std::string, const Figure*> by_name;
    std::map<std::string, std::size_t> rank;
    for (const Figure& f : figures()) {
      by_name[f.benchmark] = &f;
      rank.try_emplace(f.benchmark, rank.size());
    }
    std::vector<std::pair<std::size_t, std::string>> order;
    for (const auto& [key, index] : m_order)
      order.emplace_back(rank.count(key) ? rank.at(key) : rank.size() + index, key);
    std::sort(order.begin(), order.end());
    std::vector<std::string> keys;
    for (const auto& o : order) keys.push_back(o.second);
    std::ostringstream t;
    t << "## cdhm-bench, " << m_started << "\n\n";
    t << "Machine: " << machine() << ".\n\n";
    t << "| figure | benchmark | goal | measured | goal met |\n";
    t << "| --- | --- | --- | --- | --- |\n";
    for (const std::string& key : keys) {
      const auto median = m_median.find(key);
      const Run& r = median != m_median.end() ? median->second : m_last.at(key);
      const auto f = by_name.find(key);
      std::string what = "?", goal = "— (no goal in tests/bench/figures.cpp)", measured, met = "—";
      if (r.error_occurred) {
        measured = "not measured: " + r.error_message;
      } else if (f != by_name.end()) {
        measured = f->second->measured(r);
        const int ok = f->second->met(r);
        met = ok < 0 ? "—" : ok ? "yes" : "**no**";
      } else {
        measured = allCounters(r);
      }
      if (f != by_name.end()) {
        what = f->second->what;
        goal = f->second->goal;
      }
      const int reps = m_repetitions.count(key) ? m_repetitions.at(key) : 1;
      if (median != m_median.end() && reps > 1) measured += " (median of " + std::to_string(reps) + ")";
      t << "| " << escapeCell(what) << " | `" << key << "` | " << escapeCell(goal) << " | "
        << escapeCell(measured) << " | " << met << " |\n";
    }
    return t.str();
  }

  std::string m_table_path, m_load_start, m_started;
  int m_cpus = 0;
  double m_mhz = 0;
  std::map<std::string, std::size_t> m_order;
  std::map<std::string, int> m_repetitions;
  std::map<std::string, Run> m_last, m_median;
};

}  // namespace
}  // namespace cdhm::bench

int main(int argc, char** argv) {
  // Our own flag, taken out before Google Benchmark sees the arguments.
  std::string table_path;
  bool table = true;
  std::vector<char*> args;
  for (int k = 0; k < argc; ++k) {
    const char* a = argv[k];
    if (std::strncmp(a, "--cdhm_table_out=", 17) == 0) {
      table_path = a + 17;
      continue;
    }
    if (std::strncmp(a, "--benchmark_format=", 19) == 0 && std::strcmp(a + 19, "console") != 0)
      table = false;
    args.push_back(argv[k]);
  }
  int n = static_cast<int>(args.size());
  args.push_back(nullptr);
  benchmark::Initialize(&n, args.data());
  if (benchmark::ReportUnrecognizedArguments(n, args.data())) return 1;
  if (table) {
    using R = benchmark::ConsoleReporter;
    cdhm::bench::TableReporter reporter(isatty(STDOUT_FILENO) ? R::OO_Color : R::OO_None, table_path);
    benchmark::RunSpecifiedBenchmarks(&reporter);
  } else {
    benchmark::RunSpecifiedBenchmarks();
  }
  benchmark::Shutdown();
  delete cdhm::bench::g_app;
  return 0;
}
