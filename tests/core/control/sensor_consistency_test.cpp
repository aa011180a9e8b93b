// The sensor-model consistency monitor (core/control/sensor_consistency.h) on the simulated arm,
// in lockstep (simulated time, deterministic for a seed): normal motions raise nothing and keep every
// residual within the bound measured for docs/sensor-consistency.md; a stuck sensor, a drifting
// offset and a gain error are each named, and no healthy sensor is blamed meanwhile.

#include "core/control/sensor_consistency.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <functional>
#include <memory>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include "core/model/kinematics.h"
#include "core/runtime/control_cycle.h"
#include "core/runtime/control_loop.h"
#include "core/experiment/experiment.h"
#include "core/planning/path_execution.h"
#include "core/sim/simulated_arm.h"
#include "tests/support/test_arm.h"

namespace cdhm::runtime {
using namespace experiment;
namespace {

constexpr double kRadToDeg = 180.0 / std::numbers::pi;

/// The largest |residual| a healthy sensor shows in the normal runs below (deg), raw and filtered:
/// the figures measured on the simulated arm (docs/sensor-consistency.md) with a margin. The
/// monitor's thresholds are above these.
constexpr double kHealthyRawBoundDeg = 0.4;       // measured: 0.27°
constexpr double kHealthyFilteredBoundDeg = 0.25;  // measured: 0.16°

/// The simulated arm with one sensor's reading corrupted (the real sensor path: counts, then the
/// arm file's calibration to angles, as SimulatedArm does).
class SensorFaultArm : public sim::SimulatedArm {
 public:
  enum class Fault { kNone, kStuck, kOffsetRamp, kGain };
  explicit SensorFaultArm(const model::ArmModel& arm) : sim::SimulatedArm(arm), m_model(arm) {}

  /// From `t_s` on, sensor `k`: kStuck keeps the count read then; kOffsetRamp adds `rate` deg/s up
  /// to `limit` deg; kGain scales the angle by (1 + `rate`).
  void inject(Fault f, int k, double t_s, double rate = 0, double limit = 0) {
    m_fault = f;
    m_frozen.reset();
    m_sensor = k;
    m_t0 = t_s;
    m_rate = rate;
    m_limit = limit;
  }

  void read(double t_s, hw::ArmReading& out) override {
    sim::SimulatedArm::read(t_s, out);
    if (m_fault == Fault::kNone || t_s < m_t0) return;
    const model::SensorCalibration& cal = m_model.sensors.calibration[m_sensor];
    int& c = out.sensor_counts[m_sensor];
    switch (m_fault) {
      case Fault::kStuck:
        if (!m_frozen) m_frozen = c;
        c = *m_frozen;
        break;
      case Fault::kOffsetRamp:
        c += static_cast<int>(std::lround(std::min(m_rate * (t_s - m_t0), m_limit) * cal.gain_counts_per_deg));
        break;
      case Fault::kGain: {
        const double deg = (c - cal.offset_counts) / cal.gain_counts_per_deg;
        c = static_cast<int>(std::lround(cal.offset_counts + (1.0 + m_rate) * deg * cal.gain_counts_per_deg));
        break;
      }
      case Fault::kNone: break;
    }
    out.angles_rad[m_sensor] = model::countsToAngleRad(cal, c);
  }

