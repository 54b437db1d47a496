"""The algorithms of a model: functions of (model, data, t, y).

Equations of motion (virtual power with the independent velocities u = [v_u, q̇_f]): every body b has
body velocities w_b = B_b u + [v̄, ω̄]_drivers and accelerations ẇ_b = B_b u̇ + c_b, where B_b = [J_b T; E_b]
holds its frame's LOCAL Jacobian (Pinocchio) times T and the selection E_b of its q̇_f, and c_b its frame's
drift acceleration (drivers' accelerations and J̇ v, from Pinocchio with u̇ = 0). With M̄_b, Q̄_b from the
body (``FFRBody.evaluate``: Q̄_v, gravity, elastic and damping forces),

    Σ_b B_bᵀ M̄_b B_b u̇ = Σ_b B_bᵀ (Q̄_b − M̄_b c_b) + Σ_m J̃_mᵀ W_m + Q_joints + Gᵀ λ,      G u̇ + ζ = 0,

with W_m the wrenches of the force elements at marker m (world axes, J̃_m its world-aligned Jacobian
times T), Q_joints the joint motors and torques, and the constraints' rows G and drifts ζ
(``flexmb.constraints``); λ are the Lagrange multipliers. When every body's reference motion is
prescribed and there is no constraint, the equations decouple into each flexible body's precomputed
linear form m_ff q̈ = (c·Z)[1, q_f, q̇_f] (+ its share of the element forces): ``rhs_prescribed``.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from scipy.linalg import lapack

from ..bodies.ffr import LinearFormBody
from ..elements import MarkerState
from ..numerics.rotations import quat_rate, quat_to_matrix
from ..description.spec import JointType


@dataclass
class MarkerKin:
    """A marker's kinematics: p (3,), A (3, 3), v (3,), w (3,) world; a, alpha (3,) drift accelerations
    (world); J (6, nu) world-aligned Jacobian with respect to u and Jv (6, nv) with respect to
    Pinocchio's v (or None)."""
    p: np.ndarray
    A: np.ndarray
    v: np.ndarray
    w: np.ndarray
    a: np.ndarray | None = None
    alpha: np.ndarray | None = None
    J: np.ndarray | None = None
    Jv: np.ndarray | None = None

    def state(self) -> MarkerState:
        return MarkerState(self.p, self.A, self.v, self.w)


class Data:
    """The workspace of one model: Pinocchio's data and scratch arrays (one per thread)."""

    def __init__(self, model):
        self.pin = model.skeleton.make_data()
        nv, nu = model.skeleton.nv, model.nu
        self.q = model.q_template.copy()
        self.v = np.zeros(nv)
        self.a = np.zeros(nv)
        self.B = []
        for b in model.bodies:
            B = np.zeros((6 + b.n_f, nu))
            for k in range(b.n_f):
                B[6 + k, model.nv_u + b.qf.start + k] = 1.0
            self.B.append(B)
        self.drv = [(d.evaluate, iq, iv) for d, iq, iv in model.drivers]
        self.used_markers = sorted({m for e in model.elements for m in e.markers}
                                   | {m for c in model.constraints for m in (c.m1, c.m2)}
                                   | set(model.points.values()))
        self.keep = None              # filled by accelerations(..., keep=True)
        self.world_markers = {}       # marker index -> its constant MarkerKin (points of the world)
        # scratch of accelerations(): body velocities, the system matrix and vectors
        self.w = [np.zeros(6 + b.n_f) for b in model.bodies]
        m = model.n_constraints
        self.M = np.zeros((nu, nu))
        self.f = np.zeros(nu)
        self.K = np.zeros((nu + m, nu + m))
        self.r = np.zeros(nu + m)
        self.g = np.zeros(m)
        self.G = np.zeros((m, nu))
        self.zeta = np.zeros(m)


def make_data(model) -> Data:
    return Data(model)


