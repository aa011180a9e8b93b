#pragma once
// The constant description of one arm, loaded once from an arm file (core/io/arm_file.h).
// Every value comes from the arm file: the members default to 0 only so that nothing is left
// uninitialised. Units are SI throughout (m, rad, s, N, kg); names carry the unit where the type does not.
// Geometry convention: ../../docs/kinematics.md (the project's copy of design/kinematics.md).

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "core/model/units.h"

namespace cdhm::model {

/// Which of a joint's two angles. Angle vectors are laid out [α1, β1, α2, β2, …].
enum class Axis { kAlpha = 0, kBeta = 1 };

/// The arm's fixed geometry (arm file section `geometry`).
struct Geometry {
  int joints = 0;                   ///< number of universal joints N (links 1..N)
  int cables = 0;                   ///< number of cables, always 3·N
  double hole_radius_m = 0;      ///< r: radius of the hole circle on every guiding disk
  double disk_height_m = 0;      ///< h: disk centre to connection-block centre
  double tube_length_m = 0;       ///< L_tube: distal disk to the next proximal disk
  double base_tube_length_m = 0;   ///< link 0: box front plate to the proximal disk of joint 1
  double joint_limit_rad = 0;   ///< mechanical limit of |α| and |β|
  Eigen::Vector3d end_effector_offset_m = Eigen::Vector3d::Zero();  ///< in link N's frame, from P_{N+1}

  /// Distance between consecutive joint centres: 2h + L_tube.
  double linkPitch() const { return 2.0 * disk_height_m + tube_length_m; }
};

/// Steel wire rope cables (arm file section `cables`).
struct CableParams {
  double ea_N = 0;             ///< axial stiffness E·A of the rope
  double routing_length_m = 0;     ///< constant run from the leadscrew to the box front plate
  double damping_time_s = 0;      ///< Kelvin–Voigt damping: c_j = k_j · damping_time_s
  double pretension_N = 0;        ///< target tension of the pretension step
  double max_tension_N = 0;      ///< safe working load; above it the cable is over-stretched
};

/// Rigid links and universal joints (arm file section `links`).
struct LinkParams {
  double mass_kg = 0;              ///< one link: tube, two disks, connection block, sensors
  Eigen::Vector3d inertia_kg_m2 = Eigen::Vector3d::Zero();  ///< principal inertia about the link's CoM
  double tube_outer_radius_m = 0;  ///< for drawing and the inertia notes
  double base_mass_kg = 0;          ///< link 0 with the actuation box carriage (moves with the feed)
  double joint_damping_N_m_s = 0;  ///< viscous damping of each joint axis
  double joint_friction_N_m = 0;  ///< constant dry friction of each joint axis
  double pin_friction_coefficient = 0;  ///< friction of the cross pins, loaded by the cables
  double pin_radius_m = 0;        ///< radius of the cross pins
};

/// What a drive's motor current says of its cable's force (arm file `motors.current`, optional;
/// core/model/motor_current.h): the torque constant through the gearhead and the leadscrew, their
/// efficiency and a Coulomb friction, both against the motion.
struct MotorCurrentParams {
  double torque_constant_Nm_A = 0;  ///< k_t of the motor
  double efficiency = 0;            ///< gearhead and leadscrew together, driving (0, 1]
  double friction_mA = 0;           ///< Coulomb friction of motor, gear and screw, as current
  double noise_mA = 0;              ///< standard deviation of the drive's current reading
};

/// Leadscrew servomotors, one per cable (arm file section `motors`).
struct MotorParams {
  double lead_m = 0;                 ///< leadscrew lead per revolution
  double gear_ratio = 0;               ///< motor revolutions per leadscrew revolution
  double encoder_counts_per_rev = 0;  ///< quadrature counts per motor revolution
  double max_speed_m_s = 0;           ///< cable speed limit of the leadscrew
  double travel_min_m = 0;           ///< travel of l_jm relative to the pretensioned status
  double travel_max_m = 0;
  double servo_time_constant_s = 0;   ///< first-order lag of the position servo
  /// `motors.current`: without it a drive's current says nothing of its cable (a CAN arm then
  /// measures no tension and cannot pretension).
  bool has_current = false;
  MotorCurrentParams current;

