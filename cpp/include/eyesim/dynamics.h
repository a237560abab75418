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

/// xdot = f(t, x). The globe is an isotropic sphere about its centre, so
/// Euler's equations are I wdot = tau (no gyroscopic term), with w = J(q) u:
/// udot = J^-1 (tau / I - Jdot u). Throws std::domain_error at the
/// mobilizer's singularity (|sup_inf| = 90 deg).
void plantDerivatives(const PlantModel& m, const Controller& c, double t, const double* x, double* xdot,
                      PlantOutputs* out = nullptr);

}  // namespace eyesim
