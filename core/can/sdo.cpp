#include "core/can/sdo.h"

#include "core/can/byte_order.h"
#include "core/can/cob_id.h"
#include "core/can/frame_check.h"

namespace cdhm::can {

namespace {

// Every SDO frame carries 8 bytes.
constexpr std::uint8_t kSdoLength = 8;

// Command specifier (bits 7..5 of byte 0) and the expedited-transfer flags.
constexpr std::uint8_t specifier(std::uint8_t command) { return command >> 5; }
constexpr std::uint8_t kExpeditedBit = 0x02;
constexpr std::uint8_t kSizeIndicatedBit = 0x01;

constexpr std::uint8_t kCommandDownloadExpedited = 0x23;  // | (4 − size) << 2
constexpr std::uint8_t kCommandDownloadNoSize = 0x22;
constexpr std::uint8_t kCommandUpload = 0x40;
constexpr std::uint8_t kCommandDownloadAck = 0x60;
constexpr std::uint8_t kCommandUploadExpedited = 0x43;  // | (4 − size) << 2
constexpr std::uint8_t kCommandUploadNoSize = 0x42;
constexpr std::uint8_t kCommandAbort = 0x80;

// Client command specifiers (requests) and server command specifiers (responses).
constexpr std::uint8_t kCcsDownloadSegment = 0, kCcsDownloadInitiate = 1, kCcsUploadInitiate = 2,
                       kCcsUploadSegment = 3, kCsAbort = 4, kCcsBlockUpload = 5,
                       kCcsBlockDownload = 6;
constexpr std::uint8_t kScsUploadSegment = 0, kScsDownloadSegment = 1, kScsUploadInitiate = 2,
                       kScsDownloadInitiate = 3, kScsBlockDownload = 5, kScsBlockUpload = 6;

constexpr DecodeError kSegmented{ErrorKind::kUnsupported,
                                 "segmented SDO transfer is not supported (expedited only)"};
constexpr DecodeError kBlock{ErrorKind::kUnsupported,
                             "block SDO transfer is not supported (expedited only)"};
constexpr DecodeError kUnknownSpecifier{ErrorKind::kBadCommand, "unknown SDO command specifier"};

// The 8-byte frame [command, index lo, index hi, subindex, 4 data bytes].
Frame sdoFrame(std::uint32_t id, std::uint8_t command, std::uint16_t index, std::uint8_t subindex) {
  Frame frame;
  frame.id = id;
  frame.dlc = kSdoLength;
  frame.data[0] = command;
  writeLittleEndian(frame.data, 1, 2, index);
  frame.data[3] = subindex;
  return frame;
}

// The expedited data size from a command with the size bit set: 4 − n, n in bits 3..2.
constexpr std::uint8_t expeditedSize(std::uint8_t command) {
  return static_cast<std::uint8_t>(4 - ((command >> 2) & 0x03));
}

constexpr std::uint8_t sizeBits(std::uint8_t size) {
  return static_cast<std::uint8_t>((4 - size) << 2);
}

}  // namespace

std::int32_t signExtend(std::uint32_t value, std::uint8_t size) {
  if (size < 1 || size > 3) return static_cast<std::int32_t>(value);
  const unsigned bits = 8u * size;
  const std::uint32_t mask = (1u << bits) - 1u;
  const std::uint32_t sign = 1u << (bits - 1u);
  const std::uint32_t low = value & mask;
  return static_cast<std::int32_t>((low ^ sign) - sign);
}

std::int32_t SdoResponse::signedValue() const { return signExtend(value, size); }

SdoRequest sdoDownload(std::uint8_t node, const SdoWrite& write) {
  SdoRequest request;
  request.kind = SdoRequestKind::kDownload;
  request.node = node;
  request.index = write.index;
  request.subindex = write.subindex;
  request.size = write.size;
  request.value = write.value;
  return request;
}

SdoRequest sdoUpload(std::uint8_t node, std::uint16_t index, std::uint8_t subindex) {
  SdoRequest request;
  request.kind = SdoRequestKind::kUpload;
  request.node = node;
  request.index = index;
  request.subindex = subindex;
  return request;
}

SdoRequest sdoAbortRequest(std::uint8_t node, std::uint16_t index, std::uint8_t subindex,
                           std::uint32_t abort_code) {
  SdoRequest request;
  request.kind = SdoRequestKind::kAbort;
  request.node = node;
  request.index = index;
  request.subindex = subindex;
  request.abort_code = abort_code;
  return request;
}

SdoResponse sdoDownloadAck(std::uint8_t node, std::uint16_t index, std::uint8_t subindex) {
  SdoResponse response;
  response.kind = SdoResponseKind::kDownloadAck;
  response.node = node;
  response.index = index;
  response.subindex = subindex;
  return response;
}

SdoResponse sdoUploadData(std::uint8_t node, std::uint16_t index, std::uint8_t subindex,
                          std::uint8_t size, std::uint32_t value) {
  SdoResponse response;
  response.kind = SdoResponseKind::kUploadData;
  response.node = node;
  response.index = index;
  response.subindex = subindex;
  response.size = size;
  response.value = value;
  return response;
}

SdoResponse sdoAbortResponse(std::uint8_t node, std::uint16_t index, std::uint8_t subindex,
                             std::uint32_t abort_code) {
  SdoResponse response;
  response.kind = SdoResponseKind::kAbort;
  response.node = node;
  response.index = index;
  response.subindex = subindex;
  response.abort_code = abort_code;
  return response;
}

Result<Frame> encodeSdoRequest(const SdoRequest& request) {
  if (!isValidNodeId(request.node)) {
    return DecodeError{ErrorKind::kInvalidArgument, "SDO node id must be 1..127"};
  }
  const std::uint32_t id = cobId(Function::kSdoRequest, request.node);
  switch (request.kind) {
    case SdoRequestKind::kDownload: {
      if (request.size < 1 || request.size > 4) {
        return DecodeError{
            ErrorKind::kInvalidArgument,
            "expedited SDO download carries 1..4 bytes (segmented is not supported)"};
      }
      if (!request.size_indicated && request.size != 4) {
        return DecodeError{ErrorKind::kInvalidArgument,
                           "an SDO download without size indication sends 4 bytes"};
      }
      const std::uint8_t command = request.size_indicated
                                       ? (kCommandDownloadExpedited | sizeBits(request.size))
                                       : kCommandDownloadNoSize;
      Frame frame = sdoFrame(id, command, request.index, request.subindex);
      writeLittleEndian(frame.data, 4, request.size, request.value);
      return frame;
    }
    case SdoRequestKind::kUpload:
      return sdoFrame(id, kCommandUpload, request.index, request.subindex);
    case SdoRequestKind::kAbort: {
      Frame frame = sdoFrame(id, kCommandAbort, request.index, request.subindex);
      writeLittleEndian(frame.data, 4, 4, request.abort_code);
      return frame;
    }
  }
  return DecodeError{ErrorKind::kInvalidArgument, "unknown SDO request kind"};
}

Result<Frame> encodeSdoResponse(const SdoResponse& response) {
  if (!isValidNodeId(response.node)) {
    return DecodeError{ErrorKind::kInvalidArgument, "SDO node id must be 1..127"};
  }
  const std::uint32_t id = cobId(Function::kSdoResponse, response.node);
  switch (response.kind) {
    case SdoResponseKind::kDownloadAck:
      return sdoFrame(id, kCommandDownloadAck, response.index, response.subindex);
    case SdoResponseKind::kUploadData: {
      if (response.size < 1 || response.size > 4) {
        return DecodeError{ErrorKind::kInvalidArgument,
                           "expedited SDO upload carries 1..4 bytes (segmented is not supported)"};
      }
      if (!response.size_indicated && response.size != 4) {
        return DecodeError{ErrorKind::kInvalidArgument,
                           "an SDO upload without size indication sends 4 bytes"};
      }
      const std::uint8_t command = response.size_indicated
                                       ? (kCommandUploadExpedited | sizeBits(response.size))
                                       : kCommandUploadNoSize;
      Frame frame = sdoFrame(id, command, response.index, response.subindex);
      writeLittleEndian(frame.data, 4, response.size, response.value);
      return frame;
    }
    case SdoResponseKind::kAbort: {
      Frame frame = sdoFrame(id, kCommandAbort, response.index, response.subindex);
      writeLittleEndian(frame.data, 4, 4, response.abort_code);
      return frame;
    }
  }
  return DecodeError{ErrorKind::kInvalidArgument, "unknown SDO response kind"};
}

Result<SdoRequest> decodeSdoRequest(const Frame& frame) {
  const Result<std::uint8_t> node = detail::checkNodeFrame(
      frame, Function::kSdoRequest, kSdoLength, "not an SDO request COB-ID (0x601..0x67F)",
      "SDO frame must have 8 data bytes");
  if (!node.ok()) return node.error();

  SdoRequest request;
  request.node = *node;
  request.index = static_cast<std::uint16_t>(readLittleEndian(frame.data, 1, 2));
  request.subindex = frame.data[3];
  const std::uint8_t command = frame.data[0];
  switch (specifier(command)) {
    case kCcsDownloadInitiate:
      if ((command & kExpeditedBit) == 0) return kSegmented;
      request.kind = SdoRequestKind::kDownload;
      request.size_indicated = (command & kSizeIndicatedBit) != 0;
      request.size = request.size_indicated ? expeditedSize(command) : 4;
      request.value = readLittleEndian(frame.data, 4, request.size);
      return request;
    case kCcsUploadInitiate:
      request.kind = SdoRequestKind::kUpload;
      return request;
    case kCsAbort:
      request.kind = SdoRequestKind::kAbort;
      request.abort_code = readLittleEndian(frame.data, 4, 4);
      return request;
    case kCcsDownloadSegment:
    case kCcsUploadSegment:
      return kSegmented;
    case kCcsBlockUpload:
    case kCcsBlockDownload:
      return kBlock;
    default:
      return kUnknownSpecifier;
  }
}

Result<SdoResponse> decodeSdoResponse(const Frame& frame) {
  const Result<std::uint8_t> node = detail::checkNodeFrame(
      frame, Function::kSdoResponse, kSdoLength, "not an SDO response COB-ID (0x581..0x5FF)",
      "SDO frame must have 8 data bytes");
  if (!node.ok()) return node.error();

  SdoResponse response;
  response.node = *node;
  response.index = static_cast<std::uint16_t>(readLittleEndian(frame.data, 1, 2));
  response.subindex = frame.data[3];
  const std::uint8_t command = frame.data[0];
  switch (specifier(command)) {
    case kScsDownloadInitiate:
      response.kind = SdoResponseKind::kDownloadAck;
      return response;
    case kScsUploadInitiate:
      if ((command & kExpeditedBit) == 0) return kSegmented;
      response.kind = SdoResponseKind::kUploadData;
      response.size_indicated = (command & kSizeIndicatedBit) != 0;
      response.size = response.size_indicated ? expeditedSize(command) : 4;
      response.value = readLittleEndian(frame.data, 4, response.size);
      return response;
    case kCsAbort:
      response.kind = SdoResponseKind::kAbort;
      response.abort_code = readLittleEndian(frame.data, 4, 4);
      return response;
    case kScsUploadSegment:
    case kScsDownloadSegment:
      return kSegmented;
    case kScsBlockDownload:
    case kScsBlockUpload:
      return kBlock;
    default:
      return kUnknownSpecifier;
  }
}

Result<SdoResponse> decodeSdoResponse(const Frame& frame, const SdoRequest& request) {
  Result<SdoResponse> decoded = decodeSdoResponse(frame);
  if (!decoded.ok()) return decoded;
  const SdoResponse& response = *decoded;

  // A response must come from the addressed server and fit the kind of request.
  if (request.kind == SdoRequestKind::kAbort) {
    return DecodeError{ErrorKind::kMismatch, "an SDO abort sent by the client expects no response"};
  }
  if (response.node != request.node) {
    return DecodeError{ErrorKind::kMismatch, "SDO response comes from another node"};
  }
  if (request.kind == SdoRequestKind::kDownload && response.kind == SdoResponseKind::kUploadData) {
    return DecodeError{ErrorKind::kMismatch, "SDO upload data received in answer to a download"};
  }
  if (request.kind == SdoRequestKind::kUpload && response.kind == SdoResponseKind::kDownloadAck) {
    return DecodeError{ErrorKind::kMismatch,
                       "SDO download acknowledgement received in answer to an upload"};
  }

  // The multiplexer (index, subindex) is echoed by every expedited response, aborts included.
  if (response.index != request.index) {
    return DecodeError{ErrorKind::kMismatch, "SDO response is for another object index"};
  }
  if (response.subindex != request.subindex) {
    return DecodeError{ErrorKind::kMismatch, "SDO response is for another subindex"};
  }
  return decoded;
}

bool readBackMatches(const SdoWrite& written, const SdoResponse& read) {
  if (read.kind != SdoResponseKind::kUploadData) return false;
  if (read.index != written.index || read.subindex != written.subindex) return false;
  if (written.size < 1 || written.size > 4) return false;
  if (read.size_indicated && read.size != written.size) return false;
  const std::uint32_t mask = written.size == 4 ? 0xFFFFFFFFu : ((1u << (8u * written.size)) - 1u);
  return (read.value & mask) == (written.value & mask);
}

}  // namespace cdhm::can
