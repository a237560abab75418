// A prescribed rotation of the head in the world. Its angles are yaw (about
// the head's y, up), pitch (about z, to the right) and roll (about x,
// forward), R_head = Ry(yaw) Rz(pitch) Rx(roll), body-fixed: the sequence of
// the right eye's joint. +yaw turns the face to the left, +pitch tilts the
// chin up, +roll tilts the head to the right shoulder.
#pragma once

#include <array>
#include <vector>

#include <SimTKcommon.h>

#include "eyesim/model/function.h"
#include "eyesim/physics/evaluate.h"

namespace eyesim {

/// The head's angles and their first three time derivatives at one time.
struct HeadAngles {
    SimTK::Vec3 q{0.0}, qd{0.0}, qdd{0.0}, qddd{0.0};  ///< rad, rad/s, rad/s^2, rad/s^3
};

/// What a controller's vestibular sense gets: the head's angles, and its
/// angular velocity and acceleration in the head frame.
struct HeadSignals {
    SimTK::Vec3 angles{0.0};                ///< rad (yaw, pitch, roll)
    SimTK::Vec3 angle_rates{0.0};           ///< rad/s
    SimTK::Vec3 angle_accelerations{0.0};   ///< rad/s^2
    SimTK::Vec3 angular_velocity{0.0};      ///< rad/s, head frame
    SimTK::Vec3 angular_acceleration{0.0};  ///< rad/s^2, head frame
};

class HeadMotion {
public:
    virtual ~HeadMotion() = default;
    virtual HeadAngles angles(double t) const = 0;
    /// The angular velocity, acceleration and jerk in the head frame.
    HeadState state(double t) const;
    HeadSignals signals(double t) const;
};

/// angle_k(t) = amplitude_k sin(2 pi frequency_k t + phase_k).
class SinusoidalHeadMotion : public HeadMotion {
public:
    SinusoidalHeadMotion(const SimTK::Vec3& amplitude, const SimTK::Vec3& frequency, const SimTK::Vec3& phase);
    HeadAngles angles(double t) const override;

private:
    SimTK::Vec3 amplitude_, frequency_, phase_;
};

/// Angles from a table (time strictly increasing, rows yaw, pitch, roll in
/// rad), each a cubic spline through its knots (OpenSim's SimmSpline: twice
/// continuously differentiable, so its knots are no kinks of the eye's
/// equations), extrapolated linearly beyond the ends as OpenSim does.
class TabulatedHeadMotion : public HeadMotion {
public:
    TabulatedHeadMotion(std::vector<double> time, const std::vector<double>& angles);
    HeadAngles angles(double t) const override;

private:
    std::vector<double> time_;
    std::array<Function, 3> splines_;
};

/// The head's angles at the given times (row-major, n x 3) from its angular
/// velocity in the head frame there (n x 3, rad/s, a spline through the
/// samples) and the angles at the first time: the kinematic equation
/// angles' = (R^T J)^-1 w integrated by classical Runge-Kutta, 32 steps per
/// interval. std::domain_error if the head's joint nears its singularity
/// (pitch at +-90 deg).
std::vector<double> integrateHeadAngles(const std::vector<double>& time, const std::vector<double>& angular_velocity,
                                        const SimTK::Vec3& initial);

}  // namespace eyesim
