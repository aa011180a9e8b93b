#include "core/experiment/experiment.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <set>

#include <QDir>
#include <QFileInfo>
#include <QJsonArray>

#include "core/io/arm_file.h"
#include "core/io/json_reader.h"
#include "core/env/environment_file.h"
#include "core/io/path_file.h"
#include "core/model/units.h"
#include "core/planning/path_csv.h"
#include "core/planning/path_presets.h"
#include "core/planning/tip_following_planner.h"

namespace cdhm::experiment {
namespace {

int readJoint(const io::JsonReader& r, const model::ArmModel& arm) {
  const int joint = r.integer("joint");
  if (joint < 1 || joint > arm.joints())
    r.fail("joint", "unknown joint " + std::to_string(joint) + " (the arm has joints 1.." +
                        std::to_string(arm.joints()) + ")");
  return joint;
}

double readAngle(const io::JsonReader& r, const char* key, double soft_limit_rad) {
  const double deg = r.number(key);
  if (std::abs(deg) * kDegToRad > soft_limit_rad + 1e-12)
    r.fail(key, std::to_string(deg) + " deg is beyond the soft limit of +-" +
                    std::to_string(soft_limit_rad / kDegToRad) + " deg");
  return deg * kDegToRad;
}

// The `path` section (docs/cli.md): the curve (waypoints, a CSV file or a preset), its markers,
// where its coordinates start, and how it is fed.
PathSpec readPathSection(const io::JsonReader& p, const model::ArmModel& arm) {
  PathSpec out;
  const int sources = p.has("waypoints_m") + p.has("file") + p.has("preset");
  if (sources != 1) p.fail("give exactly one of waypoints_m, file and preset");
  // "tip" (default): the origin is the straight arm's tip at feed 0, where the feed starts, so the
  // tip enters the path as soon as the arm is fed. "base": the coordinates are the base frame B.
  const std::string origin = p.string("origin", "tip");
  if (origin != "tip" && origin != "base") p.fail("origin", "must be \"tip\" or \"base\", got \"" + origin + "\"");
  const Eigen::Vector3d shift(origin == "tip" ? planning::straightTipX(arm) : 0.0, 0.0, 0.0);
  if (p.has("waypoints_m")) {
    const QJsonArray pts = p.array("waypoints_m");
    for (qsizetype k = 0; k < pts.size(); ++k) {
      const QJsonArray xyz = pts[k].toArray();
      if (!pts[k].isArray() || xyz.size() != 3 || !xyz[0].isDouble() || !xyz[1].isDouble() || !xyz[2].isDouble())
        throw io::InputError(p.file(), p.fieldPath("waypoints_m") + "[" + std::to_string(k) + "]",
                             "must be [x, y, z] in metres");
      out.spec.waypoints_m.emplace_back(xyz[0].toDouble(), xyz[1].toDouble(), xyz[2].toDouble());
    }
    if (out.spec.waypoints_m.size() < 2) p.fail("waypoints_m", "needs at least 2 waypoints");
  } else if (p.has("file")) {
    const std::string name = p.string("file");
    const std::string file = QFileInfo(QString::fromStdString(p.file())).absoluteDir().filePath(QString::fromStdString(name)).toStdString();
    try {
      out.spec = QString::fromStdString(file).endsWith(".json", Qt::CaseInsensitive) ? io::loadPathFile(file)
                                                                                     : planning::readPathCsvFile(file);
    } catch (const planning::PathError& err) {
      p.fail("file", err.what());
    } catch (const io::InputError& err) {
      p.fail("file", err.what());
    }
  } else {
    out.preset = p.string("preset");
    const std::optional<planning::Path> preset = planning::namedPreset(out.preset);
    if (!preset)
      p.fail("preset", "unknown preset \"" + out.preset + "\" (known: " + planning::presetNames() + ")");
    out.spec = preset->spec();
  }
  if (p.has("markers")) {
    out.spec.markers.clear();
    const std::vector<io::JsonReader> markers = p.objects("markers");
    for (const io::JsonReader& m : markers) {
      planning::MarkerSpec ms;
      ms.name = m.string("name");
      ms.waypoint = m.integer("waypoint");
      m.finish();
      out.spec.markers.push_back(ms);
    }
  }
  for (Eigen::Vector3d& w : out.spec.waypoints_m) w += shift;
  if (const auto problem = planning::findPathSpecProblem(out.spec)) {
    try {
      planning::throwPathSpecProblem(*problem);
    } catch (const planning::PathError& err) {
      throw io::InputError(p.file(), p.fieldPath(err.where().c_str()), err.reason());
    }
  }
  out.feed_speed_m_s = p.number("feed_speed_mm_s") / 1000.0;
  if (!(out.feed_speed_m_s > 0) || out.feed_speed_m_s > arm.feed.max_speed_m_s + 1e-12)
    p.fail("feed_speed_mm_s", "must be > 0 and at most the feed's " + std::to_string(arm.feed.max_speed_m_s * 1000) + " mm/s");
  out.feed_accel_m_s2 = p.number("feed_accel_mm_s2", 0.0) / 1000.0;
  if (out.feed_accel_m_s2 < 0 || out.feed_accel_m_s2 > arm.feed.max_accel_m_s2 + 1e-12)
    p.fail("feed_accel_mm_s2", "must be > 0 and at most the feed's " + std::to_string(arm.feed.max_accel_m_s2 * 1000) + " mm/s2");
  if (p.has("feed_mm")) {
    out.feed_m = p.number("feed_mm") / 1000.0;
    if (!(*out.feed_m > 0) || *out.feed_m > arm.feed.travel_max_m - arm.feed.travel_min_m)
      p.fail("feed_mm", "must be > 0 and within the feed's travel");
  }
  out.start_s = p.number("start_s", 1.0);
  if (out.start_s < 0) p.fail("start_s", "must be >= 0");
  out.reverse = p.boolean("reverse", false);
  out.dwell_s = p.number("dwell_s", 1.0);
  if (out.dwell_s < 0) p.fail("dwell_s", "must be >= 0");
  out.move_to_start = p.boolean("move_to_start", false);
  p.finish();
  return out;
}

// The `steer` section: scripted commands for live steering.
SteerSpec readSteerSection(const io::JsonReader& r, const model::ArmModel& arm, double duration_s) {
  SteerSpec out;
  double last_t = -1;
  for (const io::JsonReader& c : r.objects("commands")) {
    SteerSpec::Timed t;
    t.t_s = c.number("t_s");
    if (t.t_s < 0 || t.t_s > duration_s) c.fail("t_s", "must be within [0, duration_s]");
    if (t.t_s <= last_t) c.fail("t_s", "commands must be in time order, each after the last");
    last_t = t.t_s;
    const double feed_mm_s = c.number("feed_mm_s");
    if (std::abs(feed_mm_s) > arm.feed.max_speed_m_s * 1000 + 1e-9)
      c.fail("feed_mm_s", std::to_string(feed_mm_s) + " mm/s is beyond the feed's +-" +
                              std::to_string(arm.feed.max_speed_m_s * 1000) + " mm/s");
    t.command.feed_m_s = feed_mm_s / 1000.0;
    // Degrees per metre of feed; beyond the joints' limit they are clamped (and counted) when run.
    for (const auto& [key, out_rad] : {std::pair{"yaw_deg_per_m", &t.command.yaw_rad_per_m},
                                       std::pair{"pitch_deg_per_m", &t.command.pitch_rad_per_m}}) {
      const double v = c.number(key, 0.0);
      if (std::abs(v) > 1e5) c.fail(key, std::to_string(v) + " deg/m is not a curvature (at most 1e5)");
      *out_rad = v * kDegToRad;
    }
    c.finish();
    out.commands.push_back(t);
  }
  if (out.commands.empty()) r.fail("commands", "needs at least one command");
  r.finish();
  return out;
}

// `environment` (relative to the experiment file) and `fixture`.
void readEnvironment(const io::JsonReader& root, Experiment& e) {
  if (root.has("environment")) {
    const std::string name = root.string("environment");
    const QString file = QFileInfo(QString::fromStdString(root.file())).absoluteDir().filePath(QString::fromStdString(name));
    e.environment = std::make_shared<const env::Environment>(env::loadEnvironment(file.toStdString()));
  }
  e.fixture = root.boolean("fixture", true);
}

// The whole file (`json`, read from `path`).
// The experiment's `sim` over the arm file's: its parameters, and design/observer.md's hidden
// obstacles (named apart from the environment's solids: one world for the physics) and faults.
void readSim(const io::JsonReader& root, const std::string& path, const model::ArmModel& arm, Experiment& e) {
  if (!root.has("sim")) return;
  const io::JsonReader s = root.object("sim");
  io::readSimParams(s, e.sim, false);
  if (s.has("hidden_obstacles")) {
    auto hidden = std::make_shared<env::Environment>();
    hidden->name = "hidden obstacles";
    hidden->source = path;
    hidden->solids = env::readSolids(s, "hidden_obstacles", path);
    for (const env::Solid& h : hidden->solids)
      if (e.environment && e.environment->find(h.name) >= 0)
        s.fail("hidden_obstacles", "\"" + h.name + "\" also names a solid of the environment " + e.environment->source);
    if (!hidden->solids.empty()) e.hidden_obstacles = hidden;
  }
  if (s.has("faults")) e.sim.faults = io::readCableFaults(s, "faults", arm.cables(), e.duration_s);
  if (s.has("pushes")) e.sim.pushes = io::readPushes(s, "pushes", arm.joints(), e.duration_s);
  s.finish();
}

Experiment loadExperimentJson(const std::string& path, const QJsonObject& json, const model::ArmModel& arm) {
  const io::JsonReader root(path, json);
  Experiment e;
  e.source = path;
  e.name = root.string("name");
  root.string("notes", "");  // free text for the reader of the file
  readEnvironment(root, e);
  e.duration_s = root.number("duration_s");
  if (!(e.duration_s > 0.0) || e.duration_s > 24 * 3600.0)
    root.fail("duration_s", "must be > 0 and at most a day, got " + std::to_string(e.duration_s));
  e.controller = arm.controller;
  e.sim = arm.sim;
  if (root.has("controller")) {
    const io::JsonReader c = root.object("controller");
    io::readControllerParams(c, e.controller, false);
    c.finish();
  }
  readSim(root, path, arm, e);
  e.observer = arm.observer;
  if (root.has("observer")) io::readObserverParams(root.object("observer"), e.observer);
  // The overrides must still make a valid arm.
  model::ArmModel check = arm;
  check.controller = e.controller;
  check.sim = e.sim;
  for (const auto& err : model::validate(check))
    throw io::InputError(path, err.field, err.reason);
  e.pretension = root.boolean("pretension", true);
  const double lim = e.controller.soft_limit_rad;
  if (root.has("targets")) {
    double last_t = -1;
    for (const io::JsonReader& t : root.objects("targets")) {
      TargetStep s;
      s.t_s = t.number("t_s");
      if (s.t_s < 0 || s.t_s > e.duration_s) t.fail("t_s", "must be within [0, duration_s]");
      if (s.t_s < last_t) t.fail("t_s", "targets must be in time order");
      last_t = s.t_s;
      s.joint = readJoint(t, arm);
      if (t.has("alpha_deg")) s.alpha_rad = readAngle(t, "alpha_deg", lim);
      if (t.has("beta_deg")) s.beta_rad = readAngle(t, "beta_deg", lim);
      if (!s.alpha_rad && !s.beta_rad) t.fail("needs alpha_deg or beta_deg");
      t.finish();
      e.targets.push_back(s);
    }
  }
  if (root.has("waveforms")) {
    for (const io::JsonReader& w : root.objects("waveforms")) {
      Waveform f;
      f.joint = readJoint(w, arm);
      const std::string axis = w.string("axis");
      if (axis != "alpha" && axis != "beta") w.fail("axis", "must be \"alpha\" or \"beta\", got \"" + axis + "\"");
      f.axis = axis == "alpha" ? model::Axis::kAlpha : model::Axis::kBeta;
      const std::string shape = w.string("shape");
      if (shape == "sine") f.shape = Waveform::Shape::kSine;
      else if (shape == "triangle") f.shape = Waveform::Shape::kTriangle;
      else w.fail("shape", "unknown shape \"" + shape + "\" (known: sine, triangle)");
      f.amplitude_rad = readAngle(w, "amplitude_deg", lim);
      f.period_s = w.number("period_s");
      if (!(f.period_s > 0)) w.fail("period_s", "must be > 0");
      f.start_s = w.number("start_s", 0.0);
      if (f.start_s < 0) w.fail("start_s", "must be >= 0");
      f.cycles = w.number("cycles", 1.0);
      if (!(f.cycles > 0)) w.fail("cycles", "must be > 0");
      w.finish();
      e.waveforms.push_back(f);
    }
  }
  if (root.has("path")) e.path = readPathSection(root.object("path"), arm);
  if (root.has("steer")) {
    if (e.path || !e.targets.empty() || !e.waveforms.empty())
      root.fail("steer", "steering sets the joint targets and the feed itself: give no path, targets or waveforms with it");
    e.steer = readSteerSection(root.object("steer"), arm, e.duration_s);
  }
  // A target plus the waveforms on its axis must stay inside the soft limit too: the largest
  // target of the axis plus the |amplitudes| of every waveform of the axis running at the same
  // time (found by fuzzing: a negative amplitude, or two overlapping waveforms, passed a check of
  // one signed amplitude at a time and asked for 40 deg of a 28 deg limit).
  for (const Waveform& f : e.waveforms) {
    double base = 0;
    for (const TargetStep& s : e.targets)
      if (s.joint == f.joint) {
        const auto& v = f.axis == model::Axis::kAlpha ? s.alpha_rad : s.beta_rad;
        if (v) base = std::max(base, std::abs(*v));
      }
    double amplitudes = 0;  // of the waveforms of this axis running when f starts
    for (const Waveform& g : e.waveforms)
      if (g.joint == f.joint && g.axis == f.axis && g.start_s <= f.start_s && f.start_s <= g.end_s())
        amplitudes += std::abs(g.amplitude_rad);
    if (base + amplitudes > lim + 1e-12)
      throw io::InputError(path, "waveforms",
                           "joint " + std::to_string(f.joint) +
                               (f.axis == model::Axis::kAlpha ? " alpha" : " beta") +
                               ": target plus amplitude exceeds the soft limit (" +
                               std::to_string((base + amplitudes) / kDegToRad) + " deg at t = " +
                               std::to_string(f.start_s) + " s)");
  }
  root.finish();
  return e;
}

}  // namespace

std::shared_ptr<const env::Environment> Experiment::physicsEnvironment() const {
  return env::physicsEnvironment(environment, hidden_obstacles);
}

Experiment loadExperiment(const std::string& path, const model::ArmModel& arm) {
  return loadExperimentJson(path, io::readJsonObjectFile(path), arm);
}

Experiment loadExperimentFromBytes(const std::string& name, std::string_view bytes,
                                   const model::ArmModel& arm) {
  const QByteArray json(bytes.data(), static_cast<qsizetype>(bytes.size()));
  return loadExperimentJson(name, io::parseJsonObject(name, json), arm);
}

void Experiment::desiredAt(double t_s, Eigen::Ref<Eigen::VectorXd> out) const {
  out.setZero();
  for (const TargetStep& s : targets) {
    if (s.t_s > t_s) break;
    if (s.alpha_rad) out[2 * (s.joint - 1)] = *s.alpha_rad;
    if (s.beta_rad) out[2 * (s.joint - 1) + 1] = *s.beta_rad;
  }
  for (const Waveform& f : waveforms) {
    if (t_s < f.start_s || t_s > f.end_s()) continue;
    const double phase = (t_s - f.start_s) / f.period_s;  // cycles since the start
    double v = 0;
    if (f.shape == Waveform::Shape::kSine) v = std::sin(2 * std::numbers::pi * phase);
    else {
      const double x = phase - std::floor(phase);  // 0 → 1 → 0 → −1 → 0 over a cycle
      v = x < 0.25 ? 4 * x : x < 0.75 ? 2 - 4 * x : 4 * x - 4;
    }
    out[2 * (f.joint - 1) + static_cast<int>(f.axis)] += f.amplitude_rad * v;
  }
}

planning::SteerCommand SteerSpec::commandAt(double t_s) const {
  planning::SteerCommand c;
  for (const Timed& t : commands) {
    if (t.t_s > t_s) break;
    c = t.command;
  }
  return c;
}

std::vector<int> Experiment::movedJoints() const {
  std::set<int> j;
  for (const auto& s : targets) j.insert(s.joint);
  for (const auto& f : waveforms) j.insert(f.joint);
  return {j.begin(), j.end()};
}

}  // namespace cdhm::experiment
