#pragma once
// The JSON schemas of the MCAP recording's topics (mcap_recording.h), and a small JSON writer for
// its messages: numbers as the shortest decimals that read back as the same doubles, or quantities
// to 1e-10 (std::to_chars); non-finite numbers as null. Hand-built rather than through
// QJsonDocument because it runs for every control cycle on the recorder's thread (at 1 kHz) and
// QJsonValue rounds to 17 digits. The foxglove.* schemas are written here from Foxglove's published
// message definitions (docs.foxglove.dev, "Schemas"); only the fields we fill are listed.

#include <charconv>
#include <cmath>
#include <cstdint>
#include <string>
#include <string_view>

namespace cdhm::record::mcap_json {

class Out {
 public:
  explicit Out(std::string& s) : m_s(s) {}
  Out& raw(std::string_view v) {
    m_s += v;
    return *this;
  }
  /// `"name":` (with the comma before it unless first after `{`).
  Out& key(std::string_view name) {
    sep();
    m_s += '"';
    m_s += name;
    m_s += "\":";
    m_first = false;
    return *this;
  }
  Out& num(double v) {
    if (!std::isfinite(v)) {
      m_s += "null";
      return *this;
    }
    char buf[32];
    const auto r = std::to_chars(buf, buf + sizeof buf, v);
    m_s.append(buf, r.ptr);
    return *this;
  }
  /// A number rounded to `decimals` (the scene's coordinates: what a viewer draws).
  Out& fixed(double v, int decimals) {
    if (!std::isfinite(v)) return num(v);
    char buf[40];
    const auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed, decimals);
    m_s.append(buf, r.ptr);
    return *this;
  }
  /// A measured or computed quantity in SI units, to kQuantum (1e-10: 0.1 nm, 0.1 nrad, far
  /// below any sensor's resolution), trailing zeros dropped: what keeps the file small, since the
  /// shortest exact decimal of a noisy double is 17 digits of noise (docs/mcap.md).
  Out& q(double v) {
    if (!std::isfinite(v)) return num(v);
    char buf[48];
    auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed, 10);
    char* end = r.ptr;
    while (end > buf && end[-1] == '0') --end;
    if (end > buf && end[-1] == '.') --end;
    if ((end - buf == 2 && buf[0] == '-' && buf[1] == '0')) {  // "-0.0000000000": a tiny negative
      m_s += '0';
      return *this;
    }
    m_s.append(buf, end);
    return *this;
  }
  Out& integer(std::uint64_t v) {
    m_s += std::to_string(v);
    return *this;
  }
  Out& str(std::string_view v) {
    m_s += '"';
    for (char c : v) {
      const auto u = static_cast<unsigned char>(c);
      if (c == '"' || c == '\\') {
        m_s += '\\';
        m_s += c;
      } else if (u < 0x20) {
        char esc[8];
        std::snprintf(esc, sizeof esc, "\\u%04x", u);
        m_s += esc;
      } else {
        m_s += c;
      }
    }
    m_s += '"';
    return *this;
  }
  Out& open(char c) {
    m_s += c;
    m_first = true;
    return *this;
  }
  Out& close(char c) {
    m_s += c;
    m_first = false;
    return *this;
  }
  /// An element of an array (the comma before it unless first).
  Out& item() {
    sep();
    m_first = false;
    return *this;
  }
  /// {"sec":…,"nsec":…} of `ns`.
  Out& time(std::uint64_t ns) {
    open('{').key("sec").integer(ns / 1000000000u).key("nsec").integer(ns % 1000000000u);
    return close('}');
  }
  template <typename Array>
  Out& numbers(const Array& a, int n) {
    open('[');
    for (int k = 0; k < n; ++k) item().num(a[k]);
    return close(']');
  }
  /// An array of quantities (q).
  template <typename Array>
  Out& quantities(const Array& a, int n) {
    open('[');
    for (int k = 0; k < n; ++k) item().q(a[k]);
    return close(']');
  }

 private:
  void sep() {
    if (!m_first) m_s += ',';
  }
  std::string& m_s;
  bool m_first = true;
};

