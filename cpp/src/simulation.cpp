#include "eyesim/simulation.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "eyesim/dynamics.h"
#include "eyesim/integrator.h"
#include "eyesim/plant.h"

namespace eyesim {

using namespace SimTK;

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
    if (o.integrator != "rk-merson" && o.integrator != "rk3" && o.integrator != "rk-feldberg" &&
        o.integrator != "cpodes" && o.integrator != "dopri5")
        bad("integrator must be one of rk-merson, rk3, rk-feldberg, cpodes (Simbody), dopri5 (standalone fast path)");
}

namespace {

// Activations are reported as the muscles use them (see fiberState).
double clampActivation(double a) { return std::min(1.0, std::max(0.0, a)); }

std::unique_ptr<Integrator> makeIntegrator(const std::string& name, const MultibodySystem& system) {
    if (name == "rk3") return std::make_unique<RungeKutta3Integrator>(system);
    if (name == "rk-feldberg") return std::make_unique<RungeKuttaFeldbergIntegrator>(system);
    if (name == "cpodes") return std::make_unique<CPodesIntegrator>(system, CPodes::BDF, CPodes::Newton);
    return std::make_unique<RungeKuttaMersonIntegrator>(system);
}

// One output sample, whichever engine produced it.
void append(SimulationResult& r, double t, const Vec3& q, const Vec3& u, const double* activation,
            const PlantOutputs& out, const Controller* c) {
    r.time.push_back(t);
    for (int k = 0; k < kNumCoordinates; ++k) {
        r.q.push_back(q[k]);
        r.u.push_back(u[k]);
        r.tissue_torque.push_back(out.tissue_torque[k]);
    }
    for (int i = 0; i < kNumMuscles; ++i) {
        r.activation.push_back(clampActivation(activation[i]));
        r.excitation.push_back(out.excitation[i]);
        r.force.push_back(out.fiber[i].tension);
        r.fiber_length.push_back(out.fiber[i].fiber_length);
        r.fiber_velocity.push_back(out.fiber[i].fiber_velocity);
        r.path_length.push_back(out.path_length[i]);
    }
    Vec3 dq(0), du(0);
    if (c && c->desired(t, dq, du)) {
        r.has_desired = true;
        for (int k = 0; k < 3; ++k) { r.desired_q.push_back(dq[k]); r.desired_u.push_back(du[k]); }
    }
}

// A sample of the EyePlant on Simbody (state realized to Dynamics).
void record(const EyePlant& eye, const State& s, const Controller* c, SimulationResult& r) {
    PlantOutputs out;
    double a[kNumMuscles];
    for (int i = 0; i < kNumMuscles; ++i) {
        out.fiber[i] = eye.fiber(s, i);
        out.excitation[i] = eye.excitation(s, i);
        out.path_length[i] = out.fiber[i].fiber_length + eye.parameters().muscles[i].tendon_slack_length;
        a[i] = eye.activation(s, i);
    }
    for (int k = 0; k < kNumCoordinates; ++k) out.tissue_torque[k] = eye.tissueTorque(s, k);
    append(r, s.getTime(), eye.coordinates(s), eye.speeds(s), a, out, c);
}

// The standalone fast path: the closed-form right-hand side and Dormand-Prince
// with dense output (outputs cost no steps).
SimulationResult simulateStandalone(const Parameters& p, std::shared_ptr<const Controller> controller,
                                    const SimulationOptions& o) {
    const PlantModel model(p);
    const Controller& c = *controller;
    double x[kStateSize];
    for (int k = 0; k < 3; ++k) { x[k] = o.initial_q[k]; x[3 + k] = o.initial_u[k]; }
    for (int i = 0; i < kNumMuscles; ++i) x[6 + i] = 0;
    PlantOutputs out;
    double xd[kStateSize];
    plantDerivatives(model, c, 0.0, x, xd, &out);
    for (int i = 0; i < kNumMuscles; ++i)
        x[6 + i] = std::isnan(o.initial_activation[i]) ? out.excitation[i] : o.initial_activation[i];

    const long n = static_cast<long>(std::floor(o.duration / o.output_step + 1e-9));
    SimulationResult r;
    auto record = [&](double t, const double* s) {
        plantDerivatives(model, c, t, s, xd, &out);
        append(r, t, Vec3(s[0], s[1], s[2]), Vec3(s[3], s[4], s[5]), s + 6, out, &c);
    };
    Dopri5 integ(kStateSize, [&](double t, const double* s, double* d) { plantDerivatives(model, c, t, s, d); },
                 o.accuracy);
    integ.initialize(0.0, x);
    record(0.0, x);
    double xi[kStateSize];
    try {
        for (long k = 1; k <= n; ++k) {
            const double t = k * o.output_step;
            while (integ.time() < t) integ.step();
            integ.interpolate(t, xi);
            record(t, xi);
        }
    } catch (const std::exception& e) {
        std::ostringstream os;
        os << e.what() << " (t = " << integ.time() << " s)";
        r.failure = os.str();
    }
    r.steps = integ.steps();
    r.step_attempts = integ.attempts();
    r.rhs_evaluations = integ.evaluations();
    return r;
}

}  // namespace

