// The arm as URDF (core/io/urdf.h): check_urdf (Debian's liburdfdom-tools) parses it, and its
// forward kinematics, computed here from the URDF text alone (origins, rpy, axes: URDF's own
// rules), agree with core/model's to 1e-9 m at random configurations: joint centres, tip and the
// tip camera's frame.

#include "core/io/urdf.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <QFile>
#include <QProcess>
#include <QStandardPaths>
#include <QTemporaryDir>
#include <QXmlStreamReader>
#include <map>
#include <random>

#include "core/model/kinematics.h"
#include "core/model/tip_camera.h"
#include "tests/support/test_arm.h"

namespace cdhm::io {
namespace {

struct UrdfJoint {
  std::string name, type, parent, child;
  Eigen::Vector3d xyz = Eigen::Vector3d::Zero(), rpy = Eigen::Vector3d::Zero(), axis = Eigen::Vector3d::UnitX();
};

Eigen::Vector3d triple(const QStringView text) {
  const QList<QStringView> parts = text.split(u' ', Qt::SkipEmptyParts);
  EXPECT_EQ(parts.size(), 3);
  return parts.size() == 3 ? Eigen::Vector3d(parts[0].toDouble(), parts[1].toDouble(), parts[2].toDouble()) : Eigen::Vector3d::Zero();
}

// Every <joint> of the document, by its child link.
std::map<std::string, UrdfJoint> jointsByChild(const std::string& urdf) {
  std::map<std::string, UrdfJoint> out;
  QXmlStreamReader r(QString::fromStdString(urdf));
  UrdfJoint j;
  bool in_joint = false;
  while (!r.atEnd()) {
    r.readNext();
    if (r.isStartElement()) {
      const auto a = r.attributes();
      if (r.name() == u"joint") {
        j = {};
        in_joint = true;
        j.name = a.value("name").toString().toStdString();
        j.type = a.value("type").toString().toStdString();
      } else if (in_joint && r.name() == u"origin") {
        j.xyz = triple(a.value("xyz"));
        j.rpy = triple(a.value("rpy"));
      } else if (in_joint && r.name() == u"axis") {
        j.axis = triple(a.value("xyz"));
      } else if (in_joint && r.name() == u"parent") {
        j.parent = a.value("link").toString().toStdString();
      } else if (in_joint && r.name() == u"child") {
        j.child = a.value("link").toString().toStdString();
      }
    } else if (r.isEndElement() && r.name() == u"joint") {
      in_joint = false;
      out[j.child] = j;
    }
  }
  EXPECT_FALSE(r.hasError()) << r.errorString().toStdString();
  return out;
}

// The pose of `link` in base_link for the joint values (URDF: T_child = T_parent · origin · motion).
Eigen::Isometry3d linkPose(const std::map<std::string, UrdfJoint>& joints, const std::string& link, const Eigen::VectorXd& q,
                           double feed) {
  if (link == "base_link") return Eigen::Isometry3d::Identity();
  const UrdfJoint& j = joints.at(link);
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();
  origin.translate(j.xyz);
  origin.rotate(Eigen::AngleAxisd(j.rpy.z(), Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(j.rpy.y(), Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(j.rpy.x(), Eigen::Vector3d::UnitX()));
  Eigen::Isometry3d motion = Eigen::Isometry3d::Identity();
  if (j.type == "prismatic") {
    motion.translate(feed * j.axis);
  } else if (j.type == "revolute") {
    const int joint = std::stoi(j.name.substr(j.name.find_first_of("0123456789")));
    const double angle = q[2 * (joint - 1) + (j.name.rfind("beta", 0) == 0 ? 1 : 0)];
    motion.rotate(Eigen::AngleAxisd(angle, j.axis.normalized()));
  }
  return linkPose(joints, j.parent, q, feed) * origin * motion;
}

TEST(Urdf, ItsKinematicsAreTheArmsAtRandomConfigurations) {
  model::ArmModel arm = test::defaultArm();
  arm.geometry.end_effector_offset_m = Eigen::Vector3d(0.01, -0.005, 0.02);  // offsets and a turned camera count too
  arm.camera.position_m = Eigen::Vector3d(0.003, 0.002, -0.004);
  arm.camera.rotation = model::rotationFromRpyDeg(10, -20, 30);
  const std::map<std::string, UrdfJoint> joints = jointsByChild(armUrdf(arm));
  ASSERT_EQ(joints.size(), std::size_t(1 + 2 * arm.joints() + 2));  // feed, 24 revolute, tip, tip_camera
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> angle(-arm.geometry.joint_limit_rad, arm.geometry.joint_limit_rad);
  std::uniform_real_distribution<double> feed(arm.feed.travel_min_m, arm.feed.travel_max_m);
  model::ArmPose pose;
  pose.resize(arm.joints());
  double worst = 0;
  for (int k = 0; k < 200; ++k) {
    Eigen::VectorXd q(arm.angles());
    for (int i = 0; i < q.size(); ++i) q[i] = angle(rng);
    const double f = feed(rng);
    model::forwardKinematics(arm, q, f, pose);
    for (int i = 1; i <= arm.joints(); ++i) {
      const Eigen::Isometry3d T = linkPose(joints, "link" + std::to_string(i), q, f);
      worst = std::max(worst, (T.translation() - pose.joint_center[i - 1]).norm());
      ASSERT_LT((T.linear() - pose.link_rotation[i]).norm(), 1e-9) << "link " << i;
    }
    worst = std::max(worst, (linkPose(joints, "tip", q, f).translation() - pose.tip_m).norm());
    const model::CameraView v = model::tipCameraView(pose, arm.camera, false);
    const Eigen::Isometry3d cam = linkPose(joints, "tip_camera", q, f);
    worst = std::max(worst, (cam.translation() - v.eye).norm());
    ASSERT_LT((cam.linear().col(0) - v.forward).norm(), 1e-9);
  }
  EXPECT_LT(worst, 1e-9) << "joint centres, tip and camera against core/model";
}

TEST(Urdf, CheckUrdfParsesIt) {
  const QString check = QStandardPaths::findExecutable("check_urdf");
  ASSERT_FALSE(check.isEmpty()) << "check_urdf (liburdfdom-tools, scripts/setup.sh) is needed";
  QTemporaryDir dir;
  const QString file = dir.path() + "/arm.urdf";
  QFile f(file);
  ASSERT_TRUE(f.open(QIODevice::WriteOnly));
  const std::string urdf = armUrdf(test::defaultArm());
  f.write(urdf.data(), qint64(urdf.size()));
  f.close();
  QProcess p;
  p.start(check, {file});
  ASSERT_TRUE(p.waitForFinished(30000));
  const QString out = QString::fromUtf8(p.readAllStandardOutput() + p.readAllStandardError());
  EXPECT_EQ(p.exitCode(), 0) << out.toStdString();
  EXPECT_TRUE(out.contains("Successfully Parsed XML")) << out.toStdString();
  EXPECT_TRUE(out.contains("root Link: base_link")) << out.toStdString();
  EXPECT_TRUE(out.contains("child(1):  tip_camera")) << out.toStdString();
}

}  // namespace
}  // namespace cdhm::io
