#pragma once
// The outcome of decoding untrusted bytes (or encoding unchecked arguments): a value or a reason.
// Reasons are static strings, so neither success nor failure allocates.

#include <cstdint>
#include <string_view>
#include <utility>
#include <variant>

namespace cdhm::can {

/// What class of problem a DecodeError reports; `reason` says it in words.
enum class ErrorKind : std::uint8_t {
  kInvalidFrame,     ///< id above 0x7FF or DLC above 8
  kWrongCobId,       ///< the COB-ID is unknown or belongs to another function or node
  kWrongLength,      ///< the DLC does not match the message's layout
  kBadCommand,       ///< an unknown command, command specifier or state byte
  kUnsupported,      ///< valid CANopen that this codec does not implement (segmented SDO, ...)
  kMismatch,         ///< an SDO response that does not answer the request
  kOutOfRange,       ///< a field outside its valid range
  kMalformed,        ///< text (a candump line) not in the expected syntax
  kInvalidArgument,  ///< an encoder was given arguments it cannot encode
};

/// Why bytes could not be decoded, or why arguments could not be encoded.
struct DecodeError {
  ErrorKind kind = ErrorKind::kMalformed;
  /// In words, e.g. "SDO frame must have 8 data bytes"; static storage, so copying never allocates.
  std::string_view reason;
};

/// Either a decoded value or a DecodeError; a C++20 stand-in for std::expected<T, DecodeError>.
template <typename T>
class Result {
 public:
  /// A success holding `value`.
  Result(T value) : m_state(std::move(value)) {}  // NOLINT(google-explicit-constructor)
  /// A failure holding `error`.
  Result(DecodeError error) : m_state(error) {}  // NOLINT(google-explicit-constructor)

  /// True when a value is held.
  bool ok() const { return std::holds_alternative<T>(m_state); }
  /// Same as ok().
  explicit operator bool() const { return ok(); }

  /// The value. Precondition: ok() (otherwise throws std::bad_variant_access).
  const T& value() const& { return std::get<T>(m_state); }
  /// The value. Precondition: ok() (otherwise throws std::bad_variant_access).
  T& value() & { return std::get<T>(m_state); }
  /// The value, moved out. Precondition: ok() (otherwise throws std::bad_variant_access).
  T&& value() && { return std::get<T>(std::move(m_state)); }
  /// The value. Precondition: ok().
  const T& operator*() const& { return value(); }
  /// Member access to the value. Precondition: ok().
  const T* operator->() const { return &value(); }

  /// The error. Precondition: !ok() (otherwise throws std::bad_variant_access).
  const DecodeError& error() const { return std::get<DecodeError>(m_state); }
  /// The reason of the error, or an empty view on success (handy in test messages).
  std::string_view reason() const {
    return ok() ? std::string_view{} : std::get<DecodeError>(m_state).reason;
  }

 private:
  std::variant<T, DecodeError> m_state;
};

}  // namespace cdhm::can
