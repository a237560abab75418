#include "bindings.h"

#include <chrono>
#include <cmath>

#include "callback.h"
#include "eyesim/controller.h"
#include "eyesim/dynamics.h"
#include "eyesim/simulation.h"
#include "eyesim/statics.h"

namespace eyesim_py {

using namespace eyesim;

namespace {

py::array_t<double> rows(const std::vector<double>& v, py::ssize_t n, py::ssize_t width) {
    py::array_t<double> a({n, width});
    std::copy(v.begin(), v.begin() + n * width, a.mutable_data());
    return a;
}

py::dict simulate(const Parameters& p, std::shared_ptr<const Controller> controller, double duration,
                  double output_step, double accuracy, const std::string& integrator,
                  const std::array<double, 3>& initial_q, const std::array<double, 3>& initial_u,
                  const std::array<double, kNumMuscles>& initial_activation) {
    SimulationOptions o;
    o.duration = duration;
    o.output_step = output_step;
    o.accuracy = accuracy;
    o.integrator = integrator;
    o.initial_q = toVec3(initial_q);
    o.initial_u = toVec3(initial_u);
    o.initial_activation = initial_activation;
    validate(o);
    validate(p);
    SimulationResult r;
    auto callback = std::dynamic_pointer_cast<const CallbackController>(controller);
    try {
        py::gil_scoped_release release;
        r = eyesim::simulate(p, std::move(controller), o);
    } catch (const std::exception&) {
        if (callback) callback->rethrowPending();  // the Python exception, not our wrapper
        throw;
    }
    if (callback) callback->rethrowPending();
    const py::ssize_t n = static_cast<py::ssize_t>(r.time.size());
    py::dict out;
    out["time"] = py::array_t<double>(n, r.time.data());
    out["q"] = rows(r.q, n, 3);
    out["u"] = rows(r.u, n, 3);
    out["tissue_torque"] = rows(r.tissue_torque, n, 3);
    out["activation"] = rows(r.activation, n, kNumMuscles);
    out["excitation"] = rows(r.excitation, n, kNumMuscles);
    out["force"] = rows(r.force, n, kNumMuscles);
    out["fiber_length"] = rows(r.fiber_length, n, kNumMuscles);
    out["fiber_velocity"] = rows(r.fiber_velocity, n, kNumMuscles);
    out["path_length"] = rows(r.path_length, n, kNumMuscles);
    if (r.has_desired) {
        out["desired_q"] = rows(r.desired_q, n, 3);
        out["desired_u"] = rows(r.desired_u, n, 3);
    }
    out["steps"] = r.steps;
    out["step_attempts"] = r.step_attempts;
    out["rhs_evaluations"] = r.rhs_evaluations;
    out["failure"] = r.failure;
    return out;
}

}  // namespace

void bindSimulation(py::module_& m) {
    m.def("evaluate_muscles", [](const Parameters& p, const std::array<double, 3>& q, const std::array<double, 3>& u,
                                 const std::array<double, kNumMuscles>& a) {
        validate(p);
        for (int k = 0; k < 3; ++k)
            if (!std::isfinite(q[k]) || !std::isfinite(u[k])) throw std::invalid_argument("q and u must be finite");
        for (double x : a)
            if (!(x >= 0 && x <= 1)) throw std::invalid_argument("activation must be in [0, 1]");
        const MuscleEvaluation e = evaluateMuscles(p, toVec3(q), toVec3(u), a);
        py::array_t<double> gf({kNumMuscles, 3});
        for (int i = 0; i < kNumMuscles; ++i)
            for (int k = 0; k < 3; ++k) gf.mutable_at(i, k) = e.generalized_force[i][k];
        py::dict out;
        out["tension"] = py::array_t<double>(kNumMuscles, e.tension.data());
        out["generalized_force"] = gf;
        out["lengthening_speed"] = py::array_t<double>(kNumMuscles, e.lengthening_speed.data());
        return out;
    });

    m.def("time_derivatives", [](const Parameters& p, std::shared_ptr<const Controller> c, long n) {
        // Wall time of one right-hand-side evaluation of the closed-form plant
        // (for bench/kernels.py; measured in C++ so Python's overhead is not in it).
        if (!c) throw std::invalid_argument("controller must not be None");
        if (n < 1 || n > 100000000) throw std::invalid_argument("n must be in [1, 1e8]");
        const PlantModel model(p);
        double x[kStateSize] = {0.1, -0.05, 0.02, 1.0, -0.5, 0.2, 0.1, 0.2, 0.1, 0.05, 0.02, 0.03};
        double xd[kStateSize];
        double sink = 0;
        py::gil_scoped_release release;
        const auto t0 = std::chrono::steady_clock::now();
        for (long k = 0; k < n; ++k) {
            x[0] = 0.1 + 1e-9 * static_cast<double>(k % 7);  // defeat hoisting
            plantDerivatives(model, *c, 0.3, x, xd);
            sink += xd[3];
        }
        const auto t1 = std::chrono::steady_clock::now();
        volatile double keep = sink;
        (void)keep;
        return std::chrono::duration<double>(t1 - t0).count() / static_cast<double>(n);
    }, py::arg("parameters"), py::arg("controller"), py::arg("n"));

    m.def("static_fixation", [](const Parameters& p, const std::array<double, 3>& q) {
        const StaticFixation f = staticFixation(p, toVec3(q));
        py::dict out;
        out["activation"] = py::array_t<double>(kNumMuscles, f.activation.data());
        out["force"] = py::array_t<double>(kNumMuscles, f.force.data());
        out["residual"] = py::array_t<double>(3, &f.residual[0]);
        out["cost"] = f.cost;
        return out;
    }, py::arg("parameters"), py::arg("q"));

    m.def("simulate", &simulate, py::arg("parameters"), py::arg("controller"), py::arg("duration"),
          py::arg("output_step"), py::arg("accuracy"), py::arg("integrator"), py::arg("initial_q"),
          py::arg("initial_u"), py::arg("initial_activation"));
}

}  // namespace eyesim_py
