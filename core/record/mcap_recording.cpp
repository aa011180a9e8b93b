#include "core/io/build_version.h"
#include "core/record/mcap_recording.h"

#include <Eigen/Geometry>
#include <QDateTime>
#include <QFile>
#include <QJsonDocument>
#include <cstring>

#include "core/io/arm_file.h"
#include "core/io/urdf.h"
#include "core/record/mcap_schemas.h"

namespace cdhm::record {
namespace {

using mcap_json::Out;

std::string compact(const QJsonObject& o) {
  return QJsonDocument(o).toJson(QJsonDocument::Compact).toStdString();
}

// Colour of a cable in the scene by its elongation against the controller's ±2 mm band: green in
// the band, to red (stretched) or blue (slack) at twice it.
void cableColour(Out& o, double eps_m, double eps_desired_m) {
  const double band = 0.002, x = std::clamp((eps_m - eps_desired_m) / (2 * band), -1.0, 1.0);
  const double r = x > 0 ? 0.2 + 0.8 * x : 0.2, b = x < 0 ? 0.2 - 0.8 * x : 0.2,
               g = 0.85 - 0.6 * std::abs(x);
  o.open('{')
      .key("r")
      .fixed(r, 3)
      .key("g")
      .fixed(g, 3)
      .key("b")
      .fixed(b, 3)
      .key("a")
      .raw("1")
      .close('}');
}

// A cylinder between `a` and `b` (foxglove: the cylinder's axis is its pose's z).
void cylinder(Out& o, const Eigen::Vector3d& a, const Eigen::Vector3d& b, double diameter,
              double length_min, const char* rgba) {
  Eigen::Vector3d axis = b - a;
  const double length = std::max(axis.norm(), length_min);
  if (axis.norm() < 1e-12) axis = Eigen::Vector3d::UnitX();
  const Eigen::Quaterniond q =
      Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), axis.normalized());
  const Eigen::Vector3d c = (a + b) / 2;
  o.item().open('{').key("pose").open('{').key("position").open('{');
  o.key("x").fixed(c.x(), 4).key("y").fixed(c.y(), 4).key("z").fixed(c.z(), 4).close('}');
  o.key("orientation")
      .open('{')
      .key("x")
      .fixed(q.x(), 4)
      .key("y")
      .fixed(q.y(), 4)
      .key("z")
      .fixed(q.z(), 4);
  o.key("w").fixed(q.w(), 4).close('}').close('}');
  o.key("size")
      .open('{')
      .key("x")
      .fixed(diameter, 5)
      .key("y")
      .fixed(diameter, 5)
      .key("z")
      .fixed(length, 5)
      .close('}');
  o.key("bottom_scale").raw("1").key("top_scale").raw("1").key("color").raw(rgba).close('}');
}

void point(Out& o, const Eigen::Vector3d& p) {
  o.item()
      .open('{')
      .key("x")
      .fixed(p.x(), 4)
      .key("y")
      .fixed(p.y(), 4)
      .key("z")
      .fixed(p.z(), 4)
      .close('}');
}

}  // namespace

McapRecordingWriter::McapRecordingWriter(const model::ArmModel& arm) : m_arm(arm) {}

McapRecordingWriter::~McapRecordingWriter() {
  if (isOpen()) close({});
}

