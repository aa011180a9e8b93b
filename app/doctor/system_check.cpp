#include "app/doctor/system_check.h"

#include <sys/mman.h>
#include <sys/resource.h>
#include <sys/socket.h>
#include <unistd.h>

#include <QCanBus>
#include <QDir>
#include <QFile>
#include <QProcess>
#include <QRegularExpression>
#include <algorithm>
#include <cstdio>
#include <optional>
#include <string>
#include <thread>

#include "core/can/interface_spec.h"
#include "core/hw/realtime.h"
#include "core/io/arm_file.h"
#include "core/io/json_reader.h"

namespace cdhm::doctor {
namespace {

std::string firstLine(const QString& path) {
  QFile f(path);
  if (!f.open(QIODevice::ReadOnly | QIODevice::Text)) return {};
  return QString::fromUtf8(f.readLine()).trimmed().toStdString();
}

// Real-time priority, probed on a thread of its own (this one keeps its scheduling), and locked
// memory, probed and released.
void checkRealtime(Findings& out, bool needed) {
  std::string why;
  bool allowed = false;
  std::thread probe([&] { allowed = hw::setRealtimePriority(hw::kControlThreadPriority, &why); });
  probe.join();
  rlimit rt{};
  getrlimit(RLIMIT_RTPRIO, &rt);
  const std::string limit = rt.rlim_cur == RLIM_INFINITY ? "unlimited" : std::to_string(rt.rlim_cur);
  if (allowed)
    out.ok("real-time", "SCHED_FIFO allowed (priority " + std::to_string(hw::kControlThreadPriority) + "; RLIMIT_RTPRIO " + limit +
                            (geteuid() == 0 ? ", root" : "") + ")");
  else
    out.missing("real-time",
                "SCHED_FIFO not allowed: " + why + ". Fix: put the operator in a group with `@GROUP - rtprio 50` in "
                "/etc/security/limits.d/ (log in again), or `sudo setcap cap_sys_nice+ep` on the binaries",
                needed);
  std::string lock_why;
  if (hw::lockMemory(&lock_why)) {
    munlockall();
    out.ok("memory lock", "mlockall allowed");
  } else {
    out.missing("memory lock",
                "not allowed: " + lock_why + ". Fix: `@GROUP - memlock unlimited` in /etc/security/limits.d/, or run with CAP_IPC_LOCK",
                needed);
  }
}

bool kernelHasSocketCan() {
  const int s = ::socket(29 /* PF_CAN */, SOCK_RAW, 1 /* CAN_RAW */);
  if (s < 0) return false;
  ::close(s);
  return true;
}

// A SocketCAN interface: present, up, at `bitrate` (from `ip -details link show`).
void checkSocketCanInterface(Findings& out, const std::string& name, int bitrate) {
  const QString sys = "/sys/class/net/" + QString::fromStdString(name);
  const std::string what = "interface " + name;
  if (!QDir(sys).exists()) {
    out.missing(what, "not present. Fix: connect the adapter (or `sudo modprobe vcan && sudo ip link add " + name +
                          " type vcan` for a test)", true);
    return;
  }
  const std::string state = firstLine(sys + "/operstate");
  const bool flags_up = (QString::fromStdString(firstLine(sys + "/flags")).toUInt(nullptr, 16) & 0x1) != 0;
  if (!flags_up) {
    out.missing(what, "present but down (operstate " + state + "). Fix: `sudo ip link set " + name + " up type can bitrate " +
                          std::to_string(bitrate) + "` and `txqueuelen 1000`", true);
    return;
  }
  QProcess ip;
  ip.start("ip", {"-details", "link", "show", QString::fromStdString(name)});
  if (!ip.waitForFinished(5000) || ip.exitCode() != 0) {
    out.missing(what, "up; its bitrate not read (`ip` from iproute2 did not answer)", false);
    return;
  }
  const QRegularExpressionMatch m = QRegularExpression(R"(bitrate (\d+))").match(QString::fromUtf8(ip.readAllStandardOutput()));
  if (!m.hasMatch()) {
    out.ok(what, "up (a virtual interface: no bitrate)");
  } else if (m.captured(1).toInt() != bitrate) {
    out.missing(what, "up at " + m.captured(1).toStdString() + " bit/s, the arm file says " + std::to_string(bitrate) +
                          ". Fix: `sudo ip link set " + name + " down && sudo ip link set " + name + " up type can bitrate " +
                          std::to_string(bitrate) + "`", true);
  } else {
    out.ok(what, "up at " + std::to_string(bitrate) + " bit/s");
  }
}

void checkCan(Findings& out, const io::ArmFile* arm, const QString& spec) {
  if (!arm) {
    out.missing("CAN", "not checked: the arm file did not load", true);
    return;
  }
  if (!arm->bus_map) {
    out.missing("CAN", arm->model.source + " has no can section (the bus map): this arm runs simulated only", true);
    return;
  }
  can::BusLayout layout;
  std::string error;
  if (!can::parseBusLayout(spec.toStdString(), *arm->bus_map, layout, error)) {
    out.missing("CAN", "--can " + spec.toStdString() + ": " + error, true);
    return;
  }
  const QStringList plugins = QCanBus::instance()->plugins();
  if (!plugins.contains(QString::fromStdString(layout.plugin))) {
    out.missing("CAN", "no Qt CAN plugin \"" + layout.plugin + "\" (here: " + plugins.join(", ").toStdString() + ")", true);
    return;
  }
  out.ok("CAN", "plugin " + layout.plugin + ", " + std::to_string(layout.interfaces.size()) + " interface(s) for " +
                    std::to_string(arm->bus_map->buses.size()) + " bus(es)");
  // Feasible: the worst-case load of every interface at the arm file's rate within the console's 70 %.
  const double rate = arm->model.controller.rate_hz;
  const std::vector<can::InterfaceLoad> loads = can::interfaceLoads(*arm->bus_map, layout, rate, 0.7);
  double worst = 0, max_rate = 1e9;
  for (const can::InterfaceLoad& l : loads) {
    worst = std::max(worst, l.load_fraction);
    max_rate = std::min(max_rate, l.max_rate_hz);
  }
  char load[160];
  std::snprintf(load, sizeof load, "worst-case %.1f %% at %.0f Hz (up to %.0f Hz within 70 %%)", 100 * worst, rate, max_rate);
  if (worst > 0.7) out.missing("bus load", std::string(load) + ". Fix: lower controller.rate_hz or spread the buses over more interfaces", true);
  else out.ok("bus load", load);
  if (layout.plugin != "socketcan") return;
  if (!kernelHasSocketCan()) {
    out.missing("SocketCAN", "this kernel has no SocketCAN (AF_CAN). Fix: `sudo modprobe can && sudo modprobe can_raw`", true);
    return;
  }
  out.ok("SocketCAN", "in the kernel");
  for (const can::InterfaceSpec& i : layout.interfaces) checkSocketCanInterface(out, i.name, static_cast<int>(i.bitrate_bit_s));
  if (!arm->model.motors.has_current)
    out.missing("tension", arm->model.source + " has no motors.current: the drives' currents say nothing of the cables, "
                           "so Pretension is refused on this arm (docs/tension-from-current.md)", false);
}

void checkDisplay(Findings& out) {
  const QByteArray x = qgetenv("DISPLAY"), wayland = qgetenv("WAYLAND_DISPLAY");
  if (!wayland.isEmpty()) {
    out.ok("display", "Wayland " + wayland.toStdString());
    return;
  }
  const QRegularExpressionMatch m = QRegularExpression(R"(^[^:]*:(\d+))").match(QString::fromUtf8(x));
  if (x.isEmpty() || !m.hasMatch()) {
    out.missing("display", "none (DISPLAY unset): cdhm-console needs one; `--screenshot` runs under `xvfb-run`", false);
  } else if (x.startsWith(':') && !QFile::exists("/tmp/.X11-unix/X" + m.captured(1))) {
    out.missing("display", "DISPLAY=" + x.toStdString() + " but no X server listens there", false);
  } else {
    out.ok("display", "DISPLAY=" + x.toStdString() + " (cdhm-console needs OpenGL 3.3 core there: its Help → System check tries it)");
  }
}

void checkGovernor(Findings& out) {
  const QStringList cpus = QDir("/sys/devices/system/cpu").entryList({"cpu[0-9]*"}, QDir::Dirs);
  QStringList other;
  int found = 0;
  for (const QString& c : cpus) {
    const std::string g = firstLine("/sys/devices/system/cpu/" + c + "/cpufreq/scaling_governor");
    if (g.empty()) continue;
    ++found;
    if (g != "performance") other << c + " " + QString::fromStdString(g);
  }
  if (found == 0)
    out.ok("CPU governor", "no cpufreq here (a virtual machine: the host sets the frequency)");
  else if (other.isEmpty())
    out.ok("CPU governor", "performance on every CPU");
  else
    out.missing("CPU governor", other.join(", ").toStdString() + ": a slow clock stretches a cycle. Fix: `sudo cpupower frequency-set -g performance`",
                false);
}

}  // namespace

Findings checkSystem(const Request& request) {
  const QString spec = QString::fromStdString(request.can_spec);
  const bool on_can = !spec.isEmpty();
  Findings findings;
  const std::string path = request.arm_file.empty() ? io::defaultArmFilePath() : request.arm_file;
  std::optional<io::ArmFile> arm;
  try {
    arm = io::loadArmFileWithBusMap(path);
    findings.ok("arm file", path + ": " + arm->model.name + ", " + std::to_string(arm->model.joints()) + " joints, " +
                                std::to_string(arm->model.cables()) + " cables" +
                                (arm->bus_map ? ", " + std::to_string(arm->bus_map->buses.size()) + " CAN buses" : ", no can section"));
  } catch (const io::InputError& e) {
    findings.missing("arm file", e.what(), true);
  }
  if (on_can) checkCan(findings, arm ? &*arm : nullptr, spec);
  checkRealtime(findings, on_can && spec.startsWith("socketcan"));
  checkDisplay(findings);
  checkGovernor(findings);
  return findings;
}

std::string findingsText(const Request& request, const Findings& findings) {
  std::string out = "cdhm doctor: " + (request.can_spec.empty() ? std::string("the simulated arm (give --can for a CAN arm)")
                                                                 : "a CAN arm on " + request.can_spec) + "\n";
  char line[1024];
  for (const Finding& f : findings.list()) {
    const char* tag = f.level == Finding::Level::kOk ? "ok    " : f.level == Finding::Level::kAdvice ? "advice" : "MISSING";
    std::snprintf(line, sizeof line, "  %-7s %-13s ", tag, f.what.c_str());
    out += line + f.text + "\n";
  }
  out += std::string("cdhm doctor: ") +
         (findings.allNeededThere() ? "everything this mode needs is there" : "something this mode needs is missing (MISSING above)") + "\n";
  return out;
}

}  // namespace cdhm::doctor
