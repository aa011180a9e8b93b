// The environment-file loader (core/env/environment_file.h) on untrusted bytes, through
// loadEnvironmentFromBytes: the same loader as loadEnvironment after the file is read.
//
// Properties: nothing crashes, reads out of bounds or hits undefined behaviour; a refusal is an
// io::InputError naming a file and giving a reason (any other exception escapes and libFuzzer
// reports it); an accepted environment has solids with names and positive sizes, and every solid's
// tessellation, convex wall pieces and bounds are finite. A mesh file is read relative to the
// working directory (scripts/fuzz.sh runs the targets in an empty one: a mesh is refused as missing).

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "core/env/environment_file.h"
#include "core/io/json_reader.h"
#include "tests/fuzz/fuzz_check.h"

namespace {
constexpr const char* kName = "fuzz-environment.json";
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  cdhm::env::Environment e;
  try {
    e = cdhm::env::loadEnvironmentFromBytes(kName, bytes);
  } catch (const cdhm::io::InputError& err) {
    FUZZ_CHECK(!err.reason().empty(), "refused without a reason: %s", err.what());
    FUZZ_CHECK(!err.file().empty(), "the refusal names no file: %s", err.what());
    return 0;
  }
  FUZZ_CHECK(!e.solids.empty(), "an accepted environment without solids");
  FUZZ_CHECK(e.margin_m >= 0 && e.margin_m <= 1, "margin %g", e.margin_m);
  for (const cdhm::env::Solid& s : e.solids) {
    FUZZ_CHECK(!s.name.empty(), "a solid without a name");
    const cdhm::env::TriangleMesh m = cdhm::env::tessellate(s, 16);
    FUZZ_CHECK(!m.triangles.empty(), "%s: no triangles", s.name.c_str());
    for (const Eigen::Vector3d& v : m.vertices) FUZZ_CHECK(v.allFinite(), "%s: a vertex is not finite", s.name.c_str());
    for (const Eigen::Vector3i& t : m.triangles)
      FUZZ_CHECK(t.minCoeff() >= 0 && t.maxCoeff() < static_cast<int>(m.vertices.size()), "%s: a bad index", s.name.c_str());
    for (const cdhm::env::ConvexBox& b : cdhm::env::convexWallPieces(s, 8, 4))
      FUZZ_CHECK(b.center_m.allFinite() && (b.half_m.array() > 0).all(), "%s: a bad wall piece", s.name.c_str());
  }
  return 0;
}
