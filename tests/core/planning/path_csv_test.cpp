// Tests of core/planning/path_csv: a round trip keeps every bit, and every bad input is refused
// with its line, column and reason.

#include "core/planning/path_csv.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <sstream>

#include "core/planning/path.h"
#include "core/planning/path_presets.h"

namespace cdhm::planning {
namespace {

PathSpec read(const std::string& text, const std::string& source = {}) {
  std::istringstream in(text);
  return readPathCsv(in, source);
}

// The refusal's what() for `text`, or "" if it was read.
std::string refusal(const std::string& text, const std::string& source = {}) {
  try {
    read(text, source);
  } catch (const PathError& e) {
    return e.what();
  }
  return "";
}

TEST(PathCsv, RoundTripKeepsEveryBit) {
  const PathSpec original = paperLikePath(2.0).spec();
  std::ostringstream out;
  writePathCsv(out, original);
  const PathSpec back = read(out.str());
  ASSERT_EQ(back.waypoints_m.size(), original.waypoints_m.size());
  for (std::size_t k = 0; k < back.waypoints_m.size(); ++k)
    EXPECT_EQ(back.waypoints_m[k], original.waypoints_m[k]) << "waypoint " << k;
  ASSERT_EQ(back.markers.size(), 6u);
  for (std::size_t m = 0; m < 6; ++m) {
    EXPECT_EQ(back.markers[m].name, original.markers[m].name);
    EXPECT_EQ(back.markers[m].waypoint, original.markers[m].waypoint);
  }
  // The same path comes out of it.
  const Path a(original), b(back);
  EXPECT_EQ(a.length(), b.length());
  EXPECT_EQ(a.point(0.7), b.point(0.7));
}

TEST(PathCsv, RoundTripOfDenseArcThroughAFile) {
  const PathSpec original = arcPath(0.5, 1.0, 2.0).spec();
  const std::string file =
      (std::filesystem::temp_directory_path() / "cdhm_planning_test_arc.csv").string();
  writePathCsvFile(file, original);
  const PathSpec back = readPathCsvFile(file);
  std::remove(file.c_str());
  ASSERT_EQ(back.waypoints_m.size(), original.waypoints_m.size());
  for (std::size_t k = 0; k < back.waypoints_m.size(); ++k)
    EXPECT_EQ(back.waypoints_m[k], original.waypoints_m[k]) << "waypoint " << k;
  EXPECT_TRUE(back.markers.empty());
}

TEST(PathCsv, ReadsHeaderCommentsBlankLinesSpacesAndCrlf) {
  const PathSpec spec = read(
      "# a path\r\n"
      "\n"
      "X_m, y_m , z_m,marker\r\n"
      "2.0, 0, 0\r\n"
      "  # indented comment\n"
      "2.5,0.1,-0.02, A \n"
      "3,0.2,1e-2,\n");
  ASSERT_EQ(spec.waypoints_m.size(), 3u);
  EXPECT_EQ(spec.waypoints_m[1], Eigen::Vector3d(2.5, 0.1, -0.02));
  EXPECT_EQ(spec.waypoints_m[2], Eigen::Vector3d(3, 0.2, 0.01));
  ASSERT_EQ(spec.markers.size(), 1u);
  EXPECT_EQ(spec.markers[0].name, "A");
  EXPECT_EQ(spec.markers[0].waypoint, 1);
  // Defaults CSV does not store: leave along +x, natural end.
  ASSERT_TRUE(spec.start_tangent.has_value());
  EXPECT_EQ(*spec.start_tangent, Eigen::Vector3d::UnitX());
  EXPECT_FALSE(spec.end_tangent.has_value());
  // No header is fine too.
  EXPECT_EQ(read("0,0,0\n1,0,0\n").waypoints_m.size(), 2u);
}

TEST(PathCsv, TheHeaderGivesTheUnitMetresOrMillimetres) {
  // "x,y,z" is metres, like "x_m,y_m,z_m"; "x_mm,y_mm,z_mm" (the trajectory table's unit) is read
  // as millimetres; either may carry the marker column.
  const PathSpec m = read("x,y,z\n2.0,0,0\n2.17,0.02,0.01\n");
  ASSERT_EQ(m.waypoints_m.size(), 2u);
  EXPECT_EQ(m.waypoints_m[1], Eigen::Vector3d(2.17, 0.02, 0.01));
  const PathSpec mm = read("X_MM, y_mm, z_mm, marker\n2000,0,0\n2170,20,10,M1\n");
  ASSERT_EQ(mm.waypoints_m.size(), 2u);
  EXPECT_DOUBLE_EQ(mm.waypoints_m[0].x(), 2.0);
  EXPECT_DOUBLE_EQ(mm.waypoints_m[1].x(), 2.17);
  EXPECT_DOUBLE_EQ(mm.waypoints_m[1].y(), 0.02);
  EXPECT_DOUBLE_EQ(mm.waypoints_m[1].z(), 0.01);
  ASSERT_EQ(mm.markers.size(), 1u);
  EXPECT_EQ(mm.markers[0].name, "M1");
}

TEST(PathCsv, RefusesEveryBadInputWithLineAndColumn) {
  EXPECT_EQ(refusal("x_m,y_m,z_m\n0,0,0\n1,abc,0\n"),
            "line 3, column 2 (y_m): \"abc\" is not a number");
  EXPECT_EQ(refusal("0,0,0\n1.0x,0,0\n"), "line 2, column 1 (x_m): \"1.0x\" is not a number");
  EXPECT_EQ(refusal("0,0,0\n1,0,\n"),
            "line 2, column 3 (z_m): is empty, expected a number in metres");
  EXPECT_EQ(refusal("0,0,0\n1,nan,0\n"), "line 2, column 2 (y_m): \"nan\" is not a finite number");
  EXPECT_EQ(refusal("0,0,0\n1,0,inf\n"), "line 2, column 3 (z_m): \"inf\" is not a finite number");
  EXPECT_EQ(refusal("0,0,0\n1,0\n"),
            "line 2: expected 3 fields (x_m, y_m, z_m) or 4 (with a marker name), got 2");
  EXPECT_EQ(refusal("0,0,0\n1,0,0,a,b\n"),
            "line 2: expected 3 fields (x_m, y_m, z_m) or 4 (with a marker name), got 5");
  const std::string header_rule =
      "line 1: the header must be \"x_m,y_m,z_m\" or \"x,y,z\" (metres) or \"x_mm,y_mm,z_mm\" "
      "(millimetres), with an optional \",marker\"";
  EXPECT_EQ(refusal("x_m,y_m\n0,0,0\n1,0,0\n"), header_rule);
  EXPECT_EQ(refusal("x_mm,y_m,z_m\n0,0,0\n1,0,0\n"), header_rule) << "one unit for all three";
  EXPECT_EQ(refusal("x,y,z,label\n0,0,0\n1,0,0\n"), header_rule);
  EXPECT_EQ(refusal("x_mm,y_mm,z_mm\n0,0,0\n1,abc,0\n"),
            "line 3, column 2 (y_mm): \"abc\" is not a number");
  EXPECT_EQ(refusal("x_mm,y_mm,z_mm\n0,0,0\n1,0,\n"),
            "line 3, column 3 (z_mm): is empty, expected a number in millimetres");
  EXPECT_EQ(refusal("# only one\n0,0,0\n"), "path: a path needs at least 2 waypoints, got 1");
  EXPECT_EQ(refusal(""), "path: a path needs at least 2 waypoints, got 0");
  EXPECT_EQ(refusal("0,0,0\n1,0,0\n\n1,0,0\n"),
            "line 4: same point as line 2 (duplicate waypoint)");
  EXPECT_EQ(refusal("0,0,0,A\n1,0,0,A\n"),
            "line 2, column 4 (marker): marker \"A\" is already on line 1");
  // A file name in front where known; the parts apart for a GUI.
  EXPECT_EQ(refusal("0,0,0\n1,x,0\n", "p.csv"),
            "p.csv line 2, column 2 (y_m): \"x\" is not a number");
  try {
    read("0,0,0\n1,x,0\n", "p.csv");
    FAIL();
  } catch (const PathError& e) {
    EXPECT_EQ(e.where(), "p.csv line 2, column 2 (y_m)");
    EXPECT_EQ(e.reason(), "\"x\" is not a number");
  }
}

// Regression (fuzz_path_csv): "0,0,0\n1,099999…992.2,0" was read, and splining it overflowed the
// arc-length table's node count. The reader refuses what findPathSpecProblem refuses, on its line.
TEST(PathCsv, AWaypointBeyondReachIsRefusedOnItsLine) {
  EXPECT_EQ(refusal("2.0,0,0\n3.1,5.00,0\n.03,099999999999999999999999999999999999992.2,0.03\n"),
            "line 3: is more than 100 m from the base (coordinates in metres?)");
  EXPECT_EQ(refusal("x_m,y_m,z_m\n0,0,0\n60,0,0\n0,0.1,0\n", "far.csv"),
            "far.csv line 4: the path up to this waypoint is longer than 100 m");
}

// Regression (fuzz_path_csv): a marker name with a carriage return inside ("0,0,06,;00\r ee") was
// read, and writePathCsv then refused it: a path loaded from CSV could not be saved again. The
// reader refuses what the writer cannot hold.
TEST(PathCsv, AMarkerNameTheWriterCannotHoldIsRefusedOnRead) {
  EXPECT_EQ(refusal("0,0,0,0\n0,0,06,;00eee\r eee\n"),
            "line 2, column 4 (marker): a marker name cannot hold a quote or a line break");
  EXPECT_EQ(refusal("0,0,0\n1,0,0,\"M1\"\n"),
            "line 2, column 4 (marker): a marker name cannot hold a quote or a line break");
  // A trailing carriage return (CRLF files) is no part of the name.
  std::istringstream in("0,0,0,A\r\n1,0,0,B\r\n");
  PathSpec spec = readPathCsv(in);
  std::ostringstream out;
  writePathCsv(out, spec);
  std::istringstream back(out.str());
  EXPECT_EQ(readPathCsv(back).markers[1].name, "B");
}

TEST(PathCsv, FileErrors) {
  EXPECT_THROW(readPathCsvFile("/nonexistent/dir/path.csv"), PathError);
  try {
    readPathCsvFile("/nonexistent/dir/path.csv");
  } catch (const PathError& e) {
    EXPECT_EQ(std::string(e.what()), "/nonexistent/dir/path.csv: cannot be opened for reading");
  }
  EXPECT_THROW(writePathCsvFile("/nonexistent/dir/path.csv", paperLikePath().spec()), PathError);
}

TEST(PathCsv, WriterRefusesWhatCsvCannotHold) {
  PathSpec spec = paperLikePath().spec();
  spec.markers[2].name = "a,b";
  std::ostringstream out;
  EXPECT_THROW(writePathCsv(out, spec), PathError);
  spec = paperLikePath().spec();
  spec.markers.push_back(MarkerSpec{"again", 1});
  try {
    writePathCsv(out, spec);
    FAIL();
  } catch (const PathError& e) {
    EXPECT_EQ(std::string(e.what()),
              "markers[6]: CSV holds one marker per waypoint; waypoint 1 already has \"M1\"");
  }
}

}  // namespace
}  // namespace cdhm::planning
