#include "core/experiment/experiment_runner.h"

#include "core/experiment/observer_run.h"
#include "core/experiment/summary.h"

#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QJsonArray>
#include <QJsonDocument>
#include <chrono>
#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>

#include "core/io/arm_file.h"
#include "core/io/build_version.h"
#include "core/io/json_reader.h"
#include "core/model/kinematics.h"
#include "core/model/units.h"
#include "core/runtime/control_cycle.h"
#include "core/runtime/cycle_record.h"
#include "core/record/mcap_recording.h"
#include "core/record/recording.h"
#include "core/runtime/pacer.h"
#include "core/experiment/shape_stats.h"
#include "core/experiment/clearance_run.h"
#include "core/experiment/steer_run.h"
#include "core/planning/path_execution.h"

namespace cdhm::experiment {
namespace {

// With "move_to_start", how long the arm may take to reach the path's first pose.
constexpr double kMoveToStartTimeoutS = 20.0;

// The shape against the path, per phase of the run (summary.json's "path").
struct PathFigures {
  using Stats = ShapeStats;
  Stats all, in, out, truth_all;
  bool has_truth = false;
  double started_s = -1, at_end_s = -1, done_s = -1;
  struct MarkerPass {
    std::string name;
    double s_m = 0, t_s = -1, tip_error_m = 0;
  };
  std::vector<MarkerPass> markers;
  bool markers_ready = false;
  // The tip (true where known) when feeding starts and when the reverse-out ends.
  Eigen::Vector3d tip_at_start = Eigen::Vector3d::Zero(), tip_at_done = Eigen::Vector3d::Zero();
  bool have_done_tip = false;

  void add(const planning::PathExecution& exec, const Eigen::VectorXd& angles, const Eigen::VectorXd* truth, double feed_m,
           double t_s) {
    if (!markers_ready) {
      for (const planning::Marker& m : exec.path().markers()) markers.push_back({m.name, m.s_m});
      markers_ready = true;
    }
    const planning::PathDeviation d = exec.deviation(angles, feed_m);
    const Eigen::VectorXd& shape = truth ? *truth : angles;
    all.add(d);
    (exec.phase() == planning::PathPhase::kReversing || exec.phase() == planning::PathPhase::kDone ? out : in).add(d);
    if (truth) {
      has_truth = true;
      truth_all.add(exec.deviation(*truth, feed_m));
    }
    if (all.n == 1) tip_at_start = exec.tipOf(shape, feed_m);
    if (exec.phase() == planning::PathPhase::kDone && !have_done_tip) {
      tip_at_done = exec.tipOf(shape, feed_m);
      have_done_tip = true;
    }
    // The first cycle the tip's target reaches a marker, feeding in.
    for (MarkerPass& m : markers)
      if (m.t_s < 0 && exec.phase() != planning::PathPhase::kReversing && exec.tipArcLength() >= m.s_m) {
        m.t_s = t_s;
        m.tip_error_m = d.tip_m;
      }
  }

