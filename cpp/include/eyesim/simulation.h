// Forward dynamics of an eye plant alone (head fixed), recorded at a fixed
// output step: the entry point the Python layer and the CLI use.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "eyesim/controller.h"
#include "eyesim/parameters.h"

namespace eyesim {

struct SimulationOptions {
    double duration = 1.0;      ///< s
    double output_step = 1e-3;  ///< s; outputs at exact multiples
    double accuracy = 1e-6;     ///< integrator relative accuracy
    /// rk-merson, rk3, rk-feldberg, cpodes: Simbody's integrators on the EyePlant;
    /// dopri5: the standalone closed-form plant with Dormand-Prince 5(4).
    std::string integrator = "rk-merson";
    SimTK::Vec3 initial_q{0.0};  ///< rad
    SimTK::Vec3 initial_u{0.0};  ///< rad/s
    /// Initial activations; NaN entries take the equilibrium a = clamp(u(0)).
    std::array<double, kNumMuscles> initial_activation = {NAN, NAN, NAN, NAN, NAN, NAN};
};

/// Samples row-major: q[n * 3 + k], force[n * 6 + i].
struct SimulationResult {
    std::vector<double> time;
    std::vector<double> q, u, tissue_torque, desired_q, desired_u;
    std::vector<double> activation, excitation, force, fiber_length, fiber_velocity, path_length;
    bool has_desired = false;
    long steps = 0;           ///< integrator steps taken
    long step_attempts = 0;
    long rhs_evaluations = 0;  ///< realizations of the right-hand side
    std::string failure;       ///< empty on success; otherwise why the run stopped early
};

/// Throws std::invalid_argument for bad options or parameters.
void validate(const SimulationOptions& o);

/// Integrates; on an integrator failure returns what was recorded so far with
/// `failure` set. The controller is evaluated continuously.
SimulationResult simulate(const Parameters& p, std::shared_ptr<const Controller> controller,
                          const SimulationOptions& options);

}  // namespace eyesim

namespace eyesim {

/// The muscles of a plant at one state, evaluated through the Simbody force
/// element (not the kinematics functions): tensions (N), the generalized
/// forces (N m) each muscle applies to the three coordinates, and lengthening
/// speeds (m/s).
struct MuscleEvaluation {
    std::array<double, kNumMuscles> tension{};
    std::array<SimTK::Vec3, kNumMuscles> generalized_force;
    std::array<double, kNumMuscles> lengthening_speed{};
};
MuscleEvaluation evaluateMuscles(const Parameters& p, const SimTK::Vec3& q, const SimTK::Vec3& u,
                                 const std::array<double, kNumMuscles>& activation);

}  // namespace eyesim
