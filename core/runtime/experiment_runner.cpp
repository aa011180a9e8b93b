#include "core/runtime/experiment_runner.h"

#include <QDir>
#include <QFile>
#include <QJsonArray>
#include <QJsonDocument>
#include <chrono>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <thread>

#include "core/io/arm_file.h"
#include "core/io/json_reader.h"
#include "core/model/kinematics.h"
#include "core/runtime/control_cycle.h"
#include "core/runtime/simulated_arm.h"

namespace cdhm::runtime {
namespace {

constexpr double kRadToDeg = 180.0 / std::numbers::pi;

std::unique_ptr<QFile> openForWriting(const QString& path) {
  auto f = std::make_unique<QFile>(path);
  if (!f->open(QIODevice::WriteOnly | QIODevice::Truncate | QIODevice::Text))
    throw std::runtime_error(path.toStdString() + ": cannot be written: " + f->errorString().toStdString());
  return f;
}

// Cycle slots on simulated time (lockstep) or on the steady clock (real time).
class Pacer {
 public:
  Pacer(bool real_time, double dt)
      : m_real_time(real_time), m_dt(dt), m_start(std::chrono::steady_clock::now()) {}
  /// Waits for slot `k` and returns the slot to run: `k`, or a later one when `k` has passed.
  long wait(long k) {
    if (!m_real_time) return k;
    using namespace std::chrono;
    const auto slot = [&](long n) {
      return m_start + duration_cast<steady_clock::duration>(duration<double>(n * m_dt));
    };
    const auto now = steady_clock::now();
    if (now > slot(k + 1)) {
      // Late by more than a period: skip the missed slots, never catch up in a burst.
      m_overruns += 1;
      k = static_cast<long>(duration<double>(now - m_start).count() / m_dt);
    }
    std::this_thread::sleep_until(slot(k));
    return k;
  }
  long overruns() const { return m_overruns; }

