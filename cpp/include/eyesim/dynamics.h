// The plant's equations of motion written out for a standalone globe (head
// fixed): the same physics as EyePlant on Simbody (tests hold the two
// together), in closed form so that one evaluation costs about a microsecond.
//
// State x (12): q (3, rad), u = qdot (3, rad/s), activations (6).
#pragma once

#include <array>

#include "eyesim/controller.h"
#include "eyesim/geodesic.h"
#include "eyesim/muscle.h"
#include "eyesim/parameters.h"

namespace eyesim {

constexpr int kStateSize = 12;

/// Parameters with everything derived from them built once (curves, inertia).
struct PlantModel {
    explicit PlantModel(const Parameters& p);
    Parameters parameters;
    std::array<MuscleCurves, kNumMuscles> curves;
    std::array<PathConstants, kNumMuscles> paths;
    double inertia;  ///< kg m^2, isotropic
};

/// What one evaluation computes besides the derivatives.
struct PlantOutputs {
    Excitations excitation{};  ///< after clamping to [0, 1]
    std::array<FiberState, kNumMuscles> fiber{};
    std::array<double, kNumMuscles> path_length{};
    SimTK::Vec3 tissue_torque{0.0};  ///< N m on each coordinate
};

/// |sup_inf| (rad) beyond which both paths refuse to go on: 89 deg, 1 deg short
/// of the three-angle mobilizer's singularity (gimbal lock).
constexpr double kSingularSupInf = 89.0 * 3.14159265358979323846 / 180.0;
/// Throws std::domain_error naming the angle and time once |sup_inf| >= kSingularSupInf.
void checkSingularity(double sup_inf, double t);

/// xdot = f(t, x). The globe is an isotropic sphere about its centre, so
/// Euler's equations are I wdot = tau (no gyroscopic term), with w = J(q) u:
/// udot = J^-1 (tau / I - Jdot u). Throws std::domain_error at the
/// mobilizer's singularity (see checkSingularity).
void plantDerivatives(const PlantModel& m, const Controller& c, double t, const double* x, double* xdot,
                      PlantOutputs* out = nullptr);

}  // namespace eyesim
