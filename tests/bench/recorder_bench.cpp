// Recording (core/record/recorder.h): what the control thread pays to hand one row to the
// recorder (the push: a copy into a lock-free queue, no allocation, no lock), what the writer
// thread sustains (rows/s and MB/s of telemetry.csv + controller.jsonl for the 12-joint arm), the
// bytes a simulated second costs at the arm file's rate, and the CAN log's cost per frame line.
// The rows are real ones: taken from the simulated arm's control loop moving a few joints.

#include <benchmark/benchmark.h>

#include <QDir>
#include <QFileInfo>
#include <QTemporaryDir>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdlib>
#include <string>
#include <thread>
#include <vector>

#include "core/can/can_log.h"
#include "core/model/kinematics.h"
#include "core/runtime/control_loop.h"
#include "core/runtime/cycle_record.h"
#include "core/record/recorder.h"
#include "core/sim/simulated_arm.h"
#include "tests/support/test_arm.h"

// Counts malloc calls made by the thread that set t_count_malloc (the benchmark's, standing in for
// the control thread), so that the writer thread's own allocations do not count. glibc only, and not
// under AddressSanitizer, which owns malloc.
#if defined(__GLIBC__) && !defined(__SANITIZE_ADDRESS__)
#define CDHM_BENCH_COUNT_MALLOC 1
extern "C" void* __libc_malloc(std::size_t size);
namespace {
__attribute__((tls_model("initial-exec"))) thread_local bool t_count_malloc = false;
std::atomic<long> g_counted_mallocs{0};
}  // namespace
extern "C" void* malloc(std::size_t size) {
  if (t_count_malloc) g_counted_mallocs.fetch_add(1, std::memory_order_relaxed);
  return __libc_malloc(size);
}
#endif