  /// Encoder counts per metre of cable: counts/rev · gear / lead.
  double countsPerMetre() const { return encoder_counts_per_rev * gear_ratio / lead_m; }
};

/// One potentiometer's ADC mapping: counts = offset + gain · angle_deg.
struct SensorCalibration {
  double gain_counts_per_deg = 0;
  double offset_counts = 0;
};

/// Angle in rad from ADC counts through a sensor's calibration.
inline double countsToAngleRad(const SensorCalibration& c, double counts) {
  return (counts - c.offset_counts) / c.gain_counts_per_deg * (3.14159265358979323846 / 180.0);
}

/// Joint angle sensors (arm file section `sensors`).
struct SensorParams {
  int adc_bits = 0;
  double noise_counts = 0;          ///< standard deviation of the analogue noise, in counts
  double filter_cutoff_hz = 0;     ///< the board's first-order low-pass filter
  /// Per sensor, index 2·(i−1) + axis: the calibration the controller uses to turn counts into angles.
  std::vector<SensorCalibration> calibration;

  int maxCount() const { return (1 << adc_bits) - 1; }
};

/// How the feed's drive finds its reference after power-on (arm file `feed.homing`): the EPOS2's
/// Homing Mode against the stop or the limit switch at one end of the travel. The encoder is
/// incremental: until homed, the feed's counts say where it was at power-on, not where it is.
struct FeedHoming {
  enum class Method : std::int8_t {
    kNone = 0,                ///< no homing (the feed's position is absolute)
    kCurrentNegative = -4,    ///< against the stop at travel_min: the current reaches the threshold
    kCurrentPositive = -3,    ///< against the stop at travel_max
    kSwitchNegative = 17,     ///< the limit switch at travel_min
    kSwitchPositive = 18,     ///< the limit switch at travel_max
  };
  Method method = Method::kNone;
  double offset_m = 0;            ///< moved away from the stop or switch once found (0x607C)
  double speed_m_s = 0;           ///< toward the stop or switch (0x6099 sub 1)
  double zero_speed_m_s = 0;      ///< away from it (0x6099 sub 2)
  double accel_m_s2 = 0;          ///< 0x609A
  double current_threshold_mA = 0;  ///< current methods: the stop is found here (0x2080)

  bool enabled() const { return method != Method::kNone; }
  bool towardMin() const { return method == Method::kCurrentNegative || method == Method::kSwitchNegative; }
  bool byCurrent() const { return method == Method::kCurrentNegative || method == Method::kCurrentPositive; }
};

/// The linear actuator that feeds the arm (arm file section `feed`).
struct FeedParams {
  double travel_min_m = 0;
  double travel_max_m = 0;
  double max_speed_m_s = 0;
  double max_accel_m_s2 = 0;
  double counts_per_m = 0;
  double servo_time_constant_s = 0;
  /// Quadrature counts per motor revolution (for the drive's speeds in rpm); the motors' when the
  /// file does not say.
  double encoder_counts_per_rev = 0;
  FeedHoming homing;

  /// Where the feed is once homed: offset_m inside the end of travel it homes against.
  double homePositionM() const {
    return homing.towardMin() ? travel_min_m + homing.offset_m : travel_max_m - homing.offset_m;
  }
};

/// Which control law runs (core/control).
enum class ControllerType { kPullerFollower, kAngleOnly, kPullerFollowerFf };

/// Controller defaults (arm file section `controller`; overridable per experiment and from the GUI).
struct ControllerParams {
  ControllerType type = ControllerType::kPullerFollowerFf;
  double rate_hz = 0;
  double k_theta_per_s = 0;        ///< angle gain k_θ (the paper's P_θ = k_θ·dt)
  double k_eps_per_s = 0;           ///< elongation gain k_ε of the follower law
  double ref_speed_m_s = 0;         ///< puller-follower-ff: path speed of the fastest cable along the
                                    ///< reference (at most 0.9 · max_speed_m_s is used)
  double ref_accel_time_s = 0;      ///< puller-follower-ff: time over which it accelerates and brakes
  double fb_filter_time_s = 0;      ///< puller-follower-ff: low-pass of the feedback's angle error
  double ff_friction = 0;           ///< puller-follower-ff: fraction of the pin friction fed forward
  double ff_min_tension_N = 0;      ///< puller-follower-ff: least tension the feedforward leaves a cable
  double ff_eps_band_m = 0;         ///< puller-follower-ff: |ε − ε_d| the follower objective may not push a cable beyond
  double dead_zone_alpha_rad = 0;
  double dead_zone_beta_rad = 0;
  double eps_desired_m = 0;         ///< ε_d of every cable (0: the pretensioned status)
  double soft_limit_rad = 0;     ///< operator targets are clamped to ±this
  double max_speed_m_s = 0;        ///< commanded cable speed limit (≤ the motors' limit)

