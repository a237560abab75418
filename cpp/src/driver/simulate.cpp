#include "eyesim/driver/simulate.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "eyesim/engines/engine.h"
#include "eyesim/integrators/stepper.h"
#include "eyesim/physics/evaluate.h"

namespace eyesim {

std::string resolvedEngine(const SimulationOptions& o) {
    if (!o.engine.empty()) return o.engine;
    return isSimbodyIntegrator(o.integrator) ? "simbody" : "closed_form";
}

std::vector<double> outputTimes(double duration, double step) {
    const long n = static_cast<long>(std::floor(duration / step + 1e-9));
    std::vector<double> t;
    t.reserve(static_cast<std::size_t>(n) + 2);
    for (long k = 0; k <= n; ++k) t.push_back(k * step);
    if (duration - n * step > 1e-9 * step) t.push_back(duration);
    return t;
}

void validate(const SimulationOptions& o) {
    auto bad = [](const std::string& what) { throw std::invalid_argument(what); };
    if (!(std::isfinite(o.duration) && o.duration > 0)) bad("duration_s must be finite and > 0");
    if (!(std::isfinite(o.output_step) && o.output_step > 0)) bad("output_step_s must be finite and > 0");
    if (o.output_step > o.duration) bad("output_step_s must not exceed duration_s");
    if (!(o.accuracy > 0 && o.accuracy < 1)) bad("accuracy must be in (0, 1)");
    if (o.duration / o.output_step > 5e7) bad("duration_s / output_step_s gives more than 5e7 samples");
    for (int k = 0; k < 3; ++k)
        if (!std::isfinite(o.initial_q[k]) || !std::isfinite(o.initial_u[k])) bad("initial_q and initial_u must be finite");
    for (double a : o.initial_activation)
        if (!std::isnan(a) && !(a >= 0 && a <= 1)) bad("initial_activation must be in [0, 1]");
    if (o.max_steps < 0) bad("max_steps must be >= 0");
    const std::string engine = resolvedEngine(o);
    if (engine != "closed_form" && engine != "simbody") bad("engine must be closed_form or simbody, not '" + engine + "'");
    if (o.integrator != "rodas4" && o.integrator != "dopri5" && !isSimbodyIntegrator(o.integrator))
        bad("integrator must be one of rodas4, dopri5, rk-merson, rk3, rk-feldberg, cpodes, not '" + o.integrator + "'");
    if (isSimbodyIntegrator(o.integrator) && engine != "simbody")
        bad("integrator " + o.integrator + " is one of Simbody's and runs only on the simbody engine");
}

namespace {

// Writes one sample into row k of the preallocated arrays.
void store(SimulationResult& r, long k, double t, const EyeSample& s) {
    r.time[k] = t;
    for (int j = 0; j < 3; ++j) {
        r.q[3 * k + j] = s.q[j];
        r.u[3 * k + j] = s.u[j];
        if (r.has_desired) {
            r.desired_q[3 * k + j] = s.desired_q[j];
            r.desired_u[3 * k + j] = s.desired_u[j];
        }
    }
    for (int i = 0; i < kNumMuscles; ++i) {
        const long at = kNumMuscles * k + i;
        r.activation[at] = s.activation[i];
        r.excitation[at] = s.excitation[i];
    }
    r.samples = k + 1;
}

void allocate(SimulationResult& r, std::size_t n, bool desired) {
    r.time.assign(n, 0.0);
    for (auto* v : {&r.q, &r.u}) v->assign(3 * n, 0.0);
    for (auto* v : {&r.activation, &r.excitation}) v->assign(kNumMuscles * n, 0.0);
    r.has_desired = desired;
    if (desired) {
        r.desired_q.assign(3 * n, 0.0);
        r.desired_u.assign(3 * n, 0.0);
    }
}

// Drops the rows after the last one recorded.
void truncate(SimulationResult& r) {
    const std::size_t n = static_cast<std::size_t>(r.samples);
    r.time.resize(n);
    for (auto* v : {&r.q, &r.u, &r.desired_q, &r.desired_u})
        if (!v->empty()) v->resize(3 * n);
    for (auto* v : {&r.activation, &r.excitation}) v->resize(kNumMuscles * n);
}

}  // namespace

SimulationResult simulate(EyeModelPtr model, std::shared_ptr<const Controller> controller, const SimulationOptions& o) {
    validate(o);
    if (!model) throw std::invalid_argument("simulate needs a model");
    if (!controller) throw std::invalid_argument("simulate needs a controller");
    SimulationResult r;
    r.engine = resolvedEngine(o);
    r.integrator = o.integrator;
    const std::unique_ptr<EyeEngine> engine = makeEngine(r.engine, model, controller);
    const std::unique_ptr<Stepper> stepper = makeStepper(o.integrator, *engine, o.accuracy);
    const std::vector<double> times = outputTimes(o.duration, o.output_step);
    SimTK::Vec3 dq, du;
    allocate(r, times.size(), controller->desired(0.0, dq, du));

    std::vector<double> x(static_cast<std::size_t>(engine->size()));
    EyeSample sample;
    engine->initialState(0.0, o.initial_q, o.initial_u, o.initial_activation, x.data());
    engine->checkState(0.0, x.data());
    engine->sample(0.0, x.data(), sample);
    store(r, 0, 0.0, sample);
    try {
        stepper->initialize(0.0, x.data());
        const double end = times.back();
        for (std::size_t k = 1; k < times.size(); ++k) {
            while (stepper->time() < times[k]) {
                if (o.max_steps > 0 && stepper->stats().steps >= o.max_steps) {
                    std::ostringstream os;
                    os << "the step budget (max_steps = " << o.max_steps << ") ran out at t = " << stepper->time() << " s";
                    throw std::runtime_error(os.str());
                }
                if (o.interrupted && o.interrupted()) throw std::runtime_error("interrupted");
                stepper->step(end);
            }
            stepper->interpolate(times[k], x.data());
            for (double v : x)
                if (!std::isfinite(v)) throw std::runtime_error("the state became non-finite");
            engine->sample(times[k], x.data(), sample);
            store(r, static_cast<long>(k), times[k], sample);
        }
    } catch (const std::exception& e) {
        std::ostringstream os;
        os << e.what() << " (t = " << stepper->time() << " s)";
        r.failure = os.str();
    }
    truncate(r);
    if (o.outputs) {  // one pass of the kernel over the recorded states
        StateOutputs out = evaluateOutputs(*model, static_cast<std::size_t>(r.samples), r.q.data(), r.u.data(),
                                           r.activation.data());
        r.force = std::move(out.force);
        r.fiber_length = std::move(out.fiber_length);
        r.fiber_velocity = std::move(out.fiber_velocity);
        r.path_length = std::move(out.path_length);
        r.tissue_torque = std::move(out.tissue_torque);
    }
    const StepperStats st = stepper->stats();
    r.steps = st.steps;
    r.rejected_steps = st.rejected;
    r.rhs_evaluations = st.evaluations;
    r.jacobian_evaluations = st.jacobians;
    return r;
}

SimulationResult simulate(const Parameters& p, std::shared_ptr<const Controller> controller, const SimulationOptions& o) {
    return simulate(std::make_shared<const EyeModel>(p), std::move(controller), o);
}

}  // namespace eyesim
