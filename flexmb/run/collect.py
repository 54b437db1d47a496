"""The outputs of a run from its samples: the measurements (``flexmb.run.measure``) of every body, joint, recorded
point, force element and constraint, and the energy, as the result objects ``flexmb.results.data`` writes. Used by
the time run (``flexmb.run.engine.simulate``) and by the pre-run estimate, which times it (``flexmb.run.budget``)."""
from __future__ import annotations

import numpy as np

from .describe import drawings
from .measure import measure
from ..results.data import Anchor, BodyResult, ConstraintResult, ForceResult, JointResult, PointResult

__all__ = ["collect"]


def collect(model, t: np.ndarray, Y: np.ndarray, *, energy: bool = True):
    """Bodies, joints, points, forces, constraints, energy of the samples (t, Y)."""
    m = measure(model, t, Y, energy=energy)
    draw = drawings(model)
    a0 = model.nq_u
    c0 = model.n_pos + model.nv_u
    bodies = {}
    for b in model.bodies:
        coords = b.shapes.coordinates if b.shapes is not None else ()
        p, A = m["bodies"][b.name]
        bodies[b.name] = BodyResult(
            names=b.names, q_f=np.ascontiguousarray(Y[:, a0 + b.qf.start:a0 + b.qf.stop]),
            q_f_dot=np.ascontiguousarray(Y[:, c0 + b.qf.start:c0 + b.qf.stop]), position=p, rotation=A,
            kind=str(b.kind), length=draw[b.name].size, coordinate_kinds=tuple(str(c.kind) for c in coords),
            coordinate_directions=tuple(c.direction for c in coords), drawing=draw[b.name])
    def anchor(k):
        mk = model.markers[k]
        if mk.body < 0:
            return Anchor("world", mk.point, np.zeros((3, 0)), np.zeros((3, 0)))
        b = model.bodies[mk.body]
        z = np.zeros((3, b.n_f))
        return Anchor(b.name, mk.point, z if mk.S is None else mk.S, z if mk.Psi is None else mk.Psi)

    joints = {}
    for name, j in model.joints.items():
        q, v = m["joint_qv"][name]
        p, A = m["joints"][name]
        js = j.spec
        anc = anchor(j.marker) if j.marker is not None else None
        drv = m["driver_force"].get(name)
        if drv is not None and not np.isfinite(drv).any():
            drv = None                                   # no inverse dynamics (classical formulation)
        joints[name] = JointResult(q, v, p, A, str(js.type), js.axis, js.parent, js.child or "", anc, drv)
    points = {}
    for name, mi in model.points.items():
        bp = model.scenario.outputs.points[name]
        points[name] = PointResult(bp.body, np.asarray(bp.at, float), *m["points"][name])
    forces = {}
    for e, rec in zip(model.elements, m["forces"]):
        bodies_of = tuple(b for b, _ in e.obj.points())
        forces[e.obj.name] = ForceResult(e.obj.type_name, rec["force"], rec["torque"], rec["p1"], rec["p2"],
                                         rec["joint"], bodies_of, e.obj.joint or "",
                                         tuple(anchor(k) for k in e.markers))
    constraints = {}
    for c, rec in zip(model.constraints, m["constraints"]):
        cs = model.scenario.constraints[c.obj.name]
        constraints[c.obj.name] = ConstraintResult(cs.type, rec["force"], rec["torque"], rec["p1"], rec["p2"],
                                                   (cs.point1.body, cs.point2.body), (anchor(c.m1), anchor(c.m2)))
    return bodies, joints, points, forces, constraints, m["energy"], m.get("energy_note"), \
        m.get("energy_quadrature_error")
