// The environment file: the shipped ones load; every kind of bad file is refused naming the file,
// the field and the reason (a table, like the CLI's BadInput).
#include <gtest/gtest.h>

#include <QDir>
#include <QFile>
#include <QTemporaryDir>
#include <cstring>

#include "core/env/environment_file.h"
#include "core/io/json_reader.h"
#include "tests/support/test_arm.h"

namespace cdhm::env {
namespace {

TEST(EnvironmentFile, TheShippedEnvironmentsLoadWithTheirSolids) {
  const Environment pipe = loadEnvironment(test::resourcePath("environments/pipe-elbow.json"));
  EXPECT_EQ(pipe.name, "pipe-elbow");
  EXPECT_DOUBLE_EQ(pipe.margin_m, 0.02);
  ASSERT_GE(pipe.find("elbow"), 0);
  const Solid& elbow = pipe.solids[static_cast<std::size_t>(pipe.find("elbow"))];
  EXPECT_EQ(elbow.shape, Solid::Shape::kTubeBend);
  // The elbow ends where the outlet starts, heading +y.
  const Solid& outlet = pipe.solids[static_cast<std::size_t>(pipe.find("outlet"))];
  EXPECT_LT((elbow.bendEnd() - outlet.from_m).norm(), 1e-9);
  EXPECT_LT((elbow.bendEndDir() - Eigen::Vector3d::UnitY()).norm(), 1e-12);
  for (const char* f : {"environments/cluttered-cell.json", "environments/engine-annulus.json"}) {
    const Environment e = loadEnvironment(test::resourcePath(f));
    EXPECT_FALSE(e.solids.empty()) << f;
    EXPECT_FALSE(e.notes.empty()) << f;
  }
}

TEST(EnvironmentFile, ARotatedBoxAndAMeshAreInTheBaseFrame) {
  QTemporaryDir dir;
  QFile stl(dir.filePath("tri.stl"));
  ASSERT_TRUE(stl.open(QIODevice::WriteOnly));
  // One triangle in millimetres; scale 0.001 and a pose move it.
  stl.write("solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1000 0 0\nvertex 0 1000 0\nendloop\nendfacet\nendsolid t\n");
  stl.close();
  QFile env(dir.filePath("e.json"));
  ASSERT_TRUE(env.open(QIODevice::WriteOnly));
  env.write(R"({"format": "cdhm-environment", "version": 1, "name": "t", "solids": [
    {"name": "plate", "mesh": {"file": "tri.stl", "scale": 0.001, "pose": {"xyz_m": [1, 2, 3], "rpy_deg": [0, 0, 90]}}},
    {"name": "b", "box": {"center_m": [0, 0, 0], "size_m": [2, 1, 1], "rpy_deg": [0, 0, 90]}}]})");
  env.close();
  const Environment e = loadEnvironment(dir.filePath("e.json").toStdString());
  const TriangleMesh& m = e.solids[0].mesh;
  ASSERT_EQ(m.triangles.size(), 1u);
  // (1, 0, 0) turned 90° about z → (0, 1, 0), then moved by (1, 2, 3).
  bool found = false;
  for (const Eigen::Vector3d& v : m.vertices) found |= (v - Eigen::Vector3d(1, 3, 3)).norm() < 1e-9;
  EXPECT_TRUE(found);
  EXPECT_NEAR(e.bounds().max().y(), 3.0, 1e-9);
  // The box's 2 m side now lies along y.
  const TriangleMesh box = tessellate(e.solids[1]);
  double ymax = 0;
  for (const Eigen::Vector3d& v : box.vertices) ymax = std::max(ymax, v.y());
  EXPECT_NEAR(ymax, 1.0, 1e-12);
}

struct Bad {
  const char* what;
  const char* json;       // the environment file
  const char* field;      // the field the error names ("" for the file itself)
  const char* reason;     // a part of the reason
  const char* file = "bad.json";  // the file the error names (a mesh's own where it does not load)
};

constexpr const char* kHead = R"({"format": "cdhm-environment", "version": 1, "name": "t", "solids": [)";

