#include "core/model/bus_map.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <utility>


namespace cdhm::model {
namespace {

// CANopen node ids (CiA 301).
constexpr bool isValidNodeId(unsigned node) { return node >= 1 && node <= 127; }

std::string busField(int bus) { return "buses[" + std::to_string(bus) + "]"; }

std::string angleName(int angle) {
  return "joint " + std::to_string(angle / 2 + 1) + (angle % 2 == 0 ? " alpha" : " beta");
}

// validateBusMap's passes over one map, collecting every error (field named by where the entry sits
// in the file: buses[b].drives[k] / buses[b].boards[k]).
class BusMapCheck {
 public:
  explicit BusMapCheck(const BusMap& map) : m_map(map) {}
  std::vector<BusMapError> errors;

  // Buses: named once each, at a bitrate of CiA 301's table.
  void buses() {
    if (m_map.buses.empty()) fail("buses", "must list at least one bus");
    std::set<std::string> names;
    static const std::set<std::uint32_t> kBitrates = {10000, 20000, 50000, 125000, 250000, 500000, 800000, 1000000};
    for (std::size_t b = 0; b < m_map.buses.size(); ++b) {
      const BusSpec& bus = m_map.buses[b];
      const std::string f = busField(static_cast<int>(b));
      if (bus.name.empty()) fail(f + ".name", "must not be empty");
      if (!names.insert(bus.name).second) fail(f + ".name", "bus \"" + bus.name + "\" is listed twice");
      if (!kBitrates.count(bus.bitrate_bit_s))
        fail(f + ".bitrate",
             "must be one of 10000, 20000, 50000, 125000, 250000, 500000, 800000, 1000000 bit/s, "
             "got " +
                 std::to_string(bus.bitrate_bit_s));
    }
  }

  // Drives: every cable and the feed exactly once.
  void drives(int cables) {
    std::vector<int> cable_drive(static_cast<std::size_t>(std::max(0, cables)), -1);
    int feed_drives = 0;
    for (std::size_t i = 0; i < m_map.drives.size(); ++i) {
      const DriveSpec& d = m_map.drives[i];
      if (!busValid(d.bus)) {
        fail("drives[" + std::to_string(i) + "].bus", "names no bus of can.buses");
        continue;
      }
      const std::string f = busField(d.bus) + ".drives[" + std::to_string(m_drive_slot[d.bus]++) + "]";
      claimNode(d.bus, d.node, f);
      if (d.isFeed()) {
        if (++feed_drives > 1) fail(f + ".feed", "the feed has a second drive");
      } else if (d.cable < 0 || d.cable >= cables) {
        fail(f + ".cable",
             "must be a cable of this arm (1.." + std::to_string(cables) + "), got " + std::to_string(d.cable + 1));
      } else if (cable_drive[static_cast<std::size_t>(d.cable)] >= 0) {
        fail(f + ".cable", "cable " + std::to_string(d.cable + 1) + " has a second drive");
      } else {
        cable_drive[static_cast<std::size_t>(d.cable)] = static_cast<int>(i);
      }
    }
    for (int j = 0; j < cables; ++j)
      if (cable_drive[static_cast<std::size_t>(j)] < 0) fail("buses", "cable " + std::to_string(j + 1) + " has no drive");
    if (feed_drives == 0) fail("buses", "the feed (linear actuator) has no drive");
  }

  // Boards: every sensor read by exactly one channel.
  void boards(int angles) {
    std::vector<std::string> sensor_reader(static_cast<std::size_t>(std::max(0, angles)));
    for (std::size_t i = 0; i < m_map.boards.size(); ++i) {
      const BoardSpec& b = m_map.boards[i];
      if (!busValid(b.bus)) {
        fail("boards[" + std::to_string(i) + "].bus", "names no bus of can.buses");
        continue;
      }
      const std::string f = busField(b.bus) + ".boards[" + std::to_string(m_board_slot[b.bus]++) + "]";
      claimNode(b.bus, b.node, f);
      for (std::size_t c = 0; c < kBoardChannels; ++c) {
        const int a = b.angle[c];
        if (a < 0) continue;
        const std::string cf = f + ".channels[" + std::to_string(c) + "]";
        if (a >= angles) {
          fail(cf, "reads a sensor this arm does not have (" + angleName(a) + ")");
          continue;
        }
        std::string& reader = sensor_reader[static_cast<std::size_t>(a)];
        if (!reader.empty())
          fail(cf, "the sensor of " + angleName(a) + " is mapped twice (also " + reader + ")");
        else
          reader = cf;
      }
    }
    for (int a = 0; a < angles; ++a)
      if (sensor_reader[static_cast<std::size_t>(a)].empty())
        fail("buses", "the sensor of " + angleName(a) + " is on no board channel");
  }

