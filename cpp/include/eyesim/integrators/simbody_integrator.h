// Simbody's own integrators (RK-Merson, RK3, RK-Feldberg, CPodes) stepping
// the simbody engine's state one internal step at a time, with a cubic
// Hermite interpolant of each step for the output grid.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <Simbody.h>

#include "eyesim/engines/simbody_engine.h"
#include "eyesim/integrators/stepper.h"

namespace eyesim {

class SimbodyIntegrator : public Stepper {
public:
    /// kind: rk-merson, rk3, rk-feldberg or cpodes.
    SimbodyIntegrator(SimbodyEngine& engine, const std::string& kind, double accuracy);
    void initialize(double t0, const double* x0) override;
    void step(double t_stop) override;
    double time() const override { return t1_; }
    const double* state() const override { return x1_.data(); }
    /// Cubic Hermite from the states and derivatives at both ends of the step.
    void interpolate(double t, double* x) const override;
    StepperStats stats() const override;
    const char* name() const override { return kind_.c_str(); }

private:
    SimbodyEngine& engine_;
    std::string kind_;
    std::unique_ptr<SimTK::Integrator> integ_;
    double t0_ = 0, t1_ = 0;
    std::vector<double> x0_, f0_, x1_, f1_;
};

}  // namespace eyesim
