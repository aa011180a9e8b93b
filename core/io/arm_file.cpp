#include "core/io/arm_file.h"

#include <QCoreApplication>
#include <QDir>
#include <QFileInfo>
#include <cmath>
#include <cstdio>

#include "core/io/calibration_file.h"
#include "core/io/json_reader.h"
#include "core/model/bus_load.h"
#include "core/model/feasibility.h"
#include "core/model/tip_camera.h"
#include "core/model/units.h"

#ifndef CDHM_RESOURCE_DIR
#define CDHM_RESOURCE_DIR ""
#endif

namespace cdhm::io {
namespace {

// Refuses the model with its first problem, saying how many more there are.
void throwFirst(const std::string& path, const std::vector<model::ModelError>& errors) {
  if (errors.empty()) return;
  std::string reason = errors.front().reason;
  if (errors.size() > 1) reason += " (and " + std::to_string(errors.size() - 1) + " more problems)";
  throw InputError(path, errors.front().field, reason);
}

void readGeometry(const JsonReader& r, model::Geometry& g) {
  g.joints = r.integer("joints");
  g.cables = r.integer("cables");
  g.hole_radius_m = r.number("hole_radius_m");
  g.disk_height_m = r.number("disk_height_m");
  g.tube_length_m = r.number("tube_length_m");
  g.base_tube_length_m = r.number("base_tube_length_m");
  g.joint_limit_rad = r.number("joint_limit_deg") * kDegToRad;
  const auto off = r.numbers("end_effector_offset_m", 3);
  g.end_effector_offset_m = Eigen::Vector3d(off[0], off[1], off[2]);
  r.finish();
}

void readCables(const JsonReader& r, model::CableParams& c) {
  c.ea_N = r.number("ea_N");
  c.routing_length_m = r.number("routing_length_m");
  c.damping_time_s = r.number("damping_time_s");
  c.pretension_N = r.number("pretension_N");
  c.max_tension_N = r.number("max_tension_N");
  r.finish();
}

void readLinks(const JsonReader& r, model::LinkParams& l) {
  l.mass_kg = r.number("mass_kg");
  const auto inertia = r.numbers("inertia_kg_m2", 3);
  l.inertia_kg_m2 = Eigen::Vector3d(inertia[0], inertia[1], inertia[2]);
  l.tube_outer_radius_m = r.number("tube_outer_radius_m");
  l.base_mass_kg = r.number("base_mass_kg");
  l.joint_damping_N_m_s = r.number("joint_damping_N_m_s");
  l.joint_friction_N_m = r.number("joint_friction_N_m");
  l.pin_friction_coefficient = r.number("pin_friction_coefficient");
  l.pin_radius_m = r.number("pin_radius_m");
  r.finish();
}

void readRange(const JsonReader& r, const char* key, double& lo, double& hi) {
  const auto v = r.numbers(key, 2);
  if (!(v[0] < v[1])) r.fail(key, "must be [min, max] with min < max");
  lo = v[0];
  hi = v[1];
}

void readMotors(const JsonReader& r, model::MotorParams& m) {
  m.lead_m = r.number("lead_m");
  m.gear_ratio = r.number("gear_ratio");
  m.encoder_counts_per_rev = r.number("encoder_counts_per_rev");
  m.max_speed_m_s = r.number("max_speed_m_s");
  readRange(r, "travel_m", m.travel_min_m, m.travel_max_m);
  m.servo_time_constant_s = r.number("servo_time_constant_s");
  m.has_current = r.has("current");
  if (m.has_current) {
    const JsonReader c = r.object("current");
    m.current.torque_constant_Nm_A = c.number("torque_constant_Nm_A");
    m.current.efficiency = c.number("efficiency");
    m.current.friction_mA = c.number("friction_mA");
    m.current.noise_mA = c.number("noise_mA");
    c.finish();
  }
  r.finish();
}

// Returns the calibration file that `calibration_file` names, if any, already applied.
std::optional<CalibrationFile> readSensors(const JsonReader& r, int joints,
                                           const std::string& arm_name, model::SensorParams& s) {
  s.adc_bits = r.integer("adc_bits");
  s.noise_counts = r.number("noise_counts");
  s.filter_cutoff_hz = r.number("filter_cutoff_hz");
  const JsonReader nominal = r.object("nominal");
  model::SensorCalibration nom;
  nom.gain_counts_per_deg = nominal.number("gain_counts_per_deg");
  nom.offset_counts = nominal.number("offset_counts");
  nominal.finish();
  // Every sensor starts at the nominal mapping; the calibration list overrides single sensors.
  s.calibration.assign(std::max(0, 2 * joints), nom);
  if (r.has("calibration")) {
    std::vector<bool> seen(s.calibration.size(), false);
    for (const JsonReader& e : r.objects("calibration")) {
      const int joint = e.integer("joint");
      if (joint < 1 || joint > joints)
        e.fail("joint", "must be a joint of this arm (1.." + std::to_string(joints) + "), got " +
                            std::to_string(joint));
      const std::string axis = e.string("axis");
      if (axis != "alpha" && axis != "beta") e.fail("axis", "must be \"alpha\" or \"beta\", got \"" + axis + "\"");
      const size_t k = 2 * (joint - 1) + (axis == "beta" ? 1 : 0);
      if (seen[k]) e.fail("joint", "sensor joint " + std::to_string(joint) + " " + axis + " is listed twice");
      seen[k] = true;
      s.calibration[k].gain_counts_per_deg = e.number("gain_counts_per_deg");
      s.calibration[k].offset_counts = e.number("offset_counts");
      e.finish();
    }
  }
  // A calibration file (docs/calibration.md), relative to the arm file, replaces every mapping.
  std::optional<CalibrationFile> cal;
  if (r.has("calibration_file")) {
    if (r.has("calibration"))
      r.fail("calibration_file", "cannot be combined with sensors.calibration: keep one of the two");
    const QString rel = QString::fromStdString(r.string("calibration_file"));
    const QDir arm_dir = QFileInfo(QString::fromStdString(r.file())).dir();
    const std::string cal_path = QDir::cleanPath(arm_dir.filePath(rel)).toStdString();
    if (!QFileInfo::exists(QString::fromStdString(cal_path)))
      r.fail("calibration_file", "\"" + cal_path + "\" does not exist (relative to the arm file's directory)");
    cal = loadCalibrationFile(cal_path, joints);
    if (cal->arm != arm_name)
      throw InputError(cal_path, "arm",
                       "is \"" + cal->arm + "\" but the arm file " + r.file() + " is \"" +
                           arm_name + "\": a calibration of another arm");
    applyCalibrationFile(*cal, s);
  }
  r.finish();
  return cal;
}

void readFeedHoming(const JsonReader& r, model::FeedHoming& h) {
  using M = model::FeedHoming::Method;
  const std::string method = r.string("method");
  if (method == "current-negative") h.method = M::kCurrentNegative;
  else if (method == "current-positive") h.method = M::kCurrentPositive;
  else if (method == "switch-negative") h.method = M::kSwitchNegative;
  else if (method == "switch-positive") h.method = M::kSwitchPositive;
  else
    r.fail("method", "unknown homing method \"" + method +
                         "\" (known: current-negative, current-positive, switch-negative, switch-positive)");
  h.offset_m = r.number("offset_m");
  h.speed_m_s = r.number("speed_m_s");
  h.zero_speed_m_s = r.number("zero_speed_m_s");
  h.accel_m_s2 = r.number("accel_m_s2");
  if (h.byCurrent()) h.current_threshold_mA = r.number("current_threshold_mA");
  r.finish();
}

void readFeed(const JsonReader& r, model::FeedParams& f, double motor_counts_per_rev) {
  readRange(r, "travel_m", f.travel_min_m, f.travel_max_m);
  f.max_speed_m_s = r.number("max_speed_m_s");
  f.max_accel_m_s2 = r.number("max_accel_m_s2");
  f.counts_per_m = r.number("counts_per_m");
  f.servo_time_constant_s = r.number("servo_time_constant_s");
  f.encoder_counts_per_rev = r.number("encoder_counts_per_rev", motor_counts_per_rev);
  if (r.has("homing")) readFeedHoming(r.object("homing"), f.homing);
  r.finish();
}

// `can.drive`: the settings written to every drive, and the drive type's ratings.
void readDriveSettings(const JsonReader& d, model::DriveSettings& drive) {
  drive.type = d.string("type");
  if (d.has("rated_current_mA")) {
    const std::vector<double> rated = d.numbers("rated_current_mA", 2);
    for (double v : rated)
      if (!(v >= 1 && v <= 65535 && v == std::floor(v))) d.fail("rated_current_mA", "must be [continuous, output], whole mA in 1..65535");
    drive.rated_continuous_mA = static_cast<std::uint16_t>(rated[0]);
    drive.rated_output_mA = static_cast<std::uint16_t>(rated[1]);
  } else if (const model::DriveType* t = model::findDriveType(drive.type)) {
    drive.rated_continuous_mA = t->max_continuous_mA;
    drive.rated_output_mA = t->max_output_mA;
  } else {
    std::string known;
    for (const model::DriveType& k : model::knownDriveTypes()) known += (known.empty() ? "" : ", ") + std::string(k.name);
    d.fail("type", "\"" + drive.type + "\" is not a drive type known here (" + known +
                       "): give its rated_current_mA [continuous, output]");
  }
  drive.enable_margin_m = d.number("enable_margin_m", drive.enable_margin_m);
  drive.max_following_error_m = d.number("max_following_error_m");
  auto milliamps = [&](const char* key) {
    const int mA = d.integer(key);
    if (mA <= 0 || mA > 65535) d.fail(key, "must be 1..65535 mA, got " + std::to_string(mA));
    return static_cast<std::uint16_t>(mA);
  };
  drive.continuous_current_mA = milliamps("continuous_current_mA");
  drive.peak_current_mA = milliamps("peak_current_mA");
  readRange(d, "cable_software_limits_m", drive.cable_software_limit_min_m,
            drive.cable_software_limit_max_m);
  d.finish();
}

// `camera` (optional): the tip camera in the end effector's frame (docs/tip-camera.md).
void readCamera(const JsonReader& r, model::TipCamera& c) {
  if (r.has("position_m")) {
    const auto p = r.numbers("position_m", 3);
    c.position_m = Eigen::Vector3d(p[0], p[1], p[2]);
  }
  if (r.has("rpy_deg")) {
    const auto a = r.numbers("rpy_deg", 3);
    c.rotation = model::rotationFromRpyDeg(a[0], a[1], a[2]);
  }
  c.fov_deg = r.number("fov_deg", c.fov_deg);
  c.near_m = r.number("near_m", c.near_m);
  c.upright = r.boolean("upright", c.upright);
  r.finish();
}

// The `can` section. Per-entry checks that need the entry's own field path are done here; the
// map-wide ones (duplicates, missing drives and sensors) by model::validateBusMap.
model::BusMap readCan(const JsonReader& r, int joints) {
  model::BusMap map;
  auto nodeId = [](const JsonReader& e) {
    const int node = e.integer("node");
    if (node < 1 || node > 127)
      e.fail("node", "must be a node id 1..127, got " + std::to_string(node));
    return static_cast<std::uint8_t>(node);
  };
  const std::vector<JsonReader> buses = r.objects("buses");
  for (std::size_t b = 0; b < buses.size(); ++b) {
    const JsonReader& br = buses[b];
    model::BusSpec bus;
    bus.name = br.string("name");
    const int bitrate = br.integer("bitrate");
    if (bitrate <= 0) br.fail("bitrate", "must be > 0 bit/s");
    bus.bitrate_bit_s = static_cast<std::uint32_t>(bitrate);
    map.buses.push_back(bus);
    for (const JsonReader& e : br.objects("drives")) {
      model::DriveSpec d;
      d.bus = static_cast<int>(b);
      d.node = nodeId(e);
      const bool feed = e.boolean("feed", false);
      if (feed && e.has("cable"))
        e.fail(
            "cable",
            "a drive moves either a cable (\"cable\": n) or the feed (\"feed\": true), not both");
      if (!feed) d.cable = e.integer("cable") - 1;
      e.finish();
      map.drives.push_back(d);
    }
    if (br.has("boards")) {
      for (const JsonReader& e : br.objects("boards")) {
        model::BoardSpec board;
        board.bus = static_cast<int>(b);
        board.node = nodeId(e);
        const QJsonArray channels = e.array("channels");
        const std::string field = e.fieldPath("channels");
        if (channels.size() != static_cast<qsizetype>(model::kBoardChannels))
          e.fail("channels", "must list the board's 4 channels (null for an unused one), got " +
                                 std::to_string(channels.size()));
        for (qsizetype c = 0; c < channels.size(); ++c) {
          if (channels[c].isNull()) continue;
          const std::string cf = field + "[" + std::to_string(c) + "]";
          if (!channels[c].isObject())
            throw InputError(e.file(), cf,
                             "must be {\"joint\": j, \"axis\": \"alpha\" | \"beta\"} or null");
          const JsonReader ch(e.file(), channels[c].toObject(), cf);
          const int joint = ch.integer("joint");
          if (joint < 1 || joint > joints)
            ch.fail("joint", "must be a joint of this arm (1.." + std::to_string(joints) +
                                 "), got " + std::to_string(joint));
          const std::string axis = ch.string("axis");
          if (axis != "alpha" && axis != "beta")
            ch.fail("axis", "must be \"alpha\" or \"beta\", got \"" + axis + "\"");
          ch.finish();
          board.angle[static_cast<std::size_t>(c)] = 2 * (joint - 1) + (axis == "beta" ? 1 : 0);
        }
        e.finish();
        map.boards.push_back(board);
      }
    }
    br.finish();
  }
  if (r.has("drive_mode")) {
    const std::string mode = r.string("drive_mode");
    if (mode == "position") map.drive_mode = model::DriveMode::kPosition;
    else if (mode == "interpolated") map.drive_mode = model::DriveMode::kInterpolated;
    else r.fail("drive_mode", "must be \"position\" or \"interpolated\", got \"" + mode + "\"");
  }
  readDriveSettings(r.object("drive"), map.drive);
  r.finish();
  return map;
}

// Each bus on an interface of its own at the file's (validated) control rate: what CanArm counts
// at connect (a command line that squeezes the buses onto fewer interfaces is checked there).
void checkBusLoads(const std::string& path, const model::ArmModel& m, const model::BusMap& bus) {
  std::vector<model::ModelError> errors;
  const std::vector<double> loads = model::busLoads(bus, m.controller.rate_hz);
  for (std::size_t b = 0; b < loads.size(); ++b) {
    if (loads[b] <= model::kMaxBusLoad) continue;
    char why[200];
    std::snprintf(why, sizeof why,
                  "carries %.1f %% of its %u bit/s at controller.rate_hz %.0f Hz, above the %.0f %% limit "
                  "(`cdhm can-map --arm FILE` spreads the drives over enough buses)",
                  100.0 * loads[b], bus.buses[b].bitrate_bit_s, m.controller.rate_hz, 100.0 * model::kMaxBusLoad);
    errors.push_back({"can.buses[" + std::to_string(b) + "]", why});
  }
  throwFirst(path, errors);
}

// The whole file (`json`, read from `path`); the bus map goes to `bus_map` when asked for.
model::ArmModel loadArm(const std::string& path, const QJsonObject& json,
                        std::optional<model::BusMap>* bus_map);

}  // namespace

bool parseControllerType(const std::string& name, model::ControllerType& type) {
  if (name == "puller-follower") type = model::ControllerType::kPullerFollower;
  else if (name == "angle-only") type = model::ControllerType::kAngleOnly;
  else if (name == "puller-follower-ff") type = model::ControllerType::kPullerFollowerFf;
  else return false;
  return true;
}

std::string controllerTypeName(model::ControllerType type) {
  switch (type) {
    case model::ControllerType::kPullerFollower: return "puller-follower";
    case model::ControllerType::kAngleOnly: return "angle-only";
    case model::ControllerType::kPullerFollowerFf: return "puller-follower-ff";
  }
  return "unknown";
}

void readControllerParams(const JsonReader& r, model::ControllerParams& c, bool all_required) {
  if (all_required || r.has("type")) {
    const std::string t = r.string("type");
    if (!parseControllerType(t, c.type))
      r.fail("type", "unknown controller \"" + t + "\" (known: puller-follower, angle-only, puller-follower-ff)");
  }
  model::forEachField(c, [&](const model::ControllerField& f, double& out) {
    if (f.file_pair) {  // dead_zone_deg: [α, β]
      if (all_required || r.has(f.file_pair)) out = r.numbers(f.file_pair, 2)[f.pair_index] * f.file_scale;
    } else if (all_required || r.has(f.file_key)) {
      out = r.number(f.file_key) * f.file_scale;
    }
  });
}

void readSimParams(const JsonReader& r, model::SimParams& s, bool all_required) {
  auto num = [&](const char* key, double& out) {
    if (all_required || r.has(key)) out = r.number(key);
  };
  num("timestep_s", s.timestep_s);
  num("gravity_m_s2", s.gravity_m_s2);
  if (all_required || r.has("seed")) {
    const int seed = r.integer("seed");
    if (seed < 0) r.fail("seed", "must be >= 0");
    s.seed = static_cast<unsigned>(seed);
  }
  num("sensor_gain_spread", s.sensor_gain_spread);
  num("sensor_offset_spread_counts", s.sensor_offset_spread_counts);
  if (r.has("motor_spread")) s.motor_spread = r.number("motor_spread");  // optional: 0
}

void readObserverParams(const JsonReader& r, model::ObserverParams& p) {
  if (r.has("on_contact")) {
    const std::string v = r.string("on_contact");
    if (v == "hold") p.on_contact = model::ObserverParams::OnContact::kHold;
    else if (v == "report") p.on_contact = model::ObserverParams::OnContact::kReport;
    else r.fail("on_contact", "\"" + v + "\" is not known: \"hold\" or \"report\"");
  }
  if (r.has("contact_threshold_N")) {
    const double v = r.number("contact_threshold_N");
    if (!(v > 0.0) || v > 1000.0) r.fail("contact_threshold_N", "must be > 0 and at most 1000 N, got " + std::to_string(v));
    p.contact_threshold_N = v;
  }
  r.finish();
}

std::vector<model::CableFaultSpec> readCableFaults(const JsonReader& r, const char* key, int cables, double duration_s) {
  std::vector<model::CableFaultSpec> out;
  double last_t = -1;
  for (const JsonReader& f : r.objects(key)) {
    model::CableFaultSpec s;
    s.t_s = f.number("t_s");
    if (s.t_s < 0 || s.t_s > duration_s) f.fail("t_s", "must be within [0, duration_s] (" + std::to_string(duration_s) + " s)");
    if (s.t_s < last_t) f.fail("t_s", "faults must be in time order");
    last_t = s.t_s;
    const int cable = f.integer("cable");
    if (cable < 1 || cable > cables)
      f.fail("cable", "cable " + std::to_string(cable) + " does not exist (the arm has cables 1.." + std::to_string(cables) + ")");
    s.cable = cable - 1;
    const std::string kind = f.string("kind");
    if (kind == "break") {
      s.kind = model::CableFaultSpec::Kind::kBreak;
      if (f.has("slip_mm")) f.fail("slip_mm", "only a \"slip\" has slip_mm");
    } else if (kind == "slip") {
      s.kind = model::CableFaultSpec::Kind::kSlip;
      const double mm = f.number("slip_mm");
      if (!(mm > 0.0) || mm > 50.0) f.fail("slip_mm", "must be > 0 and at most 50 mm, got " + std::to_string(mm));
      s.slip_m = mm * 1e-3;
    } else {
      f.fail("kind", "\"" + kind + "\" is not known: \"break\" or \"slip\"");
    }
    f.finish();
    out.push_back(s);
  }
  return out;
}

std::vector<model::PushSpec> readPushes(const JsonReader& r, const char* key, int joints, double duration_s) {
  std::vector<model::PushSpec> out;
  for (const JsonReader& f : r.objects(key)) {
    model::PushSpec s;
    s.t_s = f.number("t_s");
    if (s.t_s < 0 || s.t_s > duration_s) f.fail("t_s", "must be within [0, duration_s] (" + std::to_string(duration_s) + " s)");
    s.link = f.integer("link");
    if (s.link < 1 || s.link > joints)
      f.fail("link", "link " + std::to_string(s.link) + " does not exist (the arm has links 1.." + std::to_string(joints) + ")");
    const std::vector<double> v = f.numbers("force_N", 3);
    s.force_N = Eigen::Vector3d(v[0], v[1], v[2]);
    if (!(s.force_N.norm() <= 200.0)) f.fail("force_N", "must be at most 200 N, got " + std::to_string(s.force_N.norm()) + " N");
    s.ramp_s = f.number("ramp_s", 0.1);
    if (!(s.ramp_s > 0.0) || s.ramp_s > 60.0) f.fail("ramp_s", "must be > 0 and at most 60 s");
    s.hold_s = f.number("hold_s", 1.0);
    if (!(s.hold_s >= 0.0) || s.hold_s > 3600.0) f.fail("hold_s", "must be >= 0 and at most 3600 s");
    f.finish();
    out.push_back(s);
  }
  return out;
}

model::ArmModel loadArmFile(const std::string& path) {
  return loadArm(path, readJsonObjectFile(path), nullptr);
}

ArmFile loadArmFileWithBusMap(const std::string& path) {
  ArmFile f;
  f.model = loadArm(path, readJsonObjectFile(path), &f.bus_map);
  return f;
}

ArmFile loadArmFileFromBytes(const std::string& name, std::string_view bytes) {
  ArmFile f;
  const QByteArray json(bytes.data(), static_cast<qsizetype>(bytes.size()));
  f.model = loadArm(name, parseJsonObject(name, json), &f.bus_map);
  return f;
}

model::BusMap loadBusMap(const std::string& path) {
  ArmFile f = loadArmFileWithBusMap(path);
  if (!f.bus_map)
    throw InputError(path, "can", "is missing: the arm file says nothing about the CAN buses");
  return *f.bus_map;
}

namespace {
model::ArmModel loadArm(const std::string& path, const QJsonObject& json,
                        std::optional<model::BusMap>* bus_map) {
  const JsonReader root(path, json);
  model::ArmModel m;
  m.source = path;
  if (root.string("format") != "cdhm-arm") root.fail("format", "must be \"cdhm-arm\"");
  if (root.integer("version") != 1) root.fail("version", "must be 1 (the only version this program reads)");
  m.name = root.string("name");
  if (root.has("notes")) root.array("notes");  // free text for people
  readGeometry(root.object("geometry"), m.geometry);
  throwFirst(path, model::validateGeometry(m.geometry));
  readCables(root.object("cables"), m.cable);
  readLinks(root.object("links"), m.links);
  readMotors(root.object("motors"), m.motors);
  const std::optional<CalibrationFile> cal =
      readSensors(root.object("sensors"), m.geometry.joints, m.name, m.sensors);
  readFeed(root.object("feed"), m.feed, m.motors.encoder_counts_per_rev);
  {
    const JsonReader c = root.object("controller");
    readControllerParams(c, m.controller, true);
    c.finish();
  }
  {
    const JsonReader s = root.object("sim");
    readSimParams(s, m.sim, true);
    s.finish();
  }
  if (root.has("camera")) readCamera(root.object("camera"), m.camera);
  if (root.has("observer")) readObserverParams(root.object("observer"), m.observer);
  std::optional<model::BusMap> bus;
  if (root.has("can")) {
    bus = readCan(root.object("can"), m.geometry.joints);
    std::vector<model::ModelError> errors;
    for (const model::BusMapError& e :
         model::validateBusMap(*bus, m.geometry.cables, 2 * m.geometry.joints))
      errors.push_back({"can." + e.field, e.reason});
    if (m.feed.homing.byCurrent() && m.feed.homing.current_threshold_mA >= bus->drive.peak_current_mA)
      errors.push_back({"feed.homing.current_threshold_mA",
                        "must be below can.drive.peak_current_mA (" + std::to_string(bus->drive.peak_current_mA) +
                            " mA): the drive limits its current there, so the threshold would never be reached"});
    throwFirst(path, errors);
    if (cal) checkCalibrationAgainstBusMap(*cal, *bus);
  }
  root.finish();
  throwFirst(path, model::validate(m));
  if (bus) checkBusLoads(path, m, *bus);
  m.finalize();
  // Whether it can work at all: stable under its pretension, held against gravity, its joints'
  // soft limits within the motors' travel (core/model/feasibility.h, docs/arms.md).
  // Every reason, each with its numbers: the fixes pull against each other (pretension).
  const std::vector<model::ModelError> infeasible = model::checkFeasible(m, model::analyzeFeasibility(m));
  if (!infeasible.empty()) {
    std::string reason = infeasible.front().reason;
    for (std::size_t k = 1; k < infeasible.size(); ++k)
      reason += "; also " + infeasible[k].field + ": " + infeasible[k].reason;
    throw InputError(path, infeasible.front().field, reason);
  }
  if (bus_map) *bus_map = std::move(bus);
  return m;
}
}  // namespace

std::string defaultArmFilePath() {
  // Installed next to the binaries (share/cdhm), or the source tree's resources at build time.
  const QString app_dir = QCoreApplication::instance() ? QCoreApplication::applicationDirPath() : QString();
  for (const QString& dir : {app_dir + "/../share/cdhm", QString::fromUtf8(CDHM_RESOURCE_DIR)}) {
    const QString p = dir + "/arms/sjtu-cdhm12.json";
    if (!dir.isEmpty() && QFileInfo::exists(p)) return QDir::cleanPath(p).toStdString();
  }
  return std::string(CDHM_RESOURCE_DIR) + "/arms/sjtu-cdhm12.json";
}

}  // namespace cdhm::io
