#include "eyesim/engines/closed_form.h"

#include <cmath>
#include <stdexcept>

namespace eyesim {

ClosedFormEngine::ClosedFormEngine(EyeModelPtr model, std::shared_ptr<const Controller> controller)
    : EyeEngine(std::move(model), std::move(controller)) {
    if (controller_->needsSimbodyState())
        throw std::invalid_argument(
            "this controller reads the Simbody state, which the closed_form engine does not have; use engine='simbody'");
}

void ClosedFormEngine::excitations(double t, const double* x, Excitations& e, ControlInput& in) const {
    in.time = t;
    in.q = SimTK::Vec3(x[kQ], x[kQ + 1], x[kQ + 2]);
    in.u = SimTK::Vec3(x[kU], x[kU + 1], x[kU + 2]);
    controller_->computeExcitations(in, e);
}

void ClosedFormEngine::derivatives(double t, const double* x, double* xdot) {
    checkSingularity(x[kQ + 1], t);
    ControlInput in;
    Excitations e;
    excitations(t, x, e, in);
    evaluateDynamics(*model_, x, e, data_, xdot);
}

void ClosedFormEngine::jacobian(double t, const double* x, double* dfdx, double* dfdt) {
    double f[kStateSize];
    linearize(t, x, f, dfdx, dfdt);
}

void ClosedFormEngine::linearize(double t, const double* x, double* f, double* dfdx, double* dfdt) {
    checkSingularity(x[kQ + 1], t);
    ControlInput in;
    Excitations e;
    excitations(t, x, e, in);
    ExcitationPartials de;
    controller_->computeExcitationPartials(in, de);
    evaluateJacobian(*model_, x, e, de, data_, f, dfdx, dfdt);
}

void ClosedFormEngine::initialState(double t0, const SimTK::Vec3& q0, const SimTK::Vec3& u0,
                                    const std::array<double, kNumMuscles>& activation, double* x) {
    for (int k = 0; k < 3; ++k) {
        x[kQ + k] = q0[k];
        x[kU + k] = u0[k];
    }
    ControlInput in;
    Excitations e;
    excitations(t0, x, e, in);
    for (int i = 0; i < kNumMuscles; ++i) {
        if (!std::isfinite(e[i])) throw std::runtime_error("the controller returned a non-finite excitation");
        x[kActivation + i] = std::isnan(activation[i]) ? clampExcitation(e[i]) : activation[i];
    }
}

void ClosedFormEngine::sample(double t, const double* x, EyeSample& out) {
    ControlInput in;
    Excitations e;
    excitations(t, x, e, in);
    fillSample(x, e, out);
    desired(t, out);
}

}  // namespace eyesim
