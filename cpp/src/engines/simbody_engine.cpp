#include "eyesim/engines/simbody_engine.h"

#include <cmath>

namespace eyesim {

using namespace SimTK;

SimbodyEngine::SimbodyEngine(EyeModelPtr model, std::shared_ptr<const Controller> controller)
    : EyeEngine(model, controller),
      matter_(system_),
      forces_(system_),
      eye_(matter_, forces_, matter_.Ground(), Transform(), model) {
    eye_.setController(controller_);
    // one force element: no force-level thread pool (batches run engines in parallel)
    forces_.setNumberOfThreads(1);
    state_ = system_.realizeTopology();
}

void SimbodyEngine::toState(double t, const double* x, State& s) const {
    // whole vectors at once: each of setOneQ/U would invalidate the stages again
    s.setTime(t);
    const int q0 = eye_.globe().getFirstQIndex(s), u0 = eye_.globe().getFirstUIndex(s);
    Vector& q = s.updQ();
    for (int k = 0; k < 3; ++k) q[q0 + k] = x[kQ + k];
    Vector& u = s.updU();
    for (int k = 0; k < 3; ++k) u[u0 + k] = x[kU + k];
    // raw values: an integrator may overshoot [0, 1] by its error (the muscles clamp)
    Vector& z = forces_.updZ(s);
    for (int i = 0; i < kNumMuscles; ++i) z[eye_.firstActivationIndex() + i] = x[kActivation + i];
}

void SimbodyEngine::fromState(const State& s, double* x) const {
    const Vec3 q = eye_.coordinates(s), u = eye_.speeds(s);
    for (int k = 0; k < 3; ++k) {
        x[kQ + k] = q[k];
        x[kU + k] = u[k];
    }
    const Vector& z = forces_.getZ(s);
    for (int i = 0; i < kNumMuscles; ++i) x[kActivation + i] = z[eye_.firstActivationIndex() + i];
}

void SimbodyEngine::derivativesOf(const State& s, double* xdot) const {
    const MobilizedBody& g = eye_.globe();
    for (int k = 0; k < 3; ++k) {
        xdot[kQ + k] = g.getOneQDot(s, k);
        xdot[kU + k] = g.getOneUDot(s, k);
    }
    const Vector& zdot = forces_.getZDot(s);
    for (int i = 0; i < kNumMuscles; ++i) xdot[kActivation + i] = zdot[eye_.firstActivationIndex() + i];
}

void SimbodyEngine::derivatives(double t, const double* x, double* xdot) {
    toState(t, x, state_);
    system_.realize(state_, Stage::Acceleration);
    derivativesOf(state_, xdot);
}

void SimbodyEngine::jacobian(double t, const double* x, double* dfdx, double* dfdt) {
    if (controller_->needsSimbodyState()) {
        OdeSystem::jacobian(t, x, dfdx, dfdt);
        return;
    }
    checkSingularity(x[kQ + 1], t);
    ControlInput in;
    in.time = t;
    in.q = Vec3(x[kQ], x[kQ + 1], x[kQ + 2]);
    in.u = Vec3(x[kU], x[kU + 1], x[kU + 2]);
    Excitations e;
    controller_->computeExcitations(in, e);
    ExcitationPartials de;
    controller_->computeExcitationPartials(in, de);
    double f[kStateSize];
    evaluateJacobian(*model_, x, e, de, data_, f, dfdx, dfdt);
}

void SimbodyEngine::initialState(double t0, const Vec3& q0, const Vec3& u0,
                                 const std::array<double, kNumMuscles>& activation, double* x) {
    state_.setTime(t0);
    eye_.setCoordinates(state_, q0);
    eye_.setSpeeds(state_, u0);
    system_.realize(state_, Stage::Velocity);
    eye_.setActivationsToEquilibrium(state_);
    for (int i = 0; i < kNumMuscles; ++i)
        if (!std::isnan(activation[i])) eye_.setActivation(state_, i, activation[i]);
    fromState(state_, x);
}

void SimbodyEngine::sample(double t, const double* x, EyeSample& out) {
    Excitations e;
    if (controller_->needsSimbodyState()) {
        toState(t, x, state_);
        system_.realize(state_, Stage::Velocity);
        eye_.computeExcitations(state_, e);
    } else {
        ControlInput in;
        in.time = t;
        in.q = Vec3(x[kQ], x[kQ + 1], x[kQ + 2]);
        in.u = Vec3(x[kU], x[kU + 1], x[kU + 2]);
        controller_->computeExcitations(in, e);
    }
    fillSample(x, e, out);
    desired(t, out);
}

}  // namespace eyesim
