#include "eyesim/controller.h"

#include <cmath>
#include <stdexcept>

#include "eyesim/plant.h"

namespace eyesim {

void SigmoidStep::evaluate(double t, double& theta, double& thetadot) const {
    if (amplitude == 0) { theta = thetadot = 0; return; }
    const double b = 2 * velocity / std::abs(amplitude);
    const double th = std::tanh(b * (t - onset));
    theta = 0.5 * amplitude * (th + 1);
    thetadot = 0.5 * amplitude * b * (1 - th * th);
}

void splitExcitations(const SimTK::Vec3& e, Excitations& out) {
    out = {0, 0, 0, 0, 0, 0};
    (e[0] < 0 ? out[LR] : out[MR]) = std::abs(e[0]);
    (e[1] > 0 ? out[SR] : out[IR]) = std::abs(e[1]);
    (e[2] < 0 ? out[SO] : out[IO]) = std::abs(e[2]);
}

void pdExcitations(const PDGains& g, const SimTK::Vec3& dq, const SimTK::Vec3& du,
                   const SimTK::Vec3& q, const SimTK::Vec3& u, Excitations& out) {
    const SimTK::Vec3 e(g.kp_horizontal * (dq[0] - q[0]) + g.kd_horizontal * (du[0] - u[0]),
                        g.kp_vertical * (dq[1] - q[1]) + g.kd_vertical * (du[1] - u[1]),
                        g.kp_torsion * (dq[2] - q[2]) + g.kd_torsion * (du[2] - u[2]));
    splitExcitations(e, out);
}

FixationController::FixationController(double horizontal, double vertical, double velocity,
                                       double onset, const PDGains& gains)
    : gains_(gains) {
    if (!(std::isfinite(horizontal) && std::isfinite(vertical)))
        throw std::invalid_argument("fixation targets must be finite");
    if (!(std::isfinite(velocity) && velocity > 0)) throw std::invalid_argument("saccade velocity must be finite and > 0");
    if (!std::isfinite(onset)) throw std::invalid_argument("saccade onset must be finite");
    const double gs[6] = {gains.kp_horizontal, gains.kd_horizontal, gains.kp_vertical,
                          gains.kd_vertical, gains.kp_torsion, gains.kd_torsion};
    for (double x : gs)
        if (!(std::isfinite(x) && x >= 0)) throw std::invalid_argument("controller gains must be finite and >= 0");
    horizontal_ = {horizontal, velocity, onset};
    vertical_ = {vertical, velocity, onset};
}

bool FixationController::desired(double t, SimTK::Vec3& q, SimTK::Vec3& qdot) const {
    horizontal_.evaluate(t, q[0], qdot[0]);
    vertical_.evaluate(t, q[1], qdot[1]);
    q[2] = qdot[2] = 0;
    return true;
}

void FixationController::computeExcitations(const SimTK::State& s, const EyePlant& eye,
                                            Excitations& out) const {
    SimTK::Vec3 dq, du;
    desired(s.getTime(), dq, du);
    pdExcitations(gains_, dq, du, eye.coordinates(s), eye.speeds(s), out);
}

}  // namespace eyesim
