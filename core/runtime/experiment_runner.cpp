#include "core/runtime/experiment_runner.h"

#include <QDir>
#include <QFile>
#include <QJsonArray>
#include <QJsonDocument>
#include <chrono>
#include <cmath>
#include <numbers>
#include <stdexcept>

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

}  // namespace

ExperimentResult runExperiment(const Experiment& e, const model::ArmModel& base_arm, const std::string& out_dir) {
  const auto wall_start = std::chrono::steady_clock::now();
  // Never ignore part of a file silently: paths parse, but their execution is not built yet.
  if (e.path) throw io::InputError(e.source, "path", "tracing a path by tip following is not available in this build yet");
  model::ArmModel arm = base_arm;
  arm.controller = e.controller;
  arm.sim = e.sim;
  SimulatedArm hw(arm);
  ControlCycle cycle(arm, hw);
  const double dt = 1.0 / e.controller.rate_hz;

  std::unique_ptr<QFile> csv;
  if (!out_dir.empty()) {
    if (!QDir().mkpath(QString::fromStdString(out_dir)))
      throw std::runtime_error(out_dir + ": cannot create the output directory");
    csv = openForWriting(QString::fromStdString(out_dir) + "/telemetry.csv");
    csv->write((telemetryHeader(arm) + "\n").c_str());
  }

  // Connect, then pretension (or latch at once), on the same simulated clock.
  std::string error;
  if (!cycle.connect(error)) throw std::runtime_error("the simulated arm did not connect: " + error);
  long k = 0;
  cycle.step(0.0, dt);
  ++k;
  double pretension_s = 0;
  if (e.pretension) {
    cycle.beginPretension();
    while (cycle.state() == State::kPretensioning) {
      cycle.step(k * dt, dt);
      ++k;
    }
    if (cycle.state() != State::kReady)
      throw std::runtime_error(std::string("pretension failed: ") + cycle.lastFault().text.data());
    pretension_s = k * dt;
  } else {
    cycle.latchWithoutPretension();
    cycle.step(k * dt, dt);  // the latch takes this cycle's measurements
    ++k;
  }
  ExperimentResult result;
  Eigen::VectorXd theta0 = Eigen::VectorXd::Zero(arm.angles());
  {
    // θ_0 as the controller latched it: the path lengths it uses are L(θ_0).
    theta0 = cycle.reading().angles_rad;
    result.initial_angles_rad = theta0;
  }
  cycle.start();

  // The experiment's own clock starts at 0 when Running starts.
  const long k0 = k;
  const long cycles = std::lround(e.duration_s / dt);
  Eigen::VectorXd desired(arm.angles());
  model::ArmPose pose;
  pose.resize(arm.joints());
  int clamped = 0;
  result.rows.reserve(static_cast<size_t>(cycles) + 1);
  for (long c = 0; c <= cycles; ++c) {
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
    row.tension_N = hw.truth()->tension_N;
    row.role.resize(arm.cables());
    for (int j = 0; j < arm.cables(); ++j) row.role[j] = ctl.roles()[j] == control::CableRole::kPuller ? 'P' : 'F';
    row.feed_mm = rd.feed_m * 1000.0;
    model::forwardKinematics(arm, rd.angles_rad, rd.feed_m, pose);
    row.tip_mm = pose.tip_m * 1000.0;
    if (csv) csv->write((telemetryLine(row, true) + "\n").c_str());
    result.rows.push_back(std::move(row));
  }
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();

  QJsonObject s = summarizeTelemetry(e, arm, result.rows);
  QJsonArray theta0_deg;
  for (int q = 0; q < arm.angles(); ++q) theta0_deg.append(theta0[q] * kRadToDeg);
  QJsonObject out{{"name", QString::fromStdString(e.name)},
                  {"controller", QString::fromStdString(io::controllerTypeName(e.controller.type))},
                  {"rate_hz", e.controller.rate_hz},
                  {"sim_time_s", cycles * dt},
                  {"wall_time_s", wall_s},
                  {"joints", s["joints"]},
                  {"cables", s["cables"]},
                  {"loop", QJsonObject{{"cycles", static_cast<double>(cycles + 1)}, {"overruns", 0}}},
                  {"pretension", QJsonObject{{"time_s", pretension_s}, {"target_N", arm.cable.pretension_N}}},
                  {"initial_status", QJsonObject{{"angles_deg", theta0_deg}}},
                  {"targets_clamped", clamped},
                  {"seed", static_cast<double>(e.sim.seed)}};
  result.summary = out;
  if (csv) {
    csv->close();
    auto js = openForWriting(QString::fromStdString(out_dir) + "/summary.json");
    js->write(QJsonDocument(out).toJson(QJsonDocument::Indented));
  }
  return result;
}

}  // namespace cdhm::runtime
