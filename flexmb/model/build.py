"""The model of a scenario: everything that does not change during a run, built once.

``build_model(scenario)`` returns a ``Model`` (a frozen dataclass): the bodies' equations and shape sets, the
markers (body points used by joints, constraints, force elements and outputs), the Pinocchio skeleton with the
markers' virtual joints, the drivers, force elements and constraints, and the state layout. It is not bound yet:
``flexmb.model.prepare.prepare`` (what every verb uses) binds its constraints and force elements to the initial state
and freezes it (``freeze``: ``Model.bound``, read-only arrays and tables, no second binding). The
algorithms (``flexmb.model.dynamics``) are functions of (model, data, t, y); ``make_data(model)`` gives the
workspace (Pinocchio data and scratch arrays) they write into.

State layout::

    y = [ q_u  (the configuration entries of the undriven joints, Pinocchio's q order),
          q_f  (the elastic coordinates of every flexible body, body by body),
          v_u  (the velocities of the undriven joints, Pinocchio's v),
          q̇_f ]

u = [v_u, q̇_f] are the independent velocities. Pinocchio's velocity is v = T u + v_drivers(t) with a
constant T: identity entries for the undriven joints and, for a marker on a flexible body, its
virtual joints' rows [S(P); Ψ_z(P); Ψ_y(P); Ψ_x(P)] in that body's q̇_f columns. The virtual joints'
configuration is the same map of q_f.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..bodies import build_body
from ..constraints import CONSTRAINTS
from ..drivers import make_driver
from ..elements import FORCES
from ..errors import ModelError, ModelNotPrepared
from ..kinematics.pinmodel import MarkerIndex, Skeleton
from ..description.spec import BodyKind, BodySpec, JointSpec, JointType, Scenario


@dataclass(frozen=True, eq=False)
class Body:
    """One body of the model."""
    name: str
    index: int
    spec: BodySpec
    dyn: object                      # FFRBody / RigidBody / ClassicalBeam: the equations
    shapes: object | None            # its ShapeSet (flexible bodies)
    frame: int                       # the Pinocchio id of its joint's frame (its reference frame)
    qf: slice                        # its q_f within the concatenated q_f
    prescribed: bool                 # its reference motion depends on no unknown

    @property
    def n_f(self) -> int:
        return self.dyn.n_f

    @property
    def names(self) -> tuple[str, ...]:
        return tuple(self.shapes.names) if self.shapes is not None else ()

    @property
    def kind(self) -> BodyKind:
        return self.spec.kind


@dataclass(frozen=True, eq=False)
class Marker:
    """A body point and its frame (Pinocchio frame ``index.frame_id``). ``body`` is the body index or
    -1 for the world; on a flexible body S (3, n_f) and Psi (3, n_f) are the body's shapes there."""
    name: str
    body: int
    point: np.ndarray
    index: MarkerIndex
    S: np.ndarray | None = None
    Psi: np.ndarray | None = None


@dataclass(frozen=True, eq=False)
class Joint:
    """A scenario joint: its spec, Pinocchio indices, driver (or None) and, if it moves under the
    dynamics, where its coordinates are in y (``yq``) and u (``u``); ``marker``: the body point it
    sits on (marker index), if its parent is a body."""
    spec: JointSpec
    index: object
    driver: object | None
    yq: slice | None = None
    u: slice | None = None
    marker: int | None = None

    @property
    def free(self) -> bool:
        return self.u is not None


@dataclass(frozen=True, eq=False)
class Element:
    """A force element with its markers and, for joint elements, its joint's u index."""
    obj: object
    markers: tuple[int, ...]
    joint_u: int | None = None
    joint_v: int | None = None       # the joint's Pinocchio v index (for its rate)


@dataclass(frozen=True, eq=False)
class Constraint:
    obj: object
    m1: int
    m2: int
    rows: slice = field(default_factory=lambda: slice(0, 0))   # its equations in the constraint vector


