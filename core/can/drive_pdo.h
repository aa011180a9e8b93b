#pragma once
// The process data of an EPOS2 drive as the console maps it (see epos2_config.h):
//   RPDO1 `200+n#` 4 bytes: position setpoint 0x2062 (I32, encoder counts), applied at the next
//   SYNC; RPDO2 `300+n#` 2 bytes: controlword 0x6040 (U16), applied on receipt; TPDO1 `180+n#`
//   6 bytes: statusword 0x6041 (U16) + position actual 0x6064 (I32, counts), protocol.md's, or 8
//   with current actual 0x6078 (I16, mA: the cable's force, docs/tension-from-current.md) after
//   them, as the console maps it now.
// All little-endian. Encoders do not allocate; decoders take any bytes.

#include <array>
#include <cstdint>

#include "core/can/frame.h"
#include "core/can/result.h"

namespace cdhm::can {

/// A decoded RPDO1: the position setpoint of one drive.
struct PositionSetpoint {
  std::uint8_t node = 0;             ///< drive node id, 1..127
  std::int32_t position_counts = 0;  ///< setpoint, encoder counts (object 0x2062)

  bool operator==(const PositionSetpoint&) const = default;
};

/// A decoded RPDO1 in Interpolated Position Mode: one PVT point of the EPOS2's interpolation
/// data record 0x20C1 (maxon's application note "Interpolation Position Mode"): from the least
/// significant byte, position (I32, counts), velocity (signed 24 bits, rpm), time (U8, ms, the
/// segment's duration up to this point; 0 ends the interpolation).
struct PvtRecord {
  std::uint8_t node = 0;
  std::int32_t position_counts = 0;
  std::int32_t velocity_rpm = 0;  ///< −8388608..8388607
  std::uint8_t time_ms = 0;

  bool operator==(const PvtRecord&) const = default;
};

/// A decoded TPDO1 of a drive: its per-SYNC feedback.
struct DriveFeedback {
  std::uint8_t node = 0;             ///< drive node id, 1..127
  std::uint16_t statusword = 0;      ///< object 0x6041 (see cia402.h)
  std::int32_t position_counts = 0;  ///< position actual value 0x6064, encoder counts
  std::int16_t current_mA = 0;       ///< current actual value 0x6078, mA (8-byte TPDO1)
  bool has_current = false;          ///< the frame carried it (8 bytes)

  bool operator==(const DriveFeedback&) const = default;
};

/// A decoded RPDO2: a controlword for one drive.
struct ControlwordCommand {
  std::uint8_t node = 0;          ///< drive node id, 1..127
  std::uint16_t controlword = 0;  ///< object 0x6040 (see cia402.h)

  bool operator==(const ControlwordCommand&) const = default;
};

/// `200+n#` with the I32 setpoint. Precondition: node 1..127 (masked to 7 bits).
/// @note real-time safe: no allocation, no blocking.
Frame encodePositionSetpoint(std::uint8_t node, std::int32_t position_counts);

/// Decodes an RPDO1 (0x201..0x27F, DLC 4).
Result<PositionSetpoint> decodePositionSetpoint(const Frame& frame);

/// `200+n#` with the 8-byte PVT record; the velocity is clamped to 24 bits.
/// @note real-time safe: no allocation, no blocking.
Frame encodePvtRecord(std::uint8_t node, std::int32_t position_counts, std::int32_t velocity_rpm,
                      std::uint8_t time_ms);
/// Decodes a PVT RPDO1 (0x201..0x27F, DLC 8).
Result<PvtRecord> decodePvtRecord(const Frame& frame);
/// The record of 8 data bytes (as a PDO carries 0x20C1), without the node.
PvtRecord pvtRecordOf(const std::array<std::uint8_t, 8>& data);

/// `180+n#` with statusword and position actual (6 bytes). Precondition: node 1..127 (masked to
/// 7 bits).
Frame encodeDriveFeedback(std::uint8_t node, std::uint16_t statusword, std::int32_t position_counts);
/// The same with current actual after them (8 bytes), as the console maps TPDO1.
Frame encodeDriveFeedbackWithCurrent(std::uint8_t node, std::uint16_t statusword, std::int32_t position_counts,
                                     std::int16_t current_mA);

/// Decodes a drive TPDO1 (0x181..0x1FF, DLC 6, or 8 with the current). A sensor board's TPDO1
/// has 8 bytes too: the caller tells them apart by the node (the bus map).
/// @note real-time safe: no allocation, no blocking.
Result<DriveFeedback> decodeDriveFeedback(const Frame& frame);

/// `300+n#` with the controlword. Precondition: node 1..127 (masked to 7 bits).
Frame encodeControlword(std::uint8_t node, std::uint16_t controlword);

/// Decodes an RPDO2 controlword (0x301..0x37F, DLC 2).
Result<ControlwordCommand> decodeControlword(const Frame& frame);

}  // namespace cdhm::can
