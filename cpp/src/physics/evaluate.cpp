#include "eyesim/physics/evaluate.h"

#include <cmath>
#include <stdexcept>

#include "eyesim/physics/tissue.h"

namespace eyesim {

using SimTK::Mat33;
using SimTK::Vec3;

namespace {

Vec3 qOf(const double* x) { return Vec3(x[kQ], x[kQ + 1], x[kQ + 2]); }
Vec3 uOf(const double* x) { return Vec3(x[kU], x[kU + 1], x[kU + 2]); }

// The part of an evaluation after the kinematics: excitations, fibers,
// forces, accelerations, activation rates.
void dynamicsFromKinematics(const EyeModel& m, const double* x, const Excitations& e, EyeData& d, double* xdot) {
    const Vec3 q = qOf(x), u = uOf(x);
    Vec3 G(0.0);
    for (int i = 0; i < kNumMuscles; ++i) {
        MuscleData& md = d.muscle[i];
        if (!std::isfinite(e[i])) throw std::runtime_error("the controller returned a non-finite excitation");
        md.excitation = clampExcitation(e[i]);
        md.fiber = fiberState(m.muscle(i), m.curves(i), md.path.length, md.speed, x[kActivation + i]);
        md.activation_rate = activationRate(m.muscle(i), x[kActivation + i], md.excitation);
        G += md.fiber.tension * md.moment_arm;
    }
    d.muscle_force = G;
    d.tissue_force = tissueForces(m.parameters().tissue, q, u);
    const GlobeKinematics& g = d.globe;
    // (J^T J)^-1 f = J^-1 J^-T f
    d.udot = g.Jinv * (~g.Jinv * (G + d.tissue_force)) / m.inertia() - g.Jinv * g.Jdot_u;
    for (int k = 0; k < 3; ++k) {
        xdot[kQ + k] = u[k];
        xdot[kU + k] = d.udot[k];
    }
    for (int i = 0; i < kNumMuscles; ++i) xdot[kActivation + i] = d.muscle[i].activation_rate;
}

}  // namespace

Vec3 tissueForces(const TissueParameters& t, const Vec3& q, const Vec3& u) {
    return Vec3(tissueTorque(t, q[0], u[0]), tissueTorque(t, q[1], u[1]), tissueTorque(t, q[2], u[2]));
}

void evaluateKinematics(const EyeModel& m, const Vec3& q, const Vec3& u, int order, EyeData& d) {
    globeKinematics(q, u, d.globe);
    const GlobeKinematics& g = d.globe;
    const Parameters& p = m.parameters();
    for (int i = 0; i < kNumMuscles; ++i) {
        const MuscleParameters& mp = p.muscles[i];
        MuscleData& md = d.muscle[i];
        md.insertion = g.R * mp.insertion;
        evaluatePath(m.pulley(i), md.insertion, m.insertionEnd(i), m.sphereRadius(i), p.wrap_arc, order, md.path);
        // dL/dq_k = dL/dr . (J_k x r) = J_k . (r x dL/dr): only the insertion
        // moves relative to the (fixed) pulley and the (centred) sphere
        const Vec3 lever = SimTK::cross(md.insertion, md.path.dL_dr);
        const Vec3 grad = ~g.J * lever;
        md.moment_arm = -grad;
        md.speed = SimTK::dot(grad, u);
        if (order < 2) continue;
        for (int k = 0; k < 3; ++k) md.dr_dq.col(k) = SimTK::cross(g.J.col(k), md.insertion);
        md.dlength_dq = ~md.dr_dq * md.path.dRule_dr;
        // d2L/dq_k dq_l = r_k^T (d2L/dr2) r_l + dL/dr . r_kl, with
        // r_kl = (dJ_k/dq_l) x r + J_k x r_l
        Mat33 H = ~md.dr_dq * (md.path.d2L_drr * md.dr_dq);
        for (int k = 0; k < 3; ++k)
            for (int l = 0; l < 3; ++l) {
                const Vec3 rkl = SimTK::cross(g.dJ[l].col(k), md.insertion) + SimTK::cross(g.J.col(k), md.dr_dq.col(l));
                H(k, l) += SimTK::dot(md.path.dL_dr, rkl);
            }
        md.hessian = H;
    }
}

void evaluateDynamics(const EyeModel& m, const double* x, const Excitations& e, EyeData& d, double* xdot) {
    evaluateKinematics(m, qOf(x), uOf(x), 1, d);
    dynamicsFromKinematics(m, x, e, d, xdot);
}

void evaluateJacobian(const EyeModel& m, const double* x, const Excitations& e, const ExcitationPartials& de,
                      EyeData& d, double* xdot, double* dfdx, double* dfdt) {
    constexpr int n = kStateSize;
    const Vec3 q = qOf(x), u = uOf(x);
    evaluateKinematics(m, q, u, 2, d);
    dynamicsFromKinematics(m, x, e, d, xdot);
    for (int k = 0; k < n * n; ++k) dfdx[k] = 0;
    for (int k = 0; k < n; ++k) dfdt[k] = 0;
    auto J = [&](int row, int col) -> double& { return dfdx[row * n + col]; };

    // generalized force f = G + Q and its partials in q, u and the activations
    const TissueParameters& t = m.parameters().tissue;
    Mat33 dfq = zero33(), dfu = zero33();
    for (int k = 0; k < 3; ++k) {
        dfq(k, k) = tissueStiffness(t, q[k]);
        dfu(k, k) = -t.damping;
    }
    std::array<Vec3, kNumMuscles> dfa;
    double dadot_da[kNumMuscles], dadot_de[kNumMuscles];
    for (int i = 0; i < kNumMuscles; ++i) {
        const MuscleData& md = d.muscle[i];
        const FiberState& fs = md.fiber;
        const Vec3 grad = -md.moment_arm;
        // T(L_rule(q), v = grad(q) . u, a)
        const Vec3 dT_dq = fs.dtension_dlength * md.dlength_dq + fs.dtension_dspeed * (md.hessian * u);
        const Vec3 dT_du = fs.dtension_dspeed * grad;
        // G = -sum T grad
        for (int r = 0; r < 3; ++r)
            for (int c = 0; c < 3; ++c) {
                dfq(r, c) -= grad[r] * dT_dq[c] + fs.tension * md.hessian(r, c);
                dfu(r, c) -= grad[r] * dT_du[c];
            }
        dfa[i] = -fs.dtension_dactivation * grad;
        activationRatePartials(m.muscle(i), x[kActivation + i], e[i], dadot_da[i], dadot_de[i]);
    }

    // udot = A^-1 f / I - J^-1 b, A = J^T J, b = Jdot u
    const GlobeKinematics& g = d.globe;
    const double I = m.inertia();
    const Mat33 Ainv = g.Jinv * ~g.Jinv;
    const Vec3 y = d.udot + g.Jinv * g.Jdot_u;  // A^-1 f / I
    const Vec3 Jib = g.Jinv * g.Jdot_u;
    const Mat33 db_dq = jdotUPartialQ(q, u);
    for (int c = 0; c < 3; ++c) {
        const Mat33 dA = ~g.dJ[c] * g.J + ~g.J * g.dJ[c];
        const Vec3 col = Ainv * dfq.col(c) / I - Ainv * (dA * y) + g.Jinv * (g.dJ[c] * Jib) - g.Jinv * db_dq.col(c);
        const Vec3 db_du = g.dJ[c] * u + g.Jdot.col(c);
        const Vec3 colu = Ainv * dfu.col(c) / I - g.Jinv * db_du;
        for (int r = 0; r < 3; ++r) {
            J(kU + r, kQ + c) = col[r];
            J(kU + r, kU + c) = colu[r];
        }
        J(kQ + c, kU + c) = 1.0;
    }
    for (int i = 0; i < kNumMuscles; ++i) {
        const Vec3 col = Ainv * dfa[i] / I;
        for (int r = 0; r < 3; ++r) J(kU + r, kActivation + i) = col[r];
        // da/dt depends on a and, through the controller, on t, q and u
        J(kActivation + i, kActivation + i) = dadot_da[i];
        for (int c = 0; c < 3; ++c) {
            J(kActivation + i, kQ + c) = dadot_de[i] * de.dq(i, c);
            J(kActivation + i, kU + c) = dadot_de[i] * de.du(i, c);
        }
        dfdt[kActivation + i] = dadot_de[i] * de.dt[i];
    }
}

StateOutputs evaluateOutputs(const EyeModel& m, std::size_t n, const double* q, const double* u, const double* a) {
    StateOutputs o;
    const std::size_t w = kNumMuscles;
    for (auto* v : {&o.force, &o.fiber_length, &o.fiber_velocity, &o.path_length}) v->resize(n * w);
    o.moment_arm.resize(n * w * 3);
    o.tissue_torque.resize(n * 3);
    EyeData d;
    double x[kStateSize], xdot[kStateSize];
    const Excitations none{};  // the outputs do not depend on the excitations
    for (std::size_t j = 0; j < n; ++j) {
        for (int k = 0; k < 3; ++k) {
            x[kQ + k] = q[3 * j + k];
            x[kU + k] = u[3 * j + k];
        }
        for (int i = 0; i < kNumMuscles; ++i) x[kActivation + i] = a[w * j + i];
        evaluateDynamics(m, x, none, d, xdot);
        for (int i = 0; i < kNumMuscles; ++i) {
            const MuscleData& md = d.muscle[i];
            o.force[w * j + i] = md.fiber.tension;
            o.fiber_length[w * j + i] = md.fiber.fiber_length;
            o.fiber_velocity[w * j + i] = md.fiber.fiber_velocity;
            o.path_length[w * j + i] = md.path.length;
            for (int c = 0; c < 3; ++c) o.moment_arm[(w * j + i) * 3 + c] = md.moment_arm[c];
        }
        for (int k = 0; k < 3; ++k) o.tissue_torque[3 * j + k] = d.tissue_force[k];
    }
    return o;
}

PathGeometry muscleGeometry(const EyeModel& m, const EyeData& d, int i) {
    return pathGeometry(m.pulley(i), d.muscle[i].insertion, m.insertionEnd(i), m.sphereRadius(i));
}

}  // namespace eyesim
