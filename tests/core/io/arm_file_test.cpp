// Every refusal path of the arm-file loader, each with the field and the reason it names.

#include "core/io/arm_file.h"

#include <gtest/gtest.h>

#include <QDir>
#include <QFile>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QTemporaryDir>
#include <array>
#include <functional>

#include "core/io/json_reader.h"
#include "tests/support/test_arm.h"

namespace cdhm::io {
namespace {

QJsonObject defaultJson() { return readJsonObjectFile(test::resourcePath("arms/sjtu-cdhm12.json")); }

// Sets or removes (value undefined) the member at a dotted path such as "geometry.joints".
void edit(QJsonObject& root, const QString& path, const QJsonValue& value) {
  const QStringList parts = path.split('.');
  std::function<void(QJsonObject&, int)> go = [&](QJsonObject& obj, int k) {
    if (k == parts.size() - 1) {
      if (value.isUndefined()) obj.remove(parts[k]);
      else obj[parts[k]] = value;
      return;
    }
    QJsonObject child = obj[parts[k]].toObject();
    go(child, k + 1);
    obj[parts[k]] = child;
  };
  go(root, 0);
}

class ArmFileTest : public ::testing::Test {
 protected:
  std::string write(const QByteArray& bytes) {
    const QString p = m_dir.path() + "/arm.json";
    QFile f(p);
    EXPECT_TRUE(f.open(QIODevice::WriteOnly | QIODevice::Truncate));
    f.write(bytes);
    return p.toStdString();
  }
  std::string write(const QJsonObject& o) { return write(QJsonDocument(o).toJson()); }

  // Loads and expects a refusal naming `field` with a reason containing `reason`.
  void expectRefused(const std::string& path, const std::string& field, const std::string& reason) {
    try {
      loadArmFile(path);
      ADD_FAILURE() << "accepted; expected a refusal of " << field;
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), path);
      EXPECT_EQ(e.field(), field) << e.what();
      EXPECT_NE(e.reason().find(reason), std::string::npos) << e.what();
    }
  }
  void expectEditRefused(const QString& path, const QJsonValue& v, const std::string& field, const std::string& reason) {
    QJsonObject o = defaultJson();
    edit(o, path, v);
    expectRefused(write(o), field, reason);
  }

  QTemporaryDir m_dir;
};

TEST_F(ArmFileTest, LoadsTheShippedArm) {
  const model::ArmModel arm = loadArmFile(test::resourcePath("arms/sjtu-cdhm12.json"));
  EXPECT_EQ(arm.joints(), 12);
  EXPECT_EQ(arm.cables(), 36);
  EXPECT_NEAR(arm.geometry.joint_limit_rad, 30.0 * M_PI / 180, 1e-12);
  EXPECT_EQ(arm.sensors.calibration.size(), 24u);
  EXPECT_EQ(arm.controller.type, model::ControllerType::kPullerFollowerFf);
  EXPECT_GT(arm.controller.ref_speed_m_s, 0.0);
  EXPECT_GT(arm.controller.ref_accel_time_s, 0.0);
}

TEST_F(ArmFileTest, RefusesMissingFields) {
  expectEditRefused("geometry.hole_radius_m", QJsonValue::Undefined, "geometry.hole_radius_m", "is missing");
  expectEditRefused("cables", QJsonValue::Undefined, "cables", "is missing");
  expectEditRefused("motors.travel_m", QJsonValue::Undefined, "motors.travel_m", "is missing");
}

TEST_F(ArmFileTest, RefusesWrongTypes) {
  expectEditRefused("geometry.joints", "twelve", "geometry.joints", "must be a number, got a string");
  expectEditRefused("geometry.joints", 12.5, "geometry.joints", "must be an integer");
  expectEditRefused("links.inertia_kg_m2", QJsonArray{1, 2}, "links.inertia_kg_m2", "must have 3 numbers");
  expectEditRefused("geometry.end_effector_offset_m", QJsonArray{0, "x", 0}, "geometry.end_effector_offset_m[1]", "finite number");
  expectEditRefused("geometry", 3, "geometry", "must be an object");
}

