// The emulated drive's Homing Mode (emulated_drive.h): its objects and the homing procedure, as
// the EPOS Firmware Specification describes it and maxon's EDS for the EPOS2 70/10 lists the
// objects (types, defaults): 0x6098 method, 0x6099 speeds (rpm), 0x609A acceleration, 0x607C home
// offset, 0x2080 current threshold (mA), 0x2081 home position, 0x2210 sub 1 encoder pulses (the
// drive's unit for rpm), 0x6078 current actual.
//
// The procedure: toward the stop or switch at the switch-search speed; found when the current
// reaches the threshold (methods −4/−3: the plant holds the motor against the stop, the current
// loop saturates at the output limit) or the limit switch closes (17/18: then back at the
// zero-search speed until it opens again); then 0x607C away from that point at the zero-search
// speed, where the position is set to 0x2081 (statusword bit 12 homing attained, bit 15
// referenced). Methods this emulator does not know (the EDS's default 7 among them) end at once
// with the homing error (bit 13).

#include <cmath>

#include "core/can/emulation/emulated_drive.h"
#include "core/can/epos2_config.h"
#include "core/can/sdo_abort.h"

namespace cdhm::can::emulation {
namespace {
namespace obj = epos2_object;
}  // namespace

std::uint8_t EmulatedDrive::homingObjectSize(std::uint16_t index, std::uint8_t sub) {
  switch (index) {
    case obj::kEncoderPulses:
      return sub == 0 ? 1 : sub == 1 ? 4 : 0;
    case obj::kCurrentActual:
      return sub == 0 ? 2 : 0;
    case obj::kHomeOffset:
    case obj::kHomingAcceleration:
    case obj::kHomePosition:
      return sub == 0 ? 4 : 0;
    case obj::kHomingMethod:
      return sub == 0 ? 1 : 0;
    case obj::kHomingSpeeds:
      return sub == 0 ? 1 : sub <= 2 ? 4 : 0;
    case obj::kHomingCurrentThreshold:
      return sub == 0 ? 2 : 0;
    default:
      return 0;
  }
}

bool EmulatedDrive::readHomingObject(std::uint16_t index, std::uint8_t sub, std::uint32_t& value) const {
  switch (index) {
    case obj::kEncoderPulses:
      value = sub == 0 ? 1 : m_encoder_pulses;  // sub 2..4 (sensor type, offset, polarity) not emulated
      return true;
    case obj::kCurrentActual:
      value = static_cast<std::uint16_t>(currentActual());
      return true;
    case obj::kHomeOffset:
      value = static_cast<std::uint32_t>(m_homing.offset);
      return true;
    case obj::kHomingAcceleration:
      value = m_homing.acceleration_rpm_s;
      return true;
    case obj::kHomePosition:
      value = static_cast<std::uint32_t>(m_homing.home_position);
      return true;
    case obj::kHomingMethod:
      value = static_cast<std::uint8_t>(m_homing.method);
      return true;
    case obj::kHomingSpeeds:
      value = sub == 0 ? 2 : sub == 1 ? m_homing.speed_rpm : m_homing.zero_speed_rpm;
      return true;
    case obj::kHomingCurrentThreshold:
      value = m_homing.current_threshold_mA;
      return true;
    default:
      return false;
  }
}

bool EmulatedDrive::writeHomingObject(std::uint16_t index, std::uint8_t sub, std::uint32_t value, std::uint32_t& abort) {
  abort = 0;
  if (sub == 0 && (index == obj::kEncoderPulses || index == obj::kHomingSpeeds)) {
    abort = sdo_abort::kReadOnly;
    return true;
  }
  switch (index) {
    case obj::kEncoderPulses:
      if (value < 16 || value > 2500000) abort = value < 16 ? sdo_abort::kValueTooLow : sdo_abort::kValueTooHigh;
      else m_encoder_pulses = value;
      return true;
    case obj::kCurrentActual:
      abort = sdo_abort::kReadOnly;
      return true;
    case obj::kHomeOffset:
      m_homing.offset = static_cast<std::int32_t>(value);
      return true;
    case obj::kHomingAcceleration:
      m_homing.acceleration_rpm_s = value;
      return true;
    case obj::kHomePosition:
      m_homing.home_position = static_cast<std::int32_t>(value);
      return true;
    case obj::kHomingMethod:
      m_homing.method = static_cast<std::int8_t>(value & 0xFF);
      return true;
    case obj::kHomingSpeeds:
      (sub == 1 ? m_homing.speed_rpm : m_homing.zero_speed_rpm) = value;
      return true;
    case obj::kHomingCurrentThreshold:
      m_homing.current_threshold_mA = static_cast<std::uint16_t>(value);
      return true;
    default:
      return false;
  }
}

void EmulatedDrive::startHoming() {
  const std::int8_t m = m_homing.method;
  m_homed = false;
  m_homing.demand = m_actual;
  m_homing.phase = (m == -4 || m == -3 || m == 17 || m == 18) ? Homing::Phase::kSearch : Homing::Phase::kError;
}

void EmulatedDrive::homingStep(double dt_s) {
  using P = Homing::Phase;
  const std::int8_t m = m_homing.method;
  const double dir = (m == -4 || m == 17) ? -1.0 : 1.0;  // toward the stop or switch
  const bool by_current = m == -4 || m == -3;
  const std::uint8_t switch_bit = dir < 0 ? 0x01 : 0x02;
  auto moveToward = [&](double target, std::uint32_t rpm) {
    const double step = countsPerSecond(rpm) * dt_s;
    const double d = target - m_homing.demand;
    m_homing.demand = std::abs(d) <= step ? target : m_homing.demand + (d > 0 ? step : -step);
  };
  switch (m_homing.phase) {
    case P::kSearch:
      if (by_current ? currentActual() >= m_homing.current_threshold_mA : (m_switches & switch_bit) != 0) {
        m_homing.demand = m_actual;  // found here: the motor stops where it is
        if (by_current) {
          m_homing.target = static_cast<std::int32_t>(m_actual - dir * m_homing.offset);
          m_homing.phase = P::kZero;
        } else {
          m_homing.phase = P::kRelease;
        }
      } else {
        m_homing.demand += dir * countsPerSecond(m_homing.speed_rpm) * dt_s;
      }
      break;
    case P::kRelease:  // back off the switch until it opens: that edge is the home point
      if ((m_switches & switch_bit) == 0) {
        m_homing.demand = m_actual;
        m_homing.target = static_cast<std::int32_t>(m_actual - dir * m_homing.offset);
        m_homing.phase = P::kZero;
      } else {
        m_homing.demand -= dir * countsPerSecond(m_homing.zero_speed_rpm) * dt_s;
      }
      break;
    case P::kZero:
      moveToward(m_homing.target, m_homing.zero_speed_rpm);
      if (m_homing.demand == m_homing.target && std::abs(static_cast<long long>(m_actual) - m_homing.target) <= 10) {
        // The zero position: the actual position becomes 0x2081.
        m_offset += static_cast<std::int64_t>(m_homing.home_position) - m_actual;
        m_actual = m_homing.home_position;
        m_homing.demand = m_homing.home_position;
        m_homed = true;
        m_homing.phase = P::kDone;
      }
      break;
    default:
      return;
  }
  m_demand = static_cast<std::int32_t>(std::llround(m_homing.demand));
}

}  // namespace cdhm::can::emulation
