#pragma once
// Every node of an arm's bus map, emulated: the drives and sensor boards wired to a plant (the
// simulated arm in cdhm-armsim, an ideal one in unit tests), with the fault injections that tests
// and demos use. Frames in, frames out, the caller's clock: no Qt, no I/O.
//
// Timing: the plant moves in steps of the console's SYNC. The first SYNC of cycle k (on whichever
// interface comes first) advances the plant to k·period and samples every encoder and sensor; each
// node answers its own interface's SYNC from that sample, then applies the setpoints that arrived
// since the previous SYNC (protocol.md: "applied at the next SYNC").

#include <cstdint>
#include <string>
#include <vector>

#include "core/can/bus_map.h"
#include "core/can/emulation/emulated_drive.h"
#include "core/can/emulation/emulated_sensor_board.h"

namespace cdhm::can::emulation {

/// A frame on an interface, leaving no earlier than `release_us` (delayed frames).
struct BusFrame {
  int bus = 0;  ///< interface index
  Frame frame;
  std::int64_t release_us = 0;
};

/// What the nodes measure and move.
class Plant {
 public:
  virtual ~Plant() = default;
  /// Advances to `t_s` (the SYNC instant) and samples: the encoder of every drive (index as in
  /// BusMap::drives, counts) and every sensor (angle order [α1, β1, …], ADC counts).
  virtual void advanceAndSample(double t_s, std::vector<std::int32_t>& drive_counts,
                                std::vector<std::uint16_t>& sensor_counts) = 0;
  /// Drive `drive`'s motor from now on: servo to `demand_counts`, or hold where it is.
  virtual void actuate(int drive, bool enabled, std::int32_t demand_counts) = 0;
  /// Whether drive `drive`'s motor is held against a stop (its demand beyond the end of travel),
  /// as of the last sample: the drive's current then saturates (homing by current threshold).
  virtual bool blocked(int /*drive*/) const { return false; }
  /// Drive `drive`'s limit switches as of the last sample: bit 0 negative, bit 1 positive.
  virtual std::uint8_t limitSwitches(int /*drive*/) const { return 0; }
  /// The current drive `drive`'s motor draws as of the last sample (mA, positive pulling in):
  /// what its cable's force needs through screw and gear (0x6078 while enabled).
  virtual std::int16_t motorCurrent_mA(int /*drive*/) const { return 0; }
};

/// A fault to inject, triggered at the `at_sync`-th SYNC (1-based) on the node's interface.
struct FaultSpec {
  enum class Kind : std::uint8_t {
    kSilence,    ///< the node sends nothing (PDOs, heartbeats, answers) for `count` SYNCs
    kPowerOff,   ///< the node is off (silent, deaf); back on (boot-up) after `count` SYNCs if > 0
    kReboot,     ///< the node restarts: boot-up mid-run, its configuration lost
    kEmergency,  ///< the drive reports error `code` by EMCY and faults
    kDrop,       ///< the node's answers to `count` SYNCs are lost
    kDelay,      ///< the node's answers to `count` SYNCs leave `delay_ms` late
    kDuplicate,  ///< the node's answers to `count` SYNCs are sent twice
    kCorrupt,    ///< the node's answers to `count` SYNCs are malformed (see `corrupt_range`)
  };
  Kind kind = Kind::kSilence;
  std::uint8_t node = 0;
  int bus = -1;  ///< interface; -1: the only node with that id
  std::int64_t at_sync = 1;
  std::int64_t count = 0;  ///< SYNCs; 0 = for good (silence, power-off), 1 otherwise
  std::uint16_t code = 0;  ///< kEmergency
  int delay_ms = 0;        ///< kDelay
  /// kCorrupt: false → one byte short (wrong DLC); true → an ADC count of 0xFFFF (boards only).
  bool corrupt_range = false;
};

/// Parses a fault of the command line: `KIND,node=N[,at=SYNC][,count=N][,code=0x8611][,ms=20]
/// [,mode=dlc|range][,bus=I]`, KIND one of silence, power-off, reboot, emcy, drop, delay,
/// duplicate, corrupt. Returns false with the reason.
bool parseFaultSpec(const std::string& text, FaultSpec& spec, std::string& error);

class NodeSet {
 public:
  /// The nodes of `map`, bus b on interface `interface_of_bus[b]`, driving `plant`, the console
  /// cycling at `period_s`. Every node starts powered off.
  NodeSet(const BusMap& map, const std::vector<int>& interface_of_bus, Plant& plant,
          double period_s);

  /// Powers every node on (boot-up messages).
  void powerOnAll(std::int64_t now_us, std::vector<BusFrame>& out);
  /// One frame from interface `bus`.
  void receive(int bus, const Frame& frame, std::int64_t now_us, std::vector<BusFrame>& out);
  /// Heartbeats, consumer timeouts, delayed frames due. Call every few ms.
  void tick(std::int64_t now_us, std::vector<BusFrame>& out);

  /// Schedules a fault; false with the reason when it names no node of the map.
  bool addFault(const FaultSpec& spec, std::string& error);

  int driveCount() const { return static_cast<int>(m_drives.size()); }
  int boardCount() const { return static_cast<int>(m_boards.size()); }
  EmulatedDrive& drive(int i) { return m_drives[static_cast<std::size_t>(i)].node; }
  EmulatedSensorBoard& board(int i) { return m_boards[static_cast<std::size_t>(i)].node; }
  /// SYNCs seen on interface `bus` so far.
  std::int64_t syncCount(int bus) const { return m_syncs[static_cast<std::size_t>(bus)]; }
  /// Things worth telling the operator (faults injected, EMCYs sent); taken once.
  std::vector<std::string> takeEvents();

 private:
  struct Slot {
    int bus = 0;                    // interface
    std::int64_t silent_until = 0;  // SYNC count; -1 for good
    std::int64_t off_until = 0;     // power-off: SYNC count to power on again; -1 for good
    std::int64_t answer_fault_until = 0;
    FaultSpec answer_fault;
  };
  struct DriveSlot : Slot {
    EmulatedDrive node;
    explicit DriveSlot(std::uint8_t n) : node(n) {}
  };
  struct BoardSlot : Slot {
    EmulatedSensorBoard node;
    std::array<int, kSensorChannels> angle{};
    explicit BoardSlot(std::uint8_t n) : node(n) {}
  };

  void handleSync(int bus, std::int64_t now_us, std::vector<BusFrame>& out);
  void applyFaults(int bus, std::int64_t sync, std::int64_t now_us, std::vector<BusFrame>& out);
  // Routes what a node sent through its slot's faults.
  void route(Slot& slot, FrameOut& frames, bool answers_to_sync, std::int64_t now_us,
             std::vector<BusFrame>& out);
  void actuateAll();
  void noteEmergencies(std::uint8_t node, const FrameOut& frames);

  const BusMap& m_map;
  Plant& m_plant;
  double m_period_s;
  std::vector<DriveSlot> m_drives;
  std::vector<BoardSlot> m_boards;
  std::vector<std::int64_t> m_syncs;  // per interface
  std::int64_t m_cycle = 0;           // cycles sampled so far
  std::vector<std::int32_t> m_drive_counts;
  std::vector<std::uint16_t> m_sensor_counts;
  std::vector<FaultSpec> m_faults;
  std::vector<BusFrame> m_delayed;
  std::vector<std::string> m_events;
  FrameOut m_scratch;
};

}  // namespace cdhm::can::emulation
