#include "core/experiment/sweep.h"

#include <QDir>
#include <QFileInfo>
#include <QHash>
#include <QJsonDocument>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>

#include "core/experiment/experiment.h"
#include "core/io/arm_file.h"
#include "core/io/json_reader.h"

namespace cdhm::experiment {
namespace {

// The most runs one sweep may plan: a grid of several long lists times a large sample is a typo
// more often than a study, and the plan is held in memory.
constexpr long kMaxRuns = 1'000'000;

// A base file's bytes, its refusal naming the sweep's field too.
QByteArray readFile(const std::string& sweep, const char* field, const std::string& path) {
  try {
    return io::readJsonFileBytes(path);
  } catch (const io::InputError& e) {
    throw io::InputError(sweep, field, e.what());
  }
}

std::string resolve(const std::string& sweep, const std::string& relative) {
  return QFileInfo(QFileInfo(QString::fromStdString(sweep)).dir(), QString::fromStdString(relative)).absoluteFilePath().toStdString();
}

std::string valueText(const QJsonValue& v) {
  if (v.isString()) return "\"" + v.toString().toStdString() + "\"";
  if (v.isDouble()) {
    const double d = v.toDouble();
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.10g", d);
    return buf;
  }
  return QJsonDocument(QJsonArray{v}).toJson(QJsonDocument::Compact).mid(1).chopped(1).toStdString();
}

void readGrid(const io::JsonReader& top, Sweep& s) {
  if (!top.has("grid")) return;
  const io::JsonReader grid = top.object("grid");
  for (const QString& key : grid.keys()) {
    const std::string k = key.toStdString();
    const QJsonArray values = grid.array(k.c_str());
    if (values.isEmpty()) grid.fail(k.c_str(), "an empty list of values");
    for (const QJsonValue& v : values)
      if (!v.isDouble() && !v.isString() && !v.isBool()) grid.fail(k.c_str(), "values are numbers, strings or booleans");
    SweepField f;
    f.name = key;
    f.values = values;
    s.grid.push_back(f);
  }
  if (s.grid.empty()) top.fail("grid", "names no field");
}

SweepField readDistribution(const io::JsonReader& vary, const QString& key) {
  const std::string k = key.toStdString();
  const io::JsonReader d = vary.object(k.c_str());
  static const std::pair<const char*, SweepField::Kind> kinds[] = {
      {"uniform", SweepField::Kind::kUniform}, {"normal", SweepField::Kind::kNormal},
      {"log_uniform", SweepField::Kind::kLogUniform}, {"integers", SweepField::Kind::kIntegers}};
  SweepField f;
  f.name = key;
  int found = 0;
  for (const auto& [name, kind] : kinds) {
    if (!d.has(name)) continue;
    ++found;
    const std::vector<double> ab = d.numbers(name, 2);
    f.kind = kind;
    f.a = ab[0];
    f.b = ab[1];
    if (kind == SweepField::Kind::kNormal && !(f.b > 0)) d.fail(name, "[mean, standard deviation]: the deviation must be > 0");
    if (kind == SweepField::Kind::kUniform && !(f.a < f.b)) d.fail(name, "[low, high] with low < high");
    if (kind == SweepField::Kind::kLogUniform && !(f.a > 0 && f.a < f.b)) d.fail(name, "[low, high] with 0 < low < high");
    if (kind == SweepField::Kind::kIntegers &&
        !(f.a <= f.b && f.a == std::floor(f.a) && f.b == std::floor(f.b) && std::abs(f.a) < 1e15 && std::abs(f.b) < 1e15))
      d.fail(name, "[low, high]: two integers with low <= high");
  }
  d.finish();
  if (found != 1) vary.fail(k.c_str(), "one of uniform, normal, log_uniform, integers (found " + std::to_string(found) + ")");
  return f;
}

void readSample(const io::JsonReader& top, Sweep& s) {
  if (!top.has("sample")) return;
  const io::JsonReader sample = top.object("sample");
  s.sample_runs = sample.integer("runs");
  if (s.sample_runs < 1 || s.sample_runs > kMaxRuns) sample.fail("runs", "must be in [1, " + std::to_string(kMaxRuns) + "]");
  const double seed = sample.number("seed", 1);
  if (seed < 0 || seed != std::floor(seed) || seed > 9e15) sample.fail("seed", "a non-negative integer");
  s.sample_seed = static_cast<std::uint64_t>(seed);
  const io::JsonReader vary = sample.object("vary");
  for (const QString& key : vary.keys()) s.sample.push_back(readDistribution(vary, key));
  vary.finish();
  if (s.sample.empty()) sample.fail("vary", "names no field");
  sample.finish();
}

// `experiment`, or the grid's list of them (then not beside it): resolved, read and parsed.
void readExperiments(const io::JsonReader& top, Sweep& s) {
  for (const SweepField& f : s.sample)
    if (f.name == "experiment") top.fail("sample.vary.experiment", "the experiment is varied by the grid only (a list of files)");
  const SweepField* varied = nullptr;
  for (const SweepField& f : s.grid)
    if (f.name == "experiment") varied = &f;
  if (!varied) {
    s.experiment_path = resolve(s.source, top.string("experiment"));
    s.experiment_bytes = readFile(s.source, "experiment", s.experiment_path);
    io::parseJsonObject(s.experiment_path, s.experiment_bytes);
    return;
  }
  if (top.has("experiment")) top.fail("experiment", "the grid varies the experiment: name the files there only");
  for (const QJsonValue& v : varied->values) {
    if (!v.isString()) top.fail("grid.experiment", "a list of experiment files (strings)");
    const std::string p = resolve(s.source, v.toString().toStdString());
    ExperimentFile f{p, readFile(s.source, "grid.experiment", p)};
    io::parseJsonObject(p, f.bytes);
    s.experiment_files[v.toString()] = f;
  }
  s.experiment_path = s.experiment_files.at(varied->values[0].toString()).path;
  s.experiment_bytes = s.experiment_files.at(varied->values[0].toString()).bytes;
}

void readBars(const io::JsonReader& top, Sweep& s) {
  if (!top.has("bars")) return;
  const io::JsonReader bars = top.object("bars");
  s.bars.eps_worst_mm = bars.number("eps_worst_mm", s.bars.eps_worst_mm);
  s.bars.tension_min_N = bars.number("tension_min_N", s.bars.tension_min_N);
  s.bars.settling_max_s = bars.number("settling_max_s", s.bars.settling_max_s);
  s.bars.path_joint_center_max_mm = bars.number("path_joint_center_max_mm", s.bars.path_joint_center_max_mm);
  s.bars.path_tip_rms_mm = bars.number("path_tip_rms_mm", s.bars.path_tip_rms_mm);
  for (const char* k : {"eps_worst_mm", "tension_min_N", "settling_max_s", "path_joint_center_max_mm", "path_tip_rms_mm"})
    if (bars.number(k, 1.0) <= 0) bars.fail(k, "must be > 0");
  bars.finish();
}

QJsonValue drawValue(const SweepField& f, double u) {
  switch (f.kind) {
    case SweepField::Kind::kUniform: return f.a + u * (f.b - f.a);
    case SweepField::Kind::kNormal: return f.a + f.b * normalQuantile(u);
    case SweepField::Kind::kLogUniform: return std::exp(std::log(f.a) + u * (std::log(f.b) - std::log(f.a)));
    case SweepField::Kind::kIntegers: {
      const double span = f.b - f.a + 1;
      return static_cast<qint64>(f.a + std::min(std::floor(u * span), span - 1));
    }
    case SweepField::Kind::kGrid: break;
  }
  return {};
}

// values[run]: grid point g (the first field slowest) times the samples, the same draws at every
// grid point (common random numbers: grid points differ only in what the grid changes).
void plan(Sweep& s) {
  long points = 1;
  for (const SweepField& f : s.grid) {
    points *= f.values.size();
    if (points > kMaxRuns) break;
  }
  const long per_point = std::max(1, s.sample_runs);
  if (points * per_point > kMaxRuns)
    throw io::InputError(s.source, s.grid.empty() ? "sample.runs" : "grid",
                         "more than " + std::to_string(kMaxRuns) + " runs");
  const std::vector<std::vector<double>> draws =
      latinHypercube(s.sample_runs, static_cast<int>(s.sample.size()), s.sample_seed);
  for (long g = 0; g < points; ++g) {
    std::vector<QJsonValue> point(s.grid.size());
    long rest = g;
    for (std::size_t i = s.grid.size(); i-- > 0;) {
      const long n = s.grid[i].values.size();
      point[i] = s.grid[i].values[static_cast<int>(rest % n)];
      rest /= n;
    }
    for (long k = 0; k < per_point; ++k) {
      std::vector<QJsonValue> run = point;
      for (std::size_t d = 0; d < s.sample.size(); ++d) run.push_back(drawValue(s.sample[d], draws[k][d]));
      s.values.push_back(std::move(run));
    }
  }
}

QByteArray applied(const Sweep& s, const QByteArray& base, const std::string& base_path, bool arm_fields,
                   const std::vector<std::pair<const SweepField*, QJsonValue>>& set) {
  QJsonObject root = io::parseJsonObject(base_path, base);
  for (const auto& [field, value] : set) {
    if (field->arm() != arm_fields || field->name == "experiment") continue;
    std::string error;
    const QString dotted = arm_fields ? field->name.mid(4) : field->name;
    if (!setDottedField(root, dotted, value, error))
      throw io::InputError(s.source, (field->kind == SweepField::Kind::kGrid ? "grid." : "sample.vary.") + field->name.toStdString(),
                           "no such field in " + base_path + ": " + error);
  }
  return QJsonDocument(root).toJson(QJsonDocument::Indented);
}

// The experiment file a combination of fields starts from: the grid's `experiment`, or the sweep's.
ExperimentFile baseExperiment(const Sweep& s, const std::vector<std::pair<const SweepField*, QJsonValue>>& set) {
  for (const auto& [field, value] : set)
    if (field->name == "experiment") return s.experiment_files.at(value.toString());
  return {s.experiment_path, s.experiment_bytes};
}

std::vector<std::pair<const SweepField*, QJsonValue>> runFields(const Sweep& s, int run) {
  std::vector<std::pair<const SweepField*, QJsonValue>> out;
  const std::vector<QJsonValue>& v = s.values[static_cast<std::size_t>(run)];
  for (std::size_t i = 0; i < s.grid.size(); ++i) out.emplace_back(&s.grid[i], v[i]);
  for (std::size_t i = 0; i < s.sample.size(); ++i) out.emplace_back(&s.sample[i], v[s.grid.size() + i]);
  return out;
}

// Loads one combination of fields as a run would; returns the loader's message, or empty.
// The checked arms kept while checking runs: the grid repeats the sample's arms at each point.
constexpr int kCheckedArms = 1024;
struct CheckedArm {
  model::ArmModel model;
  std::string refusal;
};
std::string loadError(const Sweep& s, const std::vector<std::pair<const SweepField*, QJsonValue>>& set,
                      QHash<QByteArray, CheckedArm>& arms, const ArmRefusal& refuse_arm) {
  try {
    const QByteArray arm_bytes = applied(s, s.arm_bytes, s.arm_path, true, set);
    auto it = arms.find(arm_bytes);
    if (it == arms.end()) {
      if (arms.size() >= kCheckedArms) arms.clear();  // each 65 kB: a sample of 10⁵ arms must not keep them all
      CheckedArm arm{io::loadArmFileFromBytes(s.arm_path, arm_bytes.toStdString()).model, {}};
      if (refuse_arm) arm.refusal = refuse_arm(arm.model);
      it = arms.insert(arm_bytes, arm);
    }
    if (!it->refusal.empty()) return s.arm_path + ": " + it->refusal;
    const ExperimentFile e = baseExperiment(s, set);
    loadExperimentFromBytes(e.path, applied(s, e.bytes, e.path, false, set).toStdString(), it->model);
    return {};
  } catch (const io::InputError& e) {
    if (e.file() == s.source) throw;  // a field that does not exist: already names the sweep
    return e.what();
  }
}

}  // namespace

QStringList Sweep::fields() const {
  QStringList out;
  for (const SweepField& f : grid) out << f.name;
  for (const SweepField& f : sample) out << f.name;
  return out;
}

QByteArray Sweep::experimentBytes(int run) const {
  const auto set = runFields(*this, run);
  const ExperimentFile e = baseExperiment(*this, set);
  return applied(*this, e.bytes, e.path, false, set);
}
std::string Sweep::experimentPath(int run) const { return baseExperiment(*this, runFields(*this, run)).path; }
QByteArray Sweep::armBytes(int run) const { return applied(*this, arm_bytes, arm_path, true, runFields(*this, run)); }

std::string Sweep::describe(int run) const {
  std::string out;
  for (const auto& [field, value] : runFields(*this, run))
    out += (out.empty() ? "" : ", ") + field->name.toStdString() + " = " + valueText(value);
  return out;
}

Sweep loadSweep(const std::string& path) {
  Sweep s;
  s.source = path;
  const io::JsonReader top(path, io::readJsonObjectFile(path));
  if (top.string("format") != "cdhm-sweep") top.fail("format", "must be \"cdhm-sweep\"");
  if (top.integer("version") != 1) top.fail("version", "must be 1");
  s.name = QString::fromStdString(top.string("name"));
  s.arm_path = top.has("arm") ? resolve(path, top.string("arm")) : io::defaultArmFilePath();
  readGrid(top, s);
  readSample(top, s);
  readBars(top, s);
  readExperiments(top, s);
  top.finish();
  if (s.grid.empty() && s.sample.empty()) top.fail("a sweep needs a grid, a sample or both");
  for (const SweepField& g : s.grid)
    for (const SweepField& v : s.sample)
      if (g.name == v.name) top.fail(("sample.vary." + v.name).toStdString().c_str(), "is varied by the grid too");
  s.arm_bytes = readFile(path, "arm", s.arm_path);
  io::parseJsonObject(s.arm_path, s.arm_bytes);
  plan(s);
  return s;
}

void checkRuns(const Sweep& s, const ArmRefusal& refuse_arm) {
  // The base files first, as they are: their own errors are no field's.
  {
    const model::ArmModel arm = io::loadArmFileFromBytes(s.arm_path, s.arm_bytes.toStdString()).model;
    if (refuse_arm)
      if (const std::string why = refuse_arm(arm); !why.empty()) throw io::InputError(s.arm_path, "", why);
    if (s.experiment_files.empty()) loadExperimentFromBytes(s.experiment_path, s.experiment_bytes.toStdString(), arm);
    for (const auto& [name, file] : s.experiment_files) loadExperimentFromBytes(file.path, file.bytes.toStdString(), arm);
  }
  QHash<QByteArray, CheckedArm> arms;
  for (int run = 0; run < s.runs(); ++run) {
    const auto set = runFields(s, run);
    const std::string error = loadError(s, set, arms, refuse_arm);
    if (error.empty()) continue;
    // Blame the one field that is refused alone; else the combination.
    std::string blamed = s.grid.empty() ? "sample" : "grid";
    for (const auto& one : set)
      if (!loadError(s, {one}, arms, refuse_arm).empty()) {
        blamed = (one.first->kind == SweepField::Kind::kGrid ? "grid." : "sample.vary.") + one.first->name.toStdString();
        break;
      }
    throw io::InputError(s.source, blamed, "run " + std::to_string(run) + " (" + s.describe(run) + ") is refused: " + error);
  }
}

std::vector<std::vector<double>> latinHypercube(int runs, int dimensions, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  // A uniform integer in [0, n) by rejection (no modulo bias), and a double in (0, 1).
  const auto below = [&rng](std::uint64_t n) {
    const std::uint64_t limit = std::numeric_limits<std::uint64_t>::max() - std::numeric_limits<std::uint64_t>::max() % n;
    std::uint64_t x;
    do x = rng();
    while (x >= limit);
    return x % n;
  };
  const auto unit = [&rng] { return (static_cast<double>(rng() >> 11) + 0.5) * 0x1.0p-53; };
  std::vector<std::vector<double>> draws(static_cast<std::size_t>(std::max(runs, 0)), std::vector<double>(static_cast<std::size_t>(dimensions)));
  std::vector<int> strata(draws.size());
  for (int d = 0; d < dimensions; ++d) {
    std::iota(strata.begin(), strata.end(), 0);
    for (std::size_t i = strata.size(); i > 1; --i) std::swap(strata[i - 1], strata[below(i)]);  // Fisher-Yates
    for (std::size_t r = 0; r < draws.size(); ++r)
      // (The last stratum's sum may round to 1: kept inside (0, 1), where the quantiles are finite.)
      draws[r][static_cast<std::size_t>(d)] = std::min((strata[r] + unit()) / static_cast<double>(runs), std::nextafter(1.0, 0.0));
  }
  return draws;
}

// Bisection on Φ(x) = erfc(−x/√2)/2 to the last bit: the standard library has erfc but no quantile,
// and no library of the project's (Eigen, Qt) has one; 1-2 µs a draw, once per run.
double normalQuantile(double p) {
  if (!(p > 0 && p < 1)) return std::numeric_limits<double>::quiet_NaN();
  double lo = -40, hi = 40;
  for (int i = 0; i < 200 && lo < hi; ++i) {
    const double mid = 0.5 * (lo + hi);
    if (mid == lo || mid == hi) break;
    if (0.5 * std::erfc(-mid / std::sqrt(2.0)) < p) lo = mid;
    else hi = mid;
  }
  return 0.5 * (lo + hi);
}

namespace {
bool setIn(QJsonValue& node, const QStringList& parts, int i, const QJsonValue& value, std::string& error) {
  const QString& part = parts[i];
  const bool last = i + 1 == parts.size();
  const std::string where = parts.mid(0, i).join('.').toStdString();
  if (node.isObject()) {
    QJsonObject o = node.toObject();
    QJsonValue child = o.value(part);
    if (last) {
      child = value;
    } else if (child.isUndefined()) {
      bool index = false;
      parts[i + 1].toInt(&index);
      if (index) {
        error = parts.mid(0, i + 1).join('.').toStdString() + " does not exist: \"" + parts[i + 1].toStdString() + "\" indexes a list";
        return false;
      }
      child = QJsonObject();
    }
    if (!last && !setIn(child, parts, i + 1, value, error)) return false;
    o[part] = child;
    node = o;
    return true;
  }
  if (node.isArray()) {
    bool ok = false;
    const int k = part.toInt(&ok);
    QJsonArray a = node.toArray();
    if (!ok || k < 0 || k >= a.size()) {
      error = where + " is a list of " + std::to_string(a.size()) + ": \"" + part.toStdString() + "\" is not an index into it";
      return false;
    }
    QJsonValue child = a[k];
    if (last) child = value;
    else if (!setIn(child, parts, i + 1, value, error)) return false;
    a[k] = child;
    node = a;
    return true;
  }
  error = where + " is a value, not an object or a list";
  return false;
}
}  // namespace

bool setDottedField(QJsonObject& root, const QString& dotted, const QJsonValue& value, std::string& error) {
  const QStringList parts = dotted.split('.');
  for (const QString& p : parts)
    if (p.isEmpty()) {
      error = "\"" + dotted.toStdString() + "\" has an empty part";
      return false;
    }
  QJsonValue node = root;
  if (!setIn(node, parts, 0, value, error)) return false;
  root = node.toObject();
  return true;
}

}  // namespace cdhm::experiment
