#pragma once
// A potentiometer acquisition board as a CANopen-style node (protocol.md, "Sensor boards"), for the
// simulated arm and the tests: boot-up after power-on, NMT, heartbeat every 100 ms from power-on,
// TPDO1 `180+s#` with the four channels' ADC counts on every SYNC while operational, and a minimal
// SDO server (0x1000 device type, 0x1017 heartbeat period; anything else is refused).

#include <array>
#include <cstdint>

#include "core/can/emulation/emulated_drive.h"
#include "core/can/sensor_pdo.h"

namespace cdhm::can::emulation {

class EmulatedSensorBoard {
 public:
  /// A board with node id `node` (1..127), powered off.
  explicit EmulatedSensorBoard(std::uint8_t node);

  /// Power-on or reboot: pre-operational, heartbeat 100 ms; sends the boot-up message.
  void powerOn(std::int64_t now_us, FrameOut& out);
  void powerOff() { m_powered = false; }
  bool powered() const { return m_powered; }

  /// One frame from the bus (NMT, SYNC, its SDO requests; anything else is ignored).
  void receive(const Frame& frame, std::int64_t now_us, FrameOut& out);
  /// The heartbeat producer. Call every few ms.
  void tick(std::int64_t now_us, FrameOut& out);

  /// The ADC counts the next SYNC reports, channels 1..4; set by the plant before a SYNC.
  void setCounts(const std::array<std::uint16_t, kSensorChannels>& counts) { m_counts = counts; }

  std::uint8_t node() const { return m_node; }
  NmtState nmtState() const { return m_nmt; }

 private:
  std::uint8_t m_node;
  bool m_powered = false;
  NmtState m_nmt = NmtState::kBootUp;
  std::uint16_t m_producer_ms = 100;
  std::int64_t m_next_heartbeat_us = 0;
  std::array<std::uint16_t, kSensorChannels> m_counts{};
};

}  // namespace cdhm::can::emulation
