"""OpenSim model files (.osim, 3.x and 4.x): read them into a :class:`Model`
(and the FixationController they configure), and write models OpenSim 4.6
loads. Parsing is safe on hostile files (defusedxml, a size limit); physics
eyesim does not support is refused with a ModelError naming it, never dropped."""

from __future__ import annotations

import dataclasses
import math
import os
from pathlib import Path
from typing import Any
from xml.etree.ElementTree import Element, SubElement, tostring

import defusedxml.ElementTree as SafeET
from defusedxml import DefusedXmlException

from ._atomic import atomic_write
from .controllers import FixationController
from .errors import ModelError
from .expression import parse_polynomial
from .model import (COORDINATE_NAMES, FUNCTION_TYPES, MUSCLE_NAMES, ActiveForceLength, ForceVelocity, Function,
                    Globe, Model, Muscle, PassiveForceLength, PulleyMotion, Tissue)
from .results import osim_names

MAX_BYTES = 64 * 1024 * 1024
MUSCLE_KEYS = {"LR": "lateral_rectus", "MR": "medial_rectus", "SR": "superior_rectus",
               "IR": "inferior_rectus", "SO": "superior_oblique", "IO": "inferior_oblique"}
OSIM_MUSCLE_NAMES = dict(zip(MUSCLE_NAMES, osim_names("right")[2]))
# CustomJoint rotation axes of the globe, in order: a right eye's, and a left
# eye's (its mirror image, so that the coordinates keep their anatomical signs)
JOINT_AXES = ((0.0, 1.0, 0.0), (0.0, 0.0, 1.0), (1.0, 0.0, 0.0))
LEFT_JOINT_AXES = ((0.0, -1.0, 0.0), (0.0, 0.0, 1.0), (-1.0, 0.0, 0.0))


def _function(e: Element | None, what: str) -> Function:
    """An OpenSim function element (3.x or 4.x) as a :class:`Function`."""
    if e is None:
        raise ModelError(f"{what}: missing function")
    if e.tag not in FUNCTION_TYPES:
        raise ModelError(f"{what}: function {e.tag} is not supported ({', '.join(FUNCTION_TYPES)} are)")
    try:
        if e.tag == "Constant":
            return Function("Constant", value=_float(e, "value", what, 0.0))
        if e.tag in ("LinearFunction", "PolynomialFunction"):
            c = tuple(float(x) for x in (_text(e, "coefficients", "") or "").split())
            return Function(e.tag, coefficients=c)
        x = tuple(float(v) for v in (_text(e, "x", "") or "").split())
        y = tuple(float(v) for v in (_text(e, "y", "") or "").split())
        return Function(e.tag, x=x, y=y)
    except ValueError as exc:
        raise ModelError(f"{what}: {exc}") from exc


def _shifted(f: Function, c: float) -> Function:
    """f + c, of the same kind."""
    if c == 0.0:
        return f
    if f.type == "Constant":
        return dataclasses.replace(f, value=f.value + c)
    if f.type in ("LinearFunction", "PolynomialFunction"):
        return dataclasses.replace(f, coefficients=f.coefficients[:-1] + (f.coefficients[-1] + c,))
    return dataclasses.replace(f, y=tuple(v + c for v in f.y))


def load_binocular_osim(path: str | os.PathLike[str]) -> tuple[Model, Model, tuple[float, ...], tuple[float, ...]]:
    """The two muscled eyes of an OpenSim model: right model, left model and
    their centres in ground (the right eye is the one whose joint is a right
    eye's)."""
    root = _parse(path)
    doc = root.find("Model") if root.tag == "OpenSimDocument" else None
    if doc is None:
        raise ModelError(f"{path}: not an OpenSim model (no <OpenSimDocument><Model>)")
    r = _Reader(doc, str(path))
    eyes = r.read_eyes()
    if len(eyes) != 2:
        raise ModelError(f"{path}: has {len(eyes)} eye(s) with muscles; a binocular model needs two")
    sides = {m.side: (m, c) for m, c in eyes}
    if set(sides) != {"right", "left"}:
        raise ModelError(f"{path}: needs a right and a left eye (joint axes y, z, x and -y, z, -x), "
                         f"got {[m.side for m, _ in eyes]}")
    return sides["right"][0], sides["left"][0], sides["right"][1], sides["left"][1]


def _write_function(parent: Element, f: Function) -> None:
    e = _el(parent, f.type, name="function")
    if f.type == "Constant":
        _el(e, "value", f.value)
    elif f.type in ("LinearFunction", "PolynomialFunction"):
        _el(e, "coefficients", f.coefficients)
    else:
        _el(e, "x", f.x)
        _el(e, "y", f.y)


def load_osim(path: str | os.PathLike[str]) -> tuple[Model, FixationController | None]:
    """Read an OpenSim 3.x or 4.x model of this eye: the model, and the
    FixationController configured in it (v4) or None."""
    root = _parse(path)
    doc = root.find("Model") if root.tag == "OpenSimDocument" else None
    if doc is None:
        raise ModelError(f"{path}: not an OpenSim model (no <OpenSimDocument><Model>)")
    return _Reader(doc, str(path)).read()


