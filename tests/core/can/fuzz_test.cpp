// Untrusted input into every decoder: random frames (valid and invalid ids and DLCs) and random
// text lines. Nothing may crash or read out of bounds (run under the sanitizer preset too); every
// refusal has a reason, and what is accepted re-encodes to the same frame.

#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <iterator>
#include <random>
#include <string>

#include "core/can/candump.h"
#include "core/can/drive_pdo.h"
#include "core/can/emcy.h"
#include "core/can/heartbeat.h"
#include "core/can/nmt.h"
#include "core/can/sdo.h"
#include "core/can/sensor_pdo.h"

namespace cdhm::can {
namespace {

// A random frame, biased towards the ids and lengths the decoders care about.
Frame randomFrame(std::mt19937& rng) {
  static constexpr std::uint32_t kBases[] = {0x000, 0x080, 0x180, 0x200, 0x300,
                                             0x580, 0x600, 0x700, 0x780};
  std::uniform_int_distribution<int> coin(0, 3), base(0, 8), node(0, 127), dlc(0, 15), byte(0, 255),
      anyId(0, 0xFFF);
  Frame frame;
  frame.id = coin(rng) == 0 ? static_cast<std::uint32_t>(anyId(rng))
                            : kBases[base(rng)] +
                                  (coin(rng) == 0 ? 0u : static_cast<std::uint32_t>(node(rng)));
  frame.dlc = static_cast<std::uint8_t>(coin(rng) == 0 ? dlc(rng) : dlc(rng) % 9);
  for (std::uint8_t& b : frame.data) b = static_cast<std::uint8_t>(byte(rng));
  // Often a meaningful first byte (NMT command, NMT state, SDO command) and 12-bit U16 values.
  static constexpr std::uint8_t kFirstBytes[] = {0x00, 0x01, 0x02, 0x04, 0x05, 0x7F, 0x80, 0x81,
                                                 0x82, 0x22, 0x23, 0x2B, 0x2F, 0x40, 0x42, 0x43,
                                                 0x47, 0x4B, 0x4F, 0x60, 0x85, 0xA0, 0xC0, 0xE0};
  std::uniform_int_distribution<std::size_t> first(0, std::size(kFirstBytes) - 1);
  if (coin(rng) != 0) frame.data[0] = kFirstBytes[first(rng)];
  if (coin(rng) == 0) {
    for (std::size_t i = 1; i < frame.data.size(); i += 2) frame.data[i] &= 0x0F;
  }
  // Encoders zero the unused bytes; do the same so that re-encoding can be compared.
  for (std::size_t i = frame.dlc; i < frame.data.size(); ++i) frame.data[i] = 0;
  return frame;
}

template <typename T>
void expectReason(const Result<T>& result) {
  if (!result.ok()) {
    EXPECT_FALSE(result.reason().empty());
  }
}

TEST(CanFuzz, RandomFramesIntoEveryDecoder) {
  std::mt19937 rng(424242);
  // How often each decoder accepted: nmt, heartbeat, emcy, setpoint, feedback, controlword,
  // sensor, SDO request, SDO response.
  std::array<int, 9> accepted{};
  for (int i = 0; i < 200000; ++i) {
    const Frame frame = randomFrame(rng);

    const Result<NmtMessage> nmt = decodeNmt(frame);
    expectReason(nmt);
    if (nmt.ok()) {
      EXPECT_EQ(encodeNmt(nmt->command, nmt->node), frame);
    }

    expectReason(decodeSync(frame));

    const Result<Heartbeat> heartbeat = decodeHeartbeat(frame);
    expectReason(heartbeat);
    if (heartbeat.ok()) {
      EXPECT_EQ(encodeHeartbeat(heartbeat->node, heartbeat->state), frame);
    }

    const Result<Emergency> emcy = decodeEmergency(frame);
    expectReason(emcy);
    if (emcy.ok()) {
      EXPECT_EQ(encodeEmergency(*emcy), frame);
    }

    const Result<PositionSetpoint> setpoint = decodePositionSetpoint(frame);
    expectReason(setpoint);
    if (setpoint.ok()) {
      EXPECT_EQ(encodePositionSetpoint(setpoint->node, setpoint->position_counts), frame);
    }

    const Result<DriveFeedback> feedback = decodeDriveFeedback(frame);
    expectReason(feedback);
    if (feedback.ok()) {
      EXPECT_EQ(feedback->has_current
                    ? encodeDriveFeedbackWithCurrent(feedback->node, feedback->statusword,
                                                     feedback->position_counts, feedback->current_mA)
                    : encodeDriveFeedback(feedback->node, feedback->statusword, feedback->position_counts),
                frame);
    }

    const Result<ControlwordCommand> controlword = decodeControlword(frame);
    expectReason(controlword);
    if (controlword.ok()) {
      EXPECT_EQ(encodeControlword(controlword->node, controlword->controlword), frame);
    }

    const Result<SensorCounts> sensor = decodeSensorCounts(frame);
    expectReason(sensor);
    if (sensor.ok()) {
      EXPECT_EQ(encodeSensorCounts(sensor->node, sensor->counts), frame);
    }

    // SDO frames may carry reserved bits and unused bytes, so a decoded one re-encodes to a
    // frame that decodes to the same value.
    const Result<SdoRequest> request = decodeSdoRequest(frame);
    expectReason(request);
    if (request.ok()) {
      const Result<Frame> again = encodeSdoRequest(*request);
      ASSERT_TRUE(again.ok()) << again.reason();
      EXPECT_EQ(*decodeSdoRequest(*again), *request);
    }
    const Result<SdoResponse> response = decodeSdoResponse(frame);
    expectReason(response);
    if (response.ok()) {
      const Result<Frame> again = encodeSdoResponse(*response);
      ASSERT_TRUE(again.ok()) << again.reason();
      EXPECT_EQ(*decodeSdoResponse(*again), *response);
      expectReason(decodeSdoResponse(frame, sdoUpload(response->node, response->index, 0)));
    }

    const std::array<bool, 9> ok = {nmt.ok(),      heartbeat.ok(), emcy.ok(),
                                    setpoint.ok(), feedback.ok(),  controlword.ok(),
                                    sensor.ok(),   request.ok(),   response.ok()};
    for (std::size_t k = 0; k < ok.size(); ++k) accepted[k] += ok[k];
  }
  // The generator reaches every success path too, not only the refusals.
  for (std::size_t k = 0; k < accepted.size(); ++k) EXPECT_GT(accepted[k], 20) << "decoder " << k;
}

TEST(CanFuzz, RandomTextIntoTheCandumpParser) {
  std::mt19937 rng(31337);
  const std::string alphabet = "()0123456789.#aAfFgRr can\n\r";
  const std::string valid = "(1436509052.249713) can0 185#2700A0860100";
  std::uniform_int_distribution<std::size_t> pick(0, alphabet.size() - 1), length(0, 60),
      position(0, valid.size() - 1);
  std::uniform_int_distribution<int> mode(0, 2);
  for (int i = 0; i < 100000; ++i) {
    std::string line;
    if (mode(rng) == 0) {
      for (std::size_t n = length(rng); n > 0; --n) line += alphabet[pick(rng)];
    } else {
      // A valid line with a few characters replaced, inserted or removed.
      line = valid;
      for (int edits = mode(rng) + 1; edits > 0; --edits) {
        const std::size_t at = position(rng) % line.size();
        switch (mode(rng)) {
          case 0:
            line[at] = alphabet[pick(rng)];
            break;
          case 1:
            line.insert(at, 1, alphabet[pick(rng)]);
            break;
          default:
            line.erase(at, 1);
            break;
        }
        if (line.empty()) break;
      }
    }
    const Result<CandumpRecord> record = parseCandumpLine(line);
    expectReason(record);
    if (record.ok()) {
      // Whatever is accepted formats to a canonical line that parses back to the same record.
      const std::string canonical = formatCandumpLine(*record);
      ASSERT_FALSE(canonical.empty()) << line;
      EXPECT_EQ(checkCandumpFormat(canonical), std::nullopt);
      EXPECT_EQ(*parseCandumpLine(canonical), *record);
    }
  }
}

}  // namespace
}  // namespace cdhm::can
