#pragma once
// Which CAN node is which part of the arm: the `can` section of the arm file (protocol.md, "What
// the arm file says about the bus"). The arm file's data like ArmModel: plain data and checks, the
// standard library only, no Qt and no I/O. core/io fills it from the file; CanArm and cdhm-armsim
// read it (core/can/bus_map.h adds the traffic a map makes on a bus). The interfaces the buses run
// on at a given moment (the four buses of the paper's arm, or all of them squeezed onto
// virtualcan's can0 and can1) are chosen on the command line: see core/can/interface_spec.h.

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>


namespace cdhm::model {

/// Channels of one potentiometer acquisition board (protocol.md: four counts in its TPDO1).
inline constexpr std::size_t kBoardChannels = 4;
/// The console's own CANopen node id (protocol.md): no node of the arm may have it.
inline constexpr std::uint8_t kConsoleNodeId = 0x7F;

/// One CAN bus of the arm (arm file `can.buses[i]`).
struct BusSpec {
  std::string name;                 ///< the interface it normally runs on, e.g. "can0"
  std::uint32_t bitrate_bit_s = 0;  ///< 10 kbit/s .. 1 Mbit/s
};

/// One EPOS2 drive: a cable motor or the linear actuator (arm file `can.buses[i].drives[k]`).
struct DriveSpec {
  int cable = -1;         ///< 0-based cable index, or kFeed for the linear actuator
  std::uint8_t node = 0;  ///< CANopen node id, 1..127
  int bus = 0;            ///< index into BusMap::buses

  static constexpr int kFeed = -1;
  bool isFeed() const { return cable == kFeed; }
};

/// One potentiometer acquisition board (arm file `can.buses[i].boards[k]`).
struct BoardSpec {
  std::uint8_t node = 0;  ///< CANopen node id, 1..127 (0x41.. on the paper's arm)
  int bus = 0;            ///< index into BusMap::buses
  /// Per channel 1..4 (index 0..3): the sensor it reads as an index into the angle vector
  /// [α1, β1, α2, …] (2·(joint−1) + axis), or -1 for an unused channel.
  std::array<int, kBoardChannels> angle{-1, -1, -1, -1};
};

/// A drive whose ratings this program knows: the upper bounds of 0x6410 sub 1 (continuous) and
/// sub 2 (output current limit).
struct DriveType {
  const char* name;
  std::uint16_t max_continuous_mA;
  std::uint16_t max_output_mA;
};

/// The drive types known here: only those whose ratings a source gives (maxon's EDS of the EPOS2
/// 70/10: 0x6410 sub 1 up to 10 A, sub 2 up to 25 A). Another drive is named with its ratings in
/// the arm file (`rated_current_mA`).
const std::vector<DriveType>& knownDriveTypes();
/// The known type called `name`, or null.
const DriveType* findDriveType(const std::string& name);

/// Settings written to every drive at configuration (arm file `can.drive`).
struct DriveSettings {
  /// The drive model, e.g. "EPOS2 70/10", and its ratings (from knownDriveTypes, or the arm
  /// file's `rated_current_mA` [continuous, output] for a type not known here).
  std::string type;
  std::uint16_t rated_continuous_mA = 0, rated_output_mA = 0;
  /// Before enabling, every drive must be at least this far inside its software limits (a drive
  /// at a limit, e.g. a feed not homed since power-on, faults at the first step). Metres of cable
  /// or feed.
  double enable_margin_m = 0.001;
  double max_following_error_m = 0;         ///< 0x6065, converted to counts per axis
  std::uint16_t continuous_current_mA = 0;  ///< 0x6410 sub 1
  std::uint16_t peak_current_mA = 0;        ///< 0x6410 sub 2
  /// 0x607D of the cable drives, in metres of cable in the drive's own frame (the encoder's zero).
  /// The feed drive's limits are the feed's travel (arm file `feed.travel_m`).
  double cable_software_limit_min_m = 0, cable_software_limit_max_m = 0;
};

/// How the drives take their setpoints (arm file `can.drive_mode`).
enum class DriveMode : std::uint8_t {
  kPosition,      ///< EPOS2 Position Mode (0x6060 = −1): 0x2062 each cycle, applied at the SYNC
  kInterpolated,  ///< Interpolated Position Mode (0x6060 = 7): a PVT point each cycle into the
                  ///< drive's buffer, which it interpolates in its own time
};

/// The whole bus layout of an arm.
struct BusMap {
  DriveMode drive_mode = DriveMode::kPosition;
  std::vector<BusSpec> buses;
  std::vector<DriveSpec> drives;  ///< every cable once and the feed once, in file order
  std::vector<BoardSpec> boards;
  DriveSettings drive;

  /// Index into `drives` of cable `cable` (0-based), or of the feed for DriveSpec::kFeed; -1 if
  /// absent.
  int driveIndex(int cable) const;
};

/// A problem in a bus map: the field (dotted path under `can`, as in the arm file) and the reason.
struct BusMapError {
  std::string field;
  std::string reason;
};

/// Checks a bus map against an arm of `cables` cables and `angles` sensors (2 per joint): every
/// bus named once with a bitrate CAN supports; every cable and the feed driven exactly once; node
/// ids 1..127, unique on their bus (drives and boards together; 0x7F is the console's); every
/// sensor read by exactly one board channel; the drive settings in range. Returns every problem.
std::vector<BusMapError> validateBusMap(const BusMap& map, int cables, int angles);

/// The first board's node id when the drives leave room below it (the paper's 0x41..).
inline constexpr std::uint8_t kFirstBoardNode = 0x41;

/// A bus map for an arm of `joints` joints over `buses` buses named can0.. at `bitrate_bit_s`
/// (`cdhm can-map`): the cables in contiguous blocks, the first buses one more where they do not
/// divide evenly; the feed drive on the last bus; the boards (two joints each) likewise in
/// blocks. Node ids: each drive its cable's number and the feed 3N + 1 where that stays below
/// kFirstBoardNode (up to 21 joints: the paper's arm), else numbered 1.. on each bus in cable
/// order, the feed after them; the boards kFirstBoardNode.. in order. Drive settings left default.
/// Precondition: joints ≥ 1, buses ≥ 1.
BusMap planBusMap(int joints, int buses, std::uint32_t bitrate_bit_s);

}  // namespace cdhm::model
