#pragma once
// Joint targets that change in time: the paper's presets (a step of one axis, the six-joint
// staircase, the single-joint sine) and the console's step/sine generator. A plain fixed-size value,
// so that it travels to the control thread in a Command and is evaluated there each cycle, on
// control time: the cycle that holds the motors on E-STOP, a fault or Hold also ends the sequence
// (architecture.md, "Threads"). Eigen + std only.

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string>
#include <string_view>

namespace cdhm::planning {

struct TargetSequence {
  enum class Shape : std::uint8_t { kStep, kSine };
  static constexpr int kMaxAxes = 24;

  Shape shape = Shape::kStep;
  /// The axes it moves, as indices into [α1, β1, α2, …]; a staircase steps them in this order.
  std::array<std::int16_t, kMaxAxes> axes{};
  int axis_count = 0;
  double amplitude_rad = 0;  ///< the step's height, or the sine's amplitude (signed)
  double interval_s = 0;     ///< kStep: time between one axis's step and the next one's
  double period_s = 0;       ///< kSine
  double duration_s = 0;     ///< it ends after this much control time (0: at once; infinity: never)
  std::array<char, 24> name{};  ///< "six-joint", "gen-sine", …: what the log and the panel say

  /// The targets `t_s` seconds after the start: `base` with the moving axes offset. Axes outside
  /// `base` are left out. @note real-time safe: no allocation.
  void evaluate(double t_s, const Eigen::Ref<const Eigen::VectorXd>& base, Eigen::Ref<Eigen::VectorXd> out) const;
  /// Whether it has ended `t_s` seconds after the start (then its last targets stay).
  bool finished(double t_s) const { return t_s >= duration_s; }
  /// Empty when it can run on an arm with `angles` axes whose targets are clamped to ±`soft_limit_rad`
  /// from `base`; else why not, naming the axis (e.g. "joint 3 α would reach 30.0°, beyond the ±28.0°
  /// soft limit"). Not real-time (it may allocate its message).
  std::string check(int angles, double soft_limit_rad, const Eigen::Ref<const Eigen::VectorXd>& base) const;
  std::string_view nameView() const { return {name.data()}; }
};

/// One axis stepped by `amplitude_rad` at once.
TargetSequence stepSequence(std::string_view name, int axis, double amplitude_rad);
/// One axis around its base: amplitude · sin(2πt/period) for `duration_s` (infinity: until stopped,
/// as the generator's sine runs).
TargetSequence sineSequence(std::string_view name, int axis, double amplitude_rad, double period_s, double duration_s);
/// The paper's presets (Section V): "alpha-step" and "beta-step" (joint 1 by 10°), "six-joint"
/// (α of joints 1–6 to 10°, 2 s apart) and "sine" (α1 ±10°, 8 s period, three periods), all from
/// the straight pose. False for another name.
bool presetSequence(std::string_view name, TargetSequence& out);

}  // namespace cdhm::planning
