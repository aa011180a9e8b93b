#include "core/model/arm_model.h"

#include <cmath>
#include <numbers>
#include <utility>
#include <sstream>

namespace cdhm::model {

// The type and 14 numbers: a field added to ControllerParams is listed in forEachField
// (arm_model.h) too, or the files and the replay would silently drop it.
static_assert(sizeof(ControllerParams) == 15 * sizeof(double),
              "ControllerParams changed: list the new field in forEachField and update this count");

void ArmModel::finalize() {
  const int n_cables = geometry.cables;
  const double r = geometry.hole_radius_m;
  hole_offset_m.resize(3, n_cables);
  hole_angle_rad.assign(n_cables, 0.0);
  cable_joint.assign(n_cables, 0);
  cable_free_length_m.assign(n_cables, 0.0);
  cable_stiffness_N_m.assign(n_cables, 0.0);
  for (int j = 0; j < n_cables; ++j) {
    // Holes evenly spaced, hole 1 on top (+z): φ_j = (j−1)·2π/cables, π/18 for 36 (Table I).
    const double phi = 2.0 * std::numbers::pi * j / n_cables;
    hole_angle_rad[j] = phi;
    hole_offset_m.col(j) = Eigen::Vector3d(0.0, -r * std::sin(phi), r * std::cos(phi));
    // Cable j is anchored on link ((j−1) mod N) + 1.
    cable_joint[j] = (j % geometry.joints) + 1;
    // Unstretched length of the straight assembled arm: the run to the plate, the base tube, and
    // every joint (2h) and tube up to the anchor disk.
    const int passes = cable_joint[j];
    cable_free_length_m[j] = cable.routing_length_m + geometry.base_tube_length_m +
                             passes * 2.0 * geometry.disk_height_m +
                             (passes - 1) * geometry.tube_length_m;
    cable_stiffness_N_m[j] = cable.ea_N / cable_free_length_m[j];
  }
}

namespace {

// Collects problems with the dotted field path they concern.
class Checker {
 public:
  explicit Checker(std::vector<ModelError>& out) : m_out(out) {}
  void positive(const std::string& field, double v) {
    if (!(v > 0.0) || !std::isfinite(v)) fail(field, "must be a finite number > 0, got " + str(v));
  }
  void nonNegative(const std::string& field, double v) {
    if (!(v >= 0.0) || !std::isfinite(v)) fail(field, "must be a finite number >= 0, got " + str(v));
  }
  void range(const std::string& field, double v, double lo, double hi) {
    if (!(v >= lo && v <= hi))
      fail(field, "must be in [" + str(lo) + ", " + str(hi) + "], got " + str(v));
  }
  void fail(const std::string& field, const std::string& reason) { m_out.push_back({field, reason}); }
  static std::string str(double v) {
    std::ostringstream s;
    s << v;
    return s.str();
  }