def _parse(path: str | os.PathLike[str]) -> Element:
    p = Path(path)
    if not p.is_file():
        raise FileNotFoundError(f"no such model file: {p}")
    size = p.stat().st_size
    if size > MAX_BYTES:
        raise ModelError(f"{p}: {size} bytes exceeds the {MAX_BYTES}-byte limit for model files")
    data = p.read_bytes()
    try:
        return SafeET.fromstring(data, forbid_dtd=True, forbid_entities=True, forbid_external=True)
    except DefusedXmlException as exc:
        raise ModelError(f"{p}: refused unsafe XML ({type(exc).__name__}: DTDs and entities are not allowed)") from exc
    except SafeET.ParseError as exc:
        raise ModelError(f"{p}: malformed or truncated XML: {exc}") from exc


def _text(e: Element | None, tag: str, default: str | None = None) -> str | None:
    c = e.find(tag) if e is not None else None
    if c is None or c.text is None or not c.text.strip():
        return default
    return c.text.strip()


def _floats(text: str | None, n: int, what: str) -> tuple[float, ...]:
    try:
        v = tuple(float(x) for x in (text or "").split())
    except ValueError as exc:
        raise ModelError(f"{what}: expected {n} numbers, got {text!r}") from exc
    if len(v) != n or not all(math.isfinite(x) for x in v):
        raise ModelError(f"{what}: expected {n} finite numbers, got {text!r}")
    return v


def _float(e: Element | None, tag: str, what: str, default: float | None = None) -> float:
    t = _text(e, tag)
    if t is None:
        if default is None:
            raise ModelError(f"{what}: missing <{tag}>")
        return default
    return _floats(t, 1, f"{what} <{tag}>")[0]


def _bool(e: Element | None, tag: str, default: bool) -> bool:
    t = _text(e, tag)
    if t is None:
        return default
    if t.lower() not in ("true", "false"):
        raise ModelError(f"<{tag}> must be true or false, got {t!r}")
    return t.lower() == "true"


def _objects(e: Element | None) -> list[Element]:
    if e is None:
        return []
    objs = e.find("objects")
    return list(objs) if objs is not None else []


def _last(ref: str | None) -> str:
    return (ref or "").rstrip("/").split("/")[-1]


