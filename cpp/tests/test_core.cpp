// C++ unit tests of the core pieces, independent of Python (run by ctest, one
// ctest entry per group: `eyesim_tests GROUP`).
#include <cmath>
#include <cstdio>
#include <cstring>
#include <functional>
#include <map>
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
using namespace eyesim;
using SimTK::Vec3;

void curves() {
    const MuscleCurves c = MuscleCurves::build(upat().muscles[LR]);
    near(c.active_force_length.value(1.0), 1.0, 1e-12, "fL(1) = 1");
    near(c.active_force_length.value(0.5), 0.0, 0, "fL below its domain = minimum");
    near(c.force_velocity.value(0.0), 1.0, 1e-12, "fV(0) = 1");
    near(c.force_velocity.value(1.0), 1.4, 1e-12, "fV(1) = eccentric multiplier");
    near(c.passive_force_length.value(1.4), 1.0, 1e-12, "fPE(1 + e1) = 1");
    near(c.passive_force_length.value(0.8), 0.0, 1e-15, "fPE below 1 + e0 = 0");
    for (double x = 0.6; x < 1.7; x += 0.013) {  // slopes by central differences
        const double h = 1e-6;
        near(c.passive_force_length.derivative(x, 1),
             (c.passive_force_length.value(x + h) - c.passive_force_length.value(x - h)) / (2 * h), 1e-6, "fPE slope");
        near(c.active_force_length.derivative(x, 1),
             (c.active_force_length.value(x + h) - c.active_force_length.value(x - h)) / (2 * h), 1e-6, "fL slope");
    }
}

void paths() {
    const Parameters p = upat();
    const Vec3 q(0.21, -0.17, 0.06);
    for (int i = 0; i < kNumMuscles; ++i)
        for (int k = 0; k < 3; ++k) {
            Vec3 dq(0);
            dq[k] = 1e-6;
            const double fd = -(muscleKinematics(p, i, q + dq).length - muscleKinematics(p, i, q - dq).length) / 2e-6;
            near(muscleKinematics(p, i, q).moment_arms[k], fd, 1e-9, std::string("moment arm ") + muscleName(i));
        }
    const PathGeometry g = musclePath(Vec3(-0.03, 0, 0), Vec3(0, 0.02, 0), Vec3(0.02, 0.02, 0), 0.012, WrapArc::Geodesic);
    check(!g.wrapping, "a path that clears the sphere does not wrap");
    near(g.length, std::sqrt(0.03 * 0.03 + 0.02 * 0.02) + 0.02, 1e-15, "straight length");
    // a half-turn around the sphere: two tangents and a half circle minus the cone angles
    const double r = 0.012, d = 0.02;
    const PathGeometry w = musclePath(Vec3(-0.05, 0, 0), Vec3(0, d, 0), Vec3(0, -d, 0), r, WrapArc::Geodesic);
    const double a = std::acos(r / d);
    near(w.geodesic_length, std::hypot(0.05, d) + 2 * std::sqrt(d * d - r * r) + r * (SimTK::Pi - 2 * a), 1e-15,
         "antipodal wrap");
    // chord 2 r sin(0.25) = 5.94 mm: five chords
    near(arcLength(r, 0.5, WrapArc::OpenSimChords), 5 * 2 * r * std::sin(0.5 / 10), 1e-15, "chord rule N = floor(chord / 1 mm)");
}

void muscles() {
    const Parameters p = upat();
    near(activationRate(p.muscles[0], 0.0, 1.0), 1.0 / (0.5 * 0.005), 1e-9, "activation rate at a = 0");
    near(activationRate(p.muscles[0], 0.5, 2.0), activationRate(p.muscles[0], 0.5, 1.0), 0, "excitation clamped above");
    near(activationRate(p.muscles[0], 0.5, -1.0), activationRate(p.muscles[0], 0.5, 0.0), 0, "excitation clamped below");
    near(activationRate(p.muscles[0], 1.0, 0.0), -1.0 * (0.5 + 1.5) / 0.005, 1e-9, "deactivation rate at a = 1");
    const MuscleCurves c = MuscleCurves::build(p.muscles[MR]);
    const FiberState f = fiberState(p.muscles[MR], c, 0.0038 + 0.04084, 0.0, 0.5);
    near(f.tension, 1.574 * (0.5 + c.passive_force_length.value(1.0)), 1e-12, "isometric tension at optimal length");
    near(tissueTorque(p.tissue, 0.2, -1.0), -2.225e-3 * 0.2 - 34.53e-3 * 0.008 + 2e-3, 1e-15, "tissue torque");
}

