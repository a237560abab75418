// Parameters <-> plain data (dicts and lists: the layout of a model's JSON
// description), generated from the one field list (model/parameters.h).
#include <cmath>
#include <stdexcept>
#include <string>

#include "bindings.h"
#include "eyesim/model/parameters.h"

namespace eyesim_py {

using namespace eyesim;

namespace {

const char* kSpheres[2] = {"recti", "obliques"};

double number(const py::handle& v, const std::string& what) {
    if (py::isinstance<py::bool_>(v) || !(py::isinstance<py::float_>(v) || py::isinstance<py::int_>(v) ||
                                          py::hasattr(v, "__float__")))
        throw py::type_error(what + " must be a number, not " + std::string(py::str(py::type::handle_of(v).attr("__name__"))));
    return v.cast<double>();
}

SimTK::Vec3 point(const py::handle& v, const std::string& what) {
    if (!py::isinstance<py::sequence>(v) || py::len(v) != 3) throw py::value_error(what + " must be 3 numbers (m)");
    py::sequence s = py::reinterpret_borrow<py::sequence>(v);
    return SimTK::Vec3(number(s[0], what), number(s[1], what), number(s[2], what));
}

// Fills struct p from dict d through its field list; unknown keys are errors.
template <class S>
void fromDict(const py::handle& h, S& p, const std::string& what) {
    if (!py::isinstance<py::dict>(h)) throw py::type_error(what + " must be a table of parameters");
    py::dict d = py::reinterpret_borrow<py::dict>(h);
    std::size_t used = 0;
    visitFields(p, [&](const char* name, double& field, const char*) {
        if (d.contains(name)) {
            field = number(d[name], what + "." + name);
            ++used;
        }
    });
    if (used != d.size()) {
        std::string known;
        visitFields(p, [&](const char* name, double&, const char*) { known += std::string(known.empty() ? "" : ", ") + name; });
        for (auto item : d) {
            const std::string key = py::str(item.first);
            bool found = false;
            visitFields(p, [&](const char* name, double&, const char*) { found = found || key == name; });
            if (!found) throw py::value_error(what + " has no parameter " + key + "; allowed: " + known);
        }
    }
}

template <class S>
py::dict toDict(const S& p) {
    py::dict d;
    visitFields(p, [&](const char* name, const double& field, const char*) { d[name] = field; });
    return d;
}

template <class S>
py::dict unitsOf() {
    S p;
    py::dict d;
    visitFields(p, [&](const char* name, double&, const char* unit) { d[name] = unit; });
    return d;
}

py::list list3(const SimTK::Vec3& v) {
    py::list l;
    for (int k = 0; k < 3; ++k) l.append(v[k]);
    return l;
}

}  // namespace

Parameters parametersFromDict(const py::dict& d) {
    Parameters p;
    for (auto item : d) {
        const std::string key = py::str(item.first);
        if (key != "globe" && key != "muscles" && key != "tissue" && key != "wrap_sphere_radius" && key != "wrap_arc")
            throw py::value_error("unknown model entry " + key +
                                  "; entries are globe, muscles, tissue, wrap_sphere_radius, wrap_arc");
    }
    if (d.contains("globe")) fromDict(d["globe"], p.globe, "globe");
    if (d.contains("tissue")) fromDict(d["tissue"], p.tissue, "tissue");
    p.wrap_spheres[0].name = kSpheres[0];
    p.wrap_spheres[1].name = kSpheres[1];
    if (d.contains("wrap_sphere_radius")) {
        py::sequence r = d["wrap_sphere_radius"].cast<py::sequence>();
        if (py::len(r) != 2) throw py::value_error("wrap_sphere_radius must be 2 numbers (recti, obliques), m");
        for (int k = 0; k < 2; ++k) p.wrap_spheres[k].radius = number(r[k], std::string("wrap sphere ") + kSpheres[k] + " radius");
    }
    if (d.contains("wrap_arc")) {
        const std::string rule = py::str(d["wrap_arc"]);
        if (rule == "geodesic") p.wrap_arc = WrapArc::Geodesic;
        else if (rule == "opensim_chords") p.wrap_arc = WrapArc::OpenSimChords;
        else throw py::value_error("wrap_arc must be 'geodesic' or 'opensim_chords', not '" + rule + "'");
    }
    if (!d.contains("muscles")) throw py::value_error("a model needs its six muscles");
    py::sequence ms = d["muscles"].cast<py::sequence>();
    if (py::len(ms) != kNumMuscles) throw py::value_error("a model needs exactly six muscles (LR, MR, SR, IR, SO, IO)");
    for (int i = 0; i < kNumMuscles; ++i) {
        py::dict md = ms[i].cast<py::dict>();
        MuscleParameters& m = p.muscles[i];
        m.name = muscleName(i);
        const std::string w = std::string("muscle ") + m.name;
        py::dict scalars;
        for (auto item : md) {
            const std::string key = py::str(item.first);
            if (key == "name") {
                if (std::string(py::str(item.second)) != m.name)
                    throw py::value_error("muscles must be, in order, LR, MR, SR, IR, SO, IO");
            } else if (key == "origin") m.origin = point(item.second, w + ".origin");
            else if (key == "pulley") m.pulley = point(item.second, w + ".pulley");
            else if (key == "insertion") m.insertion = point(item.second, w + ".insertion");
            else if (key == "wrap_sphere") {
                const std::string s = py::str(item.second);
                if (s == kSpheres[0]) m.wrap_sphere = 0;
                else if (s == kSpheres[1]) m.wrap_sphere = 1;
                else throw py::value_error(w + ".wrap_sphere must be 'recti' or 'obliques', not '" + s + "'");
            } else if (key == "active_force_length") fromDict(item.second, m.active_force_length, w + ".active_force_length");
            else if (key == "passive_force_length") fromDict(item.second, m.passive_force_length, w + ".passive_force_length");
            else if (key == "force_velocity") fromDict(item.second, m.force_velocity, w + ".force_velocity");
            else scalars[item.first] = item.second;
        }
        fromDict(scalars, m, w);
    }
    return p;
}

py::dict parametersToDict(const Parameters& p) {
    py::dict d;
    d["globe"] = toDict(p.globe);
    py::list ms;
    for (const MuscleParameters& m : p.muscles) {
        py::dict md;
        md["name"] = m.name;
        md["origin"] = list3(m.origin);
        md["pulley"] = list3(m.pulley);
        md["insertion"] = list3(m.insertion);
        md["wrap_sphere"] = kSpheres[m.wrap_sphere];
        for (auto item : toDict(m)) md[item.first] = item.second;
        md["active_force_length"] = toDict(m.active_force_length);
        md["passive_force_length"] = toDict(m.passive_force_length);
        md["force_velocity"] = toDict(m.force_velocity);
        ms.append(md);
    }
    d["muscles"] = ms;
    d["tissue"] = toDict(p.tissue);
    d["wrap_sphere_radius"] = py::make_tuple(p.wrap_spheres[0].radius, p.wrap_spheres[1].radius);
    d["wrap_arc"] = p.wrap_arc == WrapArc::Geodesic ? "geodesic" : "opensim_chords";
    return d;
}

void bindParameters(py::module_& m) {
    m.attr("NUM_MUSCLES") = kNumMuscles;
    m.attr("NUM_COORDINATES") = kNumCoordinates;
    m.def("upat", []() { return parametersToDict(upat()); }, "The paper's model as plain data.");
    m.def("validate", [](const py::dict& d) { validate(parametersFromDict(d)); },
          "Raise ValueError naming the field if the parameters are unusable (cheap: builds nothing).");
    m.def("defaults", []() {
        py::dict d;
        d["globe"] = toDict(GlobeParameters());
        d["tissue"] = toDict(TissueParameters());
        d["muscle"] = toDict(MuscleParameters());
        d["active_force_length"] = toDict(ActiveForceLengthParameters());
        d["passive_force_length"] = toDict(PassiveForceLengthParameters());
        d["force_velocity"] = toDict(ForceVelocityParameters());
        return d;
    }, "Every parameter's default, from the C++ structs (the one copy of them).");
    m.def("units", []() {
        py::dict d;
        d["globe"] = unitsOf<GlobeParameters>();
        d["tissue"] = unitsOf<TissueParameters>();
        d["muscle"] = unitsOf<MuscleParameters>();
        d["active_force_length"] = unitsOf<ActiveForceLengthParameters>();
        d["passive_force_length"] = unitsOf<PassiveForceLengthParameters>();
        d["force_velocity"] = unitsOf<ForceVelocityParameters>();
        return d;
    });
}

}  // namespace eyesim_py
