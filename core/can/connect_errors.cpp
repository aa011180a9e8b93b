#include "core/can/connect_errors.h"

#include <cstdio>

namespace cdhm::can {
namespace {

std::string upCommand(const std::string& iface, std::uint32_t bitrate) {
  return "sudo ip link set " + iface + " up type can bitrate " +
         std::to_string(bitrate ? bitrate : 1000000) + " && sudo ip link set " + iface +
         " txqueuelen 1000";
}

bool contains(const std::string& s, const char* what) { return s.find(what) != std::string::npos; }

}  // namespace

std::string explainInterfaceError(const std::string& plugin, const std::string& iface,
                                  const std::string& what, std::uint32_t bitrate) {
  std::string said = what;
  while (!said.empty() && (said.back() == '.' || said.back() == ' ')) said.pop_back();
  const std::string head = plugin + ":" + iface + ": " + said;
  if (plugin == "socketcan") {
    if (contains(what, "Address family not supported"))
      return head +
             ". This kernel has no SocketCAN (AF_CAN): load it with `sudo modprobe can && sudo "
             "modprobe can_raw` "
             "and the adapter's driver, then bring the interface up with `" +
             upCommand(iface, bitrate) +
             "`. Without CAN hardware, run against the simulated arm: start `cdhm-armsim --can "
             "virtualcan:can0,can1` "
             "and use `--hardware virtualcan:can0,can1`.";
    if (contains(what, "No such device"))
      return head + ". There is no interface " + iface +
             ": check that the adapter is plugged in and its driver loaded (`ip link show`), then "
             "`" +
             upCommand(iface, bitrate) + "`.";
    if (contains(what, "Network is down"))
      return head + ". The interface is down: `" + upCommand(iface, bitrate) + "`.";
    if (contains(what, "Operation not permitted") || contains(what, "Permission denied"))
      return head + ". Not allowed to open a raw CAN socket on " + iface +
             ": run as a user allowed to (CAP_NET_RAW).";
    return head + ". Check the interface with `ip -details link show " + iface +
           "`; bring it up with `" + upCommand(iface, bitrate) + "`.";
  }
  if (plugin == "virtualcan")
    return head +
           ". virtualcan in Qt 6.4 has only the channels can0 and can1 (optionally as a URL, "
           "tcp://127.0.0.1:PORT/can0): map the arm's buses onto them, e.g. --can "
           "virtualcan:can0,can1.";
  if (contains(what, "plugin"))
    return head +
           ". Known plugins on this machine are those of QCanBus::plugins() (socketcan and "
           "virtualcan here).";
  return head + ".";
}

std::string explainConnectTimeout(const std::string& plugin, const std::string& iface,
                                  double timeout_s) {
  char t[32];
  std::snprintf(t, sizeof t, "%.1f s", timeout_s);
  const std::string head = plugin + ":" + iface + ": not connected within " + t;
  if (plugin == "virtualcan")
    return head +
           ". Nothing answers at the virtual bus's TCP address (127.0.0.1:35468 unless the "
           "interface "
           "is a tcp:// URL with another port): start cdhm-armsim first, which hosts the bus.";
  return head + ". Check the interface with `ip -details link show " + iface + "`.";
}

std::string writeErrorHint(const std::string& plugin, const std::string& iface) {
  // Short: it ends up in a fault text of 120 characters.
  if (plugin == "socketcan")
    return "transmit queue full: sudo ip link set " + iface + " txqueuelen 1000";
  return "transmit queue full";
}

}  // namespace cdhm::can