// The EyePlant on Simbody and the closed-form plant give the same derivatives.
void dynamics() {
    const Parameters p = upat();
    auto ctrl = std::make_shared<FixationController>(-0.2, 0.1, 10.0, 0.0);
    SimTK::MultibodySystem system;
    SimTK::SimbodyMatterSubsystem matter(system);
    SimTK::GeneralForceSubsystem forces(system);
    EyePlant eye(matter, forces, matter.Ground(), SimTK::Transform(), p);
    eye.setController(ctrl);
    SimTK::State s = system.realizeTopology();
    const double x[kStateSize] = {0.15, -0.1, 0.05, 2.0, -1.0, 0.5, 0.1, 0.3, 0.2, 0.05, 0.4, 0.01};
    eye.setCoordinates(s, Vec3(x[0], x[1], x[2]));
    eye.setSpeeds(s, Vec3(x[3], x[4], x[5]));
    for (int i = 0; i < kNumMuscles; ++i) eye.setActivation(s, i, x[6 + i]);
    s.setTime(0.01);
    system.realize(s, SimTK::Stage::Acceleration);
    double xd[kStateSize];
    plantDerivatives(PlantModel(p), *ctrl, 0.01, x, xd);
    for (int k = 0; k < 3; ++k)
        near(eye.globe().getOneUDot(s, k), xd[3 + k], 1e-9 * (1 + std::abs(xd[3 + k])), "udot: Simbody = closed form");
    for (int i = 0; i < kNumMuscles; ++i)
        near(forces.getZDot(s)[i], xd[6 + i], 1e-9, "activation rate: Simbody = closed form");
}

// On a moving head the element's forces sum to zero and the path only sees
// the relative rotation.
void embedding() {
    SimTK::MultibodySystem system;
    SimTK::SimbodyMatterSubsystem matter(system);
    SimTK::GeneralForceSubsystem forces(system);
    SimTK::Body::Rigid headBody(SimTK::MassProperties(4.0, Vec3(0), SimTK::UnitInertia(0.02)));
    SimTK::MobilizedBody::Ball head(matter.Ground(), SimTK::Transform(), headBody, SimTK::Transform());
    EyePlant eye(matter, forces, head, SimTK::Transform(Vec3(0.07, 0.05, 0.03)), upat());
    SimTK::State s = system.realizeTopology();
    head.setQToFitRotation(s, SimTK::Rotation(0.4, Vec3(0.3, 1, 0.2)));
    head.setUToFitAngularVelocity(s, Vec3(1, -2, 0.5));
    eye.setCoordinates(s, Vec3(0.1, -0.2, 0.05));
    for (int i = 0; i < kNumMuscles; ++i) eye.setActivation(s, i, 0.3);
    system.realize(s, SimTK::Stage::Dynamics);
    near(eye.pathLength(s, LR), muscleKinematics(upat(), LR, Vec3(0.1, -0.2, 0.05)).length, 1e-15,
         "length depends on the eye-in-head rotation only");
    near(eye.lengtheningSpeed(s, SR), 0.0, 1e-15, "a still eye in a turning head does not stretch its muscles");
}

void simulation() {
    auto ctrl = std::make_shared<FixationController>(0.0, 0.0, SimTK::convertDegreesToRadians(600.0), 0.5);
    SimulationOptions o;
    o.duration = 0.2;
    for (const char* integ : {"rk-merson", "dopri5"}) {
        o.integrator = integ;
        const SimulationResult r = simulate(upat(), ctrl, o);
        check(r.failure.empty(), std::string("simulation succeeds: ") + integ);
        double worst = 0;
        for (double v : r.q) worst = std::max(worst, std::abs(v));
        check(worst < 1e-4, std::string("zero target stays near primary position: ") + integ);
        near(r.time[1], 1e-3, 1e-15, "first output at one output step");
    }
    Parameters bad = upat();
    bad.muscles[2].optimal_fiber_length = -1;
    bool threw = false;
    try { validate(bad); } catch (const std::invalid_argument&) { threw = true; }
    check(threw, "invalid parameters throw");
    const StaticFixation f = staticFixation(upat(), Vec3(0.15, 0.05, 0));
    check(f.residual.norm() < 1e-12, "static fixation balances");
}
}  // namespace

int main(int argc, char** argv) {
    const std::map<std::string, std::function<void()>> groups = {
        {"curves", curves}, {"paths", paths}, {"muscles", muscles}, {"dynamics", dynamics},
        {"embedding", embedding}, {"simulation", simulation}};
    for (const auto& [name, fn] : groups)
        if (argc < 2 || name == argv[1]) fn();
    std::printf("%d passed, %d failed\n", checks - failures, failures);
    return failures == 0 ? 0 : 1;
}
