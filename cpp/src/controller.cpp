#include "eyesim/controller.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>


namespace eyesim {

namespace {
void checkGains(const PDGains& g) {
    const double gs[6] = {g.kp_horizontal, g.kd_horizontal, g.kp_vertical, g.kd_vertical, g.kp_torsion, g.kd_torsion};
    for (double x : gs)
        if (!(std::isfinite(x) && x >= 0)) throw std::invalid_argument("controller gains must be finite and >= 0");
}
}  // namespace

void SigmoidStep::evaluate(double t, double& theta, double& thetadot) const {
    if (amplitude == 0) { theta = thetadot = 0; return; }
    // b overflows for a tiny amplitude: then the step is instant, not NaN
    const double b = 2 * velocity / std::abs(amplitude);
    const double th = (t == onset) ? 0.0 : std::tanh(b * (t - onset));
    theta = 0.5 * amplitude * (th + 1);
    thetadot = std::copysign(velocity, amplitude) * (1 - th * th);  // = a b / 2 (1 - th^2)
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
    checkGains(gains);
    horizontal_ = {horizontal, velocity, onset};
    vertical_ = {vertical, velocity, onset};
}

bool FixationController::desired(double t, SimTK::Vec3& q, SimTK::Vec3& qdot) const {
    horizontal_.evaluate(t, q[0], qdot[0]);
    vertical_.evaluate(t, q[1], qdot[1]);
    q[2] = qdot[2] = 0;
    return true;
}

void FixationController::computeExcitations(const ControlInput& in, Excitations& out) const {
    SimTK::Vec3 dq, du;
    desired(in.time, dq, du);
    pdExcitations(gains_, dq, du, in.q, in.u, out);
}

GazePlan::GazePlan(std::vector<Fixation> fixations, double velocity, const PDGains& gains) : gains_(gains) {
    checkGains(gains);
    if (fixations.empty()) throw std::invalid_argument("a gaze plan needs at least one fixation");
    if (!(std::isfinite(velocity) && velocity > 0)) throw std::invalid_argument("saccade velocity must be finite and > 0");
    double h = 0, v = 0, last = -std::numeric_limits<double>::infinity();
    for (const Fixation& f : fixations) {
        if (!(std::isfinite(f.onset) && std::isfinite(f.horizontal) && std::isfinite(f.vertical)))
            throw std::invalid_argument("gaze plan entries must be finite");
        if (!(f.onset > last)) throw std::invalid_argument("gaze plan onsets must be strictly increasing");
        last = f.onset;
        horizontal_.push_back({f.horizontal - h, velocity, f.onset});
        vertical_.push_back({f.vertical - v, velocity, f.onset});
        h = f.horizontal;
        v = f.vertical;
    }
}

bool GazePlan::desired(double t, SimTK::Vec3& q, SimTK::Vec3& qdot) const {
    q = qdot = SimTK::Vec3(0);
    for (std::size_t k = 0; k < horizontal_.size(); ++k) {
        double a, ad;
        horizontal_[k].evaluate(t, a, ad);
        q[0] += a; qdot[0] += ad;
        vertical_[k].evaluate(t, a, ad);
        q[1] += a; qdot[1] += ad;
    }
    return true;
}

void GazePlan::computeExcitations(const ControlInput& in, Excitations& out) const {
    SimTK::Vec3 dq, du;
    desired(in.time, dq, du);
    pdExcitations(gains_, dq, du, in.q, in.u, out);
}

PrescribedExcitation::PrescribedExcitation(std::vector<double> time, std::vector<double> values)
    : time_(std::move(time)), values_(std::move(values)) {
    if (time_.empty()) throw std::invalid_argument("excitation table needs at least one row");
    if (values_.size() != time_.size() * kNumMuscles)
        throw std::invalid_argument("excitation table must have shape (len(time), 6)");
    for (std::size_t j = 0; j < time_.size(); ++j) {
        if (!std::isfinite(time_[j])) throw std::invalid_argument("excitation table times must be finite");
        if (j > 0 && !(time_[j] > time_[j - 1])) throw std::invalid_argument("excitation table times must be strictly increasing");
    }
    for (double v : values_)
        if (!std::isfinite(v)) throw std::invalid_argument("excitation table values must be finite");
}

void PrescribedExcitation::at(double t, Excitations& out) const {
    const std::size_t n = time_.size();
    std::size_t j0 = 0, j1 = 0;
    double w = 0;
    if (t <= time_.front()) {
        j0 = j1 = 0;
    } else if (t >= time_.back()) {
        j0 = j1 = n - 1;
    } else {
        j1 = static_cast<std::size_t>(std::upper_bound(time_.begin(), time_.end(), t) - time_.begin());
        j0 = j1 - 1;
        w = (t - time_[j0]) / (time_[j1] - time_[j0]);
    }
    for (int i = 0; i < kNumMuscles; ++i)
        out[i] = (1 - w) * values_[j0 * kNumMuscles + i] + w * values_[j1 * kNumMuscles + i];
}

void PrescribedExcitation::computeExcitations(const ControlInput& in, Excitations& out) const {
    at(in.time, out);
}

}  // namespace eyesim
