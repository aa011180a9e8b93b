#include "core/io/urdf.h"

#include <Eigen/Geometry>
#include <QString>
#include <QXmlStreamWriter>
#include <numbers>

namespace cdhm::io {
namespace {

QString num(double v) { return QString::number(v, 'g', 17); }
QString vec(double x, double y, double z) { return num(x) + ' ' + num(y) + ' ' + num(z); }

// URDF's rpy of a rotation (R = Rz(yaw)·Ry(pitch)·Rx(roll)).
QString rpy(const Eigen::Matrix3d& R) {
  const double pitch = std::asin(std::clamp(-R(2, 0), -1.0, 1.0));
  const double roll = std::atan2(R(2, 1), R(2, 2)), yaw = std::atan2(R(1, 0), R(0, 0));
  return vec(roll, pitch, yaw);
}

void origin(QXmlStreamWriter& w, const QString& xyz, const QString& rpy_text = "0 0 0") {
  w.writeEmptyElement("origin");
  w.writeAttribute("xyz", xyz);
  w.writeAttribute("rpy", rpy_text);
}

// A tube along the link's x from x0 to x0 + length, as visual and collision (URDF's cylinder is
// along z: turned by 90° about y).
void tube(QXmlStreamWriter& w, double x0, double length, double radius) {
  for (const char* element : {"visual", "collision"}) {
    w.writeStartElement(element);
    origin(w, vec(x0 + 0.5 * length, 0, 0), vec(0, std::numbers::pi / 2, 0));
    w.writeStartElement("geometry");
    w.writeEmptyElement("cylinder");
    w.writeAttribute("radius", num(radius));
    w.writeAttribute("length", num(length));
    w.writeEndElement();
    w.writeEndElement();
  }
}

void inertial(QXmlStreamWriter& w, double x, double mass, const Eigen::Vector3d& diag) {
  w.writeStartElement("inertial");
  origin(w, vec(x, 0, 0));
  w.writeEmptyElement("mass");
  w.writeAttribute("value", num(mass));
  w.writeEmptyElement("inertia");
  w.writeAttribute("ixx", num(diag.x()));
  w.writeAttribute("ixy", "0");
  w.writeAttribute("ixz", "0");
  w.writeAttribute("iyy", num(diag.y()));
  w.writeAttribute("iyz", "0");
  w.writeAttribute("izz", num(diag.z()));
  w.writeEndElement();
}

void joint(QXmlStreamWriter& w, const QString& name, const char* type, const QString& parent, const QString& child,
           const QString& xyz, const QString& axis, const QString& rpy_text = "0 0 0") {
  w.writeStartElement("joint");
  w.writeAttribute("name", name);
  w.writeAttribute("type", type);
  origin(w, xyz, rpy_text);
  w.writeEmptyElement("parent");
  w.writeAttribute("link", parent);
  w.writeEmptyElement("child");
  w.writeAttribute("link", child);
  if (!axis.isEmpty()) {
    w.writeEmptyElement("axis");
    w.writeAttribute("xyz", axis);
  }
}

}  // namespace

std::string armUrdf(const model::ArmModel& arm) {
  const model::Geometry& g = arm.geometry;
  const model::LinkParams& l = arm.links;
  const double h = g.disk_height_m;
  QString out;
  QXmlStreamWriter w(&out);
  w.setAutoFormatting(true);
  w.setAutoFormattingIndent(2);
  w.writeStartDocument();
  w.writeComment(QString(" %1, from %2 by cdhm export-urdf (core/io/urdf.h). Joint efforts and speeds are derived: "
                         "a cable's safe load (cables.max_tension_N) and speed (motors.max_speed_m_s) on the hole circle "
                         "(geometry.hole_radius_m); the feed's effort is not in the arm file (0). ")
                     .arg(QString::fromStdString(arm.name), QString::fromStdString(arm.source)));
  w.writeStartElement("robot");
  w.writeAttribute("name", "cdhm");
  w.writeEmptyElement("link");
  w.writeAttribute("name", "base_link");
  // The feed: link0 (the base tube on the carriage) slides along x.
  joint(w, "feed", "prismatic", "base_link", "link0", "0 0 0", "1 0 0");
  w.writeEmptyElement("limit");
  w.writeAttribute("lower", num(arm.feed.travel_min_m));
  w.writeAttribute("upper", num(arm.feed.travel_max_m));
  w.writeAttribute("effort", "0");
  w.writeAttribute("velocity", num(arm.feed.max_speed_m_s));
  w.writeEndElement();  // joint
  w.writeStartElement("link");
  w.writeAttribute("name", "link0");
  inertial(w, 0.5 * g.base_tube_length_m, l.base_mass_kg, Eigen::Vector3d::Constant(0.01));
  tube(w, 0.0, g.base_tube_length_m, l.tube_outer_radius_m);
  w.writeEndElement();
  const double effort = arm.cable.max_tension_N * g.hole_radius_m, speed = arm.motors.max_speed_m_s / g.hole_radius_m;
  for (int i = 1; i <= g.joints; ++i) {
    const QString parent = QString("link%1").arg(i - 1), cross = QString("cross%1").arg(i), child = QString("link%1").arg(i);
    const QString at = vec(i == 1 ? g.base_tube_length_m + h : g.linkPitch(), 0, 0);
    const QString alpha = QString("alpha%1").arg(i), beta = QString("beta%1").arg(i);
    const bool odd = i % 2 == 1;
    // Odd: alpha then beta; even: beta then alpha, both at the connection block.
    const std::pair<QString, QString> first = odd ? std::pair{alpha, QString("0 0 1")} : std::pair{beta, QString("0 -1 0")};
    const std::pair<QString, QString> second = odd ? std::pair{beta, QString("0 -1 0")} : std::pair{alpha, QString("0 0 1")};
    for (const auto& [name, axis, from, to, xyz] : {std::tuple{first.first, first.second, parent, cross, at},
                                                   std::tuple{second.first, second.second, cross, child, QString("0 0 0")}}) {
      joint(w, name, "revolute", from, to, xyz, axis);
      w.writeEmptyElement("limit");
      w.writeAttribute("lower", num(-g.joint_limit_rad));
      w.writeAttribute("upper", num(g.joint_limit_rad));
      w.writeAttribute("effort", num(effort));
      w.writeAttribute("velocity", num(speed));
      w.writeEndElement();  // joint
      if (to == cross) {
        w.writeEmptyElement("link");
        w.writeAttribute("name", cross);
      }
    }
    w.writeStartElement("link");
    w.writeAttribute("name", child);
    inertial(w, 0.5 * g.linkPitch(), l.mass_kg, l.inertia_kg_m2);
    tube(w, h, g.tube_length_m, l.tube_outer_radius_m);
    w.writeEndElement();
  }
  // The tip: P_{N+1} plus the end-effector offset in link N's frame; the camera on it.
  const Eigen::Vector3d tip = Eigen::Vector3d(h + g.tube_length_m, 0, 0) + g.end_effector_offset_m;
  joint(w, "tip", "fixed", QString("link%1").arg(g.joints), "tip", vec(tip.x(), tip.y(), tip.z()), QString());
  w.writeEndElement();
  w.writeEmptyElement("link");
  w.writeAttribute("name", "tip");
  const Eigen::Vector3d& c = arm.camera.position_m;
  joint(w, "tip_camera", "fixed", "tip", "tip_camera", vec(c.x(), c.y(), c.z()), QString(), rpy(arm.camera.rotation));
  w.writeEndElement();
  w.writeEmptyElement("link");
  w.writeAttribute("name", "tip_camera");
  w.writeEndElement();  // robot
  w.writeEndDocument();
  return out.toStdString();
}

}  // namespace cdhm::io
