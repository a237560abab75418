#include "eyesim/muscle.h"

#include <algorithm>
#include <cmath>

namespace eyesim {

MuscleCurves MuscleCurves::build(const MuscleParameters& p) {
    return {activeForceLengthCurve(p.active_force_length),
            passiveForceLengthCurve(p.passive_force_length), forceVelocityCurve(p.force_velocity)};
}

FiberState fiberState(const MuscleParameters& p, const MuscleCurves& c, double path_length,
                      double lengthening_speed, double activation) {
    // as OpenSim's clampActivation: the integrator may overshoot 0 or 1 by its error
    activation = std::min(1.0, std::max(0.0, activation));
    FiberState s;
    s.fiber_length = path_length - p.tendon_slack_length;
    s.fiber_velocity = lengthening_speed;
    s.norm_fiber_length = s.fiber_length / p.optimal_fiber_length;
    s.norm_fiber_velocity =
        s.fiber_velocity / (p.optimal_fiber_length * p.max_contraction_velocity);
    s.active_force_length = c.active_force_length.value(s.norm_fiber_length);
    s.passive_force_length = c.passive_force_length.value(s.norm_fiber_length);
    s.force_velocity = c.force_velocity.value(s.norm_fiber_velocity);
    s.active_force =
        p.max_isometric_force * activation * s.active_force_length * s.force_velocity;
    s.passive_force = p.max_isometric_force * s.passive_force_length;
    s.tension = s.active_force + s.passive_force;
    return s;
}

double clampExcitation(double u) { return std::min(1.0, std::max(0.0, u)); }

double activationRate(const MuscleParameters& p, double a, double u) {
    u = clampExcitation(u);
    const double tau = (u > a) ? p.activation_time_constant * (0.5 + 1.5 * a)
                               : p.deactivation_time_constant / (0.5 + 1.5 * a);
    return (u - a) / tau;
}

}  // namespace eyesim