bool McapRecordingWriter::open(const std::string& path, const QJsonObject& header,
                               std::string& error, std::int64_t epoch_ns) {
  const bool wall_clock = epoch_ns == kWallClock;
  io::mcap::Writer::Options options;
  options.library = std::string("cdhm ") + io::buildVersion();
  options.chunk_bytes = SIZE_MAX;  // chunks end at cycle boundaries (flush)
  if (!m_writer.open(path, options)) {
    error = m_writer.error();
    return false;
  }
  m_epoch_set = !wall_clock;
  m_epoch_ns = wall_clock ? 0 : epoch_ns;
  m_params_written = false;
  m_chunk_open = false;
  m_last_scene_t = -1e300;
  m_origin.resize(0);
  m_camera = 0;
  m_zero.resize(0);
  const std::string json = "jsonschema";
  m_joints = m_writer.addChannel(
      m_writer.addSchema("cdhm.JointState", json, mcap_json::jointSchema()), "/arm/joints", "json");
  m_cables = m_writer.addChannel(
      m_writer.addSchema("cdhm.CableState", json, mcap_json::cableSchema()), "/arm/cables", "json");
  m_tip = m_writer.addChannel(
      m_writer.addSchema("foxglove.PoseInFrame", json, mcap_json::tipSchema()), "/arm/tip", "json");
  m_state = m_writer.addChannel(m_writer.addSchema("cdhm.ArmState", json, mcap_json::stateSchema()),
                                "/arm/state", "json");
  m_estimate = m_writer.addChannel(
      m_writer.addSchema("cdhm.Estimate", json, mcap_json::estimateSchema()), "/arm/estimate", "json");
  m_scene = m_writer.addChannel(
      m_writer.addSchema("foxglove.SceneUpdate", json, mcap_json::sceneSchema()), "/arm/scene",
      "json");
  m_events = m_writer.addChannel(m_writer.addSchema("foxglove.Log", json, mcap_json::logSchema()),
                                 "/arm/events", "json");
  m_params = m_writer.addChannel(
      m_writer.addSchema("cdhm.ControllerParams", json, mcap_json::paramsSchema()),
      "/arm/controller_params", "json");
  m_ctl_state = m_writer.addChannel(
      m_writer.addSchema("cdhm.ControllerState", json, mcap_json::controllerStateSchema()),
      "/arm/controller_state", "json");
  m_robot = m_writer.addChannel(
      m_writer.addSchema("std_msgs/msg/String", json, mcap_json::robotDescriptionSchema()),
      "/robot_description", "json");
  const std::uint64_t now_ns =
      wall_clock ? static_cast<std::uint64_t>(QDateTime::currentMSecsSinceEpoch()) * 1000000u
                 : static_cast<std::uint64_t>(epoch_ns);
  m_writer.addMetadata(
      {"cdhm.recording", {{"header_json", compact(header)}, {"format", "cdhm-recording"}}});
  // The arm file as it was read (its bytes), for whoever opens the file without our tree.
  QFile arm_file(QString::fromStdString(m_arm.source));
  if (!m_arm.source.empty() && arm_file.open(QIODevice::ReadOnly))
    m_writer.attach(
        {now_ns, now_ns, "arm.json", "application/json", arm_file.readAll().toStdString()});
  // The URDF once, at the start (log time of the first cycle is not known yet: the epoch or 0).
  m_buf.clear();
  Out(m_buf).open('{').key("data").str(io::armUrdf(m_arm)).close('}');
  m_writer.write(m_robot, now_ns, now_ns, m_buf);
  if (!m_writer.flush()) {
    error = m_writer.error();
    return false;
  }
  return true;
}

std::uint64_t McapRecordingWriter::logTime(double t_s) const {
  const std::int64_t t = m_epoch_ns + static_cast<std::int64_t>(std::llround(t_s * 1e9));
  return t > 0 ? static_cast<std::uint64_t>(t) : 0;
}

void McapRecordingWriter::cycle(const runtime::CycleRecord& s) {
  if (!isOpen()) return;
  if (!m_epoch_set) {
    m_epoch_ns = QDateTime::currentMSecsSinceEpoch() * 1000000 - std::llround(s.t_s * 1e9);
    m_epoch_set = true;
  }
  const std::uint64_t t = logTime(s.t_s);
  if (!m_chunk_open) {
    m_chunk_first_time = t;
    m_chunk_open = true;
  }
  m_last_time = t;
  writeJoints(s, t);
  writeCables(s, t);
  writeTip(s, t);
  writeState(s, t);
  if (s.est.valid) writeEstimate(s, t);
  if (!m_params_written || !(s.params == m_last_params)) writeParams(s, t);
  if (s.t_s - m_last_scene_t >= 1.0 / kSceneHz - 1e-9) {
    writeScene(s, t);
    m_last_scene_t = s.t_s;
  }
  flush();
}

Out& McapRecordingWriter::begin(Out& o, const runtime::CycleRecord& s, std::uint64_t t) {
  m_buf.clear();
  return o.open('{').key("timestamp").time(t).key("t_s").num(s.t_s).key("cycle").integer(s.cycle);
}