TEST_F(ArmFileTest, RefusesOutOfRangeValues) {
  expectEditRefused("geometry.hole_radius_m", -0.01, "geometry.hole_radius_m", "> 0");
  expectEditRefused("cables.ea_N", -45000, "cables.ea_N", "> 0");  // negative stiffness
  expectEditRefused("links.mass_kg", 0, "links.mass_kg", "> 0");     // a mass of 0
  expectEditRefused("geometry.joint_limit_deg", 90, "geometry.joint_limit_deg", "must be in");
  expectEditRefused("controller.rate_hz", 5000, "controller.rate_hz", "must be in");
  expectEditRefused("sensors.adc_bits", 40, "sensors.adc_bits", "must be in");
  expectEditRefused("motors.travel_m", QJsonArray{0.01, 0.02}, "motors.travel_m", "around the pretensioned status");
  expectEditRefused("feed.travel_m", QJsonArray{1.0, 0.0}, "feed.travel_m", "min < max");
}

TEST_F(ArmFileTest, RefusesInconsistentValues) {
  // A hole outside the disk.
  expectEditRefused("geometry.hole_radius_m", 0.04, "geometry.hole_radius_m", "outside the disk");
  expectEditRefused("geometry.cables", 30, "geometry.cables", "must be 3 x geometry.joints");
  expectEditRefused("controller.soft_limit_deg", 35, "controller.soft_limit_deg", "geometry.joint_limit_deg");
  expectEditRefused("controller.max_speed_m_s", 0.05, "controller.max_speed_m_s", "motors.max_speed_m_s");
  expectEditRefused("controller.ref_speed_m_s", 0.011, "controller.ref_speed_m_s", "motors.max_speed_m_s");
  expectEditRefused("controller.ff_min_tension_N", 60, "controller.ff_min_tension_N", "must be in [0, 50]");
  expectEditRefused("controller.ref_accel_time_s", 0, "controller.ref_accel_time_s", "must be in");
  expectEditRefused("controller.fb_filter_time_s", QJsonValue::Undefined, "controller.fb_filter_time_s", "is missing");
  expectEditRefused("cables.pretension_N", 500, "cables.pretension_N", "max_tension_N");
  expectEditRefused("links.inertia_kg_m2", QJsonArray{1e-3, 1e-5, 1e-5}, "links.inertia_kg_m2", "triangle");
  // A sensor of joint 13 on a 12-joint arm, and a sensor listed twice.
  QJsonObject o = defaultJson();
  QJsonObject sensors = o["sensors"].toObject();
  QJsonArray cal = sensors["calibration"].toArray();
  QJsonObject e = cal[0].toObject();
  e["joint"] = 13;
  cal[0] = e;
  sensors["calibration"] = cal;
  o["sensors"] = sensors;
  expectRefused(write(o), "sensors.calibration[0].joint", "must be a joint of this arm (1..12), got 13");
  e["joint"] = 1;
  e["axis"] = "beta";
  cal[0] = e;
  sensors["calibration"] = cal;
  o["sensors"] = sensors;
  expectRefused(write(o), "sensors.calibration[1].joint", "listed twice");
  e["axis"] = "gamma";
  cal[0] = e;
  sensors["calibration"] = cal;
  o["sensors"] = sensors;
  expectRefused(write(o), "sensors.calibration[0].axis", "must be \"alpha\" or \"beta\"");
}

TEST_F(ArmFileTest, RefusesUnknownFieldsAndControllers) {
  expectEditRefused("geometry.hole_radius", 0.02, "geometry.hole_radius", "not a known field");
  expectEditRefused("controller.type", "pid", "controller.type", "unknown controller \"pid\"");
  expectEditRefused("format", "urdf", "format", "cdhm-arm");
  expectEditRefused("version", 2, "version", "must be 1");
}

TEST_F(ArmFileTest, RefusesMalformedAndUnreadableFiles) {
  expectRefused(write(QByteArray("{\n  \"format\": \"cdhm-arm\",\n  \"version\": 1,,\n}")), "", "malformed JSON at line 3");
  expectRefused(write(QByteArray("[1, 2]")), "", "top level must be a JSON object");
  expectRefused(write(QByteArray("")), "", "malformed JSON");
  expectRefused((m_dir.path() + "/absent.json").toStdString(), "", "cannot be read");
}

TEST_F(ArmFileTest, MessageNamesFileFieldAndReason) {
  QJsonObject o = defaultJson();
  edit(o, "cables.ea_N", -1);
  const std::string path = write(o);
  try {
    loadArmFile(path);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), path + ": cables.ea_N: must be a finite number > 0, got -1");
  }
}