SimulationResult simulate(const Parameters& p, std::shared_ptr<const Controller> controller,
                          const SimulationOptions& o) {
    validate(o);
    if (!controller) throw std::invalid_argument("simulate needs a controller");
    if (o.integrator == "dopri5") return simulateStandalone(p, std::move(controller), o);
    MultibodySystem system;
    SimbodyMatterSubsystem matter(system);
    GeneralForceSubsystem forces(system);
    EyePlant eye(matter, forces, matter.Ground(), Transform(), p);
    eye.setController(controller);
    State state = system.realizeTopology();
    eye.setCoordinates(state, o.initial_q);
    eye.setSpeeds(state, o.initial_u);
    // Start the activations at equilibrium with the starting excitations, so
    // that an eye meant to hold still does not jerk while they rise from 0.
    eye.setActivationsToEquilibrium(state);
    for (int i = 0; i < kNumMuscles; ++i)
        if (!std::isnan(o.initial_activation[i])) eye.setActivation(state, i, o.initial_activation[i]);

    std::unique_ptr<Integrator> integ = makeIntegrator(o.integrator, system);
    integ->setAccuracy(o.accuracy);
    integ->setAllowInterpolation(false);
    integ->setProjectEveryStep(false);
    // a trial step outside the model (near the mobilizer singularity) throws and
    // Simbody retries shorter; without a floor it would retry for ever
    integ->setMinimumStepSize(1e-11);
    integ->initialize(state);

    const long n = static_cast<long>(std::floor(o.duration / o.output_step + 1e-9));
    SimulationResult r;
    r.time.reserve(n + 1);
    system.realize(integ->getState(), Stage::Dynamics);
    record(eye, integ->getState(), controller.get(), r);
    for (long k = 1; k <= n; ++k) {
        const double t = k * o.output_step;
        try {
            // The first call only reports the start of the interval; step limits return early too.
            while (integ->getTime() < t && !integ->isSimulationOver()) integ->stepTo(t);
        } catch (const std::exception& e) {
            r.failure = e.what();
            break;
        }
        if (integ->isSimulationOver() && integ->getTime() < t) {
            std::ostringstream os;
            os << "integration stopped at t = " << integ->getTime() << " s: "
               << Integrator::getTerminationReasonString(integ->getTerminationReason());
            r.failure = os.str();
            break;
        }
        const State& s = integ->getState();
        system.realize(s, Stage::Dynamics);
        record(eye, s, controller.get(), r);
        bool finite = true;
        for (int j = 0; j < 3; ++j) finite = finite && std::isfinite(r.q[r.q.size() - 1 - j]) && std::isfinite(r.u[r.u.size() - 1 - j]);
        if (!finite) {
            std::ostringstream os;
            os << "state became non-finite at t = " << t << " s";
            r.failure = os.str();
            break;
        }
    }
    r.steps = integ->getNumStepsTaken();
    r.step_attempts = integ->getNumStepsAttempted();
    r.rhs_evaluations = integ->getNumRealizations();
    return r;
}

}  // namespace eyesim

namespace eyesim {

MuscleEvaluation evaluateMuscles(const Parameters& p, const Vec3& q, const Vec3& u,
                                 const std::array<double, kNumMuscles>& activation) {
    MultibodySystem system;
    SimbodyMatterSubsystem matter(system);
    GeneralForceSubsystem forces(system);
    EyePlant eye(matter, forces, matter.Ground(), Transform(), p);
    State s = system.realizeTopology();
    eye.setCoordinates(s, q);
    eye.setSpeeds(s, u);
    for (int i = 0; i < kNumMuscles; ++i) eye.setActivation(s, i, activation[i]);
    system.realize(s, Stage::Dynamics);
    MuscleEvaluation e;
    for (int i = 0; i < kNumMuscles; ++i) {
        e.tension[i] = eye.force(s, i);
        e.generalized_force[i] = eye.muscleGeneralizedForce(s, i);
        e.lengthening_speed[i] = eye.lengtheningSpeed(s, i);
    }
    return e;
}

}  // namespace eyesim
