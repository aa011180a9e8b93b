// `cdhm can-map`: an arm file's `can` section for another arm of the family (docs/arms.md): its
// drives, its feed and its sensor boards spread over K buses within the bus-load budget.

#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <algorithm>
#include <cstdio>
#include <string>

#include "cli_common.h"
#include "commands.h"
#include "core/can/bus_map.h"
#include "core/can/can_arm_factory.h"
#include "core/io/arm_file.h"
#include "core/io/json_reader.h"

namespace cdhm::cli {
namespace {

constexpr int kMostBuses = 16;

double worst(const std::vector<double>& l) {
  double w = 0.0;
  for (double x : l) w = std::max(w, x);
  return w;
}

QJsonArray busesJson(const model::BusMap& map) {
  QJsonArray buses;
  for (int b = 0; b < static_cast<int>(map.buses.size()); ++b) {
    QJsonArray drives, boards;
    for (const model::DriveSpec& d : map.drives) {
      if (d.bus != b) continue;
      if (d.isFeed()) drives.append(QJsonObject{{"feed", true}, {"node", d.node}});
      else drives.append(QJsonObject{{"cable", d.cable + 1}, {"node", d.node}});
    }
    for (const model::BoardSpec& board : map.boards) {
      if (board.bus != b) continue;
      QJsonArray channels;
      for (int angle : board.angle) {
        if (angle < 0) channels.append(QJsonValue::Null);
        else channels.append(QJsonObject{{"joint", angle / 2 + 1}, {"axis", angle % 2 ? "beta" : "alpha"}});
      }
      boards.append(QJsonObject{{"node", board.node}, {"channels", channels}});
    }
    const model::BusSpec& spec = map.buses[static_cast<std::size_t>(b)];
    buses.append(QJsonObject{{"name", QString::fromStdString(spec.name)}, {"bitrate", static_cast<qint64>(spec.bitrate_bit_s)},
                             {"drives", drives}, {"boards", boards}});
  }
  return buses;
}

}  // namespace

int canMapCommand(const QStringList& args) {
  QCommandLineParser parser;
  parser.setApplicationDescription(
      "Prints an arm file's `can` section (JSON) for its number of joints: the cable drives in blocks "
      "over the buses, the feed drive on the last, the potentiometer boards (two joints each) in blocks, "
      "each bus's worst-case load at the controller's rate within the console's 70 % (per bus on standard "
      "error). The drive settings are the arm file's, else the shipped arm's.");
  parser.addOption({"arm", "Arm file (default: the shipped SJTU arm).", "ARM.json"});
  parser.addOption({"buses", "Number of buses (default: the fewest that carry it).", "K"});
  parser.addOption({"bitrate", "Bitrate of every bus in bit/s (default 1000000).", "BIT_S"});
  if (!parseArguments(parser, args, 0)) return kOk;
  const std::string path = parser.isSet("arm") ? parser.value("arm").toStdString() : io::defaultArmFilePath();
  // The arm without its own `can` section: one written for another number of joints (the one
  // this command replaces) would be refused with the file.
  const QJsonObject own = io::readJsonObjectFile(path);
  QJsonObject bare = own;
  bare.remove("can");
  const QByteArray bare_bytes = QJsonDocument(bare).toJson();
  const model::ArmModel arm =
      io::loadArmFileFromBytes(path, std::string_view(bare_bytes.constData(), static_cast<std::size_t>(bare_bytes.size()))).model;
  bool ok = true;
  const int bitrate = parser.isSet("bitrate") ? parser.value("bitrate").toInt(&ok) : 1000000;
  if (!ok || bitrate < 10000 || bitrate > 1000000)
    throw UsageError{"--bitrate: must be a whole number of bit/s from 10000 to 1000000, not '" + parser.value("bitrate").toStdString() + "'"};
  const double rate = arm.controller.rate_hz;
  // The drive settings: this arm file's, else the shipped arm's (its drive mode sizes the setpoints).
  const QJsonObject can_in = own.contains("can") ? own["can"].toObject() : io::readJsonObjectFile(io::defaultArmFilePath())["can"].toObject();
  QJsonObject section{{"drive", can_in["drive"]}};
  if (can_in.contains("drive_mode")) section["drive_mode"] = can_in["drive_mode"];
  auto plan = [&](int k) {
    model::BusMap m = model::planBusMap(arm.joints(), k, static_cast<std::uint32_t>(bitrate));
    if (can_in["drive_mode"].toString() == "interpolated") m.drive_mode = model::DriveMode::kInterpolated;
    return m;
  };
  // The fewest buses from `from` on that carry it within the budget; 0 for none up to kMostBuses.
  auto fewest = [&](int from) {
    for (int k = from; k <= kMostBuses; ++k)
      if (worst(model::busLoads(plan(k), rate)) <= can::kMaxBusLoad) return k;
    return 0;
  };
  int buses = 0;
  if (parser.isSet("buses")) {
    buses = parser.value("buses").toInt(&ok);
    if (!ok || buses < 1 || buses > kMostBuses)
      throw UsageError{"--buses: must be a whole number from 1 to " + std::to_string(kMostBuses) + ", not '" +
                       parser.value("buses").toStdString() + "'"};
  } else if ((buses = fewest(1)) == 0) {
    throw UsageError{"no number of buses up to " + std::to_string(kMostBuses) + " carries " + std::to_string(arm.cables()) +
                     " drives at " + std::to_string(static_cast<int>(rate)) + " Hz within 70 %"};
  }
  const model::BusMap map = plan(buses);
  const std::vector<double> load = model::busLoads(map, rate);
  char line[160];
  for (int b = 0; b < buses; ++b) {
    int drives = 0, boards = 0;
    for (const model::DriveSpec& d : map.drives) drives += d.bus == b ? 1 : 0;
    for (const model::BoardSpec& d : map.boards) boards += d.bus == b ? 1 : 0;
    std::snprintf(line, sizeof line, "can-map: can%d: %d drives, %d boards: %.1f %% at %.0f Hz\n", b, drives, boards,
                  100.0 * load[static_cast<std::size_t>(b)], rate);
    std::fputs(line, stderr);
  }
  if (worst(load) > can::kMaxBusLoad) {
    const int least = fewest(buses + 1);
    std::snprintf(line, sizeof line, "--buses: %d buses carry up to %.1f %% at %.0f Hz, above the 70 %% limit", buses,
                  100.0 * worst(load), rate);
    throw UsageError{std::string(line) + (least > 0 ? ": it takes " + std::to_string(least) + " buses" : "")};
  }
  section["buses"] = busesJson(map);
  // What it prints must load: the arm file with this section checks it as any arm file's.
  QJsonObject whole = own;
  whole["can"] = section;
  const QByteArray bytes = QJsonDocument(whole).toJson();
  io::loadArmFileFromBytes(path + " with the section printed", std::string_view(bytes.constData(), static_cast<std::size_t>(bytes.size())));
  printJson(section);
  return kOk;
}

}  // namespace cdhm::cli
