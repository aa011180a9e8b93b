#pragma once
// Expedited SDO (CiA 301), both sides: the console is the client (requests on 0x600+n, responses
// on 0x580+n), the simulated drive the server. Every SDO frame has 8 bytes:
//   [command] [index lo] [index hi] [subindex] [data / abort code, 4 bytes little-endian].
// Segmented and block transfers are not implemented: every object this console touches fits in
// 4 bytes. Their command specifiers are recognised and refused with ErrorKind::kUnsupported.

#include <cstdint>

#include "core/can/frame.h"
#include "core/can/result.h"

namespace cdhm::can {

/// One object-dictionary write: `size` (1..4) bytes of `value` (little-endian, low bytes first)
/// to index:subindex. Negative values are stored in two's complement, truncated to `size` bytes.
struct SdoWrite {
  std::uint16_t index = 0;
  std::uint8_t subindex = 0;
  std::uint8_t size = 0;    ///< data bytes, 1..4
  std::uint32_t value = 0;  ///< only the low `size` bytes are sent

  bool operator==(const SdoWrite&) const = default;
};

/// What a client asks of a server.
enum class SdoRequestKind : std::uint8_t {
  kDownload,  ///< write (initiate download, expedited): 0x2F / 0x2B / 0x27 / 0x23, or 0x22
  kUpload,    ///< read (initiate upload): 0x40
  kAbort,     ///< the client abandons a transfer: 0x80 + abort code
};

/// An SDO request (client → server, COB-ID 0x600 + node).
struct SdoRequest {
  SdoRequestKind kind = SdoRequestKind::kUpload;
  std::uint8_t node = 0;  ///< server node id, 1..127
  std::uint16_t index = 0;
  std::uint8_t subindex = 0;
  std::uint8_t size = 0;         ///< download: data bytes 1..4; 0 otherwise
  bool size_indicated = true;    ///< download: false for command 0x22 (size left to the server)
  std::uint32_t value = 0;       ///< download: the data (low `size` bytes); 0 otherwise
  std::uint32_t abort_code = 0;  ///< abort: the reason (see sdo_abort.h); 0 otherwise

  bool operator==(const SdoRequest&) const = default;
};

/// What a server answers.
enum class SdoResponseKind : std::uint8_t {
  kDownloadAck,  ///< the write was done: 0x60
  kUploadData,   ///< the read value: 0x4F / 0x4B / 0x47 / 0x43 with size, 0x42 without
  kAbort,        ///< the server refused: 0x80 + abort code
};

/// An SDO response (server → client, COB-ID 0x580 + node).
struct SdoResponse {
  SdoResponseKind kind = SdoResponseKind::kDownloadAck;
  std::uint8_t node = 0;  ///< server node id, 1..127
  std::uint16_t index = 0;
  std::uint8_t subindex = 0;
  std::uint8_t size = 0;         ///< upload: data bytes 1..4 (4 when not indicated); 0 otherwise
  bool size_indicated = true;    ///< upload: false for command 0x42
  std::uint32_t value = 0;       ///< upload: the data, bytes past `size` zeroed; 0 otherwise
  std::uint32_t abort_code = 0;  ///< abort: the reason (see sdo_abort.h); 0 otherwise

  /// The uploaded value sign-extended from `size` bytes (for I8 / I16 / I32 objects).
  std::int32_t signedValue() const;

  bool operator==(const SdoResponse&) const = default;
};

/// A download (write) request of `write` to `node`.
SdoRequest sdoDownload(std::uint8_t node, const SdoWrite& write);
/// An upload (read) request of index:subindex from `node`.
SdoRequest sdoUpload(std::uint8_t node, std::uint16_t index, std::uint8_t subindex);
/// A client abort of the transfer of index:subindex on `node` with `abort_code`.
SdoRequest sdoAbortRequest(std::uint8_t node, std::uint16_t index, std::uint8_t subindex,
                           std::uint32_t abort_code);

/// The server's acknowledgement of a download.
SdoResponse sdoDownloadAck(std::uint8_t node, std::uint16_t index, std::uint8_t subindex);
/// The server's expedited upload answer with `size` (1..4) bytes of `value`, size indicated.
SdoResponse sdoUploadData(std::uint8_t node, std::uint16_t index, std::uint8_t subindex,
                          std::uint8_t size, std::uint32_t value);
/// The server's abort of index:subindex with `abort_code`.
SdoResponse sdoAbortResponse(std::uint8_t node, std::uint16_t index, std::uint8_t subindex,
                             std::uint32_t abort_code);

/// Encodes a request; fails (kInvalidArgument) for a node outside 1..127 or a download size
/// outside 1..4. Bytes past the data are zero. No allocation.
Result<Frame> encodeSdoRequest(const SdoRequest& request);

/// Encodes a response; fails (kInvalidArgument) for a node outside 1..127 or an upload size
/// outside 1..4. No allocation.
Result<Frame> encodeSdoResponse(const SdoResponse& response);

/// Server side: decodes a request frame (0x600 + n, 8 bytes). Segmented and block requests are
/// refused with kUnsupported; unknown command specifiers with kBadCommand.
Result<SdoRequest> decodeSdoRequest(const Frame& frame);

/// Client side: decodes a response frame (0x580 + n, 8 bytes) without knowing the request.
/// An abort is a successful decode (kind kAbort). Segmented / block responses: kUnsupported.
Result<SdoResponse> decodeSdoResponse(const Frame& frame);

/// Client side: decodes a response and checks that it answers `request`: same node, index and
/// subindex, and the matching kind (a download gets 0x60, an upload gets data; either may get an
/// abort). A mismatch is a kMismatch error that names the differing field. A client abort expects
/// no response, so `request.kind == kAbort` always fails.
Result<SdoResponse> decodeSdoResponse(const Frame& frame, const SdoRequest& request);

/// True when an upload `read` of the object shows the value that `written` put there: same
/// index:subindex, the size equal to written.size when the server indicated one, and the low
/// written.size bytes of the value equal.
bool readBackMatches(const SdoWrite& written, const SdoResponse& read);

/// `value` sign-extended from its low `size` bytes (1..4; other sizes return value unchanged).
std::int32_t signExtend(std::uint32_t value, std::uint8_t size);

}  // namespace cdhm::can