  bool operator==(const ControllerParams&) const = default;
};

/// One number of `ControllerParams` as the files name it. The fields are listed once, in
/// `forEachField`; the arm file, recordings, `cdhm replay --gains` and the replay's summary all
/// read and write them through it.
struct ControllerField {
  const char* key;          ///< in recordings, in the struct's SI units ("dead_zone_alpha_rad")
  const char* file_key;     ///< in the arm file, experiments and `cdhm replay --gains` ("dead_zone_alpha_deg")
  double file_scale;        ///< file_key's unit → the struct's (π/180 for degrees)
  bool may_be_negative;     ///< in `cdhm replay --gains`
  const char* alias;        ///< a shorter name `cdhm replay --gains` also takes, or nullptr
  const char* file_pair;    ///< the arm file gives this field as one of a pair ("dead_zone_deg": [α, β]), or nullptr
  int pair_index;           ///< its index in file_pair
  bool replayable;          ///< `cdhm replay --gains` may change it (not the rate: the recording fixes it)
};

/// Calls `f(const ControllerField&, value)` for every number of `ControllerParams` (all but the
/// type), in the arm file's order; `value` is a reference into `p` (const when `p` is).
template <class Params, class F>
void forEachField(Params& p, F&& f) {
  f(ControllerField{"rate_hz", "rate_hz", 1.0, false, nullptr, nullptr, 0, false}, p.rate_hz);
  f(ControllerField{"k_theta_per_s", "k_theta_per_s", 1.0, false, "k_theta", nullptr, 0, true}, p.k_theta_per_s);
  f(ControllerField{"k_eps_per_s", "k_eps_per_s", 1.0, false, "k_eps", nullptr, 0, true}, p.k_eps_per_s);
  f(ControllerField{"dead_zone_alpha_rad", "dead_zone_alpha_deg", kDegToRad, false, nullptr, "dead_zone_deg", 0, true},
    p.dead_zone_alpha_rad);
  f(ControllerField{"dead_zone_beta_rad", "dead_zone_beta_deg", kDegToRad, false, nullptr, "dead_zone_deg", 1, true},
    p.dead_zone_beta_rad);
  f(ControllerField{"eps_desired_m", "eps_desired_m", 1.0, true, nullptr, nullptr, 0, true}, p.eps_desired_m);
  f(ControllerField{"soft_limit_rad", "soft_limit_deg", kDegToRad, false, nullptr, nullptr, 0, true}, p.soft_limit_rad);
  f(ControllerField{"max_speed_m_s", "max_speed_m_s", 1.0, false, nullptr, nullptr, 0, true}, p.max_speed_m_s);
  f(ControllerField{"ref_speed_m_s", "ref_speed_m_s", 1.0, false, nullptr, nullptr, 0, true}, p.ref_speed_m_s);
  f(ControllerField{"ref_accel_time_s", "ref_accel_time_s", 1.0, false, nullptr, nullptr, 0, true}, p.ref_accel_time_s);
  f(ControllerField{"ff_min_tension_N", "ff_min_tension_N", 1.0, false, nullptr, nullptr, 0, true}, p.ff_min_tension_N);
  f(ControllerField{"ff_eps_band_m", "ff_eps_band_m", 1.0, false, nullptr, nullptr, 0, true}, p.ff_eps_band_m);
  f(ControllerField{"ff_friction", "ff_friction", 1.0, false, nullptr, nullptr, 0, true}, p.ff_friction);
  f(ControllerField{"fb_filter_time_s", "fb_filter_time_s", 1.0, false, nullptr, nullptr, 0, true}, p.fb_filter_time_s);
}

/// The tip camera of an arm file. Its own frame: it looks along +x, +z is the image's up (+y is
/// the image's left), as the links' frames (kinematics.md). Without a `camera` section: at the tip,
/// looking along the last link, 70° across, kept upright.
struct TipCamera {
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();     ///< in the end effector's frame, from the tip
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();   ///< camera frame → end effector frame
  double fov_deg = 70.0;      ///< vertical field of view
  double near_m = 0.005;      ///< nothing nearer is drawn (the lens)
  bool upright = true;        ///< undo the tip's roll by default (the console may turn it off)
};

/// A cable fault the simulated arm plays at a time (experiment `sim.faults`, design/observer.md):
/// a break (the cable carries no force from t_s on) or a slip (its anchor moves by slip_m at t_s,
/// lengthening the cable).
struct CableFaultSpec {
  enum class Kind { kBreak, kSlip };
  double t_s = 0;
  int cable = 0;  ///< 0-based
  Kind kind = Kind::kBreak;
  double slip_m = 0;
};

/// A push the simulated arm feels (experiment `sim.pushes`, design/observer.md): a force in the
/// base frame on link `link`'s centre of mass, ramped up over ramp_s from t_s and held for
/// hold_s (a hand leaning on the arm, or a tool catching it: an unmodelled contact anywhere).
struct PushSpec {
  double t_s = 0;
  int link = 1;  ///< 1-based
  Eigen::Vector3d force_N = Eigen::Vector3d::Zero();
  double ramp_s = 0.1;
  double hold_s = 1.0;
};

/// The state observer's settings (arm file and experiment section `observer`, design/observer.md).
struct ObserverParams {
  enum class OnContact { kHold, kReport };
  OnContact on_contact = OnContact::kHold;  ///< an unexpected contact holds the arm, or is only reported
  double contact_threshold_N = 5.0;         ///< a contact is decided from this force on
};

/// The simulated arm (arm file section `sim`).
struct SimParams {
  double timestep_s = 0;
  double gravity_m_s2 = 0;
  unsigned seed = 0;
  double sensor_gain_spread = 0;    ///< relative spread of the simulated sensors' true gains
  double sensor_offset_spread_counts = 0;
  /// Relative spread of the simulated motors' true torque constant, efficiency and friction
  /// against motors.current (what the drives' currents carry; the tension read from them errs by it).
  double motor_spread = 0;
  std::vector<CableFaultSpec> faults;  ///< experiments only (`sim.faults`), in time order
  std::vector<PushSpec> pushes;        ///< experiments only (`sim.pushes`)
};

/// Everything the program knows about one arm. Built by the loader, then `finalize()`d.
struct ArmModel {
  std::string name;
  std::string source;  ///< the file it came from, for messages
  Geometry geometry;
  CableParams cable;
  LinkParams links;
  MotorParams motors;
  SensorParams sensors;
  FeedParams feed;
  ControllerParams controller;
  SimParams sim;
  ObserverParams observer;  ///< section `observer` (optional)
  TipCamera camera;  ///< section `camera` (optional)