  // Settings written to every drive.
  void driveSettings() {
    const DriveSettings& s = m_map.drive;
    if (!(std::isfinite(s.max_following_error_m) && s.max_following_error_m > 0))
      fail("drive.max_following_error_m", "must be > 0");
    if (s.continuous_current_mA == 0) fail("drive.continuous_current_mA", "must be > 0");
    if (s.peak_current_mA < s.continuous_current_mA) fail("drive.peak_current_mA", "must be >= drive.continuous_current_mA");
    if (s.rated_continuous_mA == 0 || s.rated_output_mA < s.rated_continuous_mA) {
      fail("drive.type", "\"" + s.type + "\" has no ratings: give rated_current_mA [continuous, output]");
    } else {
      if (s.continuous_current_mA > s.rated_continuous_mA)
        fail("drive.continuous_current_mA", std::to_string(s.continuous_current_mA) + " mA exceeds the " + s.type +
                                                "'s continuous rating of " + std::to_string(s.rated_continuous_mA) + " mA");
      if (s.peak_current_mA > s.rated_output_mA)
        fail("drive.peak_current_mA", std::to_string(s.peak_current_mA) + " mA exceeds the " + s.type +
                                          "'s output current rating of " + std::to_string(s.rated_output_mA) + " mA");
    }
    if (!(std::isfinite(s.enable_margin_m) && s.enable_margin_m >= 0 && s.enable_margin_m < 0.05))
      fail("drive.enable_margin_m", "must be in [0, 0.05) m");
    if (!(std::isfinite(s.cable_software_limit_min_m) && std::isfinite(s.cable_software_limit_max_m) &&
          s.cable_software_limit_min_m < s.cable_software_limit_max_m))
      fail("drive.cable_software_limits_m", "must be [min, max] with min < max");
  }

 private:
  void fail(std::string field, std::string reason) { errors.push_back({std::move(field), std::move(reason)}); }
  bool busValid(int bus) const { return bus >= 0 && bus < static_cast<int>(m_map.buses.size()); }
  // Node ids: valid and unique per bus, drives and boards together.
  void claimNode(int bus, std::uint8_t node, const std::string& field) {
    if (!isValidNodeId(node)) {
      fail(field + ".node", "must be a node id 1..127, got " + std::to_string(node));
      return;
    }
    if (node == kConsoleNodeId) {
      fail(field + ".node", "127 (0x7F) is the console's own node id");
      return;
    }
    const auto [it, fresh] = m_owner.emplace(std::make_pair(bus, int(node)), field);
    if (!fresh)
      fail(field + ".node", "node id " + std::to_string(node) + " is used twice on bus \"" +
                                m_map.buses[static_cast<std::size_t>(bus)].name + "\" (also by " + it->second + ")");
  }

  const BusMap& m_map;
  std::map<std::pair<int, int>, std::string> m_owner;  // (bus, node) -> field of its first user
  std::map<int, int> m_drive_slot, m_board_slot;       // running index per bus, for field names
};

}  // namespace

const std::vector<DriveType>& knownDriveTypes() {
  static const std::vector<DriveType> types{{"EPOS2 70/10", 10000, 25000}};
  return types;
}

const DriveType* findDriveType(const std::string& name) {
  for (const DriveType& t : knownDriveTypes())
    if (name == t.name) return &t;
  return nullptr;
}

BusMap planBusMap(int joints, int buses, std::uint32_t bitrate_bit_s) {
  BusMap map;
  const int cables = 3 * joints, angles = 2 * joints;
  const int boards = (angles + static_cast<int>(kBoardChannels) - 1) / static_cast<int>(kBoardChannels);
  for (int b = 0; b < buses; ++b) map.buses.push_back({"can" + std::to_string(b), bitrate_bit_s});
  // Block b of `count` things split over the buses: [first, first + size).
  auto block = [buses](int count, int b, int& first, int& size) {
    const int base = count / buses, extra = count % buses;
    size = base + (b < extra ? 1 : 0);
    first = b * base + std::min(b, extra);
  };
  const bool by_cable = cables + 1 < kFirstBoardNode;
  for (int b = 0; b < buses; ++b) {
    int first = 0, size = 0;
    block(cables, b, first, size);
    for (int k = 0; k < size; ++k) {
      const int cable = first + k;
      map.drives.push_back({cable, static_cast<std::uint8_t>(by_cable ? cable + 1 : k + 1), b});
    }
    if (b == buses - 1)
      map.drives.push_back({DriveSpec::kFeed, static_cast<std::uint8_t>(by_cable ? cables + 1 : size + 1), b});
    block(boards, b, first, size);
    for (int k = 0; k < size; ++k) {
      BoardSpec board;
      board.node = static_cast<std::uint8_t>(kFirstBoardNode + first + k);
      board.bus = b;
      for (std::size_t c = 0; c < kBoardChannels; ++c) {
        const int angle = static_cast<int>(kBoardChannels) * (first + k) + static_cast<int>(c);
        board.angle[c] = angle < angles ? angle : -1;
      }
      map.boards.push_back(board);
    }
  }
  return map;
}

int BusMap::driveIndex(int cable) const {
  for (std::size_t i = 0; i < drives.size(); ++i)
    if (drives[i].cable == cable) return static_cast<int>(i);
  return -1;
}

std::vector<BusMapError> validateBusMap(const BusMap& map, int cables, int angles) {
  BusMapCheck check(map);
  check.buses();
  check.drives(cables);
  check.boards(angles);
  check.driveSettings();
  return std::move(check.errors);
}

}  // namespace cdhm::model