// The in-memory entry (what the fuzz target calls) is the file loader without the file: the same
// arm, the same bus map, the same refusals naming the name it was given.
TEST_F(ArmFileTest, LoadsFromBytesAsFromTheFile) {
  const std::string path = test::resourcePath("arms/sjtu-cdhm12.json");
  QFile f(QString::fromStdString(path));
  ASSERT_TRUE(f.open(QIODevice::ReadOnly));
  const QByteArray bytes = f.readAll();
  const ArmFile from_file = loadArmFileWithBusMap(path);
  const ArmFile from_bytes = loadArmFileFromBytes(path, std::string_view(bytes.constData(), bytes.size()));
  EXPECT_EQ(from_bytes.model.source, path);
  EXPECT_EQ(from_bytes.model.name, from_file.model.name);
  EXPECT_EQ(from_bytes.model.joints(), from_file.model.joints());
  EXPECT_EQ(from_bytes.model.cable_free_length_m, from_file.model.cable_free_length_m);
  EXPECT_EQ(from_bytes.model.cable_stiffness_N_m, from_file.model.cable_stiffness_N_m);
  ASSERT_TRUE(from_bytes.bus_map && from_file.bus_map);
  EXPECT_EQ(from_bytes.bus_map->buses.size(), from_file.bus_map->buses.size());
  try {
    loadArmFileFromBytes("in-memory.json", "{\n  \"format\": \"cdhm-arm\",,\n}");
    FAIL() << "accepted malformed JSON";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "in-memory.json");
    EXPECT_NE(e.reason().find("malformed JSON at line 2"), std::string::npos) << e.what();
  }
  try {
    QJsonObject o = defaultJson();
    edit(o, "cables.ea_N", -1);
    const QByteArray edited = QJsonDocument(o).toJson();
    loadArmFileFromBytes("in-memory.json", std::string_view(edited.constData(), edited.size()));
    FAIL() << "accepted a negative EA";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "in-memory.json: cables.ea_N: must be a finite number > 0, got -1");
  }
}

TEST(ControllerTypeNames, RoundTrip) {
  for (auto t : {model::ControllerType::kPullerFollower, model::ControllerType::kAngleOnly,
                 model::ControllerType::kPullerFollowerFf}) {
    model::ControllerType back{};
    ASSERT_TRUE(parseControllerType(controllerTypeName(t), back));
    EXPECT_EQ(back, t);
  }
  model::ControllerType x{};
  EXPECT_FALSE(parseControllerType("PID", x));
}

// ---- the `can` section: the bus map (protocol.md) -------------------------------------------------

class BusMapFileTest : public ArmFileTest {
 protected:
  // buses[b].<list>[k] as an object, changed by `change`.
  static void entry(QJsonObject& can, int b, const char* list, int k, const std::function<void(QJsonObject&)>& change) {
    QJsonArray buses = can["buses"].toArray();
    QJsonObject bus = buses[b].toObject();
    QJsonArray items = bus[list].toArray();
    QJsonObject item = items[k].toObject();
    change(item);
    items[k] = item;
    bus[list] = items;
    buses[b] = bus;
    can["buses"] = buses;
  }
  void expectCanRefused(const std::function<void(QJsonObject&)>& change, const std::string& field, const std::string& reason) {
    QJsonObject o = defaultJson();
    QJsonObject can = o["can"].toObject();
    change(can);
    o["can"] = can;
    const std::string path = write(o);
    try {
      loadArmFileWithBusMap(path);
      ADD_FAILURE() << "accepted; expected a refusal of " << field;
    } catch (const InputError& e) {
      EXPECT_EQ(e.field(), field) << e.what();
      EXPECT_NE(e.reason().find(reason), std::string::npos) << e.what();
    }
    // The plain loader refuses it as well: a bad bus map is a bad arm file.
    EXPECT_THROW(loadArmFile(path), InputError);
  }
};