void McapRecordingWriter::writeJoints(const runtime::CycleRecord& s, std::uint64_t t) {
  const int n = s.angles;
  Out o(m_buf);
  begin(o, s, t)
      .key("desired_rad")
      .quantities(s.desired_rad, n)
      .key("measured_rad")
      .quantities(s.angles_rad, n);
  o.key("controller_desired_rad").quantities(s.ctl_desired_rad, n).key("sensor_counts").open('[');
  for (int k = 0; k < n; ++k)
    o.item().integer(static_cast<std::uint64_t>(std::max(0, s.sensor_counts[k])));
  o.close(']').close('}');
  m_writer.write(m_joints, t, t, m_buf);
}

void McapRecordingWriter::writeCables(const runtime::CycleRecord& s, std::uint64_t t) {
  const int c = s.cables;
  Out o(m_buf);
  const bool pretension = std::strchr(s.calls.data(), 'T') != nullptr;
  begin(o, s, t).key("motor_m").quantities(s.motor_m, c).key("eps_m").quantities(s.eps_m, c);
  o.key("role").str(std::string_view(s.role.data(), static_cast<std::size_t>(c))).key("tension_N");
  if (s.has_truth)
    o.quantities(s.tension_N, c);
  else
    o.raw("null");
  o.key("pretension")
      .raw(pretension ? "true" : "false")
      .key("setpoint_m")
      .quantities(s.setpoint_m, c);
  // The two references, only where they moved: the reading's absolute motor positions are
  // motor_m + motor_origin_m, the commands setpoint_m − setpoint_zero_m.
  bool moved = m_origin.size() != c;
  for (int j = 0; j < c && !moved; ++j)
    moved = std::abs(s.ctl_motor_m[j] - s.motor_m[j] - m_origin[j]) > 1e-12 ||
            std::abs(s.setpoint_m[j] - s.cmd_m[j] - m_zero[j]) > 1e-12;
  if (moved) {
    m_origin.resize(c);
    m_zero.resize(c);
    for (int j = 0; j < c; ++j) {
      m_origin[j] = s.ctl_motor_m[j] - s.motor_m[j];
      m_zero[j] = s.setpoint_m[j] - s.cmd_m[j];
    }
    o.key("motor_origin_m").quantities(m_origin, c).key("setpoint_zero_m").quantities(m_zero, c);
  }
  o.close('}');
  m_writer.write(m_cables, t, t, m_buf);
}

void McapRecordingWriter::writeTip(const runtime::CycleRecord& s, std::uint64_t t) {
  const int n = s.angles;
  // The pose from the measured angles (the recorder's thread, not the control thread's time).
  Eigen::VectorXd angles(n);
  for (int k = 0; k < n; ++k) angles[k] = s.angles_rad[k];
  model::forwardKinematics(m_arm, angles, s.feed_m, m_pose);
  {
    Out o(m_buf);
    tipFields(begin(o, s, t), m_pose, Eigen::Vector3d(s.tip_m[0], s.tip_m[1], s.tip_m[2]), s.feed_m)
        .close('}');
    m_writer.write(m_tip, t, t, m_buf);
  }
}

void McapRecordingWriter::writeEstimate(const runtime::CycleRecord& s, std::uint64_t t) {
  const runtime::CycleRecord::Estimate& e = s.est;
  Out o(m_buf);
  begin(o, s, t).key("tension_est_N").quantities(e.tension_N, s.cables).key("tip_est_m").quantities(e.tip_m, 3);
  o.key("ext_torque_Nm").quantities(e.ext_torque_Nm, s.angles).key("contact_link").integer(static_cast<std::uint64_t>(e.contact_link));
  o.key("contact_force_N").num(e.contact_force_N).key("contact_direction").numbers(e.contact_direction, 3);
  o.key("contact_point_m").quantities(e.contact_point_m, 3).key("contact_expected").raw(e.contact_expected ? "true" : "false");
  o.close('}');
  m_writer.write(m_estimate, t, t, m_buf);
}

