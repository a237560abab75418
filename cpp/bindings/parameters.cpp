#include "bindings.h"

#include "eyesim/parameters.h"

namespace eyesim_py {

using namespace eyesim;

#define VEC3_PROPERTY(cls, field)                                                         \
    def_property(#field, [](const cls& o) { return toTuple(o.field); },                  \
                 [](cls& o, const std::array<double, 3>& v) { o.field = toVec3(v); })

void bindParameters(py::module_& m) {
    m.attr("NUM_MUSCLES") = kNumMuscles;
    m.attr("NUM_COORDINATES") = kNumCoordinates;

    py::class_<ActiveForceLengthParameters>(m, "ActiveForceLengthParameters")
        .def(py::init<>())
        .def_readwrite("min_norm_active_fiber_length", &ActiveForceLengthParameters::min_norm_active_fiber_length)
        .def_readwrite("transition_norm_fiber_length", &ActiveForceLengthParameters::transition_norm_fiber_length)
        .def_readwrite("max_norm_active_fiber_length", &ActiveForceLengthParameters::max_norm_active_fiber_length)
        .def_readwrite("shallow_ascending_slope", &ActiveForceLengthParameters::shallow_ascending_slope)
        .def_readwrite("minimum_value", &ActiveForceLengthParameters::minimum_value);

    py::class_<PassiveForceLengthParameters>(m, "PassiveForceLengthParameters")
        .def(py::init<>())
        .def_readwrite("strain_at_zero_force", &PassiveForceLengthParameters::strain_at_zero_force)
        .def_readwrite("strain_at_one_norm_force", &PassiveForceLengthParameters::strain_at_one_norm_force)
        .def_readwrite("stiffness_at_low_force", &PassiveForceLengthParameters::stiffness_at_low_force)
        .def_readwrite("stiffness_at_one_norm_force", &PassiveForceLengthParameters::stiffness_at_one_norm_force)
        .def_readwrite("curviness", &PassiveForceLengthParameters::curviness);

    py::class_<ForceVelocityParameters>(m, "ForceVelocityParameters")
        .def(py::init<>())
        .def_readwrite("concentric_slope_at_vmax", &ForceVelocityParameters::concentric_slope_at_vmax)
        .def_readwrite("concentric_slope_near_vmax", &ForceVelocityParameters::concentric_slope_near_vmax)
        .def_readwrite("isometric_slope", &ForceVelocityParameters::isometric_slope)
        .def_readwrite("eccentric_slope_at_vmax", &ForceVelocityParameters::eccentric_slope_at_vmax)
        .def_readwrite("eccentric_slope_near_vmax", &ForceVelocityParameters::eccentric_slope_near_vmax)
        .def_readwrite("max_eccentric_velocity_force_multiplier", &ForceVelocityParameters::max_eccentric_velocity_force_multiplier)
        .def_readwrite("concentric_curviness", &ForceVelocityParameters::concentric_curviness)
        .def_readwrite("eccentric_curviness", &ForceVelocityParameters::eccentric_curviness);

    py::class_<MuscleParameters>(m, "MuscleParameters")
        .def(py::init<>())
        .def_readwrite("name", &MuscleParameters::name)
        .VEC3_PROPERTY(MuscleParameters, origin)
        .VEC3_PROPERTY(MuscleParameters, pulley)
        .VEC3_PROPERTY(MuscleParameters, insertion)
        .def_readwrite("wrap_sphere", &MuscleParameters::wrap_sphere)
        .def_readwrite("max_isometric_force", &MuscleParameters::max_isometric_force)
        .def_readwrite("optimal_fiber_length", &MuscleParameters::optimal_fiber_length)
        .def_readwrite("tendon_slack_length", &MuscleParameters::tendon_slack_length)
        .def_readwrite("max_contraction_velocity", &MuscleParameters::max_contraction_velocity)
        .def_readwrite("activation_time_constant", &MuscleParameters::activation_time_constant)
        .def_readwrite("deactivation_time_constant", &MuscleParameters::deactivation_time_constant)
        .def_readwrite("active_force_length", &MuscleParameters::active_force_length)
        .def_readwrite("passive_force_length", &MuscleParameters::passive_force_length)
        .def_readwrite("force_velocity", &MuscleParameters::force_velocity);

    py::class_<WrapSphere>(m, "WrapSphere")
        .def(py::init<>())
        .def_readwrite("name", &WrapSphere::name)
        .def_readwrite("radius", &WrapSphere::radius);

    py::class_<GlobeParameters>(m, "GlobeParameters")
        .def(py::init<>())
        .def_readwrite("radius", &GlobeParameters::radius)
        .def_readwrite("mass", &GlobeParameters::mass)
        .def_readwrite("inertia", &GlobeParameters::inertia);

    py::class_<TissueParameters>(m, "TissueParameters")
        .def(py::init<>())
        .def_readwrite("linear_stiffness", &TissueParameters::linear_stiffness)
        .def_readwrite("cubic_stiffness", &TissueParameters::cubic_stiffness)
        .def_readwrite("damping", &TissueParameters::damping);

    py::class_<Parameters>(m, "Parameters")
        .def(py::init<>())
        .def_readwrite("globe", &Parameters::globe)
        .def_readwrite("muscles", &Parameters::muscles)
        .def_readwrite("wrap_spheres", &Parameters::wrap_spheres)
        .def_readwrite("tissue", &Parameters::tissue)
        .def_property("wrap_arc",
                      [](const Parameters& p) { return p.wrap_arc == WrapArc::Geodesic ? "geodesic" : "opensim_chords"; },
                      [](Parameters& p, const std::string& s) {
                          if (s == "geodesic") p.wrap_arc = WrapArc::Geodesic;
                          else if (s == "opensim_chords") p.wrap_arc = WrapArc::OpenSimChords;
                          else throw std::invalid_argument("wrap_arc must be 'geodesic' or 'opensim_chords'");
                      });

    m.def("upat", &upat, "The paper's model (released-model SO path).");
    m.def("validate", py::overload_cast<const Parameters&>(&validate),
          "Raise ValueError naming the field if the parameters are unusable.");
}

}  // namespace eyesim_py
