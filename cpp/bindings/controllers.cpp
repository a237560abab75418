// The C++ controllers, constructed from checked Python arguments.
#include "bindings.h"
#include "callback.h"
#include "eyesim/control/controller.h"
#include "eyesim/control/fixation.h"
#include "eyesim/control/prescribed.h"

namespace eyesim_py {

using namespace eyesim;

void bindControllers(py::module_& m) {
    py::class_<Controller, std::shared_ptr<Controller>>(m, "Controller")
        .def("desired", [](const Controller& c, double t) -> py::object {
            SimTK::Vec3 q(0), u(0);
            if (!c.desired(t, q, u)) return py::none();
            return py::make_tuple(toTuple(q), toTuple(u));
        })
        .def("excitations", [](const Controller& c, double t, const std::array<double, 3>& q,
                               const std::array<double, 3>& u) {
            ControlInput in;
            in.time = t;
            in.q = toVec3(q);
            in.u = toVec3(u);
            Excitations e;
            c.computeExcitations(in, e);
            return e;
        }, py::arg("t"), py::arg("q"), py::arg("u"))
        .def("breakpoints", [](const Controller& c, double t0, double t1) {
            std::vector<Kink> kinks;
            c.breakpoints(t0, t1, kinks);
            py::list out;
            for (const Kink& k : kinks) out.append(py::make_tuple(k.time, k.slope_jump));
            return out;
        }, "The kinks in (t0, t1]: (time, the six excitation slopes' jumps).");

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
                 if (t.ndim() != 1) throw py::value_error("time_s must be 1-D");
                 if (e.ndim() != 2 || e.shape(1) != kNumMuscles || e.shape(0) != t.shape(0))
                     throw py::value_error("excitation must have shape (len(time_s), 6)");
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
