#include "core/can/can_arm.h"

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>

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
#include "core/model/motor_current.h"

namespace cdhm::can {

using can::SteadyClock;

std::string CanArm::percent(double fraction) {
  char b[32];
  std::snprintf(b, sizeof b, "%.1f %%", 100.0 * fraction);
  return b;
}

std::string CanArm::hex(std::uint32_t v, int digits) {
  char b[16];
  std::snprintf(b, sizeof b, "0x%0*X", digits, v);
  return b;
}

// A deadline `s` seconds from now (the waits of the cycle and of connect).
SteadyClock::time_point CanArm::after(double s) {
  return SteadyClock::now() +
         std::chrono::duration_cast<SteadyClock::duration>(std::chrono::duration<double>(s));
}

CanArm::CanArm(const model::ArmModel& arm, const can::BusMap& map, const can::BusLayout& layout,
               std::unique_ptr<can::FrameTransport> transport, CanArmOptions options)
    : m_arm(arm), m_map(map), m_layout(layout), m_transport(std::move(transport)), m_opt(options) {
  m_period_s = 1.0 / m_opt.rate_hz;
  m_ipm = map.drive_mode == can::DriveMode::kInterpolated;
  m_loads = can::interfaceLoads(map, layout, m_opt.rate_hz, m_opt.max_bus_load);
  m_heartbeat_timeout_cycles =
      static_cast<std::uint64_t>(std::ceil(m_opt.heartbeat_timeout_s * m_opt.rate_hz - 1e-9));
  m_lookup.resize(layout.interfaces.size());
  for (auto& l : m_lookup) l.fill(-1);
  // Drives first (in bus-map order), then boards.
  for (const can::DriveSpec& d : map.drives) {
    CanNodeStatus s;
    s.is_drive = true;
    s.cable = d.cable;
    s.node = d.node;
    s.bus = d.bus;
    s.interface = layout.interface_of_bus[static_cast<std::size_t>(d.bus)];
    m_nodes.push_back(s);
    const double cpm = d.isFeed() ? arm.feed.counts_per_m : arm.motors.countsPerMetre();
    const double lo = d.isFeed() ? arm.feed.travel_min_m : map.drive.cable_software_limit_min_m;
    const double hi = d.isFeed() ? arm.feed.travel_max_m : map.drive.cable_software_limit_max_m;
    const double v = d.isFeed() ? arm.feed.max_speed_m_s : arm.motors.max_speed_m_s;
    m_cpm.push_back(cpm);
    if (d.isFeed()) m_feed = static_cast<int>(m_cpm.size()) - 1;
    m_counts_per_rev.push_back(d.isFeed() ? arm.feed.encoder_counts_per_rev : arm.motors.encoder_counts_per_rev);
    m_limit_min.push_back(static_cast<std::int32_t>(std::ceil(lo * cpm)));
    m_limit_max.push_back(static_cast<std::int32_t>(std::floor(hi * cpm)));
    m_step.push_back(
        std::max<std::int32_t>(0, static_cast<std::int32_t>(std::floor(v * m_period_s * cpm))));
  }
  for (std::size_t b = 0; b < map.boards.size(); ++b) {
    CanNodeStatus s;
    s.is_drive = false;
    s.board = static_cast<int>(b);
    s.node = map.boards[b].node;
    s.bus = map.boards[b].bus;
    s.interface = layout.interface_of_bus[static_cast<std::size_t>(s.bus)];
    m_nodes.push_back(s);
  }
  for (std::size_t i = 0; i < m_nodes.size(); ++i)
    m_lookup[static_cast<std::size_t>(m_nodes[i].interface)][m_nodes[i].node] =
        static_cast<std::int16_t>(i);
  m_last_sent.assign(map.drives.size(), 0);
  m_got.assign(m_nodes.size(), false);
  m_tension.assign(static_cast<std::size_t>(arm.cables()), 0.0);
  m_prev_motor_m.assign(static_cast<std::size_t>(arm.cables()), 0.0);
  m_booted.assign(m_nodes.size(), false);
  m_expected = static_cast<int>(m_nodes.size());
  m_events.reserve(256);
  // Every node's description, once: fault texts in the loop are formatted without allocating.
  for (std::size_t i = 0; i < m_nodes.size(); ++i) m_desc.push_back(describe(static_cast<int>(i)));
}

CanArm::~CanArm() { disconnect(); }

int CanArm::nodeIndex(int interface, std::uint8_t node) const {
  if (interface < 0 || interface >= static_cast<int>(m_lookup.size()) || node > 127) return -1;
  return m_lookup[static_cast<std::size_t>(interface)][node];
}

std::string CanArm::describe(int i) const {
  const CanNodeStatus& s = m_nodes[static_cast<std::size_t>(i)];
  std::string who = s.is_drive ? (s.cable < 0 ? "feed drive " + std::to_string(s.node)
                                              : "drive " + std::to_string(s.node) + " (cable " +
                                                    std::to_string(s.cable + 1) + ")")
                               : "sensor board " + hex(s.node, 2);
  const std::string& bus = m_map.buses[static_cast<std::size_t>(s.bus)].name;
  const std::string& iface = m_layout.interfaces[static_cast<std::size_t>(s.interface)].log_name;
  return who + " on " + bus + (bus == iface ? "" : " (interface " + iface + ")");
}

std::string CanArm::overloadText(double rate_hz, const std::string& report) {
  return "the control rate " + std::to_string(static_cast<int>(rate_hz)) + " Hz would load the buses beyond " +
         std::to_string(static_cast<int>(std::lround(kMaxBusLoad * 100))) + " %: " + report;
}

bool CanArm::checkBusLoad(const can::BusMap& map, const can::BusLayout& layout, double rate_hz,
                          double max_load, std::string& report) {
  const std::vector<can::InterfaceLoad> loads = can::interfaceLoads(map, layout, rate_hz, max_load);
  report.clear();
  bool ok = true;
  char rate[32], best[32];
  std::snprintf(rate, sizeof rate, "%.0f Hz", rate_hz);
  for (std::size_t i = 0; i < loads.size(); ++i) {
    const can::InterfaceSpec& iface = layout.interfaces[i];
    std::string buses;
    for (int b : iface.buses)
      buses += (buses.empty() ? "" : ", ") + map.buses[static_cast<std::size_t>(b)].name;
    std::snprintf(best, sizeof best, "%.0f Hz", loads[i].max_rate_hz);
    report += (report.empty() ? "" : "; ") + iface.log_name + " (" +
              (iface.buses.size() > 1 ? "buses " : "bus ") + buses +
              "): " + percent(loads[i].load_fraction) + " at " + rate + " (up to " + best +
              " within " + percent(max_load) + ")";
    if (loads[i].load_fraction > max_load) ok = false;
  }
  return ok;
}

std::string CanArm::busLoadReport() const {
  std::string r;
  checkBusLoad(m_map, m_layout, m_opt.rate_hz, m_opt.max_bus_load, r);
  return r;
}

// ---- faults and events
// ---------------------------------------------------------------------------

void CanArm::record(const hw::ArmFault& f) {
  if (m_events.size() < m_events.capacity()) m_events.push_back({m_counters.cycles, f});
}

void CanArm::note(hw::ArmFault::Kind kind, int node_index, int interface, const char* fmt, ...) {
  hw::ArmFault f;
  f.kind = kind;
  f.node = node_index >= 0 ? m_nodes[static_cast<std::size_t>(node_index)].node : -1;
  f.bus = node_index >= 0 ? m_nodes[static_cast<std::size_t>(node_index)].bus : -1;
  (void)interface;
  va_list args;
  va_start(args, fmt);
  std::vsnprintf(f.text.data(), f.text.size(), fmt, args);
  va_end(args);
  record(f);
}

void CanArm::raise(hw::ArmFault::Kind kind, int node_index, int interface, const char* fmt, ...) {
  hw::ArmFault f;
  f.kind = kind;
  f.node = node_index >= 0 ? m_nodes[static_cast<std::size_t>(node_index)].node : -1;
  f.bus = node_index >= 0
              ? m_nodes[static_cast<std::size_t>(node_index)].bus
              : (interface >= 0 &&
                         !m_layout.interfaces[static_cast<std::size_t>(interface)].buses.empty()
                     ? m_layout.interfaces[static_cast<std::size_t>(interface)].buses.front()
                     : -1);
  va_list args;
  va_start(args, fmt);
  std::vsnprintf(f.text.data(), f.text.size(), fmt, args);
  va_end(args);
  f.reconnect = true;  // latched: m_fault is never cleared on this connection
  record(f);
  if (!m_fault.active()) {
    m_fault = f;
    m_fault_cycle = m_counters.cycles;
  }
}

// ---- frames in
// ------------------------------------------------------------------------------------

void CanArm::handleFeedback(int i, const can::Frame& f, bool in_window, std::int64_t t_us) {
  CanNodeStatus& s = m_nodes[static_cast<std::size_t>(i)];
  // Decode first: a malformed frame is rejected whenever it comes.
  can::DriveFeedback fb;
  can::SensorCounts sc;
  if (s.is_drive) {
    const can::Result<can::DriveFeedback> r = can::decodeDriveFeedback(f);
    // TPDO1 as connect() mapped it: with the current (a 6-byte one is a drive mapped otherwise).
    if (!r.ok() || !r->has_current) {
      ++s.rejected;
      ++m_counters.rejected;
      return;
    }
    fb = *r;
  } else {
    const can::Result<can::SensorCounts> r = can::decodeSensorCounts(f);
    if (!r.ok()) {
      ++s.rejected;
      ++m_counters.rejected;
      return;
    }
    sc = *r;
  }
  if (!in_window) {
    ++s.late;
    ++m_counters.late;
    return;
  }
  if (m_got[static_cast<std::size_t>(i)]) {
    ++s.duplicates;
    ++m_counters.duplicates;
    return;
  }
  m_got[static_cast<std::size_t>(i)] = true;
  --m_remaining;
  ++s.feedback;
  ++m_counters.feedback;
  m_last_feedback_us = std::max(m_last_feedback_us, t_us);
  if (s.is_drive) {
    s.statusword = fb.statusword;
    s.position_counts = fb.position_counts;
    s.current_mA = fb.current_mA;
  } else {
    s.adc = sc.counts;
  }
}

void CanArm::handle(const can::ReceivedFrame& rf, bool in_window) {
  const can::Frame& f = rf.frame;
  const can::Result<can::CobId> cob = can::classifyCobId(f.id);
  if (!cob.ok() || can::checkFrame(f)) {
    ++m_counters.unexpected;
    return;
  }
  const int i = cob->node ? nodeIndex(rf.bus, cob->node) : -1;
  switch (cob->function) {
    case can::Function::kTpdo1:
      if (i < 0) break;
      handleFeedback(i, f, in_window, rf.t_us);
      return;
    case can::Function::kHeartbeat: {
      if (i < 0) break;
      const can::Result<can::Heartbeat> hb = can::decodeHeartbeat(f);
      CanNodeStatus& s = m_nodes[static_cast<std::size_t>(i)];
      if (!hb.ok()) {
        ++s.rejected;
        ++m_counters.rejected;
        return;
      }
      ++m_counters.heartbeats;
      s.last_heartbeat_cycle = m_counters.cycles;
      if (hb->state == can::NmtState::kBootUp) {
        if (!m_running) {
          m_booted[static_cast<std::size_t>(i)] = true;
        } else {
          raise(hw::ArmFault::Kind::kBootUp, i, s.interface,
                "boot-up of %s mid-run: it restarted and lost its configuration",
                m_desc[static_cast<std::size_t>(i)].c_str());
        }
      } else if (m_running && hb->state != can::NmtState::kOperational) {
        const std::string_view state = can::nmtStateName(hb->state);
        raise(hw::ArmFault::Kind::kOther, i, s.interface, "%s left operational (NMT %.*s)",
              m_desc[static_cast<std::size_t>(i)].c_str(), static_cast<int>(state.size()),
              state.data());
      }
      return;
    }
    case can::Function::kEmcy: {
      if (i < 0) break;
      const can::Result<can::Emergency> e = can::decodeEmergency(f);
      CanNodeStatus& s = m_nodes[static_cast<std::size_t>(i)];
      if (!e.ok()) {
        ++s.rejected;
        ++m_counters.rejected;
        return;
      }
      ++m_counters.emergencies;
      s.last_emcy = e->error_code;
      const std::string_view meaning = can::emcyMeaning(e->error_code);
      const int ml = static_cast<int>(meaning.size());
      if (e->error_code == can::emcy_code::kNoError) {
        note(hw::ArmFault::Kind::kEmergency, i, s.interface, "%s: error reset (EMCY 0x0000)",
             m_desc[static_cast<std::size_t>(i)].c_str());
      } else if (m_running) {
        raise(hw::ArmFault::Kind::kEmergency, i, s.interface,
              "EMCY 0x%04X (%.*s) from %s, error register 0x%02X", e->error_code, ml,
              meaning.data(), m_desc[static_cast<std::size_t>(i)].c_str(), e->error_register);
      } else {
        note(hw::ArmFault::Kind::kEmergency, i, s.interface,
             "EMCY 0x%04X (%.*s) from %s before the run", e->error_code, ml, meaning.data(),
             m_desc[static_cast<std::size_t>(i)].c_str());
      }
      return;
    }
    default:
      break;
  }
  ++m_counters.unexpected;
}

void CanArm::drain() {
  can::ReceivedFrame rf;
  const SteadyClock::time_point now = SteadyClock::now();
  while (m_transport->receive(rf, now)) handle(rf, false);
}

void CanArm::sendSync() {
  for (int b = 0; b < m_transport->busCount(); ++b) m_transport->send(b, can::encodeSync());
  m_transport->flush();
  ++m_flush_calls;
  ++m_counters.cycles;
  std::fill(m_got.begin(), m_got.end(), false);
  m_remaining = m_expected;
  m_last_feedback_us = 0;
}

int CanArm::collect(double timeout_s) {
  const SteadyClock::time_point deadline = after(timeout_s);
  can::ReceivedFrame rf;
  while (m_remaining > 0 && m_transport->receive(rf, deadline)) handle(rf, true);
  return m_remaining;
}

std::string CanArm::missingList() const {
  std::string s;
  int n = 0;
  for (std::size_t i = 0; i < m_nodes.size(); ++i) {
    if (m_got[i]) continue;
    if (n++ < 4) s += (s.empty() ? "" : ", ") + describe(static_cast<int>(i));
  }
  if (n > 4) s += " and " + std::to_string(n - 4) + " more";
  return s;
}

// ---- the cycle
// ------------------------------------------------------------------------------------

void CanArm::read(double t_s, hw::ArmReading& out) {
  out.t_s = t_s;
  if (!m_running) {
    out.fault = m_fault;
    return;
  }
  // The previous cycle's latency: its last feedback frame to its setpoints on the wire.
  const std::int64_t written_us = m_transport->lastFlushWrittenUs(nullptr);
  const std::int64_t prev_feedback_us = m_last_feedback_us;
  // 1. What came since the last cycle: heartbeats, EMCYs, and late feedback (rejected).
  drain();
  // Valid when the I/O thread finished writing after the previous write() handed it the setpoints.
  m_latency_us = (m_write_flush_us > 0 && written_us >= m_write_flush_us && prev_feedback_us > 0)
                     ? double(written_us - prev_feedback_us)
                     : -1.0;
  m_write_flush_us = 0;
  // 2. SYNC, then this cycle's feedback.
  sendSync();
  collect(m_opt.feedback_wait_fraction * m_period_s);
  // 3. Watchdogs, in cycles.
  for (std::size_t i = 0; i < m_nodes.size(); ++i) {
    CanNodeStatus& s = m_nodes[i];
    if (m_got[i]) {
      s.missed_in_a_row = 0;
    } else {
      ++s.missed;
      ++m_counters.missed;
      if (++s.missed_in_a_row == m_opt.missed_cycles_fault)
        raise(hw::ArmFault::Kind::kFeedbackLost, static_cast<int>(i), s.interface,
              "no feedback from %s for %d cycles", m_desc[i].c_str(), s.missed_in_a_row);
    }
    if (!s.heartbeat_lost &&
        m_counters.cycles - s.last_heartbeat_cycle > m_heartbeat_timeout_cycles) {
      s.heartbeat_lost = true;
      raise(hw::ArmFault::Kind::kHeartbeatLost, static_cast<int>(i), s.interface,
            "no heartbeat from %s for %llu cycles (%.0f ms)", m_desc[i].c_str(),
            static_cast<unsigned long long>(m_counters.cycles - s.last_heartbeat_cycle),
            1000.0 * static_cast<double>(m_counters.cycles - s.last_heartbeat_cycle) * m_period_s);
    }
    if (s.is_drive && m_got[i] &&
        can::driveState(s.statusword) != can::DriveState::kOperationEnabled) {
      const std::string_view state_name = can::driveStateName(can::driveState(s.statusword));
      raise(hw::ArmFault::Kind::kOther, static_cast<int>(i), s.interface,
            "%s is no longer enabled: statusword 0x%04X (%.*s)", m_desc[i].c_str(), s.statusword,
            static_cast<int>(state_name.size()), state_name.data());
    } else if (s.is_drive && m_got[i] && m_ipm && (s.statusword & can::ipm::kActive) == 0) {
      raise(hw::ArmFault::Kind::kOther, static_cast<int>(i), s.interface,
            "%s stopped interpolating: statusword 0x%04X (bit 12 clear)", m_desc[i].c_str(), s.statusword);
    }
  }
  // 4. Bus events.
  can::BusEvent e;
  while (m_transport->pollEvent(e)) {
    ++m_counters.bus_events;
    raise(hw::ArmFault::Kind::kBus, -1, e.bus, "%s", e.text.data());
  }
  // 5. The reading: counts to metres and calibrated angles, currents to tensions.
  readCables(out);
  for (std::size_t i = 0; i < m_nodes.size(); ++i) {
    const CanNodeStatus& s = m_nodes[i];
    if (s.is_drive) continue;
    const can::BoardSpec& b = m_map.boards[static_cast<std::size_t>(s.board)];
    for (std::size_t c = 0; c < can::kSensorChannels; ++c) {
      const int a = b.angle[c];
      if (a < 0 || a >= out.sensor_counts.size()) continue;
      out.sensor_counts[a] = s.adc[c];
      out.angles_rad[a] =
          model::countsToAngleRad(m_arm.sensors.calibration[static_cast<std::size_t>(a)], s.adc[c]);
    }
  }
  out.fault = m_fault;
}

hw::ArmCapabilities CanArm::capabilities() const {
  hw::ArmCapabilities c{.measures_tension = m_arm.motors.has_current, .ground_truth = false, .traffic_log = true};
  if (c.measures_tension) {
    // One reading's noise through the low-pass: σ·√(a / (2 − a)), a its gain per cycle.
    c.tension_from_current = true;
    c.tension_lag_s = kTensionFilterS;
    const double a = 1.0 - std::exp(-m_period_s / kTensionFilterS);
    const double per_mA = model::tensionForCurrent(m_arm.motors, 1e-3, 0.0);
    const double sigma_mA = std::hypot(m_arm.motors.current.noise_mA, std::sqrt(1.0 / 12.0));  // and the 1 mA steps
    c.tension_sigma_N = per_mA * sigma_mA * std::sqrt(a / (2.0 - a));
  }
  return c;
}

void CanArm::readCables(hw::ArmReading& out) {
  const bool current = m_arm.motors.has_current;
  const double a = 1.0 - std::exp(-m_period_s / kTensionFilterS);
  for (std::size_t i = 0; i < m_map.drives.size(); ++i) {
    const CanNodeStatus& s = m_nodes[i];
    const double m = s.position_counts / m_cpm[i];
    if (s.cable < 0) {
      out.feed_m = m;
      continue;
    }
    const auto j = static_cast<std::size_t>(s.cable);
    out.motor_m[s.cable] = m;
    out.motor_current_A[s.cable] = 1e-3 * s.current_mA;
    if (!current) continue;
    // The cable's force from the current at the motor's speed since the last cycle (the losses
    // oppose the motion), then low-passed; never below 0 (a cable pushes nothing).
    const double v = m_tension_primed ? (m - m_prev_motor_m[j]) / m_period_s : 0.0;
    m_prev_motor_m[j] = m;
    const double t = std::max(0.0, model::tensionForCurrent(m_arm.motors, 1e-3 * s.current_mA, v));
    m_tension[j] = m_tension_primed ? m_tension[j] + a * (t - m_tension[j]) : t;
    out.tension_N[s.cable] = m_tension[j];
  }
  if (!current) out.tension_N.setZero();  // not measured: no motors.current in the arm file
  m_tension_primed = true;
}

void CanArm::write(double t_s, const hw::ArmCommand& command) {
  if (!m_running) return;
  // Interpolated Position Mode: each point's time is the console's time since the last one (a
  // drive interpolates on its own clock), 1..255 ms.
  const double dt_s = m_last_write_t_s < 0 || !(t_s > m_last_write_t_s) ? m_period_s : t_s - m_last_write_t_s;
  m_last_write_t_s = t_s;
  const auto dt_ms = static_cast<std::uint8_t>(std::clamp(std::lround(dt_s * 1000.0), 1L, 255L));
  for (std::size_t i = 0; i < m_map.drives.size(); ++i) {
    const CanNodeStatus& s = m_nodes[i];
    // A drive that no longer interpolates (faulted, its buffer ran dry) takes no more points: they
    // would only fill its buffer.
    if (m_ipm && (s.statusword & can::ipm::kActive) == 0) continue;
    const double target_m =
        s.cable < 0 ? command.feed_setpoint_m : command.motor_setpoint_m[s.cable];
    // The output guard: at most one speed-limited step from the last setpoint, inside the drive's
    // software limits; a non-finite command keeps the last setpoint.
    const std::int64_t last = m_last_sent[i];
    std::int64_t want = last;
    if (std::isfinite(target_m)) {
      const double c = std::clamp(target_m * m_cpm[i], double(INT32_MIN), double(INT32_MAX));
      want = std::llround(c);
    }
    std::int64_t sp = std::clamp<std::int64_t>(want, last - m_step[i], last + m_step[i]);
    sp = std::clamp<std::int64_t>(sp, m_limit_min[i], m_limit_max[i]);
    if (std::abs(sp - want) > 1) ++m_counters.limited;  // not the rounding of a full-speed step
    m_last_sent[i] = static_cast<std::int32_t>(sp);
    if (m_ipm)
      m_transport->send(s.interface, pvtPoint(i, last, dt_ms));
    else
      m_transport->send(s.interface, can::encodePositionSetpoint(s.node, m_last_sent[i]));
    ++m_counters.setpoints;
  }
  m_write_flush_us = can::steadyMicros(SteadyClock::now());
  m_transport->flush();
  ++m_flush_calls;
}

}  // namespace cdhm::can
