// `cdhm sim-check [--arm ARM.json] [--settle-s S]`: the simulated arm's static state after the
// pretension step, as JSON: every cable's tension and elongation, every joint's gravity droop.

#include <QJsonArray>
#include <cmath>

#include "cli_common.h"
#include "commands.h"
#include "core/model/kinematics.h"
#include "core/model/units.h"
#include "core/runtime/control_cycle.h"
#include "core/sim/simulated_arm.h"

namespace cdhm::cli {

int simCheckCommand(const QStringList& args) {
  QCommandLineParser parser;
  parser.setApplicationDescription(
      "Pretensions the simulated arm, then holds every motor and lets it settle under gravity; prints "
      "each cable's tension and stretch and each joint's droop as one JSON object.");
  parser.addOption({"arm", "Arm file (default: the shipped SJTU arm).", "ARM.json"});
  parser.addOption({"settle-s", "Seconds to settle with the motors held after pretension (default 3).", "S"});
  if (!parseArguments(parser, args, 0)) return kOk;
  const model::ArmModel arm = loadSimulatedArm(parser);
  double settle_s = 3.0;
  if (parser.isSet("settle-s")) {
    const auto v = parseNumberList(parser.value("settle-s"), "settle-s");
    if (v.size() != 1 || !(v[0] >= 0.0 && v[0] <= 60.0)) throw UsageError{"--settle-s takes one number in [0, 60]"};
    settle_s = v[0];
  }
  sim::SimulatedArm hw(arm);
  runtime::ControlCycle cycle(arm, hw);
  std::string error;
  if (!cycle.connect(error)) throw std::runtime_error(error);
  const double dt = 1.0 / arm.controller.rate_hz;
  long k = 0;
  cycle.step(0.0, dt);
  ++k;
  cycle.beginPretension();
  while (cycle.state() == runtime::State::kPretensioning) cycle.step(k++ * dt, dt);
  if (cycle.state() != runtime::State::kReady)
    // An arm that must be connected anew (a simulation that blew up) says so in its own words.
    throw std::runtime_error(std::string(cycle.lastFault().reconnect ? "the arm faulted during the pretension: " : "pretension failed: ") +
                             cycle.lastFault().text.data());
  const double pretension_s = k * dt;
  // Ready holds every motor where the pretension left it; let gravity settle the arm.
  const long settle_cycles = std::lround(settle_s / dt);
  for (long c = 0; c < settle_cycles; ++c) cycle.step(k++ * dt, dt);

  const hw::ArmTruth& truth = *hw.truth();
  // ε of Eq. (9) since the latch, from the measured angles and encoders (the setpoints in Ready
  // are the motor positions latched as l_jm = 0).
  Eigen::VectorXd path(arm.cables()), eps(arm.cables());
  model::cablePathLengths(arm, cycle.reading().angles_rad, path);
  model::elongations(cycle.controller().initialPaths(), path,
                     cycle.reading().motor_m - cycle.controller().setpoints(), eps);
  QJsonArray cables, joints;
  for (int j = 0; j < arm.cables(); ++j)
    cables.append(QJsonObject{{"cable", j + 1}, {"joint", arm.cable_joint[j]},
                              {"tension_N", truth.tension_N[j]}, {"stretch_mm", truth.stretch_m[j] * 1000.0},
                              {"eps_mm", eps[j] * 1000.0}});
  for (int i = 0; i < arm.joints(); ++i)
    joints.append(QJsonObject{{"joint", i + 1},
                              {"alpha_deg", truth.angles_rad[2 * i] * kRadToDeg},
                              {"beta_deg", truth.angles_rad[2 * i + 1] * kRadToDeg},
                              {"measured_alpha_deg", cycle.reading().angles_rad[2 * i] * kRadToDeg},
                              {"measured_beta_deg", cycle.reading().angles_rad[2 * i + 1] * kRadToDeg}});
  printJson(QJsonObject{{"arm", QString::fromStdString(arm.name)},
                        {"pretension_N", arm.cable.pretension_N},
                        {"pretension_time_s", pretension_s},
                        {"settle_s", settle_s},
                        {"cables", cables},
                        {"joints", joints}});
  return kOk;
}

}  // namespace cdhm::cli
