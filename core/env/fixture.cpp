#include "core/env/fixture.h"

#include <algorithm>
#include <cstdio>

namespace cdhm::env {

Fixture::Fixture(Clearance& clearance, const FixtureSettings& settings) : m_clearance(clearance), m_set(settings) {
  const int n = clearance.arm().angles();
  m_angles = Eigen::VectorXd::Zero(n);
  m_cand_angles = Eigen::VectorXd::Zero(n);
  m_pose.resize(clearance.arm().joints());
  reset(m_angles, 0.0);
}

void Fixture::reset(const Eigen::Ref<const Eigen::VectorXd>& angles_rad, double feed_m) {
  m_angles = angles_rad;
  m_feed = feed_m;
  m_stopped = false;
  m_clearance.compute(m_angles, m_feed, m_pose, m_body, m_clear);
}

void Fixture::candidate(double s, const Eigen::Ref<const Eigen::VectorXd>& want, double want_feed) {
  if (s >= 1.0) {  // exactly what is wanted, not a rounding of it
    m_cand_angles = want;
    m_cand_feed = want_feed;
  } else {
    m_cand_angles = m_angles + s * (want - m_angles);
    m_cand_feed = m_feed + s * (want_feed - m_feed);
  }
  m_clearance.compute(m_cand_angles, m_cand_feed, m_pose, m_cand_body, m_cand_clear);
}

double Fixture::largestMove() const {
  double d = 0;
  for (int p = 0; p < m_body.parts; ++p)
    d = std::max({d, (m_cand_body.capsule[p].a - m_body.capsule[p].a).norm(),
                  (m_cand_body.capsule[p].b - m_body.capsule[p].b).norm()});
  return d;
}

Fixture::Verdict Fixture::admit(const Eigen::Ref<const Eigen::VectorXd>& want, double want_feed, double dt_s) {
  if (want == m_angles && want_feed == m_feed) {
    m_stopped = false;
    return Verdict::kFree;
  }
  // The whole step first; more than max_step_m anywhere on the body: that fraction of it.
  candidate(1.0, want, want_feed);
  double s = 1.0;
  const double move = largestMove();
  if (move > m_set.max_step_m) {
    s = m_set.max_step_m / move;
    candidate(s, want, want_feed);
  }
  Verdict verdict = Verdict::kFree;
  const double now = m_clear.distance_m, next = m_cand_clear.distance_m;
  if (next < now) {
    // Closer, inside the band: slower the less of the band is left.
    const double left = (now - stopDistance()) / m_set.slow_band_m;
    const double allowed = m_set.approach_speed_m_s * dt_s * std::max(left, m_set.min_speed_fraction);
    if (left < 1.0 && now - next > allowed) {
      s *= allowed / (now - next);
      candidate(s, want, want_feed);
      verdict = Verdict::kSlowed;
    }
    if (m_cand_clear.distance_m < stopDistance()) {
      const ClearanceResult& c = m_cand_clear;
      std::snprintf(m_text.data(), m_text.size(), "%s would come within %.1f mm of %s (margin %.0f mm + %.0f mm for tracking)",
                    partName(m_clearance.arm(), c.part).c_str(), c.distance_m * 1e3,
                    m_clearance.environment().solids[static_cast<std::size_t>(c.solid)].name.c_str(),
                    m_set.margin_m * 1e3, m_set.tracking_m * 1e3);
      if (!m_stopped) ++m_stops;  // one stop per approach, however many cycles it is refused
      m_stopped = true;
      return Verdict::kStopped;
    }
  }
  if (verdict == Verdict::kSlowed) ++m_slowed;
  m_stopped = false;
  m_angles = m_cand_angles;
  m_feed = m_cand_feed;
  m_body = m_cand_body;
  m_clear = m_cand_clear;
  return verdict;
}

}  // namespace cdhm::env
