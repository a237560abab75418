// Excitation sources for the six muscles. A controller is evaluated inside
// every integrator stage (it is part of the continuous right-hand side).
#pragma once

#include <array>
#include <vector>

#include <SimTKcommon.h>

#include "eyesim/parameters.h"

namespace eyesim {

class EyePlant;

using Excitations = std::array<double, kNumMuscles>;

/// What a controller sees: time and the globe's coordinates and speeds, and,
/// when the plant runs inside a Simbody system, that system's state and the
/// plant (for sensors elsewhere in a larger model, e.g. a head's velocity).
struct ControlInput {
    double time = 0;
    SimTK::Vec3 q{0.0};  ///< rad (add_abd, sup_inf, inc_exc)
    SimTK::Vec3 u{0.0};  ///< rad/s
    const SimTK::State* state = nullptr;  ///< null on the standalone fast path
    const EyePlant* eye = nullptr;
};

class Controller {
public:
    virtual ~Controller() = default;
    /// The six excitations (LR, MR, SR, IR, SO, IO). Values outside [0, 1] are
    /// clamped by the muscles.
    virtual void computeExcitations(const ControlInput& in, Excitations& out) const = 0;
    /// The gaze the controller is tracking at time t (rad, rad/s), if any.
    virtual bool desired(double /*t*/, SimTK::Vec3& /*q*/, SimTK::Vec3& /*qdot*/) const {
        return false;
    }
};

/// The same excitations at all times.
class ConstantExcitation : public Controller {
public:
    explicit ConstantExcitation(const Excitations& e) : e_(e) {}
    void computeExcitations(const ControlInput&, Excitations& out) const override { out = e_; }

private:
    Excitations e_;
};

}  // namespace eyesim

namespace eyesim {

/// Gains of the per-axis PD law e = kp (theta_d - q) + kd (thetadot_d - qdot).
struct PDGains {
    double kp_horizontal = 50, kd_horizontal = 1.5;
    double kp_vertical = 50, kd_vertical = 1.5;
    double kp_torsion = 100, kd_torsion = 0.5;
};

/// A smooth step of the desired angle: theta(t) = a/2 (tanh(b (t - t0)) + 1),
/// b = 2 velocity / |a| (a zero step is identically 0).
struct SigmoidStep {
    double amplitude = 0;  ///< rad
    double velocity = 0;   ///< rad/s, > 0
    double onset = 0;      ///< s
    void evaluate(double t, double& theta, double& thetadot) const;
};

/// Maps the PD error of each axis to one muscle of its pair: horizontal e < 0
/// -> LR, e > 0 -> MR; vertical e > 0 -> SR, e < 0 -> IR; torsion e < 0 -> SO,
/// e > 0 -> IO; the other muscle of the pair gets 0.
void splitExcitations(const SimTK::Vec3& error, Excitations& out);

/// The released model's FixationController: a sigmoid saccade to a target
/// (horizontal = add_abd, vertical = sup_inf, torsion held at 0), tracked by PD.
class FixationController : public Controller {
public:
    FixationController(double horizontal, double vertical, double velocity, double onset,
                       const PDGains& gains = PDGains());
    void computeExcitations(const ControlInput& in, Excitations& out) const override;
    bool desired(double t, SimTK::Vec3& q, SimTK::Vec3& qdot) const override;
    const PDGains& gains() const { return gains_; }

private:
    SigmoidStep horizontal_, vertical_;
    PDGains gains_;
};

/// A sequence of fixations: the desired gaze is the sum of sigmoid steps
/// between successive targets (each at its onset, all at one velocity),
/// tracked by the same PD law as FixationController.
class GazePlan : public Controller {
public:
    struct Fixation {
        double onset;       ///< s
        double horizontal;  ///< rad (add_abd)
        double vertical;    ///< rad (sup_inf)
    };
    GazePlan(std::vector<Fixation> fixations, double velocity, const PDGains& gains = PDGains());
    void computeExcitations(const ControlInput& in, Excitations& out) const override;
    bool desired(double t, SimTK::Vec3& q, SimTK::Vec3& qdot) const override;

private:
    std::vector<SigmoidStep> horizontal_, vertical_;
    PDGains gains_;
};

/// Excitations from a table, linearly interpolated in time (OpenSim's
/// PiecewiseLinearFunction) and held constant outside it.
class PrescribedExcitation : public Controller {
public:
    /// time strictly increasing; values row-major (time.size() x 6).
    PrescribedExcitation(std::vector<double> time, std::vector<double> values);
    void computeExcitations(const ControlInput& in, Excitations& out) const override;
    void at(double t, Excitations& out) const;

private:
    std::vector<double> time_, values_;
};

/// Excitations from the PD law tracking `desired` at state (q, qdot).
void pdExcitations(const PDGains& g, const SimTK::Vec3& desired_q, const SimTK::Vec3& desired_u,
                   const SimTK::Vec3& q, const SimTK::Vec3& u, Excitations& out);

}  // namespace eyesim
