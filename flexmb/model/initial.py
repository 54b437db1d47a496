"""The initial state: the scenario's values, then made consistent with the constraints.

Positions: Gauss-Newton on the constraint residuals g(q) = 0, each step the smallest correction in the
metric of the system's mass matrix M (kinetic energy), du = −M⁻¹Gᵀ(G M⁻¹ Gᵀ)⁺ g, applied on the
configuration (the SE(3) exponential for free flyers); then velocities, the M-smallest change that
satisfies G u + ġ_drivers = 0. What is moved and by how much is reported. If the residual does not fall
below the tolerance the initial state cannot be made consistent: bad input. At the consistent state the
constraint Jacobian must have full row rank; dependent (redundant) equations are bad input too, named
with their constraint and equation.

Tolerances: positions to 1e-12 of the model's size (m) and 1e-12 rad; velocities to 1e-12 of the
largest velocity entry (or 1e-12).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .dynamics import Data, constraint_rows, integrate_positions, kinematics
from ..errors import ModelError
from ..numerics.rotations import matrix_to_quat
from ..description.spec import JointType

MAX_ITERATIONS = 50
RANK_TOLERANCE = 1e-9


@dataclass
class Consistency:
    """How the initial state was made consistent: largest change of a position entry (m or rad) and of
    a velocity entry (m/s or rad/s), Gauss-Newton iterations, final residuals."""
    position_change: float = 0.0
    velocity_change: float = 0.0
    iterations: int = 0
    position_residual: float = 0.0
    velocity_residual: float = 0.0

    def as_dict(self) -> dict:
        return {"position_change": self.position_change, "velocity_change": self.velocity_change,
                "iterations": self.iterations, "position_residual": self.position_residual,
                "velocity_residual": self.velocity_residual}

    def describe(self) -> str:
        return (f"initial state made consistent with the constraints: positions moved by up to "
                f"{self.position_change:.3g} (m or rad), velocities by up to {self.velocity_change:.3g} "
                f"(m/s or rad/s) "
                f"({self.iterations} Gauss-Newton iterations; residuals {self.position_residual:.2g}, "
                f"{self.velocity_residual:.2g})")


def size_scale(model) -> float:
    """A length (m) for the model: the longest body (or 1 m)."""
    lengths = [b.spec.length for b in model.bodies]
    return max(lengths, default=1.0) or 1.0


def raw_initial_state(model) -> np.ndarray:
    """The state the scenario gives (elastic coordinates by name, undriven joints' q and v)."""
    sc = model.scenario
    y = np.zeros(model.n_state)
    q_u, q_f, v_u, qd_f = model.split(y)
    for b in model.bodies:
        ini = sc.initial_bodies.get(b.name)
        if ini is None or not b.n_f:
            continue
        names = b.names
        for k, val in ini.q_f.items():
            q_f[b.qf.start + names.index(k)] = val
        for k, val in ini.q_f_dot.items():
            qd_f[b.qf.start + names.index(k)] = val
    for j in model.free_joints:
        ini = sc.initial_joints.get(j.spec.name)
        iq, su = j.yq.start, j.u
        if j.spec.type is JointType.FREE:
            q_u[iq + 6] = 1.0                     # identity quaternion (x, y, z, w)
            if ini is None:
                continue
            q_u[iq:iq + 3] = ini.position
            q_u[iq + 3:iq + 7] = matrix_to_quat(np.asarray(ini.rotation, float))
            v_u[su.start:su.start + 3] = ini.linear_velocity
            v_u[su.start + 3:su.start + 6] = ini.angular_velocity
        elif ini is not None:
            q_u[iq] = ini.q
            v_u[su.start] = ini.v
    return y


def mass_metric(model, data, y) -> np.ndarray:
    """The system mass matrix M (nu, nu) at y, regularised by 1e-12 of its largest diagonal entry
    (a coordinate that carries no mass, e.g. a light slider, still gets a finite metric)."""
    kinematics(model, data, 0.0, y)
    sk, pd = model.skeleton, data.pin
    nu = model.nu
    M = np.zeros((nu, nu))
    _, q_f, _, _ = model.split(y)
    for b in model.bodies:
        if b.prescribed and not b.n_f:
            continue
        if not b.dyn.free_motion:                      # classical beam (prescribed): its m_ff
            sl = slice(model.nv_u + b.qf.start, model.nv_u + b.qf.stop)
            M[sl, sl] += b.dyn.m_ff
            continue
        B = data.B[b.index]
        B[:6] = sk.frame_jacobian(pd, b.frame) @ model.T
        M += B.T @ b.dyn.mass_matrix(q_f[b.qf]) @ B
    d = np.abs(np.diag(M))
    scale = max(float(d.max()) if d.size else 1.0, 1e-300)
    return M + 1e-12 * scale * np.eye(nu)


def _velocity_residual(model, mk, parts):
    """ġ of every constraint equation from the markers' actual velocities (drivers included), with the
    rows (G1, G2) per constraint that ``constraint_rows`` returned for the same markers ``mk``."""
    r = np.empty(model.n_constraints)
    for c, (G1, G2) in zip(model.constraints, parts):
        s1, s2 = mk[c.m1], mk[c.m2]
        r[c.rows] = G1 @ np.concatenate([s1.v, s1.w]) + G2 @ np.concatenate([s2.v, s2.w])
    return r


def _row_scale(model, L):
    """Per constraint row: the residual size that counts as satisfied (m for positions, rad for angles)."""
    s = np.empty(model.n_constraints)
    for c in model.constraints:
        s[c.rows] = [L if e.kind != "angle" else 1.0 for e in c.obj.equations]
    return s


def _where(model, row: int) -> str:
    for c in model.constraints:
        if c.rows.start <= row < c.rows.stop:
            return f"{c.obj.source}: constraints.{c.obj.name} ({c.obj.equations[row - c.rows.start].label})"
    return "constraints"


def make_consistent(model, data: Data, y: np.ndarray, t: float = 0.0):
    """(y, Consistency) with positions and velocities satisfying the constraints at time t."""
    if not model.n_constraints:
        return y, Consistency()
    L = size_scale(model)
    scale = _row_scale(model, L)
    tol = 1e-12
    Winv = np.linalg.inv(mass_metric(model, data, y))
    y0 = y.copy()
    rep = Consistency()
    best = None
    for it in range(MAX_ITERATIONS + 1):
        kinematics(model, data, t, y)
        mk: dict = {}
        g, G, _, parts = constraint_rows(model, data, mk, need_drift=False)
        res = float(np.max(np.abs(g) / scale))
        if res <= tol:
            break
        if best is not None and it > 5 and res > 0.99 * best:
            it = MAX_ITERATIONS + 1
            break
        best = res if best is None else min(best, res)
        S = G @ Winv @ G.T
        du = -Winv @ G.T @ np.linalg.lstsq(S, g, rcond=1e-12)[0]
        y = integrate_positions(model, y, du)
    if res > tol:
        worst = int(np.argmax(np.abs(g) / scale))
        raise ModelError(f"{_where(model, worst)}: the initial state cannot be made consistent with the "
                         f"constraints: expected a residual below {tol:g} of the model size, got {res:.3g} "
                         f"(largest on this equation) after {min(it, MAX_ITERATIONS)} Gauss-Newton "
                         "iterations; check the body points, the joints' initial angles and the lengths")
    rep.iterations = it
    rep.position_residual = res
    # rank (redundancy) at the consistent configuration
    check_rank(model, G)
    # velocities
    v_res = _velocity_residual(model, mk, parts)
    S = G @ Winv @ G.T
    du = -Winv @ G.T @ np.linalg.solve(S, v_res)
    y = y.copy()
    y[model.n_pos:] += du
    kinematics(model, data, t, y)
    mk = {}
    parts = constraint_rows(model, data, mk, need_drift=False)[3]
    v_after = _velocity_residual(model, mk, parts)
    rep.velocity_residual = float(np.max(np.abs(v_after))) if v_after.size else 0.0
    dq = y[:model.n_pos] - y0[:model.n_pos]
    rep.position_change = float(np.max(np.abs(dq))) if dq.size else 0.0
    rep.velocity_change = float(np.max(np.abs(du))) if du.size else 0.0
    return y, rep


def check_rank(model, G: np.ndarray) -> None:
    """Bad input unless the constraint rows are independent (each row normalised first)."""
    if not G.size:
        return
    norms = np.linalg.norm(G, axis=1)
    zero = np.flatnonzero(norms <= RANK_TOLERANCE * max(float(norms.max()), 1e-300))
    redundant = list(zero)
    if len(zero) < len(norms):
        keep = np.setdiff1d(np.arange(len(norms)), zero)
        Gn = G[keep] / norms[keep, None]
        import scipy.linalg
        _, R, piv = scipy.linalg.qr(Gn.T, mode="economic", pivoting=True)
        d = np.abs(np.diag(R))
        rank = int(np.sum(d > RANK_TOLERANCE * d[0])) if d.size else 0
        redundant += [int(keep[i]) for i in piv[rank:]]
    if not redundant:
        return
    names = {}
    for row in sorted(redundant):
        for c in model.constraints:
            if c.rows.start <= row < c.rows.stop:
                names.setdefault(c, []).append(c.obj.equations[row - c.rows.start].label)
    parts = []
    first = None
    for c, labels in names.items():
        first = first or c
        parts.append(f"constraints.{c.obj.name}: {', '.join(labels)}")
    raise ModelError(f"{first.obj.source}: constraints.{first.obj.name}: redundant constraint equations "
                     f"({'; '.join(parts)}): they repeat what the joints or other constraints already "
                     f"impose; expected independent equations (for a mechanism that moves in a plane, "
                     f"give the constraint 'planar: <normal>' so that only its in-plane equations count)")


class Projector:
    """Puts a state back on the constraint manifold during integration (index-1 equations drift by the
    integration error): one or two Gauss-Newton steps on the positions, then the velocities, both in
    the metric of the initial mass matrix (the corrections are at the integrator's tolerance, so the
    metric's change along the motion does not matter). ``__call__(t, y) -> (y, (position drift,
    velocity drift))``, the drifts before the correction, relative to the row scales (m, rad) and to
    the velocity scale."""

    def __init__(self, model, data: Data, y0: np.ndarray):
        self.model, self.data = model, data
        self.Winv = np.linalg.inv(mass_metric(model, data, y0))
        self.scale = _row_scale(model, size_scale(model))
        self.tol = 1e-13

    def __call__(self, t: float, y: np.ndarray):
        model, data = self.model, self.data
        kinematics(model, data, t, y)
        mk: dict = {}
        g, G, _, parts = constraint_rows(model, data, mk, need_drift=False)
        drift_q = res = float(np.max(np.abs(g) / self.scale))
        y = y.copy()
        for _ in range(3):
            if res <= self.tol:
                break
            WG = self.Winv @ G.T
            y = integrate_positions(model, y, -WG @ np.linalg.solve(G @ WG, g))
            kinematics(model, data, t, y)
            mk = {}
            g, G, _, parts = constraint_rows(model, data, mk, need_drift=False)
            res = float(np.max(np.abs(g) / self.scale))
        r = _velocity_residual(model, mk, parts)
        drift_v = float(np.max(np.abs(r)))
        if drift_v > 0:
            WG = self.Winv @ G.T
            y[model.n_pos:] -= WG @ np.linalg.solve(G @ WG, r)
        return y, (drift_q, drift_v)
