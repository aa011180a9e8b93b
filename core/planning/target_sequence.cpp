#include "core/planning/target_sequence.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>

#include "core/model/units.h"

namespace cdhm::planning {
namespace {

void setName(TargetSequence& s, std::string_view name) {
  const std::size_t n = std::min(name.size(), s.name.size() - 1);
  std::copy_n(name.data(), n, s.name.data());
  s.name[n] = '\0';
}
}  // namespace

void TargetSequence::evaluate(double t_s, const Eigen::Ref<const Eigen::VectorXd>& base,
                              Eigen::Ref<Eigen::VectorXd> out) const {
  out = base;
  for (int i = 0; i < axis_count; ++i) {
    const int k = axes[i];
    if (k < 0 || k >= out.size()) continue;
    if (shape == Shape::kStep) {
      if (t_s >= i * interval_s) out[k] = base[k] + amplitude_rad;
    } else {
      out[k] = base[k] + amplitude_rad * std::sin(2.0 * std::numbers::pi * t_s / period_s);
    }
  }
}

std::string TargetSequence::check(int angles, double soft_limit_rad, const Eigen::Ref<const Eigen::VectorXd>& base) const {
  char buf[200];
  if (axis_count < 1 || axis_count > kMaxAxes) return "a sequence moves 1 to 24 axes";
  if (base.size() != angles) return "the base targets do not match the arm's axes";
  if (!std::isfinite(amplitude_rad)) return "the amplitude is not a number";
  if (shape == Shape::kSine && !(period_s > 0 && std::isfinite(period_s))) return "a sine needs a period above 0 s";
  if (!(interval_s >= 0 && std::isfinite(interval_s)) || !(duration_s >= 0)) return "a time of the sequence is negative";
  for (int i = 0; i < axis_count; ++i) {
    const int k = axes[i];
    if (k < 0 || k >= angles) {
      std::snprintf(buf, sizeof buf, "axis %d is not on this arm (%d axes)", k, angles);
      return buf;
    }
    // The extremes the axis reaches: a step ends at base + amplitude, a sine swings both ways.
    const double hi = base[k] + std::abs(amplitude_rad), lo = base[k] - std::abs(amplitude_rad);
    const double reach = shape == Shape::kSine ? (std::abs(hi) > std::abs(lo) ? hi : lo) : base[k] + amplitude_rad;
    if (std::abs(reach) > soft_limit_rad + 1e-12) {
      std::snprintf(buf, sizeof buf, "joint %d %s would reach %.1f°, beyond the ±%.1f° soft limit", k / 2 + 1,
                    k % 2 ? "β" : "α", reach / kDegToRad, soft_limit_rad / kDegToRad);
      return buf;
    }
  }
  return {};
}

TargetSequence stepSequence(std::string_view name, int axis, double amplitude_rad) {
  TargetSequence s;
  setName(s, name);
  s.shape = TargetSequence::Shape::kStep;
  s.axes[0] = static_cast<std::int16_t>(axis);
  s.axis_count = 1;
  s.amplitude_rad = amplitude_rad;
  return s;
}

TargetSequence sineSequence(std::string_view name, int axis, double amplitude_rad, double period_s, double duration_s) {
  TargetSequence s = stepSequence(name, axis, amplitude_rad);
  s.shape = TargetSequence::Shape::kSine;
  s.period_s = period_s;
  s.duration_s = duration_s;
  return s;
}

bool presetSequence(std::string_view name, TargetSequence& out) {
  const double ten = 10.0 * kDegToRad;
  if (name == "alpha-step") {
    out = stepSequence(name, 0, ten);
  } else if (name == "beta-step") {
    out = stepSequence(name, 1, ten);
  } else if (name == "six-joint") {
    out = stepSequence(name, 0, ten);
    for (int i = 0; i < 6; ++i) out.axes[i] = static_cast<std::int16_t>(2 * i);
    out.axis_count = 6;
    out.interval_s = 2.0;
    out.duration_s = 5 * out.interval_s;
  } else if (name == "sine") {
    out = sineSequence(name, 0, ten, 8.0, 24.0);
  } else {
    return false;
  }
  return true;
}

}  // namespace cdhm::planning
