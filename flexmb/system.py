"""The multibody system: joint tree (Pinocchio) + FFR/rigid bodies -> first-order ODE ẏ = f(t, y).

State layout (``System.layout``)::

    y = [ q_u (free-joint configuration entries of Pinocchio's q),  q_f (all flexible bodies),
          v_u (free-joint velocities, Pinocchio's v),              q̇_f (all flexible bodies) ]

Driven joints take q, v, a from their drivers in closed form; undriven (free) joints are unknowns.
With every joint driven the bodies decouple and each flexible body's q̈_f follows from its
precomputed linear form (``FFRBody.qdd_prescribed``). Otherwise the coupled equations

    Σ_b B_bᵀ M̄_b B_b x = Σ_b B_bᵀ (Q̄_b − M̄_b c_b),   ẇ_b = B_b x + c_b,   x = [v̇_u, q̈_f]

are solved, where B_b holds the body frame's LOCAL Jacobian columns of the free joints and c_b its
drift acceleration (from the drivers' accelerations and J̇ v), both from Pinocchio.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .bodies.ffr import FFRBody, FFRInvariants, cross
from .errors import ModelError
from .kinematics.drivers import Driver, make_driver
from .kinematics.pinmodel import Skeleton
from .scenario.spec import BodySpec, Formulation, JointType, Scenario


# ---------------------------------------------------------------------------------------- bodies
def build_body(spec: BodySpec):
    """The body model of a body description and its elastic coordinate names.

    Flexible bodies: the FFR body (``formulation: multibody``) or the classical gyroscopic beam
    (``formulation: classical``) on the same shape functions; point masses join the volume rule as
    weighted points; ``rotary_inertia: consistent`` adds the second-order invariants Γ.
    """
    from .quadrature import volume_rule
    if spec.kind == "rigid" and spec.inertia is not None:
        ri = spec.inertia
        return FFRBody(FFRInvariants.rigid(ri.mass, ri.com, ri.inertia)), ()
    if spec.geometry is None or spec.material is None:
        raise ModelError(f"body {spec.name!r}: needs geometry and material")
    if spec.kind == "rigid":
        pts, wts = volume_rule(spec.geometry, max_wavenumber=0.0)
        S = np.zeros((len(wts), 3, 0))
        inv = FFRInvariants.from_quadrature(pts, wts, spec.material.density, S, np.zeros((0, 0)))
        return FFRBody(inv), ()
    from .shapes import BeamShapeSet
    shapes = BeamShapeSet(spec.shapes, spec.geometry, spec.material)
    if spec.formulation is Formulation.CLASSICAL:
        from .bodies.classical import ClassicalBeam
        if spec.point_masses:
            raise ModelError(f"body {spec.name!r}: point_masses are not part of the classical formulation")
        return ClassicalBeam(shapes, damping=spec.damping), tuple(shapes.names)
    pts, wts = volume_rule(spec.geometry, max_wavenumber=shapes.max_wavenumber)
    mw = wts * spec.material.density
    if spec.point_masses:
        pts = np.vstack([pts] + [pm.position[None, :] for pm in spec.point_masses])
        mw = np.concatenate([mw, [pm.mass for pm in spec.point_masses]])
    S = shapes.evaluate(pts)
    inv = FFRInvariants.from_quadrature(pts, mw, 1.0, S, shapes.stiffness(),
                                        shapes.second_order_work if shapes.has_second_order else None)
    return FFRBody(inv, damping=spec.damping), tuple(shapes.names)


# ---------------------------------------------------------------------------------------- system
@dataclass
class BodySlot:
    name: str
    body: FFRBody
    names: tuple[str, ...]
    frame_id: int
    sl: slice            # its q_f within the concatenated q_f


def _quat_to_matrix(x, y, z, w):
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
        [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
        [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
    ])


class System:
    """Model part of a scenario's system (bodies, skeleton, drivers); ``rhs`` is the ODE."""

    def __init__(self, scenario: Scenario):
        self.scenario = scenario
        body_joint = {js.child: name for name, js in scenario.joints.items() if js.child}
        for b in scenario.bodies:
            if b not in body_joint:
                raise ModelError(f"body {b!r} is not the child of any joint")
        self.skel = Skeleton(scenario.joints, body_joint)
        self.joint_types = {n: js.type for n, js in scenario.joints.items()}
        self.drivers: list[tuple[Driver, int, int]] = []
        for jname, ds in scenario.drivers.items():
            ji = self.skel.joints[jname]
            self.drivers.append((make_driver(ds), ji.idx_q, ji.idx_v))
        driven = set(scenario.drivers)
        self.free_joints = [ji for n, ji in self.skel.joints.items() if n not in driven and ji.nv > 0]
        self.u_q = np.array([i for ji in self.free_joints for i in range(ji.idx_q, ji.idx_q + ji.nq)], int)
        self.u_v = np.array([i for ji in self.free_joints for i in range(ji.idx_v, ji.idx_v + ji.nv)], int)
        self.free_flyers = [ji for ji in self.free_joints if ji.type is JointType.FREE]
        # bodies
        self.slots: list[BodySlot] = []
        off = 0
        for bname, bs in scenario.bodies.items():
            body, names = build_body(bs)
            fid = self.skel.body_frame_ids[bname]
            self.slots.append(BodySlot(bname, body, names, fid, slice(off, off + body.n_f)))
            off += body.n_f
        self.flex_slots = [s for s in self.slots if s.body.n_f > 0]
        self.n_f = off
        self.nq_u, self.nv_u = len(self.u_q), len(self.u_v)
        self.n_pos = self.nq_u + self.n_f
        self.n_state = self.n_pos + self.nv_u + self.n_f
        self.gravity = None if scenario.gravity is None else np.asarray(scenario.gravity, float)
        self.q_template = self.skel.neutral()
        self._v = np.zeros(self.skel.nv)
        self._a = np.zeros(self.skel.nv)
        self.prescribed = self.nv_u == 0
        # y = [q, v] with q̇ = v (what an implicit second-order integrator needs): no quaternions
        self.second_order_form = not self.free_flyers
        if not self.prescribed:
            for s in self.flex_slots:
                if not isinstance(s.body, FFRBody) or s.body.inv.Gamma is not None:
                    raise ModelError(
                        f"body {s.name!r}: the classical formulation and rotary_inertia: consistent need a "
                        "prescribed reference motion (every joint between the world and the body driven); "
                        f"undriven joints: {', '.join(ji.name for ji in self.free_joints)}")
        self.rhs = self._rhs_prescribed if self.prescribed else self._rhs_coupled

    # ------------------------------------------------------------------ state helpers
    def split(self, y):
        """(q_u, q_f, v_u, q̇_f) views of a state vector."""
        a, b, c = self.nq_u, self.n_pos, self.n_pos + self.nv_u
        return y[:a], y[a:b], y[b:c], y[c:]

    def joint_state(self, t: float, y: np.ndarray):
        """Pinocchio (q, v, a) at time t: drivers in closed form, free joints from y (a = 0 there)."""
        q = self.q_template.copy()
        v = self._v.copy()
        a = self._a.copy()
        for drv, iq, iv in self.drivers:
            q[iq], v[iv], a[iv] = drv.evaluate(t)
        if self.nq_u:
            q_u, _, v_u, _ = self.split(y)
            q[self.u_q] = q_u
            v[self.u_v] = v_u
            for ji in self.free_flyers:                 # unit quaternion for the kinematics
                s = slice(ji.idx_q + 3, ji.idx_q + 7)
                q[s] /= np.linalg.norm(q[s])
        return q, v, a

    def initial_state(self) -> np.ndarray:
        sc = self.scenario
        y = np.zeros(self.n_state)
        q_u, q_f, v_u, qd_f = self.split(y)
        for slot in self.flex_slots:
            ini = sc.initial_bodies.get(slot.name)
            if ini is None:
                continue
            for k, val in ini.q_f.items():
                q_f[slot.sl.start + slot.names.index(k)] = val
            for k, val in ini.q_f_dot.items():
                qd_f[slot.sl.start + slot.names.index(k)] = val
        qpos = self.q_template.copy()
        vel = np.zeros(self.skel.nv)
        for ji in self.free_joints:
            ini = sc.initial_joints.get(ji.name)
            if ini is None:
                continue
            if ji.type is JointType.FREE:
                qpos[ji.idx_q:ji.idx_q + 3] = ini.position
                qpos[ji.idx_q + 3:ji.idx_q + 7] = _matrix_to_quat(np.asarray(ini.rotation, float))
                vel[ji.idx_v:ji.idx_v + 3] = ini.linear_velocity
                vel[ji.idx_v + 3:ji.idx_v + 6] = ini.angular_velocity
            else:
                qpos[ji.idx_q] = ini.q
                vel[ji.idx_v] = ini.v
        q_u[:] = qpos[self.u_q]
        v_u[:] = vel[self.u_v]
        return y

    def _qdot_u(self, q, v):
        """Time derivative of the free joints' configuration entries from their velocities."""
        qd = np.empty(self.nq_u)
        k = 0
        for ji in self.free_joints:
            if ji.type is JointType.FREE:
                x, y, z, w = q[ji.idx_q + 3:ji.idx_q + 7]
                vl = v[ji.idx_v:ji.idx_v + 3]
                om = v[ji.idx_v + 3:ji.idx_v + 6]
                qd[k:k + 3] = _quat_to_matrix(x, y, z, w) @ vl
                # q̇ = ½ q ⊗ (ω, 0) with ω in body axes; quaternion (x, y, z, w)
                vec = np.array([x, y, z])
                qd[k + 3:k + 6] = 0.5 * (w * om + cross(vec, om))
                qd[k + 6] = -0.5 * vec @ om
                k += 7
            else:
                qd[k] = v[ji.idx_v]
                k += 1
        return qd

    # ------------------------------------------------------------------ right-hand sides
    def _rhs_prescribed(self, t, y):
        q, v, a = self.joint_state(t, y)
        skel = self.skel
        skel.kinematics(q, v, a)
        n = self.n_f
        out = np.empty(2 * n)
        out[:n] = y[n:]
        g = self.gravity
        for s in self.flex_slots:
            V, Ad = skel.frame_motion(s.frame_id)
            gb = None if g is None else skel.frame_rotation(s.frame_id).T @ g
            c = FFRBody.coefficients(V[:3], V[3:], Ad[:3], Ad[3:], gb)
            out[n + s.sl.start:n + s.sl.stop] = s.body.qdd_prescribed(c, y[s.sl], y[n + s.sl.start:n + s.sl.stop])
        return out

    def _rhs_coupled(self, t, y):
        q, v, a = self.joint_state(t, y)
        skel = self.skel
        skel.kinematics(q, v, a)
        skel.compute_jacobians(q)
        _, q_f, _, qd_f = self.split(y)
        nu, nf = self.nv_u, self.n_f
        M = np.zeros((nu + nf, nu + nf))
        f = np.zeros(nu + nf)
        g = self.gravity
        for s in self.slots:
            body = s.body
            V, Ad = skel.frame_motion(s.frame_id)
            J = skel.frame_jacobian(q, s.frame_id)[:, self.u_v]
            qf, qdf = q_f[s.sl], qd_f[s.sl]
            Mb, Qb = body.mass_matrix_and_qv(qf, np.concatenate([V, qdf]))
            if g is not None:
                Qb += body.gravity_force(qf, skel.frame_rotation(s.frame_id).T @ g)
            if body.n_f:
                Qb[6:] += body.elastic_force(qf, qdf, V[3:])
            rhs_b = Qb - Mb[:, :6] @ Ad
            fs = slice(nu + s.sl.start, nu + s.sl.stop)
            Mrr, Mrf = Mb[:6, :6], Mb[:6, 6:]
            M[:nu, :nu] += J.T @ Mrr @ J
            f[:nu] += J.T @ rhs_b[:6]
            if body.n_f:
                JtMrf = J.T @ Mrf
                M[:nu, fs] += JtMrf
                M[fs, :nu] += JtMrf.T
                M[fs, fs] += Mb[6:, 6:]
                f[fs] += rhs_b[6:]
        x = np.linalg.solve(M, f)
        out = np.empty(self.n_state)
        out[:self.nq_u] = self._qdot_u(q, v)
        out[self.nq_u:self.n_pos] = qd_f
        out[self.n_pos:self.n_pos + nu] = x[:nu]
        out[self.n_pos + nu:] = x[nu:]
        return out

    # ------------------------------------------------------------------ diagnostics
    def body_velocities(self, t, y):
        """Per body: (A, R, w = [v̄, ω̄, q̇_f], q_f) at (t, y), from the kinematics."""
        q, v, a = self.joint_state(t, y)
        self.skel.kinematics(q, v, a)
        _, q_f, _, qd_f = self.split(y)
        out = {}
        for s in self.slots:
            V, _ = self.skel.frame_motion(s.frame_id)
            R, A = self.skel.frame_placement(s.frame_id)
            out[s.name] = (A, R, np.concatenate([V, qd_f[s.sl]]), q_f[s.sl].copy())
        return out

    def energy(self, t, y):
        """Kinetic + strain (+ gravity potential) energy (J)."""
        E = 0.0
        for name, (A, R, w, qf) in self.body_velocities(t, y).items():
            body = self.slot(name).body
            E += body.kinetic_energy(qf, w) + (body.strain_energy(qf) if body.n_f else 0.0)
            if self.gravity is not None:
                E -= self.gravity @ (body.inv.mass * R + A @ body.first_moment(qf))
        return E

    def momentum(self, t, y):
        """Linear momentum (3,) and angular momentum about the world origin (3,), world axes."""
        p = np.zeros(3)
        h = np.zeros(3)
        for name, (A, R, w, qf) in self.body_velocities(t, y).items():
            pb, hb = self.slot(name).body.momentum_body(qf, w)
            pw = A @ pb
            p += pw
            h += np.cross(R, pw) + A @ hb
        return p, h

    def slot(self, name: str) -> BodySlot:
        for s in self.slots:
            if s.name == name:
                return s
        raise KeyError(name)


def _matrix_to_quat(Rm: np.ndarray) -> np.ndarray:
    """Unit quaternion (x, y, z, w) of a rotation matrix (Shepperd's method)."""
    tr = np.trace(Rm)
    if tr > 0:
        s = 2.0 * np.sqrt(tr + 1.0)
        w, x, y, z = 0.25 * s, (Rm[2, 1] - Rm[1, 2]) / s, (Rm[0, 2] - Rm[2, 0]) / s, (Rm[1, 0] - Rm[0, 1]) / s
    else:
        i = int(np.argmax(np.diag(Rm)))
        j, k = (i + 1) % 3, (i + 2) % 3
        s = 2.0 * np.sqrt(1.0 + Rm[i, i] - Rm[j, j] - Rm[k, k])
        qv = np.zeros(3)
        qv[i] = 0.25 * s
        qv[j] = (Rm[j, i] + Rm[i, j]) / s
        qv[k] = (Rm[k, i] + Rm[i, k]) / s
        w = (Rm[k, j] - Rm[j, k]) / s
        x, y, z = qv
    qq = np.array([x, y, z, w])
    return qq / np.linalg.norm(qq)
