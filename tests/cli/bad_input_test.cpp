// Bad input everywhere (issue 9, item 4): one table over every file the programs read and every
// command-line argument of `cdhm` (each command), `cdhm-console`, `cdhm-armsim` and `cdhm-plot`.
// Each row runs the real program in a temporary directory of its own holding the row's files, and
// asserts:
//  - exit status 2 (bad input; not 1, not a crash, not a run);
//  - stderr names what, where and why: the row's substrings (the file, the field or line, the
//    reason, or the option and what it expects);
//  - nothing changed on disk: the directory (names, sizes, SHA-256 of every file, directories) is
//    the same after the run as before; a refused run creates no output directory, no partial file.
// Files chosen in the console's GUI (a recording, a path) are refused in dialogs that have tests of
// their own (ConsoleReplay.ARecordingThatDoesNotLoadLeavesTheConsoleLive, the trajectory panel's);
// the console's command line is here. CAN errors that need a bus (no arm answers, a missing
// interface) are in the `can` tests (ConsoleCommandLine.CanErrorsAreExitStatus2NamingWhatAndWhere,
// CdhmRunHardware.AMissingInterfaceSaysWhatToDo); the rows here are refused before anything opens.

#include <gtest/gtest.h>

#include <QCryptographicHash>
#include <QDir>
#include <QDirIterator>
#include <QFile>
#include <QFileInfo>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QTemporaryDir>
#include <cmath>
#include <functional>
#include <map>
#include <random>
#include <vector>

#include "tests/support/run_program.h"

