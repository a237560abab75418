#include "eyesim/control/plant_controller.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace eyesim {

void PlantController::computeExcitationPartials(const PlantInput& in, PlantPartials& out) const {
    // central differences, steps as Controller's default
    const int n = in.eyes;
    PlantExcitations plus, minus;
    PlantInput p = in;
    out = {};
    auto column = [&](double h, auto&& write) {
        for (int i = 0; i < n; ++i)
            for (int m = 0; m < kNumMuscles; ++m) write(i, m, (plus[i][m] - minus[i][m]) / (2 * h));
    };
    const double ht = 1e-6 * std::max(1.0, std::abs(in.eye[0].time));
    for (int i = 0; i < n; ++i) p.eye[i].time = in.eye[i].time + ht;
    computeExcitations(p, plus);
    for (int i = 0; i < n; ++i) p.eye[i].time = in.eye[i].time - ht;
    computeExcitations(p, minus);
    for (int i = 0; i < n; ++i) p.eye[i].time = in.eye[i].time;
    column(ht, [&](int i, int m, double v) { out[i][i].dt[m] = v; });
    for (int j = 0; j < n; ++j)
        for (int k = 0; k < 3; ++k) {
            const double hq = 1e-6, hu = 1e-6 * std::max(1.0, std::abs(in.eye[j].u[k]));
            p.eye[j].q[k] = in.eye[j].q[k] + hq;
            computeExcitations(p, plus);
            p.eye[j].q[k] = in.eye[j].q[k] - hq;
            computeExcitations(p, minus);
            p.eye[j].q[k] = in.eye[j].q[k];
            column(hq, [&](int i, int m, double v) { out[i][j].dq(m, k) = v; });
            p.eye[j].u[k] = in.eye[j].u[k] + hu;
            computeExcitations(p, plus);
            p.eye[j].u[k] = in.eye[j].u[k] - hu;
            computeExcitations(p, minus);
            p.eye[j].u[k] = in.eye[j].u[k];
            column(hu, [&](int i, int m, double v) { out[i][j].du(m, k) = v; });
        }
}

OneEye::OneEye(std::shared_ptr<const Controller> controller) : c_(std::move(controller)) {
    if (!c_) throw std::invalid_argument("OneEye needs a controller");
}

void OneEye::computeExcitations(const PlantInput& in, PlantExcitations& out) const {
    c_->computeExcitations(in.eye[0], out[0]);
}

void OneEye::computeExcitationPartials(const PlantInput& in, PlantPartials& out) const {
    c_->computeExcitationPartials(in.eye[0], out[0][0]);
}

void OneEye::breakpoints(double t0, double t1, int, std::vector<Kink>& out) const { c_->breakpoints(t0, t1, out); }

bool OneEye::desired(const PlantInput& in, int, SimTK::Vec3& q, SimTK::Vec3& qd) const {
    return c_->desired(in.eye[0], q, qd);
}

Independent::Independent(std::shared_ptr<const Controller> right, std::shared_ptr<const Controller> left)
    : c_{std::move(right), std::move(left)} {
    if (!c_[0] || !c_[1]) throw std::invalid_argument("Independent needs a controller for each eye");
}

void Independent::computeExcitations(const PlantInput& in, PlantExcitations& out) const {
    for (int i = 0; i < 2; ++i) c_[i]->computeExcitations(in.eye[i], out[i]);
}

void Independent::computeExcitationPartials(const PlantInput& in, PlantPartials& out) const {
    out = {};  // each eye sees only itself: the cross blocks are zero
    for (int i = 0; i < 2; ++i) c_[i]->computeExcitationPartials(in.eye[i], out[i][i]);
}

bool Independent::needsSimbodyState() const { return c_[0]->needsSimbodyState() || c_[1]->needsSimbodyState(); }

void Independent::breakpoints(double t0, double t1, int eye, std::vector<Kink>& out) const {
    c_[eye]->breakpoints(t0, t1, out);
}

bool Independent::desired(const PlantInput& in, int eye, SimTK::Vec3& q, SimTK::Vec3& qd) const {
    return c_[eye]->desired(in.eye[eye], q, qd);
}

}  // namespace eyesim