@dataclass(frozen=True, eq=False)
class Model:
    scenario: Scenario
    skeleton: Skeleton
    bodies: tuple[Body, ...]
    markers: tuple[Marker, ...]
    joints: dict[str, Joint]
    drivers: tuple[tuple[object, int, int], ...]      # (driver, Pinocchio q index, v index)
    elements: tuple[Element, ...]
    constraints: tuple[Constraint, ...]
    points: dict[str, int]                            # outputs.points -> marker index
    gravity: np.ndarray | None
    # layout
    n_f: int
    nq_u: int
    nv_u: int
    u_q: np.ndarray                                   # Pinocchio q indices of the undriven joints
    u_v: np.ndarray                                   # Pinocchio v indices of the undriven joints
    T: np.ndarray                                     # (nv, nu)
    virt_q: np.ndarray                                # Pinocchio q indices of all virtual joints
    virt_P: np.ndarray                                # (len(virt_q), n_f): q_virt = virt_P q_f
    free_joints: tuple[Joint, ...]                    # the undriven joints, in state order
    free_flyers: tuple[Joint, ...]
    n_constraints: int
    fast_prescribed: bool                             # every body's reference motion is prescribed
    q_template: np.ndarray = field(repr=False, default=None)
    bound: bool = False                               # prepared: bound to its initial state and frozen (``freeze``)

    @property
    def nu(self) -> int:
        return self.nv_u + self.n_f

    @property
    def n_pos(self) -> int:
        return self.nq_u + self.n_f

    @property
    def n_state(self) -> int:
        return self.n_pos + self.nu

    @property
    def second_order_form(self) -> bool:
        """y = [q, v] with q̇ = v (no quaternions): what an implicit second-order integrator needs."""
        return not self.free_flyers

    def body(self, name: str) -> Body:
        for b in self.bodies:
            if b.name == name:
                return b
        raise KeyError(f"no body {name!r}; valid: {[b.name for b in self.bodies]}")

    def split(self, y):
        """(q_u, q_f, v_u, q̇_f) views of a state vector."""
        a, b, c = self.nq_u, self.n_pos, self.n_pos + self.nv_u
        return y[:a], y[a:b], y[b:c], y[c:]


def _marker_name(body: str, at) -> str:
    return f"{body}@[{', '.join(f'{x:.6g}' for x in at)}]"


