// What drives all the eyes of a plant (one eye, or two on one head): the
// engines and the driver see only this. A one-eye Controller becomes one with
// OneEye; Independent drives two eyes with a controller each; a binocular
// controller (binocular.h) sees both eyes at once.
#pragma once

#include <array>
#include <memory>
#include <vector>

#include "eyesim/control/controller.h"

namespace eyesim {

constexpr int kMaxEyes = 2;

/// What the plant's controller sees: each eye's input (the same time and head).
struct PlantInput {
    int eyes = 1;
    std::array<ControlInput, kMaxEyes> eye;
};
using PlantExcitations = std::array<Excitations, kMaxEyes>;
/// partials[i][j]: eye i's excitations with respect to eye j's q and u; the
/// time partial is carried by partials[i][i].dt alone.
using PlantPartials = std::array<std::array<ExcitationPartials, kMaxEyes>, kMaxEyes>;

class PlantController {
public:
    virtual ~PlantController() = default;
    virtual int eyes() const = 0;
    virtual void computeExcitations(const PlantInput& in, PlantExcitations& out) const = 0;
    /// The default differentiates computeExcitations centrally.
    virtual void computeExcitationPartials(const PlantInput& in, PlantPartials& out) const;
    virtual bool needsSimbodyState() const { return false; }
    /// Eye `eye`'s kinks in (t0, t1].
    virtual void breakpoints(double /*t0*/, double /*t1*/, int /*eye*/, std::vector<Kink>& /*out*/) const {}
    /// Eye `eye`'s tracked gaze, if any (in.eye[eye].time is the time).
    virtual bool desired(const PlantInput& /*in*/, int /*eye*/, SimTK::Vec3& /*q*/, SimTK::Vec3& /*qd*/) const {
        return false;
    }
    /// The one eye's Controller if this is OneEye (a SimbodyEye runs it).
    virtual std::shared_ptr<const Controller> single() const { return nullptr; }
};

/// One eye driven by its Controller.
class OneEye : public PlantController {
public:
    explicit OneEye(std::shared_ptr<const Controller> controller);
    int eyes() const override { return 1; }
    void computeExcitations(const PlantInput& in, PlantExcitations& out) const override;
    void computeExcitationPartials(const PlantInput& in, PlantPartials& out) const override;
    bool needsSimbodyState() const override { return c_->needsSimbodyState(); }
    void breakpoints(double t0, double t1, int eye, std::vector<Kink>& out) const override;
    bool desired(const PlantInput& in, int eye, SimTK::Vec3& q, SimTK::Vec3& qd) const override;
    std::shared_ptr<const Controller> single() const override { return c_; }

private:
    std::shared_ptr<const Controller> c_;
};

/// Two eyes (right, left), each driven by its own Controller.
class Independent : public PlantController {
public:
    Independent(std::shared_ptr<const Controller> right, std::shared_ptr<const Controller> left);
    int eyes() const override { return 2; }
    void computeExcitations(const PlantInput& in, PlantExcitations& out) const override;
    void computeExcitationPartials(const PlantInput& in, PlantPartials& out) const override;
    bool needsSimbodyState() const override;
    void breakpoints(double t0, double t1, int eye, std::vector<Kink>& out) const override;
    bool desired(const PlantInput& in, int eye, SimTK::Vec3& q, SimTK::Vec3& qd) const override;

private:
    std::array<std::shared_ptr<const Controller>, 2> c_;
};

}  // namespace eyesim