namespace cdhm::test {
namespace {

// ---- what is on disk ----------------------------------------------------------------------------

/// Every entry under `root` (relative path) with its kind, size and content hash.
using DiskState = std::map<QString, QByteArray>;

DiskState diskState(const QString& root) {
  DiskState state;
  QDirIterator it(root, QDir::AllEntries | QDir::NoDotAndDotDot | QDir::Hidden | QDir::System,
                  QDirIterator::Subdirectories);
  const QDir base(root);
  while (it.hasNext()) {
    const QString path = it.next();
    const QFileInfo info = it.fileInfo();
    const QString rel = base.relativeFilePath(path);
    if (info.isSymLink()) {
      state[rel] = "link -> " + info.symLinkTarget().toUtf8();
    } else if (info.isDir()) {
      state[rel] = "dir";
    } else {
      QFile f(path);
      QByteArray hash = "unreadable";
      if (f.open(QIODevice::ReadOnly))
        hash = QCryptographicHash::hash(f.readAll(), QCryptographicHash::Sha256).toHex();
      state[rel] = "file " + QByteArray::number(info.size()) + " " + hash;
    }
  }
  return state;
}

/// What differs between two states, one line an entry ("" when nothing).
std::string changes(const DiskState& before, const DiskState& after) {
  std::string out;
  for (const auto& [name, what] : after) {
    const auto it = before.find(name);
    if (it == before.end())
      out += "  created " + name.toStdString() + " (" + what.left(20).toStdString() + ")\n";
    else if (it->second != what)
      out += "  changed " + name.toStdString() + "\n";
  }
  for (const auto& [name, what] : before)
    if (!after.count(name)) out += "  removed " + name.toStdString() + "\n";
  return out;
}

// ---- the files of the rows ----------------------------------------------------------------------

QByteArray readAll(const QString& path) {
  QFile f(path);
  EXPECT_TRUE(f.open(QIODevice::ReadOnly)) << path.toStdString();
  return f.readAll();
}

QJsonObject shippedArm() {
  static const QJsonObject arm =
      QJsonDocument::fromJson(readAll(QString(CDHM_RESOURCE_DIR) + "/arms/sjtu-cdhm12.json")).object();
  return arm;
}

QByteArray json(const QJsonObject& o) { return QJsonDocument(o).toJson(QJsonDocument::Compact); }

/// The shipped arm file with `edit` applied to it.
QByteArray armWith(const std::function<void(QJsonObject&)>& edit) {
  QJsonObject arm = shippedArm();
  edit(arm);
  return json(arm);
}

/// Replaces the value at the dotted `path` ("geometry.joints") of `o`, or removes it (undefined).
void setAt(QJsonObject& o, const QString& path, const QJsonValue& value) {
  const QString head = path.section('.', 0, 0), rest = path.section('.', 1);
  if (rest.isEmpty()) {
    if (value.isUndefined())
      o.remove(head);
    else
      o[head] = value;
    return;
  }
  QJsonObject child = o[head].toObject();
  setAt(child, rest, value);
  o[head] = child;
}

QByteArray armSet(const QString& path, const QJsonValue& value) {
  return armWith([&](QJsonObject& a) { setAt(a, path, value); });
}

/// The shipped arm reading its sensor mappings from the calibration file `name` (next to it).
QByteArray armUsingCalibration(const QString& name) {
  return armWith([&](QJsonObject& a) {
    QJsonObject s = a["sensors"].toObject();
    s.remove("calibration");
    s["calibration_file"] = name;
    a["sensors"] = s;
  });
}

// Pairs for the 24 sensors of the shipped arm through gain 50 + s/10, offset 2000 + s, with a
// count of noise: a data set `cdhm calibrate` fits (as calibrate_test.cpp's).
QByteArray goodPairs() {
  std::mt19937 rng(11);
  std::normal_distribution<double> g(0.0, 1.0);
  QByteArray csv = "joint,axis,reference_deg,counts\n";
  for (int s = 0; s < 24; ++s)
    for (int k = 0; k < 40; ++k) {
      const double a = -20.0 + 40.0 * k / 39, c = std::round(2000 + s + (50 + 0.1 * s) * a + g(rng));
      csv += QByteArray::number(s / 2 + 1) + "," + (s % 2 ? "beta" : "alpha") + "," +
             QByteArray::number(a, 'g', 12) + "," + QByteArray::number(c, 'g', 12) + "\n";
    }
  return csv;
}

// What the suite makes once with the programs themselves: a calibration file (`cdhm calibrate` on
// goodPairs()) and a recording (`cdhm record`, 1 s).
struct Made {
  QTemporaryDir dir;
  QJsonObject calibration;
  std::map<QString, QByteArray> recording;  // file name → bytes
};

const Made& made() {
  static Made* m = [] {
    auto* made = new Made;
    const QString d = made->dir.path();
    QFile pairs(d + "/pairs.csv");
    EXPECT_TRUE(pairs.open(QIODevice::WriteOnly));
    pairs.write(goodPairs());
    pairs.close();
    const ProgramResult cal = runProgram("cdhm", {"calibrate", "--data", d + "/pairs.csv", "--out", d + "/cal.json"});
    EXPECT_EQ(cal.code, 0) << cal.describe("cdhm calibrate");
    made->calibration = QJsonDocument::fromJson(readAll(d + "/cal.json")).object();
    const ProgramResult rec = runProgram("cdhm", {"record", "--out", d + "/rec", "--seconds", "1"});
    EXPECT_EQ(rec.code, 0) << rec.describe("cdhm record");
    for (const QString& f : QDir(d + "/rec").entryList(QDir::Files)) made->recording[f] = readAll(d + "/rec/" + f);
    return made;
  }();
  return *m;
}

QByteArray calibrationWith(const std::function<void(QJsonObject&)>& edit) {
  QJsonObject c = made().calibration;
  edit(c);
  return json(c);
}

/// Edits sensor `index` of the calibration file.
QByteArray calibrationSensorSet(int index, const QString& key, const QJsonValue& value) {
  return calibrationWith([&](QJsonObject& c) {
    QJsonArray sensors = c["sensors"].toArray();
    QJsonObject s = sensors[index].toObject();
    if (value.isUndefined())
      s.remove(key);
    else
      s[key] = value;
    sensors[index] = s;
    c["sensors"] = sensors;
  });
}

struct File {
  QString name;  ///< relative to the row's directory; parents are created
  QByteArray content;
};

/// The recording of made() as files under `dir`, with `replace` (name → bytes; an empty QByteArray
/// with isNull() removes the file).
std::vector<File> recordingWith(const QString& dir, const std::map<QString, QByteArray>& replace = {}) {
  std::vector<File> files;
  for (const auto& [name, bytes] : made().recording) {
    const auto it = replace.find(name);
    if (it == replace.end())
      files.push_back({dir + "/" + name, bytes});
    else if (!it->second.isNull())
      files.push_back({dir + "/" + name, it->second});
  }
  for (const auto& [name, bytes] : replace)
    if (!made().recording.count(name) && !bytes.isNull()) files.push_back({dir + "/" + name, bytes});
  return files;
}

/// The recorded telemetry.csv with the cell at (line, column), both 1-based, replaced.
QByteArray telemetryWithCell(int line, int column, const QByteArray& cell) {
  QList<QByteArray> lines = made().recording.at("telemetry.csv").split('\n');
  QList<QByteArray> cells = lines[line - 1].split(',');
  cells[column - 1] = cell;
  lines[line - 1] = cells.join(',');
  return lines.join('\n');
}

/// The recorded header.json with `key` replaced (undefined: removed).
QByteArray headerWith(const QString& key, const QJsonValue& value) {
  QJsonObject h = QJsonDocument::fromJson(made().recording.at("header.json")).object();
  if (value.isUndefined())
    h.remove(key);
  else
    h[key] = value;
  return json(h);
}

// Files several rows use.
const QByteArray kTruncated = R"({"format": "cdhm-arm", "version": 1, "name": )";
const QByteArray kNotJson = "this is not JSON\n";
const QByteArray kOkExperiment = R"({"name": "ok", "duration_s": 0.1})";
const QByteArray kOkTelemetry = "t_s,a,b\n0,1,2\n0.01,1.5,2.5\n";
const QByteArray kPathHeader = "x_m,y_m,z_m\n";

const QByteArray kEnvExperiment = R"({"name": "e", "duration_s": 0.1, "environment": "env.json"})";
const QByteArray kEnvHead = R"({"format": "cdhm-environment", "version": 1, "name": "t", "solids": [)";

// A sweep of e.json with `rest` (its grid, sample, …) after the name.
QByteArray sweepWith(const QByteArray& rest) {
  return R"({"format": "cdhm-sweep", "version": 1, "name": "s", "experiment": "e.json")" + (rest.isEmpty() ? QByteArray() : ", " + rest) + "}";
}

QByteArray experimentWithPath(const QByteArray& path_section) {
  return R"({"name": "p", "duration_s": 1, "path": )" + path_section + "}";
}

// ---- the table ----------------------------------------------------------------------------------

struct Case {
  QString program;          ///< in the build's bin directory
  QStringList args;         ///< run in the row's directory: relative names are its files
  std::vector<File> files;  ///< created there before the run
  QStringList expect;       ///< substrings of stderr (what, where, why)
};

std::vector<Case> table() {
  const QString arm = "arm.json", exp = "e.json", out = "out";
  const QStringList run_ok{"run", exp, "--out", out};
  const File ok_experiment{exp, kOkExperiment};
  const File pairs{"pairs.csv", goodPairs()};
  const File telemetry{"t.csv", kOkTelemetry};
  const QStringList plot_ok{"t.csv", "--out", "p.png", "--columns", "a"};
  const QStringList can2 = {"--can", "virtualcan:can0,can1"};
  const QStringList sweep_ok{"sweep", "s.json", "--out", out};
  // A file where a directory would have to be: nothing can be created below it.
  const File blocker{"blocker", "a file, not a directory\n"};
  std::vector<Case> t = {
      // ---- cdhm itself
      {"cdhm", {}, {}, {"usage: cdhm <command>"}},
      {"cdhm", {"frobnicate"}, {}, {"unknown command \"frobnicate\""}},

      // ---- the arm file (--arm of every program; its loader is shared, so most rows use one)
      {"cdhm", {"kinematics", "--arm", "absent.json"}, {}, {"absent.json: cannot be read: No such file or directory"}},
      {"cdhm", {"export-urdf", "--arm", "absent.json"}, {}, {"absent.json: cannot be read: No such file or directory"}},
      {"cdhm", {"export-urdf", "--out", "nodir/arm.urdf"}, {}, {"nodir/arm.urdf: cannot be written"}},
      {"cdhm", {"export-urdf", "--bogus"}, {}, {"Unknown option 'bogus'"}},
      {"cdhm", {"can-map", "--arm", "absent.json"}, {}, {"absent.json: cannot be read: No such file or directory"}},
      {"cdhm", {"can-map", "--arm", arm}, {{arm, kTruncated}}, {"arm.json: malformed JSON at line 1, column"}},
      {"cdhm", {"can-map", "--buses", "many"}, {}, {"--buses: must be a whole number from 1 to 16, not 'many'"}},
      {"cdhm", {"can-map", "--bitrate", "5000"}, {}, {"--bitrate: must be a whole number of bit/s from 10000 to 1000000, not '5000'"}},
      {"cdhm", {"can-map", "--bogus"}, {}, {"Unknown option 'bogus'"}},
      {"cdhm", {"kinematics", "--arm", "adir"}, {{"adir/x", "x"}}, {"adir: cannot be read"}},
      {"cdhm", {"kinematics", "--arm", arm}, {{arm, ""}}, {"arm.json: malformed JSON at line 1, column 1"}},
      {"cdhm", {"kinematics", "--arm", arm}, {{arm, kNotJson}}, {"arm.json: malformed JSON at line 1, column"}},
      {"cdhm", {"kinematics", "--arm", arm}, {{arm, kTruncated}}, {"arm.json: malformed JSON at line 1, column"}},
      {"cdhm", {"kinematics", "--arm", arm}, {{arm, "[1, 2]"}}, {"arm.json: the top level must be a JSON object"}},
      {"cdhm", {"kinematics", "--arm", arm}, {{arm, armSet("bogus", 1)}}, {"arm.json: bogus: is not a known field"}},
      {"cdhm", {"kinematics", "--arm", arm}, {{arm, armSet("geometry.bogus", 1)}}, {"arm.json: geometry.bogus: is not a known field"}},
      {"cdhm", {"kinematics", "--arm", arm}, {{arm, armSet("format", "cdhm-path")}}, {"arm.json: format: "}},
      {"cdhm", {"kinematics", "--arm", arm}, {{arm, armSet("version", 99)}}, {"arm.json: version: "}},
      {"cdhm", {"kinematics", "--arm", arm}, {{arm, armSet("geometry.joints", "twelve")}}, {"arm.json: geometry.joints: must be a number, got a string"}},
      {"cdhm", {"kinematics", "--arm", arm}, {{arm, armSet("geometry.joints", 0)}}, {"arm.json: geometry.joints: must be an integer in [1, 64], got 0"}},
      {"cdhm", {"kinematics", "--arm", arm}, {{arm, armSet("geometry.joints", 2.5)}}, {"arm.json: geometry.joints: "}},
      {"cdhm", {"kinematics", "--arm", arm}, {{arm, armSet("cables.ea_N", QJsonValue::Undefined)}}, {"arm.json: cables.ea_N: is missing"}},
      {"cdhm", {"kinematics", "--arm", arm}, {{arm, armSet("controller.rate_hz", -5)}}, {"arm.json: controller.rate_hz: must be in [1, 2000], got -5"}},
      {"cdhm", {"kinematics", "--arm", arm}, {{arm, armSet("controller.type", "pid")}}, {"arm.json: controller.type: ", "\"pid\""}},
      {"cdhm", {"kinematics", "--arm", arm}, {{arm, armSet("geometry.joint_limit_deg", 95)}}, {"arm.json: geometry.joint_limit_deg: "}},
      {"cdhm", {"kinematics", "--arm", arm}, {{arm, armUsingCalibration("nocal.json")}}, {"arm.json: sensors.calibration_file: ", "nocal.json\" does not exist"}},
      {"cdhm", {"kinematics", "--arm", arm},
       {{arm, armWith([](QJsonObject& a) { setAt(a, "sensors.calibration_file", "cal.json"); })}, {"cal.json", json(made().calibration)}},
       {"arm.json: sensors.calibration_file: cannot be combined with sensors.calibration"}},
      {"cdhm-console", {"--arm", arm}, {{arm, armSet("can.bogus", 1)}}, {"arm.json: can.bogus: is not a known field"}},
      // An arm of the family that cannot work (docs/arms.md): refused at load, or before the
      // simulated arm is made, naming the file and the numbers.
      {"cdhm", {"kinematics", "--arm", arm}, {{arm, armSet("cables.pretension_N", 30)}},
       {"arm.json: cables.pretension_N: 30.0 N is too little", "it takes at least 35.6 N"}},
      {"cdhm-console", {"--arm", arm}, {{arm, armSet("cables.pretension_N", 95)}},
       {"arm.json: cables.pretension_N: 95.0 N is too much", "buckles at 89.8 N"}},
      {"cdhm", {"run", "exp.json", "--arm", arm, "--out", "out"}, {{arm, armSet("cables.ea_N", 45e6)}, {"exp.json", kOkExperiment}},
       {"arm.json: sim.timestep_s: even 1.5625e-05 s (0.001 s in 64 steps) grows the stiffest cable-link mode"}},
      {"cdhm-console", {"--arm", arm}, {{arm, armSet("cables.ea_N", 45e6)}},
       {"arm.json: sim.timestep_s: even 1.5625e-05 s (0.001 s in 64 steps)"}},
      {"cdhm-armsim", {"--can", "virtualcan:can0,can1", "--arm", arm}, {{arm, armSet("can.buses", "can0")}}, {"arm.json: can.buses: "}},

      // ---- the calibration file (the arm file's sensors.calibration_file)
      {"cdhm", {"kinematics", "--arm", arm}, {{arm, armUsingCalibration("cal.json")}, {"cal.json", kNotJson}}, {"cal.json: malformed JSON"}},
      {"cdhm", {"kinematics", "--arm", arm}, {{arm, armUsingCalibration("cal.json")}, {"cal.json", "{}"}}, {"cal.json: ", "is missing"}},
      {"cdhm", {"kinematics", "--arm", arm},
       {{arm, armUsingCalibration("cal.json")}, {"cal.json", calibrationWith([](QJsonObject& c) { c.remove("version"); })}},
       {"cal.json: version: is missing"}},
      {"cdhm", {"kinematics", "--arm", arm},
       {{arm, armUsingCalibration("cal.json")}, {"cal.json", calibrationWith([](QJsonObject& c) { c["arm"] = "another arm"; })}},
       {"cal.json: arm: is \"another arm\"", "a calibration of another arm"}},
      {"cdhm", {"kinematics", "--arm", arm},
       {{arm, armUsingCalibration("cal.json")}, {"cal.json", calibrationWith([](QJsonObject& c) { c["bogus"] = 1; })}},
       {"cal.json: bogus: is not a known field"}},
      {"cdhm", {"kinematics", "--arm", arm},
       {{arm, armUsingCalibration("cal.json")}, {"cal.json", calibrationSensorSet(3, "gain_counts_per_deg", "fifty")}},
       {"cal.json: sensors[3].gain_counts_per_deg: must be a number, got a string"}},
      {"cdhm", {"kinematics", "--arm", arm},
       {{arm, armUsingCalibration("cal.json")}, {"cal.json", calibrationSensorSet(0, "joint", 13)}},
       {"cal.json: sensors[0].joint: "}},
      {"cdhm", {"kinematics", "--arm", arm},
       {{arm, armUsingCalibration("cal.json")}, {"cal.json", calibrationSensorSet(5, "axis", "gamma")}},
       {"cal.json: sensors[5].axis: "}},
      {"cdhm", {"kinematics", "--arm", arm},
       {{arm, armUsingCalibration("cal.json")},
        {"cal.json", calibrationWith([](QJsonObject& c) {
           QJsonArray s = c["sensors"].toArray();
           s.removeLast();
           c["sensors"] = s;
         })}},
       {"cal.json: sensors: ", "joint 12 beta"}},
      {"cdhm", {"kinematics", "--arm", arm},
       {{arm, armUsingCalibration("cal.json")}, {"cal.json", calibrationSensorSet(2, "usable", false)}},
       {"cal.json: sensors[2].usable: is false but the sensor has no flags saying why"}},
      {"cdhm-console", {"--arm", arm},
       {{arm, armUsingCalibration("cal.json")}, {"cal.json", calibrationSensorSet(0, "board", 0x44)}},
       {"cal.json: sensors[0]", "recalibrate after rewiring"}},

      // ---- cdhm kinematics: its arguments
      {"cdhm", {"kinematics", "--angles-deg", "10,x"}, {}, {"--angles-deg: entry 2 (\"x\") is not a number"}},
      {"cdhm", {"kinematics", "--angles-deg", ""}, {}, {"--angles-deg: entry 1 (\"\") is not a number"}},
      {"cdhm", {"kinematics", "--angles-deg", "40"}, {}, {"--angles-deg: entry 1", "joint 1 alpha", "beyond the joint limit"}},
      {"cdhm", {"kinematics", "--angles-deg", QString("1,").repeated(24) + "1"}, {}, {"--angles-deg: 25 angles given, the arm has 24"}},
      {"cdhm", {"kinematics", "--angles-deg"}, {}, {"Missing value after '--angles-deg'"}},
      {"cdhm", {"kinematics", "--feed-m", "3"}, {}, {"--feed-m 3", "outside the feed travel"}},
      {"cdhm", {"kinematics", "--feed-m", "0.1,0.2"}, {}, {"--feed-m takes one number"}},
      {"cdhm", {"kinematics", "--feed-m", "nan"}, {}, {"--feed-m: entry 1 (\"nan\") is not a number"}},
      {"cdhm", {"kinematics", "--bogus"}, {}, {"Unknown option 'bogus'"}},
      {"cdhm", {"kinematics", "extra"}, {}, {"unexpected argument \"extra\""}},

      // ---- cdhm sim-check
      {"cdhm", {"sim-check", "--settle-s", "-1"}, {}, {"--settle-s takes one number in [0, 60]"}},
      {"cdhm", {"sim-check", "--settle-s", "61"}, {}, {"--settle-s takes one number in [0, 60]"}},
      {"cdhm", {"sim-check", "--settle-s", "soon"}, {}, {"--settle-s: entry 1 (\"soon\") is not a number"}},
      {"cdhm", {"sim-check", "--arm", arm}, {{arm, kTruncated}}, {"arm.json: malformed JSON"}},
      {"cdhm", {"sim-check", "--bogus"}, {}, {"Unknown option 'bogus'"}},
      {"cdhm", {"sim-check", "extra"}, {}, {"unexpected argument \"extra\""}},

      // ---- cdhm record
      {"cdhm", {"record", "--seconds", "1"}, {}, {"missing --out DIR"}},
      {"cdhm", {"record", "--out", out, "--seconds", "0"}, {}, {"--seconds takes one number in (0, 3600]"}},
      {"cdhm", {"record", "--out", out, "--seconds", "3601"}, {}, {"--seconds takes one number in (0, 3600]"}},
      {"cdhm", {"record", "--out", out, "--seconds", "x"}, {}, {"--seconds: entry 1 (\"x\") is not a number"}},
      {"cdhm", {"record", "--out", out, "--cycles", "0"}, {}, {"--cycles takes one whole number in [1, 360000]"}},
      {"cdhm", {"record", "--out", out, "--cycles", "2.5"}, {}, {"--cycles takes one whole number in [1, 360000]"}},
      {"cdhm", {"record", "--out", out, "--cycles", "10", "--seconds", "1"}, {}, {"--cycles and --seconds exclude each other"}},
      {"cdhm", {"record", "--out"}, {}, {"Missing value after '--out'"}},
      {"cdhm", {"record", "--out", out, "--arm", arm}, {{arm, armSet("geometry.joints", 0)}}, {"arm.json: geometry.joints: "}},
      {"cdhm", {"record", "--out", "blocker/rec", "--seconds", "1"}, {blocker}, {"--out: blocker/rec: cannot create the recording directory"}},
      {"cdhm", {"record", "--out", out, "--bogus"}, {}, {"Unknown option 'bogus'"}},

      // ---- cdhm run: the experiment file
      {"cdhm", {"run", "absent.json", "--out", out}, {}, {"absent.json: cannot be read: No such file or directory"}},
      {"cdhm", run_ok, {{exp, ""}}, {"e.json: "}},
      {"cdhm", run_ok, {{exp, kNotJson}}, {"e.json: malformed JSON at line 1"}},
      {"cdhm", run_ok, {{exp, R"({"name": "x", "duration_s": 1,)"}}, {"e.json: malformed JSON"}},
      {"cdhm", run_ok, {{exp, "[]"}}, {"e.json: the top level must be a JSON object"}},
      {"cdhm", run_ok, {{exp, R"({"name": "x", "duration_s": 1, "bogus": 1})"}}, {"e.json: bogus: is not a known field"}},
      {"cdhm", run_ok, {{exp, R"({"name": "x"})"}}, {"e.json: duration_s: is missing"}},
      {"cdhm", run_ok, {{exp, R"({"name": "x", "duration_s": "long"})"}}, {"e.json: duration_s: must be a number, got a string"}},
      {"cdhm", run_ok, {{exp, R"({"name": "x", "duration_s": -1})"}}, {"e.json: duration_s: must be > 0"}},
      {"cdhm", run_ok, {{exp, R"({"name": "x", "duration_s": 5, "targets": [{"t_s": 1, "joint": 13, "alpha_deg": 5}]})"}},
       {"e.json: targets[0].joint: unknown joint 13"}},
      {"cdhm", run_ok, {{exp, R"({"name": "x", "duration_s": 5, "targets": [{"t_s": 1, "joint": 1, "alpha_deg": 40}]})"}},
       {"e.json: targets[0].alpha_deg: "}},
      {"cdhm", run_ok, {{exp, R"({"name": "x", "duration_s": 5, "targets": {"t_s": 1}})"}}, {"e.json: targets: "}},
      {"cdhm", run_ok, {{exp, R"({"name": "x", "duration_s": 5, "controller": {"type": "pid"}})"}},
       {"e.json: controller.type: unknown controller \"pid\" (known: puller-follower, angle-only, puller-follower-ff)"}},
      {"cdhm", run_ok, {{exp, R"({"name": "x", "duration_s": 5, "controller": {"k_theta_per_s": -1}})"}}, {"e.json: controller.k_theta_per_s: "}},
      {"cdhm", run_ok, {{exp, R"({"name": "x", "duration_s": 5, "waveforms": [{"joint": 1, "axis": "alpha", "shape": "square", "amplitude_deg": 2, "period_s": 4}]})"}},
       {"e.json: waveforms[0].shape: ", "\"square\""}},
      {"cdhm", run_ok, {{exp, R"({"name": "x", "duration_s": 5, "waveforms": [{"joint": 1, "axis": "gamma", "shape": "sine", "amplitude_deg": 2, "period_s": 4}]})"}},
       {"e.json: waveforms[0].axis: "}},
      {"cdhm", run_ok, {{exp, R"({"name": "x", "duration_s": 5, "sim": {"seed": -3}})"}}, {"e.json: sim.seed: "}},
      {"cdhm", run_ok, {{exp, experimentWithPath(R"({"preset": "arc", "file": "p.csv", "feed_speed_mm_s": 20})")}},
       {"e.json: path: give exactly one of waypoints_m, file and preset"}},
      {"cdhm", run_ok, {{exp, experimentWithPath(R"({"preset": "zigzag", "feed_speed_mm_s": 20})")}}, {"e.json: path.preset: ", "zigzag"}},
      {"cdhm", run_ok, {{exp, experimentWithPath(R"({"waypoints_m": [[2, 0, 0], [2.1, "y", 0]], "feed_speed_mm_s": 20})")}},
       {"e.json: path.waypoints_m[1]"}},
      {"cdhm", run_ok, {{exp, experimentWithPath(R"({"preset": "arc", "feed_speed_mm_s": -20})")}}, {"e.json: path.feed_speed_mm_s: "}},

      // ---- path files (an experiment's path.file): CSV
      {"cdhm", run_ok, {{exp, experimentWithPath(R"({"file": "p.csv", "feed_speed_mm_s": 20})")}},
       {"e.json: path.file: ", "p.csv: cannot be opened for reading"}},
      {"cdhm", run_ok, {{exp, experimentWithPath(R"({"file": "p.csv", "feed_speed_mm_s": 20})")}, {"p.csv", kPathHeader + "2,0,0\n2.1,abc,0\n"}},
       {"e.json: path.file: ", "p.csv line 3, column 2 (y_m): \"abc\" is not a number"}},
      {"cdhm", run_ok, {{exp, experimentWithPath(R"({"file": "p.csv", "feed_speed_mm_s": 20})")}, {"p.csv", kPathHeader + "2,0\n2.1,0,0\n"}},
       {"e.json: path.file: ", "p.csv line 2"}},
      {"cdhm", run_ok, {{exp, experimentWithPath(R"({"file": "p.csv", "feed_speed_mm_s": 20})")}, {"p.csv", kPathHeader + "2,0,0\n"}},
       {"e.json: path.file: ", "p.csv", "2 waypoints"}},
      {"cdhm", run_ok, {{exp, experimentWithPath(R"({"file": "p.csv", "feed_speed_mm_s": 20})")}, {"p.csv", ""}},
       {"e.json: path.file: ", "p.csv"}},
      {"cdhm", run_ok, {{exp, experimentWithPath(R"({"file": "p.csv", "feed_speed_mm_s": 20})")}, {"p.csv", kPathHeader + "2,0,0\n1e6,0,0\n"}},
       {"e.json: path.file: ", "p.csv line 3"}},
      {"cdhm", run_ok, {{exp, experimentWithPath(R"({"file": "p.csv", "feed_speed_mm_s": 20})")}, {"p.csv", kPathHeader + "2,0,0\n2,0,0\n2.2,0,0\n"}},
       {"e.json: path.file: ", "p.csv line 3"}},
      // ... and JSON
      {"cdhm", run_ok, {{exp, experimentWithPath(R"({"file": "p.json", "feed_speed_mm_s": 20})")}, {"p.json", R"({"format": "cdhm-path")"}},
       {"e.json: path.file: ", "p.json: malformed JSON"}},
      {"cdhm", run_ok, {{exp, experimentWithPath(R"({"file": "p.json", "feed_speed_mm_s": 20})")},
                        {"p.json", R"({"format": "cdhm-path", "version": 1, "waypoints_m": [[2, 0, 0], [2.2, 0, 0]], "bogus": 1})"}},
       {"e.json: path.file: ", "p.json: bogus: is not a known field"}},
      {"cdhm", run_ok, {{exp, experimentWithPath(R"({"file": "p.json", "feed_speed_mm_s": 20})")},
                        {"p.json", R"({"format": "cdhm-path", "version": 1, "waypoints_m": [[2, 0, 0], [2.2, "0", 0]]})"}},
       {"e.json: path.file: ", "p.json: waypoints_m[1]"}},
      {"cdhm", run_ok, {{exp, experimentWithPath(R"({"file": "p.json", "feed_speed_mm_s": 20})")},
                        {"p.json", R"({"format": "cdhm-arm", "version": 1, "waypoints_m": [[2, 0, 0], [2.2, 0, 0]]})"}},
       {"e.json: path.file: ", "p.json: format: "}},
      {"cdhm", run_ok, {{exp, experimentWithPath(R"({"file": "p.json", "feed_speed_mm_s": 20})")},
                        {"p.json", R"({"format": "cdhm-path", "version": 1, "waypoints_m": [[2, 0, 0], [2.2, 0, 0]], "markers": [{"name": "M", "waypoint": 7}]})"}},
       {"e.json: path.file: ", "p.json: markers[0]: marker \"M\" is on waypoint 7, but the path has waypoints 0..1"}},

      // ---- cdhm run: its arguments
      {"cdhm", {"run", "--out", out}, {}, {"missing EXPERIMENT.json"}},
      {"cdhm", {"run", exp}, {ok_experiment}, {"missing --out DIR"}},
      {"cdhm", {"run", exp, "--out"}, {ok_experiment}, {"Missing value after '--out'"}},
      {"cdhm", {"run", exp, exp, "--out", out}, {ok_experiment}, {"unexpected argument \"e.json\""}},
      {"cdhm", {"run", exp, "--out", "blocker/out"}, {ok_experiment, blocker}, {"--out blocker/out: cannot be created: ", "blocker is a file, not a directory"}},
      {"cdhm", {"run", exp, "--out", "blocker"}, {ok_experiment, blocker}, {"--out blocker: cannot be created: ", "blocker is a file, not a directory"}},
      {"cdhm", {"run", exp, "--out", out, "--arm", arm}, {ok_experiment, {arm, armSet("geometry.joints", 0)}}, {"arm.json: geometry.joints: "}},
      {"cdhm", {"run", exp, "--out", out, "--can-log", "c.log"}, {ok_experiment}, {"--can-log, --connect-timeout, --home-feed and --drive-mode need --hardware"}},
      {"cdhm", {"run", exp, "--out", out, "--connect-timeout", "3"}, {ok_experiment}, {"--can-log, --connect-timeout, --home-feed and --drive-mode need --hardware"}},
      {"cdhm", {"run", exp, "--out", out, "--home-feed"}, {ok_experiment}, {"--can-log, --connect-timeout, --home-feed and --drive-mode need --hardware"}},
      {"cdhm", {"run", exp, "--out", out, "--hardware", "virtualcan:can0,can1", "--drive-mode", "velocity"}, {ok_experiment},
       {"--drive-mode must be position or interpolated, got \"velocity\""}},
      {"cdhm", {"run", exp, "--out", out, "--hardware", "virtualcan:can0,can1,can2,can3,can4"}, {ok_experiment},
       {"--hardware ", "5 interfaces for the arm file's 4 buses"}},
      {"cdhm", {"run", exp, "--out", out, "--hardware", ":can0"}, {ok_experiment}, {"--hardware ", "expected <plugin>[:<interfaces>]"}},
      {"cdhm", {"run", exp, "--out", out, "--hardware", "nosuchcan:can0,can1"}, {ok_experiment},
       {"--hardware nosuchcan:can0,can1: no CAN plugin \"nosuchcan\"", "socketcan", "virtualcan"}},
      {"cdhm", {"run", exp, "--out", out, "--hardware", "virtualcan:can0,can1", "--arm", arm},
       {ok_experiment, {arm, armSet("can", QJsonValue::Undefined)}}, {"--hardware: arm.json has no can section"}},
      {"cdhm", {"run", exp, "--out", out, "--hardware", "virtualcan:can0,can1", "--connect-timeout", "x"}, {ok_experiment},
       {"--connect-timeout must be in (0, 60] s"}},
      {"cdhm", {"run", exp, "--out", out, "--hardware", "virtualcan:can0,can1", "--connect-timeout", "0"}, {ok_experiment},
       {"--connect-timeout must be in (0, 60] s"}},
      {"cdhm", {"run", exp, "--out", out, "--hardware", "virtualcan:can0,can1"},
       {{exp, R"({"name": "fast", "duration_s": 1, "controller": {"rate_hz": 400}})"}},
       {"--hardware \"virtualcan:can0,can1\": the control rate 400 Hz would load the buses beyond 70 %"}},
      {"cdhm", {"run", exp, "--out", out, "--bogus"}, {ok_experiment}, {"Unknown option 'bogus'"}},

      // ---- calibration pairs (cdhm calibrate --data)
      {"cdhm", {"calibrate", "--data", "absent.csv", "--out", "cal.json"}, {}, {"absent.csv: cannot be read"}},
      {"cdhm", {"calibrate", "--data", "p.csv", "--out", "cal.json"}, {{"p.csv", ""}}, {"p.csv: is empty: expected the header \"joint,axis,reference_deg,counts\""}},
      {"cdhm", {"calibrate", "--data", "p.csv", "--out", "cal.json"}, {{"p.csv", "a,b\n1,2\n"}},
       {"p.csv: line 1: must be the header \"joint,axis,reference_deg,counts\", got \"a,b\""}},
      {"cdhm", {"calibrate", "--data", "p.csv", "--out", "cal.json"}, {{"p.csv", "joint,axis,reference_deg,counts\n1,alpha,0\n"}},
       {"p.csv: line 2: must have 4 columns"}},
      {"cdhm", {"calibrate", "--data", "p.csv", "--out", "cal.json"}, {{"p.csv", "joint,axis,reference_deg,counts\n1,alpha,0,2000\n1,gamma,1,2000\n"}},
       {"p.csv: line 3: axis: must be alpha or beta, got \"gamma\""}},
      {"cdhm", {"calibrate", "--data", "p.csv", "--out", "cal.json"}, {{"p.csv", "joint,axis,reference_deg,counts\n13,alpha,0,2000\n"}},
       {"p.csv: line 2: joint: must be a joint of this arm (1..12), got \"13\""}},
      {"cdhm", {"calibrate", "--data", "p.csv", "--out", "cal.json"}, {{"p.csv", "joint,axis,reference_deg,counts\n1,alpha,x,2000\n"}},
       {"p.csv: line 2: joint 1 alpha: reference_deg must be a finite number, got \"x\""}},
      {"cdhm", {"calibrate", "--data", "p.csv", "--out", "cal.json"}, {{"p.csv", "joint,axis,reference_deg,counts\n1,alpha,1,inf\n"}},
       {"p.csv: line 2: joint 1 alpha: counts must be a finite number, got \"inf\""}},
      // A data set the fit refuses (too few points for every sensor but one): nothing written.
      {"cdhm", {"calibrate", "--data", "p.csv", "--out", "cal.json"}, {{"p.csv", "joint,axis,reference_deg,counts\n1,alpha,0,2000\n"}},
       {"p.csv: joint 1 alpha: too few points: 1 (at least 10 needed)", "24 of 24 sensors refused; cal.json not written"}},

      // ---- cdhm calibrate: its arguments
      {"cdhm", {"calibrate", "--out", "cal.json"}, {}, {"give one of --sim or --data PAIRS.csv"}},
      {"cdhm", {"calibrate", "--sim", "--data", "pairs.csv", "--out", "cal.json"}, {pairs}, {"give one of --sim or --data PAIRS.csv"}},
      {"cdhm", {"calibrate", "--data", "pairs.csv"}, {pairs}, {"missing --out CAL.json"}},
      {"cdhm", {"calibrate", "--data", "pairs.csv", "--out"}, {pairs}, {"Missing value after '--out'"}},
      {"cdhm", {"calibrate", "--data", "pairs.csv", "--out", "cal.json", "--seed", "3"}, {pairs}, {"--seed applies to --sim only"}},
      {"cdhm", {"calibrate", "--data", "pairs.csv", "--out", "cal.json", "--pairs-out", "x.csv"}, {pairs}, {"--pairs-out applies to --sim only"}},
      {"cdhm", {"calibrate", "--sim", "--out", "cal.json", "--sensor-error", "2"}, {}, {"--sensor-error takes GAIN_PCT,OFFSET_COUNTS"}},
      {"cdhm", {"calibrate", "--sim", "--out", "cal.json", "--sensor-error", "2,x"}, {}, {"--sensor-error: entry 2 (\"x\") is not a number"}},
      {"cdhm", {"calibrate", "--sim", "--out", "cal.json", "--sensor-error", "60,1"}, {}, {"--sensor-error takes GAIN_PCT,OFFSET_COUNTS", "[0, 50] %"}},
      {"cdhm", {"calibrate", "--sim", "--out", "cal.json", "--amplitude-deg", "40"}, {}, {"--amplitude-deg takes one number in [1, 28]"}},
      {"cdhm", {"calibrate", "--sim", "--out", "cal.json", "--levels", "2.5"}, {}, {"--levels takes an integer"}},
      {"cdhm", {"calibrate", "--sim", "--out", "cal.json", "--levels", "1"}, {}, {"--levels takes one number in [2, 100]"}},
      {"cdhm", {"calibrate", "--sim", "--out", "cal.json", "--samples", "0"}, {}, {"--samples takes one number in [1, 10000]"}},
      {"cdhm", {"calibrate", "--sim", "--out", "cal.json", "--seed", "-1"}, {}, {"--seed takes one number in [0, 2e+09]"}},
      {"cdhm", {"calibrate", "--data", "pairs.csv", "--out", "cal.json", "--min-points", "x"}, {pairs}, {"--min-points: entry 1 (\"x\") is not a number"}},
      {"cdhm", {"calibrate", "--data", "pairs.csv", "--out", "cal.json", "--min-points", "2"}, {pairs}, {"--min-points takes one number in [3, 1e+06]"}},
      {"cdhm", {"calibrate", "--data", "pairs.csv", "--out", "cal.json", "--outlier-k", "0"}, {pairs}, {"--outlier-k takes one number in [1, 100]"}},
      {"cdhm", {"calibrate", "--data", "pairs.csv", "--out", "cal.json", "--max-residual-deg", "0"}, {pairs}, {"--max-residual-deg takes one number in [1e-06, 10]"}},
      {"cdhm", {"calibrate", "--data", "pairs.csv", "--out", "cal.json", "--min-span-deg", "181"}, {pairs}, {"--min-span-deg takes one number in [0, 180]"}},
      {"cdhm", {"calibrate", "--data", "pairs.csv", "--out", "cal.json", "--arm", arm}, {pairs, {arm, kNotJson}}, {"arm.json: malformed JSON"}},
      {"cdhm", {"calibrate", "--data", "pairs.csv", "--out", "cal.json", "--bogus"}, {pairs}, {"Unknown option 'bogus'"}},
      {"cdhm", {"calibrate", "--data", "pairs.csv", "--out", "cal.json", "extra"}, {pairs}, {"unexpected argument \"extra\""}},

      // ---- recordings (cdhm replay RECORDING_DIR)
      {"cdhm", {"replay", "absent", "--out", out}, {}, {"absent: no such directory"}},
      {"cdhm", {"replay", "rec", "--out", out}, {{"rec/notes.txt", "x"}}, {"rec/header.json: missing"}},
      {"cdhm", {"replay", "rec", "--out", out}, recordingWith("rec", {{"header.json", R"({"arm_file": )"}}), {"rec/header.json: malformed JSON"}},
      {"cdhm", {"replay", "rec", "--out", out}, recordingWith("rec", {{"header.json", headerWith("arm_file", QJsonValue::Undefined)}}),
       {"rec/header.json: arm_file: is missing: give --arm"}},
      {"cdhm", {"replay", "rec", "--out", out}, recordingWith("rec", {{"header.json", headerWith("arm_file", "gone/arm.json")}}),
       {"rec/header.json: arm_file: \"gone/arm.json\" does not exist here: give --arm"}},
      {"cdhm", {"replay", "rec", "--out", out}, [&] {
         auto f = recordingWith("rec", {{"header.json", headerWith("arm_file", "arm.json")}});
         f.push_back({arm, kTruncated});
         return f;
       }(),
       {"arm.json: malformed JSON"}},
      {"cdhm", {"replay", "rec", "--out", out}, recordingWith("rec", {{"telemetry.csv", QByteArray()}}), {"rec/telemetry.csv: cannot be read"}},
      {"cdhm", {"replay", "rec", "--out", out}, recordingWith("rec", {{"telemetry.csv", "t_s,x\n0,1\n"}}),
       {"rec/telemetry.csv: line 1: not the telemetry header of the arm"}},
      {"cdhm", {"replay", "rec", "--out", out}, recordingWith("rec", {{"telemetry.csv", telemetryWithCell(6, 4, "oops")}}),
       {"rec/telemetry.csv: line 6, column 4 (\"oops\"): not a number"}},
      {"cdhm", {"replay", "rec", "--out", out}, recordingWith("rec", {{"controller.jsonl", QByteArray()}}), {"rec/controller.jsonl: cannot be read"}},
      {"cdhm", {"replay", "rec", "--out", out}, recordingWith("rec", {{"controller.jsonl", "{\"kind\": \"state\", \"cycle\": \n"}}), {"rec/controller.jsonl: line 1"}},
      {"cdhm", {"replay", "rec", "--out", out, "--arm", arm}, [&] {
         auto f = recordingWith("rec");
         f.push_back({arm, armSet("geometry.joints", 6)});
         return f;
       }(),
       {"arm.json: geometry.cables: must be 3 x geometry.joints"}},

      // ---- MCAP recordings (cdhm replay FILE.mcap, a directory recorded without the CSV)
      {"cdhm", {"replay", "rec/recording.mcap", "--out", out}, recordingWith("rec", {{"recording.mcap", [] {
         QByteArray b = made().recording.at("recording.mcap");
         b[b.size() / 2] = static_cast<char>(b[b.size() / 2] ^ 0x20);
         return b;
       }()}}),
       {"rec/recording.mcap: byte "}},
      {"cdhm", {"replay", "rec/recording.mcap", "--out", out}, recordingWith("rec", {{"recording.mcap", made().recording.at("recording.mcap").left(40)}}),
       {"rec/recording.mcap: metadata: no cdhm.recording record"}},
      {"cdhm", {"replay", "x.mcap", "--out", out}, {{"x.mcap", "not an MCAP file\n"}},
       {"x.mcap: neither a recording directory (with header.json) nor an MCAP file"}},
      {"cdhm", {"replay", "rec", "--out", out}, recordingWith("rec", {{"telemetry.csv", QByteArray()}, {"controller.jsonl", QByteArray()},
                                                                     {"header.json", headerWith("files", QJsonObject{{"mcap", "recording.mcap"}})},
                                                                     {"recording.mcap", QByteArray("\x89MCAP0\r\n", 8)}}),
       {"rec/recording.mcap: metadata: no cdhm.recording record"}},
      // ---- cdhm-plot on an MCAP recording
      {"cdhm-plot", {"r.mcap", "--out", "p.png", "--columns", "a"}, {{"r.mcap", made().recording.at("recording.mcap")}},
       {"r.mcap is an MCAP file: give --topic"}},
      {"cdhm-plot", {"r.mcap", "--out", "p.png", "--columns", "a", "--topic", "/x"}, {{"r.mcap", made().recording.at("recording.mcap")}},
       {"--topic: r.mcap has no topic \"/x\" (it has: /arm/joints"}},
      {"cdhm-plot", {"r.mcap", "--out", "p.png", "--columns", "measured_rad[", "--topic", "/arm/joints"},
       {{"r.mcap", made().recording.at("recording.mcap")}}, {"--columns: \"measured_rad[\" is not a path"}},
      {"cdhm-plot", {"r.mcap", "--out", "p.png", "--columns", "measured_rad[99]", "--topic", "/arm/joints"},
       {{"r.mcap", made().recording.at("recording.mcap")}}, {"--columns: \"measured_rad[99]\" is no number in /arm/joints's messages"}},
      {"cdhm-plot", {"t.csv", "--out", "p.png", "--columns", "a", "--topic", "/arm/joints"}, {telemetry}, {"--topic: t.csv is not an MCAP file"}},
      // ---- cdhm convert, cdhm run --mcap
      {"cdhm", {"convert", "rec"}, recordingWith("rec"), {"missing --mcap FILE"}},
      {"cdhm", {"convert", "--mcap", "x.mcap"}, {}, {"missing RECORDING_DIR"}},
      {"cdhm", {"convert", "absent", "--mcap", "x.mcap"}, {}, {"RECORDING_DIR: absent is not a directory"}},
      {"cdhm", {"convert", "rec", "--mcap", "nodir/x.mcap"}, recordingWith("rec"), {"--mcap: the directory of nodir/x.mcap does not exist"}},
      {"cdhm", {"convert", "rec", "--mcap", "adir"}, [] {
         auto f = recordingWith("rec");
         f.push_back({"adir/x", "x"});
         return f;
       }(),
       {"--mcap: adir is a directory"}},
      {"cdhm", {"convert", "rec", "--mcap", "x.mcap"}, recordingWith("rec", {{"telemetry.csv", telemetryWithCell(6, 4, "oops")}}),
       {"rec/telemetry.csv: line 6, column 4"}},
      {"cdhm", {"run", exp, "--out", out, "--mcap", "nodir/x.mcap"}, {ok_experiment}, {"--mcap: the directory of nodir/x.mcap does not exist"}},

      // ---- cdhm replay: its arguments
      {"cdhm", {"replay", "--out", out}, {}, {"missing RECORDING_DIR"}},
      {"cdhm", {"replay", "rec"}, recordingWith("rec"), {"missing --out DIR"}},
      {"cdhm", {"replay", "rec", "--out", out, "--gains", "k_theta"}, recordingWith("rec"), {"--gains: item 1 \"k_theta\": expected KEY=VALUE"}},
      {"cdhm", {"replay", "rec", "--out", out, "--gains", "k_theta=3,k_eps=fast"}, recordingWith("rec"),
       {"--gains: item 2 \"k_eps=fast\": \"fast\" is not a finite number"}},
      {"cdhm", {"replay", "rec", "--out", out, "--gains", "k_gamma=1"}, recordingWith("rec"), {"--gains: item 1 \"k_gamma=1\": unknown key \"k_gamma\""}},
      {"cdhm", {"replay", "rec", "--out", out, "--gains", "k_theta=-1"}, recordingWith("rec"), {"--gains: ", "k_theta"}},
      {"cdhm", {"replay", "rec", "--out", out, "--controller", "pid"}, recordingWith("rec"), {"--controller: unknown controller \"pid\""}},
      {"cdhm", {"replay", "rec", "--out", out, "--arm", "absent.json"}, recordingWith("rec"), {"absent.json: cannot be read"}},
      {"cdhm", {"replay", "rec", "extra", "--out", out}, recordingWith("rec"), {"unexpected argument \"extra\""}},
      {"cdhm", {"replay", "rec", "--out", out, "--bogus"}, recordingWith("rec"), {"Unknown option 'bogus'"}},

      // ---- telemetry CSV (cdhm-plot)
      {"cdhm-plot", {"absent.csv", "--out", "p.png", "--columns", "a"}, {}, {"absent.csv: cannot be read"}},
      {"cdhm-plot", plot_ok, {{"t.csv", ""}}, {"t.csv: line 1: not a telemetry header (first column t_s)"}},
      {"cdhm-plot", plot_ok, {{"t.csv", "time,a\n0,1\n"}}, {"t.csv: line 1: not a telemetry header (first column t_s)"}},
      {"cdhm-plot", plot_ok, {{"t.csv", "t_s,a,b\n0,1,2\n0.1,1\n"}}, {"t.csv: line 3: 2 columns, the header has 3"}},
      {"cdhm-plot", plot_ok, {{"t.csv", "t_s,a,b\n0,1,2\nsoon,1,2\n"}}, {"t.csv: line 3, column 1: not a number"}},
      {"cdhm-plot", plot_ok, {{"t.csv", "t_s,a\n"}}, {"t.csv: no rows in the time range"}},
      // ... and its arguments
      {"cdhm-plot", {"t.csv", "--out", "p.png", "--columns", "nope"}, {telemetry}, {"--columns: \"nope\" is not a column of t.csv"}},
      {"cdhm-plot", {"t.csv", "--out", "p.png", "--columns", "a,"}, {telemetry}, {"--columns: \"\" is not a column of t.csv"}},
      {"cdhm-plot", {"t.csv", "--out", "p.png"}, {telemetry}, {"missing --columns LIST"}},
      {"cdhm-plot", {"t.csv", "--columns", "a"}, {telemetry}, {"missing --out FILE.png"}},
      {"cdhm-plot", {"--out", "p.png", "--columns", "a"}, {}, {"expects exactly one TELEMETRY.csv"}},
      {"cdhm-plot", {"t.csv", "t.csv", "--out", "p.png", "--columns", "a"}, {telemetry}, {"expects exactly one TELEMETRY.csv"}},
      {"cdhm-plot", plot_ok + QStringList{"--size", "9x9"}, {telemetry}, {"--size: expected WxH between 100 and 8000 pixels, got \"9x9\""}},
      {"cdhm-plot", plot_ok + QStringList{"--size", "wide"}, {telemetry}, {"--size: expected WxH", "\"wide\""}},
      {"cdhm-plot", plot_ok + QStringList{"--from-s", "x"}, {telemetry}, {"--from-s: not a number"}},
      {"cdhm-plot", plot_ok + QStringList{"--to-s", "x"}, {telemetry}, {"--to-s: not a number"}},
      {"cdhm-plot", plot_ok + QStringList{"--from-s", "5", "--to-s", "1"}, {telemetry}, {"t.csv: no rows in the time range"}},
      {"cdhm-plot", {"t.csv", "--out", "blocker/p.png", "--columns", "a"}, {telemetry, blocker}, {"blocker/p.png: cannot be written"}},
      {"cdhm-plot", plot_ok + QStringList{"--out"}, {telemetry}, {"Missing value after '--out'"}},
      {"cdhm-plot", plot_ok + QStringList{"--bogus"}, {telemetry}, {"Unknown option 'bogus'"}},

      // ---- cdhm-armsim
      {"cdhm-armsim", {}, {}, {"missing --can PLUGIN:IFACES"}},
      {"cdhm-armsim", {"--can"}, {}, {"Missing value after '--can'"}},
      {"cdhm-armsim", {"--can", "virtualcan:a,b,c,d,e"}, {}, {"--can ", "5 interfaces for the arm file's 4 buses"}},
      {"cdhm-armsim", {"--can", "nosuchcan:can0,can1"}, {}, {"--can nosuchcan:can0,can1: no CAN plugin \"nosuchcan\"", "virtualcan"}},
      {"cdhm-armsim", can2 + QStringList{"--fault", "explode,node=1"}, {}, {"--fault ", "unknown fault \"explode\""}},
      {"cdhm-armsim", can2 + QStringList{"--fault", "drop,node=99"}, {}, {"--fault ", "no node 99 in the bus map"}},
      {"cdhm-armsim", can2 + QStringList{"--fault", "emcy,node=0x41,code=0x8611"}, {}, {"--fault ", "not a drive"}},
      {"cdhm-armsim", can2 + QStringList{"--fault", "drop,node=5,at=x"}, {}, {"--fault ", "at"}},
      {"cdhm-armsim", can2 + QStringList{"--rate", "0"}, {}, {"--rate must be a number in [1, 2000] Hz"}},
      {"cdhm-armsim", can2 + QStringList{"--rate", "fast"}, {}, {"--rate must be a number in [1, 2000] Hz"}},
      {"cdhm-armsim", can2 + QStringList{"--connect-timeout", "0"}, {}, {"--connect-timeout must be in (0, 60] s"}},
      {"cdhm-armsim", can2 + QStringList{"--transition-syncs", "-1"}, {}, {"--transition-syncs must be an integer in [0, 1000]"}},
      {"cdhm-armsim", can2 + QStringList{"--transition-syncs", "five"}, {}, {"--transition-syncs must be an integer in [0, 1000]"}},
      {"cdhm-armsim", can2 + QStringList{"--log", "blocker/can.log"}, {blocker}, {"--log blocker/can.log: cannot be written"}},
      {"cdhm-armsim", can2 + QStringList{"--arm", "absent.json"}, {}, {"absent.json: cannot be read"}},
      {"cdhm-armsim", can2 + QStringList{"--arm", arm}, {{arm, kTruncated}}, {"arm.json: malformed JSON"}},
      {"cdhm-armsim", can2 + QStringList{"--arm", arm}, {{arm, armSet("can", QJsonValue::Undefined)}}, {"arm.json: the arm file has no can section"}},
      {"cdhm-armsim", can2 + QStringList{"extra"}, {}, {"unexpected argument \"extra\""}},
      {"cdhm-armsim", {"--bogus"}, {}, {"Unknown option 'bogus'"}},

      // ---- cdhm-console (offscreen)
      {"cdhm-console", {"--bogus"}, {}, {"cdhm-console: Unknown option 'bogus'"}},
      {"cdhm-console", {"--arm"}, {}, {"cdhm-console: Missing value after '--arm'"}},
      {"cdhm-console", {"extra"}, {}, {"cdhm-console: unexpected argument \"extra\""}},
      {"cdhm-console", {"--arm", "absent.json"}, {}, {"absent.json: cannot be read"}},
      {"cdhm-console", {"--arm", arm}, {{arm, kTruncated}}, {"arm.json: malformed JSON"}},
      {"cdhm-console", {"--arm", arm}, {{arm, armSet("geometry.joints", 0)}}, {"arm.json: geometry.joints: must be an integer in [1, 64], got 0"}},
      {"cdhm-console", {"--arm", arm}, {{arm, armUsingCalibration("nocal.json")}}, {"arm.json: sensors.calibration_file: ", "does not exist"}},
      {"cdhm-console", {"--lang", "fr"}, {}, {"--lang: unknown language \"fr\" (known: en, zh_CN)"}},
      {"cdhm-console", {"--camera", "/dev/video-none"}, {}, {"--camera: \"/dev/video-none\" is neither a file nor a camera here (cameras found: "}},
      {"cdhm-console", {"--camera"}, {}, {"cdhm-console: Missing value after '--camera'"}},
      {"cdhm-console", {"--sim-hidden", "absent.json"}, {}, {"--sim-hidden: absent.json: cannot be read"}},
      {"cdhm-console", {"--sim-hidden", "h.json"}, {{"h.json", "{\"format\": \"cdhm-environment\", \"version\": 1, \"name\": \"h\", \"solids\": [{\"name\": \"a\", \"sphere\": {\"center_m\": [1, 0, 0], \"radius_m\": -1}}]}"}},
       {"--sim-hidden: h.json: solids[0].sphere.radius_m"}},
      {"cdhm-console", {"--can", "virtualcan:can0", "--sim-hidden", "h.json"}, {}, {"--sim-hidden is for the simulated arm"}},
      // ---- cdhm-console --monitor (docs/monitor.md)
      {"cdhm-console", {"--monitor", "8765"}, {}, {"--monitor needs --monitor-token-file FILE"}},
      {"cdhm-console", {"--monitor-token-file", "t"}, {{"t", "a-long-token\n"}}, {"--monitor-token-file, --monitor-cert, --monitor-key and --monitor-clients need --monitor"}},
      {"cdhm-console", {"--monitor", "abc", "--monitor-token-file", "t"}, {{"t", "a-long-token\n"}}, {"--monitor: \"abc\": the port must be a number in [0, 65535]"}},
      {"cdhm-console", {"--monitor", "10.0.0.300:8765", "--monitor-token-file", "t"}, {{"t", "a-long-token\n"}}, {"--monitor: \"10.0.0.300\" is not an IP address"}},
      {"cdhm-console", {"--monitor", "8765", "--monitor-token-file", "absent"}, {}, {"--monitor-token-file: absent: cannot be read"}},
      {"cdhm-console", {"--monitor", "8765", "--monitor-token-file", "t"}, {{"t", "short\n"}}, {"--monitor-token-file: t: the token (its first line) must have at least 8 characters, it has 5"}},
      {"cdhm-console", {"--monitor", "8765", "--monitor-token-file", "t"}, {{"t", "has a space in it\n"}}, {"--monitor-token-file: t: the token may hold only letters, digits"}},
      {"cdhm-console", {"--monitor", "8765", "--monitor-token-file", "t", "--monitor-cert", "c.pem"}, {{"t", "a-long-token\n"}}, {"--monitor-cert and --monitor-key go together"}},
      {"cdhm-console", {"--monitor", "8765", "--monitor-token-file", "t", "--monitor-clients", "0"}, {{"t", "a-long-token\n"}}, {"--monitor-clients: expected a whole number in [1, 100]"}},
      {"cdhm-console", {"--monitor", "8765", "--monitor-token-file", "t", "--monitor-cert", "c.pem", "--monitor-key", "k.pem"},
       {{"t", "a-long-token\n"}, {"c.pem", "not a certificate\n"}, {"k.pem", "not a key\n"}}, {"c.pem: no PEM certificate in it"}},
      {"cdhm-console", {"--arm", arm}, {{arm, armSet("camera.fov_deg", 200)}}, {"arm.json: camera.fov_deg: must be in [10, 170], got 200"}},
      {"cdhm-console", {"--after-s", "x"}, {}, {"--after-s: expected seconds in [0, 600]"}},
      {"cdhm-console", {"--after-s", "601"}, {}, {"--after-s: expected seconds in [0, 600]"}},
      {"cdhm-console", {"--preset", "nope"}, {}, {"--preset: unknown preset \"nope\" (known: "}},
      {"cdhm-console", {"--path", "nope"}, {}, {"--path: unknown path preset \"nope\" (known: "}},
      {"cdhm-console", {"--connect-timeout", "3"}, {}, {"--connect-timeout needs --can"}},
      {"cdhm-console", can2 + QStringList{"--connect-timeout", "0"}, {}, {"--connect-timeout: expected seconds in (0, 60]"}},
      {"cdhm-console", can2 + QStringList{"--demo"}, {}, {"--demo runs on the simulated arm only"}},
      {"cdhm-console", {"--can", "virtualcan:can0,can1,can2,can3,can4"}, {}, {"--can ", "5 interfaces for the arm file's 4 buses"}},
      {"cdhm-console", {"--can", ":can0"}, {}, {"--can ", "expected <plugin>[:<interfaces>]"}},
      {"cdhm-console", can2 + QStringList{"--arm", arm}, {{arm, armSet("can", QJsonValue::Undefined)}}, {"--can: arm.json has no can section"}},
      {"cdhm-console", {"--record", "blocker/rec"}, {blocker}, {"--record: blocker/rec: cannot create the recording directory"}},

      // ---- environments (docs/environments.md): the file an experiment or --environment names
      {"cdhm", run_ok, {{exp, kEnvExperiment}}, {"env.json: cannot be read"}},
      {"cdhm", run_ok, {{exp, kEnvExperiment}, {"env.json", kEnvHead + R"({"name": "c", "cone": {"radius_m": 1}}]})"}},
       {"env.json: solids[0]: unknown shape \"cone\""}},
      {"cdhm", run_ok + QStringList{"--environment", "env.json"}, {ok_experiment, {"env.json", kEnvHead + R"({"name": "t", "tube": {"from_m": [0,0,0], "to_m": [1,0,0], "inner_radius_m": 0.1, "wall_m": -0.01}}]})"}},
       {"env.json: solids[0].tube.wall_m: the wall must be positive"}},
      {"cdhm", run_ok + QStringList{"--environment", "env.json"}, {ok_experiment, {"env.json", kEnvHead + R"({"name": "m", "mesh": {"file": "casing.stl"}}]})"}},
       {"casing.stl: missing: no such mesh file"}},
      {"cdhm-console", {"--environment", "env.json"}, {{"env.json", kEnvHead + R"({"name": "c", "cone": {"radius_m": 1}}]})"}},
       {"--environment: ", "env.json: solids[0]: unknown shape \"cone\""}},
      {"cdhm-armsim", {"--can", "virtualcan:can0,can1", "--environment", "env.json"}, {{"env.json", kEnvHead + R"({"name": "s", "sphere": {"center_m": [0,0,0], "radius_m": 0}}]})"}},
       {"env.json: solids[0].sphere.radius_m: must be positive"}},
      // A planted path through a solid: refused before motion, naming where, the part and the solid.
      {"cdhm", run_ok,
       {{exp, R"({"name": "p", "duration_s": 20, "environment": "env.json", "path": {"waypoints_m": [[0, 0, 0], [0.5, 0, 0]], "feed_speed_mm_s": 40}})"},
        {"env.json", kEnvHead + R"({"name": "post", "cylinder": {"from_m": [2.4, 0, -0.3], "to_m": [2.4, 0, 0.3], "radius_m": 0.05}}]})"}},
       {"e.json: path: its body enters the margin of t at s = 0.2", "link 12 comes within", "of post (margin 20 mm"}},

      // ---- sweeps (docs/sweeps.md): refused before anything runs, naming the sweep file and the field
      {"cdhm", {"sweep"}, {}, {"missing SWEEP.json"}},
      {"cdhm", {"sweep", "s.json"}, {ok_experiment, {"s.json", sweepWith(R"("grid": {"sim.seed": [1, 2]})")}}, {"missing --out DIR"}},
      {"cdhm", sweep_ok, {{"s.json", kNotJson}}, {"s.json: malformed JSON at line 1"}},
      {"cdhm", sweep_ok, {ok_experiment, {"s.json", R"({"format": "cdhm-swept", "version": 1, "name": "s", "experiment": "e.json", "grid": {"sim.seed": [1]}})"}},
       {"s.json: format: must be \"cdhm-sweep\""}},
      {"cdhm", sweep_ok, {ok_experiment, {"s.json", sweepWith(R"("grid": {"sim.seed": [1]}, "grd": {})")}}, {"s.json: grd: is not a known field"}},
      {"cdhm", sweep_ok, {{"s.json", sweepWith(R"("grid": {"sim.seed": [1]})")}}, {"s.json: experiment: ", "e.json: cannot be read"}},
      {"cdhm", sweep_ok, {ok_experiment, {"s.json", sweepWith(R"("grid": {"sim.seed": []})")}}, {"s.json: grid.sim.seed: an empty list of values"}},
      {"cdhm", sweep_ok, {ok_experiment, {"s.json", sweepWith("")}}, {"s.json: a sweep needs a grid, a sample or both"}},
      {"cdhm", sweep_ok, {ok_experiment, {"s.json", sweepWith(R"("grid": {"controller.k_thta_per_s": [2, 3]})")}},
       {"s.json: grid.controller.k_thta_per_s: run 0 (controller.k_thta_per_s = 2) is refused: ", "e.json: controller.k_thta_per_s: is not a known field"}},
      {"cdhm", sweep_ok, {ok_experiment, {"s.json", sweepWith(R"("grid": {"arm.cables.ea_N": [45000, -5]})")}},
       {"s.json: grid.arm.cables.ea_N: run 1 (arm.cables.ea_N = -5) is refused: ", "sjtu-cdhm12.json: cables.ea_N"}},
      {"cdhm", sweep_ok, {ok_experiment, {"s.json", sweepWith(R"("grid": {"targets.0.alpha_deg": [5]})")}},
       {"s.json: grid.targets.0.alpha_deg: no such field in ", "e.json: targets does not exist: \"0\" indexes a list"}},
      {"cdhm", sweep_ok, {ok_experiment, {"s.json", sweepWith(R"("sample": {"runs": 0, "vary": {"sim.seed": {"integers": [1, 9]}}})")}},
       {"s.json: sample.runs: must be in [1, 1000000]"}},
      {"cdhm", sweep_ok, {ok_experiment, {"s.json", sweepWith(R"("sample": {"runs": 4, "vary": {"controller.k_theta_per_s": {"uniform": [4, 2]}}})")}},
       {"s.json: sample.vary.controller.k_theta_per_s.uniform: [low, high] with low < high"}},
      {"cdhm", sweep_ok, {ok_experiment, {"s.json", sweepWith(R"("sample": {"runs": 4, "vary": {"sim.seed": {"uniform": [1, 2], "normal": [1, 2]}}})")}},
       {"s.json: sample.vary.sim.seed: one of uniform, normal, log_uniform, integers (found 2)"}},
      {"cdhm", sweep_ok, {ok_experiment, {"s.json", sweepWith(R"("grid": {"sim.seed": [1]}, "sample": {"runs": 2, "vary": {"sim.seed": {"integers": [1, 9]}}})")}},
       {"s.json: sample.vary.sim.seed: is varied by the grid too"}},
      {"cdhm", sweep_ok, {ok_experiment, {"s.json", sweepWith(R"("grid": {"arm.controller.soft_limit_deg": [20, 40]})")}},
       {"s.json: grid.arm.controller.soft_limit_deg: run 1 (arm.controller.soft_limit_deg = 40) is refused: "}},
      {"cdhm", sweep_ok + QStringList{"--jobs", "0"}, {ok_experiment, {"s.json", sweepWith(R"("grid": {"sim.seed": [1, 2]})")}},
       {"--jobs must be an integer in [1, 256], got \"0\""}},
      {"cdhm", sweep_ok + QStringList{"--only", "2"}, {ok_experiment, {"s.json", sweepWith(R"("grid": {"sim.seed": [1, 2]})")}},
       {"--only: \"2\" is not a run or a range of runs within 0-1"}},
      {"cdhm", sweep_ok, {ok_experiment, {"s.json", sweepWith(R"("grid": {"sim.seed": [1, 2]})")}, {"out/sweep.json", R"({"sweep": "other.json", "plan_sha256": "0"})"}},
       {"--out out holds the runs of another sweep (other.json"}},
      {"cdhm", {"sweep", "--collect", "nodir"}, {}, {"nodir/sweep.json: cannot be read"}},
      {"cdhm", sweep_ok, {ok_experiment, {"s.json", R"({"format": "cdhm-sweep", "version": 1, "name": "s", "grid": {"experiment": ["e.json", 3]}})"}},
       {"s.json: grid.experiment: a list of experiment files (strings)"}},
      {"cdhm", sweep_ok, {ok_experiment, {"s.json", R"({"format": "cdhm-sweep", "version": 1, "name": "s", "grid": {"experiment": ["e.json", "x.json"]}})"}},
       {"s.json: grid.experiment: ", "x.json: cannot be read"}},
  };
  return t;
}

/// The program's name and arguments as a shell would show them.
QString commandLine(const Case& c) { return c.program + " " + c.args.join(' '); }

TEST(BadInput, EveryBadFileAndArgumentExitsWith2NamingWhatWhereAndWhyAndChangesNothingOnDisk) {
  const std::vector<Case> cases = table();
  std::map<QString, int> per_program;
  for (const Case& c : cases) {
    const QString command = commandLine(c);
    SCOPED_TRACE(command.toStdString());
    QTemporaryDir dir;
    ASSERT_TRUE(dir.isValid());
    for (const File& f : c.files) {
      const QString path = dir.path() + "/" + f.name;
      ASSERT_TRUE(QDir().mkpath(QFileInfo(path).path()));
      QFile file(path);
      ASSERT_TRUE(file.open(QIODevice::WriteOnly)) << path.toStdString();
      ASSERT_EQ(file.write(f.content), f.content.size());
    }
    const DiskState before = diskState(dir.path());
    RunOptions options;
    options.working_directory = dir.path();
    options.timeout_ms = 60000;
    const ProgramResult r = runProgram(c.program, c.args, options);
    ++per_program[c.program];
    EXPECT_EQ(r.code, 2) << r.describe(command);
    const QString err = QString::fromUtf8(r.err);
    for (const QString& e : c.expect) EXPECT_TRUE(err.contains(e)) << "stderr lacks \"" << e.toStdString() << "\": " << r.describe(command);
    EXPECT_EQ(changes(before, diskState(dir.path())), "") << "a refused run changed the disk: " << command.toStdString();
  }
  // The size of the table by program, for docs/reliability.md.
  std::string counts;
  for (const auto& [program, n] : per_program) counts += program.toStdString() + " " + std::to_string(n) + ", ";
  std::printf("[ bad input ] %zu cases: %s\n", cases.size(), counts.c_str());
}

// The disk check sees what a run leaves: the same check on an accepted run lists its output.
TEST(BadInput, TheDiskCheckSeesWhatAnAcceptedRunWrites) {
  QTemporaryDir dir;
  QFile e(dir.path() + "/e.json");
  ASSERT_TRUE(e.open(QIODevice::WriteOnly));
  e.write(kOkExperiment);
  e.close();
  const DiskState before = diskState(dir.path());
  RunOptions options;
  options.working_directory = dir.path();
  const ProgramResult r = runProgram("cdhm", {"run", "e.json", "--out", "out"}, options);
  ASSERT_EQ(r.code, 0) << r.describe("cdhm run");
  const std::string written = changes(before, diskState(dir.path()));
  EXPECT_NE(written.find("created out (dir"), std::string::npos) << written;
  EXPECT_NE(written.find("created out/summary.json (file"), std::string::npos) << written;
  EXPECT_NE(written.find("created out/telemetry.csv (file"), std::string::npos) << written;
}

// An arm that does not connect is a failure (exit status 1, not bad input: the command was right,
// the bus was not), and leaves nothing on disk either: no output directory, no telemetry.csv with
// a header only (it did before the runner connected first).
TEST(BadInput, ARunWhoseArmDoesNotConnectLeavesNoOutputDirectory) {
  QTemporaryDir dir;
  QFile e(dir.path() + "/e.json");
  ASSERT_TRUE(e.open(QIODevice::WriteOnly));
  e.write(kOkExperiment);
  e.close();
  const DiskState before = diskState(dir.path());
  RunOptions options;
  options.working_directory = dir.path();
  // This kernel has no SocketCAN; a CAN kernel has no such interfaces: refused at once either way.
  const ProgramResult r =
      runProgram("cdhm", {"run", "e.json", "--out", "out", "--hardware", "socketcan:cdhmnosuch0,cdhmnosuch1"}, options);
  EXPECT_EQ(r.code, 1) << r.describe("cdhm run --hardware");
  EXPECT_TRUE(r.err.contains("the arm did not connect: socketcan:cdhmnosuch0: ")) << r.describe("cdhm run --hardware");
  EXPECT_EQ(changes(before, diskState(dir.path())), "");
}

}  // namespace
}  // namespace cdhm::test

namespace {

// `cdhm-console --help` on a machine without a display (an ssh session, a CI job): the options,
// exit status 0, and no attempt to open a window (the xcb platform with no DISPLAY aborts a
// QApplication).
TEST(ConsoleHelp, PrintsTheOptionsWithoutADisplay) {
  cdhm::test::RunOptions o;
  o.env = {"QT_QPA_PLATFORM=xcb", "DISPLAY=", "WAYLAND_DISPLAY="};
  for (const char* flag : {"--help", "-h"}) {
    const cdhm::test::ProgramResult r = cdhm::test::runProgram("cdhm-console", {"--can", "virtualcan", flag}, o);
    ASSERT_EQ(r.code, 0) << r.describe(flag);
    EXPECT_TRUE(r.out.contains("Operator console for the cable-driven snake arm.")) << r.describe(flag);
    EXPECT_TRUE(r.out.contains("--can <PLUGIN[:IFACES]>")) << r.describe(flag);
    EXPECT_TRUE(r.out.contains("--preset <NAME>")) << r.describe(flag);
    EXPECT_FALSE(r.err.contains("could not connect to display")) << r.describe(flag);
  }
}

}  // namespace
