"""Validation of a merged scenario tree -> ``Scenario`` (top level, joints, drivers,
initial state, solver, outputs; bodies in ``check_bodies``)."""
from __future__ import annotations


import numpy as np

from ..drivers import DRIVERS
from ..description.units import Kind, show_value, speeds_to_si
from ..description import spec
from ..numerics.rotations import exp3
from .check import ABSENT, SCENARIO_NAME, suggest, unknown_message
from .check_bodies import BodyChecks
from .check_elements import ElementChecks, joint_units
from ..description.spec import FRAMES, SOLVER_METHODS, BodyInitial, BodyKind, BodySpec, DriverSpec, FreeJointInitial, JointSpec, JointType, OutputsSpec, Scenario, ScalarJointInitial, SolverSpec


TOP_KEYS = ("name", "description", "bodies", "joints", "constraints", "forces", "drivers", "initial",
            "solver", "outputs", "gravity", "modes", "dask")
MODES_KEYS = ("speeds", "frame", "joint")
JOINT_KEYS = ("type", "parent", "at", "child", "axis", "origin")
OUTPUT_KEYS = ("plots", "animation", "points")


class Validator(BodyChecks, ElementChecks):
    """Checks a whole merged tree; ``scenario(tree)`` returns the ``Scenario`` (or None if
    any problem was reported, all of them through ``ctx``)."""

    # ---- the scenario

    def scenario(self, tree: dict) -> Scenario | None:
        top = self.mapping((), tree, TOP_KEYS, ("name", "bodies", "joints", "solver"))
        get = top.get
        name = self.string(("name",), get("name", ABSENT), pattern=SCENARIO_NAME,
                           what="a scenario name (letters, digits, '_', '-', '.'), "
                                "used as the output folder name")
        desc = get("description", ABSENT)
        description = "" if desc is None else self.string(("description",), desc, default="")

        bodies_raw = (self.names_mapping(("bodies",), get("bodies"), "body", non_empty=True)
                      if "bodies" in top else None)
        joints_raw = (self.names_mapping(("joints",), get("joints"), "joint")
                      if "joints" in top else None)
        # cross-references into a broken bodies/joints mapping would only repeat its error
        self.refs_ok = bodies_raw is not None and joints_raw is not None
        bodies_raw, joints_raw = bodies_raw or {}, joints_raw or {}
        self.bodies_raw, self.joints_raw = bodies_raw, joints_raw
        self.check_names(bodies_raw, joints_raw)
        bodies = {n: self.body(n, b) for n, b in bodies_raw.items() if n not in self.broken}
        self.bodies = bodies
        joints = self.joints(joints_raw, bodies_raw)
        self.joint_specs = joints
        drivers_raw = self.names_mapping(("drivers",), get("drivers", None), "joint",
                                         none_ok=True) or {}
        self.driven = set(drivers_raw)
        drivers = self.drivers(drivers_raw, joints_raw, joints)
        constraints_raw = self.names_mapping(("constraints",), get("constraints", None), "constraint",
                                             none_ok=True) or {}
        constraints = self.constraints(constraints_raw)
        forces_raw = self.names_mapping(("forces",), get("forces", None), "force element",
                                        none_ok=True) or {}
        forces = self.forces(forces_raw)
        self.free_inertia(bodies, joints, constraints_raw)
        initial_raw = self.names_mapping(("initial",), get("initial", None), "body or joint",
                                         none_ok=True) or {}
        initial_bodies, initial_joints = self.initial(initial_raw, bodies_raw, bodies,
                                                      joints_raw, joints, drivers_raw)
        solver = self.solver(get("solver")) if "solver" in top else None
        outputs = self.outputs(get("outputs", None))
        gravity = get("gravity", None)
        if gravity is not None:
            gravity = self.vector(("gravity",), gravity, Kind.ACCELERATION)

        modes = self.modes(get("modes", None), joints_raw)
        dask = self.dask(get("dask", None))

        if self.ctx.problems:
            return None
        return Scenario(name=name, description=description, bodies=bodies, joints=joints,
                        drivers=drivers, initial_bodies=initial_bodies,
                        initial_joints=initial_joints, solver=solver, outputs=outputs,
                        gravity=gravity, modes=modes, constraints=constraints, forces=forces,
                        dask_scheduler=dask)

    def dask(self, raw) -> str | None:
        """``dask: {scheduler: ADDRESS}``: the Dask distributed scheduler ``flexmb sweep`` uses by default."""
        if raw is None:
            return None
        m = self.mapping(("dask",), raw, ("scheduler",), ("scheduler",))
        if m is None or "scheduler" not in m:
            return None
        return self.string(("dask", "scheduler"), m["scheduler"],
                           what="a scheduler address (e.g. 'tcp://10.0.0.5:8786')")

    def source(self, path) -> str:
        """'file:line:col' of the key at ``path`` (or '--set KEY'), for messages of later stages."""
        mark, found = self.ctx.mark_of(tuple(path))
        return mark.where(key=found == tuple(path))

    def check_names(self, bodies_raw, joints_raw):
        for group, names, what in (("bodies", bodies_raw, "body"), ("joints", joints_raw, "joint")):
            for n in names:
                if n == "world":
                    self.err((group, n), "'world' is reserved for the fixed world frame; "
                                         "expected another name", key=True)
                else:
                    self.check_name((group, n), n, what)
        for n in joints_raw:
            if n in bodies_raw:
                self.err(("joints", n), f"joint name '{n}' is also a body name; bodies and "
                                        f"joints need distinct names", key=True)

    # ---- joints

    def joints(self, joints_raw, bodies_raw) -> dict[str, JointSpec]:
        specs: dict[str, JointSpec | None] = {}
        parents: dict[str, str] = {}
        child_of: dict[str, str] = {}
        parent_body: dict[str, str] = {}
        for name, raw in joints_raw.items():            # children first: a body parent needs its joint
            if isinstance(raw, dict) and isinstance(raw.get("child"), str):
                child_of.setdefault(raw["child"], name)
        child_of_seen: dict[str, str] = {}
        for name, raw in joints_raw.items():
            p = ("joints", name)
            m = self.mapping(p, raw, JOINT_KEYS, ("type", "parent"))
            if m is None:
                specs[name] = None
                continue
            jtype = self.choice(p + ("type",), m.get("type", ABSENT),
                                [t.value for t in JointType])
            parent = m.get("parent", ABSENT)
            at = None
            bad = False
            if parent is not ABSENT:
                if not isinstance(parent, str):
                    self.err(p + ("parent",), f"expected 'world', a joint or a body name, "
                                              f"got {show_value(parent)}")
                    bad = True
                elif parent in bodies_raw:
                    carrier = child_of.get(parent)
                    if carrier is None:
                        bad = True           # the body's own 'not attached' error is reported
                    else:
                        parents[name] = carrier
                        parent_body[name] = parent
                        at = self.body_point(p + ("at",), parent, m.get("at", ABSENT))
                        bad = at is None
                elif parent != "world" and parent not in joints_raw:
                    valid = ["world", *(j for j in joints_raw if j != name), *bodies_raw]
                    self.err(p + ("parent",), unknown_message("joint or body", parent, valid))
                    bad = True
                else:
                    parents[name] = parent
            if "at" in m and name not in parent_body and not bad:
                self.err(p + ("at",), "a point on the parent body; expected a body as parent "
                                      f"(not {show_value(parent)}): use origin for a joint on a frame",
                         key=True)
                bad = True
            child = m.get("child", ABSENT)
            if child is not ABSENT:
                if not self.refs_ok:
                    child = None
                elif not isinstance(child, str) or child not in bodies_raw:
                    self.err(p + ("child",), unknown_message("body", child, bodies_raw))
                    child = None
                elif child in child_of_seen:
                    self.err(p + ("child",), f"body '{child}' is already the child of joint "
                                             f"'{child_of_seen[child]}'; a body hangs on one joint (close a "
                                             f"loop with a constraint)")
                    child = None
                elif parent_body.get(name) == child:
                    self.err(p + ("child",), f"joint '{name}' sits on body '{child}' and carries it; "
                                             f"expected another body as child")
                    child = None
                else:
                    child_of_seen[child] = name
            else:
                child = None
            axis = None
            if jtype in ("revolute", "prismatic"):
                if "axis" not in m:
                    self.missing(p, "axis")
                else:
                    axis = self.direction(p + ("axis",), m["axis"])
            elif jtype is not None and "axis" in m:
                self.err(p + ("axis",), f"not allowed for a {jtype} joint (only revolute and "
                                        f"prismatic joints have an axis)", key=True)
            pos, rot = self.origin(p + ("origin",), m.get("origin", ABSENT))
            if bad or jtype is None or pos is None or rot is None or (
                    jtype in ("revolute", "prismatic") and axis is None):
                specs[name] = None
            else:
                specs[name] = JointSpec(name, JointType(jtype), m.get("parent"), child, axis,
                                        pos, rot, at, self.source(p))
        for b in bodies_raw if self.refs_ok else ():
            if b not in child_of_seen and b not in self.broken:
                if b in child_of:
                    continue                 # its joint's error is reported
                self.err(("bodies", b), f"body '{b}' is not attached: expected one joint with "
                                        f"'child: {b}', got none", key=True)
        order = self.topological(list(joints_raw), parents)
        return {n: specs[n] for n in order}

    def topological(self, names, parents):
        """Parents before children, otherwise as written; reports cycles."""
        order, done, reported = [], set(), set()

        def visit(n, stack):
            if n in done:
                return
            if n in stack:
                cycle = stack[stack.index(n):] + [n]
                if not set(cycle) & reported:
                    reported.update(cycle)
                    self.err(("joints", cycle[0], "parent"),
                             f"joints form a cycle: {' -> '.join(cycle)}; expected a tree "
                             f"rooted at 'world'")
                return
            par = parents.get(n)
            if par is not None and par != "world":
                visit(par, stack + [n])
            if n not in done:
                done.add(n)
                order.append(n)

        for n in names:
            visit(n, [])
        return order

    def origin(self, p, raw):
        if raw is ABSENT or raw is None:
            return np.zeros(3), np.eye(3)
        m = self.mapping(p, raw, ("position", "rotation"))
        if m is None:
            return None, None
        pos = self.vector(p + ("position",), m.get("position", ABSENT), Kind.LENGTH,
                          default=np.zeros(3))
        rot = self.rotation(p + ("rotation",), m.get("rotation", ABSENT))
        return pos, rot

    def rotation(self, p, raw):
        if raw is ABSENT or raw is None:
            return np.eye(3)
        m = self.mapping(p, raw, ("axis", "angle"), ("axis", "angle"))
        if m is None or "axis" not in m or "angle" not in m:
            return None
        axis = self.direction(p + ("axis",), m["axis"])
        angle = self.qty(p + ("angle",), m["angle"], Kind.ANGLE)
        if axis is None or angle is None:
            return None
        return exp3(np.asarray(axis, float) * angle)

    def free_inertia(self, bodies, joints, constraints_raw):
        """Refuse a rigid body (given by mass, com, inertia) without inertia about a rotation its undriven
        joint leaves free: about a revolute joint's axis (through the joint, com offset included) or, on a
        free joint, about any axis through its centre of mass. Its mass matrix would be singular (a
        LinAlgError with no place named). Checked where the body carries nothing else (no joint hangs on it,
        no constraint holds it), where the body alone decides; the build's mass-matrix check covers the rest."""
        hung = {j.parent for j in joints.values() if j is not None}
        held = set()
        for c in constraints_raw.values():
            if isinstance(c, dict):
                held.update(str(c.get(k)) for k in ("body1", "body2"))
        for jname, j in joints.items():
            if j is None or j.child is None or jname in self.driven or j.type not in (JointType.REVOLUTE,
                                                                                       JointType.FREE):
                continue
            b = bodies.get(j.child)
            if b is None or b.inertia is None or {jname, j.child} & hung or j.child in held:
                continue
            ri = b.inertia
            c = np.asarray(ri.com, float)
            Ic = np.asarray(ri.inertia, float)
            scale = max(float(np.trace(Ic)), ri.mass * float(c @ c), 0.0)
            p = ("bodies", j.child, "inertia")
            if j.type is JointType.REVOLUTE:
                a = np.asarray(j.axis, float)
                Io = Ic + ri.mass * (float(c @ c) * np.eye(3) - np.outer(c, c))
                about = float(a @ Io @ a)
                if about <= 1e-12 * scale or about <= 0.0:
                    self.err(p, f"expected a moment of inertia about the axis [{', '.join(f'{x:g}' for x in a)}] "
                                f"of joint '{jname}' (revolute, undriven: that rotation is free) greater than 0, got "
                                f"{about:.3g} kg m^2 about it (inertia and com together); the mass matrix would be "
                                f"singular: give that moment, or drive the joint")
            else:
                ev = np.linalg.eigvalsh(0.5 * (Ic + Ic.T))
                if ev[0] <= 1e-12 * max(ev[-1], 0.0) or ev[-1] <= 0.0:
                    self.err(p, f"expected principal moments all greater than 0 for a body on the free joint "
                                f"'{jname}' (every rotation is free), got {np.array2string(ev, precision=4)} "
                                f"kg m^2; the mass matrix would be singular")

    # ---- drivers

    def drivers(self, drivers_raw, joints_raw, joints) -> dict[str, DriverSpec]:
        out = {}
        for jname, raw in drivers_raw.items():
            p = ("drivers", jname)
            if jname not in joints_raw:
                if not self.refs_ok:
                    continue
                self.err(p, unknown_message("joint", jname, joints_raw), key=True)
                continue
            jraw = joints_raw[jname]
            jtype = jraw.get("type") if isinstance(jraw, dict) else None
            if jtype in ("fixed", "free"):
                self.err(p, f"joint '{jname}' is a {jtype} joint; expected a revolute or "
                            f"prismatic joint (only those can be driven)", key=True)
                continue
            if jtype not in ("revolute", "prismatic"):
                continue  # the joint's own error has been reported
            spec_ = self.driver(p, raw, JointType(jtype))
            if spec_ is not None:
                out[jname] = DriverSpec(jname, *spec_, source=self.source(p))
        return out

    def driver(self, p, raw, jtype: JointType):
        kinds = DRIVERS.names()

        def unknown(path, k):
            if suggest(k, (*kinds, "initial")) == "initial":
                self.err(path, unknown_message("key", k, (*kinds, "initial"), "valid keys"), key=True)
            else:
                self.err(path, unknown_message("driver", k, kinds), key=True)

        m = self.mapping(p, raw, (*kinds, "initial"), unknown=unknown)
        if m is None:
            return None
        given = [k for k in kinds if k in m]
        if len(given) != 1:
            if not given and all(k == "initial" for k in m):
                self.err(p, f"expected one driver ({', '.join(kinds)}), got none")
            elif len(given) > 1:
                self.err(p, f"expected exactly one driver, got {' and '.join(given)}")
            return None
        kind = given[0]
        cls = DRIVERS[kind]
        units = joint_units(jtype)
        q = p + (kind,)
        if cls.SCALAR is not None and not isinstance(m[kind], dict):
            f = cls.FIELDS[cls.SCALAR]
            x = self.field(q, m[kind], f, {}, units, {})
            params = None if x is None else {cls.SCALAR: x}
        else:
            params = self.fields(q, m[kind], cls.FIELDS, units=units)
        if not cls.INITIAL:
            if "initial" in m:
                self.err(p + ("initial",), f"not used by a {kind} driver; expected "
                                           f"{kind}.offset for the mean position", key=True)
                return None
        else:
            init = self.qty(p + ("initial",), m.get("initial", ABSENT), units["joint_position"],
                            default=0.0)
            if params is not None:
                if init is None:
                    return None
                params["initial"] = init
        if params is None or any(x is None for x in params.values()):
            return None
        return kind, params

    # ---- initial state

    def initial(self, initial_raw, bodies_raw, bodies, joints_raw, joints, drivers_raw):
        ib: dict[str, BodyInitial] = {}
        ij: dict = {}
        for name, raw in initial_raw.items():
            p = ("initial", name)
            if name in bodies_raw:
                b = bodies.get(name)
                if b is None:
                    continue  # the body's own errors have been reported
                if b.kind is not BodyKind.FLEXIBLE:
                    self.err(p, f"body '{name}' is rigid: it has no elastic coordinates; "
                                f"expected a flexible body", key=True)
                    continue
                r = self.body_initial(p, raw, b)
                if r is not None:
                    ib[name] = r
            elif name in joints_raw:
                j = joints.get(name)
                if j is None:
                    continue
                if name in drivers_raw:
                    self.err(p, f"joint '{name}' is driven; its motion comes from "
                                f"drivers.{name} (expected no initial state)", key=True)
                elif j.type is JointType.FIXED:
                    self.err(p, f"joint '{name}' is fixed: it has no state; expected a "
                                f"revolute, prismatic or free joint", key=True)
                elif j.type is JointType.FREE:
                    r = self.free_initial(p, raw)
                    if r is not None:
                        ij[name] = r
                else:
                    r = self.scalar_initial(p, raw, j.type)
                    if r is not None:
                        ij[name] = r
            elif self.refs_ok:
                valid = [*bodies_raw, *joints_raw]
                self.err(p, unknown_message("body or joint", name, valid), key=True)
        # every undriven movable joint gets an entry (at rest at zero/identity by default)
        out_j = {}
        for n, j in joints.items():
            if j is None or n in drivers_raw or j.type is JointType.FIXED:
                continue
            if n in ij:
                out_j[n] = ij[n]
            elif j.type is JointType.FREE:
                out_j[n] = FreeJointInitial(np.zeros(3), np.eye(3), np.zeros(3), np.zeros(3))
            else:
                out_j[n] = ScalarJointInitial()
        return ib, out_j

    def body_initial(self, p, raw, body: BodySpec) -> BodyInitial | None:
        m = self.mapping(p, raw, ("q_f", "q_f_dot"), none_ok=True)
        if m is None or body.shapes is None:
            return None
        names = body.shapes.names()
        out = {}
        for sub, kind in (("q_f", Kind.LENGTH), ("q_f_dot", Kind.VELOCITY)):
            q = p + (sub,)
            c = self.names_mapping(q, m.get(sub, None), "coordinate", none_ok=True)
            vals = {}
            for coord, v in (c or {}).items():
                if coord not in names:
                    self.err(q + (coord,), unknown_message("coordinate", coord, names), key=True)
                    continue
                x = self.qty(q + (coord,), v, kind)
                if x is not None:
                    vals[coord] = x
            out[sub] = vals
        return BodyInitial(out["q_f"], out["q_f_dot"])

    def scalar_initial(self, p, raw, jtype) -> ScalarJointInitial | None:
        m = self.mapping(p, raw, ("q", "v"), none_ok=True)
        if m is None:
            return None
        u = joint_units(jtype)
        q = self.qty(p + ("q",), m.get("q", ABSENT), u["joint_position"], default=0.0)
        v = self.qty(p + ("v",), m.get("v", ABSENT), u["joint_speed"], default=0.0)
        return None if q is None or v is None else ScalarJointInitial(q, v)

    def free_initial(self, p, raw) -> FreeJointInitial | None:
        m = self.mapping(p, raw, ("position", "rotation", "velocity"), none_ok=True)
        if m is None:
            return None
        pos = self.vector(p + ("position",), m.get("position", ABSENT), Kind.LENGTH,
                          default=np.zeros(3))
        rot = self.rotation(p + ("rotation",), m.get("rotation", ABSENT))
        lin = ang = None
        vel = self.mapping(p + ("velocity",), m.get("velocity", None), ("linear", "angular"),
                           none_ok=True)
        if vel is not None:
            lin = self.vector(p + ("velocity", "linear"), vel.get("linear", ABSENT),
                              Kind.VELOCITY, default=np.zeros(3))
            ang = self.vector(p + ("velocity", "angular"), vel.get("angular", ABSENT),
                              Kind.ANGULAR_SPEED, default=np.zeros(3))
        if any(x is None for x in (pos, rot, lin, ang)):
            return None
        return FreeJointInitial(pos, rot, lin, ang)

    # ---- solver and outputs

    def solver(self, raw) -> SolverSpec | None:
        p = ("solver",)
        m = self.mapping(p, raw, ("t_end", "output_step", "rtol", "atol", "method", "step", "rho_inf",
                                 "max_wall_time"),
                         ("t_end", "output_step"))
        if m is None:
            return None
        t_end = self.qty(p + ("t_end",), m.get("t_end", ABSENT), Kind.TIME, check="positive")
        step = self.qty(p + ("output_step",), m.get("output_step", ABSENT), Kind.TIME,
                        check="positive")
        if t_end is not None and step is not None and step > t_end:
            self.err(p + ("output_step",), f"expected a time step no longer than t_end "
                                           f"({show_value(m['t_end'])}), got "
                                           f"{show_value(m['output_step'])}")
            step = None
        rtol = self.qty(p + ("rtol",), m.get("rtol", ABSENT), Kind.DIMENSIONLESS, default=1e-8)
        if rtol is not None and not 0 < rtol < 1:
            self.err(p + ("rtol",), f"expected a relative tolerance between 0 and 1 "
                                    f"(e.g. '1e-9'), got {show_value(m['rtol'])}")
            rtol = None
        atol = m.get("atol", None)
        if atol is not None:
            atol = self.qty(p + ("atol",), atol, Kind.DIMENSIONLESS, check="positive")
            if atol is None:
                return None
        method = self.choice(p + ("method",), m.get("method", ABSENT), SOLVER_METHODS,
                             default="auto")
        h = rho = None
        if "step" in m:
            h = self.qty(p + ("step",), m["step"], Kind.TIME, check="positive")
            if h is None:
                return None
        rho = self.qty(p + ("rho_inf",), m.get("rho_inf", ABSENT), Kind.DIMENSIONLESS, default=0.9)
        if rho is not None and not 0.0 <= rho <= 1.0:
            self.err(p + ("rho_inf",), f"expected a spectral radius between 0 and 1 (e.g. 0.9), "
                                       f"got {show_value(m['rho_inf'])}")
            rho = None
        for k in ("step", "rho_inf"):
            if k in m and method is not None and method != "generalized_alpha":
                self.err(p + (k,), f"only for method: generalized_alpha (method {method} chooses its own steps)",
                         key=True)
        wall = None
        if "max_wall_time" in m:
            wall = self.qty(p + ("max_wall_time",), m["max_wall_time"], Kind.TIME, check="positive")
            if wall is None:
                return None
        if None in (t_end, step, rtol, method, rho):
            return None
        return SolverSpec(t_end, step, rtol, atol, method, h, rho, wall)

    def modes(self, raw, joints_raw) -> spec.ModesSpec | None:
        p = ("modes",)
        if raw is None:
            return None
        m = self.mapping(p, raw, MODES_KEYS, none_ok=True)
        if m is None:
            return None
        speeds = None
        if "speeds" in m:
            try:
                speeds = tuple(float(x) for x in speeds_to_si(m["speeds"]))
            except ValueError as e:
                self.err(p + ("speeds",), str(e))
        frame = self.choice(p + ("frame",), m.get("frame", ABSENT), FRAMES, default="body")
        joint = m.get("joint", None)
        if joint is not None and joint not in joints_raw:
            self.err(p + ("joint",), unknown_message("joint", joint, list(joints_raw)))
            joint = None
        return spec.ModesSpec(speeds, frame or "body", joint)

    def outputs(self, raw) -> OutputsSpec | None:
        p = ("outputs",)
        m = self.mapping(p, raw, OUTPUT_KEYS, none_ok=True)
        if m is None:
            return None
        plots = self.boolean(p + ("plots",), m.get("plots", ABSENT), default=True)
        anim = self.boolean(p + ("animation",), m.get("animation", ABSENT), default=True)
        points = self.output_points(p + ("points",), m.get("points", None))
        if plots is None or anim is None or points is None:
            return None
        return OutputsSpec(plots, anim, points)
