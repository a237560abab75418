#include "eyesim/engines/engine.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "eyesim/engines/closed_form.h"
#include "eyesim/engines/simbody_engine.h"
#include "eyesim/physics/globe.h"
#include "eyesim/physics/muscle.h"

namespace eyesim {

void OdeSystem::jacobian(double t, const double* x, double* dfdx, double* dfdt) {
    const int n = size();
    std::vector<double> xp(x, x + n), fp(n), fm(n);
    for (int j = 0; j < n; ++j) {
        const double h = 1e-6 * std::max(1.0, std::abs(x[j]));
        xp[j] = x[j] + h;
        derivatives(t, xp.data(), fp.data());
        xp[j] = x[j] - h;
        derivatives(t, xp.data(), fm.data());
        xp[j] = x[j];
        for (int i = 0; i < n; ++i) dfdx[i * n + j] = (fp[i] - fm[i]) / (2 * h);
    }
    const double h = 1e-6 * std::max(1.0, std::abs(t));
    derivatives(t + h, x, fp.data());
    derivatives(t - h, x, fm.data());
    for (int i = 0; i < n; ++i) dfdt[i] = (fp[i] - fm[i]) / (2 * h);
}

EyeEngine::EyeEngine(EyeModelPtr model, std::shared_ptr<const Controller> controller)
    : model_(std::move(model)), controller_(std::move(controller)) {
    if (!model_) throw std::invalid_argument("an engine needs a model");
    if (!controller_) throw std::invalid_argument("an engine needs a controller");
}

void EyeEngine::checkState(double t, const double* x) const { checkSingularity(x[kQ + 1], t); }

void EyeEngine::breakpoints(double t0, double t1, const double* x, std::vector<Breakpoint>& out) {
    kinks_.clear();
    controller_->breakpoints(t0, t1, kinks_);
    for (const Kink& k : kinks_) {
        double sharp = 0;
        for (int i = 0; i < kNumMuscles; ++i) {
            const double a = x[kActivation + i];
            double da, du;  // the larger of the two sides' rates: a kink may switch between them
            activationRatePartials(model_->muscle(i), a, a + 1e-9, da, du);
            double da2, du2;
            activationRatePartials(model_->muscle(i), a, a - 1e-9, da2, du2);
            sharp = std::max(sharp, std::max(du, du2) * std::abs(k.slope_jump[i]) / (1 + std::abs(a)));
        }
        out.push_back({k.time, sharp});
    }
}

void EyeEngine::desired(double t, EyeSample& out) const {
    out.has_desired = controller_->desired(t, out.desired_q, out.desired_u);
}

void fillSample(const double* x, const Excitations& e, EyeSample& out) {
    for (int k = 0; k < 3; ++k) {
        out.q[k] = x[kQ + k];
        out.u[k] = x[kU + k];
    }
    for (int i = 0; i < kNumMuscles; ++i) {
        if (!std::isfinite(e[i])) throw std::runtime_error("the controller returned a non-finite excitation");
        // activations and excitations are reported as the muscles use them
        out.activation[i] = std::min(1.0, std::max(0.0, x[kActivation + i]));
        out.excitation[i] = clampExcitation(e[i]);
    }
}

std::unique_ptr<EyeEngine> makeEngine(const std::string& name, EyeModelPtr model,
                                      std::shared_ptr<const Controller> controller) {
    if (name == "closed_form") return std::make_unique<ClosedFormEngine>(std::move(model), std::move(controller));
    if (name == "simbody") return std::make_unique<SimbodyEngine>(std::move(model), std::move(controller));
    throw std::invalid_argument("engine must be closed_form or simbody, not '" + name + "'");
}

}  // namespace eyesim
