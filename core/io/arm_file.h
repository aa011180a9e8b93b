#pragma once
// The arm file (JSON): the one description of an arm that every part of the program uses.
// Format: docs/arm-file.md. Example: resources/arms/sjtu-cdhm12.json.

#include <optional>
#include <string>
#include <string_view>

#include "core/model/bus_map.h"
#include "core/model/arm_model.h"

namespace cdhm::io {

/// Loads, validates and finalizes an arm file. Throws InputError naming the file, the field and the
/// reason for anything missing, of the wrong type, out of range, inconsistent or unknown. An optional
/// `sensors.calibration_file` (relative to the arm file; not with `sensors.calibration`) names the
/// arm's calibration file (calibration_file.h), whose mappings replace the sensors'; its problems
/// are refused naming that file (docs/calibration.md).
model::ArmModel loadArmFile(const std::string& path);

/// An arm file with its CAN bus map (section `can`: buses, drives, boards; protocol.md).
struct ArmFile {
  model::ArmModel model;
  std::optional<model::BusMap> bus_map;  ///< absent when the file has no `can` section
};

/// Like loadArmFile, and also returns the bus map. The `can` section is optional (an arm file
/// without it only runs simulated); when present it is checked as strictly as the rest:
/// can.buses[i].{name, bitrate, drives[k].{cable | feed, node}, boards[k].{node, channels[4]}} and
/// can.drive.{max_following_error_m, continuous_current_mA, peak_current_mA,
/// cable_software_limits_m}. A node id used twice on a bus, a cable or the feed without a drive or
/// with two, a sensor on no channel or on two are refused with the field that says where.
ArmFile loadArmFileWithBusMap(const std::string& path);

/// Like loadArmFileWithBusMap, from the bytes of an arm file in memory (the loaders' fuzz entry).
/// `name` is the file that errors name and the one `sensors.calibration_file` is relative to (that
/// file is still read from disk). The path versions read the file and run the same loader.
ArmFile loadArmFileFromBytes(const std::string& name, std::string_view bytes);

/// The bus map of an arm file; throws InputError (field "can") when the file has no `can` section.
model::BusMap loadBusMap(const std::string& path);

/// The shipped default arm file (the paper's arm); the CLI and console fall back to it.
std::string defaultArmFilePath();

/// Controller type names as in files and on the command line: "puller-follower", "angle-only",
/// "puller-follower-ff". Returns false for an unknown name.
bool parseControllerType(const std::string& name, model::ControllerType& type);
std::string controllerTypeName(model::ControllerType type);

}  // namespace cdhm::io

namespace cdhm::io {
class JsonReader;
/// Reads controller parameters; with `all_required` false only the keys present override `params`
/// (experiment files). Keys: type, rate_hz, k_theta_per_s, k_eps_per_s, dead_zone_deg [α, β],
/// eps_desired_m, soft_limit_deg, max_speed_m_s. Does not call finish().
void readControllerParams(const JsonReader& r, model::ControllerParams& params, bool all_required);
/// Reads simulator parameters likewise: timestep_s, gravity_m_s2, seed, sensor_gain_spread,
/// sensor_offset_spread_counts.
void readSimParams(const JsonReader& r, model::SimParams& params, bool all_required);
/// Reads an `observer` section (design/observer.md) over `params`: on_contact ("hold" or
/// "report"), contact_threshold_N (> 0, at most 1000 N). Calls finish() (unknown keys are refused).
void readObserverParams(const JsonReader& r, model::ObserverParams& params);
/// Reads `sim.faults` (design/observer.md) of an arm with `cables` cables: each {t_s, cable
/// (1-based), kind "break" | "slip", slip_mm (slip only, > 0 and at most 50)}, in time order,
/// t_s within [0, duration_s].
std::vector<model::CableFaultSpec> readCableFaults(const JsonReader& r, const char* key, int cables, double duration_s);
/// Reads `sim.pushes` (design/observer.md) of an arm with `joints` links: each {t_s within [0,
/// duration_s], link (1-based), force_N [x, y, z] (at most 200 N), ramp_s (> 0, default 0.1),
/// hold_s (≥ 0, default 1)}.
std::vector<model::PushSpec> readPushes(const JsonReader& r, const char* key, int joints, double duration_s);
}  // namespace cdhm::io
