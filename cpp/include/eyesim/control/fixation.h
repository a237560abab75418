// The released model's fixation controller and its sequence form: a sigmoid
// saccade of the desired gaze tracked by a PD law per axis, the sign of the
// error picking one muscle of each pair.
#pragma once

#include <vector>

#include "eyesim/control/controller.h"

namespace eyesim {

/// Gains of the per-axis PD law e = kp (theta_d - q) + kd (thetadot_d - qdot):
/// kp in excitation per rad, kd in excitation per rad/s.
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
    /// theta, its rate and its acceleration at t.
    void evaluate(double t, double& theta, double& thetadot, double& thetaddot) const;
};

/// Maps the PD error of each axis to one muscle of its pair: horizontal e < 0
/// -> LR, e > 0 -> MR; vertical e > 0 -> SR, e < 0 -> IR; torsion e < 0 -> SO,
/// e > 0 -> IO; the other muscle of the pair gets 0.
void splitExcitations(const SimTK::Vec3& error, Excitations& out);

/// Excitations from the PD law tracking `desired` at state (q, qdot).
void pdExcitations(const PDGains& g, const SimTK::Vec3& desired_q, const SimTK::Vec3& desired_u,
                   const SimTK::Vec3& q, const SimTK::Vec3& u, Excitations& out);

/// A controller that tracks a desired gaze trajectory with the PD law.
class PDTracker : public Controller {
public:
    explicit PDTracker(const PDGains& gains);
    void computeExcitations(const ControlInput& in, Excitations& out) const override;
    void computeExcitationPartials(const ControlInput& in, ExcitationPartials& out) const override;
    bool desired(double t, SimTK::Vec3& q, SimTK::Vec3& qdot) const override;
    const PDGains& gains() const { return gains_; }

protected:
    /// The desired q, qdot and qddot at t.
    virtual void trajectory(double t, SimTK::Vec3& q, SimTK::Vec3& qd, SimTK::Vec3& qdd) const = 0;

private:
    PDGains gains_;
};

/// The released model's FixationController: a sigmoid saccade to a target
/// (horizontal = add_abd, vertical = sup_inf, torsion held at 0), tracked by PD.
class FixationController : public PDTracker {
public:
    FixationController(double horizontal, double vertical, double velocity, double onset,
                       const PDGains& gains = PDGains());

protected:
    void trajectory(double t, SimTK::Vec3& q, SimTK::Vec3& qd, SimTK::Vec3& qdd) const override;

private:
    SigmoidStep horizontal_, vertical_;
};

/// A sequence of fixations: the desired gaze is the sum of sigmoid steps
/// between successive targets (each at its onset, all at one velocity),
/// tracked by the same PD law as FixationController.
class GazePlan : public PDTracker {
public:
    struct Fixation {
        double onset;       ///< s
        double horizontal;  ///< rad (add_abd)
        double vertical;    ///< rad (sup_inf)
    };
    GazePlan(std::vector<Fixation> fixations, double velocity, const PDGains& gains = PDGains());

protected:
    void trajectory(double t, SimTK::Vec3& q, SimTK::Vec3& qd, SimTK::Vec3& qdd) const override;

private:
    std::vector<SigmoidStep> horizontal_, vertical_;
};

}  // namespace eyesim
