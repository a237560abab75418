#include "eyesim/dynamics.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "eyesim/geodesic.h"
#include "eyesim/tissue.h"

namespace eyesim {

using SimTK::Vec3;

PlantModel::PlantModel(const Parameters& p) : parameters(p), inertia(p.globe.momentOfInertia()) {
    validate(p);
    for (int i = 0; i < kNumMuscles; ++i) {
        const MuscleParameters& m = p.muscles[i];
        curves[i] = MuscleCurves::build(m);
        paths[i] = PathConstants(m.origin, m.pulley, m.insertion.norm(), p.wrap_spheres[m.wrap_sphere].radius, p.wrap_arc);
    }
}

void checkSingularity(double sup_inf, double t) {
    if (std::abs(sup_inf) < kSingularSupInf) return;
    std::ostringstream os;
    os << "the globe reached sup_inf = " << sup_inf * 180 / SimTK::Pi << " deg at t = " << t
       << " s, within 1 deg of the mobilizer's singularity at +-90 deg";
    throw std::domain_error(os.str());
}

void plantDerivatives(const PlantModel& m, const Controller& c, double t, const double* x, double* xdot,
                      PlantOutputs* out) {
    const Parameters& p = m.parameters;
    const Vec3 q(x[0], x[1], x[2]), u(x[3], x[4], x[5]);
    const double c0 = std::cos(q[0]), s0 = std::sin(q[0]);
    const double c1 = std::cos(q[1]), s1 = std::sin(q[1]);
    checkSingularity(q[1], t);
    // w = J u with columns y, Ry(q0) z, Ry(q0) Rz(q1) x (see angularVelocityJacobian)
    SimTK::Mat33 J;
    J.col(0) = Vec3(0, 1, 0);
    J.col(1) = Vec3(s0, 0, c0);
    J.col(2) = Vec3(c0 * c1, s1, -s0 * c1);
    const Vec3 w = J * u;
    // R = Ry(q0) Rz(q1) Rx(q2), from the sines and cosines already at hand
    const double c2 = std::cos(q[2]), s2 = std::sin(q[2]);
    const SimTK::Mat33 R(c0 * c1, -c0 * s1 * c2 + s0 * s2, c0 * s1 * s2 + s0 * c2,
                         s1, c1 * c2, -c1 * s2,
                         -s0 * c1, s0 * s1 * c2 + c0 * s2, -s0 * s1 * s2 + c0 * c2);

    ControlInput in;
    in.time = t;
    in.q = q;
    in.u = u;
    Excitations e;
    c.computeExcitations(in, e);

    Vec3 tau(0);  // muscle torque about the centre, head frame
    for (int i = 0; i < kNumMuscles; ++i) {
        const MuscleParameters& mp = p.muscles[i];
        const Vec3 ins = R * mp.insertion;
        const PathGeometry g = musclePath(m.paths[i], ins);
        const double speed = -SimTK::dot(g.insertion_direction, SimTK::cross(w, ins));
        if (!std::isfinite(e[i])) throw std::runtime_error("controller returned a non-finite excitation");
        const double ui = clampExcitation(e[i]);
        const FiberState f = fiberState(mp, m.curves[i], g.length, speed, x[6 + i]);
        tau += f.tension * SimTK::cross(ins, g.insertion_direction);
        xdot[6 + i] = activationRate(mp, x[6 + i], ui);
        if (out) {
            out->excitation[i] = ui;
            out->fiber[i] = f;
            out->path_length[i] = g.length;
        }
    }
    Vec3 Q;
    for (int k = 0; k < 3; ++k) Q[k] = tissueTorque(p.tissue, q[k], u[k]);
    if (out) out->tissue_torque = Q;
    // Jdot u, with qdot = u
    const Vec3 dJ1 = Vec3(c0, 0, -s0) * u[0];
    const Vec3 dJ2 = Vec3(-s0 * c1 * u[0] - c0 * s1 * u[1], c1 * u[1], -c0 * c1 * u[0] + s0 * s1 * u[1]);
    const Vec3 Jdu = dJ1 * u[1] + dJ2 * u[2];
    const SimTK::Mat33 Jinv = J.invert();
    // generalized tissue forces Q = J^T tau_t, so tau_t = J^-T Q
    const Vec3 wdot = (tau + ~Jinv * Q) / m.inertia;  // Euler: I wdot = tau
    const Vec3 udot = Jinv * (wdot - Jdu);
    for (int k = 0; k < 3; ++k) {
        xdot[k] = u[k];
        xdot[3 + k] = udot[k];
    }
}

}  // namespace eyesim
