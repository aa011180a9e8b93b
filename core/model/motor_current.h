#pragma once
// A cable drive's motor current and its cable's force (arm file `motors.current`,
// docs/tension-from-current.md). The motor's torque k_t·I turns the leadscrew through the
// gearhead: without losses a force F needs the current F / c, c = k_t·2π·gear / lead (N per A).
// The losses work against the motion: pulling the cable in (v > 0) the motor supplies the losses,
// I = F / (η·c) + I_f; paying it out the cable drives the screw and supplies them,
// I = η·F / c − I_f (η: gearhead and screw efficiency, I_f: Coulomb friction as current). Below
// kRestSpeedMs the two blend linearly and meet at F / c at rest. That is a model's choice: a real
// screw at rest holds anywhere within its stiction band, which is why the pretension step reads
// the tension while the motors still creep toward it (docs/tension-from-current.md).
// The same functions make the simulated arm's and the emulated drives' current (with the truth's
// spread and noise) and read the tension back on a CAN arm.

#include "core/model/arm_model.h"

namespace cdhm::model {

/// Below this cable speed (m/s) the driving and the driven losses blend (see above).
inline constexpr double kRestSpeedMs = 2e-4;

/// The current (A) that holds or moves cable force `tension_N` at cable speed `velocity_m_s`
/// (positive pulling in), for motor `p` (its k_t, efficiency and friction; noise not added).
double currentForTension(const MotorParams& p, double tension_N, double velocity_m_s);

/// The inverse: the cable force that current `current_A` at `velocity_m_s` carries (may be
/// negative where the current is below the friction: the caller clamps).
double tensionForCurrent(const MotorParams& p, double current_A, double velocity_m_s);

}  // namespace cdhm::model