def build_model(scenario: Scenario) -> Model:
    """The model of a validated scenario, not yet bound (``flexmb.model.prepare.prepare`` binds and freezes it). Raises ``ModelError`` (with the file and line of the
    offending key) for what validation could not see: a body that cannot move freely on an undriven
    joint, and the like."""
    # ---- bodies (equations and shape sets first: markers on flexible bodies need S and Ψ)
    carrier = {js.child: name for name, js in scenario.joints.items() if js.child}
    built, off = {}, 0
    for bname, bs in scenario.bodies.items():
        if bname not in carrier:
            raise ModelError(f"{bs.source}: bodies.{bname}: not attached to any joint")
        dyn, shapes = build_body(bs)
        built[bname] = (dyn, shapes, slice(off, off + dyn.n_f))
        off += dyn.n_f
    n_f = off

    skel = Skeleton()
    markers: list[Marker] = []
    marker_of: dict[tuple, int] = {}
    body_index = {name: i for i, name in enumerate(scenario.bodies)}

    def marker(body: str, at) -> int:
        at = np.array(at, float)                     # its own copy (frozen with the model)
        key = (body, tuple(float(x) for x in at))
        if key in marker_of:
            return marker_of[key]
        name = _marker_name(body, at)
        if body == "world":
            mi = skel.add_marker(name, 0, at, flexible=False)
            markers.append(Marker(name, -1, at, mi))
        else:
            dyn, shapes, _ = built[body]
            frame = skel.frame_of[carrier[body]]
            flexible = dyn.n_f > 0
            mi = skel.add_marker(name, frame, at, flexible=flexible)
            S = Psi = None
            if flexible:
                S = shapes.evaluate(at[None, :])[0]
                Psi = shapes.rotations(at[None, :])[0]
            markers.append(Marker(name, body_index[body], at, mi, S, Psi))
        marker_of[key] = len(markers) - 1
        return marker_of[key]

    # ---- the tree: parents before children (the validator ordered them)
    joint_marker = {}
    for name, js in scenario.joints.items():
        if js.parent == "world":
            parent = 0
        elif js.on_body:
            joint_marker[name] = marker(js.parent, js.at)
            parent = markers[joint_marker[name]].index.frame_id
        else:
            parent = skel.frame_of[js.parent]
        skel.add_joint(js, parent)

    # ---- the other markers
    cons = []
    for cname, cs in scenario.constraints.items():
        cons.append((cs, marker(cs.point1.body, cs.point1.at), marker(cs.point2.body, cs.point2.at)))
    elems = []
    for fname, fs in scenario.forces.items():
        obj = FORCES[fs.type](fname, fs.params, fs.source)
        elems.append((obj, tuple(marker(b, at) for b, at in obj.points())))
    points = {pname: marker(bp.body, bp.at) for pname, bp in scenario.outputs.points.items()}
    skel.finish()
    pm = skel.model

    # ---- layout: undriven joints, virtual joints, T
    driven = set(scenario.drivers)
    joints: dict[str, Joint] = {}
    u_q, u_v, free_jids = [], [], []
    for name, ji in skel.joints.items():
        if ji.nv and name not in driven:
            yq = slice(len(u_q), len(u_q) + ji.nq)
            u = slice(len(u_v), len(u_v) + ji.nv)
            u_q += range(ji.idx_q, ji.idx_q + ji.nq)
            u_v += range(ji.idx_v, ji.idx_v + ji.nv)
            free_jids.append(pm.getJointId(name))
            joints[name] = Joint(scenario.joints[name], ji, None, yq, u, joint_marker.get(name))
        else:
            drv = make_driver(scenario.drivers[name]) if name in driven else None
            joints[name] = Joint(scenario.joints[name], ji, drv, marker=joint_marker.get(name))
    nq_u, nv_u = len(u_q), len(u_v)
    nu = nv_u + n_f
    T = np.zeros((skel.nv, nu))
    for k, iv in enumerate(u_v):
        T[iv, k] = 1.0
    virt_q, virt_rows = [], []
    virt_jids = {}
    for mk in markers:
        if not mk.index.virtual:
            continue
        b = mk.body
        sl = built[list(scenario.bodies)[b]][2]
        rows = np.vstack([mk.S, mk.Psi[2], mk.Psi[1], mk.Psi[0]])          # x, y, z; angles z, y, x
        block = np.zeros((6, n_f))
        block[:, sl] = rows
        T[mk.index.idx_v:mk.index.idx_v + 6, nv_u:] = block
        virt_q += range(mk.index.idx_q, mk.index.idx_q + 6)
        virt_rows.append(block)
        jt = pm.frames[mk.index.frame_id].parentJoint
        virt_jids[jt] = virt_jids[pm.parents[jt]] = b
    virt_P = np.vstack(virt_rows) if virt_rows else np.zeros((0, n_f))
    drivers = tuple((j.driver, j.index.idx_q, j.index.idx_v) for j in joints.values() if j.driver is not None)

    # ---- bodies: prescribed or not
    bodies = []
    for i, (bname, bs) in enumerate(scenario.bodies.items()):
        dyn, shapes, sl = built[bname]
        jname = carrier[bname]
        frame = skel.frame_of[jname]
        path = skel.path(frame)
        prescribed = not any(j in free_jids or j in virt_jids for j in path)
        if not prescribed and not dyn.free_motion:
            movers = [pm.names[j] for j in path if j in free_jids or j in virt_jids]
            raise ModelError(f"{bs.source}: bodies.{bname}: {dyn.free_motion_reason}, but its reference "
                             f"frame moves with undriven coordinates ({', '.join(movers)}); expected every "
                             f"joint between the world and '{bname}' driven")
        bodies.append(Body(bname, i, bs, dyn, shapes, frame, sl, prescribed))

    # ---- elements and constraints
    elements = []
    for obj, mks in elems:
        ju = jv = None
        if obj.joint is not None:
            j = joints[obj.joint]
            if not j.free:             # validated already; kept as a guard for Python-built scenarios
                raise ModelError(f"{obj.source}: forces.{obj.name}: joint '{obj.joint}' is driven")
            ju, jv = j.u.start, j.index.idx_v
        elements.append(Element(obj, mks, ju, jv))
    constraints = []
    for cs, m1, m2 in cons:
        obj = CONSTRAINTS[cs.type](cs.name, axis=cs.axis, planar=cs.planar, source=cs.source)
        constraints.append(Constraint(obj, m1, m2))
    free_joints = tuple(j for j in joints.values() if j.free)
    free_flyers = tuple(j for j in free_joints if j.spec.type is JointType.FREE)
    fast = all(b.prescribed for b in bodies) and not constraints and nv_u == 0
    model = Model(
        scenario=scenario, skeleton=skel,
        bodies=tuple(bodies), markers=tuple(markers), joints=joints, drivers=drivers,
        elements=tuple(elements), constraints=tuple(constraints), points=points,
        gravity=None if scenario.gravity is None else np.array(scenario.gravity, float),
        n_f=n_f, nq_u=nq_u, nv_u=nv_u, u_q=np.array(u_q, int), u_v=np.array(u_v, int), T=T,
        virt_q=np.array(virt_q, int), virt_P=virt_P, free_joints=free_joints, free_flyers=free_flyers,
        n_constraints=0,
        fast_prescribed=fast, q_template=skel.neutral())
    return model


