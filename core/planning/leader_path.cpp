#include "core/planning/leader_path.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace cdhm::planning {
namespace {

// Below this curvature (rad/m) a piece is a straight line.
constexpr double kStraight_per_m = 1e-12;
// Consecutive waypoints of a saved leader are at least this far apart (path_check.h's minimum).
constexpr double kMinSpacing_m = 0.001;

}  // namespace

LeaderPath::LeaderPath(const model::ArmModel& arm, int capacity) : m_arm(arm), m_capacity(capacity) {
  if (capacity < arm.joints() + 2)
    throw std::invalid_argument("LeaderPath: capacity " + std::to_string(capacity) + " is below the " +
                                std::to_string(arm.joints() + 2) + " pieces of the backbone");
  m_pieces.reserve(static_cast<std::size_t>(capacity));
  m_pose.resize(arm.joints());
  reset(Eigen::VectorXd::Zero(arm.angles()), arm.feed.travel_min_m);
}

int LeaderPath::capacityFor(const model::ArmModel& arm) {
  // Growth is at most the feed stroke plus what the body's arc gains over its chords (0.3 % at
  // the curvature limit): 2 % of the body and 10 mm more cover it, plus the open piece and the
  // pieces a cut leaves.
  const double stroke = arm.feed.travel_max_m - arm.feed.travel_min_m;
  const double body = arm.joints() * arm.geometry.linkPitch();
  return arm.joints() + 6 + static_cast<int>(std::ceil((1.02 * stroke + 0.02 * body + 0.01) / kPieceLength_m));
}

void LeaderPath::reset(const Eigen::Ref<const Eigen::VectorXd>& angles_rad, double feed_m) {
  model::forwardKinematics(m_arm, angles_rad, feed_m, m_pose);
  const int n = m_arm.joints();
  const double pitch = m_arm.geometry.linkPitch();
  const double distal = m_arm.geometry.disk_height_m + m_arm.geometry.tube_length_m;
  m_start_x_m = m_pose.joint_center[0].x();
  m_pieces.clear();
  // Along link i from joint i's centre: to joint i + 1's centre, or for link N to the distal end.
  for (int i = 1; i <= n; ++i) {
    Piece g;
    g.s0 = (i - 1) * pitch;
    g.p0 = m_pose.joint_center[static_cast<std::size_t>(i - 1)];
    g.R0 = m_pose.link_rotation[static_cast<std::size_t>(i)];
    m_pieces.push_back(g);
  }
  m_backbone_s_m = (n - 1) * pitch + distal;
  m_end_s_m = m_backbone_s_m;
  m_yaw = m_pitch = 0.0;
  updateEnd();
}

void LeaderPath::evaluate(const Eigen::Vector3d& p0, const Eigen::Matrix3d& R0, double yaw, double pitch,
                          double sigma, Eigen::Vector3d& p, Eigen::Vector3d& t, Eigen::Matrix3d* R) {
  const double kappa = std::hypot(yaw, pitch);
  if (kappa < kStraight_per_m) {
    t = R0.col(0);
    p = p0 + sigma * t;
    if (R) *R = R0;
    return;
  }
  // A circular arc toward b = (0, yaw, pitch)/κ in the piece's frame, turning about n = x × b.
  const double by = yaw / kappa, bz = pitch / kappa;
  const double phi = kappa * sigma;
  const double half = std::sin(0.5 * phi);
  const double lateral = 2.0 * half * half / kappa;  // (1 − cos φ)/κ without cancellation
  p = p0 + R0 * Eigen::Vector3d(std::sin(phi) / kappa, by * lateral, bz * lateral);
  t = R0 * Eigen::Vector3d(std::cos(phi), by * std::sin(phi), bz * std::sin(phi));
  if (R) *R = R0 * Eigen::AngleAxisd(phi, Eigen::Vector3d(0.0, -bz, by)).toRotationMatrix();
}

double LeaderPath::pieceEnd(int k) const {
  return k + 1 < pieces() ? m_pieces[static_cast<std::size_t>(k + 1)].s0 : m_end_s_m;
}

