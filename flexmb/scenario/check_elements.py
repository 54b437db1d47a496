"""Validation of what the extension registries declare: driver keys, force elements, constraints,
body points and recorded points (``outputs.points``), against the ``flexmb.description.schema`` fields of each
registered class. Every problem is reported with its file, line and key path; the classes receive SI
values only.
"""
from __future__ import annotations

import numpy as np

from ..description import signals
from ..constraints import CONSTRAINTS
from ..elements import FORCES
from ..description import schema as S
from ..description.schema import Field, FieldKind
from ..description.units import Kind, expected, label, show_value
from .check import ABSENT, Checker, unknown_message
from ..description.spec import BodyKind, BodyPoint, ConstraintSpec, ForceSpec, JointType

POINT_TOLERANCE = 1e-9
"""Relative tolerance of the 'inside the volume' test of body points on flexible bodies."""

CONSTRAINT_KEYS = ("type", "body1", "at1", "body2", "at2", "axis", "planar")
POINT_KEYS = ("body", "at")


def _joint_relative(unit) -> bool:
    """A unit named after the joint ('joint_speed', ...) rather than a ``Kind``."""
    return isinstance(unit, str) and not isinstance(unit, Kind)


def joint_units(jtype: JointType) -> dict[str, Kind]:
    """What the joint-relative unit kinds of ``schema`` mean on a joint of this type."""
    rev = jtype is JointType.REVOLUTE
    return {"joint_position": Kind.ANGLE if rev else Kind.LENGTH,
            "joint_speed": Kind.ANGULAR_SPEED if rev else Kind.VELOCITY,
            "joint_force_or_torque": Kind.TORQUE if rev else Kind.FORCE}


