#include "eyesim/physics/globe.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace eyesim {

using SimTK::Mat33;
using SimTK::Vec3;

void checkSingularity(double sup_inf, double t) {
    if (std::abs(sup_inf) < kSingularSupInf) return;
    std::ostringstream os;
    os << "the globe reached sup_inf = " << sup_inf * 180 / SimTK::Pi << " deg at t = " << t
       << " s, within 1 deg of the joint's singularity at +-90 deg";
    throw std::domain_error(os.str());
}

// w = y qd0 + Ry(q0) z qd1 + Ry(q0) Rz(q1) x qd2
void globeKinematics(const Vec3& q, const Vec3& u, GlobeKinematics& g) {
    const double c0 = std::cos(q[0]), s0 = std::sin(q[0]);
    const double c1 = std::cos(q[1]), s1 = std::sin(q[1]);
    const double c2 = std::cos(q[2]), s2 = std::sin(q[2]);
    g.R = Mat33(c0 * c1, -c0 * s1 * c2 + s0 * s2, c0 * s1 * s2 + s0 * c2,
                s1, c1 * c2, -c1 * s2,
                -s0 * c1, s0 * s1 * c2 + c0 * s2, -s0 * s1 * s2 + c0 * c2);
    g.J = Mat33(0, s0, c0 * c1,
                1, 0, s1,
                0, c0, -s0 * c1);
    // det J = cos(sup_inf): invert in closed form
    const double ic1 = 1.0 / c1;
    g.Jinv = Mat33(-c0 * s1 * ic1, 1, s0 * s1 * ic1,
                   s0, 0, c0,
                   c0 * ic1, 0, -s0 * ic1);
    g.dJ[0] = Mat33(0, c0, -s0 * c1,
                    0, 0, 0,
                    0, -s0, -c0 * c1);
    g.dJ[1] = Mat33(0, 0, -c0 * s1,
                    0, 0, c1,
                    0, 0, s0 * s1);
    g.dJ[2] = zero33();
    g.w = g.J * u;
    g.Jdot = u[0] * g.dJ[0] + u[1] * g.dJ[1];
    g.Jdot_u = g.Jdot * u;
}

Mat33 jdotUPartialQ(const Vec3& q, const Vec3& u) {
    const double c0 = std::cos(q[0]), s0 = std::sin(q[0]);
    const double c1 = std::cos(q[1]), s1 = std::sin(q[1]);
    // second derivatives of the columns of J, applied to u
    const Vec3 d00u = u[1] * Vec3(-s0, 0, -c0) + u[2] * Vec3(-c0 * c1, 0, s0 * c1);
    const Vec3 d01u = u[2] * Vec3(s0 * s1, 0, c0 * s1);
    const Vec3 d11u = u[2] * Vec3(-c0 * c1, -s1, s0 * c1);
    Mat33 out(0.0);
    out.col(0) = u[0] * d00u + u[1] * d01u;
    out.col(1) = u[0] * d01u + u[1] * d11u;
    return out;
}

SimTK::Rotation globeRotation(const Vec3& q) {
    GlobeKinematics g;
    globeKinematics(q, Vec3(0), g);
    return SimTK::Rotation(g.R, true);
}

Mat33 angularVelocityJacobian(const Vec3& q) {
    GlobeKinematics g;
    globeKinematics(q, Vec3(0), g);
    return g.J;
}

}  // namespace eyesim