int LeaderPath::pieceAt(double s) const {
  // The last piece starting at or before s.
  const auto it = std::upper_bound(m_pieces.begin(), m_pieces.end(), s,
                                   [](double v, const Piece& g) { return v < g.s0; });
  return std::max(0, static_cast<int>(it - m_pieces.begin()) - 1);
}

void LeaderPath::updateEnd() {
  if (m_pieces.empty()) {
    m_end_p = Eigen::Vector3d(m_start_x_m, 0.0, 0.0);
    m_end_R.setIdentity();
    return;
  }
  const Piece& g = m_pieces.back();
  Eigen::Vector3d t;
  evaluate(g.p0, g.R0, g.yaw, g.pitch, m_end_s_m - g.s0, m_end_p, t, &m_end_R);
}

void LeaderPath::setHeading(double yaw_rad_per_m, double pitch_rad_per_m) {
  m_yaw = yaw_rad_per_m;
  m_pitch = pitch_rad_per_m;
  // The open piece takes the new heading (re-bent over at most kPieceLength_m).
  if (!m_pieces.empty() && m_pieces.back().grown && m_end_s_m - m_pieces.back().s0 < kPieceLength_m) {
    m_pieces.back().yaw = m_yaw;
    m_pieces.back().pitch = m_pitch;
    updateEnd();
  }
}

bool LeaderPath::extendTo(double s_m) {
  if (!(s_m > m_end_s_m)) return true;
  // Room left in the open piece, then whole pieces.
  const bool open = !m_pieces.empty() && m_pieces.back().grown && m_end_s_m - m_pieces.back().s0 < kPieceLength_m;
  const double room = open ? m_pieces.back().s0 + kPieceLength_m - m_end_s_m : 0.0;
  const double rest = s_m - m_end_s_m - room;
  const int needed = rest > 0.0 ? static_cast<int>(std::ceil(rest / kPieceLength_m)) : 0;
  if (pieces() + needed > m_capacity) return false;
  if (open) {
    m_end_s_m = std::min(s_m, m_pieces.back().s0 + kPieceLength_m);
    updateEnd();
  }
  while (m_end_s_m < s_m) {
    Piece g;
    g.s0 = m_end_s_m;
    g.p0 = m_end_p;
    g.R0 = m_end_R;
    g.yaw = m_yaw;
    g.pitch = m_pitch;
    g.grown = true;
    m_pieces.push_back(g);  // within the reserved capacity: no allocation
    m_end_s_m = std::min(s_m, g.s0 + kPieceLength_m);
    updateEnd();
  }
  return true;
}

void LeaderPath::truncate(double s_m) {
  if (s_m >= m_end_s_m) return;
  if (s_m <= 0.0) {
    m_pieces.clear();
    m_end_s_m = 0.0;
    updateEnd();
    return;
  }
  int k = pieceAt(s_m);
  if (k > 0 && s_m <= m_pieces[static_cast<std::size_t>(k)].s0) --k;  // no piece of zero length
  m_pieces.resize(static_cast<std::size_t>(k + 1));
  m_end_s_m = s_m;
  // A grown piece cut short is open again: the continuation follows its heading until the next.
  if (m_pieces.back().grown) {
    m_yaw = m_pieces.back().yaw;
    m_pitch = m_pieces.back().pitch;
  }
  updateEnd();
}

void LeaderPath::pointAndTangent(double s_m, Eigen::Vector3d& point_m, Eigen::Vector3d& tangent) const {
  if (s_m < 0.0) {
    point_m = Eigen::Vector3d(m_start_x_m + s_m, 0.0, 0.0);
    tangent = Eigen::Vector3d::UnitX();
  } else if (s_m >= m_end_s_m || m_pieces.empty()) {
    evaluate(m_end_p, m_end_R, m_yaw, m_pitch, s_m - m_end_s_m, point_m, tangent, nullptr);
  } else {
    const Piece& g = m_pieces[static_cast<std::size_t>(pieceAt(s_m))];
    evaluate(g.p0, g.R0, g.yaw, g.pitch, s_m - g.s0, point_m, tangent, nullptr);
  }
}