class ElementChecks(Checker):
    """Checks of ``fields`` mappings, body points, constraints, forces and recorded points. Needs
    ``self.bodies`` (name -> BodySpec or None), ``self.joint_specs``, ``self.driven`` (set of driven
    joint names) set by the validator."""

    # ------------------------------------------------------------------ body points
    def body_point(self, p, body: str, raw) -> np.ndarray | None:
        """A point (3,) of body ``body`` (or of the world) at path p; None (reported) if invalid.
        On a flexible body with geometry it must lie within the body's volume."""
        at = self.vector(p, raw, Kind.LENGTH, default=np.zeros(3))
        if at is None or body == "world":
            return at
        spec = self.bodies.get(body)
        if spec is not None and getattr(spec.shapes, "type_name", "") == "fe_solid":
            return self.solid_point(p, body, spec.shapes, at, raw)
        if spec is None or spec.kind is not BodyKind.FLEXIBLE or spec.geometry is None:
            return at                      # rigid bodies take any point (their frame extends rigidly)
        g = spec.geometry
        L = float(g.length)
        hy, hz = g.section.half_extent
        if not g.contains(at, POINT_TOLERANCE)[0]:
            where = (f"within {hy:g} m of it" if g.section.round else
                     f"|y| <= {hy:g} m, |z| <= {hz:g} m about it")
            self.err(p, f"expected a point of the flexible body '{body}' (0 <= x <= {L:g} m along its "
                        f"axis, {where}), got {show_value(raw)}")
            return None
        return at

    def solid_point(self, p, body, shapes, at, raw):
        """A point of a solid body: one of its interface points, or inside its mesh."""
        from ..numerics.meshes import TetLocator, build_mesh
        size = shapes.mesh.length
        if any(np.linalg.norm(at - np.asarray(i.at, float)) <= 1e-9 * size for i in shapes.interfaces):
            return at
        if TetLocator(build_mesh(shapes.mesh))(at[None])[1][0]:
            return at
        lo, hi = shapes.mesh.bounds
        itf = ", ".join(str(list(i.at)) for i in shapes.interfaces) or "none"
        self.err(p, f"expected a point of the solid body '{body}' (inside its mesh, within {list(lo)} to {list(hi)} "
                    f"m, or one of its interface points: {itf}), got {show_value(raw)}")
        return None

    def body_name(self, p, value, *, world: bool) -> str | None:
        return self._name(p, value, "body", (["world"] if world else []) + list(self.bodies_raw))

    def joint_name(self, p, value) -> str | None:
        return self._name(p, value, "joint", list(self.joints_raw))

    def _name(self, p, value, what: str, valid: list[str]) -> str | None:
        """``value`` if it is one of the ``valid`` names, else None (reported, unless the references
        are known to be broken already); ``unknown_message`` shows a non-string value itself."""
        if isinstance(value, str) and value in valid:
            return value
        if self.refs_ok:
            self.err(p, unknown_message(what, value, valid))
        return None

    # ------------------------------------------------------------------ generic fields
    def fields(self, p, raw, fields: dict[str, Field], *, fixed_keys=(), units=None, joint_key=None,
               allow_negative=False):
        """Validate mapping ``raw`` at path p against ``fields`` (plus ``fixed_keys`` checked by the
        caller); returns the dict of SI values, or None if any key failed (always with a problem reported,
        here or at the joint ``joint_key`` names). ``units``: what the joint-relative units mean (the
        joint's); without them a key in such a unit takes its ``body_unit`` when no joint is named.
        Stiffness and damping keys (``schema.SIGNED_KINDS``) must be nonnegative (matrices: their symmetric
        part positive semidefinite) unless ``allow_negative`` (then a warning is recorded)."""
        m = self.mapping(p, raw, (*fixed_keys, *fields))
        if m is None:
            return None
        units = dict(units or {})
        if not units and not (joint_key and joint_key in m):       # acting on a body, not on a joint
            units = {f.unit: f.body_unit for f in fields.values() if _joint_relative(f.unit) and f.body_unit}
        out, ok = {}, True
        # bodies first: points depend on them
        order = sorted(fields, key=lambda k: fields[k].kind is FieldKind.POINT)
        for key in order:
            f = fields[key]
            q = p + (key,)
            if key not in m:
                if f.required:
                    self.missing(p, key)
                    ok = False
                elif f.kind is FieldKind.POINT:
                    out[key] = np.zeros(3) if out.get(f.of) is not None else None
                else:
                    out[key] = f.default
                continue
            if _joint_relative(f.unit) and f.unit not in units:
                ok = False
                if not (joint_key and joint_key in m):      # otherwise the joint is in error (reported there)
                    self.err(q, f"in the units of a joint's coordinate; expected '{joint_key or 'joint'}' "
                                f"(the joint it acts on), got none", key=True)
                continue
            v = self.field(q, m[key], f, out, units, m, allow_negative=allow_negative)
            if v is None:
                ok = False
            out[key] = v
        return out if ok else None

    def definite(self, q, x, raw, unit, allow: bool) -> bool:
        """Whether the stiffness or damping ``x`` (a number or 3 x 3) at q stores or dissipates energy
        (nonnegative; symmetric part positive semidefinite); else reported, or only warned if ``allow``."""
        ev = S.indefinite(x)
        if ev is None:
            return True
        what = expected(unit, "nonnegative") if np.ndim(x) == 0 else (
            f"a {label(unit)} matrix whose symmetric part is positive semidefinite")
        got = (f"{show_value(raw)}" + ("" if np.ndim(x) == 0 else
                                       f" (eigenvalues of its symmetric part {np.array2string(ev, precision=4)})"))
        if allow:
            self.warn(q, f"{got}: not positive semidefinite, accepted by allow_negative: true (it feeds energy in)")
            return True
        self.err(q, f"expected {what}, got {got}; give the element allow_negative: true for a deliberately "
                    f"destabilising one")
        return False

    def field(self, q, value, f: Field, sofar: dict, units: dict, given: dict, *, allow_negative=False):
        unit = units.get(f.unit, f.unit) if _joint_relative(f.unit) else f.unit
        k = f.kind
        signed = unit in S.SIGNED_KINDS
        if k is FieldKind.QUANTITY:
            x = self.qty(q, value, unit, check=None if signed else f.check)
            return x if x is None or not signed or self.definite(q, x, value, unit, allow_negative) else None
        if k is FieldKind.VECTOR:
            return self.vector(q, value, unit)
        if k is FieldKind.MATRIX:
            x = self.matrix3(q, value, unit)
            return x if x is None or not signed or self.definite(q, x, value, unit, allow_negative) else None
        if k is FieldKind.DIRECTION:
            return self.direction(q, value)
        if k is FieldKind.CHOICE:
            return self.choice(q, value, f.choices)
        if k is FieldKind.BODY:
            return self.body_name(q, value, world=f.world)
        if k is FieldKind.JOINT:
            return self.joint_name(q, value)
        if k is FieldKind.POINT:
            body = sofar.get(f.of)
            if body is None:
                if f.of not in given:
                    self.err(q, f"a point needs '{f.of}' (the body it is on), got no '{f.of}'", key=True)
                return None
            return self.body_point(q, body, value)
        if k is FieldKind.SIGNAL:
            return self.signal(q, value, unit, f.size)
        if k is FieldKind.SPEED_TABLE:
            return self.speed_table(q, value)
        raise AssertionError(k)  # pragma: no cover

    def speed_table(self, p, value):
        """``{speeds: [...], kyy: [...], kyz: [...], cyy: [...], ...}`` -> {'speeds': (n,), 'K': (n, 3, 3),
        'C': (n, 3, 3), 'given': {'kyy', ...}}: bearing coefficients against speed (strictly increasing,
        rad/s), each entry a list of the same length (N/m for k.., N s/m for c..)."""
        entries = [f"{t}{a}{b}" for t in "kc" for a in "xyz" for b in "xyz"]
        m = self.mapping(p, value, ("speeds", *entries), ("speeds",))
        if m is None or "speeds" not in m or any(k not in entries and k != "speeds" for k in m):
            return None
        sp = m["speeds"]
        if not (isinstance(sp, list) and len(sp) >= 2):
            self.err(p + ("speeds",), f"expected a list of at least 2 speeds, got {show_value(sp)}")
            return None
        speeds = [self.qty(p + ("speeds", i), v, Kind.ANGULAR_SPEED) for i, v in enumerate(sp)]
        if None in speeds:
            return None
        speeds = np.array(speeds)
        if np.any(np.diff(speeds) <= 0):
            self.err(p + ("speeds",), f"expected strictly increasing speeds, got {show_value(sp)}")
            return None
        given = [k for k in entries if k in m]
        if not given:
            self.err(p, f"expected at least one coefficient ({', '.join(entries[:4])}, ...), got only speeds")
            return None
        K, C = np.zeros((len(speeds), 3, 3)), np.zeros((len(speeds), 3, 3))
        for key in given:
            vals = m[key]
            if not (isinstance(vals, list) and len(vals) == len(speeds)):
                self.err(p + (key,), f"expected a list of {len(speeds)} values (one per speed), got {show_value(vals)}")
                return None
            kind = Kind.STIFFNESS if key[0] == "k" else Kind.DAMPING
            xs = [self.qty(p + (key, i), v, kind) for i, v in enumerate(vals)]
            if None in xs:
                return None
            (K if key[0] == "k" else C)[:, "xyz".index(key[1]), "xyz".index(key[2])] = xs
        return {"speeds": speeds, "K": K, "C": C, "given": set(given)}

    def signal(self, p, value, kind, size):
        """A constant (quantity, or list of 3 with size 3), {harmonic: {amplitude, frequency, phase,
        offset}} or {table: {times: [...], values: [...]}} ('time' an alias of 'times'); size 0: scalar or 3-vector (the caller's
        check decides which is right)."""
        def const(q, v):
            if isinstance(v, list):
                if size == 1:
                    self.err(q, f"expected one value, {self._expected(kind)}, got {show_value(v)}")
                    return None
                return self.vector(q, v, kind)
            if size == 3:
                self.err(q, f"expected a list of 3 values, each {self._expected(kind)}, got {show_value(v)}")
                return None
            return self.qty(q, v, kind)

        if not isinstance(value, dict):
            c = const(p, value)
            return None if c is None else signals.Constant(c, 3 if np.ndim(c) else 1)
        m = self.mapping(p, value, ("harmonic", "table"))
        if m is None:
            return None
        if not self.exactly_one(p, m, ("harmonic", "table")):
            return None
        if "harmonic" in m:
            q = p + ("harmonic",)
            h = self.mapping(q, m["harmonic"], ("amplitude", "frequency", "phase", "offset"),
                             ("amplitude", "frequency"))
            if h is None or "amplitude" not in h or "frequency" not in h:
                return None
            amp = const(q + ("amplitude",), h["amplitude"])
            freq = self.qty(q + ("frequency",), h["frequency"], Kind.FREQUENCY, check="positive")
            phase = self.qty(q + ("phase",), h.get("phase", ABSENT), Kind.ANGLE, default=0.0)
            off = const(q + ("offset",), h["offset"]) if "offset" in h else 0.0 * (amp if amp is not None else 0.0)
            if amp is None or freq is None or phase is None or off is None:
                return None
            return signals.Harmonic(amp, freq, phase, off, 3 if np.ndim(amp) else 1)
        q = p + ("table",)
        tb = self.mapping(q, m["table"], ("times", "time", "values"), ("values",))
        if tb is None or "values" not in tb:
            return None
        tkeys = [k for k in ("times", "time") if k in tb]     # 'times' as documented; 'time' kept as an alias
        if len(tkeys) != 1:
            self.err(q, "expected 'times' (the sample times; 'time' is an alias), got "
                        + ("both 'times' and 'time'" if tkeys else "neither"))
            return None
        tk = tkeys[0]
        ts, vs = tb[tk], tb["values"]
        if not isinstance(ts, list) or len(ts) < 2 or not isinstance(vs, list) or len(vs) != len(ts):
            self.err(q, f"expected '{tk}' (at least 2 times) and 'values' of the same length, got "
                        f"{show_value(ts)} and {show_value(vs)}")
            return None
        times = [self.qty(q + (tk, i), t, Kind.TIME) for i, t in enumerate(ts)]
        vals = [const(q + ("values", i), v) for i, v in enumerate(vs)]
        if any(t is None for t in times) or any(v is None for v in vals):
            return None
        times = np.array(times)
        if np.any(np.diff(times) <= 0):
            self.err(q + (tk,), f"expected strictly increasing times, got {show_value(ts)}")
            return None
        sizes = {np.ndim(v) for v in vals}
        if len(sizes) != 1:
            self.err(q + ("values",), f"expected values of one size (all scalars or all 3-vectors), "
                                      f"got {show_value(vs)}")
            return None
        return signals.Table(times, np.array(vals, float), 3 if sizes == {1} else 1)

    @staticmethod
    def _expected(kind):
        from ..description.units import expected
        return expected(kind)

    # ------------------------------------------------------------------ constraints
    def constraints(self, raw) -> dict[str, ConstraintSpec]:
        out = {}
        for name, item in (raw or {}).items():
            p = ("constraints", name)
            if not self.check_name(p, name, "constraint"):
                continue
            m = self.mapping(p, item, CONSTRAINT_KEYS, ("type", "body1", "body2"))
            if m is None:
                continue
            ctype = self.choice(p + ("type",), m.get("type", ABSENT), CONSTRAINTS.names())
            b1 = self.body_name(p + ("body1",), m["body1"], world=True) if "body1" in m else None
            b2 = self.body_name(p + ("body2",), m["body2"], world=True) if "body2" in m else None
            at1 = self.body_point(p + ("at1",), b1, m.get("at1", ABSENT)) if b1 else None
            at2 = self.body_point(p + ("at2",), b2, m.get("at2", ABSENT)) if b2 else None
            if b1 is not None and b1 == b2:
                what = "the world with itself" if b1 == "world" else f"body '{b1}' with itself"
                self.err(p + ("body2",), f"a constraint connects two different bodies; expected body2 "
                                         f"other than '{b1}', got {what}")
                continue
            if ctype is None or b1 is None or b2 is None or at1 is None or at2 is None:
                continue
            cls = CONSTRAINTS[ctype]
            axis = planar = None
            if "axis" in m:
                if not cls.NEEDS_AXIS:
                    self.err(p + ("axis",), f"not used by a {ctype} constraint (only revolute and "
                                            f"prismatic ones have an axis)", key=True)
                    continue
                axis = self.direction(p + ("axis",), m["axis"])
                if axis is None:
                    continue
            if "planar" in m:
                planar = self.direction(p + ("planar",), m["planar"])
                if planar is None:
                    continue
            if cls.NEEDS_AXIS and axis is None:
                if ctype == "revolute" and planar is not None:
                    axis = planar
                else:
                    self.missing(p, "axis")
                    continue
            problem = cls.check(axis, planar)
            if problem:
                self.err(p + ("planar",), problem)
                continue
            out[name] = ConstraintSpec(name, ctype, BodyPoint(b1, at1), BodyPoint(b2, at2), axis, planar,
                                       self.source(p))
        return out

    # ------------------------------------------------------------------ forces
    def forces(self, raw) -> dict[str, ForceSpec]:
        out = {}
        for name, item in (raw or {}).items():
            p = ("forces", name)
            if not self.check_name(p, name, "force element"):
                continue
            if not isinstance(item, dict):
                self.err(p, f"expected a mapping (keys: type, ...), got {show_value(item)}")
                continue
            if "type" not in item:
                self.missing(p, "type")
                continue
            ftype = self.choice(p + ("type",), item["type"], FORCES.names())
            if ftype is None:
                continue
            cls = FORCES[ftype]
            units = {}
            jkey = cls.JOINT
            if jkey and isinstance(item.get(jkey), str) and item[jkey] in self.joint_specs:
                js = self.joint_specs[item[jkey]]
                if js is not None and js.type.scalar:
                    units = joint_units(js.type)
            signed = any(f.unit in S.SIGNED_KINDS or f.kind is FieldKind.SPEED_TABLE for f in cls.FIELDS.values())
            fixed = ("type", "allow_negative") if signed else ("type",)
            allow = self.boolean(p + ("allow_negative",), item.get("allow_negative", ABSENT), default=False) \
                if signed else False
            values = self.fields(p, item, cls.FIELDS, fixed_keys=fixed, units=units, joint_key=jkey,
                                 allow_negative=bool(allow))
            if values is None or allow is None:
                continue
            if signed:
                values["allow_negative"] = allow
            bad = False
            for key, msg in cls.check(values):
                self.err(p + ((key,) if key else ()), msg)
                bad = True
            if allow and not bad:
                for key, msg in cls.check({**values, "allow_negative": False}):
                    self.warn(p + ((key,) if key else ()), f"accepted by allow_negative: true: {msg}")
            if jkey and values.get(jkey) is not None:
                bad |= not self.force_joint(p + (jkey,), values[jkey], ftype)
            for key, f in cls.FIELDS.items():
                sig = values.get(key)
                if f.kind is FieldKind.SIGNAL and f.size == 0 and sig is not None:
                    want = 1 if jkey and values.get(jkey) is not None else 3
                    if sig.size != want:
                        self.err(p + (key,), "expected one value (a torque on a joint)" if want == 1 else
                                 "expected a list of 3 values (a torque on a body, N m)")
                        bad = True
            if not bad:
                for bkey, pkey in cls.POINTS:
                    if values.get(bkey) is not None:
                        values[pkey] = values[pkey] if values.get(pkey) is not None else np.zeros(3)
                out[name] = ForceSpec(name, ftype, values, self.source(p))
        return out

    def force_joint(self, p, jname, ftype) -> bool:
        js = self.joint_specs.get(jname)
        if js is None:
            return False
        if not js.type.scalar:
            self.err(p, f"a {ftype} acts on one joint coordinate; expected a revolute or prismatic "
                        f"joint, got '{jname}', a {js.type} joint")
            return False
        if jname in self.driven:
            self.err(p, f"joint '{jname}' is driven (drivers.{jname}): its motion is prescribed, so a "
                        f"{ftype} on it would do nothing; expected an undriven joint (remove the driver "
                        f"to make the speed an outcome)")
            return False
        return True

    # ------------------------------------------------------------------ recorded points
    def output_points(self, p, raw) -> dict[str, BodyPoint] | None:
        pts = self.names_mapping(p, raw, "point", none_ok=True)
        if pts is None:
            return None
        out = {}
        for name, item in pts.items():
            q = p + (name,)
            if not self.check_name(q, name, "point"):
                continue
            m = self.mapping(q, item, POINT_KEYS, ("body",))
            if m is None or "body" not in m:
                continue
            b = self.body_name(q + ("body",), m["body"], world=False)
            if b is None:
                continue
            at = self.body_point(q + ("at",), b, m.get("at", ABSENT))
            if at is not None:
                out[name] = BodyPoint(b, at)
        return out
