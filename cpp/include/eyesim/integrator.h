// An explicit embedded Runge-Kutta integrator for the standalone plant:
// Dormand-Prince 5(4) with error control and continuous (dense) output, so that
// outputs at fixed times cost no extra steps.
#pragma once

#include <functional>
#include <string>
#include <vector>

namespace eyesim {

class Dopri5 {
public:
    using Rhs = std::function<void(double t, const double* x, double* xdot)>;

    /// `accuracy`: relative tolerance; the absolute one is the same (unit
    /// scales: rad, rad/s, activation), as Simbody's unit-weight default.
    Dopri5(int n, Rhs f, double accuracy);

    void initialize(double t0, const double* x0);
    /// Takes one accepted step (rejecting and retrying as needed). Throws
    /// std::runtime_error if the step size underflows or the state is not finite.
    void step();
    double time() const { return t_; }
    const double* state() const { return x_.data(); }
    /// The state at t within the last accepted step, 4th-order accurate.
    void interpolate(double t, double* x) const;

    long steps() const { return steps_; }
    long attempts() const { return attempts_; }
    long evaluations() const { return evals_; }

private:
    void stages(double h);  // the six new stages of a trial step of size h
    double norm(const std::vector<double>& e, const std::vector<double>& a, const std::vector<double>& b) const;
    int n_;
    Rhs f_;
    double tol_;
    double t_ = 0, h_ = 0, tPrev_ = 0, hPrev_ = 0;
    std::vector<double> x_, xNew_, k1_, k2_, k3_, k4_, k5_, k6_, k7_, tmp_, err_;
    std::vector<double> r1_, r2_, r3_, r4_, r5_;  // dense-output coefficients of the last step
    long steps_ = 0, attempts_ = 0, evals_ = 0;
    std::string lastDomainError_;
};

}  // namespace eyesim
