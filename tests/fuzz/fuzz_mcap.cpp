// The MCAP reader (core/io/mcap.h) and the recording read from it (core/record/mcap_recording.h)
// on untrusted bytes: io::mcap::parse, then mcapRecordingOf for the shipped arm.
//
// Properties: nothing crashes, reads out of bounds, allocates without bound or hits undefined
// behaviour; a refusal is an io::InputError naming the file and giving a reason (any other
// exception escapes and libFuzzer reports it); an accepted file's messages name channels it
// defines, its channels schemas it defines (or none), a complete file's statistics agree with
// what was read; an accepted recording's rows have the arm's sizes and consecutive line numbers.

#include <cstddef>
#include <cstdint>
#include <string_view>

#include "core/io/arm_file.h"
#include "core/io/json_reader.h"
#include "core/io/mcap.h"
#include "core/record/mcap_recording.h"
#include "tests/fuzz/fuzz_check.h"

namespace {
constexpr const char* kName = "fuzz.mcap";
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace cdhm;
  static const model::ArmModel arm = io::loadArmFile(io::defaultArmFilePath());
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  io::mcap::File f;
  try {
    f = io::mcap::parse(bytes, kName);
  } catch (const io::InputError& err) {
    FUZZ_CHECK(!err.reason().empty(), "refused without a reason: %s", err.what());
    FUZZ_CHECK(err.file() == kName, "the refusal names another file: %s", err.what());
    return 0;
  }
  for (const io::mcap::Message& m : f.messages)
    FUZZ_CHECK(f.channels.count(m.channel_id) == 1, "a message on undefined channel %d",
               m.channel_id);
  for (const auto& [id, c] : f.channels)
    FUZZ_CHECK(c.schema_id == 0 || f.schemas.count(c.schema_id) == 1,
               "channel %d on undefined schema %d", id, c.schema_id);
  if (f.complete && f.has_statistics)
    FUZZ_CHECK(f.statistics.message_count == f.messages.size(),
               "statistics say %llu messages, %zu read",
               static_cast<unsigned long long>(f.statistics.message_count), f.messages.size());
  FUZZ_CHECK(f.complete == f.cut.empty(), "complete %d but cut \"%s\"", f.complete, f.cut.c_str());
  try {
    const record::Recording rec = record::mcapRecordingOf(f, kName, arm);
    for (std::size_t k = 0; k < rec.rows.size(); ++k) {
      const record::RecordedCycle& r = rec.rows[k];
      FUZZ_CHECK(r.angles_rad.size() == arm.angles() && r.ctl_setpoint_m.size() == arm.cables() &&
                     r.roles.size() == static_cast<std::size_t>(arm.cables()),
                 "row %zu has another arm's sizes", k);
      FUZZ_CHECK(r.line == static_cast<int>(k) + 1, "row %zu is line %d", k, r.line);
    }
  } catch (const io::InputError& err) {
    FUZZ_CHECK(!err.reason().empty(), "recording refused without a reason: %s", err.what());
    FUZZ_CHECK(err.file() == kName, "the refusal names another file: %s", err.what());
  }
  return 0;
}
