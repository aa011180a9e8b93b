#pragma once
// The Arm over CAN (architecture.md, protocol.md): the console as CANopen master of the EPOS2
// drives and the potentiometer boards. connect() checks the bus load, resets every node's
// communication and waits for its boot-up, configures every drive by SDO and reads every object
// back, starts the nodes and enables the drives without a jump. Then each control cycle is: read()
// sends SYNC on every interface and collects the cycle's feedback (a bounded wait), write() sends
// every setpoint before the next SYNC, rate- and range-limited once more on the way out.
//
// Watchdogs, all in cycles of the loop: a node's feedback missing for 3 cycles, its heartbeat for
// 250 ms (ceil(0.25 s · rate) cycles), a boot-up mid-run, any EMCY, a bus event (bus-off, write
// error, disconnect): the first one is latched as the reading's fault (the control cycle then holds
// every axis) with the node, the bus and the cause; later ones are recorded as events.
// Malformed, unexpected, late and duplicated frames are rejected and counted.

#include <array>
#include <memory>
#include <string>
#include <vector>

#include "core/can/bus_map.h"
#include "core/can/cia402.h"
#include "core/can/can_arm_factory.h"
#include "core/can/epos2_config.h"
#include "core/can/frame_transport.h"
#include "core/can/sdo.h"
#include "core/hw/arm.h"

namespace cdhm::can {

struct CanArmOptions {
  double rate_hz = 100;                ///< the SYNC rate: the control loop's
  double max_bus_load = kMaxBusLoad;   ///< refused above this on any interface
  /// read() waits at most this part of a period for the cycle's feedback (the rest is for the
  /// controller and the setpoints, which take well under 1 ms).
  double feedback_wait_fraction = 0.8;
  int missed_cycles_fault = 3;        ///< consecutive cycles without a node's feedback → fault
  double heartbeat_timeout_s = 0.25;  ///< a node's heartbeat silent this long → fault
  double response_timeout_s = 0.5;    ///< SDO answers, boot-ups and each SYNC's feedback in connect()
  /// How long each step of the enable sequence may take, polled once per SYNC: a real drive
  /// passes through transient states on the way.
  double state_change_timeout_s = 1.0;
  /// Home the feed at connect when it needs it: the arm file gives it a homing method
  /// (feed.homing) and its drive says it is not referenced to home (statusword bit 15 clear: not
  /// homed since power-on). Homing retracts the feed to its stop, so it is the operator's call:
  /// without it, such a connect is refused with the reason. A feed homed before is not homed again.
  bool home_feed = false;
};

/// What CanArm knows about one node.
struct CanNodeStatus {
  bool is_drive = true;
  int cable = -1;  ///< drives: 0-based cable, or -1 for the feed
  int board = -1;  ///< boards: index in the bus map
  std::uint8_t node = 0;
  int bus = 0;                 ///< the arm file's bus
  int interface = 0;           ///< the interface it is on
  std::uint64_t feedback = 0;  ///< feedback frames accepted
  std::uint64_t missed = 0;    ///< cycles without feedback
  int missed_in_a_row = 0;
  std::uint64_t rejected = 0;    ///< malformed frames of this node
  std::uint64_t duplicates = 0;  ///< second feedback frames in one cycle
  std::uint64_t late = 0;        ///< feedback that came after its cycle's deadline
  std::uint64_t last_heartbeat_cycle = 0;
  bool heartbeat_lost = false;
  std::uint16_t statusword = 0;
  std::int32_t position_counts = 0;
  std::int16_t current_mA = 0;  ///< drives: current actual (0x6078) of the last feedback
  std::uint16_t last_emcy = 0;  ///< the last EMCY's error code (0: none, or reset)
  std::array<std::uint16_t, 4> adc{};
};

/// How many PVT points each drive's buffer is kept ahead of the one it is executing in
/// Interpolated Position Mode: the setpoints reach the motor this many cycles later, and that many
/// minus two cycles without a point are survived (the drive underflows with fewer than two left).
inline constexpr int kIpmLeadPoints = 5;

/// Totals over every node and interface.
struct CanArmCounters {
  std::uint64_t cycles = 0;  ///< SYNCs sent on each interface since connect() began
  std::uint64_t feedback = 0, missed = 0, rejected = 0, duplicates = 0, late = 0;
  std::uint64_t unexpected = 0;  ///< frames of no node of the map, or of a service not expected
  std::uint64_t emergencies = 0, heartbeats = 0, bus_events = 0;
  std::uint64_t setpoints = 0;  ///< RPDO1 frames sent (the cycles' and those preloaded in connect())
  std::uint64_t limited = 0;    ///< setpoints changed by the output guard (rate or range)
};

/// A fault or a notable event, with the SYNC number (cycle) it was seen at.
struct CanArmEvent {
  std::uint64_t cycle = 0;
  hw::ArmFault fault;
};

class CanArm;
/// The CAN arm of `target` on Qt's CAN bus plugins (QtCanTransport), at `arm`'s control rate.
std::unique_ptr<CanArm> makeCanArm(const model::ArmModel& arm, const can::BusMap& map,
                                   const CanArmTarget& target);

class CanArm : public hw::Arm {
 public:
  /// The arm `arm` with bus map `map` placed by `layout` on `transport`'s interfaces (one per
  /// layout interface, same order). Keeps a reference to `arm` and copies of map and layout.
  CanArm(const model::ArmModel& arm, const can::BusMap& map, const can::BusLayout& layout,
         std::unique_ptr<can::FrameTransport> transport, CanArmOptions options);
  ~CanArm() override;

