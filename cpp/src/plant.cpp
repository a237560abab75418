#include "eyesim/plant.h"

#include <stdexcept>
#include <string>

#include "eyesim/dynamics.h"
#include "eyesim/tissue.h"

namespace eyesim {

using namespace SimTK;

namespace {
// Gimbal's X-Y-Z body sequence becomes Y-Z-X in the eye frame when its F and M
// frames are turned by the axis permutation x->y, y->z, z->x.
Rotation axisPermutation() {
    Mat33 m(0, 0, 1,
            1, 0, 0,
            0, 1, 0);
    return Rotation(m, true);
}

void checkMuscle(int i) {
    if (i < 0 || i >= kNumMuscles) throw std::out_of_range("muscle index must be in [0, 6)");
}
void checkCoordinate(int k) {
    if (k < 0 || k >= kNumCoordinates) throw std::out_of_range("coordinate index must be in [0, 3)");
}
void requireStage(const State& s, Stage stage, const char* what) {
    if (s.getSystemStage() < stage)
        throw std::logic_error(std::string(what) + " needs the state realized to " + stage.getName());
}
}  // namespace

struct EyePlant::Impl {
    struct Cache {
        Excitations excitation{};
        std::array<PathGeometry, kNumMuscles> path;
        std::array<FiberState, kNumMuscles> fiber;
        std::array<Vec3, kNumMuscles> insertion;  // in the eye frame
    };

    Parameters p;
    std::array<MuscleCurves, kNumMuscles> curves;
    std::array<PathConstants, kNumMuscles> paths;  // what does not change as the globe turns
    const SimbodyMatterSubsystem* matter = nullptr;
    const GeneralForceSubsystem* forces = nullptr;
    MobilizedBody::Gimbal globe;
    MobilizedBodyIndex parent;
    Transform X_PE;
    std::shared_ptr<const Controller> controller;
    ZIndex z0;
    DiscreteVariableIndex excitationVar;
    CacheEntryIndex cacheIndex;

    Vec3 q(const State& s) const { return Vec3(globe.getOneQ(s, 0), globe.getOneQ(s, 1), globe.getOneQ(s, 2)); }
    Vec3 u(const State& s) const { return Vec3(globe.getOneU(s, 0), globe.getOneU(s, 1), globe.getOneU(s, 2)); }

    PathGeometry pathOf(int i, const Vec3& insertion) const { return musclePath(paths[i], insertion); }

    void excitations(const State& s, const EyePlant& eye, Excitations& e) const {
        if (controller) {
            ControlInput in;
            in.time = s.getTime();
            in.q = q(s);
            in.u = u(s);
            in.state = &s;
            in.eye = &eye;
            controller->computeExcitations(in, e);
        } else {
            const Vector& v = Value<Vector>::downcast(forces->getDiscreteVariable(s, excitationVar));
            for (int i = 0; i < kNumMuscles; ++i) e[i] = v[i];
        }
        for (double& x : e) {
            if (!std::isfinite(x)) throw std::runtime_error("controller returned a non-finite excitation");
            x = clampExcitation(x);
        }
    }

    // Everything the force and the activation derivatives need, once per evaluation.
    void compute(const State& s, const EyePlant& eye, Cache& c) const {
        const Vec3 qs = q(s), us = u(s);
        const Rotation R = globeRotation(qs);
        const Vec3 w = angularVelocityJacobian(qs) * us;
        excitations(s, eye, c.excitation);
        const Vector& z = forces->getZ(s);
        for (int i = 0; i < kNumMuscles; ++i) {
            c.insertion[i] = R * p.muscles[i].insertion;
            c.path[i] = pathOf(i, c.insertion[i]);
            const double speed = -dot(c.path[i].insertion_direction, cross(w, c.insertion[i]));
            c.fiber[i] = fiberState(p.muscles[i], curves[i], c.path[i].length, speed, z[z0 + i]);
        }
    }

    const Cache& cache(const State& s) const {
        return Value<Cache>::downcast(forces->getCacheEntry(s, cacheIndex));
    }

    // The spatial forces muscle i applies: the pull on the insertion, the
    // contact resultant of the wrap sphere (through the globe centre) and the
    // reactions on the head at the pulley and origin, so that they sum to zero.
    void applyMuscle(const State& s, int i, const Cache& c, Vector_<SpatialVec>& bodyForces) const {
        const double T = c.fiber[i].tension;
        const MuscleParameters& m = p.muscles[i];
        const PathGeometry& g = c.path[i];
        const MobilizedBody& head = matter->getMobilizedBody(parent);
        const Rotation R_GE = head.getBodyRotation(s) * X_PE.R();
        const Vec3 onInsertion = R_GE * (T * g.insertion_direction);
        const Vec3 onSphere = R_GE * (-T * (g.pulley_direction + g.insertion_direction));
        globe.applyForceToBodyPoint(s, m.insertion, onInsertion, bodyForces);
        globe.applyForceToBodyPoint(s, Vec3(0), onSphere, bodyForces);
        const Vec3 first = m.pulley - m.origin;
        const double l1 = first.norm();
        Vec3 onPulley = T * g.pulley_direction;
        if (l1 > 0) {
            const Vec3 d = first / l1;
            onPulley -= T * d;
            head.applyForceToBodyPoint(s, X_PE * m.origin, R_GE * (T * d), bodyForces);
        }
        head.applyForceToBodyPoint(s, X_PE * m.pulley, R_GE * onPulley, bodyForces);
    }
};

namespace {

class MuscleForces : public Force::Custom::Implementation {
public:
    MuscleForces(std::shared_ptr<EyePlant::Impl> impl, const EyePlant& eye) : impl_(std::move(impl)), eye_(eye) {}