void McapRecordingWriter::writeState(const runtime::CycleRecord& s, std::uint64_t t) {
  Out o(m_buf);
  begin(o, s, t).key("state").str(runtime::stateName(s.state)).key("calls").str(s.calls.data());
  o.key("controller")
      .str(io::controllerTypeName(s.params.type))
      .key("measures_tension")
      .raw(s.has_truth ? "true" : "false");
  o.key("loop").open('{').key("cycles").integer(s.loop.cycles).key("overruns").integer(s.loop.overruns);
  o.key("achieved_rate_hz").num(s.loop.achieved_rate_hz).key("jitter_p99_s").num(s.loop.jitter_p99_s);
  o.key("jitter_max_s").num(s.loop.jitter_max_s).key("cycle_time_max_s").num(s.loop.cycle_time_max_s).close('}');
  o.close('}');
  m_writer.write(m_state, t, t, m_buf);
}

void McapRecordingWriter::writeParams(const runtime::CycleRecord& s, std::uint64_t t) {
  m_buf.clear();
  Out o(m_buf);
  o.open('{')
      .key("timestamp")
      .time(t)
      .key("t_s")
      .num(s.t_s)
      .key("cycle")
      .integer(s.cycle)
      .key("params");
  // Exact: controllerParamsToJson's keys, numbers as the shortest round trip.
  o.open('{').key("type").str(io::controllerTypeName(s.params.type));
  model::forEachField(s.params,
                      [&](const model::ControllerField& f, double v) { o.key(f.key).num(v); });
  o.close('}').close('}');
  m_writer.write(m_params, t, t, m_buf);
  m_last_params = s.params;
  m_params_written = true;
}

void logMessage(std::string& out, std::uint64_t t, int level, const std::string& text) {
  out.clear();
  Out o(out);
  o.open('{').key("timestamp").time(t).key("level").integer(static_cast<std::uint64_t>(level));
  o.key("message")
      .str(text)
      .key("name")
      .str("cdhm")
      .key("file")
      .str("")
      .key("line")
      .integer(0)
      .close('}');
}

Out& tipFields(Out& o, const model::ArmPose& pose, const Eigen::Vector3d& tip_m, double feed_m) {
  const Eigen::Quaterniond q(pose.link_rotation.back());
  o.key("frame_id").str("base").key("pose").open('{').key("position").open('{');
  o.key("x").q(tip_m.x()).key("y").q(tip_m.y()).key("z").q(tip_m.z()).close('}');
  o.key("orientation")
      .open('{')
      .key("x")
      .q(q.x())
      .key("y")
      .q(q.y())
      .key("z")
      .q(q.z())
      .key("w")
      .q(q.w())
      .close('}');
  return o.close('}').key("feed_m").q(feed_m);
}

void sceneMessage(std::string& out, const model::ArmModel& arm, const model::ArmPose& pose,
                  const double* eps_m, int cables, std::uint64_t t) {
  out.clear();
  Out o(out);
  const model::Geometry& g = arm.geometry;
  const double tube_d = 2 * arm.links.tube_outer_radius_m, disk_d = 2 * g.hole_radius_m * 1.15;
  o.open('{').key("deletions").raw("[]").key("entities").open('[').item().open('{');
  o.key("timestamp").time(t).key("frame_id").str("base").key("id").str("arm");
  o.key("lifetime")
      .time(0)
      .key("frame_locked")
      .raw("false")
      .key("metadata")
      .raw("[]")
      .key("arrows")
      .raw("[]");
  o.key("cubes").raw("[]").key("spheres").raw("[]").key("cylinders").open('[');
  const char* link = R"({"r":0.73,"g":0.75,"b":0.78,"a":1})";
  const char* block = R"({"r":0.35,"g":0.35,"b":0.4,"a":1})";
  const char* disk = R"({"r":0.8,"g":0.8,"b":0.85,"a":1})";
  cylinder(o, pose.base_m, pose.proximal_disk[0], tube_d, 0, link);
  for (int i = 0; i < g.joints; ++i) {
    const Eigen::Vector3d end = i + 1 < g.joints ? pose.proximal_disk[i + 1] : pose.tip_m;
    cylinder(o, pose.distal_disk[i], end, tube_d, 0, link);
    cylinder(o, pose.proximal_disk[i], pose.distal_disk[i], tube_d * 0.45, 0, block);
    // Disks: 3 mm thick, across the link's axis (its frame's x).
    const Eigen::Vector3d xp = pose.link_rotation[i].col(0) * 0.0015,
                          xd = pose.link_rotation[i + 1].col(0) * 0.0015;
    cylinder(o, pose.proximal_disk[i] - xp, pose.proximal_disk[i] + xp, disk_d, 0, disk);
    cylinder(o, pose.distal_disk[i] - xd, pose.distal_disk[i] + xd, disk_d, 0, disk);
  }
  o.close(']').key("lines").open('[');
  // Cables: through the hole of every disk up to their anchor, coloured by elongation.
  for (int j = 0; j < cables && j < arm.cables(); ++j) {
    const Eigen::Vector3d d = arm.hole_offset_m.col(j);
    o.item().open('{').key("type").raw("0").key("pose").raw(
        R"({"position":{"x":0,"y":0,"z":0},"orientation":{"x":0,"y":0,"z":0,"w":1}})");
    o.key("thickness").raw("0.0015").key("scale_invariant").raw("false").key("points").open('[');
    point(o, pose.base_m + d);
    for (int i = 0; i < arm.cable_joint[j]; ++i) {
      point(o, pose.proximal_disk[i] + pose.link_rotation[i] * d);
      point(o, pose.distal_disk[i] + pose.link_rotation[i + 1] * d);
    }
    o.close(']').key("color");
    cableColour(o, eps_m[j], arm.controller.eps_desired_m);
    o.key("colors").raw("[]").key("indices").raw("[]").close('}');
  }
  o.close(']')
      .key("triangles")
      .raw("[]")
      .key("texts")
      .raw("[]")
      .key("models")
      .raw("[]")
      .close('}')
      .close(']')
      .close('}');
}