 private:
  bool m_real_time;
  double m_dt;
  std::chrono::steady_clock::time_point m_start;
  long m_overruns = 0;
};

}  // namespace

ExperimentResult runExperiment(const Experiment& e, const model::ArmModel& base_arm, const std::string& out_dir) {
  // Never ignore part of a file silently: paths parse, but their execution is not built yet.
  if (e.path) throw io::InputError(e.source, "path", "tracing a path by tip following is not available in this build yet");
  model::ArmModel arm = base_arm;
  arm.controller = e.controller;
  arm.sim = e.sim;
  SimulatedArm hw(arm);
  return runExperimentOn(e, arm, hw, RunSetup{}, out_dir);
}

ExperimentResult runExperimentOn(const Experiment& e, const model::ArmModel& arm, Arm& hw,
                                 const RunSetup& setup, const std::string& out_dir) {
  const auto wall_start = std::chrono::steady_clock::now();
  if (e.path)
    throw io::InputError(e.source, "path",
                         "tracing a path by tip following is not available in this build yet");
  ControlCycle cycle(arm, hw);
  const double dt = 1.0 / e.controller.rate_hz;

  std::unique_ptr<QFile> csv;
  if (!out_dir.empty()) {
    if (!QDir().mkpath(QString::fromStdString(out_dir)))
      throw std::runtime_error(out_dir + ": cannot create the output directory");
    csv = openForWriting(QString::fromStdString(out_dir) + "/telemetry.csv");
    csv->write((telemetryHeader(arm) + "\n").c_str());
  }

  // Connect, then pretension (or latch at once), on the same clock.
  std::string error;
  if (!cycle.connect(error))
    throw std::runtime_error(std::string(hw.truth() ? "the simulated arm" : "the arm") +
                             " did not connect: " + error);
  Pacer pacer(setup.real_time, dt);  // the clock starts once connected
  long k = pacer.wait(0);
  cycle.step(k * dt, dt);
  ++k;
  double pretension_s = 0;
  const bool pretension = e.pretension && setup.can_pretension;
  if (pretension) {
    cycle.beginPretension();
    while (cycle.state() == State::kPretensioning) {
      k = pacer.wait(k);
      cycle.step(k * dt, dt);
      ++k;
    }
    if (cycle.state() != State::kReady)
      throw std::runtime_error(std::string("pretension failed: ") + cycle.lastFault().text.data());
    pretension_s = k * dt;
  } else {
    cycle.latchWithoutPretension();
    k = pacer.wait(k);
    cycle.step(k * dt, dt);  // the latch takes this cycle's measurements
    ++k;
    if (cycle.state() != State::kReady)
      throw std::runtime_error(std::string("the arm is not ready (state ") +
                               stateName(cycle.state()) + "): " + cycle.lastFault().text.data());
  }
  ExperimentResult result;
  Eigen::VectorXd theta0 = Eigen::VectorXd::Zero(arm.angles());
  {
    // θ_0 as the controller latched it: the path lengths it uses are L(θ_0).
    theta0 = cycle.reading().angles_rad;
    result.initial_angles_rad = theta0;
  }
  cycle.start();
  if (setup.on_start) setup.on_start();

  // The experiment's own clock starts at 0 when Running starts.
  const long k0 = k;
  const long cycles = std::lround(e.duration_s / dt);
  Eigen::VectorXd desired(arm.angles());
  model::ArmPose pose;
  pose.resize(arm.joints());
  int clamped = 0;
  result.rows.reserve(static_cast<size_t>(cycles) + 1);
  long rows = 0;
  for (long c = 0; c <= cycles; ++c, ++rows) {
    c = pacer.wait(k0 + c) - k0;  // a late real-time cycle skips the slots it missed
    if (c > cycles) break;
    const double t = c * dt;
    e.desiredAt(t, desired);
    clamped += cycle.setDesired(desired);
    cycle.step((k0 + c) * dt, dt);
    if (cycle.state() != State::kRunning)
      throw std::runtime_error(std::string("the run stopped in state ") + stateName(cycle.state()) + ": " +
                               cycle.lastFault().text.data());
    const auto& ctl = cycle.controller();
    const ArmReading& rd = cycle.reading();
    TelemetryRow row;
    row.t_s = t;
    row.desired_deg = cycle.desired() * kRadToDeg;
    row.angle_deg = rd.angles_rad * kRadToDeg;
    row.motor_mm = ctl.motorActuation() * 1000.0;
    row.eps_mm = ctl.elongations() * 1000.0;
    row.tension_N = hw.truth() ? hw.truth()->tension_N : rd.tension_N;
    row.role.resize(arm.cables());
    for (int j = 0; j < arm.cables(); ++j) row.role[j] = ctl.roles()[j] == control::CableRole::kPuller ? 'P' : 'F';
    row.feed_mm = rd.feed_m * 1000.0;
    model::forwardKinematics(arm, rd.angles_rad, rd.feed_m, pose);
    row.tip_mm = pose.tip_m * 1000.0;
    if (csv) csv->write((telemetryLine(row, hw.truth() != nullptr) + "\n").c_str());
    result.rows.push_back(std::move(row));
  }
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();

  QJsonObject s = summarizeTelemetry(e, arm, result.rows);
  QJsonArray theta0_deg;
  for (int q = 0; q < arm.angles(); ++q) theta0_deg.append(theta0[q] * kRadToDeg);
  QJsonObject out{
      {"name", QString::fromStdString(e.name)},
      {"controller", QString::fromStdString(io::controllerTypeName(e.controller.type))},
      {"rate_hz", e.controller.rate_hz},
      {"sim_time_s", cycles * dt},
      {"wall_time_s", wall_s},
      {"joints", s["joints"]},
      {"cables", s["cables"]},
      {"loop", QJsonObject{{"cycles", static_cast<double>(rows)},
                           {"overruns", static_cast<double>(pacer.overruns())},
                           {"pacing", setup.real_time ? "real-time" : "lockstep"}}},
      {"pretension", QJsonObject{{"time_s", pretension_s}, {"target_N", arm.cable.pretension_N}}},
      {"initial_status", QJsonObject{{"angles_deg", theta0_deg}}},
      {"targets_clamped", clamped},
      {"seed", static_cast<double>(e.sim.seed)}};
  if (e.pretension && !pretension) {
    QJsonObject p = out["pretension"].toObject();
    p["skipped"] =
        "this arm reports no cable tension (the CAN protocol carries none): latched as found, "
        "pretensioned beforehand";
    out["pretension"] = p;
  }
  if (setup.annotate) setup.annotate(out);
  result.summary = out;
  if (csv) {
    csv->close();
    auto js = openForWriting(QString::fromStdString(out_dir) + "/summary.json");
    js->write(QJsonDocument(out).toJson(QJsonDocument::Indented));
  }
  return result;
}

}  // namespace cdhm::runtime