 private:
  const model::ArmModel& m_model;
  Fault m_fault = Fault::kNone;
  int m_sensor = 0;
  double m_t0 = 0, m_rate = 0, m_limit = 0;
  std::optional<int> m_frozen;
};

/// Per-sensor extremes of a run while Running, after the monitor's first full window.
struct Figures {
  std::vector<double> raw_max_deg = std::vector<double>(24, 0.0), filtered_max_deg = std::vector<double>(24, 0.0);
  double fit_rms_max_m = 0;
  long evaluations = 0;
  std::vector<control::SensorWarning> warnings;
  double worstRaw() const { return *std::max_element(raw_max_deg.begin(), raw_max_deg.end()); }
  double worstFiltered() const { return *std::max_element(filtered_max_deg.begin(), filtered_max_deg.end()); }
};

/// Connect, pretension, start, then the experiment's desired angles (or its path) on lockstep time.
class Rig {
 public:
  explicit Rig(const Experiment& e) : m_e(e), m_model(test::defaultArm()) {
    m_model.controller = e.controller;
    m_model.sim = e.sim;
    m_arm = std::make_unique<SensorFaultArm>(m_model);
    m_cycle = std::make_unique<ControlCycle>(m_model, *m_arm);
    m_dt = 1.0 / m_model.controller.rate_hz;
    std::string err;
    EXPECT_TRUE(m_cycle->connect(err)) << err;
    m_cycle->step(m_k++ * m_dt, m_dt);
    EXPECT_TRUE(m_cycle->beginPretension());
    while (m_cycle->state() == State::kPretensioning) m_cycle->step(m_k++ * m_dt, m_dt);
    EXPECT_EQ(m_cycle->state(), State::kReady);
    EXPECT_TRUE(m_cycle->start());
    m_k0 = m_k;
    if (e.path) {
      planning::FeedSettings feed;
      feed.speed_m_s = e.path->feed_speed_m_s;
      feed.accel_m_s2 = e.path->feed_accel_m_s2;
      feed.begin_m = m_model.feed.travel_min_m;
      m_exec.emplace(m_model, planning::Path(e.path->spec), feed);
    }
  }

  SensorFaultArm& arm() { return *m_arm; }
  const ControlCycle& cycle() const { return *m_cycle; }
  ControlCycle& cycle() { return *m_cycle; }
  /// Whether run() expects the arm Running throughout (else it stops quietly at the first cycle
  /// that leaves Running: a fault under test).
  void expectRunning(bool yes) { m_expect_running = yes; }
  /// One cycle with the present targets kept (the arm held, acknowledged, restarted).
  void stepOnce() { m_cycle->step(m_k++ * m_dt, m_dt); }
  const model::ArmModel& model() const { return m_model; }
  double dt() const { return m_dt; }
  /// The experiment's clock: 0 when Running started.
  double t() const { return (m_k - m_k0) * m_dt; }
  long cycles() const { return m_k - m_k0; }
  /// The control cycle's clock (what Arm::read and the warnings' t_s see) at the next cycle.
  double clock() const { return m_k * m_dt; }
  /// The experiment's clock for a time on the control cycle's clock.
  double experimentTime(double clock_s) const { return clock_s - m_k0 * m_dt; }

  /// Runs until the experiment's clock reaches `until_s`, calling `each` after every cycle.
  Figures run(double until_s, const std::function<void()>& each = {}) {
    Figures f;
    until_s = std::min(until_s, m_e.duration_s);
    const control::SensorConsistency& sc = m_cycle->sensorConsistency();
    const double window_s = sc.config().window_s;
    Eigen::VectorXd desired(m_model.angles());
    while (t() <= until_s + 1e-9) {
      const double t_e = t();
      m_e.desiredAt(t_e, desired);
      if (m_exec) stepPath(t_e, desired);
      m_cycle->setDesired(desired);
      const std::uint64_t before = sc.evaluations();
      m_cycle->step(m_k * m_dt, m_dt);
      ++m_k;
      if (m_expect_running) {
        EXPECT_EQ(m_cycle->state(), State::kRunning) << "at t = " << t_e << " s: " << m_cycle->lastFault().text.data();
      }
      if (m_cycle->state() != State::kRunning) {
        control::SensorWarning w;
        while (sc.takeWarning(m_next_warning, w)) f.warnings.push_back(w);
        if (each) each();
        break;
      }
      control::SensorWarning w;
      while (sc.takeWarning(m_next_warning, w)) f.warnings.push_back(w);
      if (sc.evaluations() != before && t_e >= window_s) {
        ++f.evaluations;
        for (int k = 0; k < m_model.angles(); ++k) {
          f.raw_max_deg[k] = std::max(f.raw_max_deg[k], std::abs(sc.residual()[k]) * kRadToDeg);
          f.filtered_max_deg[k] = std::max(f.filtered_max_deg[k], std::abs(sc.filteredResidual()[k]) * kRadToDeg);
        }
        f.fit_rms_max_m = std::max(f.fit_rms_max_m, sc.fitRms());
      }
      if (each) each();
    }
    return f;
  }

