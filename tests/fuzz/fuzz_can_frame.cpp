// Every CAN frame decoder of core/can on one untrusted frame: NMT, SYNC, heartbeat, EMCY, the
// drive PDOs (setpoint, feedback, controlword), the sensor board PDO, SDO requests, SDO responses
// alone and against a request, plus the names of what was decoded.
//
// Input: [id lo] [id hi] [dlc] [8 data bytes] [request: kind, node, index lo, index hi, subindex],
// missing bytes read as 0. The id (16 bits) and dlc (8 bits) are not masked, so invalid frames
// reach the decoders too. Properties: nothing crashes or reads out of bounds; every refusal has a
// reason; whatever is accepted re-encodes to the same frame (SDO: to a frame that decodes to the
// same value); a response accepted against a request answers that request.

#include <cstddef>
#include <cstdint>

#include "core/can/cia402.h"
#include "core/can/cob_id.h"
#include "core/can/drive_pdo.h"
#include "core/can/emcy.h"
#include "core/can/heartbeat.h"
#include "core/can/nmt.h"
#include "core/can/sdo.h"
#include "core/can/sdo_abort.h"
#include "core/can/sensor_pdo.h"
#include "tests/fuzz/fuzz_check.h"

namespace {

using namespace cdhm::can;

template <typename T>
void checkReason(const Result<T>& result, const char* decoder) {
  if (!result.ok()) FUZZ_CHECK(!result.reason().empty(), "%s refused without a reason", decoder);
}

// A name lookup must give text for every value.
void checkName(std::string_view name, const char* what) {
  FUZZ_CHECK(!name.empty(), "%s gave an empty name", what);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  auto byte = [&](std::size_t i) -> std::uint8_t { return i < size ? data[i] : 0; };
  Frame frame;
  frame.id = static_cast<std::uint32_t>(byte(0) | (byte(1) << 8));
  frame.dlc = byte(2);
  for (std::size_t i = 0; i < frame.data.size(); ++i) frame.data[i] = byte(3 + i);
  // Encoders zero the bytes past the DLC: do the same so that == compares the wire.
  for (std::size_t i = frame.dlc; i < frame.data.size(); ++i) frame.data[i] = 0;
  FUZZ_CHECK(frame.payload().size() <= kMaxDataLength, "payload() longer than 8 bytes");

  const Result<CobId> cob = classifyCobId(frame.id);
  checkReason(cob, "classifyCobId");
  if (cob.ok()) {
    checkName(functionName(cob->function), "functionName");
    FUZZ_CHECK(cobId(cob->function, cob->node) == frame.id, "COB-ID 0x%X does not rebuild",
               static_cast<unsigned>(frame.id));
  }

  const Result<NmtMessage> nmt = decodeNmt(frame);
  checkReason(nmt, "decodeNmt");
  if (nmt.ok()) {
    FUZZ_CHECK(encodeNmt(nmt->command, nmt->node) == frame, "NMT does not re-encode");
    checkName(nmtCommandName(nmt->command), "nmtCommandName");
  }

  const Result<std::monostate> sync = decodeSync(frame);
  checkReason(sync, "decodeSync");
  FUZZ_CHECK(sync.ok() == isSync(frame), "decodeSync and isSync disagree");
  if (sync.ok()) FUZZ_CHECK(encodeSync() == frame, "SYNC does not re-encode");

  const Result<Heartbeat> heartbeat = decodeHeartbeat(frame);
  checkReason(heartbeat, "decodeHeartbeat");
  if (heartbeat.ok()) {
    FUZZ_CHECK(encodeHeartbeat(heartbeat->node, heartbeat->state) == frame,
               "heartbeat does not re-encode");
    checkName(nmtStateName(heartbeat->state), "nmtStateName");
  }

  const Result<Emergency> emcy = decodeEmergency(frame);
  checkReason(emcy, "decodeEmergency");
  if (emcy.ok()) {
    FUZZ_CHECK(encodeEmergency(*emcy) == frame, "EMCY does not re-encode");
    checkName(emcyMeaning(emcy->error_code), "emcyMeaning");
    checkName(emcyErrorClass(emcy->error_code), "emcyErrorClass");
  }

  const Result<PositionSetpoint> setpoint = decodePositionSetpoint(frame);
  checkReason(setpoint, "decodePositionSetpoint");
  if (setpoint.ok())
    FUZZ_CHECK(encodePositionSetpoint(setpoint->node, setpoint->position_counts) == frame,
               "setpoint does not re-encode");

  const Result<DriveFeedback> feedback = decodeDriveFeedback(frame);
  checkReason(feedback, "decodeDriveFeedback");
  if (feedback.ok()) {
    const Frame again = feedback->has_current
                            ? encodeDriveFeedbackWithCurrent(feedback->node, feedback->statusword,
                                                             feedback->position_counts, feedback->current_mA)
                            : encodeDriveFeedback(feedback->node, feedback->statusword, feedback->position_counts);
    FUZZ_CHECK(again == frame, "drive feedback does not re-encode");
    checkName(driveStateName(driveState(feedback->statusword)), "driveStateName");
  }

  const Result<ControlwordCommand> controlword = decodeControlword(frame);
  checkReason(controlword, "decodeControlword");
  if (controlword.ok())
    FUZZ_CHECK(encodeControlword(controlword->node, controlword->controlword) == frame,
               "controlword does not re-encode");

  const Result<SensorCounts> sensor = decodeSensorCounts(frame);
  checkReason(sensor, "decodeSensorCounts");
  if (sensor.ok()) {
    for (std::uint16_t c : sensor->counts) FUZZ_CHECK(c <= kMaxAdcCount, "count %u > 4095", c);
    FUZZ_CHECK(encodeSensorCounts(sensor->node, sensor->counts) == frame,
               "sensor counts do not re-encode");
  }
  // A drive's feedback and a board's share 0x180 + n. 6 bytes (protocol.md's drive feedback) are
  // never a board's; 8 bytes (with the drive's current, as the console maps it) may be either,
  // and the bus map says which node sent it (CanArm decodes by the node's role).
  FUZZ_CHECK(!(feedback.ok() && sensor.ok()) || (frame.dlc == 8 && feedback->has_current),
             "a 6-byte frame decoded as drive and sensor feedback");

  // SDO, server side.
  const Result<SdoRequest> request = decodeSdoRequest(frame);
  checkReason(request, "decodeSdoRequest");
  if (request.ok()) {
    const Result<Frame> again = encodeSdoRequest(*request);
    FUZZ_CHECK(again.ok(), "a decoded SDO request does not encode: %.*s",
               static_cast<int>(again.reason().size()), again.reason().data());
    const Result<SdoRequest> twice = decodeSdoRequest(*again);
    FUZZ_CHECK(twice.ok() && *twice == *request, "SDO request does not round-trip");
    if (request->kind == SdoRequestKind::kAbort)
      checkName(sdoAbortMeaning(request->abort_code), "sdoAbortMeaning");
  }

  // SDO, client side: alone, then against a request built from the rest of the input.
  const Result<SdoResponse> response = decodeSdoResponse(frame);
  checkReason(response, "decodeSdoResponse");
  if (response.ok()) {
    const Result<Frame> again = encodeSdoResponse(*response);
    FUZZ_CHECK(again.ok(), "a decoded SDO response does not encode: %.*s",
               static_cast<int>(again.reason().size()), again.reason().data());
    const Result<SdoResponse> twice = decodeSdoResponse(*again);
    FUZZ_CHECK(twice.ok() && *twice == *response, "SDO response does not round-trip");
    if (response->kind == SdoResponseKind::kUploadData) {
      FUZZ_CHECK(response->size >= 1 && response->size <= 4, "upload size %u", response->size);
      (void)response->signedValue();
    }
    if (response->kind == SdoResponseKind::kAbort)
      checkName(sdoAbortMeaning(response->abort_code), "sdoAbortMeaning");
  }
  const std::uint8_t kind = byte(11) % 3;
  const std::uint8_t node = byte(12);
  const auto index = static_cast<std::uint16_t>(byte(13) | (byte(14) << 8));
  const std::uint8_t subindex = byte(15);
  SdoRequest asked;
  if (kind == 0) {
    asked = sdoUpload(node, index, subindex);
  } else if (kind == 1) {
    asked = sdoDownload(node, SdoWrite{index, subindex, static_cast<std::uint8_t>(1 + byte(16) % 4),
                                       byte(17)});
  } else {
    asked = sdoAbortRequest(node, index, subindex, sdo_abort::kTimeout);
  }
  const Result<SdoResponse> answer = decodeSdoResponse(frame, asked);
  checkReason(answer, "decodeSdoResponse(request)");
  if (answer.ok()) {
    FUZZ_CHECK(response.ok() && *answer == *response, "accepted against a request but not alone");
    FUZZ_CHECK(asked.kind != SdoRequestKind::kAbort, "a response accepted for a client abort");
    FUZZ_CHECK(answer->node == asked.node && answer->index == asked.index &&
                   answer->subindex == asked.subindex,
               "the response answers another object or node");
    if (answer->kind == SdoResponseKind::kDownloadAck)
      FUZZ_CHECK(asked.kind == SdoRequestKind::kDownload, "a download ack for an upload");
    if (answer->kind == SdoResponseKind::kUploadData) {
      FUZZ_CHECK(asked.kind == SdoRequestKind::kUpload, "upload data for a download");
      (void)readBackMatches(SdoWrite{index, subindex, 4, 0}, *answer);
    }
  }
  return 0;
}
