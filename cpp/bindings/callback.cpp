#include "callback.h"

#include <cmath>
#include <stdexcept>

namespace eyesim_py {

using namespace eyesim;

void CallbackController::computeExcitations(const ControlInput& in, Excitations& out) const {
    py::gil_scoped_acquire gil;
    if (pending_) throw std::runtime_error("callback controller failed earlier in this run");
    try {
        py::array_t<double> qa(3), ua(3);
        for (int k = 0; k < 3; ++k) {
            qa.mutable_at(k) = in.q[k];
            ua.mutable_at(k) = in.u[k];
        }
        py::object r = fn_(in.time, qa, ua);
        auto arr = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(r);
        if (!arr || arr.size() != kNumMuscles)
            throw py::value_error("callback controller must return 6 excitations (LR, MR, SR, IR, SO, IO)");
        for (int i = 0; i < kNumMuscles; ++i) {
            out[i] = arr.data()[i];
            if (!std::isfinite(out[i])) throw py::value_error("callback controller returned a non-finite excitation");
        }
    } catch (py::error_already_set& e) {
        pending_ = std::make_shared<py::error_already_set>(std::move(e));
        throw std::runtime_error("callback controller raised a Python exception");
    } catch (const py::builtin_exception& e) {
        e.set_error();
        pending_ = std::make_shared<py::error_already_set>();
        throw std::runtime_error("callback controller raised a Python exception");
    }
}

void CallbackController::rethrowPending() const {
    if (!pending_) return;
    std::shared_ptr<py::error_already_set> e = std::move(pending_);
    pending_.reset();
    throw *e;
}

}  // namespace eyesim_py