# -------------------------------------------------------------------------------- kinematics
def joint_state(model, data: Data, t: float, y: np.ndarray):
    """Pinocchio (q, v, a) at time t: drivers in closed form, undriven joints and virtual joints from y,
    a = the drift part (driver accelerations; u̇ = 0)."""
    q, v, a = data.q, data.v, data.a
    n_f = model.n_f
    q_u, q_f = y[:model.nq_u], y[model.nq_u:model.n_pos]
    u = y[model.n_pos:]
    if model.nv_u or len(model.virt_q):
        v[:] = model.T @ u
    else:
        v[:] = 0.0
    a[:] = 0.0
    for ev, iq, iv in data.drv:
        q[iq], v[iv], a[iv] = ev(t)
    if model.nq_u:
        q[model.u_q] = q_u
        for j in model.free_flyers:
            s = slice(j.index.idx_q + 3, j.index.idx_q + 7)
            q[s] /= np.linalg.norm(q[s])
    if len(model.virt_q):
        q[model.virt_q] = model.virt_P @ q_f if n_f else 0.0
    return q, v, a


def kinematics(model, data: Data, t: float, y: np.ndarray, *, jacobians: bool = True):
    """Forward kinematics (and joint Jacobians) at (t, y); returns (q, v, a)."""
    q, v, a = joint_state(model, data, t, y)
    sk = model.skeleton
    sk.kinematics(data.pin, q, v, a)
    if jacobians:
        sk.jacobians(data.pin)
    return q, v, a


_Z3 = np.zeros(3)
_NO_LAMBDA = np.zeros(0)


def marker_kin(model, data: Data, k: int, *, jacobian=True) -> MarkerKin:
    """Kinematics of marker k after ``kinematics`` (a world point: its fixed placement, at rest)."""
    mk = model.markers[k]
    if mk.body < 0:
        world = data.world_markers.get(k)
        if world is None:
            nv = model.skeleton.nv
            world = data.world_markers[k] = MarkerKin(mk.point.copy(), np.eye(3), _Z3, _Z3, _Z3, _Z3,
                                                      np.zeros((6, model.nu)), np.zeros((6, nv)))
        return world
    sk = model.skeleton
    fid = mk.index.frame_id
    p, A = sk.frame_placement(data.pin, fid)
    V, Acl = sk.frame_world_motion(data.pin, fid)
    Jv = sk.frame_jacobian_world(data.pin, fid) if jacobian else None
    return MarkerKin(p, A, V[:3], V[3:], Acl[:3], Acl[3:], None if Jv is None else Jv @ model.T, Jv)


def qdot_u(model, q: np.ndarray, v_u: np.ndarray) -> np.ndarray:
    """Time derivative of the undriven joints' configuration entries from their velocities."""
    out = np.empty(model.nq_u)
    for j in model.free_joints:
        iq, sv = j.yq.start, j.u
        if j.spec.type is JointType.FREE:
            quat = q[j.index.idx_q + 3:j.index.idx_q + 7]
            vl = v_u[sv.start:sv.start + 3]
            om = v_u[sv.start + 3:sv.start + 6]
            out[iq:iq + 3] = quat_to_matrix(quat) @ vl
            out[iq + 3:iq + 7] = quat_rate(quat, om)
        else:
            out[iq] = v_u[sv.start]
    return out


# -------------------------------------------------------------------------------- prescribed path
def frame_coefficients(model, data: Data, b) -> np.ndarray:
    """The linear-form coefficients c (16,) of body b's frame motion, after ``kinematics``."""
    sk, pd, g = model.skeleton, data.pin, model.gravity
    V, Ad = sk.frame_motion(pd, b.frame)
    gb = None if g is None else sk.frame_rotation(pd, b.frame).T @ g
    return LinearFormBody.motion_coefficients(V, Ad, gb)


