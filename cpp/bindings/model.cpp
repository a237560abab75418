// The compiled model: built (validated, curves and path constants) once from
// plain data; every algorithm binding takes it.
#include "bindings.h"

namespace eyesim_py {

using namespace eyesim;

const double* gazeRows(const DoubleArray& q, py::ssize_t& n, const char* name) {
    if (q.ndim() != 2 || q.shape(1) != 3) throw py::value_error(std::string(name) + " must have shape (N, 3)");
    n = q.shape(0);
    return q.data();
}

void bindModel(py::module_& m) {
    py::class_<EyeModel, std::shared_ptr<EyeModel>>(m, "EyeModel")
        .def(py::init([](const py::dict& d) { return std::make_shared<EyeModel>(parametersFromDict(d)); }),
             py::arg("parameters"), "Validate and build from plain data (ValueError naming a bad field).")
        .def_property_readonly("parameters", [](const EyeModel& e) { return parametersToDict(e.parameters()); })
        .def_property_readonly("inertia", &EyeModel::inertia, "kg m^2")
        .def_property_readonly("state_size", &EyeModel::stateSize);
}

}  // namespace eyesim_py
