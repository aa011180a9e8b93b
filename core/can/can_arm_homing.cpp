// CanArm (can_arm.h): what each drive is configured with, and the feed's homing at connect. The
// feed's encoder is incremental: after power-on its count says where it was then, not where the
// feed is; the EPOS2 says so in statusword bit 15 (position referenced to home, EPOS Firmware
// Specification) until it is homed. Homing uses the drive's own Homing Mode (0x6060 = 6) with
// the method, speeds and offset of the arm file's feed.homing; afterwards the drive is back in
// Position Mode at its home position, without a jump.

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/can/can_arm.h"
#include "core/can/cia402.h"
#include "core/can/drive_pdo.h"
#include "core/can/epos2_config.h"

namespace cdhm::can {

namespace {
constexpr std::uint16_t kReferencedToHome = 0x8000;  // statusword bit 15
constexpr std::uint32_t kMaxProfileVelocityLimit = 25000;  // 0x607F's high limit in maxon's EDS
}  // namespace

can::Epos2Config CanArm::driveConfig(std::size_t i) const {
  const bool feed = static_cast<int>(i) == m_feed;
  can::Epos2Config c;
  c.max_following_error_counts = static_cast<std::uint32_t>(std::llround(m_map.drive.max_following_error_m * m_cpm[i]));
  c.continuous_current_limit_mA = m_map.drive.continuous_current_mA;
  c.output_current_limit_mA = m_map.drive.peak_current_mA;
  c.min_position_counts = m_limit_min[i];
  c.max_position_counts = m_limit_max[i];
  const double cpr = m_counts_per_rev[i];
  c.encoder_pulses = static_cast<std::uint32_t>(std::llround(cpr / 4.0));
  // The drive's own limits a quarter above what the console's output guard lets through (the
  // arm file's speed, reached within one cycle): they catch a runaway, never clip a step.
  const double v = feed ? m_arm.feed.max_speed_m_s : m_arm.motors.max_speed_m_s;
  c.max_profile_velocity_rpm = std::min(kMaxProfileVelocityLimit, can::motorRpm(1.25 * v, m_cpm[i], cpr));
  c.max_acceleration_rpm_s = can::motorRpm(1.25 * v * m_opt.rate_hz, m_cpm[i], cpr);
  c.interpolated = m_ipm;
  const model::FeedHoming& h = m_arm.feed.homing;
  if (feed && h.enabled()) {
    c.has_homing = true;
    c.homing.method = static_cast<std::int8_t>(h.method);
    c.homing.speed_rpm = can::motorRpm(h.speed_m_s, m_cpm[i], cpr);
    c.homing.zero_speed_rpm = can::motorRpm(h.zero_speed_m_s, m_cpm[i], cpr);
    c.homing.acceleration_rpm_s = can::motorRpm(h.accel_m_s2, m_cpm[i], cpr);
    c.homing.offset_counts = static_cast<std::int32_t>(std::llround(h.offset_m * m_cpm[i]));
    c.homing.home_position_counts = static_cast<std::int32_t>(std::llround(m_arm.feed.homePositionM() * m_cpm[i]));
    c.homing.current_threshold_mA = static_cast<std::uint16_t>(std::llround(h.current_threshold_mA));
  }
  return c;
}

std::vector<std::string> CanArm::connectNotes() const {
  if (!m_feed_homed) return {};
  char where[64];
  std::snprintf(where, sizeof where, ", now at %.1f mm", 1000.0 * m_arm.feed.homePositionM());
  return {describe(m_feed) + " homed: it went to its " + (m_arm.feed.homing.byCurrent() ? "stop" : "limit switch") + where};
}

bool CanArm::feedNeedsHoming() const {
  return m_feed >= 0 && m_arm.feed.homing.enabled() &&
         (m_nodes[static_cast<std::size_t>(m_feed)].statusword & kReferencedToHome) == 0;
}

bool CanArm::setFeedMode(std::int8_t mode, std::string& error) {
  std::vector<std::vector<Sdo>> per_drive(m_map.drives.size());
  const can::SdoWrite w{can::epos2_object::kModesOfOperation, 0, 1, static_cast<std::uint8_t>(mode)};
  const std::uint8_t node = m_nodes[static_cast<std::size_t>(m_feed)].node;
  per_drive[static_cast<std::size_t>(m_feed)] = {{can::sdoDownload(node, w), false, w},
                                                 {can::sdoUpload(node, w.index, w.subindex), true, w}};
  return runSdo(per_drive, error);
}

bool CanArm::homeFeed(std::string& error) {
  const std::size_t f = static_cast<std::size_t>(m_feed);
  const model::FeedHoming& h = m_arm.feed.homing;
  auto send = [&](std::uint16_t cw) {
    preloadSetpoints();
    m_transport->send(m_nodes[f].interface, can::encodeControlword(m_nodes[f].node, cw));
    m_transport->flush();
    ++m_flush_calls;
  };
  // Start (controlword bit 4 in Operation Enabled), then SYNCs until the drive reports homing
  // attained and target reached. The bound: the whole travel at the search speed and the offset
  // at the zero-search speed, half as long again, and 2 s.
  send(can::homing::kStart);
  const double span = m_arm.feed.travel_max_m - m_arm.feed.travel_min_m;
  const double timeout_s = 1.5 * (span / h.speed_m_s + (h.offset_m + 0.002) / h.zero_speed_m_s) + 2.0;
  const int max_syncs = static_cast<int>(std::ceil(timeout_s * m_opt.rate_hz));
  // The SYNCs at the control rate while the drive homes in its own time: the timeout and the
  // progress in the messages are the drive's seconds.
  SteadyClock::time_point next = SteadyClock::now();
  for (int sync = 1;; ++sync) {
    if (!pacedSyncAndCollect(next, "the start of homing", error)) return false;
    const std::uint16_t sw = m_nodes[f].statusword;
    char where[160];
    std::snprintf(where, sizeof where, " (at %d counts, %.1f mm, after %.2f s; statusword %s, method %d)",
                  m_nodes[f].position_counts, 1000.0 * m_nodes[f].position_counts / m_cpm[f], sync / m_opt.rate_hz,
                  hex(sw, 4).c_str(), static_cast<int>(h.method));
    if (can::driveState(sw) == can::DriveState::kFault) {
      error = describe(m_feed) + " went to Fault while homing" + where +
              (m_nodes[f].last_emcy ? ", EMCY " + hex(m_nodes[f].last_emcy, 4) : std::string());
      return false;
    }
    if (sw & can::homing::kError) {
      error = describe(m_feed) + ": homing error" + where +
              ": the drive could not find its stop or switch with the arm file's feed.homing";
      return false;
    }
    if ((sw & can::homing::kAttained) && (sw & can::homing::kTargetReached)) break;
    if (sync >= max_syncs) {
      send(can::controlword::kEnableOperation);  // stop homing where it is
      char t[32];
      std::snprintf(t, sizeof t, "%.1f s", timeout_s);
      error = describe(m_feed) + ": not homed within " + t + where +
              ": is the stop or switch where feed.homing says, and the current threshold reachable?";
      return false;
    }
    preloadSetpoints();
    m_transport->flush();
    ++m_flush_calls;
  }
  // Back to Position Mode without a jump: homing off, the setpoint applied at a SYNC at the
  // actual (home) position, then the mode.
  send(can::controlword::kEnableOperation);
  if (!syncAndCollect("homing", error)) return false;
  preloadSetpoints();
  m_transport->flush();
  ++m_flush_calls;
  if (!syncAndCollect("homing", error)) return false;
  if (!setFeedMode(m_ipm ? kEpos2InterpolatedMode : kEpos2PositionMode, error)) return false;
  if (!syncAndCollect("homing", error)) return false;
  if ((m_nodes[f].statusword & kReferencedToHome) == 0) {
    error = describe(m_feed) + ": homing attained, but the drive does not say it is referenced (statusword " +
            hex(m_nodes[f].statusword, 4) + ")";
    return false;
  }
  m_feed_homed = true;
  return checkInsideLimits(error, false);
}

}  // namespace cdhm::can