TEST_F(BusMapFileTest, TheShippedArmCarriesThePapersFourBusLayout) {
  const ArmFile f = loadArmFileWithBusMap(test::resourcePath("arms/sjtu-cdhm12.json"));
  ASSERT_TRUE(f.bus_map);
  const model::BusMap& m = *f.bus_map;
  ASSERT_EQ(m.buses.size(), 4u);
  for (const model::BusSpec& b : m.buses) EXPECT_EQ(b.bitrate_bit_s, 1000000u);
  ASSERT_EQ(m.drives.size(), 37u);
  ASSERT_EQ(m.boards.size(), 6u);
  // Cable 10 is node 10 on can1; the feed is node 37 on can3; board 0x41 reads joints 1 and 2.
  const model::DriveSpec& c10 = m.drives[static_cast<std::size_t>(m.driveIndex(9))];
  EXPECT_EQ(c10.node, 10);
  EXPECT_EQ(m.buses[static_cast<std::size_t>(c10.bus)].name, "can1");
  const model::DriveSpec& feed = m.drives[static_cast<std::size_t>(m.driveIndex(model::DriveSpec::kFeed))];
  EXPECT_EQ(feed.node, 37);
  EXPECT_EQ(m.buses[static_cast<std::size_t>(feed.bus)].name, "can3");
  EXPECT_EQ(m.boards[0].node, 0x41);
  EXPECT_EQ(m.boards[0].angle, (std::array<int, 4>{0, 1, 2, 3}));
  EXPECT_EQ(m.boards[5].angle, (std::array<int, 4>{20, 21, 22, 23}));
  EXPECT_DOUBLE_EQ(m.drive.max_following_error_m, 0.002);
  EXPECT_TRUE(model::validateBusMap(m, 36, 24).empty());
  // The encoder scale the bus map relies on: counts per metre of cable from the motors section.
  EXPECT_NEAR(f.model.motors.countsPerMetre(), 2048 * 4.4 / 0.001, 1e-6);
}

TEST_F(BusMapFileTest, RefusesANodeIdUsedTwiceOnABus) {
  expectCanRefused([](QJsonObject& c) { entry(c, 0, "drives", 1, [](QJsonObject& d) { d["node"] = 1; }); },
                   "can.buses[0].drives[1].node", "node id 1 is used twice on bus \"can0\"");
  expectCanRefused([](QJsonObject& c) { entry(c, 2, "boards", 0, [](QJsonObject& b) { b["node"] = 20; }); },
                   "can.buses[2].boards[0].node", "node id 20 is used twice on bus \"can2\"");
  expectCanRefused([](QJsonObject& c) { entry(c, 0, "drives", 0, [](QJsonObject& d) { d["node"] = 0; }); },
                   "can.buses[0].drives[0].node", "must be a node id 1..127, got 0");
}

TEST_F(BusMapFileTest, RefusesACableWithoutADriveOrTheFeedWithTwo) {
  expectCanRefused(
      [](QJsonObject& c) {
        QJsonArray buses = c["buses"].toArray();
        QJsonObject bus = buses[0].toObject();
        QJsonArray drives = bus["drives"].toArray();
        drives.removeAt(4);  // cable 5
        bus["drives"] = drives;
        buses[0] = bus;
        c["buses"] = buses;
      },
      "can.buses", "cable 5 has no drive");
  expectCanRefused([](QJsonObject& c) { entry(c, 1, "drives", 0, [](QJsonObject& d) { d["cable"] = 1; }); },
                   "can.buses[1].drives[0].cable", "cable 1 has a second drive");
  expectCanRefused([](QJsonObject& c) { entry(c, 0, "drives", 0, [](QJsonObject& d) { d["feed"] = true; }); },
                   "can.buses[0].drives[0].cable", "either a cable");
  expectCanRefused([](QJsonObject& c) { entry(c, 0, "drives", 0, [](QJsonObject& d) { d["cable"] = 37; }); },
                   "can.buses[0].drives[0].cable", "must be a cable of this arm (1..36), got 37");
}