Eigen::Vector3d LeaderPath::point(double s_m) const {
  Eigen::Vector3d p, t;
  pointAndTangent(s_m, p, t);
  return p;
}

double LeaderPath::distanceOnPiece(const Piece& g, double a, double b, const Eigen::Vector3d& q) {
  const Eigen::Vector3d local = g.R0.transpose() * (q - g.p0);
  const double kappa = std::hypot(g.yaw, g.pitch);
  if (kappa < kStraight_per_m) {
    const double x = std::clamp(local.x(), a, b);
    return (local - Eigen::Vector3d(x, 0.0, 0.0)).norm();
  }
  // In the arc's plane (u along the start tangent, w toward the centre of curvature at (0, r)),
  // the nearest point of the circle is at the angle of q about the centre; on the arc, that angle
  // clamped, or an end.
  const double by = g.yaw / kappa, bz = g.pitch / kappa, r = 1.0 / kappa;
  const double u = local.x(), w = by * local.y() + bz * local.z(), h = -bz * local.y() + by * local.z();
  const auto at = [&](double phi) {
    const double du = u - r * std::sin(phi), dw = w - r * (1.0 - std::cos(phi));
    return std::sqrt(du * du + dw * dw + h * h);
  };
  const double phi_q = std::clamp(std::atan2(u, r - w), kappa * a, kappa * b);
  return std::min({at(phi_q), at(kappa * a), at(kappa * b)});
}

double LeaderPath::distanceTo(const Eigen::Vector3d& point_m, double s_begin_m, double s_end_m) const {
  if (s_end_m < s_begin_m) std::swap(s_begin_m, s_end_m);
  double best = std::numeric_limits<double>::infinity();
  // The feed axis behind s = 0.
  if (s_begin_m < 0.0) {
    Piece axis;
    axis.p0 = Eigen::Vector3d(m_start_x_m, 0.0, 0.0);
    best = std::min(best, distanceOnPiece(axis, s_begin_m, std::min(s_end_m, 0.0), point_m));
  }
  // The pieces in the window.
  if (!m_pieces.empty() && s_end_m >= 0.0 && s_begin_m < m_end_s_m) {
    for (int k = pieceAt(std::max(s_begin_m, 0.0)); k < pieces(); ++k) {
      const Piece& g = m_pieces[static_cast<std::size_t>(k)];
      if (g.s0 > s_end_m) break;
      const double a = std::max(s_begin_m, g.s0) - g.s0, b = std::min(s_end_m, pieceEnd(k)) - g.s0;
      if (b >= a) best = std::min(best, distanceOnPiece(g, a, b, point_m));
    }
  }
  // The continuation beyond the end.
  if (s_end_m > m_end_s_m) {
    Piece tail;
    tail.p0 = m_end_p;
    tail.R0 = m_end_R;
    tail.yaw = m_yaw;
    tail.pitch = m_pitch;
    best = std::min(best, distanceOnPiece(tail, std::max(s_begin_m - m_end_s_m, 0.0), s_end_m - m_end_s_m, point_m));
  }
  return best;
}

std::vector<Eigen::Vector3d> LeaderPath::polyline(double step_m) const {
  std::vector<Eigen::Vector3d> out;
  if (!(step_m > 0.0)) return out;
  for (double s = 0.0; s < m_end_s_m - 0.5 * step_m; s += step_m) out.push_back(point(s));
  out.push_back(point(m_end_s_m));
  return out;
}

PathSpec LeaderPath::toPathSpec(double step_m) const {
  PathSpec spec;
  const double step = std::max(step_m, 2.0 * kMinSpacing_m);
  for (double s = 0.0; s < m_end_s_m - kMinSpacing_m; s += step) spec.waypoints_m.push_back(point(s));
  if (spec.waypoints_m.empty()) spec.waypoints_m.push_back(point(0.0));
  spec.waypoints_m.push_back(point(m_end_s_m));
  Eigen::Vector3d p, t;
  pointAndTangent(0.0, p, t);
  spec.start_tangent = t;
  pointAndTangent(m_end_s_m, p, t);
  spec.end_tangent = t;
  return spec;
}

}  // namespace cdhm::planning
