// The figures of docs/performance.md, their goals and how each result reads (figures.h).
// A benchmark added to cdhm-bench gets its row here; one without a row is still printed, with its
// counters and "no goal in tests/bench/figures.cpp".

#include "tests/bench/figures.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace cdhm::bench {
namespace {

// "%.3g"-like, without exponents for the magnitudes in the table.
std::string num(double v, int digits = 3) {
  if (std::isnan(v)) return "?";
  char buf[64];
  const double a = std::abs(v);
  int decimals = 0;
  if (a > 0 && a < 1e15) decimals = std::max(0, digits - 1 - static_cast<int>(std::floor(std::log10(a))));
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}
std::string integer(double v) {
  if (std::isnan(v)) return "?";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.0f", v);
  return buf;
}

int check(bool ok) { return ok ? 1 : 0; }
std::string timePerIteration(const Run& r) { return duration(seconds(r)); }

Figure timeFigure(std::string name, std::string what, std::string goal, double limit_s) {
  return {std::move(name), std::move(what), std::move(goal), timePerIteration,
          [limit_s](const Run& r) { return limit_s > 0 ? check(seconds(r) <= limit_s) : -1; }};
}

std::string jitter(const Run& r) {
  return "p50 " + num(counter(r, "jitter_p50_us")) + " / p99 " + num(counter(r, "jitter_p99_us")) +
         " / max " + num(counter(r, "jitter_max_us")) + " µs, " + integer(counter(r, "overruns")) +
         " overruns (longest cycle " + num(counter(r, "cycle_max_us")) + " µs, " +
         num(counter(r, "achieved_hz"), 4) + " Hz achieved)";
}

std::string consoleCpu(const Run& r) {
  // The process, then its heaviest threads ("thread NAME" counters), then the X server's share.
  std::string threads;
  std::vector<std::pair<double, std::string>> by;
  for (const auto& [name, c] : r.counters)
    if (name.rfind("thread ", 0) == 0) by.emplace_back(double(c), name.substr(7));
  std::sort(by.rbegin(), by.rend());
  for (std::size_t k = 0; k < by.size() && k < 4; ++k) threads += (k ? ", " : "") + by[k].second + " " + num(by[k].first) + " %";
  return num(counter(r, "console_pct_of_one_core")) + " % (" + threads + "); Xvfb " + num(counter(r, "xvfb_pct")) + " %";
}

std::string chart(const Run& r) {
  return num(counter(r, "refresh_ms")) + " ms (replace " + num(counter(r, "replace_ms")) +
         " + paint " + num(counter(r, "paint_ms")) + "; CPU " + num(counter(r, "refresh_cpu_ms")) +
         " ms), " + integer(counter(r, "series")) +
         " series, " + integer(counter(r, "points")) + " points from " +
         integer(counter(r, "samples")) + " samples; " + integer(counter(r, "timed")) +
         " painted refreshes timed (" + integer(counter(r, "skipped")) + " that painted nothing, not timed)";
}
// An observer update: its time against issue 30's 50 µs, with the share of cycles that compared
// the hypotheses.
Figure observerFigure(std::string name, std::string what) {
  return {std::move(name), std::move(what), "≤ 50 µs (issue 30)",
          [](const Run& r) {
            return duration(seconds(r)) + " (" + integer(100 * counter(r, "deciding_share")) + " % of cycles deciding)";
          },
          [](const Run& r) { return check(seconds(r) <= 50e-6); }};
}

int chartMet(const Run& r) { return check(counter(r, "refresh_ms") <= 10 && counter(r, "timed") > 0); }

}  // namespace

