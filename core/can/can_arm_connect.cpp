// CanArm (can_arm.h), its setup and teardown: the target of a connection and the factory, the
// boot-ups, the SDO configuration of every node, the enable sequence, connect and disconnect. The
// cycle (read, write, the watchdogs) is in can_arm.cpp.

#include "core/can/can_arm.h"

#include <QCanBus>
#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <thread>

#include "core/can/can_bus.h"
#include "core/can/can_transport.h"
#include "core/can/cia402.h"
#include "core/can/cob_id.h"
#include "core/can/drive_pdo.h"
#include "core/can/emcy.h"
#include "core/can/epos2_config.h"
#include "core/can/heartbeat.h"
#include "core/can/nmt.h"
#include "core/can/sdo_abort.h"
#include "core/can/sensor_pdo.h"

namespace cdhm::can {

using can::SteadyClock;

bool parseCanArmTarget(const can::BusMap& map, const std::string& spec, double rate_hz,
                       double connect_timeout_s, CanArmTarget& target, std::string& error) {
  target = {};
  target.spec = spec;
  if (!(connect_timeout_s > 0 && connect_timeout_s <= 60)) {
    error = "the connect timeout must be in (0, 60] s";
    return false;
  }
  target.connect_timeout_s = connect_timeout_s;
  if (!can::parseBusLayout(spec, map, target.layout, error)) return false;  // names the spec's part
  if (!CanArm::checkBusLoad(map, target.layout, rate_hz, kMaxBusLoad, target.bus_load_report)) {
    error = "\"" + spec + "\": " + CanArm::overloadText(rate_hz, target.bus_load_report);
    return false;
  }
  const std::vector<can::InterfaceLoad> loads = can::interfaceLoads(map, target.layout, rate_hz, kMaxBusLoad);
  for (std::size_t i = 0; i < loads.size() && i < target.layout.interfaces.size(); ++i) {
    char load[32];
    std::snprintf(load, sizeof load, " %.1f %%", 100.0 * loads[i].load_fraction);
    target.bus_load_summary += (i ? ", " : "") + target.layout.interfaces[i].log_name + load;
  }
  return true;
}

std::unique_ptr<CanArm> makeCanArm(const model::ArmModel& arm, const can::BusMap& map,
                                   const CanArmTarget& target) {
  can::quietCanPluginLogging();
  can::QtCanTransport::Options t;
  t.plugin = target.layout.plugin;
  t.interfaces = target.layout.interfaces;
  t.connect_timeout_s = target.connect_timeout_s;
  t.log_path = target.log_path;
  CanArmOptions o;
  o.rate_hz = arm.controller.rate_hz;
  o.max_bus_load = kMaxBusLoad;
  o.home_feed = target.home_feed;
  return std::make_unique<CanArm>(arm, map, target.layout, std::make_unique<can::QtCanTransport>(t), o);
}

hw::ArmFactory canArmFactory(const BusMap& map, const CanArmTarget& target) {
  return [map, target](const model::ArmModel& arm) -> std::unique_ptr<hw::Arm> { return makeCanArm(arm, map, target); };
}

std::vector<std::string> canPlugins() {
  can::quietCanPluginLogging();
  std::vector<std::string> names;
  for (const QString& p : QCanBus::instance()->plugins()) names.push_back(p.toStdString());
  return names;
}

bool CanArm::startTrafficLog(const std::string& path, std::string& error) {
  return m_transport->startTrafficLog(path, error);
}

hw::TrafficLogTotals CanArm::stopTrafficLog() {
  const TrafficLogTotals t = m_transport->stopTrafficLog();
  return {.lines = t.lines, .tx_frames = t.tx_frames, .rx_frames = t.rx_frames, .failed = t.failed};
}

bool CanArm::trafficLogFailed() const { return m_transport->trafficLogFailed(); }

void CanArm::disconnect() {
  if (!m_transport) return;
  if (m_running) {
    m_running = false;
    // Disable every drive: the leadscrews hold where they are.
    for (std::size_t i = 0; i < m_map.drives.size(); ++i)
      m_transport->send(m_nodes[i].interface,
                        can::encodeControlword(m_nodes[i].node, can::controlword::kShutdown));
    m_transport->flush();
    // No heartbeat monitoring, then pre-operational: nothing faults when the console goes away.
    std::vector<std::vector<Sdo>> off(m_map.drives.size());
    for (std::size_t i = 0; i < m_map.drives.size(); ++i) {
      const can::SdoWrite w{can::epos2_object::kConsumerHeartbeat, 1, 4, 0};
      off[i].push_back({can::sdoDownload(m_nodes[i].node, w), false, w});
    }
    std::string ignored;
    const double timeout = m_opt.response_timeout_s;
    m_opt.response_timeout_s = std::min(timeout, 0.2);
    runSdo(off, ignored);
    m_opt.response_timeout_s = timeout;
    for (const CanNodeStatus& s : m_nodes)
      m_transport->send(s.interface, can::encodeNmt(can::NmtCommand::kEnterPreOperational, s.node));
    m_transport->flush();
    m_transport->setHeartbeat(can::kConsoleNodeId, can::NmtState::kOperational, 0);
  }
  m_transport->close();
}

// ---- connect
// --------------------------------------------------------------------------------------

bool CanArm::waitBootUps(std::string& error) {
  std::fill(m_booted.begin(), m_booted.end(), false);
  // Reset every node's communication: it forgets its PDO setup and answers with a boot-up.
  for (const CanNodeStatus& s : m_nodes)
    m_transport->send(s.interface, can::encodeNmt(can::NmtCommand::kResetCommunication, s.node));
  m_transport->flush();
  ++m_flush_calls;
  const SteadyClock::time_point deadline = after(m_opt.response_timeout_s * 2);
  can::ReceivedFrame rf;
  auto all = [&] {
    return std::all_of(m_booted.begin(), m_booted.end(), [](bool b) { return b; });
  };
  while (!all() && m_transport->receive(rf, deadline)) handle(rf, false);
  if (all()) return true;
  std::string missing;
  int n = 0;
  for (std::size_t i = 0; i < m_nodes.size(); ++i)
    if (!m_booted[i] && n++ < 4)
      missing += (missing.empty() ? "" : ", ") + describe(static_cast<int>(i));
  if (n > 4) missing += " and " + std::to_string(n - 4) + " more";
  char t[32];
  std::snprintf(t, sizeof t, "%.1f s", m_opt.response_timeout_s * 2);
  error = "no boot-up within " + std::string(t) + " after NMT reset communication from " + missing +
          (m_layout.plugin == "virtualcan"
               ? ": is cdhm-armsim running on the same virtual interfaces (and started first, so "
                 "that it hosts the bus)?"
               : ": is it powered and wired, with the node id and the bitrate of the arm file?");
  return false;
}

bool CanArm::runSdo(std::vector<std::vector<Sdo>>& per_drive, std::string& error) {
  const std::size_t n = per_drive.size();
  std::vector<std::size_t> next(n, 0);
  std::vector<SteadyClock::time_point> sent(n);
  auto sendNext = [&](std::size_t d) {
    if (next[d] >= per_drive[d].size()) return;
    const can::Result<can::Frame> f = can::encodeSdoRequest(per_drive[d][next[d]].request);
    if (f.ok()) m_transport->send(m_nodes[d].interface, *f);
    sent[d] = SteadyClock::now();
  };
  for (std::size_t d = 0; d < n; ++d) sendNext(d);
  m_transport->flush();
  ++m_flush_calls;
  can::ReceivedFrame rf;
  while (true) {
    // The oldest outstanding request decides the deadline.
    std::size_t oldest = n;
    for (std::size_t d = 0; d < n; ++d)
      if (next[d] < per_drive[d].size() && (oldest == n || sent[d] < sent[oldest])) oldest = d;
    if (oldest == n) return true;
    const SteadyClock::time_point deadline =
        sent[oldest] + std::chrono::duration_cast<SteadyClock::duration>(
                           std::chrono::duration<double>(m_opt.response_timeout_s));
    if (!m_transport->receive(rf, deadline)) {
      const Sdo& s = per_drive[oldest][next[oldest]];
      error = describe(static_cast<int>(oldest)) + ": no answer to SDO " +
              (s.request.kind == can::SdoRequestKind::kUpload ? "read of " : "write of ") +
              hex(s.request.index, 4) + ":" + hex(s.request.subindex, 2).substr(2);
      return false;
    }
    const can::Result<can::CobId> cob = can::classifyCobId(rf.frame.id);
    const int i = cob.ok() && cob->function == can::Function::kSdoResponse
                      ? nodeIndex(rf.bus, cob->node)
                      : -1;
    if (i < 0 || static_cast<std::size_t>(i) >= n ||
        next[static_cast<std::size_t>(i)] >= per_drive[static_cast<std::size_t>(i)].size()) {
      handle(rf, false);
      continue;
    }
    const std::size_t d = static_cast<std::size_t>(i);
    const Sdo& s = per_drive[d][next[d]];
    const std::string what =
        (s.request.kind == can::SdoRequestKind::kUpload ? "read of " : "write of ") +
        hex(s.request.index, 4) + ":" + hex(s.request.subindex, 2).substr(2);
    const can::Result<can::SdoResponse> r = can::decodeSdoResponse(rf.frame, s.request);
    if (!r.ok()) {
      error = describe(i) + ": SDO " + what + ": " + std::string(r.reason());
      return false;
    }
    if (r->kind == can::SdoResponseKind::kAbort) {
      error = describe(i) + ": SDO " + what +
              (s.request.kind == can::SdoRequestKind::kDownload
                   ? " = " + std::to_string(s.request.value)
                   : "") +
              " refused: abort " + hex(r->abort_code, 8) + " (" +
              std::string(can::sdoAbortMeaning(r->abort_code)) + ")";
      return false;
    }
    if (s.read_back && !can::readBackMatches(s.written, *r)) {
      error = describe(i) + ": " + hex(s.request.index, 4) + ":" +
              hex(s.request.subindex, 2).substr(2) + " reads back " + hex(r->value, 8) +
              " after writing " + hex(s.written.value, 8) +
              ": the drive did not take its configuration";
      return false;
    }
    ++next[d];
    sendNext(d);
    m_transport->flush();
    ++m_flush_calls;
  }
}

void CanArm::preloadSetpoints() {
  // Every setpoint at the actual position, so that a drive that becomes enabled moves nothing.
  // (In Interpolated Position Mode a drive holds until its interpolation starts: nothing to send,
  // and a point sent now would wait in its buffer.)
  for (std::size_t i = 0; i < m_map.drives.size(); ++i) {
    m_last_sent[i] = m_nodes[i].position_counts;
    if (m_ipm) continue;
    m_transport->send(m_nodes[i].interface, can::encodePositionSetpoint(m_nodes[i].node, m_last_sent[i]));
    ++m_counters.setpoints;
  }
}

bool CanArm::syncAndCollect(const char* after, std::string& error) {
  sendSync();
  if (collect(m_opt.response_timeout_s) == 0) return true;
  error = "no feedback after " + std::string(after) + " from " + missingList();
  return false;
}

bool CanArm::pacedSyncAndCollect(SteadyClock::time_point& next, const char* after, std::string& error) {
  next += std::chrono::duration_cast<SteadyClock::duration>(std::chrono::duration<double>(m_period_s));
  std::this_thread::sleep_until(next);
  return syncAndCollect(after, error);
}

std::string CanArm::stateText(int i) const {
  const std::uint16_t sw = m_nodes[static_cast<std::size_t>(i)].statusword;
  return std::string(can::driveStateName(can::driveState(sw))) + " (statusword " + hex(sw, 4) + ")";
}

bool CanArm::changeState(std::uint16_t cw, can::DriveState target, const char* what, std::string& error) {
  // The controlword once (RPDO2, applied on receipt), then SYNCs until every drive reports the
  // target: a real drive passes through transient states on the way (an EPOS2's Refresh and
  // Measure Init read as Switched On). The setpoints stay preloaded at the actual positions.
  preloadSetpoints();
  for (std::size_t i = 0; i < m_map.drives.size(); ++i)
    m_transport->send(m_nodes[i].interface, can::encodeControlword(m_nodes[i].node, cw));
  m_transport->flush();
  ++m_flush_calls;
  const int max_syncs = std::max(1, static_cast<int>(std::ceil(m_opt.state_change_timeout_s * m_opt.rate_hz - 1e-9)));
  for (int sync = 1;; ++sync) {
    if (!syncAndCollect(what, error)) return false;
    int waiting = 0;
    for (std::size_t i = 0; i < m_map.drives.size(); ++i) {
      const can::DriveState st = can::driveState(m_nodes[i].statusword);
      if (st == target) continue;
      // Fault is where a fault reset starts from; any other step that ends there failed.
      if (st == can::DriveState::kFault && cw != can::controlword::kFaultReset) {
        error = describe(static_cast<int>(i)) + ": went to Fault during " + what + ": " + stateText(static_cast<int>(i)) +
                (m_nodes[i].last_emcy ? ", EMCY " + hex(m_nodes[i].last_emcy, 4) : std::string());
        return false;
      }
      ++waiting;
    }
    if (waiting == 0) return true;
    if (sync >= max_syncs) {
      std::string who;
      int n = 0;
      for (std::size_t i = 0; i < m_map.drives.size(); ++i)
        if (can::driveState(m_nodes[i].statusword) != target && n++ < 3)
          who += (who.empty() ? "" : "; ") + describe(static_cast<int>(i)) + " is in " + stateText(static_cast<int>(i));
      if (n > 3) who += "; and " + std::to_string(n - 3) + " more";
      char t[48];
      std::snprintf(t, sizeof t, "%d SYNCs (%.2f s)", sync, sync / m_opt.rate_hz);
      error = std::string("after ") + what + ", expected " + std::string(can::driveStateName(target)) + " within " + t +
              ": " + who;
      return false;
    }
    preloadSetpoints();
    m_transport->flush();
    ++m_flush_calls;
  }
}

bool CanArm::checkInsideLimits(std::string& error, bool skip_feed) const {
  // An EPOS2 enabled outside its software limits faults at once (0xFF09), and one at a limit at
  // its first step outward; refuse before that, naming the drive and where it is.
  for (std::size_t i = 0; i < m_map.drives.size(); ++i) {
    if (skip_feed && static_cast<int>(i) == m_feed) continue;
    const std::int32_t p = m_nodes[i].position_counts;
    const std::int64_t margin = std::llround(m_map.drive.enable_margin_m * m_cpm[i]);
    if (p >= m_limit_min[i] + margin && p <= m_limit_max[i] - margin) continue;
    const bool outside = p < m_limit_min[i] || p > m_limit_max[i];
    char where[200];
    std::snprintf(where, sizeof where, " is at %d counts (%.3f mm), %s its software limits [%d, %d] counts", p,
                  1000.0 * p / m_cpm[i], outside ? "outside" : "within the enable margin of", m_limit_min[i],
                  m_limit_max[i]);
    char margin_text[64];
    std::snprintf(margin_text, sizeof margin_text, " (%.1f mm)", 1000.0 * m_map.drive.enable_margin_m);
    error = describe(static_cast<int>(i)) + where + (outside ? std::string() : margin_text) +
            ": refused before enabling (it would fault at once). " +
            (static_cast<int>(i) == m_feed && m_arm.feed.homing.enabled()
                 ? "Home the feed (connect with homing), or move it inside by hand, and connect again."
                 : "Move it inside by hand and connect again.");
    return false;
  }
  return true;
}

bool CanArm::enableDrives(std::string& error) {
  // One SYNC: every node answers, and the actual positions are known.
  if (!syncAndCollect("NMT start", error)) return false;
  // A feed not homed since power-on: its counts say nothing (an incremental encoder).
  const bool home = feedNeedsHoming();
  if (home && !m_opt.home_feed) {
    error = describe(m_feed) +
            " has not been homed since power-on (statusword " + hex(m_nodes[static_cast<std::size_t>(m_feed)].statusword, 4) +
            ", bit 15 clear): its position is not known. Connect with homing (cdhm-console --home-feed, "
            "cdhm run --home-feed, or \"Home the feed\" in the Connect dialog): the feed then retracts to its stop.";
    return false;
  }
  if (!checkInsideLimits(error, home)) return false;
  if (home && !setFeedMode(kEpos2HomingMode, error)) return false;
  // Drives in Fault: fault reset (0x00, then the rising edge 0x80). Drives in Quick Stop Active
  // (what a drive whose 0x6007 says quick stop does on a lost heartbeat): disable voltage, which is
  // the way out of it (a shutdown is not).
  bool any_fault = false, any_quick_stop = false;
  for (std::size_t i = 0; i < m_map.drives.size(); ++i) {
    any_fault |= can::driveState(m_nodes[i].statusword) == can::DriveState::kFault;
    any_quick_stop |= can::driveState(m_nodes[i].statusword) == can::DriveState::kQuickStopActive;
  }
  if (any_fault || any_quick_stop) {
    preloadSetpoints();
    for (std::size_t i = 0; i < m_map.drives.size(); ++i)
      m_transport->send(m_nodes[i].interface, can::encodeControlword(m_nodes[i].node, can::controlword::kDisableVoltage));
    m_transport->flush();
    ++m_flush_calls;
    if (!syncAndCollect("disable voltage", error)) return false;
  }
  if (any_fault) {
    const char* what = "fault reset (0x80)";
    if (!changeState(can::controlword::kFaultReset, can::DriveState::kSwitchOnDisabled, what, error)) {
      for (std::size_t i = 0; i < m_map.drives.size(); ++i)
        if (can::driveState(m_nodes[i].statusword) == can::DriveState::kFault)
          error = describe(static_cast<int>(i)) + " stays in Fault after a fault reset (statusword " +
                  hex(m_nodes[i].statusword, 4) + "): its cause persists";
      return false;
    }
  }
  // Shutdown → switch on → enable operation, each with the setpoints preloaded at the actual
  // positions so that enabling moves nothing.
  return changeState(can::controlword::kShutdown, can::DriveState::kReadyToSwitchOn, "shutdown (0x06)", error) &&
         changeState(can::controlword::kSwitchOn, can::DriveState::kSwitchedOn, "switch on (0x07)", error) &&
         changeState(can::controlword::kEnableOperation, can::DriveState::kOperationEnabled,
                     "enable operation (0x0F)", error) &&
         (!home || homeFeed(error)) && (!m_ipm || startInterpolation(error));
}

bool CanArm::connect(std::string& error) {
  if (m_running) return true;
  // A new connection starts without the last one's fault (it was latched for that connection);
  // the counters and the events go on.
  m_fault = {};
  m_fault_cycle = 0;
  m_feed_homed = false;
  m_last_write_t_s = -1;
  for (CanNodeStatus& s : m_nodes) {
    s.missed_in_a_row = 0;
    s.heartbeat_lost = false;
    s.last_emcy = 0;
  }
  if (m_transport->busCount() != static_cast<int>(m_layout.interfaces.size())) {
    error = "the transport has " + std::to_string(m_transport->busCount()) +
            " interfaces, the layout " + std::to_string(m_layout.interfaces.size());
    return false;
  }
  // The bus budget first: nothing is sent at a rate the buses cannot carry.
  std::string report;
  if (!checkBusLoad(m_map, m_layout, m_opt.rate_hz, m_opt.max_bus_load, report)) {
    char rate[32];
    std::snprintf(rate, sizeof rate, "%.0f Hz", m_opt.rate_hz);
    error = std::string("refused: the control rate ") + rate + " exceeds " +
            percent(m_opt.max_bus_load) + " worst-case bus load on some interface: " + report +
            ". Lower the rate or spread the buses over more interfaces.";
    return false;
  }
  if (!m_transport->open(error)) return false;
  m_transport->setHeartbeat(can::kConsoleNodeId, can::NmtState::kOperational,
                            can::kConsoleHeartbeatPeriodS);
  drain();
  if (!waitBootUps(error)) return false;

  // Configure every drive, then read every object back.
  std::vector<std::vector<Sdo>> per_drive(m_map.drives.size());
  for (std::size_t i = 0; i < m_map.drives.size(); ++i) {
    const can::Result<std::vector<can::SdoWrite>> writes =
        can::epos2Configuration(m_nodes[i].node, driveConfig(i));
    if (!writes.ok()) {
      error = describe(static_cast<int>(i)) +
              ": cannot build its configuration: " + std::string(writes.reason());
      return false;
    }
    for (const can::SdoWrite& w : *writes)
      per_drive[i].push_back({can::sdoDownload(m_nodes[i].node, w), false, w});
    for (const can::SdoWrite& w : can::finalObjectValues(*writes))
      per_drive[i].push_back({can::sdoUpload(m_nodes[i].node, w.index, w.subindex), true, w});
  }
  if (!runSdo(per_drive, error)) return false;

  // Start every node, then enable the drives without a jump.
  for (const CanNodeStatus& s : m_nodes)
    m_transport->send(s.interface, can::encodeNmt(can::NmtCommand::kStart, s.node));
  m_transport->flush();
  ++m_flush_calls;
  if (!enableDrives(error)) return false;
  for (CanNodeStatus& s : m_nodes) {
    s.last_heartbeat_cycle = std::max(s.last_heartbeat_cycle, m_counters.cycles);
    s.missed_in_a_row = 0;
  }
  m_running = true;
  m_tension_primed = false;  // the first reading starts the tensions' filter
  return true;
}

}  // namespace cdhm::can