namespace {

using namespace cdhm;
using Clock = std::chrono::steady_clock;

void countMallocs(bool on) {
#ifdef CDHM_BENCH_COUNT_MALLOC
  t_count_malloc = on;
#else
  (void)on;
#endif
}
long countedMallocs() {
#ifdef CDHM_BENCH_COUNT_MALLOC
  return g_counted_mallocs.load();
#else
  return -1;
#endif
}

// Whether the counter sees an allocation of this thread (or "0 allocations" would mean nothing);
// skips the benchmark with the reason when not. Without the counter (ASan), allocations read -1.
bool mallocCounterWorks(benchmark::State& state) {
#ifdef CDHM_BENCH_COUNT_MALLOC
  const long before = countedMallocs();
  countMallocs(true);
  std::string probe(100, 'x');
  benchmark::DoNotOptimize(probe.data());
  countMallocs(false);
  if (countedMallocs() == before) {
    state.SkipWithError("the malloc counter does not see this thread's allocations");
    return false;
  }
#else
  (void)state;
#endif
  return true;
}

// 200 cycles of the simulated arm's control loop (lockstep) moving joints 1, 5 and 12, each row
// filled as ControlLoop fills it for the recorder.
const std::vector<runtime::CycleRecord>& realRows() {
  static const std::vector<runtime::CycleRecord> rows = [] {
    const model::ArmModel& arm = test::defaultArm();
    sim::SimulatedArm hw(arm);
    runtime::ControlCycle cycle(arm, hw);
    runtime::ControlLoop loop(arm, cycle, arm.controller.rate_hz);
    std::string err;
    cycle.connect(err);
    using K = runtime::Command::Kind;
    loop.post(runtime::Command::of(K::kLatch));
    loop.post(runtime::Command::of(K::kStart));
    auto targets = runtime::Command::of(K::kSetTargets);
    targets.targets_rad[0] = 0.05;
    targets.targets_rad[9] = -0.04;
    targets.targets_rad[23] = 0.03;
    loop.post(targets);
    std::vector<runtime::CycleRecord> out(200);
    model::ArmPose pose;
    pose.resize(arm.joints());
    for (std::size_t n = 0; n < out.size(); ++n) {
      loop.runLockstep(1);
      loop.updateSnapshot();
      model::forwardKinematics(arm, cycle.reading().angles_rad, cycle.reading().feed_m, pose);
      runtime::captureCycle(out[n], loop.snapshot().t_s, cycle, pose, n);
    }
    return out;
  }();
  return rows;
}

std::uint64_t recordingBytes(const QString& dir) {
  std::uint64_t bytes = 0;
  for (const QFileInfo& f : QDir(dir).entryInfoList(QDir::Files)) bytes += f.size();
  return bytes;
}

// The control thread's side: one push of a row into a running recorder whose queue has room (the
// normal case; a full queue drops the row, counted). Batches of 256 pushes are timed; between
// batches, untimed, the writer drains the queue.
void BM_RecorderPush(benchmark::State& state) {
  const auto& rows = realRows();
  if (!mallocCounterWorks(state)) return;
  QTemporaryDir dir;
  record::Recorder rec(test::defaultArm());
  std::string error;
  if (!rec.start(dir.path().toStdString(), {}, error)) {
    state.SkipWithError(error.c_str());
    return;
  }
  constexpr int kBatch = 256;
  std::uint64_t pushed = 0, refused = 0;
  double total_s = 0, max_s = 0;
  const long mallocs0 = countedMallocs();
  for (auto _ : state) {
    while (rec.rowsWritten() < pushed - refused && rec.recording())
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    const auto t0 = Clock::now();
    auto before = t0;
    countMallocs(true);
    for (int k = 0; k < kBatch; ++k) {
      if (!rec.push(rows[(pushed + k) % rows.size()])) ++refused;
      const auto after = Clock::now();
      max_s = std::max(max_s, std::chrono::duration<double>(after - before).count());
      before = after;
    }
    countMallocs(false);
    const double batch_s = std::chrono::duration<double>(before - t0).count();
    pushed += kBatch;
    total_s += batch_s;
    state.SetIterationTime(batch_s);
  }
  const long mallocs = countedMallocs() - mallocs0;
  rec.stop();
  state.counters["push_ns"] = total_s / static_cast<double>(pushed) * 1e9;
  state.counters["push_max_us"] = max_s * 1e6;
  state.counters["allocations"] = static_cast<double>(mallocs);
  state.counters["dropped"] = static_cast<double>(refused);
  state.counters["pushes"] = static_cast<double>(pushed);
  state.counters["row_bytes_in_queue"] = static_cast<double>(sizeof(runtime::CycleRecord));
}
BENCHMARK(BM_RecorderPush)->UseManualTime()->Iterations(40)->Unit(benchmark::kMicrosecond);

// The control thread's one record of a cycle (cycle_record.h): captureCycle from the simulated
// arm's cycle, then the snapshot taking it (ArmSnapshot::takeTelemetry), as ControlLoop::publish
// does every cycle. The cycles are stepped outside the count; the record's two steps inside it.
void BM_CaptureCycle(benchmark::State& state) {
  if (!mallocCounterWorks(state)) return;
  const model::ArmModel& arm = test::defaultArm();
  sim::SimulatedArm hw(arm);
  runtime::ControlCycle cycle(arm, hw);
  std::string err;
  if (!cycle.connect(err)) {
    state.SkipWithError(err.c_str());
    return;
  }
  cycle.latchWithoutPretension();
  const double dt = 1.0 / arm.controller.rate_hz;
  cycle.step(0, dt);
  cycle.start();
  Eigen::VectorXd desired = Eigen::VectorXd::Zero(arm.angles());
  desired[0] = 0.05;
  cycle.setDesired(desired);
  model::ArmPose pose;
  pose.resize(arm.joints());
  const auto record = std::make_unique<runtime::CycleRecord>();
  runtime::ArmSnapshot snapshot(arm);
  long mallocs = 0, k = 1;
  double total_s = 0;
  for (auto _ : state) {
    cycle.step(static_cast<double>(k) * dt, dt);
    model::forwardKinematics(arm, cycle.reading().angles_rad, cycle.reading().feed_m, pose);
    const long before = countedMallocs();
    const auto t0 = Clock::now();
    countMallocs(true);
    runtime::captureCycle(*record, static_cast<double>(k) * dt, cycle, pose, static_cast<std::uint64_t>(k));
    snapshot.takeTelemetry(*record);
    countMallocs(false);
    const double s = std::chrono::duration<double>(Clock::now() - t0).count();
    mallocs += countedMallocs() - before;
    total_s += s;
    state.SetIterationTime(s);
    benchmark::DoNotOptimize(snapshot.angles_rad.data());
    ++k;
  }
  state.counters["capture_ns"] = total_s / static_cast<double>(k - 1) * 1e9;
  state.counters["allocations"] = countedMallocs() < 0 ? -1.0 : static_cast<double>(mallocs);
  state.counters["cycles"] = static_cast<double>(k - 1);
}
BENCHMARK(BM_CaptureCycle)->UseManualTime()->Iterations(500)->Unit(benchmark::kMicrosecond);

// The writer thread: 5000 rows (50 s at the arm file's 100 Hz) pushed as fast as the queue takes
// them, from the first push until stop() has written, flushed and closed every file. Argument:
// what is written: 0 the CSV (telemetry.csv, controller.jsonl), 1 the MCAP file, 2 both (the
// default of every recording). rows_per_s is what the writer sustains: ≥ 1000 keeps up with 1 kHz.
void BM_RecorderWriter(benchmark::State& state) {
  const auto& rows = realRows();
  const model::ArmModel& arm = test::defaultArm();
  constexpr std::uint64_t kRows = 5000;
  const record::RecordingFormats formats{state.range(0) != 1, state.range(0) != 0};
  for (auto _ : state) {
    QTemporaryDir dir;
    record::Recorder rec(arm);
    std::string error;
    if (!rec.start(dir.path().toStdString(), {}, error, nullptr, formats)) {
      state.SkipWithError(error.c_str());
      return;
    }
    const std::uint64_t bytes0 = recordingBytes(dir.path());  // header.json, the CSV's header line
    runtime::CycleRecord s;
    const double dt = 1.0 / arm.controller.rate_hz;
    const auto t0 = Clock::now();
    for (std::uint64_t k = 0; k < kRows; ++k) {
      // Keep the queue (2048) from filling: a full queue would drop rows, not slow the writer.
      while (k - rec.rowsWritten() >= 2000) std::this_thread::sleep_for(std::chrono::microseconds(200));
      s = rows[k % rows.size()];
      s.t_s = static_cast<double>(k) * dt;
      s.cycle = k;
      rec.push(s);
    }
    rec.stop();
    const double elapsed = std::chrono::duration<double>(Clock::now() - t0).count();
    state.SetIterationTime(elapsed);
    const std::uint64_t bytes = recordingBytes(dir.path());
    const double csv_bytes = static_cast<double>(QFileInfo(dir.path() + "/telemetry.csv").size());
    const double mcap_bytes = static_cast<double>(QFileInfo(dir.path() + "/recording.mcap").size());
    state.counters["rows_per_s"] = static_cast<double>(rec.rowsWritten()) / elapsed;
    state.counters["MB_per_s"] = static_cast<double>(bytes - bytes0) / elapsed / 1e6;
    state.counters["bytes_per_row"] = csv_bytes / static_cast<double>(kRows);
    state.counters["mcap_bytes_per_row"] = mcap_bytes / static_cast<double>(kRows);
    state.counters["rate_hz"] = arm.controller.rate_hz;
    state.counters["kB_per_sim_s"] =
        static_cast<double>(bytes - bytes0) / (static_cast<double>(kRows) * dt) / 1e3;
    state.counters["rows"] = static_cast<double>(rec.rowsWritten());
    state.counters["dropped"] = static_cast<double>(rec.dropped());
    state.counters["failed"] = rec.error().empty() ? 0 : 1;
  }
}
BENCHMARK(BM_RecorderWriter)->Arg(0)->Arg(1)->Arg(2)->Iterations(1)->UseManualTime()->Unit(benchmark::kMillisecond);

// can.log (written by the CAN I/O thread): one candump line per frame sent or received.
void BM_CanLogLine(benchmark::State& state) {
  QTemporaryDir dir;
  can::CandumpLog log;
  std::string error;
  const std::string path = (dir.path() + "/can.log").toStdString();
  if (!log.open(path, error)) {
    state.SkipWithError(error.c_str());
    return;
  }
  can::Frame f = can::makeFrame(0x185, {0x27, 0x00, 0xA0, 0x86, 0x01, 0x00, 0x12, 0x34});
  std::int64_t stamp = 1765500000000000;
  for (auto _ : state) {
    f.data[7] = static_cast<std::uint8_t>(stamp);
    log.write("can0", f, stamp++);
  }
  log.close();
  const double lines = static_cast<double>(state.iterations());
  state.counters["bytes_per_line"] = static_cast<double>(QFileInfo(QString::fromStdString(path)).size()) / lines;
  state.counters["lines_per_s"] = benchmark::Counter(lines, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_CanLogLine)->Iterations(500000);

}  // namespace
