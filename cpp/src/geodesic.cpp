#include "eyesim/geodesic.h"

#include <cmath>
#include <stdexcept>

namespace eyesim {

using SimTK::Vec3;

double arcLength(double radius, double angle, WrapArc rule) {
    if (rule == WrapArc::Geodesic || angle <= 0) return radius * angle;
    // OpenSim's WrapEllipsoid sums N equal chords, N = floor(|r1 - r2| / 1 mm), at least 1.
    const double chord = 2 * radius * std::sin(0.5 * angle);
    const double n = std::max(1.0, std::floor(chord / 1e-3));
    return n * 2 * radius * std::sin(0.5 * angle / n);
}

PathConstants::PathConstants(const Vec3& origin, const Vec3& p, double insertion_radius, double r, WrapArc arc)
    : pulley(p), radius(r), first((p - origin).norm()), pulley_distance(p.norm()),
      insertion_distance(insertion_radius), rule(arc) {
    if (!(pulley_distance > r && insertion_distance > r))
        throw std::invalid_argument("muscle path: pulley and insertion must lie outside the wrap sphere");
    pulley_unit = p / pulley_distance;
    cos_p = r / pulley_distance;
    sin_p = std::sqrt(1 - cos_p * cos_p);
    cos_i = r / insertion_distance;
    sin_i = std::sqrt(1 - cos_i * cos_i);
    half_angles = std::acos(cos_p) + std::acos(cos_i);
    tangent_p = std::sqrt(pulley_distance * pulley_distance - r * r);
    tangent_i = std::sqrt(insertion_distance * insertion_distance - r * r);
}

PathGeometry musclePath(const Vec3& origin, const Vec3& pulley, const Vec3& insertion, double r, WrapArc rule) {
    return musclePath(PathConstants(origin, pulley, insertion.norm(), r, rule), insertion);
}

PathGeometry musclePath(const PathConstants& c, const Vec3& insertion) {
    PathGeometry g;
    const double r = c.radius;
    const Vec3& ph = c.pulley_unit;
    const Vec3 ih = insertion / c.insertion_distance;
    const Vec3 cr = SimTK::cross(ph, ih);
    const double sinTheta = cr.norm();
    const double theta = std::atan2(sinTheta, SimTK::dot(ph, ih));
    const double phi = theta - c.half_angles;

    // The segment clears the sphere exactly when the angle between the end
    // points does not exceed the sum of their tangent-cone half-angles.
    if (phi <= 0) {
        const Vec3 d = c.pulley - insertion;
        const double straight = d.norm();
        g.length = g.geodesic_length = c.first + straight;
        g.insertion_direction = d / straight;
        g.pulley_direction = -g.insertion_direction;
        g.tangent_pulley_side = g.tangent_insertion_side = insertion;
        return g;
    }
    // Plane of the wrap: through the centre, pulley and insertion. When the two
    // are antipodal every plane is a geodesic; pick one deterministically.
    Vec3 n;
    if (sinTheta > 1e-12) {
        n = cr / sinTheta;
    } else {
        n = SimTK::cross(ph, std::abs(ph[0]) < 0.9 ? Vec3(1, 0, 0) : Vec3(0, 1, 0));
        n = n / n.norm();
    }
    // Tangent points: the end directions rotated towards each other within the plane.
    const Vec3 t1 = r * (c.cos_p * ph + c.sin_p * SimTK::cross(n, ph));
    const Vec3 t2 = r * (c.cos_i * ih + c.sin_i * SimTK::cross(ih, n));
    g.wrapping = true;
    g.arc_angle = phi;
    g.tangent_pulley_side = t1;
    g.tangent_insertion_side = t2;
    g.insertion_direction = (t2 - insertion) / c.tangent_i;
    g.pulley_direction = (t1 - c.pulley) / c.tangent_p;
    g.geodesic_length = c.first + c.tangent_p + c.tangent_i + r * phi;
    g.length = (c.rule == WrapArc::Geodesic) ? g.geodesic_length
                                             : c.first + c.tangent_p + c.tangent_i + arcLength(r, phi, c.rule);
    return g;
}

SimTK::Rotation globeRotation(const Vec3& q) {
    return SimTK::Rotation(SimTK::BodyRotationSequence, q[0], SimTK::YAxis, q[1], SimTK::ZAxis,
                           q[2], SimTK::XAxis);
}

SimTK::Mat33 angularVelocityJacobian(const Vec3& q) {
    // omega = y qd0 + Ry(q0) z qd1 + Ry(q0) Rz(q1) x qd2
    const double c0 = std::cos(q[0]), s0 = std::sin(q[0]);
    const double c1 = std::cos(q[1]), s1 = std::sin(q[1]);
    SimTK::Mat33 J;
    J.col(0) = Vec3(0, 1, 0);
    J.col(1) = Vec3(s0, 0, c0);                 // Ry(q0) * z
    J.col(2) = Vec3(c0 * c1, s1, -s0 * c1);     // Ry(q0) * Rz(q1) * x
    return J;
}

namespace {
PathGeometry pathAt(const Parameters& p, int m, const Vec3& q) {
    const MuscleParameters& mp = p.muscles[m];
    const Vec3 ins = globeRotation(q) * mp.insertion;
    return musclePath(mp.origin, mp.pulley, ins, p.wrap_spheres[mp.wrap_sphere].radius, p.wrap_arc);
}
}  // namespace

MuscleKinematics muscleKinematics(const Parameters& p, int m, const Vec3& q) {
    const Vec3 ins = globeRotation(q) * p.muscles[m].insertion;
    const PathGeometry g = pathAt(p, m, q);
    const SimTK::Mat33 J = angularVelocityJacobian(q);
    // dL/dq_k = -e . (w_k x r): only the insertion moves relative to the
    // pulley and the (rotation-invariant) sphere.
    const Vec3 lever = SimTK::cross(ins, g.insertion_direction);
    MuscleKinematics k;
    k.length = g.length;
    k.wrapping = g.wrapping;
    for (int c = 0; c < 3; ++c) k.moment_arms[c] = SimTK::dot(J.col(c), lever);
    return k;
}

double lengtheningSpeed(const Parameters& p, int m, const Vec3& q, const Vec3& u) {
    const Vec3 ins = globeRotation(q) * p.muscles[m].insertion;
    const PathGeometry g = pathAt(p, m, q);
    const Vec3 w = angularVelocityJacobian(q) * u;
    return -SimTK::dot(g.insertion_direction, SimTK::cross(w, ins));
}

}  // namespace eyesim
