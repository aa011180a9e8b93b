// `cdhm kinematics`: cable path lengths, tip and joint centres for given angles (docs/cli.md).

#include <QJsonArray>
#include <cmath>
#include <numbers>

#include "cli_common.h"
#include "commands.h"
#include "core/model/kinematics.h"

namespace cdhm::cli {
namespace {
QJsonArray vec3(const Eigen::Vector3d& v) { return QJsonArray{v.x(), v.y(), v.z()}; }
}  // namespace

int kinematicsCommand(const QStringList& args) {
  QCommandLineParser parser;
  parser.setApplicationDescription(
      "Prints the cable path lengths L_j, the tip and the joint centres for the given joint angles "
      "as one JSON object.");
  parser.addOption({"arm", "Arm file (default: the shipped SJTU arm).", "ARM.json"});
  parser.addOption({"feed-m", "Linear actuator displacement f_b in metres (default 0).", "F"});
  parser.addOption({"angles-deg", "Joint angles a1,b1,a2,b2,... in degrees; missing joints are 0.", "LIST"});
  if (!parseArguments(parser, args, 0)) return kOk;
  const model::ArmModel arm = loadArm(parser);

  double feed_m = 0.0;
  if (parser.isSet("feed-m")) {
    const auto f = parseNumberList(parser.value("feed-m"), "feed-m");
    if (f.size() != 1) throw UsageError{"--feed-m takes one number"};
    feed_m = f[0];
    if (feed_m < arm.feed.travel_min_m || feed_m > arm.feed.travel_max_m)
      throw UsageError{"--feed-m " + std::to_string(feed_m) + " is outside the feed travel [" +
                       std::to_string(arm.feed.travel_min_m) + ", " +
                       std::to_string(arm.feed.travel_max_m) + "] m of " + arm.source};
  }
  Eigen::VectorXd angles = Eigen::VectorXd::Zero(arm.angles());
  if (parser.isSet("angles-deg")) {
    const auto a = parseNumberList(parser.value("angles-deg"), "angles-deg");
    if (static_cast<int>(a.size()) > arm.angles())
      throw UsageError{"--angles-deg: " + std::to_string(a.size()) + " angles given, the arm has " +
                       std::to_string(arm.angles()) + " (2 per joint)"};
    const double limit_deg = arm.geometry.joint_limit_rad * 180.0 / std::numbers::pi;
    for (size_t k = 0; k < a.size(); ++k) {
      if (std::abs(a[k]) > limit_deg + 1e-9)
        throw UsageError{"--angles-deg: entry " + std::to_string(k + 1) + " (" +
                         std::to_string(a[k]) + " deg, joint " + std::to_string(k / 2 + 1) +
                         (k % 2 ? " beta" : " alpha") + ") is beyond the joint limit of +-" +
                         std::to_string(limit_deg) + " deg"};
      angles[static_cast<Eigen::Index>(k)] = a[k] * std::numbers::pi / 180.0;
    }
  }

  Eigen::VectorXd lengths(arm.cables());
  model::cablePathLengths(arm, angles, lengths);
  model::ArmPose pose;
  model::forwardKinematics(arm, angles, feed_m, pose);

  QJsonArray paths, centers;
  for (int j = 0; j < arm.cables(); ++j) paths.append(lengths[j]);
  for (const auto& c : pose.joint_center) centers.append(vec3(c));
  printJson(QJsonObject{{"cable_path_m", paths}, {"tip_m", vec3(pose.tip_m)}, {"joint_centers_m", centers}});
  return kOk;
}

}  // namespace cdhm::cli