def rhs_prescribed(model, data: Data, t: float, y: np.ndarray) -> np.ndarray:
    """ẏ when every body's reference motion is prescribed and nothing is constrained: each flexible
    body's linear form, plus the element forces on its coordinates through m_ff⁻¹."""
    n = model.n_f
    q, v, a = joint_state(model, data, t, y)
    sk, pd = model.skeleton, data.pin
    sk.kinematics(pd, q, v, a)
    out = np.empty(2 * n)
    out[:n] = y[n:]
    for b in model.bodies:
        if not b.n_f:
            continue
        sl = b.qf
        out[n + sl.start:n + sl.stop] = b.dyn.qdd_prescribed(frame_coefficients(model, data, b), y[sl],
                                                              y[n + sl.start:n + sl.stop])
    if model.elements:
        sk.jacobians(pd)
        f = np.zeros(n)
        element_forces(model, data, t, q, v, f)
        for b in model.bodies:
            if b.n_f:
                out[n + b.qf.start:n + b.qf.stop] += b.dyn.m_ff_inv @ f[b.qf]
    return out


# -------------------------------------------------------------------------------- general path
def element_forces(model, data: Data, t: float, q, v, f: np.ndarray, mk: dict | None = None,
                   out: list | None = None) -> None:
    """Add the force elements' generalized forces to f (nu,). ``mk``: marker index -> MarkerKin cache;
    ``out``: filled with (wrenches, joint force) per element."""
    mk = {} if mk is None else mk
    for e in model.elements:
        X = []
        for m in e.markers:
            if m not in mk:
                mk[m] = marker_kin(model, data, m)
            X.append(mk[m])
        W = e.obj.wrenches(t, [x.state() for x in X])
        for (F, T), x in zip(W, X):
            f += x.J[:3].T @ F + x.J[3:].T @ T
        tau = 0.0
        if e.joint_u is not None:
            jq = model.joints[e.obj.joint].index.idx_q
            tau = e.obj.joint_force(t, q[jq], v[e.joint_v])
            f[e.joint_u] += tau
        if out is not None:
            out.append((W, tau))


def element_matrices(model, data: Data, t: float, cache: dict | None = None):
    """(f0 (nu,), C (nu, nu), K (nu, nu)) of the force elements about the state of the last ``kinematics``
    and ``jacobians`` (taken with q_f = 0, u = 0): f ≈ f0 − K q_f − C u. Each element's wrenches W_m at its
    points and their change with the points' motion (``ForceElement.linearization``: A per [δp; δφ], B per
    [δv; δω], world axes) through the points' world Jacobians J_m (6 x nu): a point moves by δx = J δq and its
    velocity by δẋ = J δq̇ + [ω̃ J_p; 0] δq (ω the angular velocity of the frame it turns with), so

        f0 = Σ J_mᵀ W_m,   K = −Σ J_mᵀ (A_mn J_n + B_mn [ω̃_n J_n,p; 0]),   C = −Σ J_mᵀ B_mn J_n.

    Exact (not only a linearisation) for elements linear in their points' states (``linear_in_state``) acting
    through forces alone: a point's position and velocity are affine in (q_f, q̇_f) and the translation
    Jacobian does not depend on q_f. ``cache`` (element index -> (A, B)) keeps those elements' A, B."""
    from ..numerics.rotations import skew
    nu = model.nu
    f0, K, C = np.zeros(nu), np.zeros((nu, nu)), np.zeros((nu, nu))
    for i, e in enumerate(model.elements):
        if not e.markers:
            continue
        mk = [marker_kin(model, data, m) for m in e.markers]
        X = [x.state() for x in mk]
        if cache is not None and i in cache:
            A, B = cache[i]
        else:
            A, B = e.obj.linearization(t, X)
            if cache is not None and e.obj.linear_in_state:
                cache[i] = (A, B)
        J = [x.J for x in mk]
        for m, (F, T) in enumerate(e.obj.wrenches(t, X)):
            f0 += J[m].T @ np.concatenate([F, T])
        for k in range(len(mk)):
            moving = np.zeros_like(J[k])
            moving[:3] = skew(X[k].w) @ J[k][:3]
            for m in range(len(mk)):
                K -= J[m].T @ (A[m, :, k] @ J[k] + B[m, :, k] @ moving)
                C -= J[m].T @ (B[m, :, k] @ J[k])
    return f0, C, K


