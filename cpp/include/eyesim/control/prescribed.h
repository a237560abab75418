// Excitations from a table, as OpenSim's PrescribedController with
// PiecewiseLinearFunctions.
#pragma once

#include <vector>

#include "eyesim/control/controller.h"

namespace eyesim {

/// Excitations linearly interpolated in time and held constant outside the table.
class PrescribedExcitation : public Controller {
public:
    /// time strictly increasing; values row-major (time.size() x 6).
    PrescribedExcitation(std::vector<double> time, std::vector<double> values);
    void computeExcitations(const ControlInput& in, Excitations& out) const override;
    void computeExcitationPartials(const ControlInput& in, ExcitationPartials& out) const override;
    void breakpoints(double t0, double t1, std::vector<Kink>& out) const override;
    void at(double t, Excitations& out) const;

private:
    // the segment holding t (weights of rows j0 and j1) and its slope
    void segment(double t, std::size_t& j0, std::size_t& j1, double& w) const;
    std::vector<double> time_, values_;
};

}  // namespace eyesim
