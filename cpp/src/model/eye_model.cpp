#include "eyesim/model/eye_model.h"

#include <cmath>
#include <stdexcept>

namespace eyesim {

PathEnd pathEnd(double distance, double radius) {
    if (!(distance > radius)) throw std::invalid_argument("muscle path: pulley and insertion must lie outside the wrap sphere");
    PathEnd e;
    e.distance = distance;
    e.tangent = std::sqrt(distance * distance - radius * radius);
    e.cone = std::acos(radius / distance);
    return e;
}

PulleySide pulleySide(const SimTK::Vec3& origin, const SimTK::Vec3& P, double radius) {
    PulleySide s;
    s.point = P;
    s.end = pathEnd(P.norm(), radius);
    s.unit = P / s.end.distance;
    const SimTK::Vec3 d = P - origin;
    s.first_length = d.norm();
    if (s.first_length > 0) s.first_dir = d / s.first_length;
    return s;
}

EyeModel::EyeModel(const Parameters& p) : p_(p), inertia_(p.globe.momentOfInertia()) {
    validate(p);
    for (int i = 0; i < kNumMuscles; ++i) {
        const MuscleParameters& m = p.muscles[i];
        const double rho = p.wrap_spheres[m.wrap_sphere].radius;
        curves_[i] = MuscleCurves::build(m);
        radius_[i] = rho;
        pulley_[i] = pulleySide(m.origin, m.pulley, rho);
        insertion_[i] = pathEnd(m.insertion.norm(), rho);
        anyMoves_ = anyMoves_ || pulleyMoves(i);
    }
}

}  // namespace eyesim