  QJsonObject toJson(const planning::PathExecution& exec, const PathSpec& spec) const {
    QJsonObject o = all.json();
    o["from"] = "sensors";
    o["length_m"] = exec.path().length();
    if (!spec.preset.empty()) o["preset"] = QString::fromStdString(spec.preset);
    o["feed_begin_mm"] = 1000.0 * exec.feedBegin();
    o["feed_end_mm"] = 1000.0 * exec.feedEnd();
    o["feed_speed_mm_s"] = 1000.0 * spec.feed_speed_m_s;
    o["final_phase"] = planning::pathPhaseName(exec.phase());
    o["progress"] = exec.progress();
    o["completed"] = spec.reverse ? exec.phase() == planning::PathPhase::kDone : at_end_s >= 0;
    o["started_s"] = started_s;
    o["at_end_s"] = at_end_s;
    if (spec.reverse) o["done_s"] = done_s;
    if (have_done_tip) o["return_tip_error_mm"] = 1000.0 * (tip_at_done - tip_at_start).norm();
    o["feeding_in"] = in.json();
    if (spec.reverse) o["reverse_out"] = out.json();
    if (has_truth) {
      QJsonObject t = truth_all.json();
      t["from"] = "the simulator's true angles";
      o["truth"] = t;
    }
    QJsonArray ms;
    for (const MarkerPass& m : markers) {
      QJsonObject j{{"name", QString::fromStdString(m.name)}, {"s_m", m.s_m}};
      if (m.t_s >= 0) {
        j["t_s"] = m.t_s;
        j["tip_error_mm"] = 1000.0 * m.tip_error_m;
      } else {
        j["t_s"] = QJsonValue();
      }
      ms.append(j);
    }
    o["markers"] = ms;
    if (!exec.warnings().empty()) {
      QJsonArray w;
      for (const std::string& s : exec.warnings()) w.append(QString::fromStdString(s));
      o["warnings"] = w;
    }
    return o;
  }
};

std::unique_ptr<QFile> openForWriting(const QString& path) {
  auto f = std::make_unique<QFile>(path);
  if (!f->open(QIODevice::WriteOnly | QIODevice::Truncate | QIODevice::Text))
    throw std::runtime_error(path.toStdString() + ": cannot be written: " + f->errorString().toStdString());
  return f;
}

}  // namespace

QJsonObject percentiles(std::vector<double> samples, double scale) {
  if (samples.empty()) return QJsonObject{{"p50", QJsonValue()}, {"p99", QJsonValue()}, {"max", QJsonValue()}};
  std::sort(samples.begin(), samples.end());
  const auto at = [&](double q) {
    return scale * samples[std::min(samples.size() - 1, static_cast<std::size_t>(q * static_cast<double>(samples.size() - 1)))];
  };
  return QJsonObject{{"p50", at(0.50)}, {"p99", at(0.99)}, {"max", scale * samples.back()}};
}

ExperimentResult runExperiment(const Experiment& e, const model::ArmModel& base_arm,
                               const SimulatedArmFactory& make_arm, const std::string& out_dir,
                               const std::string& mcap_path) {
  model::ArmModel arm = base_arm;
  arm.controller = e.controller;
  arm.sim = e.sim;
  const std::unique_ptr<hw::Arm> hw = make_arm(e.physicsEnvironment())(arm);
  RunSetup setup;
  setup.mcap_path = mcap_path;
  return runExperimentOn(e, arm, *hw, setup, out_dir);
}

namespace {

// The experiment's path, checked whole before anything moves (PathExecution's constructor).
void makePathExecution(const Experiment& e, const model::ArmModel& arm, std::optional<planning::PathExecution>& exec) {
  if (!e.path) return;
  try {
    planning::FeedSettings feed;
    feed.speed_m_s = e.path->feed_speed_m_s;
    feed.accel_m_s2 = e.path->feed_accel_m_s2;
    feed.begin_m = arm.feed.travel_min_m;
    if (e.path->feed_m) feed.end_m = feed.begin_m + *e.path->feed_m;
    exec.emplace(arm, planning::Path(e.path->spec), feed);
  } catch (const planning::PathError& err) {
    throw io::InputError(e.source, "path", err.what());
  }
}

// From Connected to Ready on the pacer's clock: a first cycle, then the pretension, or a latch at
// once on an arm that measures no tension (or when the experiment asks for none). Returns the
// pretension's time (0 when latched); `k` is the next slot.
double bringToReady(runtime::ControlCycle& cycle, runtime::Pacer& pacer, bool pretension, double dt, long& k) {
  pacer.waitFor(k);
  cycle.step(k * dt, dt);
  k = pacer.next(k);
  if (pretension) {
    cycle.beginPretension();
    while (cycle.state() == runtime::State::kPretensioning) {
      pacer.waitFor(k);
      cycle.step(k * dt, dt);
      k = pacer.next(k);
    }
    if (cycle.state() != runtime::State::kReady)
      // An arm that must be connected anew (a simulation that blew up) says so in its own words.
      throw RunFault(std::string(cycle.lastFault().reconnect ? "the arm faulted during the pretension: " : "pretension failed: ") +
                               cycle.lastFault().text.data());
    return k * dt;
  }
  cycle.latchWithoutPretension();
  pacer.waitFor(k);
  cycle.step(k * dt, dt);  // the latch takes this cycle's measurements
  k = pacer.next(k);
  if (cycle.state() != runtime::State::kReady)
    throw RunFault(std::string("the arm is not ready (state ") + runtime::stateName(cycle.state()) +
                             "): " + cycle.lastFault().text.data());
  return 0;
}

// One cycle of the experiment's path at experiment time t: started at its start time (after the
// move to its first pose if asked), reversed after its dwell at the end, and stepped: the desired
// angles and the feed setpoint are the path's from then on.
void stepPath(const Experiment& e, planning::PathExecution& exec, runtime::ControlCycle& cycle, double t, double dt,
              Eigen::VectorXd& desired, PathFigures& figures, double& at_end_since) {
  const PathSpec& ps = *e.path;
  if (exec.phase() == planning::PathPhase::kIdle) {
    if (ps.move_to_start) desired = exec.firstPose();
    if (t >= ps.start_s) {
      std::string why;
      if (exec.start(cycle.reading().angles_rad, why)) {
        figures.started_s = t;
      } else if (!ps.move_to_start || t > ps.start_s + kMoveToStartTimeoutS) {
        throw io::InputError(e.source, "path",
                             "cannot start at t = " + std::to_string(t) + " s: " + why +
                                 (ps.move_to_start ? " (not reached within the move-to-start time)"
                                                   : " (or set \"move_to_start\": true)"));
      }
    }
  }
  if (exec.phase() == planning::PathPhase::kIdle) return;
  if (exec.phase() == planning::PathPhase::kAtEnd) {
    if (at_end_since < 0) {
      at_end_since = t;
      figures.at_end_s = t;
    }
    if (ps.reverse && t - at_end_since >= ps.dwell_s) exec.reverse();
  }
  double feed_sp = 0;
  exec.step(dt, desired, feed_sp);
  cycle.setFeedSetpoint(feed_sp);
  if (exec.phase() == planning::PathPhase::kDone && figures.done_s < 0) figures.done_s = t;
}

// DIR/telemetry.csv with its header (none without a directory); throws naming what failed.
std::unique_ptr<QFile> openTelemetry(const std::string& out_dir, const model::ArmModel& arm, bool clearance,
                                     const ObserverRun& observer) {
  if (out_dir.empty()) return nullptr;
  if (!QDir().mkpath(QString::fromStdString(out_dir)))
    throw std::runtime_error(out_dir + ": cannot create the output directory");
  std::unique_ptr<QFile> csv = openForWriting(QString::fromStdString(out_dir) + "/telemetry.csv");
  csv->write((record::telemetryHeader(arm) + (clearance ? std::string(",") + ClearanceRun::csvHeader() : "") + "," +
              observer.csvHeader() + "\n").c_str());
  return csv;
}

// What summary.json says of a run besides its path (experiments.md).
struct RunFigures {
  double sim_time_s, wall_time_s;
  long cycles, overruns;
  bool real_time;
  double pretension_s;
  int targets_clamped;
};

QJsonObject summaryOf(const Experiment& e, const model::ArmModel& arm, const std::vector<record::TelemetryRow>& rows,
                      const Eigen::VectorXd& theta0, const RunFigures& f) {
  QJsonObject s = summarizeTelemetry(e, arm, rows);
  QJsonArray theta0_deg;
  for (int q = 0; q < arm.angles(); ++q) theta0_deg.append(theta0[q] * kRadToDeg);
  return QJsonObject{
      {"name", QString::fromStdString(e.name)},
      {"program_version", io::buildVersion()},  // the build that ran it (core/io/build_version.h)
      {"controller", QString::fromStdString(io::controllerTypeName(e.controller.type))},
      {"rate_hz", e.controller.rate_hz},
      {"sim_time_s", f.sim_time_s},
      {"wall_time_s", f.wall_time_s},
      {"joints", s["joints"]},
      {"cables", s["cables"]},
      {"loop", QJsonObject{{"cycles", static_cast<double>(f.cycles)},
                           {"overruns", static_cast<double>(f.overruns)},
                           {"pacing", f.real_time ? "real-time" : "lockstep"}}},
      {"pretension", QJsonObject{{"time_s", f.pretension_s}, {"target_N", arm.cable.pretension_N}}},
      {"initial_status", QJsonObject{{"angles_deg", theta0_deg}}},
      {"targets_clamped", f.targets_clamped},
      {"seed", static_cast<double>(e.sim.seed)}};
}

// summary.json's note of a skipped pretension, and in real time the pacer's jitter in ms.
void addPacingNotes(QJsonObject& out, bool pretension_skipped, bool real_time, const std::vector<double>& lateness_s) {
  if (pretension_skipped) {
    QJsonObject p = out["pretension"].toObject();
    p["skipped"] =
        "this arm reports no cable tension (a CAN arm whose file has no motors.current): latched as "
        "found, pretensioned beforehand";
    out["pretension"] = p;
  }
  if (real_time) {
    QJsonObject loop = out["loop"].toObject();
    loop["jitter_ms"] = percentiles(lateness_s, 1000.0);
    out["loop"] = loop;
  }
}

// `cdhm run --mcap FILE`: the run's cycles as an MCAP recording, its summary as the closing
// metadata. Throws naming the file when it cannot be written.
class RunMcap {
 public:
  RunMcap(const std::string& path, const Experiment& e, const model::ArmModel& arm) : m_writer(arm) {
    if (path.empty()) return;
    const QJsonObject header{{"format", "cdhm-recording"},
                             {"version", record::kRecordingFormatVersion},
                             {"arm_file", QString::fromStdString(arm.source)},
                             {"arm", QString::fromStdString(arm.name)},
                             {"rate_hz", arm.controller.rate_hz},
                             {"arm_controller", record::controllerParamsToJson(arm.controller)},
                             {"experiment", QString::fromStdString(e.name)},
                             {"files", QJsonObject{{"mcap", QFileInfo(QString::fromStdString(path)).fileName()}}}};
    std::string error;
    if (!m_writer.open(path, header, error, 0)) throw std::runtime_error("--mcap: " + error);
  }
  /// After each cycle; the controller's state with the first.
  void cycle(const runtime::CycleRecord& r, const runtime::ControlCycle& control) {
    if (!m_writer.isOpen()) return;
    m_writer.cycle(r);
    if (!m_state_written) {
      std::vector<double> state(control.controller().stateSize());
      control.controller().saveState(state);
      m_writer.controllerState(r.cycle, state);
      m_state_written = true;
    }
  }
  /// With summary.json less its wall time (a lockstep run's file is then the same for a seed).
  void close(QJsonObject summary, long rows) {
    if (!m_writer.isOpen()) return;
    summary.remove("wall_time_s");
    // And the observer's wall-clock cost.
    QJsonObject obs = summary["observer"].toObject();
    obs.remove("cost_us");
    summary["observer"] = obs;
    if (!m_writer.close(QJsonObject{{"rows", static_cast<double>(rows)}, {"summary", summary}}))
      throw std::runtime_error("--mcap: " + m_writer.error());
  }