 private:
  std::vector<ModelError>& m_out;
};

}  // namespace

std::vector<ModelError> validateGeometry(const Geometry& g) {
  std::vector<ModelError> errors;
  Checker c(errors);
  if (g.joints < 1 || g.joints > 64) c.fail("geometry.joints", "must be an integer in [1, 64], got " + std::to_string(g.joints));
  // In 64 bits: a file's joints may be anything up to ±1e9 here (found by fuzzing: 3 × 999999999
  // overflowed int, undefined behaviour).
  const long long three_per_joint = 3LL * g.joints;
  if (g.cables != three_per_joint)
    c.fail("geometry.cables", "must be 3 x geometry.joints (" + std::to_string(three_per_joint) +
                                  ": three cables drive each universal joint), got " + std::to_string(g.cables));
  c.positive("geometry.hole_radius_m", g.hole_radius_m);
  c.positive("geometry.disk_height_m", g.disk_height_m);
  c.nonNegative("geometry.tube_length_m", g.tube_length_m);
  c.nonNegative("geometry.base_tube_length_m", g.base_tube_length_m);
  c.range("geometry.joint_limit_deg", g.joint_limit_rad * 180.0 / std::numbers::pi, 0.1, 60.0);
  if (!g.end_effector_offset_m.allFinite()) c.fail("geometry.end_effector_offset_m", "must be finite");
  return errors;
}

// The feed's homing (arm file feed.homing): inside the travel, within the feed's speed and
// acceleration.
static void checkFeedHoming(Checker& c, const FeedParams& f) {
  if (!f.homing.enabled()) return;
  const FeedHoming& h = f.homing;
  const double span = f.travel_max_m - f.travel_min_m;
  if (!(h.offset_m > 0.0 && h.offset_m < span))
    c.fail("feed.homing.offset_m", "must be > 0 and inside the travel (" + Checker::str(span) + " m), got " +
                                       Checker::str(h.offset_m));
  for (const auto& [field, v] : {std::pair{"feed.homing.speed_m_s", h.speed_m_s},
                                 std::pair{"feed.homing.zero_speed_m_s", h.zero_speed_m_s}}) {
    c.positive(field, v);
    if (v > f.max_speed_m_s) c.fail(field, "must not exceed feed.max_speed_m_s");
  }
  c.positive("feed.homing.accel_m_s2", h.accel_m_s2);
  if (h.accel_m_s2 > f.max_accel_m_s2) c.fail("feed.homing.accel_m_s2", "must not exceed feed.max_accel_m_s2");
  if (h.byCurrent()) c.range("feed.homing.current_threshold_mA", h.current_threshold_mA, 1, 65535);
}

std::vector<ModelError> validate(const ArmModel& m) {
  std::vector<ModelError> errors = validateGeometry(m.geometry);
  Checker c(errors);
  const Geometry& g = m.geometry;
  // the holes must lie on the disk, not outside the tube
  if (m.links.tube_outer_radius_m > 0.0 && g.hole_radius_m >= m.links.tube_outer_radius_m)
    c.fail("geometry.hole_radius_m", "holes at " + Checker::str(g.hole_radius_m) +
                                         " m lie outside the disk (links.tube_outer_radius_m = " +
                                         Checker::str(m.links.tube_outer_radius_m) + " m)");
  // the tip camera
  c.range("camera.fov_deg", m.camera.fov_deg, 10.0, 170.0);
  c.range("camera.near_m", m.camera.near_m, 1e-4, 0.5);
  if (!(m.camera.position_m.allFinite() && m.camera.position_m.norm() <= 1.0))
    c.fail("camera.position_m", "must be finite and within 1 m of the tip");
  // cables
  c.positive("cables.ea_N", m.cable.ea_N);
  c.nonNegative("cables.routing_length_m", m.cable.routing_length_m);
  c.nonNegative("cables.damping_time_s", m.cable.damping_time_s);
  c.positive("cables.pretension_N", m.cable.pretension_N);
  c.positive("cables.max_tension_N", m.cable.max_tension_N);
  if (m.cable.pretension_N >= m.cable.max_tension_N)
    c.fail("cables.pretension_N", "must be below cables.max_tension_N");
  // links
  c.positive("links.mass_kg", m.links.mass_kg);
  for (int k = 0; k < 3; ++k) c.positive("links.inertia_kg_m2[" + std::to_string(k) + "]", m.links.inertia_kg_m2[k]);
  const Eigen::Vector3d& I = m.links.inertia_kg_m2;
  if (I[0] + I[1] < I[2] || I[1] + I[2] < I[0] || I[0] + I[2] < I[1])
    c.fail("links.inertia_kg_m2", "violates the triangle inequality of principal inertias");
  c.positive("links.tube_outer_radius_m", m.links.tube_outer_radius_m);
  c.positive("links.base_mass_kg", m.links.base_mass_kg);
  c.nonNegative("links.joint_damping_N_m_s", m.links.joint_damping_N_m_s);
  c.nonNegative("links.joint_friction_N_m", m.links.joint_friction_N_m);
  c.nonNegative("links.pin_friction_coefficient", m.links.pin_friction_coefficient);
  c.nonNegative("links.pin_radius_m", m.links.pin_radius_m);
  // motors
  c.positive("motors.lead_m", m.motors.lead_m);
  c.positive("motors.gear_ratio", m.motors.gear_ratio);
  c.positive("motors.encoder_counts_per_rev", m.motors.encoder_counts_per_rev);
  c.positive("motors.max_speed_m_s", m.motors.max_speed_m_s);
  c.positive("motors.servo_time_constant_s", m.motors.servo_time_constant_s);
  if (!(m.motors.travel_min_m < 0.0 && m.motors.travel_max_m > 0.0))
    c.fail("motors.travel_m", "must be [min < 0, max > 0] around the pretensioned status");
  if (m.motors.has_current) {
    c.positive("motors.current.torque_constant_Nm_A", m.motors.current.torque_constant_Nm_A);
    c.range("motors.current.efficiency", m.motors.current.efficiency, 0.05, 1.0);
    c.nonNegative("motors.current.friction_mA", m.motors.current.friction_mA);
    c.nonNegative("motors.current.noise_mA", m.motors.current.noise_mA);
  }
  // sensors
  c.range("sensors.adc_bits", m.sensors.adc_bits, 8, 24);
  c.nonNegative("sensors.noise_counts", m.sensors.noise_counts);
  c.positive("sensors.filter_cutoff_hz", m.sensors.filter_cutoff_hz);
  if (static_cast<int>(m.sensors.calibration.size()) != 2 * g.joints)
    c.fail("sensors.calibration", "must list 2 x geometry.joints = " + std::to_string(2 * g.joints) +
                                      " sensors, got " + std::to_string(m.sensors.calibration.size()));
  for (size_t k = 0; k < m.sensors.calibration.size(); ++k) {
    const std::string f = "sensors.calibration[" + std::to_string(k) + "]";
    const SensorCalibration& s = m.sensors.calibration[k];
    if (!(std::abs(s.gain_counts_per_deg) > 1e-6) || !std::isfinite(s.gain_counts_per_deg))
      c.fail(f + ".gain_counts_per_deg", "must be a finite non-zero number");
    if (m.sensors.adc_bits >= 8 && m.sensors.adc_bits <= 24)
      c.range(f + ".offset_counts", s.offset_counts, 0, (1 << m.sensors.adc_bits) - 1);
  }
  // feed
  if (!(m.feed.travel_max_m > m.feed.travel_min_m)) c.fail("feed.travel_m", "must be [min, max] with max > min");
  c.positive("feed.max_speed_m_s", m.feed.max_speed_m_s);
  c.positive("feed.max_accel_m_s2", m.feed.max_accel_m_s2);
  c.positive("feed.counts_per_m", m.feed.counts_per_m);
  c.positive("feed.servo_time_constant_s", m.feed.servo_time_constant_s);
  c.positive("feed.encoder_counts_per_rev", m.feed.encoder_counts_per_rev);
  checkFeedHoming(c, m.feed);
  // controller
  c.range("controller.rate_hz", m.controller.rate_hz, 1.0, 2000.0);
  c.positive("controller.k_theta_per_s", m.controller.k_theta_per_s);
  c.nonNegative("controller.k_eps_per_s", m.controller.k_eps_per_s);
  c.nonNegative("controller.dead_zone_deg[0]", m.controller.dead_zone_alpha_rad);
  c.nonNegative("controller.dead_zone_deg[1]", m.controller.dead_zone_beta_rad);
  if (!std::isfinite(m.controller.eps_desired_m) || std::abs(m.controller.eps_desired_m) > 0.005)
    c.fail("controller.eps_desired_m", "must be within +-5 mm");
  if (!(m.controller.soft_limit_rad > 0.0 && m.controller.soft_limit_rad <= g.joint_limit_rad))
    c.fail("controller.soft_limit_deg", "must be > 0 and <= geometry.joint_limit_deg");
  c.positive("controller.max_speed_m_s", m.controller.max_speed_m_s);
  c.positive("controller.ref_speed_m_s", m.controller.ref_speed_m_s);
  if (m.controller.ref_speed_m_s > m.motors.max_speed_m_s)
    c.fail("controller.ref_speed_m_s", "must not exceed motors.max_speed_m_s");
  c.range("controller.ref_accel_time_s", m.controller.ref_accel_time_s, 0.01, 2.0);
  c.range("controller.fb_filter_time_s", m.controller.fb_filter_time_s, 0.0, 1.0);
  c.range("controller.ff_friction", m.controller.ff_friction, 0.0, 2.0);
  c.range("controller.ff_min_tension_N", m.controller.ff_min_tension_N, 0.0, m.cable.pretension_N);
  c.range("controller.ff_eps_band_m", m.controller.ff_eps_band_m, 0.0, 0.01);
  if (m.controller.max_speed_m_s > m.motors.max_speed_m_s)
    c.fail("controller.max_speed_m_s", "must not exceed motors.max_speed_m_s");
  // simulation
  c.range("sim.timestep_s", m.sim.timestep_s, 1e-5, 0.005);
  c.range("sim.gravity_m_s2", m.sim.gravity_m_s2, 0.0, 20.0);
  c.range("sim.sensor_gain_spread", m.sim.sensor_gain_spread, 0.0, 0.5);
  c.nonNegative("sim.sensor_offset_spread_counts", m.sim.sensor_offset_spread_counts);
  c.range("sim.motor_spread", m.sim.motor_spread, 0.0, 0.3);
  return errors;
}

}  // namespace cdhm::model