    void realizeTopology(State& s) const override {
        EyePlant::Impl& d = *impl_;
        d.z0 = d.forces->allocateZ(s, Vector(kNumMuscles, 0.0));
        d.excitationVar = d.forces->allocateDiscreteVariable(s, Stage::Dynamics, new Value<Vector>(Vector(kNumMuscles, 0.0)));
        d.cacheIndex = d.forces->allocateCacheEntry(s, Stage::Velocity, Stage::Infinity, new Value<EyePlant::Impl::Cache>());
    }

    void calcForce(const State& s, Vector_<SpatialVec>& bodyForces, Vector_<Vec3>&, Vector&) const override {
        const EyePlant::Impl& d = *impl_;
        checkSingularity(d.globe.getOneQ(s, 1), s.getTime());
        auto& c = Value<EyePlant::Impl::Cache>::updDowncast(d.forces->updCacheEntry(s, d.cacheIndex));
        d.compute(s, eye_, c);
        d.forces->markCacheValueRealized(s, d.cacheIndex);
        for (int i = 0; i < kNumMuscles; ++i) d.applyMuscle(s, i, c, bodyForces);
    }

    void realizeAcceleration(const State& s) const override {
        const EyePlant::Impl& d = *impl_;
        const auto& c = d.cache(s);
        const Vector& z = d.forces->getZ(s);
        Vector& zdot = d.forces->updZDot(s);
        for (int i = 0; i < kNumMuscles; ++i)
            zdot[d.z0 + i] = activationRate(d.p.muscles[i], z[d.z0 + i], c.excitation[i]);
    }

