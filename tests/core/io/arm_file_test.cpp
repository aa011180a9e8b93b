// Every refusal path of the arm-file loader, each with the field and the reason it names.

#include "core/io/arm_file.h"

#include <gtest/gtest.h>

#include <QDir>
#include <QFile>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QTemporaryDir>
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
  EXPECT_EQ(arm.controller.type, model::ControllerType::kPullerFollower);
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

}  // namespace
}  // namespace cdhm::io