def constraint_rows(model, data: Data, mk: dict, *, need_drift=True):
    """(g (m,), G (m, nu), ζ (m,), per constraint (G1, G2)) after ``kinematics``. With ``need_drift``
    (the right-hand side) g, G, ζ are the workspace's arrays, overwritten by the next call; without
    (consistency, projection), copies."""
    g, G, zeta = data.g, data.G, data.zeta       # overwritten row blocks: every row belongs to one constraint
    parts = []
    for c in model.constraints:
        for k in (c.m1, c.m2):
            if k not in mk:
                mk[k] = marker_kin(model, data, k)
        s1, s2 = mk[c.m1], mk[c.m2]
        gc, G1, G2, zc = c.obj.evaluate(s1, s2, need_drift=need_drift)
        g[c.rows] = gc
        Gc = G[c.rows]
        np.dot(G1, s1.J, out=Gc)
        Gc += G2 @ s2.J
        zeta[c.rows] = zc
        parts.append((G1, G2))
    if not need_drift:
        return g.copy(), G.copy(), zeta.copy(), parts
    return g, G, zeta, parts


@dataclass
class Keep:
    """What ``accelerations(..., keep=True)`` leaves for the outputs."""
    q: np.ndarray
    v: np.ndarray
    bodies: list          # per body: (w, M, Q, B, c, Jl (6, nv), p, A) or None
    markers: dict         # marker index -> MarkerKin
    elements: list        # per element: (wrenches, joint force)
    constraint_parts: list


def accelerations(model, data: Data, t: float, y: np.ndarray, *, keep: bool = False):
    """(u̇ (nu,), λ (m,)) at (t, y) from the full equations (module docstring)."""
    q, v, a = kinematics(model, data, t, y)
    sk, pd = model.skeleton, data.pin
    nu = model.nu
    _, q_f, _, qd_f = model.split(y)
    M, f = data.M, data.f
    M[:] = 0.0
    f[:] = 0.0
    g = model.gravity
    kept = [] if keep else None
    for b in model.bodies:
        if b.prescribed and not b.n_f and not keep:
            continue                               # a driven rigid body: no unknown moves it
        V, Ad = sk.frame_motion(pd, b.frame)
        if keep:
            p, A = sk.frame_placement(pd, b.frame)
        else:
            p, A = None, (sk.frame_rotation(pd, b.frame) if g is not None else None)
        Jl = sk.frame_jacobian(pd, b.frame)
        B = data.B[b.index]
        np.dot(Jl, model.T, out=B[:6])
        qf, qdf = q_f[b.qf], qd_f[b.qf]
        w = data.w[b.index]
        w[:6] = V
        w[6:] = qdf
        if not b.dyn.free_motion:                  # classical beam: prescribed rows only
            c = LinearFormBody.motion_coefficients(V, Ad, None if g is None else A.T @ g)
            f[model.nv_u + b.qf.start:model.nv_u + b.qf.stop] += b.dyn.generalized_force_prescribed(c, qf, qdf)
            M[model.nv_u + b.qf.start:model.nv_u + b.qf.stop, model.nv_u + b.qf.start:model.nv_u + b.qf.stop] += b.dyn.m_ff
            if keep:
                kept.append(None)
            continue
        Mb, Qb = b.dyn.evaluate(qf, w, None if g is None else A.T @ g)
        rb = Qb - Mb[:, :6] @ Ad
        MB = Mb @ B
        M += B.T @ MB
        f += B.T @ rb
        if keep:
            kept.append((w.copy(), Mb, Qb, B.copy(), np.concatenate([Ad, np.zeros(b.n_f)]), Jl.copy(), p, A))
    mk: dict = {}
    eouts = [] if keep else None
    if model.elements:
        element_forces(model, data, t, q, v, f, mk, eouts)
    if model.n_constraints:
        _, G, zeta, parts = constraint_rows(model, data, mk)
        K, r = data.K, data.r                     # [[M, -Gᵀ], [G, 0]] [u̇; λ] = [f; -ζ]
        K[:nu, :nu] = M
        np.negative(G.T, out=K[:nu, nu:])
        K[nu:, :nu] = G
        r[:nu] = f
        np.negative(zeta, out=r[nu:])
        sol = solve(K, r)
        udot, lam = sol[:nu], sol[nu:]
    else:
        udot, lam, parts = solve_spd(M, f), _NO_LAMBDA, []
    if keep:
        for k in data.used_markers:
            if k not in mk:
                mk[k] = marker_kin(model, data, k)
        data.keep = Keep(q.copy(), v.copy(), kept, mk, eouts, parts)
    return udot, lam