class _Reader:
    def __init__(self, model: Element, where: str) -> None:
        self.m, self.where = model, where

    def fail(self, msg: str) -> ModelError:
        return ModelError(f"{self.where}: {msg}")

    # -- structure -----------------------------------------------------------------
    def bodies(self) -> dict[str, Element]:
        return {b.get("name", ""): b for b in _objects(self.m.find("BodySet")) if b.tag == "Body"}

    def joints(self) -> list[tuple[Element, str, str, Element | None]]:
        """(joint, parent body, child body, offset frame of the parent or None)."""
        out = []
        for name, body in self.bodies().items():  # 3.x: joints inside bodies
            j = body.find("Joint")
            if j is not None and len(j):
                joint = j[0]
                out.append((joint, _text(joint, "parent_body", ""), name, None))
        for joint in _objects(self.m.find("JointSet")):  # 4.x
            frames = {f.get("name"): f for f in (joint.find("frames") or [])}

            def resolve(tag: str) -> tuple[str, Element | None]:
                ref = _text(joint, tag) or _text(joint, tag + "_connectee_name")
                if ref is None:
                    raise self.fail(f"joint {joint.get('name')} lacks <{tag}>")
                f = frames.get(_last(ref))
                if f is not None:
                    pref = _text(f, "socket_parent") or _text(f, "socket_parent_connectee_name")
                    return _last(pref), f
                return _last(ref), None

            parent, pframe = resolve("socket_parent_frame")
            child, cframe = resolve("socket_child_frame")
            if cframe is not None and self.offset(cframe) != (0.0,) * 6:
                raise self.fail(f"joint {joint.get('name')}: a child offset frame is not supported")
            out.append((joint, parent, child, pframe))
        return out

    def offset(self, frame: Element | None) -> tuple[float, ...]:
        if frame is None:
            return (0.0,) * 6
        t = _floats(_text(frame, "translation", "0 0 0"), 3, "offset frame translation")
        o = _floats(_text(frame, "orientation", "0 0 0"), 3, "offset frame orientation")
        return o + t

    def coordinates(self, joint: Element) -> list[Element]:
        cs = joint.find("CoordinateSet")
        if cs is not None:
            return _objects(cs)
        c = joint.find("coordinates")
        return list(c) if c is not None else []

    def check_joint(self, joint: Element, pframe: Element | None, must_be_at_origin: bool) -> list[str]:
        """The coordinate names driving the Y, Z, X rotations; ModelError for any
        other joint. ``self.centre`` gets where the joint puts the eye in ground."""
        name = joint.get("name")
        if joint.tag != "CustomJoint":
            raise self.fail(f"joint {name}: {joint.tag} is not supported (the globe needs a CustomJoint)")
        st = joint.find("SpatialTransform")
        if st is None:
            raise self.fail(f"joint {name}: no SpatialTransform")
        axes = {ta.get("name"): ta for ta in st.findall("TransformAxis")}
        coords: list[str] = []
        axes_read: list[tuple[float, ...]] = []
        for k, rot in enumerate(("rotation1", "rotation2", "rotation3")):
            ta = axes.get(rot)
            if ta is None:
                raise self.fail(f"joint {name}: missing TransformAxis {rot}")
            ax = _floats(_text(ta, "axis"), 3, f"joint {name} {rot} axis")
            if ax != JOINT_AXES[k] and ax != LEFT_JOINT_AXES[k]:
                raise self.fail(f"joint {name}: {rot} axis {ax} is not supported; the globe rotates "
                                "about y, then z, then x (body-fixed; a left eye about -y, z, -x)")
            axes_read.append(ax)
            fn = self.function(ta)
            if fn is None or fn.tag != "LinearFunction" or \
                    _floats(_text(fn, "coefficients"), 2, f"joint {name} {rot} function") != (1.0, 0.0):
                raise self.fail(f"joint {name}: {rot} must be the identity LinearFunction of its coordinate")
            c = _text(ta, "coordinates")
            if not c or len(c.split()) != 1:
                raise self.fail(f"joint {name}: {rot} must be driven by one coordinate")
            coords.append(c)
        if tuple(axes_read) not in (JOINT_AXES, LEFT_JOINT_AXES):
            raise self.fail(f"joint {name}: axes {axes_read} are neither a right eye's {JOINT_AXES} nor a left "
                            f"eye's {LEFT_JOINT_AXES}")
        self.axes = tuple(axes_read)
        for tr in ("translation1", "translation2", "translation3"):
            ta = axes.get(tr)
            if ta is None:
                continue
            fn = self.function(ta)
            if _text(ta, "coordinates") or (fn is not None and not (
                    fn.tag == "Constant" and _float(fn, "value", f"joint {name} {tr}") == 0.0)):
                raise self.fail(f"joint {name}: translation {tr} is not supported (the globe only rotates)")
        rotations = [_floats(_text(joint, t, "0 0 0"), 3, f"joint {name} frame")
                     for t in ("orientation_in_parent", "location", "orientation")] + [self.offset(pframe)[:3]]
        if must_be_at_origin and any(r != (0.0, 0.0, 0.0) for r in rotations):
            raise self.fail(f"joint {name}: the eye with muscles must sit unrotated in ground (translated at most)")
        t3 = _floats(_text(joint, "location_in_parent", "0 0 0"), 3, f"joint {name} location_in_parent")
        t4 = self.offset(pframe)[3:]
        self.centre = tuple(a + b for a, b in zip(t3, t4))
        return coords

    @staticmethod
    def function(ta: Element) -> Element | None:
        f = ta.find("function")
        if f is not None and len(f):
            return f[0]
        for tag in ("LinearFunction", "Constant", "SimmSpline", "NaturalCubicSpline", "PiecewiseLinearFunction",
                    "MultiplierFunction", "PolynomialFunction", "GCVSpline"):
            f = ta.find(tag)
            if f is not None:
                return f
        return None

    # -- the model ---------------------------------------------------------------------
    def read(self) -> tuple[Model, FixationController | None]:
        """The file's one muscled eye (its points taken relative to its centre)."""
        eyes = self.read_eyes()
        if len(eyes) != 1:
            raise self.fail(f"the file has {len(eyes)} eyes with muscles: read it with eyesim.Binocular.from_osim")
        return eyes[0][0], self.controller()

    def read_eyes(self) -> list[tuple[Model, tuple[float, ...]]]:
        """Every eye with six muscles: its model (points relative to its centre)
        and its centre in ground."""
        forces = _objects(self.m.find("ForceSet"))
        muscles = [f for f in forces if f.tag == "Millard2012EquilibriumMuscle" and self.applies(f)]
        for f in forces:
            if f.tag not in ("Millard2012EquilibriumMuscle", "SpringGeneralizedForce",
                             "ExpressionBasedCoordinateForce") and self.applies(f):
                raise self.fail(f"force {f.get('name')!r} of type {f.tag} is not supported")
        groups: dict[str, list[Element]] = {}
        for f in muscles:
            pts = self.path_points(f)
            if not pts:
                raise self.fail(f"muscle {f.get('name')} has no path points")
            groups.setdefault(pts[-1][1], []).append(f)
        if not groups or any(len(g) != 6 for g in groups.values()) or len(groups) > 2:
            sizes = ", ".join(f"{b}: {len(g)}" for b, g in groups.items()) or "none"
            raise self.fail(f"expected six extraocular muscles inserting on each of one or two eyes, found {sizes}")
        joints = self.joints()
        coords_of = {}
        for eye in groups:
            joint = [j for j in joints if j[2] == eye]
            if len(joint) != 1:
                raise self.fail(f"body {eye} needs exactly one joint")
            coords_of[eye] = self.check_joint(joint[0][0], joint[0][3], must_be_at_origin=True)
        eyes = []
        for eye, group in groups.items():
            others = {c for e, cs in coords_of.items() if e != eye for c in cs}
            eyes.append(self.read_eye(eye, group, forces, joints, others, slaved=len(groups) == 1))
        self.check_other_sets()
        return eyes

    def read_eye(self, eye: str, muscles: list[Element], forces: list[Element], joints: list, others: set[str],
                 slaved: bool) -> tuple[Model, tuple[float, ...]]:
        bodies = self.bodies()
        joint, parent, _, pframe = [j for j in joints if j[2] == eye][0]
        if parent not in ("ground", ""):
            raise self.fail(f"the eye {eye} must hang from ground, not {parent}")
        coords = self.check_joint(joint, pframe, must_be_at_origin=True)
        axes, centre = self.axes, self.centre
        cmap = dict(zip(coords, COORDINATE_NAMES))
        self.cmap = cmap
        ranges: dict[str, tuple[float, ...]] = {}
        defaults: dict[str, float] = {}
        for c in self.coordinates(joint):
            cname = c.get("name")
            if cname in cmap:
                ranges[cmap[cname]] = _floats(_text(c, "range", "-1.5708 1.5708"), 2, f"coordinate {cname} range")
                defaults[cmap[cname]] = _float(c, "default_value", f"coordinate {cname}", 0.0)
                pf = c.find("prescribed_function")
                if _bool(c, "locked", False) or (_bool(c, "prescribed", False) and pf is not None and len(pf)):
                    raise self.fail(f"coordinate {cname} is locked or prescribed: not supported")
        inertia = self.inertia(bodies[eye], eye)
        inertia_total = inertia + (self.slaved_inertia(bodies, joints, eye, coords) if slaved else 0.0)
        radius_by_object = self.wrap_objects(bodies[eye])
        parsed = [self.muscle(f, eye, radius_by_object, centre) for f in muscles]
        order = {key: None for key in MUSCLE_NAMES}
        for name, muscle, wrap in parsed:
            key = self.muscle_key(name)
            if order[key] is not None:
                raise self.fail(f"two muscles of {eye} map to {key}")
            order[key] = (muscle, wrap)
        spheres: list[str] = []
        for key in MUSCLE_NAMES:
            w = order[key][1]  # type: ignore[index]
            if w not in spheres:
                spheres.append(w)
        if len(spheres) > 2:
            raise self.fail(f"muscles wrap over {len(spheres)} different objects; at most two are supported")
        if len(spheres) == 1:
            spheres.append(spheres[0])
        slot = {w: ("recti", "obliques")[k] for k, w in reversed(list(enumerate(spheres)))}
        final = tuple(dataclasses.replace(order[k][0], wrap_sphere=slot[order[k][1]]) for k in MUSCLE_NAMES)  # type: ignore[index]
        mass = _float(bodies[eye], "mass", f"body {eye}")
        model = Model(
            globe=Globe(radius=radius_by_object[spheres[0]], mass=mass, inertia=inertia_total),
            muscles=final,
            tissue=self.tissue(forces, cmap, others),
            wrap_sphere_radius=(radius_by_object[spheres[0]], radius_by_object[spheres[1]]),
            coordinate_ranges=tuple(ranges.get(c, (-math.pi / 2, math.pi / 2)) for c in COORDINATE_NAMES),
            default_q=tuple(defaults.get(c, 0.0) for c in COORDINATE_NAMES),
            joint_axes=axes,  # type: ignore[arg-type]
            side="left" if axes == LEFT_JOINT_AXES else "right",
        )
        return model, centre

    def applies(self, f: Element) -> bool:
        if _bool(f, "isDisabled", False):
            return False
        return _bool(f, "appliesForce", True)

    def eye_body(self, muscles: list[Element]) -> str:
        bodies = set()
        for f in muscles:
            pts = self.path_points(f)
            if pts:
                bodies.add(pts[-1][1])
        if len(bodies) != 1:
            raise self.fail(f"the muscles must all insert on one body, found {sorted(bodies)}")
        return bodies.pop()

    def path_points(self, f: Element) -> list[tuple[str, str, tuple[float, ...], Element]]:
        gp = f.find("GeometryPath")
        if gp is None:
            raise self.fail(f"muscle {f.get('name')} has no GeometryPath")
        pts = []
        for p in _objects(gp.find("PathPointSet")):
            where = f"muscle {f.get('name')} point {p.get('name')}"
            if p.tag not in ("PathPoint", "MovingPathPoint"):
                raise self.fail(f"{where}: {p.tag} is not supported (only PathPoints and MovingPathPoints)")
            body = _text(p, "body") or _text(p, "socket_parent_frame") or _text(p, "socket_parent_frame_connectee_name")
            loc = _text(p, "location")
            # a MovingPathPoint's location is its functions' (OpenSim ignores the property)
            xyz = _floats(loc, 3, where) if p.tag == "PathPoint" or loc is not None else (math.nan,) * 3
            pts.append((p.get("name", ""), _last(body), xyz, p))
        return pts

    def pulley_motion(self, p: Element, cmap: dict[str, str], where: str) -> tuple[tuple[float, ...], PulleyMotion]:
        """A MovingPathPoint as a pulley's location at primary position and its motion."""
        fns, coords = [], []
        for a in ("x", "y", "z"):
            loc = p.find(f"{a}_location")
            fn = _function(loc[0] if loc is not None and len(loc) else None, f"{where} {a}_location")
            c = _text(p, f"{a}_coordinate") or _text(p, f"socket_{a}_coordinate") or \
                _text(p, f"socket_{a}_coordinate_connectee_name")
            if c is None:  # OpenSim evaluates an unconnected function at 0
                fn = Function.constant(float(fn(0.0)))
            else:
                if _last(c) not in cmap:
                    raise self.fail(f"{where}: {a}_coordinate {c!r} is not a coordinate of the eye")
                coords.append(cmap[_last(c)])
            fns.append(fn)
        if len(set(coords)) > 1:
            raise self.fail(f"{where}: x, y and z must follow one coordinate (as OpenSim requires), got {coords}")
        coordinate = coords[0] if coords else "add_abd"
        motion = PulleyMotion.functions(coordinate, *fns)
        return tuple(float(f(0.0)) for f in fns), motion

    def inertia(self, body: Element, name: str) -> float:
        com = _floats(_text(body, "mass_center", "0 0 0"), 3, f"body {name} mass_center")
        if com != (0.0, 0.0, 0.0):
            raise self.fail(f"body {name}: the mass centre must be the globe centre (gravity would act)")
        if body.find("inertia") is not None:
            I = _floats(_text(body, "inertia"), 6, f"body {name} inertia")
        else:
            I = tuple(_float(body, f"inertia_{a}", f"body {name}", 0.0) for a in ("xx", "yy", "zz", "xy", "xz", "yz"))
        if not (I[0] == I[1] == I[2] > 0 and I[3] == I[4] == I[5] == 0):
            raise self.fail(f"body {name}: only an isotropic globe inertia is supported, got {I}")
        return I[0]

    def slaved_inertia(self, bodies: dict[str, Element], joints: list, eye: str, coords: list[str]) -> float:
        """Other eyes move with this one only through CoordinateCouplerConstraints
        (identity functions, same rotation sequence): each adds its inertia."""
        couplers = {}
        for c in _objects(self.m.find("ConstraintSet")):
            if _bool(c, "isDisabled", False) or not _bool(c, "isEnforced", True):
                continue
            if c.tag != "CoordinateCouplerConstraint":
                raise self.fail(f"constraint {c.get('name')!r} of type {c.tag} is not supported")
            fn = c.find("coupled_coordinates_function")
            f = fn[0] if fn is not None and len(fn) else None
            ok = f is not None and f.tag == "LinearFunction" and \
                _floats(_text(f, "coefficients"), 2, f"constraint {c.get('name')}") == (1.0, 0.0) and \
                _float(c, "scale_factor", "constraint", 1.0) == 1.0
            if not ok:
                raise self.fail(f"constraint {c.get('name')}: only identity couplings are supported")
            couplers[_text(c, "dependent_coordinate_name")] = _text(c, "independent_coordinate_names")
        total = 0.0
        for joint, parent, child, pframe in joints:
            if child == eye or child not in bodies:
                continue
            cs = self.check_joint(joint, pframe, must_be_at_origin=False)
            locked = [_bool(c, "locked", False) for c in self.coordinates(joint)]
            if all(locked) and not any(x in couplers for x in cs):
                continue  # a locked eye does not move
            if [couplers.get(x) for x in cs] != coords:
                raise self.fail(f"body {child} moves but is not slaved one-to-one to {', '.join(coords)}")
            total += self.inertia(bodies[child], child)
        return total

    def wrap_objects(self, body: Element) -> dict[str, float]:
        out = {}
        for w in _objects(body.find("WrapObjectSet")):
            name = w.get("name", "")
            if not _bool(w, "active", True):
                continue
            if w.tag == "WrapEllipsoid":
                d = _floats(_text(w, "dimensions"), 3, f"wrap object {name} dimensions")
                if not (d[0] == d[1] == d[2]):
                    raise self.fail(f"wrap object {name}: only spheres (equal radii) are supported, got {d}")
                r = d[0]
            elif w.tag == "WrapSphere":
                r = _float(w, "radius", f"wrap object {name}")
            else:
                raise self.fail(f"wrap object {name}: {w.tag} is not supported")
            if _floats(_text(w, "translation", "0 0 0"), 3, f"wrap object {name}") != (0.0, 0.0, 0.0):
                raise self.fail(f"wrap object {name}: must be centred on the globe")
            if (_text(w, "quadrant", "all") or "all").lower() != "all":
                raise self.fail(f"wrap object {name}: only quadrant 'all' is supported")
            if not (r > 0):
                raise self.fail(f"wrap object {name}: radius must be > 0")
            out[name] = r
        return out

    def muscle(self, f: Element, eye: str, spheres: dict[str, float],
               centre: tuple[float, ...] = (0.0, 0.0, 0.0)) -> tuple[str, Muscle, str]:
        name = f.get("name", "")
        w = f"muscle {name}"
        pts = self.path_points(f)
        if len(pts) != 3 or pts[0][1] != "ground" or pts[1][1] != "ground" or pts[2][1] != eye:
            raise self.fail(f"{w}: the path must be origin (ground) -> pulley (ground) -> insertion ({eye})")
        for k in (0, 2):
            if pts[k][3].tag != "PathPoint":
                raise self.fail(f"{w}: only the pulley (the middle point) may be a MovingPathPoint")
        pulley, motion = pts[1][2], PulleyMotion()
        if pts[1][3].tag == "MovingPathPoint":
            pulley, motion = self.pulley_motion(pts[1][3], self.cmap, f"{w} point {pts[1][0]}")
            if motion.kind == "functions" and centre != (0.0, 0.0, 0.0):
                motion = dataclasses.replace(motion, **{a: _shifted(getattr(motion, a), -c)
                                                        for a, c in zip(("x", "y", "z"), centre)})
        # the ground-fixed points in the eye's own frame (origin at its centre)
        origin = tuple(a - c for a, c in zip(pts[0][2], centre))
        pulley = tuple(a - c for a, c in zip(pulley, centre))
        wraps = _objects(f.find("GeometryPath").find("PathWrapSet"))  # type: ignore[union-attr]
        if len(wraps) != 1:
            raise self.fail(f"{w}: exactly one PathWrap is supported, found {len(wraps)}")
        obj = _text(wraps[0], "wrap_object")
        if obj not in spheres:
            raise self.fail(f"{w}: wrap object {obj!r} is not an active sphere on {eye}")
        rng = _floats(_text(wraps[0], "range", "-1 -1"), 2, f"{w} wrap range")
        if rng != (-1.0, -1.0) and rng != (1.0, 3.0):
            raise self.fail(f"{w}: a PathWrap range other than the whole path is not supported")
        if not _bool(f, "ignore_tendon_compliance", False):
            raise self.fail(f"{w}: an elastic tendon is not supported (ignore_tendon_compliance must be true)")
        if _bool(f, "ignore_activation_dynamics", False):
            raise self.fail(f"{w}: ignore_activation_dynamics is not supported")
        for tag, what in (("pennation_angle_at_optimal", "pennation"), ("fiber_damping", "fiber damping"),
                          ("minimum_activation", "a minimum activation")):
            if _float(f, tag, w, 0.0) != 0.0:
                raise self.fail(f"{w}: {what} ({tag}) other than 0 is not supported")

        def curve(tag: str, cls: type) -> Any:
            e = f.find(tag)
            fields = {}
            for fl in dataclasses.fields(cls):
                t = _text(e, fl.name)
                if t is not None:
                    fields[fl.name] = _floats(t, 1, f"{w} {tag} {fl.name}")[0]
            return cls(**fields) if e is not None else cls()

        m = Muscle(
            name=self.muscle_key(name),
            origin=origin, pulley=pulley, insertion=pts[2][2], wrap_sphere="recti", pulley_motion=motion,
            max_isometric_force=_float(f, "max_isometric_force", w),
            optimal_fiber_length=_float(f, "optimal_fiber_length", w),
            tendon_slack_length=_float(f, "tendon_slack_length", w),
            max_contraction_velocity=_float(f, "max_contraction_velocity", w, 10.0),
            activation_time_constant=_float(f, "activation_time_constant", w, 0.01),
            deactivation_time_constant=_float(f, "deactivation_time_constant", w, 0.04),
            active_force_length=curve("ActiveForceLengthCurve", ActiveForceLength),
            passive_force_length=curve("FiberForceLengthCurve", PassiveForceLength),
            force_velocity=curve("ForceVelocityCurve", ForceVelocity),
        )
        return name, m, obj  # type: ignore[return-value]

    def muscle_key(self, name: str) -> str:
        n = name.lower()
        for key, words in MUSCLE_KEYS.items():
            if words in n or n in (key.lower(), f"r_{key.lower()}", f"l_{key.lower()}"):
                return key
        raise self.fail(f"muscle {name!r} is not one of the six extraocular muscles "
                        "(names must contain Lateral_Rectus, Medial_Rectus, ...)")

    def tissue(self, forces: list[Element], cmap: dict[str, str], others: set[str] = frozenset()) -> Tissue:  # type: ignore[assignment]
        poly: dict[str, dict[tuple[int, int], float]] = {c: {} for c in COORDINATE_NAMES}
        for f in forces:
            if not self.applies(f) or f.tag not in ("SpringGeneralizedForce", "ExpressionBasedCoordinateForce"):
                continue
            c = _text(f, "coordinate")
            if c in others:  # the other eye's tissue
                continue
            if c not in cmap:
                raise self.fail(f"force {f.get('name')} acts on {c!r}, not on a coordinate of the muscled eye")
            if f.tag == "SpringGeneralizedForce":
                w = f"force {f.get('name')}"
                if _float(f, "rest_length", w, 0.0) != 0.0:
                    raise self.fail(f"{w}: a rest_length other than 0 is not supported")
                p = {(1, 0): -_float(f, "stiffness", w, 0.0), (0, 1): -_float(f, "viscosity", w, 0.0)}
            else:
                expr = _text(f, "expression", "0") or "0"
                try:
                    p = parse_polynomial(expr)
                except ModelError as exc:
                    raise self.fail(f"force {f.get('name')}: {exc}") from exc
            for k, v in p.items():
                poly[cmap[c]][k] = poly[cmap[c]].get(k, 0.0) + v
        first = poly[COORDINATE_NAMES[0]]
        for c in COORDINATE_NAMES[1:]:
            if poly[c] != first:
                raise self.fail("the tissue must be the same on all three coordinates "
                                f"({COORDINATE_NAMES[0]}: {first}, {c}: {poly[c]})")
        extra = set(first) - {(1, 0), (3, 0), (0, 1)}
        if extra:
            raise self.fail(f"tissue terms {sorted(extra)} (powers of q, qdot) are not supported; "
                            "the tissue is -kp q - kc q^3 - kd qdot")
        t = Tissue(linear_stiffness=0.0 - first.get((1, 0), 0.0), cubic_stiffness=0.0 - first.get((3, 0), 0.0),
                   damping=0.0 - first.get((0, 1), 0.0))
        if min(t.linear_stiffness, t.cubic_stiffness, t.damping) < 0:
            raise self.fail(f"tissue constants must be >= 0, got {t}")
        return t

    def check_other_sets(self) -> None:
        comps = _objects(self.m.find("ComponentSet"))
        if comps:
            raise self.fail(f"component {comps[0].get('name')!r} of type {comps[0].tag} is not supported")

    def controller(self) -> FixationController | None:
        found = None
        for c in _objects(self.m.find("ControllerSet")):
            if _bool(c, "isDisabled", False) or not _bool(c, "enabled", True):
                continue
            if c.tag != "FixationController" or found is not None:
                raise self.fail(f"controller {c.get('name')!r} of type {c.tag} is not supported")
            w = f"controller {c.get('name')}"
            found = FixationController(
                horizontal_deg=_float(c, "thetaH", w), vertical_deg=_float(c, "thetaV", w),
                velocity_deg_s=_float(c, "saccade_velocity", w), onset_s=_float(c, "saccade_onset", w),
                kp_horizontal=_float(c, "kpH", w), kd_horizontal=_float(c, "kdH", w),
                kp_vertical=_float(c, "kpV", w), kd_vertical=_float(c, "kdV", w),
                kp_torsion=_float(c, "kpT", w), kd_torsion=_float(c, "kdT", w))
        return found