inline constexpr std::string_view kTime =
    R"({"type":"object","properties":{"sec":{"type":"integer","minimum":0},"nsec":{"type":"integer","minimum":0}}})";

inline std::string numberArray(std::string_view what) {
  return std::string(R"({"type":"array","items":{"type":["number","null"]},"description":")") +
         std::string(what) + "\"}";
}

inline std::string objectSchema(std::string_view title, std::string_view description,
                                const std::string& properties) {
  return std::string(R"({"$schema":"https://json-schema.org/draft/2020-12/schema","title":")") +
         std::string(title) + R"(","description":")" + std::string(description) +
         R"(","type":"object","properties":{)" + properties + "}}";
}

inline std::string common() {
  return std::string(R"("timestamp":)") + std::string(kTime) +
         R"(,"t_s":{"type":"number","description":"control time, s"},"cycle":{"type":"integer","description":"the control loop's cycle"},)";
}

inline std::string jointSchema() {
  return objectSchema(
      "cdhm.JointState", "The joints of one control cycle, [alpha_1, beta_1, ...]",
      common() + R"("desired_rad":)" + numberArray("desired angles shown, rad") +
          R"(,"measured_rad":)" + numberArray("measured (calibrated sensor) angles, rad") +
          R"(,"controller_desired_rad":)" +
          numberArray("the desired angles the controller was given, rad") +
          R"(,"sensor_counts":{"type":"array","items":{"type":"integer"},"description":"raw ADC counts"})");
}

inline std::string cableSchema() {
  return objectSchema(
      "cdhm.CableState", "The cables of one control cycle, cable 1 first",
      common() + R"("motor_m":)" + numberArray("l_jm since the initial status, m") +
          R"(,"eps_m":)" + numberArray("elongation, m") +
          R"(,"role":{"type":"string","description":"P (puller) or F (follower) per cable"},"tension_N":)" +
          numberArray("tension where measured (null: not measured), N") +
          R"(,"pretension":{"type":"boolean"},"setpoint_m":)" + numberArray("setpoints sent, m") +
          R"(,"motor_origin_m":)" +
          numberArray("where it moved (first message, latch): absolute motor positions are motor_m "
                      "plus this, m") +
          R"(,"setpoint_zero_m":)" +
          numberArray("where it moved: the commands are setpoint_m minus this, m"));
}

inline std::string vector3() {
  return R"({"type":"object","properties":{"x":{"type":"number"},"y":{"type":"number"},"z":{"type":"number"}}})";
}
inline std::string pose() {
  return R"({"type":"object","properties":{"position":)" + vector3() +
         R"(,"orientation":{"type":"object","properties":{"x":{"type":"number"},"y":{"type":"number"},"z":{"type":"number"},"w":{"type":"number"}}}}})";
}
inline std::string color() {
  return R"({"type":"object","properties":{"r":{"type":"number"},"g":{"type":"number"},"b":{"type":"number"},"a":{"type":"number"}}})";
}

inline std::string tipSchema() {
  return objectSchema("foxglove.PoseInFrame",
                      "The tip's pose (forward kinematics of the measured angles and feed)",
                      common() + R"("frame_id":{"type":"string"},"pose":)" + pose() +
                          R"(,"feed_m":{"type":"number","description":"feed, m"})");
}

inline std::string estimateSchema() {
  return objectSchema(
      "cdhm.Estimate", "The state observer's estimate after one control cycle (design/observer.md)",
      common() + R"("tension_est_N":)" + numberArray("each cable's estimated tension, N") +
          R"(,"tip_est_m":)" + numberArray("the tip from the fused angles, x y z, m") +
          R"(,"ext_torque_Nm":)" + numberArray("unexplained torque per axis beyond the friction bound, [alpha_1, beta_1, ...], N m") +
          R"(,"contact_link":{"type":"integer","description":"the link a contact is on now, 0: none"},)"
          R"("contact_force_N":{"type":"number"},"contact_direction":)" +
          numberArray("of the force on the link, base frame") + R"(,"contact_point_m":)" +
          numberArray("where it is taken to act, m") + R"(,"contact_expected":{"type":"boolean"})");
}

