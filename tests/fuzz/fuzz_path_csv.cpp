// The path CSV reader (core/planning/path_csv.h, the istream version) on untrusted text, and the
// spline built from what it accepts.
//
// Properties: nothing crashes, reads out of bounds, hits undefined behaviour or hangs; a refusal is
// a planning::PathError with a reason; an accepted spec is usable (findPathSpecProblem finds
// nothing), and writing it (writePathCsv) gives CSV that reads back to the same waypoints and
// markers; the spline through it is built or refused with a PathError, and where it is built its
// length is not negative.

#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>

#include "core/planning/path.h"
#include "core/planning/path_csv.h"
#include "tests/fuzz/fuzz_check.h"

using namespace cdhm::planning;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  PathSpec spec;
  try {
    spec = readPathCsv(in, "fuzz.csv");
  } catch (const PathError& e) {
    FUZZ_CHECK(!e.reason().empty(), "refused without a reason: %s", e.what());
    return 0;
  }
  const auto problem = findPathSpecProblem(spec);
  FUZZ_CHECK(!problem, "an accepted spec has a problem: %s", problem->reason.c_str());

  // Write and read back.
  std::ostringstream out;
  try {
    writePathCsv(out, spec);
  } catch (const PathError& e) {
    FUZZ_CHECK(false, "a path read from CSV cannot be written to CSV: %s", e.what());
  }
  std::istringstream back(out.str());
  PathSpec again;
  try {
    again = readPathCsv(back, "written.csv");
  } catch (const PathError& e) {
    FUZZ_CHECK(false, "the written CSV is refused: %s\n%s", e.what(), out.str().c_str());
  }
  FUZZ_CHECK(again.waypoints_m == spec.waypoints_m, "the waypoints do not round-trip");
  FUZZ_CHECK(again.markers.size() == spec.markers.size(), "the markers do not round-trip");
  for (std::size_t k = 0; k < spec.markers.size(); ++k)
    FUZZ_CHECK(again.markers[k].name == spec.markers[k].name &&
                   again.markers[k].waypoint == spec.markers[k].waypoint,
               "marker %zu does not round-trip", k);

  // The spline through it (what the planner and the GUI build from a file).
  try {
    const Path path(spec);
    FUZZ_CHECK(!(path.length() < 0), "negative length %g", path.length());
  } catch (const PathError& e) {
    FUZZ_CHECK(!e.reason().empty(), "the spline is refused without a reason");
  }
  return 0;
}
