// Kinematics of the globe on its three-angle joint, R = Ry(add_abd) Rz(sup_inf)
// Rx(inc_exc) (body-fixed, the released model's CustomJoint), u = qdot. The
// only place where R(q), the angular-velocity Jacobian J(q) and their
// derivatives are written out.
#pragma once

#include <array>

#include <SimTKcommon.h>

namespace eyesim {

// 3x3 constants written out element by element: SimTK's scalar constructor
// goes through a strided diagonal view that GCC's -Warray-bounds misreads.
inline SimTK::Mat33 zero33() { return SimTK::Mat33(0, 0, 0, 0, 0, 0, 0, 0, 0); }
inline SimTK::Mat33 identity33() { return SimTK::Mat33(1, 0, 0, 0, 1, 0, 0, 0, 1); }

/// |sup_inf| (rad) beyond which the engines refuse to go on: 89 deg, 1 deg
/// short of the joint's singularity (gimbal lock, det J = cos(sup_inf) = 0).
constexpr double kSingularSupInf = 89.0 * 3.14159265358979323846 / 180.0;
/// Throws std::domain_error naming the angle and time once |sup_inf| >= kSingularSupInf.
void checkSingularity(double sup_inf, double t);

/// The globe's orientation and angular-velocity map at one q (and u).
struct GlobeKinematics {
    SimTK::Mat33 R;     ///< orientation of the globe in the head
    SimTK::Mat33 J;     ///< w = J u: column k is the angular velocity per unit qdot_k (head frame)
    SimTK::Mat33 Jinv;
    /// dJ[k] = dJ/dq_k (dJ/dq_2 = 0: J does not depend on the torsion angle).
    std::array<SimTK::Mat33, 3> dJ;
    SimTK::Vec3 w{0.0};      ///< angular velocity, J u
    SimTK::Vec3 Jdot_u{0.0};  ///< (dJ/dt) u = sum_k u_k dJ[k] u
    SimTK::Mat33 Jdot;        ///< dJ/dt = sum_k u_k dJ[k]
};

/// Fills R, J, Jinv and dJ from q; w, Jdot and Jdot_u from u.
void globeKinematics(const SimTK::Vec3& q, const SimTK::Vec3& u, GlobeKinematics& g);

/// d(Jdot u)/dq_m = sum_l u_l (d2J/dq_l dq_m) u: column m of the result.
SimTK::Mat33 jdotUPartialQ(const SimTK::Vec3& q, const SimTK::Vec3& u);

/// Orientation of the globe in the head: R = Ry(add_abd) Rz(sup_inf) Rx(inc_exc).
SimTK::Rotation globeRotation(const SimTK::Vec3& q);

/// Columns k: the globe's angular velocity in the head per unit qdot_k.
SimTK::Mat33 angularVelocityJacobian(const SimTK::Vec3& q);

}  // namespace eyesim