    Real calcPotentialEnergy(const State&) const override { return 0; }

private:
    std::shared_ptr<EyePlant::Impl> impl_;
    EyePlant eye_;  // a handle for controllers; shares impl_
};

class Tissue : public Force::Custom::Implementation {
public:
    explicit Tissue(std::shared_ptr<EyePlant::Impl> impl) : impl_(std::move(impl)) {}
    void calcForce(const State& s, Vector_<SpatialVec>&, Vector_<Vec3>&, Vector& mobilityForces) const override {
        const EyePlant::Impl& d = *impl_;
        for (int k = 0; k < kNumCoordinates; ++k)
            d.globe.applyOneMobilityForce(s, k, tissueTorque(d.p.tissue, d.globe.getOneQ(s, k), d.globe.getOneU(s, k)), mobilityForces);
    }
    Real calcPotentialEnergy(const State& s) const override {
        Real e = 0;
        for (int k = 0; k < kNumCoordinates; ++k) e += tissueEnergy(impl_->p.tissue, impl_->globe.getOneQ(s, k));
        return e;
    }

private:
    std::shared_ptr<EyePlant::Impl> impl_;
};

}  // namespace

EyePlant::EyePlant(SimbodyMatterSubsystem& matter, GeneralForceSubsystem& forces,
                   const MobilizedBody& parent, const Transform& X_parent_eye,
                   const Parameters& parameters)
    : impl_(std::make_shared<Impl>()) {
    validate(parameters);
    Impl& d = *impl_;
    d.p = parameters;
    for (int i = 0; i < kNumMuscles; ++i) {
        const MuscleParameters& m = parameters.muscles[i];
        d.curves[i] = MuscleCurves::build(m);
        d.paths[i] = PathConstants(m.origin, m.pulley, m.insertion.norm(), parameters.wrap_spheres[m.wrap_sphere].radius,
                                   parameters.wrap_arc);
    }
    d.matter = &matter;
    d.forces = &forces;
    d.parent = parent.getMobilizedBodyIndex();
    d.X_PE = X_parent_eye;
    const double m = parameters.globe.mass, r = parameters.globe.radius;
    Body::Rigid body(MassProperties(m, Vec3(0), UnitInertia(parameters.globe.momentOfInertia() / m)));
    body.addDecoration(Transform(), DecorativeSphere(r).setColor(White).setOpacity(0.5));
    const Rotation P = axisPermutation();
    d.globe = MobilizedBody::Gimbal(matter.updMobilizedBody(d.parent), X_parent_eye * Transform(P, Vec3(0)), body,
                                    Transform(P, Vec3(0)));
    Force::Custom(forces, new MuscleForces(impl_, *this));
    Force::Custom(forces, new Tissue(impl_));
}

const Parameters& EyePlant::parameters() const { return impl_->p; }
const MuscleCurves& EyePlant::curves(int i) const { checkMuscle(i); return impl_->curves[i]; }
const MobilizedBody& EyePlant::globe() const { return impl_->globe; }
void EyePlant::setController(std::shared_ptr<const Controller> c) { impl_->controller = std::move(c); }
std::shared_ptr<const Controller> EyePlant::controller() const { return impl_->controller; }

double EyePlant::coordinate(const State& s, int k) const { checkCoordinate(k); return impl_->globe.getOneQ(s, k); }
double EyePlant::speed(const State& s, int k) const { checkCoordinate(k); return impl_->globe.getOneU(s, k); }
Vec3 EyePlant::coordinates(const State& s) const { return impl_->q(s); }
Vec3 EyePlant::speeds(const State& s) const { return impl_->u(s); }
void EyePlant::setCoordinates(State& s, const Vec3& q) const {
    for (int k = 0; k < kNumCoordinates; ++k) impl_->globe.setOneQ(s, k, q[k]);
}
void EyePlant::setSpeeds(State& s, const Vec3& u) const {
    for (int k = 0; k < kNumCoordinates; ++k) impl_->globe.setOneU(s, k, u[k]);
}

double EyePlant::activation(const State& s, int i) const {
    checkMuscle(i);
    return impl_->forces->getZ(s)[impl_->z0 + i];
}
void EyePlant::setActivation(State& s, int i, double a) const {
    checkMuscle(i);
    if (!(a >= 0 && a <= 1)) throw std::invalid_argument("activation must be in [0, 1]");
    impl_->forces->updZ(s)[impl_->z0 + i] = a;
}
void EyePlant::setActivationsToEquilibrium(State& s) const {
    Excitations e;
    impl_->excitations(s, *this, e);  // already clamped to [0, 1]
    for (int i = 0; i < kNumMuscles; ++i) setActivation(s, i, e[i]);
}

void EyePlant::setExcitations(State& s, const Excitations& e) const {
    Vector& v = Value<Vector>::updDowncast(impl_->forces->updDiscreteVariable(s, impl_->excitationVar));
    for (int i = 0; i < kNumMuscles; ++i) {
        if (!std::isfinite(e[i])) throw std::invalid_argument("excitations must be finite");
        v[i] = e[i];
    }
}

PathGeometry EyePlant::path(const State& s, int i) const {
    checkMuscle(i);
    requireStage(s, Stage::Position, "EyePlant::path");
    return impl_->pathOf(i, globeRotation(impl_->q(s)) * impl_->p.muscles[i].insertion);
}
double EyePlant::pathLength(const State& s, int i) const { return path(s, i).length; }
bool EyePlant::isWrapping(const State& s, int i) const { return path(s, i).wrapping; }
double EyePlant::momentArm(const State& s, int i, int k) const {
    checkMuscle(i);
    checkCoordinate(k);
    requireStage(s, Stage::Position, "EyePlant::momentArm");
    return muscleKinematics(impl_->p, i, impl_->q(s)).moment_arms[k];
}
double EyePlant::lengtheningSpeed(const State& s, int i) const {
    checkMuscle(i);
    requireStage(s, Stage::Velocity, "EyePlant::lengtheningSpeed");
    return eyesim::lengtheningSpeed(impl_->p, i, impl_->q(s), impl_->u(s));
}

double EyePlant::excitation(const State& s, int i) const {
    checkMuscle(i);
    requireStage(s, Stage::Dynamics, "EyePlant::excitation");
    return impl_->cache(s).excitation[i];
}
FiberState EyePlant::fiber(const State& s, int i) const {
    checkMuscle(i);
    requireStage(s, Stage::Dynamics, "EyePlant::fiber");
    return impl_->cache(s).fiber[i];
}
double EyePlant::force(const State& s, int i) const { return fiber(s, i).tension; }
double EyePlant::tissueTorque(const State& s, int k) const {
    checkCoordinate(k);
    requireStage(s, Stage::Velocity, "EyePlant::tissueTorque");
    return eyesim::tissueTorque(impl_->p.tissue, impl_->globe.getOneQ(s, k), impl_->globe.getOneU(s, k));
}

Vec3 EyePlant::muscleGeneralizedForce(const State& s, int i) const {
    checkMuscle(i);
    requireStage(s, Stage::Dynamics, "EyePlant::muscleGeneralizedForce");
    const Impl& d = *impl_;
    Vector_<SpatialVec> bodyForces(d.matter->getNumBodies(), SpatialVec(Vec3(0), Vec3(0)));
    d.applyMuscle(s, i, d.cache(s), bodyForces);
    Vector f;
    d.matter->multiplyBySystemJacobianTranspose(s, bodyForces, f);
    const int u0 = d.globe.getFirstUIndex(s);
    return Vec3(f[u0], f[u0 + 1], f[u0 + 2]);
}

}  // namespace eyesim
