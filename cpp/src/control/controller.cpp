#include "eyesim/control/controller.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace eyesim {

void Controller::computeExcitationPartials(const ControlInput& in, ExcitationPartials& out) const {
    // central differences with steps near the cube root of the round-off
    Excitations plus, minus;
    ControlInput p = in;
    const double ht = 1e-6 * std::max(1.0, std::abs(in.time));
    p.time = in.time + ht;
    computeExcitations(p, plus);
    p.time = in.time - ht;
    computeExcitations(p, minus);
    for (int i = 0; i < kNumMuscles; ++i) out.dt[i] = (plus[i] - minus[i]) / (2 * ht);
    p.time = in.time;
    for (int k = 0; k < 3; ++k) {
        const double hq = 1e-6, hu = 1e-6 * std::max(1.0, std::abs(in.u[k]));
        p.q[k] = in.q[k] + hq;
        computeExcitations(p, plus);
        p.q[k] = in.q[k] - hq;
        computeExcitations(p, minus);
        p.q[k] = in.q[k];
        for (int i = 0; i < kNumMuscles; ++i) out.dq(i, k) = (plus[i] - minus[i]) / (2 * hq);
        p.u[k] = in.u[k] + hu;
        computeExcitations(p, plus);
        p.u[k] = in.u[k] - hu;
        computeExcitations(p, minus);
        p.u[k] = in.u[k];
        for (int i = 0; i < kNumMuscles; ++i) out.du(i, k) = (plus[i] - minus[i]) / (2 * hu);
    }
}

ConstantExcitation::ConstantExcitation(const Excitations& e) : e_(e) {
    for (double v : e_)
        if (!std::isfinite(v)) throw std::invalid_argument("constant excitations must be finite");
}

}  // namespace eyesim
