#include "bindings.h"

#include <cmath>
#include <stdexcept>

#include "callback.h"
#include "eyesim/controller.h"
#include "eyesim/plant.h"

namespace eyesim_py {

using namespace eyesim;

void CallbackController::computeExcitations(const ControlInput& in, Excitations& out) const {
    py::gil_scoped_acquire gil;
    if (pending_) throw std::runtime_error("callback controller failed earlier in this run");
    try {
        const SimTK::Vec3 &q = in.q, &u = in.u;
        py::array_t<double> qa(3), ua(3);
        for (int k = 0; k < 3; ++k) { qa.mutable_at(k) = q[k]; ua.mutable_at(k) = u[k]; }
        py::object r = fn_(in.time, qa, ua);
        auto arr = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(r);
        if (!arr || arr.size() != kNumMuscles)
            throw py::value_error("callback controller must return 6 excitations (LR, MR, SR, IR, SO, IO)");
        for (int i = 0; i < kNumMuscles; ++i) {
            out[i] = arr.data()[i];
            if (!std::isfinite(out[i])) throw py::value_error("callback controller returned a non-finite excitation");
        }
    } catch (py::error_already_set& e) {
        pending_ = std::make_shared<py::error_already_set>(std::move(e));
        throw std::runtime_error("callback controller raised a Python exception");
    } catch (const py::builtin_exception& e) {
        e.set_error();
        pending_ = std::make_shared<py::error_already_set>();
        throw std::runtime_error("callback controller raised a Python exception");
    }
}

void CallbackController::rethrowPending() const {
    if (!pending_) return;
    std::shared_ptr<py::error_already_set> e = std::move(pending_);
    pending_.reset();
    throw *e;
}

void bindControllers(py::module_& m) {
    py::class_<Controller, std::shared_ptr<Controller>>(m, "Controller")
        .def("desired", [](const Controller& c, double t) -> py::object {
            SimTK::Vec3 q(0), u(0);
            if (!c.desired(t, q, u)) return py::none();
            return py::make_tuple(toTuple(q), toTuple(u));
        });

    py::class_<ConstantExcitation, Controller, std::shared_ptr<ConstantExcitation>>(m, "ConstantExcitation")
        .def(py::init<const Excitations&>(), py::arg("excitation"));

    py::class_<PDGains>(m, "PDGains")
        .def(py::init<>())
        .def_readwrite("kp_horizontal", &PDGains::kp_horizontal)
        .def_readwrite("kd_horizontal", &PDGains::kd_horizontal)
        .def_readwrite("kp_vertical", &PDGains::kp_vertical)
        .def_readwrite("kd_vertical", &PDGains::kd_vertical)
        .def_readwrite("kp_torsion", &PDGains::kp_torsion)
        .def_readwrite("kd_torsion", &PDGains::kd_torsion);

    py::class_<FixationController, Controller, std::shared_ptr<FixationController>>(m, "FixationController")
        .def(py::init<double, double, double, double, const PDGains&>(), py::arg("horizontal"),
             py::arg("vertical"), py::arg("velocity"), py::arg("onset"), py::arg("gains"));

    py::class_<GazePlan, Controller, std::shared_ptr<GazePlan>>(m, "GazePlan")
        .def(py::init([](const std::vector<std::array<double, 3>>& rows, double velocity, const PDGains& g) {
                 std::vector<GazePlan::Fixation> f;
                 for (const auto& r : rows) f.push_back({r[0], r[1], r[2]});
                 return std::make_shared<GazePlan>(std::move(f), velocity, g);
             }),
             py::arg("fixations"), py::arg("velocity"), py::arg("gains"));

    py::class_<PrescribedExcitation, Controller, std::shared_ptr<PrescribedExcitation>>(m, "PrescribedExcitation")
        .def(py::init([](const DoubleArray& t, const DoubleArray& e) {
                 if (t.ndim() != 1) throw std::invalid_argument("time_s must be 1-D");
                 if (e.ndim() != 2 || e.shape(1) != kNumMuscles || e.shape(0) != t.shape(0))
                     throw std::invalid_argument("excitation must have shape (len(time_s), 6)");
                 return std::make_shared<PrescribedExcitation>(std::vector<double>(t.data(), t.data() + t.size()),
                                                               std::vector<double>(e.data(), e.data() + e.size()));
             }),
             py::arg("time"), py::arg("excitation"))
        .def("at", [](const PrescribedExcitation& c, double t) {
            Excitations e;
            c.at(t, e);
            return e;
        });

    py::class_<CallbackController, Controller, std::shared_ptr<CallbackController>>(m, "CallbackController")
        .def(py::init<py::function>(), py::arg("fn"));
}

}  // namespace eyesim_py
