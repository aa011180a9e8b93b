// CanArm (can_arm.h) in Interpolated Position Mode (the bus map's drive_mode "interpolated"): each
// drive's buffer is cleared and enabled, filled with kIpmLeadPoints points at rest where the drive
// is, and its interpolation enabled (controlword bit 4); from then on write() sends one PVT point
// per drive per cycle, which the drive reaches kIpmLeadPoints cycles later. A drive whose buffer
// runs dry (the console stalled, a frame lost) faults with its EMCY; CanArm latches it as any
// other.

#include <algorithm>
#include <cmath>

#include "core/can/can_arm.h"
#include "core/can/drive_pdo.h"
#include "core/can/epos2_config.h"

namespace cdhm::can {

can::Frame CanArm::pvtPoint(std::size_t i, std::int64_t previous_counts, std::uint8_t dt_ms) const {
  // The velocity at the point: the step since the previous one over its time, in motor rpm.
  const double counts_per_s = static_cast<double>(m_last_sent[i] - previous_counts) / (dt_ms * 1e-3);
  const double rpm = counts_per_s / m_counts_per_rev[i] * 60.0;
  return can::encodePvtRecord(m_nodes[i].node, m_last_sent[i], static_cast<std::int32_t>(std::lround(rpm)), dt_ms);
}

bool CanArm::startInterpolation(std::string& error) {
  const std::size_t n = m_map.drives.size();
  // The buffers cleared (0x60C4 sub 6 = 0), then enabled (= 1). Write-only: no read-back.
  std::vector<std::vector<Sdo>> per_drive(n);
  for (std::size_t i = 0; i < n; ++i)
    for (std::uint32_t v : {0u, 1u}) {
      const can::SdoWrite w{can::epos2_object::kInterpolationBuffer, 6, 1, v};
      per_drive[i].push_back({can::sdoDownload(m_nodes[i].node, w), false, w});
    }
  if (!runSdo(per_drive, error)) return false;
  // The lead: points at rest where each drive is, one period apart.
  const auto dt_ms = static_cast<std::uint8_t>(std::clamp(std::lround(m_period_s * 1000.0), 1L, 255L));
  auto point = [&](std::size_t i) {
    m_last_sent[i] = m_nodes[i].position_counts;
    m_transport->send(m_nodes[i].interface, pvtPoint(i, m_last_sent[i], dt_ms));
    ++m_counters.setpoints;
  };
  for (int k = 0; k < kIpmLeadPoints; ++k)
    for (std::size_t i = 0; i < n; ++i) point(i);
  for (std::size_t i = 0; i < n; ++i)
    m_transport->send(m_nodes[i].interface, can::encodeControlword(m_nodes[i].node, can::ipm::kEnable));
  m_transport->flush();
  ++m_flush_calls;
  // SYNCs at the period, a point each, until every drive says its interpolation is active.
  SteadyClock::time_point next = SteadyClock::now();
  const int max_syncs = std::max(2, static_cast<int>(std::ceil(m_opt.state_change_timeout_s * m_opt.rate_hz)));
  for (int sync = 1;; ++sync) {
    if (!pacedSyncAndCollect(next, "enabling the interpolation (0x1F)", error)) return false;
    int waiting = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const std::uint16_t sw = m_nodes[i].statusword;
      if (can::driveState(sw) == can::DriveState::kFault) {
        error = describe(static_cast<int>(i)) + ": went to Fault enabling its interpolation (statusword " + hex(sw, 4) +
                (m_nodes[i].last_emcy ? ", EMCY " + hex(m_nodes[i].last_emcy, 4) : std::string()) + ")";
        return false;
      }
      waiting += (sw & can::ipm::kActive) == 0;
    }
    for (std::size_t i = 0; i < n; ++i) point(i);
    m_transport->flush();
    ++m_flush_calls;
    if (waiting == 0) return true;
    if (sync >= max_syncs) {
      for (std::size_t i = 0; i < n; ++i)
        if ((m_nodes[i].statusword & can::ipm::kActive) == 0) {
          error = describe(static_cast<int>(i)) + ": its interpolation is not active after " + std::to_string(sync) +
                  " SYNCs (statusword " + hex(m_nodes[i].statusword, 4) + ", bit 12 clear)";
          break;
        }
      return false;
    }
  }
}

}  // namespace cdhm::can