  // Derived by finalize(); constant afterwards.
  Eigen::Matrix3Xd hole_offset_m;   ///< d_j = r·(0, −sin φ_j, cos φ_j), one column per cable
  std::vector<double> hole_angle_rad;  ///< φ_j
  std::vector<int> cable_joint;     ///< J(j), 1-based joint that anchors cable j (0-based index j)
  std::vector<double> cable_free_length_m;  ///< unstretched length at the straight assembled arm
  std::vector<double> cable_stiffness_N_m;  ///< k_j = EA / free length

  /// Computes the derived members. Call after the parameters are set and validated.
  void finalize();

  int joints() const { return geometry.joints; }
  int cables() const { return geometry.cables; }
  int angles() const { return 2 * geometry.joints; }
  /// 0-based cable indices of joint i (0-based): i, i+N, i+2N (its local #1, #2, #3).
  int jointCable(int joint, int local) const { return joint + local * geometry.joints; }
};

/// An error found while checking a model: the field (dotted path) and the reason.
struct ModelError {
  std::string field;
  std::string reason;
};

/// Checks the geometry alone (the loader checks it before reading the sections sized by it).
std::vector<ModelError> validateGeometry(const Geometry& geometry);

/// Checks ranges and consistency; returns every problem found (empty when the model is usable).
std::vector<ModelError> validate(const ArmModel& model);

}  // namespace cdhm::model