def mass_matrix_diagnosis(model, t: float, y: np.ndarray) -> str:
    """Why the full equations may have stopped making sense at (t, y): an indefinite or nearly singular
    mass matrix (eigenvalue ratio below 1e-9) of a model with second-order fields; else ''."""
    from ..errors import ModelBreakdown
    data = make_data(model)
    try:
        accelerations(model, data, t, y)
    except ModelBreakdown as exc:
        return str(exc)
    except Exception:                                   # noqa: BLE001 - a diagnosis, never a new failure
        return ""
    if not any(getattr(b.dyn, "has_second_order", False) for b in model.bodies):
        return ""
    ev = np.linalg.eigvalsh(0.5 * (data.M + data.M.T))
    if ev[0] <= 1e-9 * ev[-1]:
        return (f"the mass matrix is nearly singular there (eigenvalues {ev[0]:.3g} to {ev[-1]:.3g}): the kinetic "
                "energy kept to second order in the elastic coordinates (geometric stiffening, consistent rotary "
                "inertia) is leaving its range - the deflection is too large for it on a reference motion this light "
                "(e.g. a flexible beam on a massless free hub); give the reference motion inertia (a hub body) or "
                "prescribe it")
    return ""


def solve_spd(M: np.ndarray, f: np.ndarray) -> np.ndarray:
    """M⁻¹ f for the symmetric positive definite mass matrix (LAPACK's dposv: numpy's solve costs
    ~6 µs of overhead on these small systems, this ~1 µs); a singular M is reported, an indefinite one
    raises ``ModelBreakdown``: a kinetic energy that is no longer positive is the second-order
    (geometric stiffening) truncation used beyond its range."""
    _, x, info = lapack.dposv(M, f)
    if info != 0:
        lo = float(np.linalg.eigvalsh(0.5 * (M + M.T))[0])
        if lo < -1e-12 * float(np.abs(M).max()):
            from ..errors import ModelBreakdown
            raise ModelBreakdown(
                f"the mass matrix is no longer positive definite (smallest eigenvalue {lo:.3g}): the kinetic "
                "energy kept to second order in the elastic coordinates (geometric stiffening, consistent "
                "rotary inertia) is outside its range here - the deflection is too large for it on a reference "
                "motion this light (e.g. a flexible beam on a massless free hub); give the reference motion "
                "inertia (a hub body) or prescribe it")
        return solve(M, f)
    return x


def solve(K: np.ndarray, r: np.ndarray) -> np.ndarray:
    """K⁻¹ r by LU (LAPACK's dgesv); raises ``numpy.linalg.LinAlgError`` for a singular K."""
    _, _, x, info = lapack.dgesv(K, r)
    if info != 0:
        raise np.linalg.LinAlgError("singular system matrix (a body without mass on an undriven joint, or "
                                    "dependent constraints)")
    return x


def rhs_general(model, data: Data, t: float, y: np.ndarray) -> np.ndarray:
    """ẏ from the full equations (``accelerations``)."""
    udot, _ = accelerations(model, data, t, y)
    out = np.empty(model.n_state)
    if model.nq_u:
        out[:model.nq_u] = qdot_u(model, data.q, y[model.n_pos:model.n_pos + model.nv_u])
    out[model.nq_u:model.n_pos] = y[model.n_pos + model.nv_u:]
    out[model.n_pos:] = udot
    return out


def rhs(model):
    """The right-hand side function f(t, y) of the model with its own workspace."""
    data = make_data(model)
    if model.fast_prescribed and not model.elements and not model.nq_u:
        return rhs_prescribed_lean(model, data)
    if model.fast_prescribed:
        return lambda t, y: rhs_prescribed(model, data, t, y)
    return lambda t, y: rhs_general(model, data, t, y)


