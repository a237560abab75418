// The Millard (2013) muscle curves, built exactly as OpenSim 4.6's
// SmoothSegmentedFunctionFactory builds them: C2-continuous chains of quintic
// Bezier "corner" sections, extrapolated linearly outside their domain.
#pragma once

#include <array>
#include <vector>

#include "eyesim/parameters.h"

namespace eyesim {

/// y(x) given by quintic Bezier sections (x(t), y(t)), t in [0, 1], whose x
/// control points increase; linear outside [x_begin, x_end].
class SmoothSegmentedCurve {
public:
    using ControlPoints = std::array<double, 6>;

    SmoothSegmentedCurve() = default;
    SmoothSegmentedCurve(std::vector<ControlPoints> x, std::vector<ControlPoints> y,
                         double slope_begin, double slope_end);

    double value(double x) const;
    /// order 1 or 2 (0 gives the value)
    double derivative(double x, int order) const;
    double xBegin() const { return x_begin_; }
    double xEnd() const { return x_end_; }
    int numSections() const { return static_cast<int>(xpoly_.size()); }

private:
    using Poly = std::array<double, 6>;  // power-basis coefficients, c0 + c1 t + ...
    // Finds the section and its parameter t with x(t) = x, for x inside the domain.
    void locate(double x, int& section, double& t) const;

    static constexpr int kTableSize = 32;  // t(x) samples per section: Newton then needs 1-2 steps
    std::vector<Poly> xpoly_, ypoly_;
    std::vector<std::array<double, kTableSize + 1>> ttable_;
    std::vector<double> section_begin_, section_end_;
    double x_begin_ = 0, x_end_ = 0, y_begin_ = 0, y_end_ = 0;
    double slope_begin_ = 0, slope_end_ = 0;
};

/// Control points of one C-shaped corner section from (x0, y0) with slope
/// dydx0 to (x1, y1) with slope dydx1; curviness already scaled to [0.1, 0.9].
void cornerControlPoints(double x0, double y0, double dydx0, double x1, double y1,
                         double dydx1, double curviness,
                         SmoothSegmentedCurve::ControlPoints& px,
                         SmoothSegmentedCurve::ControlPoints& py);

SmoothSegmentedCurve activeForceLengthCurve(const ActiveForceLengthParameters& p);
SmoothSegmentedCurve passiveForceLengthCurve(const PassiveForceLengthParameters& p);
SmoothSegmentedCurve forceVelocityCurve(const ForceVelocityParameters& p);

/// The passive curve's stiffnesses and curviness actually used (OpenSim's
/// defaults filled in where the parameters leave them at 0).
PassiveForceLengthParameters resolvedPassiveParameters(const PassiveForceLengthParameters& p);

}  // namespace eyesim
