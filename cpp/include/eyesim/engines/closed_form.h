// The closed-form engine: the eye's reduced equations (physics/evaluate.h)
// with the head fixed, and their exact Jacobian. About a microsecond per
// evaluation.
#pragma once

#include "eyesim/engines/engine.h"
#include "eyesim/physics/evaluate.h"

namespace eyesim {

class ClosedFormEngine : public EyeEngine {
public:
    /// Throws std::invalid_argument for a controller that reads a Simbody state.
    ClosedFormEngine(EyeModelPtr model, std::shared_ptr<const Controller> controller);
    int size() const override { return kStateSize; }
    void derivatives(double t, const double* x, double* xdot) override;
    void jacobian(double t, const double* x, double* dfdx, double* dfdt) override;
    void linearize(double t, const double* x, double* f, double* dfdx, double* dfdt) override;
    void initialState(double t0, const SimTK::Vec3& q0, const SimTK::Vec3& u0,
                      const std::array<double, kNumMuscles>& activation, double* x) override;
    void sample(double t, const double* x, EyeSample& out) override;
    const char* name() const override { return "closed_form"; }

private:
    void excitations(double t, const double* x, Excitations& e, ControlInput& in) const;
    EyeData data_;
};

}  // namespace eyesim
