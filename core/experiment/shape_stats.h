#pragma once
// The arm's shape against the curve it follows (a planned path or the live leader), over many
// cycles: summary.json's tip_rms_error_mm, tip_max_error_mm, joint_center_max_error_mm (the names of
// shared/design/experiments.md), worst_joint and cycles.

#include <QJsonObject>
#include <algorithm>
#include <cmath>

#include "core/planning/path_execution.h"

namespace cdhm::experiment {

struct ShapeStats {
  double tip_sq_sum = 0, tip_max = 0, center_max = 0;
  int center_worst_joint = 0;
  long n = 0;

  void add(const planning::PathDeviation& d) {
    tip_sq_sum += d.tip_m * d.tip_m;
    tip_max = std::max(tip_max, d.tip_m);
    if (d.max_center_m > center_max) {
      center_max = d.max_center_m;
      center_worst_joint = d.worst_joint;
    }
    ++n;
  }
  QJsonObject json() const {
    return {{"tip_rms_error_mm", n ? 1000.0 * std::sqrt(tip_sq_sum / static_cast<double>(n)) : 0.0},
            {"tip_max_error_mm", 1000.0 * tip_max},
            {"joint_center_max_error_mm", 1000.0 * center_max},
            {"worst_joint", center_worst_joint},
            {"cycles", static_cast<double>(n)}};
  }
};

}  // namespace cdhm::experiment
