#pragma once
// SWEEP.json (shared/design/experiments.md, "Sweeps"; docs/sweeps.md): one experiment run many times
// with fields of the experiment or the arm file changed, on a grid and/or by Latin hypercube samples.
// This is the plan: which runs there are and what each one runs. Running them is the program's
// (`cdhm sweep`, app/cli/sweep_command.cpp); a run's figures and results.csv are sweep_results.h.

#include <QByteArray>
#include <QJsonArray>
#include <QJsonObject>
#include <QJsonValue>
#include <QString>
#include <QStringList>
#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "core/model/arm_model.h"

namespace cdhm::experiment {

/// A field the sweep varies: its dotted name (`controller.k_theta_per_s`, `arm.cables.ea_N`,
/// `targets.0.alpha_deg`) and where its values come from.
struct SweepField {
  enum class Kind { kGrid, kUniform, kNormal, kLogUniform, kIntegers };
  QString name;
  Kind kind = Kind::kGrid;
  QJsonArray values;     ///< kGrid: the values, in the file's order
  double a = 0, b = 0;   ///< the distribution's [low, high] or (mean, standard deviation)
  bool arm() const { return name.startsWith("arm."); }
};

/// The bars a run is judged by in results.csv (shared/design/control.md; a sweep's `bars` changes them).
struct SweepBars {
  double eps_worst_mm = 1.5;    ///< every cable within ±this of ε_d
  double tension_min_N = 10.0;  ///< no cable below this
  double settling_max_s = 1.0;  ///< every step settled within this
  double path_joint_center_max_mm = 5.0;  ///< a path's joint centres truly within this of it
  double path_tip_rms_mm = 3.0;           ///< a path's tip RMS error from the sensors
};

/// An experiment file a sweep runs, and its bytes as read.
struct ExperimentFile {
  std::string path;  ///< absolute
  QByteArray bytes;
};

struct Sweep {
  std::string source;           ///< the sweep file
  QString name;
  std::string experiment_path;  ///< absolute: the sweep's `experiment` (the grid's first where it varies it)
  std::string arm_path;         ///< absolute
  QByteArray experiment_bytes, arm_bytes;
  /// Where the grid varies `experiment` (a list of experiment files relative to the sweep file, the
  /// one field that is not a dotted field): each value as written → its file; empty otherwise.
  std::map<QString, ExperimentFile> experiment_files;
  std::vector<SweepField> grid;    ///< in the order of their names
  std::vector<SweepField> sample;  ///< in the order of their names
  int sample_runs = 0;             ///< 0: no `sample` section
  std::uint64_t sample_seed = 1;
  SweepBars bars;
  /// values[run][field]: the grid's fields, then the sample's (fields() gives their names).
  std::vector<std::vector<QJsonValue>> values;

  int runs() const { return static_cast<int>(values.size()); }
  QStringList fields() const;
  /// The experiment and arm file of a run, as bytes: the base files with the run's fields set.
  /// Throws io::InputError naming the sweep file and the field that does not exist.
  QByteArray experimentBytes(int run) const;
  std::string experimentPath(int run) const;  ///< the experiment file a run's bytes start from
  QByteArray armBytes(int run) const;
  /// "field = value, field = value" of a run, for messages.
  std::string describe(int run) const;
};

/// Reads and plans a sweep file. Throws io::InputError naming the file, the field and the reason:
/// malformed JSON, an unknown key, a missing or unreadable experiment or arm file, an empty grid, a
/// bad distribution, a field that does not exist. Nothing is run; checkRuns() loads every run.
Sweep loadSweep(const std::string& path);

/// Loads every run's arm file and experiment as a run would (the arm's feasibility included);
/// throws io::InputError naming the sweep file, the varied field it blames and the loader's reason,
/// with the run's values. Runs that share an arm file share its check. `refuse_arm` (the program's:
/// sim::simulationRefusal for a simulated sweep) says why an arm that loads cannot run, or "".
using ArmRefusal = std::function<std::string(const model::ArmModel& arm)>;
void checkRuns(const Sweep& sweep, const ArmRefusal& refuse_arm = {});

/// The unit-interval draws of a Latin hypercube: draws[run][dimension], each dimension's `runs`
/// values one in each of `runs` equal strata, in an order shuffled from `seed`. Deterministic on
/// every platform (std::mt19937_64 and the project's own shuffle: the standard library's
/// distributions and std::shuffle differ between implementations).
std::vector<std::vector<double>> latinHypercube(int runs, int dimensions, std::uint64_t seed);

/// The standard normal distribution's quantile: Φ⁻¹(p) for p in (0, 1).
double normalQuantile(double p);

/// Sets a dotted field in a JSON object: objects are made on the way where missing, a numeric
/// segment indexes an existing array element. Returns false (and says why in `error`) where the
/// path runs into a value that is not an object or array, or an index beyond an array.
bool setDottedField(QJsonObject& root, const QString& dotted, const QJsonValue& value, std::string& error);

}  // namespace cdhm::experiment