 private:
  record::McapRecordingWriter m_writer;
  bool m_state_written = false;
};

// The experiment's environment, if it has one: a path into the margin is refused here, before
// anything moves or is written.
void makeClearanceRun(const Experiment& e, const model::ArmModel& arm, const std::optional<planning::PathExecution>& exec,
                      std::optional<ClearanceRun>& clear) {
  if (!e.environment) return;
  clear.emplace(e, arm);
  if (exec) clear->checkPath(*exec);
}

// A stop while Running is a result where the run has an environment (a fault when a link is pinned
// against a solid, say: summary.json says when and why) or the observer made it (it decided a
// contact or a cable): the arm stays held and the run goes on to its end. Any other ends the run.
void noteStop(const runtime::ControlCycle& cycle, double t, std::optional<ClearanceRun>& clear, bool observer_stop) {
  if (cycle.state() == runtime::State::kRunning) return;
  if (clear) clear->noteStop(t, runtime::stateName(cycle.state()), cycle.lastFault().text.data());
  else if (!observer_stop)
    throw RunFault(std::string("the run stopped in state ") + runtime::stateName(cycle.state()) + ": " +
                             cycle.lastFault().text.data());
}

// One telemetry.csv line: the recording's columns, the clearance's, the observer's.
std::string csvLine(const record::TelemetryRow& row, bool truth, const std::optional<ClearanceRun>& clear, const ObserverRun& observed) {
  return record::telemetryLine(row, truth) + (clear ? "," + clear->csvCells() : "") + "," + observed.csvCells() + "\n";
}

}  // namespace

ExperimentResult runExperimentOn(const Experiment& e, const model::ArmModel& arm, hw::Arm& hw,
                                 const RunSetup& setup, const std::string& out_dir) {
  const auto wall_start = std::chrono::steady_clock::now();
  std::optional<planning::PathExecution> exec;
  makePathExecution(e, arm, exec);
  std::optional<ClearanceRun> clear;
  makeClearanceRun(e, arm, exec, clear);
  runtime::ControlCycle cycle(arm, hw);
  if (clear) cycle.setFixture(clear->fixture());
  ObserverRun observed(e, arm, hw, cycle);
  const double dt = 1.0 / e.controller.rate_hz;

  // Connect, then pretension (or latch at once), on the same clock. An arm that does not connect
  // leaves nothing on disk: the output directory is created once it has.
  std::string error;
  if (!cycle.connect(error))
    throw RunFault(std::string(hw.truth() ? "the simulated arm" : "the arm") + " did not connect: " + error);
  const std::unique_ptr<QFile> csv = openTelemetry(out_dir, arm, clear.has_value(), observed);
  // The console's pacer (pacer.h): lockstep, or real time at the control thread's priority. Its
  // clock starts once connected.
  runtime::Pacer pacer(dt, setup.real_time);
  long k = 0;
  const bool pretension = e.pretension && cycle.capabilities().measures_tension;
  const double pretension_s = bringToReady(cycle, pacer, pretension, dt, k);
  ExperimentResult result;
  // θ_0 as the controller latched it: the path lengths it uses are L(θ_0).
  const Eigen::VectorXd theta0 = cycle.reading().angles_rad;
  result.initial_angles_rad = theta0;
  std::optional<SteerRun> steer;
  if (e.steer) steer.emplace(e, arm, theta0);
  cycle.start();
  const std::uint64_t stops_at_start = cycle.stopCount();
  hw.startExperimentClock(k * dt);  // a simulated arm's sim.faults count from here
  if (setup.on_start) setup.on_start();

  // The experiment's own clock starts at 0 when Running starts.
  const long k0 = k;
  const long cycles = std::lround(e.duration_s / dt);
  Eigen::VectorXd desired(arm.angles());
  model::ArmPose pose;
  pose.resize(arm.joints());
  const auto record = std::make_unique<runtime::CycleRecord>();  // the cycle's one record, as the console's
  RunMcap mcap(setup.mcap_path, e, arm);
  int clamped = 0;
  result.rows.reserve(static_cast<size_t>(cycles) + 1);
  long rows = 0;
  PathFigures path_figures;
  double at_end_since = -1;
  std::vector<double> lateness_s;  // real time: each cycle's start after its slot's
  if (setup.real_time) lateness_s.reserve(static_cast<size_t>(cycles) + 1);
  for (long c = 0; c <= cycles; ++rows) {
    pacer.waitFor(k0 + c);
    if (setup.real_time)
      lateness_s.push_back(std::chrono::duration<double>(runtime::Pacer::Clock::now() - pacer.slotStart(k0 + c)).count());
    const double t = c * dt;
    e.desiredAt(t, desired);
    // A stop ends the path and the steering, as in the console (Holding takes feed setpoints).
    const bool stopped = cycle.stopCount() != stops_at_start;
    if (exec && !stopped) stepPath(e, *exec, cycle, t, dt, desired, path_figures, at_end_since);
    if (steer && !stopped) steer->step(t, dt, cycle, desired);
    clamped += cycle.setDesired(desired);
    cycle.step((k0 + c) * dt, dt);
    noteStop(cycle, t, clear, observed.add(t, cycle, hw.truth()));
    const hw::ArmReading& rd = cycle.reading();
    model::forwardKinematics(arm, rd.angles_rad, rd.feed_m, pose);
    runtime::captureCycle(*record, t, cycle, pose, static_cast<std::uint64_t>(k0 + c));
    mcap.cycle(*record, cycle);
    record::TelemetryRow row;
    record::toTelemetryRow(*record, row);
    if (clear) clear->add(t, pose, hw.truth());
    if (exec && exec->phase() != planning::PathPhase::kIdle)
      path_figures.add(*exec, rd.angles_rad, hw.truth() ? &hw.truth()->angles_rad : nullptr, rd.feed_m, t);
    if (steer) steer->add(rd.angles_rad, hw.truth() ? &hw.truth()->angles_rad : nullptr, rd.feed_m);
    if (csv) csv->write(csvLine(row, cycle.capabilities().ground_truth, clear, observed).c_str());
    result.rows.push_back(std::move(row));
    if (setup.after_cycle) setup.after_cycle();
    c = pacer.next(k0 + c) - k0;  // after an overrun: the first slot that has not begun
  }
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();

  QJsonObject out = summaryOf(e, arm, result.rows, theta0, RunFigures{cycles * dt, wall_s, rows, pacer.overruns(),
                                                                  setup.real_time, pretension_s, clamped});
  addPacingNotes(out, e.pretension && !pretension, setup.real_time, lateness_s);
  if (exec) out["path"] = path_figures.toJson(*exec, *e.path);
  if (steer) out["steer"] = steer->toJson();
  if (clear) out["clearance"] = clear->toJson();
  observed.addTo(out);
  if (setup.annotate) setup.annotate(out);
  result.summary = out;
  mcap.close(out, rows);
  if (csv) {
    csv->close();
    auto js = openForWriting(QString::fromStdString(out_dir) + "/summary.json");
    js->write(QJsonDocument(out).toJson(QJsonDocument::Indented));
    if (steer) steer->writePath(out_dir);
  }
  return result;
}

}  // namespace cdhm::experiment