TEST_F(BusMapFileTest, RefusesASensorChannelMappedTwice) {
  expectCanRefused(
      [](QJsonObject& c) {
        entry(c, 0, "boards", 1, [](QJsonObject& b) {
          QJsonArray ch = b["channels"].toArray();
          ch[0] = QJsonObject{{"joint", 1}, {"axis", "alpha"}};
          b["channels"] = ch;
        });
      },
      "can.buses[0].boards[1].channels[0]", "the sensor of joint 1 alpha is mapped twice");
  expectCanRefused(
      [](QJsonObject& c) {
        entry(c, 0, "boards", 0, [](QJsonObject& b) { b["channels"] = QJsonArray{QJsonValue::Null, QJsonValue::Null}; });
      },
      "can.buses[0].boards[0].channels", "must list the board's 4 channels");
  expectCanRefused(
      [](QJsonObject& c) {
        entry(c, 0, "boards", 0, [](QJsonObject& b) {
          QJsonArray ch = b["channels"].toArray();
          ch[1] = QJsonObject{{"joint", 1}, {"axis", "gamma"}};
          b["channels"] = ch;
        });
      },
      "can.buses[0].boards[0].channels[1].axis", "must be \"alpha\" or \"beta\"");
  // An unused channel (null) leaves its sensor unread: refused by name.
  expectCanRefused(
      [](QJsonObject& c) {
        entry(c, 3, "boards", 0, [](QJsonObject& b) {
          QJsonArray ch = b["channels"].toArray();
          ch[3] = QJsonValue::Null;
          b["channels"] = ch;
        });
      },
      "can.buses", "the sensor of joint 12 beta is on no board channel");
}

TEST_F(BusMapFileTest, RefusesBadBusesSettingsAndUnknownKeys) {
  expectCanRefused(
      [](QJsonObject& c) {
        QJsonArray buses = c["buses"].toArray();
        QJsonObject b = buses[1].toObject();
        b["bitrate"] = 900000;
        buses[1] = b;
        c["buses"] = buses;
      },
      "can.buses[1].bitrate", "got 900000");
  expectCanRefused([](QJsonObject& c) { c.remove("drive"); }, "can.drive", "is missing");
  expectCanRefused(
      [](QJsonObject& c) {
        QJsonObject d = c["drive"].toObject();
        d["peak_current_mA"] = 1000;
        c["drive"] = d;
      },
      "can.drive.peak_current_mA", ">= drive.continuous_current_mA");
  expectCanRefused([](QJsonObject& c) { c["gateways"] = 4; }, "can.gateways", "not a known field");
}

TEST_F(BusMapFileTest, TheDriveTypeItsRatingsTheDriveModeAndTheFeedsHoming) {
  const ArmFile f = loadArmFileWithBusMap(test::resourcePath("arms/sjtu-cdhm12.json"));
  EXPECT_EQ(f.bus_map->drive.type, "EPOS2 70/10");
  EXPECT_EQ(f.bus_map->drive.rated_continuous_mA, 10000);
  EXPECT_EQ(f.bus_map->drive.rated_output_mA, 25000);
  EXPECT_EQ(f.bus_map->drive_mode, model::DriveMode::kPosition) << "Position Mode unless the file says otherwise";
  EXPECT_EQ(f.model.feed.homing.method, model::FeedHoming::Method::kCurrentNegative);
  EXPECT_DOUBLE_EQ(f.model.feed.homePositionM(), 0.005);
  EXPECT_DOUBLE_EQ(f.model.feed.encoder_counts_per_rev, 2048);
  auto drive = [](const char* key, const QJsonValue& v) {
    return [key, v](QJsonObject& c) {
      QJsonObject d = c["drive"].toObject();
      d[key] = v;
      c["drive"] = d;
    };
  };
  expectCanRefused(drive("type", "EPOS 36/2"), "can.drive.type",
                   "\"EPOS 36/2\" is not a drive type known here (EPOS2 70/10): give its rated_current_mA");
  expectCanRefused(drive("peak_current_mA", 30000), "can.drive.peak_current_mA",
                   "30000 mA exceeds the EPOS2 70/10's output current rating of 25000 mA");
  expectCanRefused(drive("rated_current_mA", QJsonArray{3000, 2000}), "can.drive.type", "has no ratings");
  expectCanRefused(drive("enable_margin_m", 0.2), "can.drive.enable_margin_m", "must be in [0, 0.05) m");
  expectCanRefused([](QJsonObject& c) { c["drive_mode"] = "velocity"; }, "can.drive_mode",
                   "must be \"position\" or \"interpolated\", got \"velocity\"");
  // A type not known here, with its ratings given.
  QJsonObject o = defaultJson();
  QJsonObject can = o["can"].toObject();
  drive("type", "EPOS 36/2")(can);
  drive("rated_current_mA", QJsonArray{2000, 5000})(can);
  can["drive_mode"] = "interpolated";
  o["can"] = can;
  const ArmFile g = loadArmFileWithBusMap(write(o));
  EXPECT_EQ(g.bus_map->drive.rated_output_mA, 5000);
  EXPECT_EQ(g.bus_map->drive_mode, model::DriveMode::kInterpolated);
}

