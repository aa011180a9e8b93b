#include "core/planning/path.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>

namespace cdhm::planning {

namespace {

// Longest arc-length interval of the table, and the fewest intervals per spline segment.
constexpr double kMaxNodeSpacing_m = 0.004;
constexpr int kMinNodesPerSegment = 4;

// 5-point Gauss–Legendre nodes and weights on [−1, 1].
constexpr std::array<double, 5> kGaussX = {-0.9061798459386640, -0.5384693101056831, 0.0,
                                           0.5384693101056831, 0.9061798459386640};
constexpr std::array<double, 5> kGaussW = {0.2369268850561891, 0.4786286704993665,
                                           0.5688888888888889, 0.4786286704993665,
                                           0.2369268850561891};

}  // namespace

Path::Path(PathSpec spec) : m_spec(std::move(spec)) {
  if (const auto problem = findPathSpecProblem(m_spec)) throwPathSpecProblem(*problem);
  buildSpline();
  buildArcTable();
  // Markers sit on waypoints, whose arc lengths are table nodes.
  m_markers.reserve(m_spec.markers.size());
  for (const MarkerSpec& m : m_spec.markers)
    m_markers.push_back(
        Marker{m.name, m.waypoint, m_waypoint_s_m[m.waypoint], m_spec.waypoints_m[m.waypoint]});
}

void Path::buildSpline() {
  const std::vector<Eigen::Vector3d>& q = m_spec.waypoints_m;
  const int n = static_cast<int>(q.size()) - 1;  // segments
  std::vector<double> h(n), u(n + 1, 0.0);
  for (int k = 0; k < n; ++k) {
    h[k] = (q[k + 1] - q[k]).norm();
    u[k + 1] = u[k] + h[k];
  }
  // Second derivatives M_k at the knots: a tridiagonal system a·M_{k−1} + b·M_k + c·M_{k+1} = r.
  std::vector<double> a(n + 1, 0.0), b(n + 1, 0.0), c(n + 1, 0.0);
  std::vector<Eigen::Vector3d> r(n + 1, Eigen::Vector3d::Zero());
  for (int k = 1; k < n; ++k) {
    a[k] = h[k - 1];
    b[k] = 2.0 * (h[k - 1] + h[k]);
    c[k] = h[k];
    r[k] = 6.0 * ((q[k + 1] - q[k]) / h[k] - (q[k] - q[k - 1]) / h[k - 1]);
  }
  // Start: clamped to the unit tangent (|dS/du| ≈ 1 in the chord parameter) or natural (M_0 = 0).
  if (m_spec.start_tangent) {
    b[0] = 2.0 * h[0];
    c[0] = h[0];
    r[0] = 6.0 * ((q[1] - q[0]) / h[0] - m_spec.start_tangent->normalized());
  } else {
    b[0] = 1.0;
  }
  // End likewise.
  if (m_spec.end_tangent) {
    a[n] = h[n - 1];
    b[n] = 2.0 * h[n - 1];
    r[n] = 6.0 * (m_spec.end_tangent->normalized() - (q[n] - q[n - 1]) / h[n - 1]);
  } else {
    b[n] = 1.0;
  }
  // Thomas algorithm (the matrix is diagonally dominant).
  for (int k = 1; k <= n; ++k) {
    const double w = a[k] / b[k - 1];
    b[k] -= w * c[k - 1];
    r[k] -= w * r[k - 1];
  }
  std::vector<Eigen::Vector3d> M(n + 1);
  M[n] = r[n] / b[n];
  for (int k = n - 1; k >= 0; --k) M[k] = (r[k] - c[k] * M[k + 1]) / b[k];
  // Power-form coefficients of every segment.
  m_segments.resize(n);
  for (int k = 0; k < n; ++k) {
    Segment& g = m_segments[k];
    g.c0 = q[k];
    g.c1 = (q[k + 1] - q[k]) / h[k] - h[k] * (2.0 * M[k] + M[k + 1]) / 6.0;
    g.c2 = 0.5 * M[k];
    g.c3 = (M[k + 1] - M[k]) / (6.0 * h[k]);
    g.u0 = u[k];
    g.u1 = u[k + 1];
  }
}

void Path::buildArcTable() {
  const int n = static_cast<int>(m_segments.size());
  m_waypoint_s_m.assign(n + 1, 0.0);
  m_nodes.clear();
  double s = 0.0;
  // Nodes evenly spaced in u inside every segment; arc length by Gauss–Legendre quadrature.
  for (int k = 0; k < n; ++k) {
    const Segment& g = m_segments[k];
    const int m = std::max(kMinNodesPerSegment,
                           static_cast<int>(std::ceil((g.u1 - g.u0) / kMaxNodeSpacing_m)));
    const double du = (g.u1 - g.u0) / m;
    m_waypoint_s_m[k] = s;
    for (int j = 0; j < m; ++j) {
      const double ua = g.u0 + j * du;
      const double speed = firstDerivative(g, ua).norm();
      if (speed < 1e-6)
        throw PathError("waypoints_m[" + std::to_string(k) + "]",
                        "the spline through this waypoint and the next has a cusp (it stops and "
                        "turns back); move or remove waypoints");
      m_nodes.push_back(Node{s, ua, 1.0 / speed, k});
      double ds = 0.0;
      for (int i = 0; i < 5; ++i)
        ds += kGaussW[i] * firstDerivative(g, ua + 0.5 * du * (kGaussX[i] + 1.0)).norm();
      s += 0.5 * du * ds;
    }
  }
  // The closing node at the last waypoint.
  const Segment& last = m_segments.back();
  const Eigen::Vector3d end_derivative = firstDerivative(last, last.u1);
  m_nodes.push_back(Node{s, last.u1, 1.0 / end_derivative.norm(), n - 1});
  m_length_m = s;
  m_waypoint_s_m[n] = s;
  m_end_point_m = m_spec.waypoints_m.back();
  m_end_tangent = end_derivative.normalized();
  // Buckets of equal arc length, each pointing at the node at or before its start.
  const int buckets = static_cast<int>(m_nodes.size());
  m_bucket_width_m = m_length_m / buckets;
  m_bucket_node.assign(buckets, 0);
  int j = 0;
  for (int b = 0; b < buckets; ++b) {
    while (j + 2 < static_cast<int>(m_nodes.size()) && m_nodes[j + 1].s <= b * m_bucket_width_m)
      ++j;
    m_bucket_node[b] = j;
  }
}

double Path::parameterAt(double s, int& segment) const {
  // The table interval [node j, node j + 1] holding s.
  const int last = static_cast<int>(m_nodes.size()) - 1;
  const int b = std::clamp(static_cast<int>(s / m_bucket_width_m), 0,
                           static_cast<int>(m_bucket_node.size()) - 1);
  int j = m_bucket_node[b];
  while (j + 1 < last && m_nodes[j + 1].s <= s) ++j;
  const Node& n0 = m_nodes[j];
  const Node& n1 = m_nodes[j + 1];
  // Cubic Hermite interpolation of u(s) with du/ds at both ends.
  const double ds = n1.s - n0.s;
  const double t = std::clamp((s - n0.s) / ds, 0.0, 1.0);
  const double t2 = t * t, t3 = t2 * t;
  const double u = (2 * t3 - 3 * t2 + 1) * n0.u + (t3 - 2 * t2 + t) * ds * n0.du_ds +
                   (-2 * t3 + 3 * t2) * n1.u + (t3 - t2) * ds * n1.du_ds;
  segment = n0.segment;
  const Segment& g = m_segments[segment];
  return std::clamp(u, g.u0, g.u1);
}

Eigen::Vector3d Path::position(const Segment& g, double u) {
  const double t = u - g.u0;
  return g.c0 + t * (g.c1 + t * (g.c2 + t * g.c3));
}

Eigen::Vector3d Path::firstDerivative(const Segment& g, double u) {
  const double t = u - g.u0;
  return g.c1 + t * (2.0 * g.c2 + t * 3.0 * g.c3);
}

Eigen::Vector3d Path::secondDerivative(const Segment& g, double u) {
  const double t = u - g.u0;
  return 2.0 * g.c2 + 6.0 * t * g.c3;
}

Eigen::Vector3d Path::point(double s_m) const {
  if (s_m < 0.0) return m_spec.waypoints_m.front() + s_m * Eigen::Vector3d::UnitX();
  if (s_m > m_length_m) return m_end_point_m + (s_m - m_length_m) * m_end_tangent;
  int k = 0;
  const double u = parameterAt(s_m, k);
  return position(m_segments[k], u);
}

Eigen::Vector3d Path::tangent(double s_m) const {
  if (s_m < 0.0) return Eigen::Vector3d::UnitX();
  if (s_m > m_length_m) return m_end_tangent;
  int k = 0;
  const double u = parameterAt(s_m, k);
  return firstDerivative(m_segments[k], u).normalized();
}

double Path::curvature(double s_m) const {
  if (s_m < 0.0 || s_m > m_length_m) return 0.0;
  int k = 0;
  const double u = parameterAt(s_m, k);
  const Eigen::Vector3d d1 = firstDerivative(m_segments[k], u);
  const Eigen::Vector3d d2 = secondDerivative(m_segments[k], u);
  const double speed = d1.norm();
  return d1.cross(d2).norm() / (speed * speed * speed);
}

void Path::pointAndTangent(double s_m, Eigen::Vector3d& point_m, Eigen::Vector3d& tangent) const {
  if (s_m < 0.0) {
    point_m = m_spec.waypoints_m.front() + s_m * Eigen::Vector3d::UnitX();
    tangent = Eigen::Vector3d::UnitX();
    return;
  }
  if (s_m > m_length_m) {
    point_m = m_end_point_m + (s_m - m_length_m) * m_end_tangent;
    tangent = m_end_tangent;
    return;
  }
  int k = 0;
  const double u = parameterAt(s_m, k);
  point_m = position(m_segments[k], u);
  tangent = firstDerivative(m_segments[k], u).normalized();
}

double Path::closestArcLength(const Eigen::Vector3d& p, double s_begin_m, double s_end_m) const {
  if (s_end_m < s_begin_m) std::swap(s_begin_m, s_end_m);
  // Coarse scan for the nearest sample, then golden-section search around it.
  constexpr double kScanStep_m = 0.002;
  const int steps = std::max(1, static_cast<int>(std::ceil((s_end_m - s_begin_m) / kScanStep_m)));
  const double step = (s_end_m - s_begin_m) / steps;
  int best = 0;
  double best_d2 = (point(s_begin_m) - p).squaredNorm();
  for (int i = 1; i <= steps; ++i) {
    const double d2 = (point(s_begin_m + i * step) - p).squaredNorm();
    if (d2 < best_d2) {
      best_d2 = d2;
      best = i;
    }
  }
  double lo = std::max(s_begin_m, s_begin_m + (best - 1) * step);
  double hi = std::min(s_end_m, s_begin_m + (best + 1) * step);
  constexpr double kGolden = 0.6180339887498949;
  double x1 = hi - kGolden * (hi - lo), x2 = lo + kGolden * (hi - lo);
  double f1 = (point(x1) - p).squaredNorm(), f2 = (point(x2) - p).squaredNorm();
  for (int it = 0; it < 80 && hi - lo > 1e-13; ++it) {
    if (f1 < f2) {
      hi = x2;
      x2 = x1;
      f2 = f1;
      x1 = hi - kGolden * (hi - lo);
      f1 = (point(x1) - p).squaredNorm();
    } else {
      lo = x1;
      x1 = x2;
      f1 = f2;
      x2 = lo + kGolden * (hi - lo);
      f2 = (point(x2) - p).squaredNorm();
    }
  }
  return 0.5 * (lo + hi);
}

double Path::distanceTo(const Eigen::Vector3d& p, double s_begin_m, double s_end_m) const {
  return (point(closestArcLength(p, s_begin_m, s_end_m)) - p).norm();
}

const Marker* Path::marker(const std::string& name) const {
  for (const Marker& m : m_markers)
    if (m.name == name) return &m;
  return nullptr;
}

std::vector<Eigen::Vector3d> Path::polyline(double step_m) const {
  const int n = std::max(1, static_cast<int>(std::ceil(m_length_m / std::max(step_m, 1e-6))));
  std::vector<Eigen::Vector3d> out;
  out.reserve(n + 1);
  for (int i = 0; i <= n; ++i) out.push_back(point(m_length_m * i / n));
  return out;
}

}  // namespace cdhm::planning
