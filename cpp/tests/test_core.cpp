// C++ unit tests of the core pieces, independent of Python (run by ctest).
#include <cmath>
#include <cstdio>
#include <functional>
#include <string>

#include "eyesim/eyesim.h"

namespace {
int failures = 0, checks = 0;
void check(bool ok, const std::string& what) {
    ++checks;
    if (!ok) { ++failures; std::printf("FAIL: %s\n", what.c_str()); }
}
void near(double a, double b, double tol, const std::string& what) {
    check(std::abs(a - b) <= tol, what + " (" + std::to_string(a) + " vs " + std::to_string(b) + ")");
}
}  // namespace

int main() {
    using namespace eyesim;
    const Parameters p = upat();
    validate(p);

    // Curves: anchor values fixed by their definitions.
    const MuscleCurves c = MuscleCurves::build(p.muscles[LR]);
    near(c.active_force_length.value(1.0), 1.0, 1e-12, "fL(1) = 1");
    near(c.force_velocity.value(0.0), 1.0, 1e-12, "fV(0) = 1");
    near(c.passive_force_length.value(1.4), 1.0, 1e-12, "fPE(1 + e1) = 1");
    near(c.passive_force_length.value(0.8), 0.0, 1e-15, "fPE below 1 + e0 = 0");

    // Moment arms = -dL/dq by central differences.
    const SimTK::Vec3 q(0.21, -0.17, 0.06);
    for (int i = 0; i < kNumMuscles; ++i)
        for (int k = 0; k < 3; ++k) {
            SimTK::Vec3 dq(0);
            dq[k] = 1e-6;
            const double fd = -(muscleKinematics(p, i, q + dq).length - muscleKinematics(p, i, q - dq).length) / 2e-6;
            near(muscleKinematics(p, i, q).moment_arms[k], fd, 1e-9, std::string("moment arm ") + muscleName(i));
        }

    // A path that clears the sphere is straight.
    const PathGeometry g = musclePath(SimTK::Vec3(-0.03, 0, 0), SimTK::Vec3(0, 0.02, 0), SimTK::Vec3(0.02, 0.02, 0), 0.012, WrapArc::Geodesic);
    check(!g.wrapping, "clear path does not wrap");
    near(g.length, std::sqrt(0.03 * 0.03 + 0.02 * 0.02) + 0.02, 1e-15, "straight length");

    // Activation dynamics: rise time constant at a = 0 is tau_a / 2.
    near(activationRate(p.muscles[0], 0.0, 1.0), 1.0 / (0.5 * 0.005), 1e-9, "activation rate at a = 0");
    near(activationRate(p.muscles[0], 0.5, 2.0), activationRate(p.muscles[0], 0.5, 1.0), 0, "excitation clamped");

    // A zero target stays at rest: the plant at equilibrium under zero excitation.
    auto ctrl = std::make_shared<FixationController>(0.0, 0.0, SimTK::convertDegreesToRadians(600.0), 0.5);
    SimulationOptions o;
    o.duration = 0.2;
    const SimulationResult r = simulate(p, ctrl, o);
    check(r.failure.empty(), "simulation succeeds");
    double worst = 0;
    for (double v : r.q) worst = std::max(worst, std::abs(v));
    check(worst < 1e-4, "zero target stays near primary position: " + std::to_string(worst));

    // Bad parameters are refused with an exception, not an abort.
    Parameters bad = p;
    bad.muscles[2].optimal_fiber_length = -1;
    bool threw = false;
    try { validate(bad); } catch (const std::invalid_argument&) { threw = true; }
    check(threw, "invalid parameters throw");

    std::printf("%d passed, %d failed\n", checks - failures, failures);
    return failures == 0 ? 0 : 1;
}
