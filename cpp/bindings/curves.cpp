#include "bindings.h"

#include <cmath>
#include <vector>

#include "eyesim/curves.h"

namespace eyesim_py {

using namespace eyesim;

namespace {
// Elementwise over an array of any shape.
py::array_t<double> evaluate(const SmoothSegmentedCurve& c, const DoubleArray& x, int order) {
    if (order < 0 || order > 2) throw std::invalid_argument("order must be 0, 1 or 2");
    std::vector<py::ssize_t> shape(x.shape(), x.shape() + x.ndim());
    py::array_t<double> y(shape);
    const double* in = x.data();
    double* out = y.mutable_data();
    for (py::ssize_t j = 0; j < x.size(); ++j) {
        if (!std::isfinite(in[j])) throw std::invalid_argument("curve argument must be finite");
        out[j] = c.derivative(in[j], order);
    }
    return y;
}
}  // namespace

void bindCurves(py::module_& m) {
    py::class_<SmoothSegmentedCurve>(m, "Curve")
        .def("value", [](const SmoothSegmentedCurve& c, const DoubleArray& x) { return evaluate(c, x, 0); },
             py::arg("x"))
        .def("derivative", &evaluate, py::arg("x"), py::arg("order") = 1)
        .def_property_readonly("domain", [](const SmoothSegmentedCurve& c) { return py::make_tuple(c.xBegin(), c.xEnd()); })
        .def_property_readonly("num_sections", &SmoothSegmentedCurve::numSections);
    m.def("active_force_length_curve", &activeForceLengthCurve);
    m.def("passive_force_length_curve", &passiveForceLengthCurve);
    m.def("force_velocity_curve", &forceVelocityCurve);
    m.def("resolved_passive_parameters", &resolvedPassiveParameters);
}

}  // namespace eyesim_py
