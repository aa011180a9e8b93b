#pragma once
// Distance to the hollow solids (tube, tube_bend), written here because FCL has no hollow shapes:
// as triangle meshes in FCL's bounding-volume trees a capsule inside the bore is at nearly the same
// distance from every facet round it, nothing prunes, and one clearance cycle in the pipe-elbow
// took 2.5 ms (BM_ClearanceCycle, measured with FCL 0.7). Exact instead: a point's distance to a
// solid of revolution is a 2-D distance in the half-plane through its axis and the point.

#include <Eigen/Core>

#include "core/env/environment.h"

namespace cdhm::env {

/// Signed distance from `p` to a tube or tube_bend solid: positive outside, minus the depth
/// inside its wall; `closest` gets the nearest point of the solid's surface.
double pointToHollow(const Solid& solid, const Eigen::Vector3d& p, Eigen::Vector3d& closest);

/// The least signed distance from the segment a → b to a tube or tube_bend: sampled at 16 points,
/// then refined by golden-section search around the best (the distance along a segment inside a
/// bore is concave, so its minimum is at an end or where the sampling brackets it). `on_segment`
/// and `on_solid` get the two nearest points.
double segmentToHollow(const Solid& solid, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                       Eigen::Vector3d& on_segment, Eigen::Vector3d& on_solid);

}  // namespace cdhm::env