# -- writing ----------------------------------------------------------------------------

def _v(x: Any) -> str:
    if isinstance(x, (tuple, list)):
        return " ".join(repr(float(v)) for v in x)
    return repr(float(x))


def _el(parent: Element, tag: str, text: Any = None, **attrs: str) -> Element:
    e = SubElement(parent, tag, attrs)
    if text is not None:
        e.text = text if isinstance(text, str) else _v(text)
    return e


def to_osim(model: Model, path: str | os.PathLike[str], name: str = "eyesim_model",
            controller: FixationController | None = None) -> Path:
    """Write ``model`` as an OpenSim 4.x model that OpenSim 4.6 loads, with
    absolute socket paths. The wrap rule decides the wrap objects: a geodesic
    model gets WrapSpheres (OpenSim's WrapSphere is the exact geodesic), an
    ``opensim_chords`` model the released model's WrapEllipsoids (OpenSim's
    chord rule). Reading a file back always gives the geodesic rule. A
    FixationController is written as the authors' plugin expects it (OpenSim
    needs that plugin to load it)."""
    return _write([(model, (0.0, 0.0, 0.0))], path, name, controller)


def binocular_to_osim(right: Model, left: Model, centres: Any, path: str | os.PathLike[str],
                      name: str = "eyesim_binocular") -> Path:
    """Both eyes in one OpenSim 4.x model, each on its CustomJoint from ground
    at its centre (the head frame is ground)."""
    return _write([(right, tuple(centres[0])), (left, tuple(centres[1]))], path, name, None)


