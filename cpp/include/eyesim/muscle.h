// Millard (2013) equilibrium muscle with a rigid tendon, zero pennation and no
// fiber damping, and OpenSim's first-order activation dynamics.
#pragma once

#include "eyesim/curves.h"
#include "eyesim/parameters.h"

namespace eyesim {

/// The three curves of one muscle, built once from its parameters.
struct MuscleCurves {
    SmoothSegmentedCurve active_force_length;
    SmoothSegmentedCurve passive_force_length;
    SmoothSegmentedCurve force_velocity;
    static MuscleCurves build(const MuscleParameters& p);
};

struct FiberState {
    double fiber_length = 0;     ///< m (path length - tendon slack length)
    double fiber_velocity = 0;   ///< m/s (= lengthening speed of the path)
    double norm_fiber_length = 0;
    double norm_fiber_velocity = 0;  ///< in units of vmax (max_contraction_velocity * optimal length)
    double active_force_length = 0;
    double passive_force_length = 0;
    double force_velocity = 0;
    double active_force = 0;     ///< N
    double passive_force = 0;    ///< N
    double tension = 0;          ///< N, active + passive
};

/// Fiber state and tension of a muscle from its path and activation (clamped
/// to [0, 1] first, as OpenSim does: an integrator can overshoot by its error).
FiberState fiberState(const MuscleParameters& p, const MuscleCurves& c, double path_length,
                      double lengthening_speed, double activation);

/// Excitation as the muscle sees it: clamped to the physiological [0, 1].
double clampExcitation(double u);

/// da/dt = (u - a) / tau, tau = tau_a (0.5 + 1.5 a) when u > a, else tau_d / (0.5 + 1.5 a);
/// u is clamped to [0, 1] first.
double activationRate(const MuscleParameters& p, double activation, double excitation);

}  // namespace eyesim