const std::vector<Figure>& figures() {
  static const std::vector<Figure> table = {
      timeFigure("BM_CablePathsAndTip", "36 cable path lengths + tip (Eq. 1–8), one configuration",
                 "≪ 1 % of a 1 kHz period (< 10 µs)", 10e-6),
      timeFigure("BM_CablePathJacobian", "path lengths + analytic 36 × 24 Jacobian", "—", 0),
      {"BM_SimulatedSecond",
       "one simulated second of the full arm, 1 kHz physics, 100 control cycles (CPU time)",
       "≥ 60× real time (≤ 16 ms: issue 34; it was ≥ 20×)",
       [](const Run& r) {
         return duration(seconds(r)) + ": " + num(counter(r, "real_time_factor")) + "× real time";
       },
       [](const Run& r) { return check(counter(r, "real_time_factor") >= 60); }},
      timeFigure("controllerUpdate/puller_follower",
                 "one controller update, 12 joints / 36 cables, `puller-follower`", "≤ 10 µs", 10e-6),
      timeFigure("controllerUpdate/puller_follower_ff",
                 "the same, `puller-follower-ff` (reference, path Jacobian at the reference, "
                 "torque-balance feedforward), holding at its target",
                 "≤ 5 µs", 5e-6),
      timeFigure("controllerUpdateMoving/puller_follower_ff",
                 "the same, the target moving every cycle (every joint on a 2 s sine of ±10°)",
                 "≤ 5 µs", 5e-6),
      timeFigure("BM_TipFollowingPlanner", "tip-following plan, 12 joints, paper-like curve", "≤ 50 µs",
                 50e-6),
      timeFigure("BM_TipFollowingPlannerWholeArmOnHelix", "the same with all 12 joints on a helix",
                 "≤ 50 µs", 50e-6),
      timeFigure("BM_CartesianJogStep",
                 "Cartesian jog, one step for 12 joints and the feed: tip Jacobian, weighted DLS, limits, FK",
                 "≤ 50 µs", 50e-6),
      timeFigure("BM_LiveSteeringCycle",
                 "live steering, one cycle for 12 joints: command, probe, leader grown, plan, cable limits",
                 "≤ 50 µs", 50e-6),
      timeFigure("BM_ClearanceCycle/pipe_elbow",
                 "clearance, one cycle: 13 capsules against pipe-elbow (2 tubes, a bend, a box), tip in the elbow",
                 "≤ 100 µs", 100e-6),
      timeFigure("BM_ClearanceCycle/cluttered_cell",
                 "the same against cluttered-cell (7 primitives)", "≤ 100 µs", 100e-6),
      timeFigure("BM_ClearanceCycle/engine_annulus",
                 "the same against engine-annulus (36 solids), the arm in the port", "≤ 100 µs", 100e-6),
      {"BM_TipCameraRender",
       "the simulated tip camera: one 640×480 frame of pipe-elbow from the tip (Mesa llvmpipe on Xvfb, "
       "read back), poses along the centreline; the dock renders at most 10 a second, only while the tip moves",
       "≤ 20 ms (10 frames a second ≤ 20 % of one core)",
       timePerIteration, [](const Run& r) { return check(seconds(r) <= 20e-3); }},
      {"BM_LoopJitter/1000",
       "control loop at 1 kHz, simulated arm in real time, 2 s: jitter |start − deadline|, overruns",
       "p99 < 1 ms (the period), no overruns", jitter,
       [](const Run& r) { return check(counter(r, "jitter_p99_us") < 1000 && counter(r, "overruns") == 0); }},
      {"BM_LoopJitter/100", "the same at 100 Hz", "p99 < 1 ms", jitter,
       [](const Run& r) { return check(counter(r, "jitter_p99_us") < 1000); }},
      {"BM_GuiThreadCpuPerSecond",
       "the console's GUI thread: CPU per second of wall time, every panel refreshing (30 Hz "
       "snapshots, 25 Hz charts), a sine running, offscreen raster, 1600×1000",
       "— (the loop's p99 must stay < 1 ms meanwhile)",
       [](const Run& r) {
         return num(counter(r, "gui_cpu_ms_per_s")) + " ms/s (" +
                num(counter(r, "gui_cpu_ms_per_s") / 10) + " % of one core); loop p99 " +
                num(counter(r, "loop_jitter_p99_us")) + " µs meanwhile";
       },
       [](const Run& r) { return check(counter(r, "loop_jitter_p99_us") < 1000); }},
      {"BM_ConsoleProcessCpu/0",
       "the whole cdhm-console process (simulated arm, control thread, GUI, software GL) on Xvfb "
       "1920×1080, window filling the screen, holding still: CPU in % of one core over 10 s",
       "≤ 25 % of one core", consoleCpu,
       [](const Run& r) { return check(counter(r, "console_pct_of_one_core") <= 25.0); }},
      {"BM_ConsoleProcessCpu/1", "the same while the α1 sine preset runs", "≤ 60 % of one core", consoleCpu,
       [](const Run& r) { return check(counter(r, "console_pct_of_one_core") <= 60.0); }},
      {"BM_CanFeedbackToSetpoint",
       "CAN latency: last feedback frame of a cycle (taken by the CAN I/O thread) → last setpoint "
       "frame of that cycle handed to the device; 100 Hz, 37 drives + 6 boards on two virtualcan "
       "channels, `cdhm-armsim` in its own process, 5 s",
       "p99 ≤ 1 ms, no fault",
       [](const Run& r) {
         return "p50 " + num(counter(r, "latency_p50_us")) + " µs, p99 " +
                num(counter(r, "latency_p99_us")) + " µs, max " + num(counter(r, "latency_max_us")) +
                " µs over " + integer(counter(r, "cycles")) + " cycles; " +
                integer(counter(r, "missed")) + " missed, " +
                (counter(r, "faulted") == 0 ? "no fault" : "faulted");
       },
       [](const Run& r) { return check(counter(r, "latency_p99_us") <= 1000 && counter(r, "faulted") == 0); }},
      {"BM_ChartRefresh/angles_30s",
       "live chart refresh (the console's one chart), angles of a joint, 30 s window, ring full "
       "(120 s at 30 Hz), a new sample moving every series at each refresh, offscreen raster "
       "800×450: refresh() until painted, painted refreshes only",
       "≤ 10 ms (¼ of the 25 Hz refresh period)", chart, chartMet},
      {"BM_ChartRefresh/angles_120s", "the same, 120 s window", "≤ 10 ms", chart, chartMet},
      {"BM_ChartRefresh/elongations_120s", "the same, a joint's 3 cable elongations, 120 s window",
       "≤ 10 ms", chart, chartMet},
      {"BM_RecorderPush",
       "recording, control thread: hand one row (12 joints / 36 cables) to the recorder's "
       "lock-free queue",
       "≤ 10 µs, no allocation, no drop while the queue has room",
       [](const Run& r) {
         return num(counter(r, "push_ns")) + " ns per push (max " + num(counter(r, "push_max_us")) +
                " µs), " + integer(counter(r, "allocations")) + " allocations, " +
                integer(counter(r, "dropped")) + " dropped in " + integer(counter(r, "pushes")) +
                " pushes; " + num(counter(r, "row_bytes_in_queue") / 1000) + " kB per queued row";
       },
       [](const Run& r) {
         return check(counter(r, "push_ns") <= 10000 && counter(r, "allocations") == 0 &&
                      counter(r, "dropped") == 0);
       }},
      {"BM_CaptureCycle",
       "control thread, every cycle: the cycle's one record (captureCycle) and the snapshot taking "
       "it (ArmSnapshot::takeTelemetry), 12 joints / 36 cables",
       "no allocation, ≤ 10 µs",
       [](const Run& r) {
         return num(counter(r, "capture_ns")) + " ns per cycle, " + integer(counter(r, "allocations")) +
                " allocations in " + integer(counter(r, "cycles")) + " cycles";
       },
       [](const Run& r) { return check(counter(r, "allocations") == 0 && counter(r, "capture_ns") <= 10000); }},
      {"BM_RecorderWriter/0",
       "recording, writer thread: telemetry.csv + controller.jsonl of real rows (12 joints), 5000 "
       "rows pushed as fast as the queue takes them, until stop() has closed the files",
       "≥ 1000 rows/s (keeps up with a 1 kHz loop), no drop",
       [](const Run& r) {
         const double kb = counter(r, "kB_per_sim_s");
         return integer(counter(r, "rows_per_s")) + " rows/s, " + num(counter(r, "MB_per_s")) +
                " MB/s; " + integer(counter(r, "bytes_per_row")) + " bytes per row; " + num(kb) +
                " kB per simulated second at " + integer(counter(r, "rate_hz")) + " Hz (" +
                num(kb * 3.6) + " MB/h); " + integer(counter(r, "dropped")) + " dropped";
       },
       [](const Run& r) {
         return check(counter(r, "rows_per_s") >= 1000 && counter(r, "dropped") == 0 &&
                      counter(r, "failed") == 0);
       }},
      {"BM_RecorderWriter/1",
       "the same, recording.mcap alone (JSON topics, zstd chunks: docs/mcap.md)",
       "≥ 1000 rows/s (keeps up with a 1 kHz loop), no drop",
       [](const Run& r) {
         const double kb = counter(r, "kB_per_sim_s");
         return integer(counter(r, "rows_per_s")) + " rows/s; " + integer(counter(r, "mcap_bytes_per_row")) +
                " bytes per cycle; " + num(kb) + " kB per simulated second at " + integer(counter(r, "rate_hz")) +
                " Hz (" + num(kb * 3.6) + " MB/h); " + integer(counter(r, "dropped")) + " dropped";
       },
       [](const Run& r) {
         return check(counter(r, "rows_per_s") >= 1000 && counter(r, "dropped") == 0 && counter(r, "failed") == 0);
       }},
      {"BM_RecorderWriter/2",
       "the same, both (every recording's default): the MCAP file's size against the CSV's",
       "≥ 1000 rows/s; recording.mcap ≤ 1/5 of telemetry.csv (issue 17's goal)",
       [](const Run& r) {
         return integer(counter(r, "rows_per_s")) + " rows/s; MCAP " + integer(counter(r, "mcap_bytes_per_row")) +
                " / CSV " + integer(counter(r, "bytes_per_row")) + " bytes per cycle = " +
                num(counter(r, "mcap_bytes_per_row") / counter(r, "bytes_per_row")) + " of the CSV";
       },
       [](const Run& r) {
         return check(counter(r, "rows_per_s") >= 1000 && counter(r, "dropped") == 0 && counter(r, "failed") == 0 &&
                      counter(r, "mcap_bytes_per_row") * 5 <= counter(r, "bytes_per_row"));
       }},
      {"BM_CanLogLine", "recording, CAN I/O thread: one candump line of can.log per frame",
       "≥ 10 000 lines/s (a 1 Mbit/s bus carries ≤ ≈ 9 000 frames/s)",
       [](const Run& r) {
         return duration(seconds(r)) + " per line (" + integer(counter(r, "lines_per_s")) +
                " lines/s), " + integer(counter(r, "bytes_per_line")) + " bytes per line";
       },
       [](const Run& r) { return check(counter(r, "lines_per_s") >= 10000); }},
      // The sensor-model consistency monitor (tests/bench/consistency_bench.cpp,
      // docs/sensor-consistency.md).
      timeFigure("BM_SensorConsistency",
                 "sensor-model consistency monitor: one evaluation (gravity stretch, Gauss-Newton "
                 "for the 24 implied angles, moving mean, drift / stuck judgement)",
                 "≤ 30 µs (issue 34; 1 % of the 10 ms at which it runs is 100 µs)", 30e-6),
      // The state observer (tests/bench/observer_bench.cpp, docs/observer.md).
      observerFigure("BM_ObserverUpdate",
                     "state observer: one update on the simulated arm's recorded 5° step (fusion, kinematics, "
                     "tensions, momentum residual; the hypotheses where it is beyond its noise)"),
      observerFigure("BM_ObserverUpdateDeciding",
                     "the same where every cycle's residual is beyond its noise (every hypothesis compared)"),
      {"BM_SensorConsistencyEstimate",
       "the same, Gauss-Newton alone, from the straight arm to angles up to ±11°", "—",
       [](const Run& r) {
         return duration(seconds(r)) + " (" + integer(counter(r, "iterations")) + " iterations)";
       },
       [](const Run&) { return -1; }},
  };
  return table;
}

std::string figureKey(const Run& run) {
  std::string key = run.run_name.function_name;
  if (!run.run_name.args.empty()) key += "/" + run.run_name.args;
  return key;
}

double counter(const Run& run, const std::string& name) {
  const auto it = run.counters.find(name);
  return it == run.counters.end() ? std::nan("") : it->second.value;
}

double seconds(const Run& run) {
  const bool real = !run.run_name.time_type.empty();  // "real_time" or "manual_time"
  const double t = real ? run.GetAdjustedRealTime() : run.GetAdjustedCPUTime();
  return t / benchmark::GetTimeUnitMultiplier(run.time_unit);
}

std::string duration(double s) {
  if (std::isnan(s)) return "?";
  if (s < 1e-6) return num(s * 1e9) + " ns";
  if (s < 1e-3) return num(s * 1e6) + " µs";
  if (s < 1) return num(s * 1e3) + " ms";
  return num(s) + " s";
}

std::string allCounters(const Run& run) {
  std::string out = duration(seconds(run));
  for (const auto& [name, c] : run.counters) out += ", " + name + " " + num(c.value);
  return out;
}

}  // namespace cdhm::bench