def _write(eyes: list[tuple[Model, tuple[float, ...]]], path: str | os.PathLike[str], name: str,
           controller: FixationController | None) -> Path:
    two = len(eyes) > 1
    doc = Element("OpenSimDocument", {"Version": "40000"})
    m = _el(doc, "Model", name=name)
    _el(m, "credits", "Written by eyesim from the model of Filip, Stanev & Moustakas (2018).")
    _el(m, "length_units", "meters")
    _el(m, "force_units", "N")
    _el(m, "gravity", (0.0, -9.8066, 0.0))
    _el(m, "Ground", name="ground")
    bodies = _el(_el(m, "BodySet", name="bodyset"), "objects")
    joints = _el(_el(m, "JointSet", name="jointset"), "objects")
    if controller is not None:
        cs = _el(_el(m, "ControllerSet", name="controllerset"), "objects")
        fc = _el(cs, "FixationController", name="fixation_controller")
        for tag, v in (("thetaH", controller.horizontal_deg), ("thetaV", controller.vertical_deg),
                       ("kpH", controller.kp_horizontal), ("kdH", controller.kd_horizontal),
                       ("kpV", controller.kp_vertical), ("kdV", controller.kd_vertical),
                       ("kpT", controller.kp_torsion), ("kdT", controller.kd_torsion),
                       ("saccade_onset", controller.onset_s), ("saccade_velocity", controller.velocity_deg_s)):
            _el(fc, tag, v)
    forces = _el(_el(m, "ForceSet", name="forceset"), "objects")
    for model, centre in eyes:
        _write_eye(model, centre, bodies, joints, forces, f"{model.side[0]}_" if two else "")
    out = Path(path)
    with atomic_write(out, "wb") as fh:
        fh.write(b'<?xml version="1.0" encoding="UTF-8" ?>\n' + tostring(doc, encoding="utf-8"))
    return out