def bind_constraints(model: Model, states) -> Model:
    """The model with each constraint's equations taken from the initial marker axes (``states``:
    marker index -> object with A) and its rows numbered (``n_constraints`` set). Not on a frozen model
    (``ModelNotPrepared``)."""
    import dataclasses
    if model.bound:
        raise ModelNotPrepared("bind_constraints: the model is prepared and frozen; its constraints were bound "
                               "from its initial configuration already")
    out, row = [], 0
    for c in model.constraints:
        c.obj.bind(states[c.m1].A, states[c.m2].A)
        m = len(c.obj.equations)
        out.append(Constraint(c.obj, c.m1, c.m2, slice(row, row + m)))
        row += m
    return dataclasses.replace(model, constraints=tuple(out), n_constraints=row)


class FrozenDict(dict):
    """A dict that refuses changes (``ModelNotPrepared``): the name-keyed tables of a frozen ``Model``."""

    def _refuse(self, *args, **kwargs):
        raise ModelNotPrepared("the model is prepared and frozen: its tables cannot change")

    __setitem__ = __delitem__ = clear = pop = popitem = setdefault = update = _refuse
    __ior__ = _refuse

    def __reduce__(self):
        return FrozenDict, (dict(self),)


def _read_only(a):
    if isinstance(a, np.ndarray):
        a.setflags(write=False)
    return a


def freeze(model: Model) -> Model:
    """The model, prepared: ``bound`` set, its arrays (and its markers') read-only, its name-keyed tables
    ``FrozenDict``s. Every force element and constraint must have been bound (``flexmb.model.prepare.prepare`` does
    it, from the consistent initial state); attributes of the frozen dataclasses cannot be re-assigned, and
    binding again raises (``ModelNotPrepared``)."""
    import dataclasses
    if model.bound:
        raise ModelNotPrepared("freeze: the model is frozen already")
    loose = [f"forces.{e.obj.name}" for e in model.elements if not e.obj.bound]
    loose += [f"constraints.{c.obj.name}" for c in model.constraints if not c.obj.bound]
    if loose:
        raise ModelNotPrepared(f"freeze: {', '.join(loose)} not bound to the initial configuration")
    for mk in model.markers:
        for a in (mk.point, mk.S, mk.Psi):
            _read_only(a)
    for name in ("gravity", "u_q", "u_v", "T", "virt_q", "virt_P", "q_template"):
        _read_only(getattr(model, name))
    return dataclasses.replace(model, joints=FrozenDict(model.joints), points=FrozenDict(model.points), bound=True)
