#include "core/can/emulation/node_set.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>

#include "core/can/cob_id.h"
#include "core/can/emcy.h"
#include "core/can/interface_spec.h"
#include "core/can/nmt.h"

namespace cdhm::can::emulation {
namespace {

bool parseInt(const std::string& text, long long& value) {
  if (text.empty()) return false;
  char* end = nullptr;
  value = std::strtoll(text.c_str(), &end, 0);  // 0x.. and decimal
  return end && *end == '\0';
}

std::string hex4(std::uint16_t v) {
  char b[8];
  std::snprintf(b, sizeof b, "0x%04X", v);
  return b;
}

}  // namespace

bool parseFaultSpec(const std::string& text, FaultSpec& spec, std::string& error) {
  spec = {};
  const std::vector<std::string> parts = splitCommaList(text);
  using K = FaultSpec::Kind;
  const std::string& kind = parts[0];
  if (kind == "silence")
    spec.kind = K::kSilence;
  else if (kind == "power-off")
    spec.kind = K::kPowerOff;
  else if (kind == "reboot")
    spec.kind = K::kReboot;
  else if (kind == "emcy")
    spec.kind = K::kEmergency;
  else if (kind == "drop")
    spec.kind = K::kDrop;
  else if (kind == "delay")
    spec.kind = K::kDelay;
  else if (kind == "duplicate")
    spec.kind = K::kDuplicate;
  else if (kind == "corrupt")
    spec.kind = K::kCorrupt;
  else {
    error = "\"" + text + "\": unknown fault \"" + kind +
            "\" (known: silence, power-off, reboot, emcy, drop, delay, duplicate, corrupt)";
    return false;
  }
  const bool per_answer = spec.kind == K::kDrop || spec.kind == K::kDelay ||
                          spec.kind == K::kDuplicate || spec.kind == K::kCorrupt;
  spec.count = per_answer ? 1 : 0;
  bool have_node = false, have_code = false, have_ms = false;
  for (std::size_t i = 1; i < parts.size(); ++i) {
    const std::size_t eq = parts[i].find('=');
    const std::string key = parts[i].substr(0, eq);
    const std::string val = eq == std::string::npos ? "" : parts[i].substr(eq + 1);
    long long v = 0;
    if (key == "mode") {
      if (val != "dlc" && val != "range") {
        error = "\"" + text + "\": mode must be dlc or range, got \"" + val + "\"";
        return false;
      }
      spec.corrupt_range = val == "range";
      continue;
    }
    if (!parseInt(val, v)) {
      error = "\"" + text + "\": \"" + parts[i] + "\" is not key=integer";
      return false;
    }
    if (key == "node" && v >= 1 && v <= 127)
      spec.node = static_cast<std::uint8_t>(v), have_node = true;
    else if (key == "at" && v >= 1)
      spec.at_sync = v;
    else if (key == "count" && v >= 0)
      spec.count = v;
    else if (key == "code" && v >= 0 && v <= 0xFFFF)
      spec.code = static_cast<std::uint16_t>(v), have_code = true;
    else if (key == "ms" && v >= 0 && v <= 10000)
      spec.delay_ms = static_cast<int>(v), have_ms = true;
    else if (key == "bus" && v >= 0)
      spec.bus = static_cast<int>(v);
    else {
      error = "\"" + text + "\": \"" + parts[i] +
              "\" is not one of node=1..127, at=SYNC>=1, count>=0, code=0..0xFFFF, ms=0..10000, "
              "bus>=0, mode=dlc|range";
      return false;
    }
  }
  if (!have_node) {
    error = "\"" + text + "\": node=N is missing";
    return false;
  }
  if (spec.kind == K::kEmergency && !have_code) {
    error = "\"" + text + "\": emcy needs code=0x....";
    return false;
  }
  if (spec.kind == K::kDelay && !have_ms) {
    error = "\"" + text + "\": delay needs ms=N";
    return false;
  }
  return true;
}

NodeSet::NodeSet(const BusMap& map, const std::vector<int>& interface_of_bus, Plant& plant,
                 double period_s)
    : m_map(map), m_plant(plant), m_period_s(period_s) {
  int interfaces = 0;
  for (int i : interface_of_bus) interfaces = std::max(interfaces, i + 1);
  m_syncs.assign(static_cast<std::size_t>(interfaces), 0);
  m_drives.reserve(map.drives.size());
  for (const DriveSpec& d : map.drives) {
    m_drives.emplace_back(d.node);
    m_drives.back().bus = interface_of_bus[static_cast<std::size_t>(d.bus)];
    m_drives.back().node.setIncrementalEncoder(d.isFeed());
    m_drives.back().node.setSyncPeriod(period_s);
  }
  m_boards.reserve(map.boards.size());
  for (const BoardSpec& b : map.boards) {
    m_boards.emplace_back(b.node);
    m_boards.back().bus = interface_of_bus[static_cast<std::size_t>(b.bus)];
    m_boards.back().angle = b.angle;
  }
  m_drive_counts.assign(m_drives.size(), 0);
  int angles = 0;
  for (const BoardSpec& b : map.boards)
    for (int a : b.angle) angles = std::max(angles, a + 1);
  m_sensor_counts.assign(static_cast<std::size_t>(angles), 0);
  m_scratch.reserve(64);
}

void NodeSet::powerOnAll(std::int64_t now_us, std::vector<BusFrame>& out) {
  // The drives start where the plant's motors are.
  m_plant.advanceAndSample(0.0, m_drive_counts, m_sensor_counts);
  for (std::size_t i = 0; i < m_drives.size(); ++i) {
    m_drives[i].node.setActualPosition(m_drive_counts[i]);
    m_scratch.clear();
    m_drives[i].node.powerOn(now_us, m_scratch);
    route(m_drives[i], m_scratch, false, now_us, out);
  }
  for (BoardSlot& b : m_boards) {
    m_scratch.clear();
    b.node.powerOn(now_us, m_scratch);
    route(b, m_scratch, false, now_us, out);
  }
  actuateAll();
}

bool NodeSet::addFault(const FaultSpec& spec, std::string& error) {
  int matches = 0;
  for (const DriveSlot& d : m_drives)
    matches += d.node.node() == spec.node && (spec.bus < 0 || spec.bus == d.bus);
  for (const BoardSlot& b : m_boards)
    matches += b.node.node() == spec.node && (spec.bus < 0 || spec.bus == b.bus);
  if (matches == 0) {
    error = "no node " + std::to_string(spec.node) +
            (spec.bus >= 0 ? " on interface " + std::to_string(spec.bus) : "") + " in the bus map";
    return false;
  }
  if (matches > 1) {
    error = "node " + std::to_string(spec.node) + " is on several interfaces: say which with bus=I";
    return false;
  }
  if (spec.kind == FaultSpec::Kind::kEmergency) {
    bool is_drive = false;
    for (const DriveSlot& d : m_drives)
      is_drive |= d.node.node() == spec.node && (spec.bus < 0 || spec.bus == d.bus);
    if (!is_drive) {
      error = "emcy: node " + std::to_string(spec.node) + " is not a drive";
      return false;
    }
  }
  m_faults.push_back(spec);
  return true;
}

std::vector<std::string> NodeSet::takeEvents() {
  std::vector<std::string> e;
  e.swap(m_events);
  return e;
}

void NodeSet::noteEmergencies(std::uint8_t node, const FrameOut& frames) {
  for (const Frame& f : frames) {
    const Result<Emergency> e = decodeEmergency(f);
    if (e.ok() && e->node == node)
      m_events.push_back("node " + std::to_string(node) + " sent EMCY " + hex4(e->error_code) +
                         " (" + std::string(emcyMeaning(e->error_code)) + ")");
  }
}

void NodeSet::route(Slot& slot, FrameOut& frames, bool answers_to_sync, std::int64_t now_us,
                    std::vector<BusFrame>& out) {
  const std::int64_t sync = m_syncs[static_cast<std::size_t>(slot.bus)];
  if (slot.silent_until < 0 || sync < slot.silent_until) return;  // silenced
  const bool faulty = answers_to_sync && sync < slot.answer_fault_until;
  for (Frame f : frames) {
    if (!faulty) {
      out.push_back({slot.bus, f, now_us});
      continue;
    }
    switch (slot.answer_fault.kind) {
      case FaultSpec::Kind::kDrop:
        break;
      case FaultSpec::Kind::kDelay:
        m_delayed.push_back({slot.bus, f, now_us + 1000LL * slot.answer_fault.delay_ms});
        break;
      case FaultSpec::Kind::kDuplicate:
        out.push_back({slot.bus, f, now_us});
        out.push_back({slot.bus, f, now_us});
        break;
      case FaultSpec::Kind::kCorrupt:
        if (slot.answer_fault.corrupt_range && f.dlc == 8) {
          f.data[0] = 0xFF;  // channel 1 = 0xFFFF: above the 12-bit ADC's range
          f.data[1] = 0xFF;
        } else if (f.dlc > 0) {
          f.data[--f.dlc] = 0;  // one byte short
        }
        out.push_back({slot.bus, f, now_us});
        break;
      default:
        out.push_back({slot.bus, f, now_us});
        break;
    }
  }
}

void NodeSet::applyFaults(int bus, std::int64_t sync, std::int64_t now_us,
                          std::vector<BusFrame>& out) {
  for (const FaultSpec& spec : m_faults) {
    if (spec.at_sync != sync) continue;
    Slot* slot = nullptr;
    EmulatedDrive* drive = nullptr;
    EmulatedSensorBoard* board = nullptr;
    for (DriveSlot& d : m_drives)
      if (d.bus == bus && d.node.node() == spec.node && (spec.bus < 0 || spec.bus == bus))
        slot = &d, drive = &d.node;
    for (BoardSlot& b : m_boards)
      if (b.bus == bus && b.node.node() == spec.node && (spec.bus < 0 || spec.bus == bus))
        slot = &b, board = &b.node;
    if (!slot) continue;
    const std::string who = std::string(drive ? "drive " : "board ") + std::to_string(spec.node);
    const std::string at =
        " at SYNC " + std::to_string(sync) + " of interface " + std::to_string(bus);
    using K = FaultSpec::Kind;
    m_scratch.clear();
    switch (spec.kind) {
      case K::kSilence:
        slot->silent_until = spec.count > 0 ? sync + spec.count : -1;
        m_events.push_back("fault: " + who + " silent" + at +
                           (spec.count > 0 ? " for " + std::to_string(spec.count) + " SYNCs" : ""));
        break;
      case K::kPowerOff:
        if (drive) drive->powerOff();
        if (board) board->powerOff();
        slot->off_until = spec.count > 0 ? sync + spec.count : -1;
        m_events.push_back("fault: " + who + " powered off" + at);
        break;
      case K::kReboot:
        if (drive) drive->powerOn(now_us, m_scratch);
        if (board) board->powerOn(now_us, m_scratch);
        m_events.push_back("fault: " + who + " rebooted" + at);
        break;
      case K::kEmergency:
        if (drive) drive->raiseError(spec.code, m_scratch);
        m_events.push_back("fault: " + who + " error " + hex4(spec.code) + at);
        break;
      default:
        slot->answer_fault = spec;
        slot->answer_fault_until = sync + std::max<std::int64_t>(1, spec.count);
        m_events.push_back(
            "fault: " + who + " answers " +
            (spec.kind == K::kDrop        ? "dropped"
             : spec.kind == K::kDelay     ? "delayed " + std::to_string(spec.delay_ms) + " ms"
             : spec.kind == K::kDuplicate ? "duplicated"
                                          : "corrupted") +
            at + " for " + std::to_string(std::max<std::int64_t>(1, spec.count)) + " SYNCs");
        break;
    }
    if (!m_scratch.empty()) {
      noteEmergencies(spec.node, m_scratch);
      route(*slot, m_scratch, false, now_us, out);
    }
  }
}

void NodeSet::receive(int bus, const Frame& frame, std::int64_t now_us,
                      std::vector<BusFrame>& out) {
  if (bus < 0 || bus >= static_cast<int>(m_syncs.size())) return;
  if (isSync(frame)) {
    handleSync(bus, now_us, out);
    return;
  }
  for (DriveSlot& d : m_drives) {
    if (d.bus != bus) continue;
    m_scratch.clear();
    d.node.receive(frame, now_us, m_scratch);
    if (m_scratch.empty()) continue;
    noteEmergencies(d.node.node(), m_scratch);
    route(d, m_scratch, false, now_us, out);
  }
  for (BoardSlot& b : m_boards) {
    if (b.bus != bus) continue;
    m_scratch.clear();
    b.node.receive(frame, now_us, m_scratch);
    route(b, m_scratch, false, now_us, out);
  }
  actuateAll();
}

void NodeSet::handleSync(int bus, std::int64_t now_us, std::vector<BusFrame>& out) {
  const std::int64_t sync = ++m_syncs[static_cast<std::size_t>(bus)];
  // The first SYNC of a cycle moves the plant to the SYNC instant and samples it.
  if (sync > m_cycle) {
    m_cycle = sync;
    m_plant.advanceAndSample(static_cast<double>(m_cycle) * m_period_s, m_drive_counts,
                             m_sensor_counts);
  }
  // Nodes powered off for a while come back (boot-up).
  for (DriveSlot& d : m_drives)
    if (d.bus == bus && d.off_until > 0 && sync >= d.off_until) {
      d.off_until = 0;
      m_scratch.clear();
      d.node.setActualPosition(m_drive_counts[static_cast<std::size_t>(&d - m_drives.data())]);
      d.node.powerOn(now_us, m_scratch);
      route(d, m_scratch, false, now_us, out);
    }
  for (BoardSlot& b : m_boards)
    if (b.bus == bus && b.off_until > 0 && sync >= b.off_until) {
      b.off_until = 0;
      m_scratch.clear();
      b.node.powerOn(now_us, m_scratch);
      route(b, m_scratch, false, now_us, out);
    }
  applyFaults(bus, sync, now_us, out);
  const Frame sync_frame = encodeSync();
  for (std::size_t i = 0; i < m_drives.size(); ++i) {
    DriveSlot& d = m_drives[i];
    if (d.bus != bus) continue;
    d.node.setActualPosition(m_drive_counts[i]);
    d.node.setMotorBlocked(m_plant.blocked(static_cast<int>(i)));
    d.node.setLimitSwitches(m_plant.limitSwitches(static_cast<int>(i)));
    d.node.setMotorCurrent(m_plant.motorCurrent_mA(static_cast<int>(i)));
    m_scratch.clear();
    d.node.receive(sync_frame, now_us, m_scratch);
    noteEmergencies(d.node.node(), m_scratch);
    route(d, m_scratch, true, now_us, out);
  }
  for (BoardSlot& b : m_boards) {
    if (b.bus != bus) continue;
    std::array<std::uint16_t, kSensorChannels> counts{};
    for (std::size_t c = 0; c < kSensorChannels; ++c)
      counts[c] = b.angle[c] >= 0 ? m_sensor_counts[static_cast<std::size_t>(b.angle[c])] : 0;
    b.node.setCounts(counts);
    m_scratch.clear();
    b.node.receive(sync_frame, now_us, m_scratch);
    route(b, m_scratch, true, now_us, out);
  }
  actuateAll();
}

void NodeSet::tick(std::int64_t now_us, std::vector<BusFrame>& out) {
  for (DriveSlot& d : m_drives) {
    m_scratch.clear();
    d.node.tick(now_us, m_scratch);
    if (m_scratch.empty()) continue;
    noteEmergencies(d.node.node(), m_scratch);
    route(d, m_scratch, false, now_us, out);
  }
  for (BoardSlot& b : m_boards) {
    m_scratch.clear();
    b.node.tick(now_us, m_scratch);
    route(b, m_scratch, false, now_us, out);
  }
  // Delayed frames that are due, in order.
  auto due = std::stable_partition(m_delayed.begin(), m_delayed.end(),
                                   [&](const BusFrame& f) { return f.release_us <= now_us; });
  out.insert(out.end(), m_delayed.begin(), due);
  m_delayed.erase(m_delayed.begin(), due);
  actuateAll();
}

void NodeSet::actuateAll() {
  for (std::size_t i = 0; i < m_drives.size(); ++i) {
    const EmulatedDrive& d = m_drives[i].node;
    m_plant.actuate(static_cast<int>(i), d.motorEnabled(), d.motorDemandCounts());
  }
}

}  // namespace cdhm::can::emulation
