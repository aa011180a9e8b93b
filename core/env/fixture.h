#pragma once
// The virtual fixture (docs/environments.md): between every motion source and the controller, the
// configuration the arm is sent toward (joint targets and feed) is admitted step by step so that
// the body never comes within the environment's margin of a solid. Each cycle the admitted
// configuration moves toward the wanted one by at most max_step_m at any point of the body (so
// the clearance checked at each admitted configuration bounds the swept body's); inside
// slow_band_m above the margin, the body approaches a solid at most at approach_speed_m_s times the
// fraction of the band left (never below min_speed_fraction of it),
// and refused at the margin (a stop, with the part, the solid and the distance): the arm is then
// held under control at the last admitted configuration. A step that does not bring it closer is
// always admitted: the operator may back away.

#include <Eigen/Core>
#include <array>
#include <cstdint>

#include "core/env/clearance.h"

namespace cdhm::env {

struct FixtureSettings {
  double margin_m = 0.02;           ///< the environment's margin_m
  /// Kept beyond the margin for the arm's tracking of its targets: the fixture admits targets, and
  /// the measured body follows them within the controller's dead zone and the sensors' noise
  /// (±1.5 mm at the left post of cluttered-cell, 1.3 m from joint 1, on the simulated arm).
  double tracking_m = 0.003;
  double slow_band_m = 0.03;         ///< above the margin, approach slows in proportion to what is left
  double max_step_m = 0.005;         ///< the most any point of the body moves in one cycle
  double approach_speed_m_s = 0.05;  ///< the fastest approach at the top of the band
  double min_speed_fraction = 0.1;   ///< of approach_speed_m_s, at the margin itself (it is still reached)
};

class Fixture {
 public:
  enum class Verdict { kFree, kSlowed, kStopped };

  /// Uses `clearance` (not owned; the same thread calls both).
  Fixture(Clearance& clearance, const FixtureSettings& settings);

  /// The configuration the arm is at: admission starts from here (at Start and after a stop).
  void reset(const Eigen::Ref<const Eigen::VectorXd>& angles_rad, double feed_m);
  /// One cycle toward (angles, feed): sets angles()/feed() to what is admitted. kStopped leaves them
  /// where they were and fills stopText(); stops() counts each approach refused once, however many
  /// cycles it goes on being asked for. @note real-time safe (Clearance::compute's terms).
  Verdict admit(const Eigen::Ref<const Eigen::VectorXd>& want_angles_rad, double want_feed_m, double dt_s);

  const Eigen::VectorXd& angles() const { return m_angles; }
  double feed() const { return m_feed; }
  /// The clearance of the admitted configuration.
  const ClearanceResult& clearance() const { return m_clear; }
  /// "link 7 would come within 22.9 mm of elbow (margin 20 mm + 3 mm for tracking)": the last stop's reason.
  const char* stopText() const { return m_text.data(); }
  std::uint64_t stops() const { return m_stops; }
  /// The last admission was refused: the arm is held at the margin.
  bool holding() const { return m_stopped; }
  std::uint64_t slowedCycles() const { return m_slowed; }
  const FixtureSettings& settings() const { return m_set; }
  /// Where admission stops: margin_m + tracking_m.
  double stopDistance() const { return m_set.margin_m + m_set.tracking_m; }

 private:
  // The configuration a fraction s of the way to the wanted one, its body and clearance.
  void candidate(double s, const Eigen::Ref<const Eigen::VectorXd>& want, double want_feed);
  double largestMove() const;  // of any capsule end between the admitted body and the candidate's
  Clearance& m_clearance;
  FixtureSettings m_set;
  Eigen::VectorXd m_angles, m_cand_angles;
  double m_feed = 0, m_cand_feed = 0;
  model::ArmPose m_pose;
  ArmBody m_body, m_cand_body;
  ClearanceResult m_clear, m_cand_clear;
  std::array<char, 160> m_text{};
  std::uint64_t m_stops = 0, m_slowed = 0;
  bool m_stopped = false;  // the last admission was refused
};

}  // namespace cdhm::env
