#pragma once
// Offline tuning (`cdhm replay`, docs/recording.md): a recording's sensor data, cycle by cycle,
// through a fresh CableController, with the recorded parameters or others, and the setpoints it
// would have sent next to the recorded ones. Open loop: the arm's response stays the recorded one.
//
// The controller starts from the state recorded after the first cycle (controller.jsonl) and is
// given, each cycle, exactly what the recorded one was given (the ctl_* columns, which read back
// as the same doubles) and the same calls in the same order (latch, resync, pretension, update).
// With the recorded parameters it therefore reproduces the recorded setpoints bit for bit. QtCore.

#include <QJsonObject>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "core/model/arm_model.h"
#include "core/record/recording.h"

namespace cdhm::record {

/// Parameters that replace the recorded ones throughout the replay.
struct ParamOverrides {
  std::optional<model::ControllerType> type;
  /// Keys of gainKeys() with their values, in the key's units, in the order given.
  std::vector<std::pair<std::string, double>> values;
  bool empty() const { return !type && values.empty(); }
  void apply(model::ControllerParams& params) const;
  /// The overrides as given ({"type": …, "k_theta_per_s": …}), canonical key names.
  QJsonObject toJson() const;
};

/// The keys --gains takes, canonical names (short aliases: k_theta, k_eps).
const std::vector<std::string>& gainKeys();
/// Parses "k_theta=3,k_eps=5" into `out` (added to what is there). False with `error` naming the
/// item and what is wrong: "KEY=VALUE" syntax, an unknown key (the known ones listed), a value that
/// is no finite number or is negative where it may not be.
bool parseGains(const std::string& text, ParamOverrides& out, std::string& error);

/// The replay of one recording.
struct ReplayResult {
  std::size_t first_row = 0;                ///< index of the first row the controller replayed
  std::vector<Eigen::VectorXd> setpoint_m;  ///< per row: the replay's setpoints (absolute, m)
  std::vector<Eigen::VectorXd> zero_m;      ///< per row: the latched motor zero then (m)
  std::vector<char> computed;               ///< per row: the replayed controller set them
  model::ControllerParams recorded_params, replay_params;  ///< at the first replayed row
  /// (row, cycles missing before it): the recorder dropped rows there, or (0 missing) the row's
  /// calls overflowed. The replay is not exact from there on.
  std::vector<std::pair<std::size_t, std::uint64_t>> gaps;
};

/// Replays `recording` (loaded for `arm`). Throws io::InputError naming the file when the
/// recording cannot be replayed: format 1 (no controller columns), no controller state, a state
/// of another size (another arm or program version), no parameters.
ReplayResult replayController(const Recording& recording, const model::ArmModel& arm,
                              const ParamOverrides& overrides);

/// summary.json of a replay: per cable the RMS and largest |replay − recorded| over the replayed
/// rows (mm), whether every replayed setpoint is bit-identical, the parameters, the gaps.
QJsonObject replaySummary(const Recording& recording, const model::ArmModel& arm,
                          const ParamOverrides& overrides, const ReplayResult& result);

/// replay.csv: t_s, state, calls, replayed, then per cable cmd_mm_j (recorded), replay_cmd_mm_j,
/// diff_mm_j (replay − recorded), the setpoints relative to the latched motor zero. False with
/// `error` when the file cannot be written.
bool writeReplayCsv(const std::string& path, const Recording& recording, const ReplayResult& result,
                    std::string& error);

}  // namespace cdhm::record