inline std::string stateSchema() {
  return objectSchema(
      "cdhm.ArmState", "The controller's state machine in one control cycle",
      common() +
          R"("state":{"type":"string"},"calls":{"type":"string","description":"controller calls of the cycle, letters of rRLTU!"},"controller":{"type":"string"},"measures_tension":{"type":"boolean"},)" +
          R"("loop":{"type":"object","description":"the control loop's timing over its recent window","properties":{"cycles":{"type":"integer"},"overruns":{"type":"integer"},"achieved_rate_hz":{"type":"number"},"jitter_p99_s":{"type":"number"},"jitter_max_s":{"type":"number"},"cycle_time_max_s":{"type":"number"}}})");
}

inline std::string paramsSchema() {
  return objectSchema("cdhm.ControllerParams",
                      "The controller's parameters from a cycle on (SI units, exact)",
                      common() + R"("params":{"type":"object"})");
}

inline std::string controllerStateSchema() {
  return objectSchema("cdhm.ControllerState",
                      "The controller's whole state after a cycle (for the exact replay)",
                      common() + R"("state":)" + numberArray("CableController::saveState"));
}

inline std::string logSchema() {
  return objectSchema(
      "foxglove.Log", "A log message",
      R"("timestamp":)" + std::string(kTime) +
          R"(,"level":{"type":"integer","description":"1 DEBUG, 2 INFO, 3 WARNING, 4 ERROR, 5 FATAL"},"message":{"type":"string"},"name":{"type":"string"},"file":{"type":"string"},"line":{"type":"integer","minimum":0})");
}

inline std::string imageSchema() {
  return objectSchema(
      "foxglove.CompressedImage", "A compressed image",
      R"("timestamp":)" + std::string(kTime) +
          R"(,"frame_id":{"type":"string"},"data":{"type":"string","contentEncoding":"base64"},"format":{"type":"string"})");
}

inline std::string robotDescriptionSchema() {
  return objectSchema("std_msgs/msg/String", "The arm as URDF", R"("data":{"type":"string"})");
}

inline std::string sceneSchema() {
  const std::string primitive_pose = R"("pose":)" + pose() + R"(,"color":)" + color();
  const std::string cylinder =
      R"({"type":"object","properties":{)" + primitive_pose + R"(,"size":)" + vector3() +
      R"(,"bottom_scale":{"type":"number"},"top_scale":{"type":"number"}}})";
  const std::string line =
      R"({"type":"object","properties":{"type":{"type":"integer","description":"0 LINE_STRIP, 1 LINE_LOOP, 2 LINE_LIST"},)" +
      primitive_pose +
      R"(,"thickness":{"type":"number"},"scale_invariant":{"type":"boolean"},"points":{"type":"array","items":)" +
      vector3() + R"(},"colors":{"type":"array","items":)" + color() +
      R"(},"indices":{"type":"array","items":{"type":"integer"}}}})";
  const std::string none = R"({"type":"array","items":{"type":"object"}})";
  const std::string entity =
      R"({"type":"object","properties":{"timestamp":)" + std::string(kTime) +
      R"(,"frame_id":{"type":"string"},"id":{"type":"string"},"lifetime":)" + std::string(kTime) +
      R"(,"frame_locked":{"type":"boolean"},"metadata":)" + none + R"(,"arrows":)" + none +
      R"(,"cubes":)" + none + R"(,"spheres":)" + none + R"(,"cylinders":{"type":"array","items":)" +
      cylinder + R"(},"lines":{"type":"array","items":)" + line + R"(},"triangles":)" + none +
      R"(,"texts":)" + none + R"(,"models":)" + none + "}}";
  return objectSchema(
      "foxglove.SceneUpdate", "The arm's links, disks and cables as primitives",
      R"("deletions":{"type":"array","items":{"type":"object"}},"entities":{"type":"array","items":)" +
          entity + "}");
}

}  // namespace cdhm::record::mcap_json