def prescribed_state(model, data: Data):
    """``joint_state`` of a model without undriven joints (``fast_prescribed``), as a closure (t, y) -> (q, v, a)
    (data's arrays): the drivers in closed form (one standing still, at a constant rate 0, set once), the virtual
    joints of body points from q_f."""
    n = model.n_f
    q, v, a = data.q, data.v, data.a
    v[:] = 0.0
    a[:] = 0.0
    drv = []
    for (ev, iq, iv), (d, _, _) in zip(data.drv, model.drivers):
        if d.constant_rate and d.steady()[1] == 0.0:
            q[iq], v[iv], a[iv] = ev(0.0)
        else:
            drv.append((ev, iq, iv))
    virt_q, virt_P = model.virt_q, model.virt_P
    virt = len(virt_q) > 0

    def state(t, y):
        for ev, iq, iv in drv:
            q[iq], v[iv], a[iv] = ev(t)
        if virt:
            q[virt_q] = virt_P @ y[:n]
        return q, v, a

    return state


def rhs_prescribed_lean(model, data: Data):
    """``rhs_prescribed`` without force elements, as one closure: the drivers, one Pinocchio pass, and per
    flexible body its frame's coefficients (``LinearFormBody.motion_coefficients``) and one product
    q̈_f = (c · Z_m) [1, q_f, q̇_f]; a body whose model narrows the admissible frame motion still checks it
    (``check_frame_motion``). Equal to ``rhs_prescribed`` to round-off (tests/test_integrator.py)."""
    from ..bodies.ffr import LinearFormBody
    n, sk, pd = model.n_f, model.skeleton, data.pin
    state = prescribed_state(model, data)
    g = model.gravity
    coefficients = LinearFormBody.motion_coefficients
    base_check = LinearFormBody.check_frame_motion
    flex = []
    for b in model.bodies:
        if b.n_f:
            nb = b.n_f
            check = None if type(b.dyn).check_frame_motion is base_check else b.dyn.check_frame_motion
            y1 = np.zeros(1 + 2 * nb)
            y1[0] = 1.0
            flex.append((b.frame, b.qf.start, b.qf.stop, nb, b.dyn.Zm, y1, check))
    kinematics, frame_motion, frame_rotation = sk.kinematics, sk.frame_motion, sk.frame_rotation

    def f(t, y):
        kinematics(pd, *state(t, y))
        out = np.empty(2 * n)
        out[:n] = y[n:]
        for fid, lo, hi, nb, Zm, y1, check in flex:
            V, Ad = frame_motion(pd, fid)
            c = coefficients(V, Ad, None if g is None else frame_rotation(pd, fid).T @ g)
            if check is not None:
                check(c)
            y1[1:1 + nb] = y[lo:hi]
            y1[1 + nb:] = y[n + lo:n + hi]
            out[n + lo:n + hi] = (c @ Zm).reshape(nb, 1 + 2 * nb) @ y1
        return out

    return f


# -------------------------------------------------------------------------------- positions
def integrate_positions(model, y: np.ndarray, du: np.ndarray) -> np.ndarray:
    """y with its positions moved by the velocity-space increment du (nu,): q ⊕ du (the SE(3)
    exponential for free flyers, plain addition otherwise); velocities unchanged."""
    from ..numerics.rotations import exp_quat, quat_multiply
    out = y.copy()
    q_u = out[:model.nq_u]
    for j in model.free_joints:
        iq, su = j.yq.start, j.u
        if j.spec.type is JointType.FREE:
            quat = q_u[iq + 3:iq + 7]
            A = quat_to_matrix(quat)
            q_u[iq:iq + 3] += A @ du[su.start:su.start + 3]
            nq = quat_multiply(quat, exp_quat(du[su.start + 3:su.start + 6]))
            q_u[iq + 3:iq + 7] = nq / np.linalg.norm(nq)
        else:
            q_u[iq] += du[su.start]
    out[model.nq_u:model.n_pos] += du[model.nv_u:]
    return out
