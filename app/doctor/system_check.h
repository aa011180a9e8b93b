#pragma once
// What running the console or cdhm needs on this machine, checked, each finding with what to do
// (issue 33): `cdhm doctor` prints them, the console's Help → System check shows them.
//   the simulated arm (no CAN spec): the arm file; real-time, memory locking, display, CPU
//   governor advised.
//   a CAN spec socketcan…: also SocketCAN in the kernel, each interface present, up and at the arm
//   file's bitrate (`ip -details link show`), and real-time priority and locked memory needed.
//   virtualcan…: the plugin and the layout; real time advised.
// A bad arm file or CAN spec is a finding. QtCore and QtSerialBus (the CAN plugins) only.

#include <string>
#include <vector>

namespace cdhm::doctor {

struct Finding {
  enum class Level { kOk, kAdvice, kMissing };
  std::string what;
  Level level = Level::kOk;
  std::string text;  ///< what was found and, where it is not ok, what to do
};

class Findings {
 public:
  void ok(const std::string& what, const std::string& text) { m_list.push_back({what, Finding::Level::kOk, text}); }
  /// Not there: a failure of the mode when `needed`, else advice.
  void missing(const std::string& what, const std::string& text, bool needed) {
    m_list.push_back({what, needed ? Finding::Level::kMissing : Finding::Level::kAdvice, text});
  }
  const std::vector<Finding>& list() const { return m_list; }
  bool allNeededThere() const {
    for (const Finding& f : m_list)
      if (f.level == Finding::Level::kMissing) return false;
    return true;
  }

 private:
  std::vector<Finding> m_list;
};

/// What to check for: the arm file (empty: the shipped one) and, for a CAN arm, its spec
/// (PLUGIN[:IFACES], as the console's --can takes it; empty: the simulated arm).
struct Request {
  std::string arm_file;
  std::string can_spec;
};

/// Every finding for `request`, in order (arm file, CAN, real time, display, CPU governor).
Findings checkSystem(const Request& request);

/// The findings as lines: "  ok      what          text", then whether the mode has all it needs.
std::string findingsText(const Request& request, const Findings& findings);

}  // namespace cdhm::doctor
