#pragma once
// The leader of live steering (follow the leader, shared/design/environment.md "Steering live"): the
// tip's path so far, grown at the tip as the feed advances under the operator's curvature command,
// kept while the feed goes back (the body retraces it), and cut at the tip when feeding in resumes.
//
// Shape. s = 0 is joint 1's centre when steering began, on the feed axis at x = x₀; s < 0 is the
// feed axis behind it (as for a planned path, path.h). From s = 0 the leader starts as the arm's
// backbone at that moment: straight pieces from joint centre to joint centre along each link, then
// from joint N's centre to the distal end P_{N+1}; an arm that was not straight has corners there,
// which the chain (tip_following_planner.h) reproduces exactly. Beyond that the leader grows in
// pieces of constant curvature at most kPieceLength_m long, each a circular arc in its own frame:
// yaw turns toward the frame's +y, pitch toward its +z (the senses of α and β, kinematics.md), and
// the frame turns with the tangent without twisting. The frame at the end is the tip frame the
// operator steers in; it starts as link N's frame R_N. Beyond the end the leader continues along
// the present heading (the arc the next growth will follow), so a plan a little past the end sees
// what growth would give and a new heading reaches the setpoints at once.
//
// The last grown piece stays open until it is kPieceLength_m long: a new heading re-bends it (at
// most 1 mm, which moves its end by ½·Δκ·(1 mm)², micrometres at the curvature limit), so the
// number of pieces is bounded by the length grown, not by how often the heading changes.
//
// Storage. All pieces live in a vector reserved once (the capacity given); growing, cutting,
// resetting and every query then allocate nothing (@note real-time safe), except toPathSpec and
// polyline, which build new vectors for saving and drawing.

#include <Eigen/Core>
#include <vector>

#include "core/model/arm_model.h"
#include "core/model/kinematics.h"
#include "core/planning/curve.h"
#include "core/planning/path_spec.h"

namespace cdhm::planning {

class LeaderPath : public Curve {
 public:
  /// Longest grown piece, in m.
  static constexpr double kPieceLength_m = 0.001;

  /// A leader of `capacity` pieces (capacityFor gives enough for any run of `arm`), reset to the
  /// straight arm at feed `arm.feed.travel_min_m`. Throws std::invalid_argument for a capacity
  /// below joints + 2.
  LeaderPath(const model::ArmModel& arm, int capacity);
  /// Pieces for the whole feed stroke of `arm` grown at the curvature limit, plus the backbone.
  static int capacityFor(const model::ArmModel& arm);

  /// Restarts the leader as the backbone of `angles_rad` at feed `feed_m` (see above); the heading
  /// becomes straight. @note real-time safe: no allocation.
  void reset(const Eigen::Ref<const Eigen::VectorXd>& angles_rad, double feed_m);

  /// The curvature the leader grows with from its end on, in rad per metre of arc: yaw toward the
  /// end frame's +y, pitch toward its +z. An open piece shorter than kPieceLength_m takes it too.
  void setHeading(double yaw_rad_per_m, double pitch_rad_per_m);
  double headingYaw() const { return m_yaw; }
  double headingPitch() const { return m_pitch; }

  /// Grows the end to arc length `s_m` along the heading (nothing when `s_m` ≤ length()). False,
  /// and nothing grown, when the pieces needed exceed the capacity.
  bool extendTo(double s_m);
  /// Drops the leader beyond `s_m` (0 ≤ s_m; nothing when s_m ≥ length()).
  void truncate(double s_m);

  /// x₀: joint 1's centre on the feed axis when the leader was reset, in m.
  double startX() const { return m_start_x_m; }
  /// Arc length of the end, in m.
  double length() const { return m_end_s_m; }
  /// Arc length where growth began (the backbone's distal end), in m.
  double grownFrom() const { return m_backbone_s_m; }
  /// Position and frame of the end (x: the tangent), in B.
  const Eigen::Vector3d& endPoint() const { return m_end_p; }
  const Eigen::Matrix3d& endFrame() const { return m_end_R; }
  int pieces() const { return static_cast<int>(m_pieces.size()); }
  int capacity() const { return m_capacity; }

  Eigen::Vector3d point(double s_m) const override;
  void pointAndTangent(double s_m, Eigen::Vector3d& point_m, Eigen::Vector3d& tangent) const override;
  /// Distance from `point_m` to the leader within [s_begin_m, s_end_m] (either side may reach into
  /// the feed axis or the continuation), exact on every piece. @note real-time safe.
  double distanceTo(const Eigen::Vector3d& point_m, double s_begin_m, double s_end_m) const;

  /// The point `sigma_m` along an arc of curvature (yaw, pitch) that leaves `p0` in frame `R0` (as
  /// the leader grows: yaw toward R0's +y, pitch toward its +z). For drawing where the tip heads.
  static Eigen::Vector3d arcPoint(const Eigen::Vector3d& p0, const Eigen::Matrix3d& R0, double yaw_rad_per_m,
                                  double pitch_rad_per_m, double sigma_m) {
    Eigen::Vector3d p, t;
    evaluate(p0, R0, yaw_rad_per_m, pitch_rad_per_m, sigma_m, p, t, nullptr);
    return p;
  }

  /// The leader from s = 0 to its end as a path (waypoints every `step_m`, the last at the end; the
  /// start and end tangents the leader's), for a path file. Allocates.
  PathSpec toPathSpec(double step_m) const;
  /// Points every `step_m` from s = 0 to the end (both included), for drawing. Allocates.
  std::vector<Eigen::Vector3d> polyline(double step_m) const;

 private:
  struct Piece {
    double s0 = 0;                                     // arc length where it starts
    Eigen::Vector3d p0 = Eigen::Vector3d::Zero();      // its start, in B
    Eigen::Matrix3d R0 = Eigen::Matrix3d::Identity();  // its frame there (x: the tangent)
    double yaw = 0, pitch = 0;                         // its curvature, rad/m
    bool grown = false;                                // false: a backbone piece
  };
  // Point, tangent (and frame when R is given) at σ along a piece of curvature (yaw, pitch).
  static void evaluate(const Eigen::Vector3d& p0, const Eigen::Matrix3d& R0, double yaw, double pitch,
                       double sigma, Eigen::Vector3d& p, Eigen::Vector3d& t, Eigen::Matrix3d* R);
  // The distance from q to a piece between σ = a and σ = b.
  static double distanceOnPiece(const Piece& g, double a, double b, const Eigen::Vector3d& q);
  // The piece holding arc length s (0 ≤ s < length()).
  int pieceAt(double s) const;
  double pieceEnd(int k) const;
  void updateEnd();

  const model::ArmModel& m_arm;
  int m_capacity = 0;
  std::vector<Piece> m_pieces;
  model::ArmPose m_pose;
  double m_start_x_m = 0;
  double m_backbone_s_m = 0;
  double m_end_s_m = 0;
  Eigen::Vector3d m_end_p = Eigen::Vector3d::Zero();
  Eigen::Matrix3d m_end_R = Eigen::Matrix3d::Identity();
  double m_yaw = 0, m_pitch = 0;
};

}  // namespace cdhm::planning