def _write_eye(model: Model, centre: tuple[float, ...], bodies: Element, joints: Element, forces: Element,
               prefix: str) -> None:
    """One eye: its body, joint (from ground, at ``centre``), muscles and tissue."""
    joint_name, coord_names, muscle_names = osim_names(model.side)
    body_name = f"{model.side[0]}_eye"

    def placed(p: tuple[float, ...]) -> tuple[float, ...]:
        return tuple(a + c for a, c in zip(p, centre))

    body = _el(bodies, "Body", name=body_name)
    _el(body, "mass", model.globe.mass)
    _el(body, "mass_center", (0.0, 0.0, 0.0))
    I = model.globe.moment_of_inertia
    _el(body, "inertia", (I, I, I, 0.0, 0.0, 0.0))
    wraps = _el(_el(body, "WrapObjectSet", name="wrapobjectset"), "objects")
    # OpenSim's WrapSphere computes the exact geodesic (our default, to 1e-14 m);
    # its WrapEllipsoid the chord rule. A sphere's orientation is no geometry,
    # but the ellipsoid algorithm depends on it: with the recti ellipsoid
    # unrotated it wraps LR ~1 mm long at some gazes, so it gets the released
    # model's orientation.
    for wname, r, rot in zip(("recti", "obliques"), model.wrap_sphere_radius, ((0.7854, 0.0, 0.0), (0.0, 0.0, 0.0))):
        if model.wrap_arc == "geodesic":
            w = _el(wraps, "WrapSphere", name=f"{prefix}{wname}_wrap")
            _el(w, "xyz_body_rotation", (0.0, 0.0, 0.0))
            _el(w, "translation", (0.0, 0.0, 0.0))
            _el(w, "active", "true")
            _el(w, "quadrant", "all")
            _el(w, "radius", r)
            continue
        w = _el(wraps, "WrapEllipsoid", name=f"{prefix}{wname}_wrap")
        _el(w, "xyz_body_rotation", rot)
        _el(w, "translation", (0.0, 0.0, 0.0))
        _el(w, "active", "true")
        _el(w, "quadrant", "all")
        _el(w, "dimensions", (r, r, r))
    j = _el(joints, "CustomJoint", name=joint_name)
    if centre != (0.0, 0.0, 0.0):
        frames = _el(j, "frames")
        f0 = _el(frames, "PhysicalOffsetFrame", name="ground_offset")
        _el(f0, "socket_parent", "/ground")
        _el(f0, "translation", centre)
        _el(f0, "orientation", (0.0, 0.0, 0.0))
        _el(j, "socket_parent_frame", "ground_offset")
    else:
        _el(j, "socket_parent_frame", "/ground")
    _el(j, "socket_child_frame", f"/bodyset/{body_name}")
    coords = _el(j, "coordinates")
    for k, c in enumerate(COORDINATE_NAMES):
        co = _el(coords, "Coordinate", name=coord_names[k])
        _el(co, "default_value", model.default_q[k])
        _el(co, "default_speed_value", 0.0)
        _el(co, "range", model.coordinate_ranges[k])
        _el(co, "clamped", "false")
        _el(co, "locked", "false")
    st = _el(j, "SpatialTransform")
    for k, c in enumerate(COORDINATE_NAMES):
        ta = _el(st, "TransformAxis", name=f"rotation{k + 1}")
        _el(ta, "coordinates", coord_names[k])
        _el(ta, "axis", model.joint_axes[k])
        _el(_el(ta, "LinearFunction", name="function"), "coefficients", (1.0, 0.0))
    for k in range(3):
        ta = _el(st, "TransformAxis", name=f"translation{k + 1}")
        _el(ta, "coordinates", "")
        _el(ta, "axis", tuple(float(i == k) for i in range(3)))
        _el(_el(ta, "Constant", name="function"), "value", 0.0)
    for mu in model.muscles:
        f = _el(forces, "Millard2012EquilibriumMuscle", name=muscle_names[MUSCLE_NAMES.index(mu.name)])
        _el(f, "min_control", 0.0)
        _el(f, "max_control", 1.0)
        gp = _el(f, "GeometryPath", name="path")
        pps = _el(_el(gp, "PathPointSet"), "objects")
        for label, loc, frame in (("origin", placed(mu.origin), "/ground"), ("pulley", placed(mu.pulley), "/ground"),
                                  ("insertion", mu.insertion, f"/bodyset/{body_name}")):
            pm = mu.pulley_motion
            if label == "pulley" and pm.kind == "follows":
                raise ModelError(f"muscle {mu.name}: active pulleys (pulley_motion kind 'follows') turn with two "
                                 "coordinates and have no OpenSim MovingPathPoint equivalent")
            if label == "pulley" and pm.kind == "functions":
                p = _el(pps, "MovingPathPoint", name=f"{prefix}{mu.name}-{label}")
                _el(p, "socket_parent_frame", frame)
                coordinate = coord_names[COORDINATE_NAMES.index(pm.coordinate)]
                for a, c in zip(("x", "y", "z"), centre):
                    _write_function(_el(p, f"{a}_location"), _shifted(getattr(pm, a), c))
                for a in ("x", "y", "z"):
                    _el(p, f"socket_{a}_coordinate", f"/jointset/{joint_name}/{coordinate}")
                continue
            p = _el(pps, "PathPoint", name=f"{prefix}{mu.name}-{label}")
            _el(p, "socket_parent_frame", frame)
            _el(p, "location", loc)
        pw = _el(_el(_el(gp, "PathWrapSet"), "objects"), "PathWrap", name=f"{prefix}{mu.name}-wrap")
        _el(pw, "wrap_object", f"{prefix}{mu.wrap_sphere}_wrap")
        _el(pw, "method", "axial")
        _el(pw, "range", (-1.0, -1.0))
        for tag in ("max_isometric_force", "optimal_fiber_length", "tendon_slack_length",
                    "max_contraction_velocity", "activation_time_constant", "deactivation_time_constant"):
            _el(f, tag, getattr(mu, tag))
        _el(f, "pennation_angle_at_optimal", 0.0)
        _el(f, "ignore_tendon_compliance", "true")
        _el(f, "ignore_activation_dynamics", "false")
        _el(f, "fiber_damping", 0.0)
        _el(f, "default_activation", 0.0)
        _el(f, "minimum_activation", 0.0)
        for tag, data in (("ActiveForceLengthCurve", mu.active_force_length),
                          ("ForceVelocityCurve", mu.force_velocity),
                          ("FiberForceLengthCurve", mu.passive_force_length)):
            c = _el(f, tag, name=tag)
            values = dataclasses.asdict(data)
            optional = {"stiffness_at_low_force", "stiffness_at_one_norm_force", "curviness"}
            if tag == "FiberForceLengthCurve" and any(values[k] == 0.0 for k in optional):
                if any(values[k] != 0.0 for k in optional):
                    raise ModelError("the passive curve's stiffnesses and curviness must all be set or all "
                                     "be left at OpenSim's defaults (0)")
                values = {k: v for k, v in values.items() if k not in optional}
            for k, v in values.items():
                _el(c, k, v)
    t = model.tissue
    for k, c in enumerate(COORDINATE_NAMES):
        e = _el(forces, "ExpressionBasedCoordinateForce", name=f"{coord_names[k]}_tissue" if prefix else f"{c}_tissue")
        _el(e, "coordinate", coord_names[k])
        _el(e, "expression", f"-{_v(t.linear_stiffness)}*q-{_v(t.cubic_stiffness)}*q^3-{_v(t.damping)}*qdot")
