// A path on its own as JSON: round trip, and every refusal naming the file, field and reason.

#include "core/io/path_file.h"

#include <gtest/gtest.h>

#include <QFile>
#include <QTemporaryDir>

#include "core/planning/path_presets.h"

namespace cdhm::io {
namespace {

TEST(PathFile, RoundTripsWaypointsMarkersAndTangents) {
  QTemporaryDir dir;
  const std::string file = (dir.path() + "/p.json").toStdString();
  planning::PathSpec spec = planning::paperLikePath(2.0).spec();
  spec.end_tangent = Eigen::Vector3d(1, 0.5, 0);
  savePathFile(file, spec);
  const planning::PathSpec back = loadPathFile(file);
  ASSERT_EQ(back.waypoints_m.size(), spec.waypoints_m.size());
  for (size_t k = 0; k < spec.waypoints_m.size(); ++k) EXPECT_EQ(back.waypoints_m[k], spec.waypoints_m[k]);
  ASSERT_EQ(back.markers.size(), 6u);
  EXPECT_EQ(back.markers[2].name, "M3");
  EXPECT_EQ(back.markers[2].waypoint, spec.markers[2].waypoint);
  EXPECT_EQ(back.start_tangent, spec.start_tangent);
  EXPECT_EQ(back.end_tangent, spec.end_tangent);
  // Natural ends are null and stay natural.
  spec.start_tangent.reset();
  spec.end_tangent.reset();
  savePathFile(file, spec);
  EXPECT_FALSE(loadPathFile(file).start_tangent);
  EXPECT_FALSE(loadPathFile(file).end_tangent);
  EXPECT_THROW(savePathFile("/proc/no-such-dir/p.json", spec), std::runtime_error);
}

TEST(PathFile, RefusesBadFilesNamingTheField) {
  const std::string head = R"("format": "cdhm-path", "version": 1, )";
  const std::pair<std::string, std::pair<std::string, std::string>> cases[] = {
      {"[1, 2]", {"", "must be a JSON object"}},
      {"{\"format\": \"x\", \"version\": 1, \"waypoints_m\": []}", {"format", "cdhm-path"}},
      {"{" + head.substr(0, head.size() - 2) + "}", {"waypoints_m", "missing"}},
      {"{\"format\": \"cdhm-path\", \"version\": 2, \"waypoints_m\": []}", {"version", "not known"}},
      {"{" + head + R"("waypoints_m": [[2, 0, 0], [2.5, 0]]})", {"waypoints_m[1]", "[x, y, z]"}},
      {"{" + head + R"("waypoints_m": [[2, 0, 0]]})", {"waypoints_m", ""}},
      {"{" + head + R"("waypoints_m": [[2, 0, 0], [2, 0, 0]]})", {"waypoints_m[1]", ""}},
      {"{" + head + R"("waypoints_m": [[2, 0, 0], [3, 0, 0]], "markers": [{"name": "A", "waypoint": 5}]})", {"markers[0]", ""}},
      {"{" + head + R"("waypoints_m": [[2, 0, 0], [3, 0, 0]], "markers": [{"name": "A"}]})", {"markers[0].waypoint", ""}},
      {"{" + head + R"("waypoints_m": [[2, 0, 0], [3, 0, 0]], "start_tangent": [0, 0, 0]})", {"start_tangent", ""}},
      {"{" + head + R"("waypoints_m": [[2, 0, 0], [3, 0, 0]], "speed": 1})", {"speed", ""}},
      {"{" + head + R"("waypoints_m": [[2, 0, 0], [3, 0, 0])", {"", "malformed JSON"}},
  };
  for (const auto& [text, expected] : cases) {
    try {
      parsePathJson("p.json", QByteArray::fromStdString(text));
      ADD_FAILURE() << "accepted: " << text;
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), "p.json");
      EXPECT_EQ(e.field(), expected.first) << text << " → " << e.what();
      EXPECT_NE(e.reason().find(expected.second), std::string::npos) << text << " → " << e.what();
    }
  }
  EXPECT_THROW(loadPathFile("/no/such/path.json"), InputError);
}

}  // namespace
}  // namespace cdhm::io