  bool connect(std::string& error) override;
  /// Ends a run cleanly: every drive disabled (its motor holds), heartbeat monitoring off
  /// (0x1016 sub 1 = 0, so that no drive faults when the console's heartbeat stops), every node
  /// back to pre-operational, then the interfaces closed. Also done by the destructor. Not
  /// real-time.
  void disconnect() override;
  /// @note real-time safe: no allocation (fault texts are formatted into fixed buffers); waits at
  /// most feedback_wait_fraction of a period.
  void read(double t_s, hw::ArmReading& out) override;
  /// @note real-time safe.
  void write(double t_s, const hw::ArmCommand& command) override;
  /// The cables' tension is read from the drives' currents (0x6078 in TPDO1) where the arm file
  /// has motors.current (docs/tension-from-current.md); without it the arm measures none and is
  /// pretensioned beforehand.
  hw::ArmCapabilities capabilities() const override;
  /// How long the tension read from the currents is averaged (first-order low-pass, s): the
  /// drives' current noise down to a fraction of a newton, for a lag the pretension step can bear.
  static constexpr double kTensionFilterS = 0.2;
  /// The transport's traffic log (FrameTransport::startTrafficLog): written by its I/O thread.
  bool startTrafficLog(const std::string& path, std::string& error) override;
  hw::TrafficLogTotals stopTrafficLog() override;
  bool trafficLogFailed() const override;

  /// The worst-case load of every interface at the configured rate (computed in the constructor).
  const std::vector<can::InterfaceLoad>& busLoads() const { return m_loads; }
  /// E.g. "can0 (buses can0, can1): 45.6 % at 100 Hz (up to 153 Hz within 70 %); …".
  std::string busLoadReport() const;
  /// False with the report when some interface would exceed the limit at `rate_hz`.
  static bool checkBusLoad(const can::BusMap& map, const can::BusLayout& layout, double rate_hz,
                           double max_load, std::string& report);
  /// The refusal of a rate checkBusLoad failed at kMaxBusLoad: "the control rate 400 Hz would
  /// load the buses beyond 70 %: <report>".
  static std::string overloadText(double rate_hz, const std::string& report);

  const CanArmCounters& counters() const { return m_counters; }
  const std::vector<CanNodeStatus>& nodes() const { return m_nodes; }
  /// Index into nodes() of node `node` on interface `interface`, or -1.
  int nodeIndex(int interface, std::uint8_t node) const;
  /// Every fault and notable event so far, in order (bounded; the first 256 are kept).
  const std::vector<CanArmEvent>& events() const { return m_events; }
  /// Whether the last connect() homed the feed (CanArmOptions::home_feed).
  bool feedHomed() const { return m_feed_homed; }
  /// "feed drive 37 on can3 (interface can1) homed: retracted to its stop, now at 5.0 mm", when it was.
  std::vector<std::string> connectNotes() const override;
  /// The latched fault (none until one).
  const hw::ArmFault& fault() const { return m_fault; }
  std::uint64_t faultCycle() const { return m_fault_cycle; }
  /// SYNCs sent on each interface so far (the cycle number of the last read()).
  std::uint64_t syncCount() const { return m_counters.cycles; }
  /// The previous cycle's time from its last feedback frame received to its last setpoint frame
  /// written to the device, µs (-1 before there is one).
  double lastFeedbackToSetpointUs() const { return m_latency_us; }
  can::FrameTransport& transport() { return *m_transport; }
  /// A short description of node `i` for messages: "drive 5 (cable 5) on can0".
  std::string describe(int i) const;

