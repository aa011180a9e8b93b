#pragma once
// What to tell the operator when an interface does not open: the plugin's words, and what to do
// about them (platform-notes: a kernel without SocketCAN, a missing interface, a queue of 10).

#include <cstdint>
#include <string>

namespace cdhm::can {

/// The message for a failure to create or connect `interface_name` of `plugin`, given what the
/// plugin said (`what`, e.g. "No such device"). Names the interface and says the command to run.
std::string explainInterfaceError(const std::string& plugin, const std::string& interface_name,
                                  const std::string& what, std::uint32_t bitrate_bit_s);

/// The message when `interface_name` did not reach the connected state within `timeout_s`.
std::string explainConnectTimeout(const std::string& plugin, const std::string& interface_name,
                                  double timeout_s);

/// The hint for a write error (a full transmit queue; the default txqueuelen of 10 overflows on a
/// burst of 37 frames).
std::string writeErrorHint(const std::string& plugin, const std::string& interface_name);

}  // namespace cdhm::can
