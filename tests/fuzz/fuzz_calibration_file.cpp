// The calibration-file loader (core/io/calibration_file.h) on untrusted bytes, through
// loadCalibrationFromBytes: the same loader as loadCalibrationFile after the file is read.
//
// Input: [joints selector] [file bytes]: the first byte picks the arm size the file is checked
// against (0: any, as `cdhm calibrate` output is read; otherwise the shipped arm's 12 joints).
// Properties: nothing crashes, reads out of bounds or hits undefined behaviour; a refusal is an
// io::InputError naming this file and giving a reason; an accepted file is written back
// (calibrationToJson) into JSON that loads to the same JSON again, and applying it to the shipped
// arm's sensors and checking it against the shipped bus map either work or refuse with an
// InputError, never anything else.

#include <QJsonDocument>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "core/io/arm_file.h"
#include "core/io/calibration_file.h"
#include "core/io/json_reader.h"
#include "tests/fuzz/fuzz_check.h"

namespace {
constexpr const char* kName = "fuzz-calibration.json";

const cdhm::io::ArmFile& shippedArm() {
  static const cdhm::io::ArmFile arm =
      cdhm::io::loadArmFileWithBusMap(CDHM_RESOURCE_DIR "/arms/sjtu-cdhm12.json");
  return arm;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const cdhm::io::ArmFile& arm = shippedArm();
  const int joints = data[0] % 2 == 0 ? 0 : arm.model.joints();
  const std::string_view bytes(reinterpret_cast<const char*>(data + 1), size - 1);
  cdhm::io::CalibrationFile file;
  try {
    file = cdhm::io::loadCalibrationFromBytes(kName, bytes, joints);
  } catch (const cdhm::io::InputError& e) {
    FUZZ_CHECK(e.file() == kName, "the refusal names %s", e.file().c_str());
    FUZZ_CHECK(!e.reason().empty(), "refused without a reason: %s", e.what());
    return 0;
  }
  FUZZ_CHECK(!file.sensors.empty(), "accepted a file without sensors");
  if (joints > 0)
    FUZZ_CHECK(static_cast<int>(file.sensors.size()) == 2 * joints, "%zu sensors for %d joints",
               file.sensors.size(), joints);

  // What the program writes, it reads back to the same thing.
  const QByteArray written = QJsonDocument(cdhm::io::calibrationToJson(file)).toJson();
  cdhm::io::CalibrationFile again;
  try {
    again = cdhm::io::loadCalibrationFromBytes(
        kName, std::string_view(written.constData(), static_cast<std::size_t>(written.size())),
        joints);
  } catch (const cdhm::io::InputError& e) {
    FUZZ_CHECK(false, "the written form of an accepted file is refused: %s", e.what());
  }
  FUZZ_CHECK(cdhm::io::calibrationToJson(again) == cdhm::io::calibrationToJson(file),
             "the file does not round-trip");

  cdhm::model::SensorParams sensors = arm.model.sensors;
  try {
    cdhm::io::applyCalibrationFile(file, sensors);
  } catch (const cdhm::io::InputError&) {
  }
  try {
    cdhm::io::checkCalibrationAgainstBusMap(file, *arm.bus_map);
  } catch (const cdhm::io::InputError&) {
  }
  return 0;
}
