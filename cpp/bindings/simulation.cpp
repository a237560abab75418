// simulate(): options in, numpy arrays out (the result's storage adopted, not
// copied). The run releases the GIL; Ctrl-C (in the main thread) and a
// CancelToken (from any thread) stop it within one step.
#include <atomic>
#include <chrono>

#include "bindings.h"
#include "callback.h"
#include "eyesim/driver/simulate.h"

namespace eyesim_py {

using namespace eyesim;

namespace {

struct CancelToken {
    std::atomic<bool> flag{false};
};

py::dict simulate(std::shared_ptr<const EyeModel> model, std::shared_ptr<const Controller> controller, double duration,
                  double output_step, double accuracy, const std::string& engine, const std::string& integrator,
                  const std::array<double, 3>& initial_q, const std::array<double, 3>& initial_u,
                  const std::array<double, kNumMuscles>& initial_activation, long max_steps, bool outputs,
                  std::shared_ptr<CancelToken> cancel) {
    SimulationOptions o;
    o.duration = duration;
    o.output_step = output_step;
    o.accuracy = accuracy;
    o.engine = engine;
    o.integrator = integrator;
    o.initial_q = toVec3(initial_q);
    o.initial_u = toVec3(initial_u);
    o.initial_activation = initial_activation;
    o.max_steps = max_steps;
    o.outputs = outputs;
    validate(o);
    // a callback gets an error slot of its own for this run
    std::shared_ptr<const CallbackController> callback;
    if (auto cb = std::dynamic_pointer_cast<const CallbackController>(controller)) {
        callback = cb->forRun();
        controller = callback;
    }
    // signals reach Python only in the main thread and with the GIL: look
    // every 50 ms of wall time, the cancel flag at every step
    std::unique_ptr<py::error_already_set> signal;
    auto next = std::chrono::steady_clock::now();
    o.interrupted = [&]() {
        if (cancel && cancel->flag.load(std::memory_order_relaxed)) return true;
        const auto now = std::chrono::steady_clock::now();
        if (now < next) return false;
        next = now + std::chrono::milliseconds(50);
        py::gil_scoped_acquire gil;
        if (PyErr_CheckSignals() != 0) {
            signal = std::make_unique<py::error_already_set>();
            return true;
        }
        return false;
    };
    SimulationResult r;
    try {
        py::gil_scoped_release release;
        r = eyesim::simulate(std::move(model), std::move(controller), o);
    } catch (const std::exception&) {
        if (callback) callback->rethrowPending();  // the Python exception, not our wrapper
        throw;
    }
    if (signal) throw *signal;
    if (callback) callback->rethrowPending();
    const py::ssize_t n = r.samples, m = kNumMuscles;
    py::dict out;
    out["time"] = adopt(std::move(r.time), {n});
    out["q"] = adopt(std::move(r.q), {n, 3});
    out["u"] = adopt(std::move(r.u), {n, 3});
    out["activation"] = adopt(std::move(r.activation), {n, m});
    out["excitation"] = adopt(std::move(r.excitation), {n, m});
    if (outputs) {
        out["tissue_torque"] = adopt(std::move(r.tissue_torque), {n, 3});
        out["force"] = adopt(std::move(r.force), {n, m});
        out["fiber_length"] = adopt(std::move(r.fiber_length), {n, m});
        out["fiber_velocity"] = adopt(std::move(r.fiber_velocity), {n, m});
        out["path_length"] = adopt(std::move(r.path_length), {n, m});
    }
    if (r.has_desired) {
        out["desired_q"] = adopt(std::move(r.desired_q), {n, 3});
        out["desired_u"] = adopt(std::move(r.desired_u), {n, 3});
    }
    py::dict stats;
    stats["engine"] = r.engine;
    stats["integrator"] = r.integrator;
    stats["steps"] = r.steps;
    stats["rejected_steps"] = r.rejected_steps;
    stats["rhs_evaluations"] = r.rhs_evaluations;
    stats["jacobian_evaluations"] = r.jacobian_evaluations;
    out["stats"] = stats;
    out["failure"] = r.failure;
    return out;
}

}  // namespace

void bindSimulation(py::module_& m) {
    py::class_<CancelToken, std::shared_ptr<CancelToken>>(m, "CancelToken", "Stops the runs that hold it, from any thread.")
        .def(py::init<>())
        .def("cancel", [](CancelToken& t) { t.flag.store(true); })
        .def_property_readonly("cancelled", [](const CancelToken& t) { return t.flag.load(); });
    m.def("resolved_engine", [](const std::string& engine, const std::string& integrator) {
        SimulationOptions o;
        o.engine = engine;
        o.integrator = integrator;
        return resolvedEngine(o);
    });
    m.def("output_times", &outputTimes, py::arg("duration"), py::arg("output_step"));
    m.def("simulate", &simulate, py::arg("model"), py::arg("controller"), py::arg("duration"), py::arg("output_step"),
          py::arg("accuracy"), py::arg("engine"), py::arg("integrator"), py::arg("initial_q"), py::arg("initial_u"),
          py::arg("initial_activation"), py::arg("max_steps") = 0, py::arg("outputs") = true,
          py::arg("cancel") = nullptr);
}

}  // namespace eyesim_py
