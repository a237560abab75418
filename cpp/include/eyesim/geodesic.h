// Muscle paths as pure functions: origin -> pulley (straight), then pulley ->
// insertion, the shortest path that does not enter a sphere centred on the
// globe (straight, or tangent line + great-circle arc + tangent line).
//
// All points are expressed in one frame whose origin is the sphere's centre.
#pragma once

#include <SimTKcommon.h>

#include "eyesim/parameters.h"

namespace eyesim {

struct PathGeometry {
    double length = 0;           ///< origin to insertion, arc measured by the chosen rule
    double geodesic_length = 0;  ///< origin to insertion, exact arc
    bool wrapping = false;       ///< whether the pulley-insertion segment touches the sphere
    double arc_angle = 0;        ///< rad, 0 when not wrapping
    SimTK::Vec3 tangent_pulley_side{0.0};     ///< first contact point (insertion when not wrapping)
    SimTK::Vec3 tangent_insertion_side{0.0};  ///< last contact point (insertion when not wrapping)
    /// Unit vector along which the muscle pulls the insertion (towards the
    /// last contact point, or the pulley).
    SimTK::Vec3 insertion_direction{0.0};
    /// Unit vector along which the muscle pulls the pulley (towards the first
    /// contact point, or the insertion).
    SimTK::Vec3 pulley_direction{0.0};
};

/// What a muscle's path depends on that does not change as the globe turns:
/// the fixed origin and pulley, the sphere, and the insertion's distance from
/// the centre (a rotation about the centre keeps it).
struct PathConstants {
    PathConstants() = default;
    PathConstants(const SimTK::Vec3& origin, const SimTK::Vec3& pulley, double insertion_radius,
                  double sphere_radius, WrapArc rule);
    SimTK::Vec3 pulley{0.0}, pulley_unit{0.0};
    double radius = 0, first = 0;                      // sphere radius, |pulley - origin|
    double pulley_distance = 0, insertion_distance = 0;
    double cos_p = 0, sin_p = 0, cos_i = 0, sin_i = 0;  // tangent-cone half-angles
    double half_angles = 0;                            // their sum
    double tangent_p = 0, tangent_i = 0;               // tangent segment lengths
    WrapArc rule = WrapArc::Geodesic;
};

/// The path for an insertion at `insertion` (same frame as the constants).
PathGeometry musclePath(const PathConstants& c, const SimTK::Vec3& insertion);

/// Length of an arc of `angle` radians on a sphere of `radius`, by `rule`.
double arcLength(double radius, double angle, WrapArc rule);

/// The path origin -> pulley -> insertion around the sphere at the frame origin.
/// Pulley and insertion must lie outside the sphere.
PathGeometry musclePath(const SimTK::Vec3& origin, const SimTK::Vec3& pulley,
                        const SimTK::Vec3& insertion, double radius, WrapArc rule);

/// Orientation of the globe in the head: R = Ry(add_abd) Rz(sup_inf) Rx(inc_exc).
SimTK::Rotation globeRotation(const SimTK::Vec3& q);

/// Columns k: the globe's angular velocity in the head per unit qdot_k.
SimTK::Mat33 angularVelocityJacobian(const SimTK::Vec3& q);

/// Kinematics of one muscle at a gaze: length, moment arms (-dL/dq, OpenSim's
/// sign) and whether it wraps. `q` in rad.
struct MuscleKinematics {
    double length = 0;
    SimTK::Vec3 moment_arms{0.0};
    bool wrapping = false;
};
MuscleKinematics muscleKinematics(const Parameters& p, int muscle, const SimTK::Vec3& q);

/// Rate of change of the muscle's length (m/s) at gaze q with coordinate speeds u.
double lengtheningSpeed(const Parameters& p, int muscle, const SimTK::Vec3& q, const SimTK::Vec3& u);

}  // namespace eyesim