TEST(EnvironmentFile, EveryBadFileIsRefusedNamingFileFieldAndReason) {
  QTemporaryDir dir;
  {
    QFile broken(dir.filePath("broken.stl"));
    ASSERT_TRUE(broken.open(QIODevice::WriteOnly));
    broken.write("solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0\n");  // cut in the middle
  }
  {
    QFile empty(dir.filePath("empty.obj"));
    ASSERT_TRUE(empty.open(QIODevice::WriteOnly));
    empty.write("# points only\nv 0 0 0\nv 1 0 0\nv 0 1 0\n");
  }
  const std::vector<Bad> table = {
      {"unknown shape", R"({"name": "c", "cone": {"radius_m": 1}}]})", "solids[0]", "unknown shape \"cone\""},
      {"no shape", R"({"name": "c"}]})", "solids[0]", "shape is missing"},
      {"two shapes", R"({"name": "c", "sphere": {"center_m": [0,0,0], "radius_m": 1}, "box": {"center_m": [0,0,0], "size_m": [1,1,1]}}]})",
       "solids[0]", "one shape"},
      {"negative radius", R"({"name": "s", "sphere": {"center_m": [0,0,0], "radius_m": -0.1}}]})", "solids[0].sphere.radius_m", "positive"},
      {"zero box side", R"({"name": "b", "box": {"center_m": [0,0,0], "size_m": [1,0,1]}}]})", "solids[0].box.size_m", "positive"},
      {"negative wall", R"({"name": "t", "tube": {"from_m": [0,0,0], "to_m": [1,0,0], "inner_radius_m": 0.1, "wall_m": -0.01}}]})",
       "solids[0].tube.wall_m", "wall must be positive"},
      {"zero wall", R"({"name": "t", "tube": {"from_m": [0,0,0], "to_m": [1,0,0], "inner_radius_m": 0.1, "wall_m": 0}}]})",
       "solids[0].tube.wall_m", "wall must be positive"},
      {"no wall", R"({"name": "t", "tube": {"from_m": [0,0,0], "to_m": [1,0,0], "inner_radius_m": 0.1}}]})",
       "solids[0].tube.wall_m", "missing"},
      {"tube without length", R"({"name": "t", "tube": {"from_m": [1,0,0], "to_m": [1,0,0], "inner_radius_m": 0.1, "wall_m": 0.01}}]})",
       "solids[0].tube.to_m", "no length"},
      {"bend tighter than its bore", R"({"name": "e", "tube_bend": {"start_m": [0,0,0], "start_dir": [1,0,0], "turn_dir": [0,1,0], "bend_radius_m": 0.05, "angle_deg": 90, "inner_radius_m": 0.09, "wall_m": 0.005}}]})",
       "solids[0].tube_bend.bend_radius_m", "cut through itself"},
      {"bend turning nowhere", R"({"name": "e", "tube_bend": {"start_m": [0,0,0], "start_dir": [1,0,0], "turn_dir": [2,0,0], "bend_radius_m": 0.5, "angle_deg": 90, "inner_radius_m": 0.09, "wall_m": 0.005}}]})",
       "solids[0].tube_bend.turn_dir", "parallel"},
      {"bend of 400 degrees", R"({"name": "e", "tube_bend": {"start_m": [0,0,0], "start_dir": [1,0,0], "turn_dir": [0,1,0], "bend_radius_m": 0.5, "angle_deg": 400, "inner_radius_m": 0.09, "wall_m": 0.005}}]})",
       "solids[0].tube_bend.angle_deg", "between 0 and 360"},
      {"zero direction", R"({"name": "e", "tube_bend": {"start_m": [0,0,0], "start_dir": [0,0,0], "turn_dir": [0,1,0], "bend_radius_m": 0.5, "angle_deg": 90, "inner_radius_m": 0.09, "wall_m": 0.005}}]})",
       "solids[0].tube_bend.start_dir", "not zero"},
      {"NaN as a string", R"({"name": "s", "sphere": {"center_m": [0,0,0], "radius_m": "NaN"}}]})", "solids[0].sphere.radius_m", ""},
      {"NaN literal", R"({"name": "s", "sphere": {"center_m": [0,0,NaN], "radius_m": 1}}]})", "", "malformed JSON"},
      {"millimetres as metres", R"({"name": "s", "sphere": {"center_m": [0,0,0], "radius_m": 500}}]})", "solids[0].sphere.radius_m", "100 m"},
      {"missing mesh", R"({"name": "m", "mesh": {"file": "nowhere.stl"}}]})", "", "no such mesh file", "nowhere.stl"},
      {"broken mesh", R"({"name": "m", "mesh": {"file": "broken.stl"}}]})", "", "does not load", "broken.stl"},
      {"empty mesh", R"({"name": "m", "mesh": {"file": "empty.obj"}}]})", "", "", "empty.obj"},  // Assimp: "no output meshes",
      {"negative mesh scale", R"({"name": "m", "mesh": {"file": "broken.stl", "scale": -1}}]})", "solids[0].mesh.scale", "positive"},
      {"unknown key", R"({"name": "s", "sphere": {"center_m": [0,0,0], "radius_m": 1, "colour": "red"}}]})", "solids[0].sphere.colour", ""},
      {"same name twice", R"({"name": "s", "sphere": {"center_m": [0,0,0], "radius_m": 1}}, {"name": "s", "sphere": {"center_m": [1,0,0], "radius_m": 1}}]})",
       "solids[1].name", "names another solid"},
      {"no solids", R"(]})", "solids", "at least one solid"},
      {"negative margin", R"({"name": "s", "sphere": {"center_m": [0,0,0], "radius_m": 1}}], "margin_m": -0.01})", "margin_m", "between 0 and 1"},
  };
  for (const Bad& b : table) {
    SCOPED_TRACE(b.what);
    const std::string path = dir.filePath("bad.json").toStdString();
    {
      QFile f(QString::fromStdString(path));
      ASSERT_TRUE(f.open(QIODevice::WriteOnly | QIODevice::Truncate));
      f.write((std::string(kHead) + b.json).c_str());
    }
    const QStringList before = QDir(dir.path()).entryList(QDir::Files);
    try {
      loadEnvironment(path);
      ADD_FAILURE() << "accepted";
    } catch (const io::InputError& e) {
      const std::string file = e.file();
      EXPECT_EQ(file.substr(file.size() - std::min(file.size(), std::strlen(b.file))), b.file) << e.what();
      if (*b.field) {
        EXPECT_EQ(e.field().rfind(b.field, 0), 0u) << e.what();
      }
      EXPECT_NE(e.reason().find(b.reason), std::string::npos) << e.what();
      EXPECT_FALSE(e.reason().empty());
    }
    EXPECT_EQ(QDir(dir.path()).entryList(QDir::Files), before);  // nothing written
  }
}

}  // namespace
}  // namespace cdhm::env