 private:
  void stepPath(double t_e, Eigen::VectorXd& desired) {
    const PathSpec& ps = *m_e.path;
    if (m_exec->phase() == planning::PathPhase::kIdle && t_e >= ps.start_s) {
      std::string why;
      EXPECT_TRUE(m_exec->start(m_cycle->reading().angles_rad, why)) << why;
    }
    if (m_exec->phase() == planning::PathPhase::kIdle) return;
    if (m_exec->phase() == planning::PathPhase::kAtEnd) {
      if (m_at_end_since < 0) m_at_end_since = t_e;
      if (ps.reverse && t_e - m_at_end_since >= ps.dwell_s) m_exec->reverse();
    }
    double feed = 0;
    m_exec->step(m_dt, desired, feed);
    m_cycle->setFeedSetpoint(feed);
  }

  Experiment m_e;
  model::ArmModel m_model;
  std::unique_ptr<SensorFaultArm> m_arm;
  std::unique_ptr<ControlCycle> m_cycle;
  std::optional<planning::PathExecution> m_exec;
  double m_dt = 0.01, m_at_end_since = -1;
  long m_k = 0, m_k0 = 0;
  std::uint64_t m_next_warning = 0;
  bool m_expect_running = true;
};

Experiment shipped(const std::string& name) {
  return loadExperiment(test::resourcePath("experiments/" + name + ".json"), test::defaultArm());
}

std::string names(const std::vector<control::SensorWarning>& ws) {
  std::string s;
  for (const control::SensorWarning& w : ws) s += std::string(w.text.data()) + "\n";
  return s;
}

void printFigures(const char* what, const Figures& f) {
  std::printf("[figures] %s: %ld evaluations; worst |raw| %.3f deg, worst |filtered| %.3f deg, fit rms %.3f mm\n",
              what, f.evaluations, f.worstRaw(), f.worstFiltered(), 1000.0 * f.fit_rms_max_m);
  std::printf("[figures]   per sensor |raw| / |filtered| max (deg):");
  for (int k = 0; k < 24; ++k) std::printf("%s%d:%.2f/%.2f", k % 6 == 0 ? "\n[figures]     " : "  ", k, f.raw_max_deg[k], f.filtered_max_deg[k]);
  std::printf("\n");
}

// ---------------------------------------------------------------------------------------------
// The estimator alone.

TEST(SensorConsistency, TheEstimateRecoversTheAnglesFromExactCableLengths) {
  // With the motors at exactly the rigid kinematics plus a known stretch, q̂ is the true angles.
  const model::ArmModel& arm = test::defaultArm();
  control::SensorConsistency sc(arm);
  Eigen::VectorXd theta0 = Eigen::VectorXd::Zero(arm.angles()), q(arm.angles());
  for (int k = 0; k < arm.angles(); ++k) q[k] = 0.15 * std::sin(1.3 * k + 0.4);  // up to ±8.6°
  Eigen::VectorXd path0(arm.cables()), path(arm.cables()), eps(arm.cables());
  model::cablePathLengths(arm, theta0, path0);
  model::cablePathLengths(arm, q, path);
  for (int j = 0; j < arm.cables(); ++j) eps[j] = 1e-3 * std::cos(0.7 * j);
  const Eigen::VectorXd motor = path0 - path + eps;
  const int it = sc.estimate(theta0, motor, path0, eps);
  EXPECT_LE(it, sc.config().max_iterations);
  EXPECT_LT((sc.implied() - q).cwiseAbs().maxCoeff(), 1e-8);
  EXPECT_LT(sc.fitRms(), 1e-10);
}

TEST(SensorConsistency, ACommonStretchOfAJointsThreeCablesDoesNotMoveItsImpliedAngles) {
  // The common mode of a triple changes tension, not torque: the estimate must not read it as motion.
  const model::ArmModel& arm = test::defaultArm();
  control::SensorConsistency sc(arm);
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(arm.angles());
  Eigen::VectorXd path0(arm.cables()), eps = Eigen::VectorXd::Zero(arm.cables());
  model::cablePathLengths(arm, zero, path0);
  Eigen::VectorXd motor = Eigen::VectorXd::Zero(arm.cables());
  for (int local = 0; local < 3; ++local) motor[arm.jointCable(4, local)] = 1e-3;  // 1 mm on joint 5
  sc.estimate(zero, motor, path0, eps);
  EXPECT_LT(sc.implied().cwiseAbs().maxCoeff() * kRadToDeg, 0.05);
}

// ---------------------------------------------------------------------------------------------
// (a) Normal motions: no warning, residuals within the measured bound.

void expectHealthy(const char* name, double seconds) {
  Rig rig(shipped(name));
  const Figures f = rig.run(seconds);
  printFigures(name, f);
  EXPECT_GT(f.evaluations, 10);
  EXPECT_TRUE(f.warnings.empty()) << names(f.warnings);
  EXPECT_LT(f.worstRaw(), kHealthyRawBoundDeg) << name;
  EXPECT_LT(f.worstFiltered(), kHealthyFilteredBoundDeg) << name;
  EXPECT_LT(kHealthyFilteredBoundDeg, rig.cycle().sensorConsistency().config().drift_threshold_deg);
}

TEST(SensorConsistency, NormalAlphaStepRaisesNothing) { expectHealthy("single-joint-alpha-step", 5.0); }
TEST(SensorConsistency, NormalBetaStepRaisesNothing) { expectHealthy("single-joint-beta-step", 5.0); }
TEST(SensorConsistency, NormalSineRaisesNothing) { expectHealthy("single-joint-trajectory", 30.0); }
TEST(SensorConsistency, NormalSixJointSequenceRaisesNothing) { expectHealthy("six-joint-sequence", 1e9); }
TEST(SensorConsistency, NormalCurvedPathWithFeedRaisesNothing) { expectHealthy("curved-trajectory", 1e9); }

// ---------------------------------------------------------------------------------------------
// Faults. Each asserts in control cycles of simulated time, never wall clock.

/// The warnings that name a sensor other than `k`.
std::vector<control::SensorWarning> others(const std::vector<control::SensorWarning>& ws, int k) {
  std::vector<control::SensorWarning> out;
  for (const control::SensorWarning& w : ws)
    if (w.sensor != k) out.push_back(w);
  return out;
}

/// The first warning of `kind` for sensor `k`, or nullptr.
const control::SensorWarning* first(const std::vector<control::SensorWarning>& ws, control::SensorWarning::Kind kind, int k) {
  for (const control::SensorWarning& w : ws)
    if (w.kind == kind && w.sensor == k) return &w;
  return nullptr;
}

/// The observer's decisions of a run (core/observer): a faulty sensor is the consistency
/// monitor's to judge; the observer may report that a sensor disagrees, never a contact or a
/// cable (issue 30: "a stuck or drifting sensor is still reported as a sensor fault").
void expectObserverBlamesNoContactOrCable(const ControlCycle& cycle) {
  std::uint64_t next = 0;
  observer::ObserverEvent ev;
  int events = 0;
  while (cycle.observer().takeEvent(next, ev)) {
    ++events;
    EXPECT_EQ(ev.kind, observer::ObserverEvent::Kind::kSensor) << ev.text.data();
  }
  std::printf("[figures] observer events beside the sensor fault: %d (sensor disagreements only)\n", events);
}

/// Runs `rig` to `until_s`, recording the largest |filtered residual| of every sensor but `faulty`.
Figures runWatchingHealthy(Rig& rig, double until_s, int faulty, double& healthy_max_deg) {
  const control::SensorConsistency& sc = rig.cycle().sensorConsistency();
  return rig.run(until_s, [&] {
    for (int k = 0; k < rig.model().angles(); ++k)
      if (k != faulty && sc.valid()) healthy_max_deg = std::max(healthy_max_deg, std::abs(sc.filteredResidual()[k]) * kRadToDeg);
  });
}

TEST(SensorConsistency, ASensorStuckMidMotionIsNamedWithinHalfASecondHoldsTheArmAndNoOtherIsBlamed) {
  // Joint 1 α (sensor 0) freezes at the sine's zero crossing (t = 6 s), where it moves fastest.
  // Blind on that axis the angle loop would drive joint 1 on (to 32° within 0.9 s, where the
  // simulated arm goes unstable, before the stuck warning held the arm): so the warning is also a
  // fault that holds every motor in the cycle it is raised.
  Rig rig(shipped("single-joint-trajectory"));
  const int k = 0;
  rig.run(6.0 - rig.dt());
  const long frozen_at = rig.cycles();
  rig.arm().inject(SensorFaultArm::Fault::kStuck, k, 0.0);  // from the next read on
  rig.expectRunning(false);
  double healthy = 0;
  long raised_at = -1;
  const control::SensorConsistency& sc = rig.cycle().sensorConsistency();
  const Figures f = rig.run(6.5, [&] {
    if (raised_at < 0 && sc.status()[k] == control::SensorStatus::kStuck) raised_at = rig.cycles();
    for (int s = 1; s < rig.model().angles(); ++s) healthy = std::max(healthy, std::abs(sc.filteredResidual()[s]) * kRadToDeg);
  });
  ASSERT_GE(raised_at, 0) << names(f.warnings);
  expectObserverBlamesNoContactOrCable(rig.cycle());
  std::printf("[figures] stuck joint 1 alpha: raised %ld cycles (%.2f s) after the freeze; healthy max |filtered| %.3f deg\n",
              raised_at - frozen_at, (raised_at - frozen_at) * rig.dt(), healthy);
  EXPECT_LE(raised_at - frozen_at, 50) << "cycles from the freeze to the warning";
  const control::SensorWarning* w = first(f.warnings, control::SensorWarning::Kind::kStuck, k);
  ASSERT_NE(w, nullptr);
  EXPECT_EQ(std::string(w->text.data()).rfind("joint 1 \u03b1: stuck", 0), 0u) << w->text.data();
  EXPECT_GT(std::abs(w->implied_move_deg), sc.config().stuck_move_deg);
  // Raised once, and nobody else blamed (d: the healthy sensors stay below the drift threshold).
  int stuck_warnings = 0;
  for (const control::SensorWarning& x : f.warnings) stuck_warnings += x.kind == control::SensorWarning::Kind::kStuck;
  EXPECT_EQ(stuck_warnings, 1) << names(f.warnings);
  EXPECT_TRUE(others(f.warnings, k).empty()) << names(f.warnings);
  EXPECT_LT(healthy, sc.config().drift_threshold_deg);
  // Held in that cycle: a fault naming the sensor, and joint 1 stays where the hold found it.
  ASSERT_EQ(rig.cycle().state(), State::kFault);
  EXPECT_EQ(rig.cycles(), raised_at) << "the fault comes in the cycle of the warning";
  EXPECT_EQ(rig.cycle().lastFault().kind, hw::ArmFault::Kind::kSensor);
  EXPECT_NE(std::string(rig.cycle().lastFault().text.data()).find("joint 1 \u03b1: stuck"), std::string::npos)
      << rig.cycle().lastFault().text.data();
  const double at_hold_deg = rig.arm().truth()->angles_rad[k] * kRadToDeg;
  double worst_deg = 0;
  for (int n = 0; n < 200; ++n) {
    rig.stepOnce();
    worst_deg = std::max(worst_deg, std::abs(rig.arm().truth()->angles_rad[k] * kRadToDeg - at_hold_deg));
  }
  std::printf("[figures] stuck joint 1 alpha: true angle %.2f deg at the hold, moved at most %.3f deg in the 2 s after\n",
              at_hold_deg, worst_deg);
  EXPECT_EQ(rig.cycle().state(), State::kFault);
  EXPECT_LT(worst_deg, 1.0);
  EXPECT_LT(std::abs(rig.arm().truth()->angles_rad[k]), rig.model().controller.soft_limit_rad);
}

TEST(SensorConsistency, AStuckWarningClearsOnceTheCountMovesAgain) {
  // Frozen at the sine's zero crossing until the stuck warning holds the arm, then live again,
  // acknowledged and started: one stuck, one clear at the first counts that move.
  Rig rig(shipped("single-joint-trajectory"));
  rig.run(6.0 - rig.dt());
  rig.arm().inject(SensorFaultArm::Fault::kStuck, 0, 0.0);
  rig.expectRunning(false);
  const Figures stuck = rig.run(6.5);
  ASSERT_EQ(rig.cycle().sensorConsistency().status()[0], control::SensorStatus::kStuck) << names(stuck.warnings);
  ASSERT_EQ(rig.cycle().state(), State::kFault);
  rig.arm().inject(SensorFaultArm::Fault::kNone, 0, 0.0);
  ASSERT_TRUE(rig.cycle().acknowledge());
  ASSERT_TRUE(rig.cycle().start());
  const double restarted_s = rig.t();
  rig.expectRunning(true);
  const Figures after = rig.run(7.5);
  ASSERT_FALSE(after.warnings.empty());
  EXPECT_EQ(after.warnings[0].kind, control::SensorWarning::Kind::kCleared) << names(after.warnings);
  EXPECT_EQ(after.warnings[0].sensor, 0);
  EXPECT_EQ(rig.cycle().sensorConsistency().status()[0], control::SensorStatus::kOk);
  EXPECT_LE(rig.experimentTime(after.warnings[0].t_s) - restarted_s, 0.05) << "cleared at the first counts that move";
}

TEST(SensorConsistency, AnOffsetRampIsNamedAsDriftWhileTheHealthySensorsStayBelowThreshold) {
  // Joint 3 β (sensor 5) drifts by +0.5°/s up to +1.5° from t = 8 s of the six-joint sequence
  // (joints 1–4 bent to 10°; joints 5 and 6 move at 9 and 11 s while it drifts).
  Rig rig(shipped("six-joint-sequence"));
  const int k = 5;
  rig.run(8.0 - rig.dt());
  const long start = rig.cycles();
  rig.arm().inject(SensorFaultArm::Fault::kOffsetRamp, k, rig.clock() - 1e-6, 0.5, 1.5);
  double healthy = 0;
  const Figures f = runWatchingHealthy(rig, 1e9, k, healthy);
  const control::SensorWarning* w = first(f.warnings, control::SensorWarning::Kind::kDrift, k);
  ASSERT_NE(w, nullptr) << names(f.warnings);
  const double after_s = rig.experimentTime(w->t_s) - start * rig.dt();
  std::printf("[figures] offset ramp joint 3 beta: drift raised %.2f s after the ramp began (residual %+.2f deg); healthy max |filtered| %.3f deg\n",
              after_s, w->residual_deg, healthy);
  EXPECT_LE(after_s, 4.0);
  EXPECT_GT(w->residual_deg, 0.0) << "measured − implied: the sensor reads high";
  EXPECT_EQ(std::string(w->text.data()).rfind("joint 3 \u03b2: drift", 0), 0u) << w->text.data();
  EXPECT_TRUE(others(f.warnings, k).empty()) << names(f.warnings);
  EXPECT_EQ(f.warnings.size(), 1u) << "raised once: " << names(f.warnings);
  EXPECT_LT(healthy, rig.cycle().sensorConsistency().config().drift_threshold_deg)
      << "a healthy sensor's residual while joint 3 β drifts";
  expectObserverBlamesNoContactOrCable(rig.cycle());
}

TEST(SensorConsistency, AGainErrorIsNamedAsDrift) {
  // Joint 1 α (sensor 0) reads 8 % high throughout; the α step (at t = 1 s) then holds it at
  // 10° measured, 9.26° true.
  Rig rig(shipped("single-joint-alpha-step"));
  const int k = 0;
  rig.arm().inject(SensorFaultArm::Fault::kGain, k, 0.0, 0.08);
  double healthy = 0;
  const Figures f = runWatchingHealthy(rig, 1e9, k, healthy);
  const control::SensorWarning* w = first(f.warnings, control::SensorWarning::Kind::kDrift, k);
  ASSERT_NE(w, nullptr) << names(f.warnings);
  std::printf("[figures] gain +8%% joint 1 alpha: drift raised at t = %.2f s (residual %+.2f deg); healthy max |filtered| %.3f deg\n",
              rig.experimentTime(w->t_s), w->residual_deg, healthy);
  EXPECT_GT(w->residual_deg, 0.0);
  EXPECT_TRUE(others(f.warnings, k).empty()) << names(f.warnings);
  // Joint 1 held at 9.3° true, not the reference's 10°, shifts its neighbours' residuals a little.
  EXPECT_LT(healthy, rig.cycle().sensorConsistency().config().drift_threshold_deg);
}

TEST(SensorConsistency, ADriftClearsOnceTheSensorIsBackWithHysteresis) {
  // The same gain error, then healthy again: one drift warning, one clear, nothing in between.
  Rig rig(shipped("single-joint-alpha-step"));
  rig.arm().inject(SensorFaultArm::Fault::kGain, 0, 0.0, 0.08);
  rig.run(3.5);
  ASSERT_EQ(rig.cycle().sensorConsistency().status()[0], control::SensorStatus::kDrift);
  rig.arm().inject(SensorFaultArm::Fault::kNone, 0, 0.0);
  const Figures f = rig.run(1e9);
  ASSERT_EQ(f.warnings.size(), 1u) << names(f.warnings);
  EXPECT_EQ(f.warnings[0].kind, control::SensorWarning::Kind::kCleared);
  EXPECT_EQ(f.warnings[0].sensor, 0);
  EXPECT_EQ(rig.cycle().sensorConsistency().status()[0], control::SensorStatus::kOk);
}

TEST(SensorConsistency, UnderThePapersLawResidualsAreShownButNothingIsJudged) {
  // ε_d is no model of the stretch under the other laws (docs/sensor-consistency.md): the residuals
  // are larger than the threshold, and the monitor must not turn them into warnings.
  Experiment e = shipped("single-joint-alpha-step");
  e.controller.type = model::ControllerType::kPullerFollower;
  Rig rig(e);
  const Figures f = rig.run(1e9);
  printFigures("single-joint-alpha-step, puller-follower", f);
  EXPECT_GT(f.worstFiltered(), rig.cycle().sensorConsistency().config().drift_threshold_deg);
  EXPECT_TRUE(f.warnings.empty()) << names(f.warnings);
}

TEST(SensorConsistency, TheLoopPublishesTheResidualsAndHandsTheWarningOver) {
  // Through ControlLoop (lockstep) as the console gets it: the snapshot carries the implied angles,
  // residuals and statuses, and the warning comes out of takeSensorWarning() once.
  const model::ArmModel& arm = test::defaultArm();
  SensorFaultArm hw(arm);
  ControlCycle cycle(arm, hw);
  ControlLoop loop(arm, cycle, arm.controller.rate_hz);
  std::string err;
  ASSERT_TRUE(cycle.connect(err)) << err;
  ASSERT_TRUE(loop.post(Command::of(Command::Kind::kPretension)));
  for (int n = 0; n < 1000 && cycle.state() != State::kReady; ++n) loop.runLockstep(1);
  ASSERT_EQ(cycle.state(), State::kReady);
  ASSERT_TRUE(loop.post(Command::of(Command::Kind::kStart)));
  loop.runLockstep(100);
  ASSERT_TRUE(loop.updateSnapshot());
  EXPECT_TRUE(loop.snapshot().consistency.valid);
  EXPECT_LT(loop.snapshot().consistency.residual_rad.cwiseAbs().maxCoeff() * kRadToDeg, kHealthyFilteredBoundDeg);
  control::SensorWarning w;
  EXPECT_FALSE(loop.takeSensorWarning(w));
  // Joint 2 α freezes as it is asked to 10°.
  hw.inject(SensorFaultArm::Fault::kStuck, 2, 0.0);
  Command c = Command::of(Command::Kind::kSetTargets);
  c.targets_rad[2] = 10.0 / kRadToDeg;
  ASSERT_TRUE(loop.post(c));
  // Cycle by cycle until the warning comes (the angle loop, blind on joint 2 α, runs away after
  // it: see the stuck test above), at most 50 cycles.
  int n = 0;
  bool got = false;
  for (; n < 50 && !got; ++n) {
    loop.runLockstep(1);
    got = loop.takeSensorWarning(w);
  }
  ASSERT_TRUE(got) << "no warning within 50 cycles";
  EXPECT_EQ(w.kind, control::SensorWarning::Kind::kStuck);
  EXPECT_EQ(w.sensor, 2);
  ASSERT_TRUE(loop.updateSnapshot());
  const ArmSnapshot& s = loop.snapshot();
  EXPECT_EQ(s.state, State::kFault) << "a stuck sensor holds the arm";
  EXPECT_NE(std::string(cycle.lastFault().text.data()).find("joint 2 \u03b1: stuck"), std::string::npos)
      << cycle.lastFault().text.data();
  EXPECT_EQ(s.consistency.status[2], control::SensorStatus::kStuck);
  for (int k = 0; k < arm.angles(); ++k)
    if (k != 2) {
      EXPECT_EQ(s.consistency.status[k], control::SensorStatus::kOk) << "sensor " << k;
    }
  EXPECT_NEAR(s.consistency.implied_rad[2], hw.truth()->angles_rad[2], 0.3 / kRadToDeg) << "q̂ follows the true angle";
  while (loop.takeSensorWarning(w)) ADD_FAILURE() << "more warnings than one: " << w.text.data();
}

}  // namespace
}  // namespace cdhm::runtime