void McapRecordingWriter::writeScene(const runtime::CycleRecord& s, std::uint64_t t) {
  sceneMessage(m_buf, m_arm, m_pose, s.eps_m.data(), s.cables, t);
  m_writer.write(m_scene, t, t, m_buf);
}

void McapRecordingWriter::controllerState(std::uint64_t cycle, std::span<const double> state) {
  if (!isOpen()) return;
  m_buf.clear();
  Out o(m_buf);
  o.open('{')
      .key("timestamp")
      .time(m_last_time)
      .key("cycle")
      .integer(cycle)
      .key("state")
      .numbers(state, static_cast<int>(state.size()));
  o.close('}');
  m_writer.write(m_ctl_state, m_last_time, m_last_time, m_buf);
}

void McapRecordingWriter::image(double t_s, const std::string& jpeg) {
  if (!isOpen()) return;
  if (!m_camera)
    m_camera = m_writer.addChannel(
        m_writer.addSchema("foxglove.CompressedImage", "jsonschema", mcap_json::imageSchema()),
        "/arm/camera", "json");
  const std::uint64_t t = m_epoch_set ? logTime(t_s) : m_last_time;
  m_buf.clear();
  Out o(m_buf);
  o.open('{')
      .key("timestamp")
      .time(t)
      .key("frame_id")
      .str("tip_camera")
      .key("format")
      .str("jpeg")
      .key("data")
      .raw("\"");
  m_buf += QByteArray::fromRawData(jpeg.data(), static_cast<qsizetype>(jpeg.size()))
               .toBase64()
               .toStdString();
  m_buf += "\"}";
  m_writer.write(m_camera, t, t, m_buf);
}

void McapRecordingWriter::event(const std::string& text, LogLevel level, std::uint64_t unix_ns) {
  if (!isOpen()) return;
  const std::uint64_t t = unix_ns ? unix_ns : m_last_time;
  logMessage(m_buf, t, static_cast<int>(level), text);
  m_writer.write(m_events, t, t, m_buf);
}

bool McapRecordingWriter::flush(bool force) {
  if (!isOpen()) return false;
  const bool due = m_chunk_open && (m_last_time - m_chunk_first_time >= kChunkSeconds * 1e9 ||
                                    m_writer.openChunkBytes() >= kChunkBytes);
  if (!force && !due) return m_writer.error().empty();
  m_chunk_open = false;
  return m_writer.flush();
}

bool McapRecordingWriter::close(const QJsonObject& end) {
  if (!isOpen()) return m_writer.error().empty();
  if (!end.isEmpty()) m_writer.addMetadata({"cdhm.recording.end", {{"json", compact(end)}}});
  return m_writer.close();
}

}  // namespace cdhm::record
