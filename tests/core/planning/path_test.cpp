// Tests of core/planning/path: the spline goes through its waypoints, is C² across them, takes true
// arc length, continues straight at both ends, and refuses unusable specs naming the waypoint.

#include "core/planning/path.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace cdhm::planning {
namespace {

PathSpec wavySpec() {
  PathSpec spec;
  spec.waypoints_m = {Eigen::Vector3d(2.0, 0, 0), Eigen::Vector3d(2.2, 0.05, 0.0),
                      Eigen::Vector3d(2.4, 0.12, 0.04), Eigen::Vector3d(2.65, 0.10, 0.10),
                      Eigen::Vector3d(2.9, 0.02, 0.12)};
  spec.markers = {{"first", 1}, {"third", 3}};
  return spec;
}

TEST(Path, GoesThroughEveryWaypointAtItsArcLength) {
  const Path path(wavySpec());
  for (int k = 0; k < 5; ++k)
    EXPECT_NEAR((path.point(path.waypointArcLength(k)) - path.waypoints()[k]).norm(), 0.0, 1e-10)
        << "waypoint " << k;
  EXPECT_DOUBLE_EQ(path.waypointArcLength(0), 0.0);
  EXPECT_DOUBLE_EQ(path.waypointArcLength(4), path.length());
}

TEST(Path, TwoWaypointsWithNaturalEndsAreAStraightLine) {
  PathSpec spec;
  spec.waypoints_m = {Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(1.3, 0.4, 0)};
  spec.start_tangent.reset();
  const Path path(spec);
  EXPECT_NEAR(path.length(), 0.5, 1e-14);
  EXPECT_NEAR((path.point(0.25) - Eigen::Vector3d(1.15, 0.2, 0)).norm(), 0.0, 1e-14);
  EXPECT_NEAR(path.curvature(0.1), 0.0, 1e-12);
}

TEST(Path, SIsArcLength) {
  const Path path(wavySpec());
  // A fine polyline's length converges to the arc length (error ~ L·(κ·δ)²/24 ≈ 1e-12 here).
  const int n = 200000;
  double length = 0.0;
  Eigen::Vector3d prev = path.point(0.0);
  for (int i = 1; i <= n; ++i) {
    const Eigen::Vector3d p = path.point(path.length() * i / n);
    length += (p - prev).norm();
    prev = p;
  }
  EXPECT_NEAR(length, path.length(), 1e-9);
  // And locally: a short step of s is a step of that length.
  for (double s = 0.0; s < path.length(); s += 0.0173)
    EXPECT_NEAR((path.point(s + 1e-4) - path.point(s)).norm(), 1e-4, 1e-11) << "s = " << s;
}

TEST(Path, TangentAndCurvatureAreTheDerivatives) {
  const Path path(wavySpec());
  const double d = 1e-5;
  for (double s = 0.01; s < path.length() - 0.01; s += 0.0191) {
    const Eigen::Vector3d t_fd = (path.point(s + d) - path.point(s - d)) / (2 * d);
    EXPECT_NEAR((t_fd - path.tangent(s)).norm(), 0.0, 1e-7) << "s = " << s;
    EXPECT_NEAR(path.tangent(s).norm(), 1.0, 1e-14);
    const double k_fd = (path.tangent(s + d) - path.tangent(s - d)).norm() / (2 * d);
    EXPECT_NEAR(k_fd, path.curvature(s), 1e-5) << "s = " << s;
  }
}

TEST(Path, IsC2AcrossWaypoints) {
  const Path path(wavySpec());
  const double e = 1e-7;
  for (int k = 1; k < 4; ++k) {
    const double s = path.waypointArcLength(k);
    EXPECT_NEAR((path.tangent(s - e) - path.tangent(s + e)).norm(), 0.0, 1e-6) << "waypoint " << k;
    EXPECT_NEAR(path.curvature(s - e), path.curvature(s + e), 1e-5) << "waypoint " << k;
  }
}

TEST(Path, StartsAlongTheFeedUnlessNatural) {
  const Path clamped(wavySpec());
  EXPECT_NEAR((clamped.tangent(0.0) - Eigen::Vector3d::UnitX()).norm(), 0.0, 1e-12);
  PathSpec spec = wavySpec();
  spec.start_tangent.reset();
  const Path natural(spec);
  EXPECT_GT((natural.tangent(0.0) - Eigen::Vector3d::UnitX()).norm(), 0.05);
  EXPECT_NEAR(natural.curvature(0.0), 0.0, 1e-9);  // natural end: no second derivative
  EXPECT_NEAR(natural.curvature(natural.length()), 0.0, 1e-9);
  // A clamped end arrives along the given direction.
  spec.end_tangent = Eigen::Vector3d(0, 0, 2);
  const Path clamped_end(spec);
  EXPECT_NEAR((clamped_end.tangent(clamped_end.length()) - Eigen::Vector3d::UnitZ()).norm(), 0.0,
              1e-12);
}

TEST(Path, ContinuesStraightBeforeTheStartAndAfterTheEnd) {
  const Path path(wavySpec());
  const double L = path.length();
  // Behind the start: the feed axis through the first waypoint.
  EXPECT_NEAR((path.point(-0.3) - Eigen::Vector3d(1.7, 0, 0)).norm(), 0.0, 1e-15);
  EXPECT_EQ(path.tangent(-0.3), Eigen::Vector3d::UnitX());
  EXPECT_EQ(path.curvature(-0.3), 0.0);
  // Beyond the end: along the end tangent, continuous with the spline.
  const Eigen::Vector3d t_end = path.tangent(L);
  EXPECT_NEAR((path.point(L + 0.2) - (path.waypoints().back() + 0.2 * t_end)).norm(), 0.0, 1e-14);
  EXPECT_NEAR((path.point(L + 1e-9) - path.point(L - 1e-9)).norm(), 0.0, 1e-8);
  EXPECT_NEAR((path.tangent(L + 1e-3) - t_end).norm(), 0.0, 1e-15);
  EXPECT_EQ(path.curvature(L + 0.1), 0.0);
}

TEST(Path, MarkersSitOnTheirWaypoints) {
  const Path path(wavySpec());
  ASSERT_EQ(path.markers().size(), 2u);
  const Marker* third = path.marker("third");
  ASSERT_NE(third, nullptr);
  EXPECT_EQ(third->waypoint, 3);
  EXPECT_DOUBLE_EQ(third->s_m, path.waypointArcLength(3));
  EXPECT_EQ(third->point_m, path.waypoints()[3]);
  EXPECT_EQ(path.marker("missing"), nullptr);
}

TEST(Path, FindsTheClosestPoint) {
  const Path path(wavySpec());
  for (double s : {-0.1, 0.05, 0.3, 0.61, path.length() + 0.05}) {
    // Offset the point along a normal (z is normal enough on the feed axis; elsewhere use t × (t ×
    // z)).
    const Eigen::Vector3d t = path.tangent(s);
    Eigen::Vector3d n = Eigen::Vector3d::UnitZ() - t.dot(Eigen::Vector3d::UnitZ()) * t;
    n.normalize();
    const Eigen::Vector3d p = path.point(s) + 0.003 * n;
    EXPECT_NEAR(path.closestArcLength(p, -0.5, path.length() + 0.5), s, 1e-6) << "s = " << s;
    EXPECT_NEAR(path.distanceTo(p, -0.5, path.length() + 0.5), 0.003, 1e-9) << "s = " << s;
  }
}

TEST(Path, PolylineSpansThePath) {
  const Path path(wavySpec());
  const auto points = path.polyline(0.01);
  ASSERT_GE(points.size(), 2u);
  EXPECT_EQ(points.front(), path.point(0.0));
  EXPECT_NEAR((points.back() - path.waypoints().back()).norm(), 0.0, 1e-10);
}

// Builds the path and returns the PathError's what(), or "" if it was accepted.
std::string refusal(const PathSpec& spec) {
  try {
    Path path(spec);
  } catch (const PathError& e) {
    return e.what();
  }
  return "";
}

// Regression (fuzz_path_csv): a waypoint 1e40 m away overflowed the int node count of the
// arc-length table (undefined behaviour), one 1e6 m away made it allocate 250 million nodes. Both
// are refused before the spline is built, naming the waypoint.
TEST(Path, AWaypointFarBeyondAnyReachIsRefusedNotTabulatedWithoutEnd) {
  PathSpec far = wavySpec();
  far.waypoints_m[3].y() = 1e40;
  EXPECT_EQ(refusal(far), "waypoints_m[3]: is more than 100 m from the base (coordinates in metres?)");
  PathSpec very_far = wavySpec();
  very_far.waypoints_m[2].x() = -1e6;
  EXPECT_EQ(refusal(very_far),
            "waypoints_m[2]: is more than 100 m from the base (coordinates in metres?)");
  // Within reach everywhere, but zigzagging over more than 100 m in all.
  PathSpec long_way;
  for (int k = 0; k < 30; ++k) long_way.waypoints_m.emplace_back(k % 2 ? 4.0 : 0.0, 0.01 * k, 0.0);
  EXPECT_EQ(refusal(long_way), "waypoints_m[25]: the path up to this waypoint is longer than 100 m");
  // The largest path allowed is built.
  PathSpec longest;
  longest.waypoints_m = {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(99.0, 0, 0)};
  EXPECT_NEAR(Path(longest).length(), 99.0, 1e-6);
}

TEST(Path, RefusesUnusableSpecsNamingTheWaypoint) {
  PathSpec one;
  one.waypoints_m = {Eigen::Vector3d(0, 0, 0)};
  EXPECT_EQ(refusal(one), "waypoints_m: a path needs at least 2 waypoints, got 1");
  EXPECT_EQ(refusal(PathSpec{}), "waypoints_m: a path needs at least 2 waypoints, got 0");

  PathSpec nan = wavySpec();
  nan.waypoints_m[2].y() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(refusal(nan), "waypoints_m[2]: coordinate is not a finite number");

  PathSpec inf = wavySpec();
  inf.waypoints_m[4].z() = std::numeric_limits<double>::infinity();
  EXPECT_EQ(refusal(inf), "waypoints_m[4]: coordinate is not a finite number");

  PathSpec duplicate = wavySpec();
  duplicate.waypoints_m[3] = duplicate.waypoints_m[2];
  EXPECT_EQ(refusal(duplicate), "waypoints_m[3]: same point as waypoint 2 (duplicate)");

  PathSpec far_marker = wavySpec();
  far_marker.markers[1].waypoint = 5;
  EXPECT_EQ(refusal(far_marker),
            "markers[1]: marker \"third\" is on waypoint 5, but the path has waypoints 0..4");

  PathSpec twice = wavySpec();
  twice.markers[1].name = "first";
  EXPECT_EQ(refusal(twice), "markers[1]: marker name \"first\" is used twice");

  PathSpec unnamed = wavySpec();
  unnamed.markers[0].name.clear();
  EXPECT_EQ(refusal(unnamed), "markers[0]: marker name is empty");

  PathSpec zero_tangent = wavySpec();
  zero_tangent.start_tangent = Eigen::Vector3d::Zero();
  EXPECT_EQ(refusal(zero_tangent), "start_tangent: must be a finite, non-zero direction");

  PathSpec bad_end = wavySpec();
  bad_end.end_tangent = Eigen::Vector3d(std::nan(""), 0, 0);
  EXPECT_EQ(refusal(bad_end), "end_tangent: must be a finite, non-zero direction");

  // The error's parts are separate for a loader that composes its own message.
  try {
    Path path(duplicate);
    FAIL() << "accepted a duplicate";
  } catch (const PathError& e) {
    EXPECT_EQ(e.where(), "waypoints_m[3]");
    EXPECT_EQ(e.reason(), "same point as waypoint 2 (duplicate)");
  }
}

}  // namespace
}  // namespace cdhm::planning
