// The emulated drive's Interpolated Position Mode (emulated_drive.h), after maxon's application
// note "Interpolation Position Mode" for the EPOS2 and the objects of its EDS: 0x60C0 sub mode
// (−1 only), 0x60C4 the buffer (sub 1 maximum size 64, sub 2 actual size, sub 3 organisation 0 =
// FIFO, sub 5 record size 8, sub 6 clear: 0 clears and disables, 1 enables), 0x20C4 sub 1 the
// buffer status (warnings bits 0/1, errors 8/9, bit 14 enabled, bit 15 active), sub 2/3 the
// warning levels, and 0x20C1 the PVT record, by PDO only (64 bits: no expedited SDO carries it).
//
// Each PVT point ends a segment of its time (ms) from the point before; the drive runs a cubic
// Hermite curve through positions and velocities (rpm through 0x2210's encoder pulses), from the
// actual position at rest when bit 4 enables it. With fewer than two points left in the FIFO
// while active the buffer underflows: status bit 8, EMCY 0xFF0C (the code EPOS2 masters decode
// as "interpolated position mode error"; the note names no code), Fault. A point with time 0 ends
// the interpolation without an error.

#include <cmath>

#include "core/can/emcy.h"
#include "core/can/emulation/emulated_drive.h"
#include "core/can/drive_pdo.h"
#include "core/can/epos2_config.h"
#include "core/can/sdo_abort.h"