 private:
  struct Sdo {
    can::SdoRequest request;
    bool read_back = false;
    can::SdoWrite written;
  };
  static can::SteadyClock::time_point after(double s);
  static std::string percent(double fraction);          // "45.5 %"
  static std::string hex(std::uint32_t v, int digits);  // "0x0045"
  void handle(const can::ReceivedFrame& rf, bool in_window);
  void handleFeedback(int i, const can::Frame& f, bool in_window, std::int64_t t_us);
  void raise(hw::ArmFault::Kind kind, int node_index, int interface, const char* fmt, ...);
  void note(hw::ArmFault::Kind kind, int node_index, int interface, const char* fmt, ...);
  void record(const hw::ArmFault& f);
  void drain();
  void sendSync();
  int collect(double timeout_s);  // returns nodes still missing
  bool runSdo(std::vector<std::vector<Sdo>>& per_drive, std::string& error);
  bool waitBootUps(std::string& error);
  bool enableDrives(std::string& error);
  void preloadSetpoints();
  bool syncAndCollect(const char* after, std::string& error);
  // syncAndCollect one control period after `next` (advanced by it): SYNCs at the rate while a
  // drive does something in its own time (homing, starting its interpolation).
  bool pacedSyncAndCollect(SteadyClock::time_point& next, const char* after, std::string& error);
  bool changeState(std::uint16_t cw, can::DriveState target, const char* what, std::string& error);
  bool checkInsideLimits(std::string& error, bool skip_feed) const;
  // Homing of the feed (can_arm_homing.cpp).
  can::Epos2Config driveConfig(std::size_t i) const;
  bool feedNeedsHoming() const;
  bool setFeedMode(std::int8_t mode, std::string& error);
  bool homeFeed(std::string& error);
  // Interpolated Position Mode (can_arm_ipm.cpp).
  bool startInterpolation(std::string& error);
  can::Frame pvtPoint(std::size_t i, std::int64_t previous_counts, std::uint8_t dt_ms) const;
  std::string stateText(int i) const;  // "Switched On (statusword 0x4123)"
  void sendHoldSetpoints();
  std::string missingList() const;
  // Step 5 of read() for the cables: position, current, and the tension the current carries.
  void readCables(hw::ArmReading& out);

  const model::ArmModel& m_arm;
  const can::BusMap m_map;        // copies: the arm owns what it needs
  const can::BusLayout m_layout;
  std::unique_ptr<can::FrameTransport> m_transport;
  CanArmOptions m_opt;
  double m_period_s;
  std::vector<can::InterfaceLoad> m_loads;
  std::vector<CanNodeStatus> m_nodes;
  std::vector<std::string> m_desc;                      // describe(i), computed once
  std::vector<std::array<std::int16_t, 128>> m_lookup;  // per interface: node id → index, -1
  std::vector<double> m_cpm;                            // per node (drives): counts per metre
  std::vector<double> m_tension, m_prev_motor_m;        // per cable: read from the current, filtered
  bool m_tension_primed = false;                        // m_tension and m_prev_motor_m hold a reading
  int m_feed = -1;                                      // the feed's drive (index), or -1
  bool m_feed_homed = false;
  bool m_ipm = false;              // Interpolated Position Mode (the bus map's drive_mode)
  double m_last_write_t_s = -1;    // the last write()'s time, for the PVT points' time
  std::vector<double> m_counts_per_rev;  // per drive: encoder counts per motor revolution
  std::vector<std::int32_t> m_limit_min, m_limit_max, m_step, m_last_sent;  // per node (drives)
  std::vector<bool> m_got;     // per node: feedback this cycle
  std::vector<bool> m_booted;  // connect(): boot-up seen
  int m_expected = 0, m_remaining = 0;
  bool m_running = false;
  std::uint64_t m_heartbeat_timeout_cycles = 25;
  CanArmCounters m_counters;
  hw::ArmFault m_fault;
  std::uint64_t m_fault_cycle = 0;
  std::vector<CanArmEvent> m_events;
  std::int64_t m_last_feedback_us = 0;
  std::uint64_t m_flush_calls = 0;
  std::int64_t m_write_flush_us = 0;  // steady µs when write() flushed its setpoints
  double m_latency_us = -1;
};

}  // namespace cdhm::can
