#include "bindings.h"

#include <cmath>
#include <stdexcept>

#include "eyesim/geodesic.h"

namespace eyesim_py {

using namespace eyesim;

namespace {

// q is (N, 3), already finite-checked by the Python layer; checked again here
// because nothing may reach the core unchecked.
const double* gazes(const DoubleArray& q, py::ssize_t& n) {
    if (q.ndim() != 2 || q.shape(1) != 3) throw std::invalid_argument("q must have shape (N, 3)");
    n = q.shape(0);
    const double* d = q.data();
    for (py::ssize_t j = 0; j < n * 3; ++j)
        if (!std::isfinite(d[j])) throw std::invalid_argument("q must be finite");
    return d;
}

py::dict kinematics(const Parameters& p, const DoubleArray& q) {
    validate(p);
    py::ssize_t n;
    const double* d = gazes(q, n);
    py::array_t<double> length({n, py::ssize_t(kNumMuscles)});
    py::array_t<double> arms({n, py::ssize_t(kNumMuscles), py::ssize_t(3)});
    py::array_t<bool> wrap({n, py::ssize_t(kNumMuscles)});
    double* L = length.mutable_data();
    double* A = arms.mutable_data();
    bool* W = wrap.mutable_data();
    {
        py::gil_scoped_release release;
        for (py::ssize_t j = 0; j < n; ++j) {
            const SimTK::Vec3 qj(d[3 * j], d[3 * j + 1], d[3 * j + 2]);
            for (int i = 0; i < kNumMuscles; ++i) {
                const MuscleKinematics k = muscleKinematics(p, i, qj);
                L[j * kNumMuscles + i] = k.length;
                W[j * kNumMuscles + i] = k.wrapping;
                for (int c = 0; c < 3; ++c) A[(j * kNumMuscles + i) * 3 + c] = k.moment_arms[c];
            }
        }
    }
    py::dict out;
    out["path_length"] = length;
    out["moment_arm"] = arms;
    out["wrapping"] = wrap;
    return out;
}

py::array_t<double> lengtheningSpeeds(const Parameters& p, const DoubleArray& q, const DoubleArray& u) {
    validate(p);
    py::ssize_t n, nu;
    const double* dq = gazes(q, n);
    const double* du = gazes(u, nu);
    if (nu != n) throw std::invalid_argument("q and u must have the same shape");
    py::array_t<double> v({n, py::ssize_t(kNumMuscles)});
    double* V = v.mutable_data();
    py::gil_scoped_release release;
    for (py::ssize_t j = 0; j < n; ++j) {
        const SimTK::Vec3 qj(dq[3 * j], dq[3 * j + 1], dq[3 * j + 2]);
        const SimTK::Vec3 uj(du[3 * j], du[3 * j + 1], du[3 * j + 2]);
        for (int i = 0; i < kNumMuscles; ++i) V[j * kNumMuscles + i] = lengtheningSpeed(p, i, qj, uj);
    }
    return v;
}

py::dict path(const Parameters& p, int muscle, const std::array<double, 3>& q) {
    validate(p);
    if (muscle < 0 || muscle >= kNumMuscles) throw std::invalid_argument("muscle index must be in [0, 6)");
    const SimTK::Vec3 qv = toVec3(q);
    for (int k = 0; k < 3; ++k)
        if (!std::isfinite(qv[k])) throw std::invalid_argument("q must be finite");
    const MuscleParameters& mp = p.muscles[muscle];
    const SimTK::Vec3 ins = globeRotation(qv) * mp.insertion;
    const PathGeometry g = musclePath(mp.origin, mp.pulley, ins, p.wrap_spheres[mp.wrap_sphere].radius, p.wrap_arc);
    py::dict out;
    out["length"] = g.length;
    out["geodesic_length"] = g.geodesic_length;
    out["wrapping"] = g.wrapping;
    out["arc_angle"] = g.arc_angle;
    out["origin"] = toTuple(mp.origin);
    out["pulley"] = toTuple(mp.pulley);
    out["insertion"] = toTuple(ins);
    out["tangent_pulley_side"] = toTuple(g.tangent_pulley_side);
    out["tangent_insertion_side"] = toTuple(g.tangent_insertion_side);
    out["insertion_direction"] = toTuple(g.insertion_direction);
    return out;
}

}  // namespace

void bindKinematics(py::module_& m) {
    m.def("kinematics", &kinematics, py::arg("parameters"), py::arg("q"),
          "Path lengths (N, 6), moment arms (N, 6, 3) and wrap flags (N, 6) at gazes q (N, 3).");
    m.def("lengthening_speeds", &lengtheningSpeeds, py::arg("parameters"), py::arg("q"), py::arg("u"));
    m.def("path", &path, py::arg("parameters"), py::arg("muscle"), py::arg("q"),
          "Geometry of one muscle path in the head frame.");
    m.def("globe_rotation", [](const std::array<double, 3>& q) {
        const SimTK::Rotation R = globeRotation(toVec3(q));
        py::array_t<double> out({3, 3});
        for (int r = 0; r < 3; ++r)
            for (int c = 0; c < 3; ++c) out.mutable_at(r, c) = R[r][c];
        return out;
    });
}

}  // namespace eyesim_py