namespace cdhm::can::emulation {
namespace {
namespace obj = epos2_object;
constexpr std::uint16_t kIpmError = 0xFF0C;
constexpr std::uint8_t kErrDeviceProfile = 0x20;
}  // namespace

bool EmulatedDrive::readIpmObject(std::uint16_t index, std::uint8_t sub, std::uint32_t& value, std::uint8_t& size,
                                  std::uint32_t& abort) const {
  abort = 0;
  switch (index) {
    case obj::kInterpolationSubMode:
      if (sub != 0) abort = sdo_abort::kNoSubindex;
      value = 0xFFFF;
      size = 2;
      return true;
    case obj::kInterpolationRecord:
      abort = sdo_abort::kWriteOnly;
      return true;
    case obj::kInterpolationBuffer:
      size = sub == 1 || sub == 2 ? 4 : sub == 4 ? 2 : 1;
      if (sub > 6) abort = sdo_abort::kNoSubindex;
      else if (sub == 5 || sub == 6) abort = sdo_abort::kWriteOnly;
      value = sub == 0 ? 6 : sub == 1 ? ipm::kBufferSize : sub == 2 || sub == 4 ? static_cast<std::uint32_t>(m_ipm.count) : 0;
      return true;
    case obj::kInterpolationStatus: {
      size = sub == 0 ? 1 : 2;
      if (sub > 3) abort = sdo_abort::kNoSubindex;
      std::uint16_t status = m_ipm.errors;
      if (m_ipm.count < m_ipm.underflow_warning) status |= ipm::kUnderflowWarning;
      if (m_ipm.count > m_ipm.overflow_warning) status |= ipm::kOverflowWarning;
      if (m_ipm.buffer_enabled) status |= ipm::kBufferEnabled;
      if (m_ipm.active) status |= ipm::kIpActive;
      value = sub == 0 ? 3 : sub == 1 ? status : sub == 2 ? m_ipm.underflow_warning : m_ipm.overflow_warning;
      return true;
    }
    default:
      return false;
  }
}

bool EmulatedDrive::writeIpmObject(std::uint16_t index, std::uint8_t sub, std::uint32_t value, std::uint8_t size,
                                   bool size_indicated, std::uint32_t& abort) {
  abort = 0;
  std::uint32_t ignored = 0;
  std::uint8_t object_size = 0;
  if (!readIpmObject(index, sub, ignored, object_size, abort)) return false;
  if (index == obj::kInterpolationRecord) {
    abort = sdo_abort::kLengthMismatch;  // 8 bytes: PDO only here
    return true;
  }
  if (abort == sdo_abort::kNoSubindex) return true;
  abort = 0;
  if (size_indicated && size != object_size) {
    abort = sdo_abort::kLengthMismatch;
    return true;
  }
  if (index == obj::kInterpolationSubMode) {
    if (static_cast<std::int16_t>(value & 0xFFFF) != -1) abort = sdo_abort::kValueRange;
    return true;
  }
  if (index == obj::kInterpolationBuffer) {
    if (sub == 0 || sub == 1 || sub == 2) abort = sdo_abort::kReadOnly;
    else if (sub == 3 && value != 0) abort = sdo_abort::kValueRange;  // FIFO only
    else if (sub == 5 && value != 8) abort = sdo_abort::kValueRange;
    else if (sub == 6 && value > 1) abort = sdo_abort::kValueRange;
    else if (sub == 6) {
      // 0: clear the buffer and disable access; 1: enable it.
      if (value == 0) {
        stopInterpolation();
        m_ipm.count = m_ipm.head = 0;
        m_ipm.errors = 0;
      }
      m_ipm.buffer_enabled = value == 1;
    }
    return true;
  }
  // 0x20C4
  if (sub == 0 || sub == 1) abort = sdo_abort::kReadOnly;
  else if (sub == 2 && value > 63) abort = sdo_abort::kValueRange;
  else if (sub == 3 && (value < 1 || value > 64)) abort = sdo_abort::kValueRange;
  else (sub == 2 ? m_ipm.underflow_warning : m_ipm.overflow_warning) = static_cast<std::uint16_t>(value);
  return true;
}

void EmulatedDrive::pushPvt(const std::array<std::uint8_t, 8>& data, FrameOut& out) {
  if (m_mode != kEpos2InterpolatedMode || !m_ipm.buffer_enabled) return;  // not taken
  if (m_ipm.count == ipm::kBufferSize) {
    interpolationError(ipm::kOverflowError, out);
    return;
  }
  const PvtRecord r = pvtRecordOf(data);
  Ipm::Point& p = m_ipm.fifo[static_cast<std::size_t>((m_ipm.head + m_ipm.count) % ipm::kBufferSize)];
  p.position = r.position_counts;
  p.velocity_cps = countsPerSecond(r.velocity_rpm);
  p.time_s = r.time_ms * 1e-3;
  ++m_ipm.count;
}

void EmulatedDrive::startInterpolation(FrameOut& out) {
  if (!m_ipm.buffer_enabled || m_ipm.count < 2) {
    interpolationError(ipm::kUnderflowError, out);
    return;
  }
  m_ipm.active = true;
  m_ipm.from = {static_cast<double>(m_actual), 0.0, 0.0};
  m_ipm.t_s = 0;
}

void EmulatedDrive::stopInterpolation() {
  if (!m_ipm.active) return;
  m_ipm.active = false;
  m_demand = m_actual;  // holds where it is
}

void EmulatedDrive::interpolationError(std::uint16_t status_bit, FrameOut& out) {
  m_ipm.errors = static_cast<std::uint16_t>(m_ipm.errors | status_bit);
  m_ipm.active = false;
  if (m_state != DriveState::kFault) fault(kIpmError, kErrDeviceProfile, out);  // one EMCY, not one a point
}

void EmulatedDrive::interpolationStep(double dt_s, FrameOut& out) {
  m_ipm.t_s += dt_s;
  // Segments that ended by now: their end point starts the next one.
  while (m_ipm.count > 0 && m_ipm.t_s >= m_ipm.fifo[static_cast<std::size_t>(m_ipm.head)].time_s) {
    const Ipm::Point end = m_ipm.fifo[static_cast<std::size_t>(m_ipm.head)];
    m_ipm.head = (m_ipm.head + 1) % ipm::kBufferSize;
    --m_ipm.count;
    if (end.time_s <= 0) {  // the end of the trajectory
      m_demand = static_cast<std::int32_t>(std::llround(end.position));
      m_ipm.active = false;
      return;
    }
    m_ipm.t_s -= end.time_s;
    m_ipm.from = end;
    if (m_ipm.count < 2) {
      m_demand = static_cast<std::int32_t>(std::llround(end.position));
      interpolationError(ipm::kUnderflowError, out);
      return;
    }
  }
  if (m_ipm.count == 0) return;
  // Cubic Hermite from `from` to the head over its time.
  const Ipm::Point& a = m_ipm.from;
  const Ipm::Point& b = m_ipm.fifo[static_cast<std::size_t>(m_ipm.head)];
  const double T = b.time_s, s = m_ipm.t_s / T;
  const double h00 = 2 * s * s * s - 3 * s * s + 1, h10 = s * s * s - 2 * s * s + s, h01 = -2 * s * s * s + 3 * s * s,
               h11 = s * s * s - s * s;
  const double p = h00 * a.position + h10 * T * a.velocity_cps + h01 * b.position + h11 * T * b.velocity_cps;
  const std::int32_t demand = static_cast<std::int32_t>(std::llround(p));
  if (demand < m_limit_min || demand > m_limit_max) {
    fault(emcy_code::kSoftwarePositionLimit, kErrDeviceProfile, out);
    return;
  }
  m_demand = demand;
}

}  // namespace cdhm::can::emulation