TEST_F(ArmFileTest, ReadsTheTipCameraAndRefusesABadOne) {
  const model::ArmModel arm = loadArmFile(test::resourcePath("arms/sjtu-cdhm12.json"));
  EXPECT_DOUBLE_EQ(arm.camera.fov_deg, 70.0);
  EXPECT_TRUE(arm.camera.upright);
  QJsonObject o = defaultJson();
  edit(o, "camera.position_m", QJsonArray{0.01, 0, 0.02});
  edit(o, "camera.rpy_deg", QJsonArray{0, 0, 90});
  edit(o, "camera.fov_deg", 50);
  edit(o, "camera.upright", false);
  const model::ArmModel moved = loadArmFile(write(o));
  EXPECT_TRUE(moved.camera.position_m.isApprox(Eigen::Vector3d(0.01, 0, 0.02)));
  EXPECT_TRUE((moved.camera.rotation * Eigen::Vector3d::UnitX()).isApprox(Eigen::Vector3d::UnitY(), 1e-12));  // yaw 90°: looks to +y
  EXPECT_DOUBLE_EQ(moved.camera.fov_deg, 50.0);
  EXPECT_FALSE(moved.camera.upright);
  // Without the section: at the tip, looking along the last link, 70°, upright.
  QJsonObject none = defaultJson();
  none.remove("camera");
  const model::ArmModel plain = loadArmFile(write(none));
  EXPECT_TRUE(plain.camera.position_m.isZero());
  EXPECT_TRUE(plain.camera.rotation.isIdentity());
  EXPECT_DOUBLE_EQ(plain.camera.fov_deg, 70.0);
  expectEditRefused("camera.fov_deg", 200, "camera.fov_deg", "must be in [10, 170]");
  expectEditRefused("camera.fov_deg", 0, "camera.fov_deg", "must be in [10, 170]");
  expectEditRefused("camera.near_m", -1, "camera.near_m", "must be in");
  expectEditRefused("camera.position_m", QJsonArray{5, 0, 0}, "camera.position_m", "within 1 m of the tip");
  expectEditRefused("camera.rpy_deg", QJsonArray{0, 0}, "camera.rpy_deg", "must have 3 numbers");
  expectEditRefused("camera.upright", "yes", "camera.upright", "must be");
  expectEditRefused("camera.zoom", 2, "camera.zoom", "is not a known field");
}

TEST_F(ArmFileTest, RefusesABadFeedHoming) {
  expectEditRefused("feed.homing.method", "magnet", "feed.homing.method", "unknown homing method \"magnet\"");
  expectEditRefused("feed.homing.offset_m", 2.0, "feed.homing.offset_m", "must be > 0 and inside the travel");
  expectEditRefused("feed.homing.speed_m_s", 0.5, "feed.homing.speed_m_s", "must not exceed feed.max_speed_m_s");
  // The threshold must be reachable: below the drive's output current limit.
  QJsonObject o = defaultJson();
  edit(o, "feed.homing.current_threshold_mA", 4000);
  try {
    loadArmFileWithBusMap(write(o));
    ADD_FAILURE() << "accepted a threshold at the output current limit";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "feed.homing.current_threshold_mA");
    EXPECT_NE(e.reason().find("must be below can.drive.peak_current_mA (4000 mA)"), std::string::npos) << e.what();
  }
}

TEST_F(BusMapFileTest, AnArmFileWithoutCanSectionOnlyRunsSimulated) {
  QJsonObject o = defaultJson();
  o.remove("can");
  const std::string path = write(o);
  EXPECT_NO_THROW(loadArmFile(path));
  EXPECT_FALSE(loadArmFileWithBusMap(path).bus_map.has_value());
  try {
    loadBusMap(path);
    ADD_FAILURE() << "a bus map from a file without one";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "can");
    EXPECT_NE(e.reason().find("is missing"), std::string::npos);
  }
}

}  // namespace
}  // namespace cdhm::io
