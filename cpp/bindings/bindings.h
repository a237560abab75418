// Shared declarations of the binding files (one file per concern).
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <SimTKcommon.h>

namespace eyesim_py {

namespace py = pybind11;

void bindParameters(py::module_& m);
void bindKinematics(py::module_& m);
void bindCurves(py::module_& m);
void bindControllers(py::module_& m);
void bindSimulation(py::module_& m);

inline py::tuple toTuple(const SimTK::Vec3& v) { return py::make_tuple(v[0], v[1], v[2]); }
inline SimTK::Vec3 toVec3(const std::array<double, 3>& a) { return SimTK::Vec3(a[0], a[1], a[2]); }

using DoubleArray = py::array_t<double, py::array::c_style | py::array::forcecast>;

}  // namespace eyesim_py
