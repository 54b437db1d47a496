"""The system a solver sees: ``make_problem(model, y0)`` hands the model's equations over as a
``flexmb.model.problem.Problem`` (right-hand side, linear form and Jacobian where they exist, the constraint
projection, the component scales of the error control)."""
from __future__ import annotations

import numpy as np

from .dynamics import make_data, mass_matrix_diagnosis, rhs
from .initial import Projector, size_scale
from .problem import Problem
from ..description.spec import JointType

ELASTIC_SCALE = 1e-6
"""Elastic coordinates are resolved to rtol times 1e-6 of their body's length (1 µm for a 1 m beam)."""


def state_scale(model) -> np.ndarray:
    """Per state component, the size its absolute error is resolved at (atol = rtol · scale):

    - joint angles 1 rad, quaternion entries 1, joint translations the model's size L (longest body);
    - elastic coordinates ELASTIC_SCALE times their body's length;
    - rates: angular 1 rad/s, translational L per second, elastic ones their coordinate's scale times
      the body's lowest natural frequency (the rate of a vibration of that size).
    """
    L = size_scale(model)
    s = np.ones(model.n_state)
    q_u, q_f, v_u, qd_f = model.split(s)
    for j in model.free_joints:
        iq, su = j.yq.start, j.u
        if j.spec.type is JointType.FREE:
            q_u[iq:iq + 3] = L
            v_u[su.start:su.start + 3] = L
        elif j.spec.type is JointType.PRISMATIC:
            q_u[iq] = L
            v_u[su.start] = L
    for b in model.bodies:
        if not b.n_f:
            continue
        length = b.spec.length or L
        q_f[b.qf] = ELASTIC_SCALE * length
        from ..bodies.ffr import first_frequency
        try:
            w1 = first_frequency(b.dyn.inv)
        except Exception:  # noqa: BLE001 - a scale is not worth failing for
            w1 = 1.0
        qd_f[b.qf] = ELASTIC_SCALE * length * max(w1, 1.0)
    return s


def linear_form(model):
    """t -> (A (n_state, n_state), b (n_state,)) with ẏ = A y + b, for a prescribed model whose force elements
    are linear in their points' states (bushings in world axes: ``flexmb.model.dynamics.element_matrices`` is then
    exact), else None: the flexible bodies' linear forms plus m_ff⁻¹ (f0 − K q_f − C q̇_f) of the elements."""
    if not model.fast_prescribed or any(e.markers and not e.obj.linear_in_state or e.joint_u is not None
                                        for e in model.elements):
        return None
    from .dynamics import element_matrices, frame_coefficients, kinematics
    data = make_data(model)
    n = model.n_f
    cache = {}

    def form(t):
        kinematics(model, data, t, np.zeros(2 * n), jacobians=False)
        A = np.zeros((2 * n, 2 * n))
        A[:n, n:] = np.eye(n)
        bvec = np.zeros(2 * n)
        for b in model.bodies:
            if not b.n_f:
                continue
            nb = b.n_f
            F = b.dyn.form_blocks(frame_coefficients(model, data, b), solved=True)
            rows = slice(n + b.qf.start, n + b.qf.stop)
            bvec[rows] = F[:, 0]
            A[rows, b.qf] = F[:, 1:1 + nb]
            A[rows, n + b.qf.start:n + b.qf.stop] = F[:, 1 + nb:]
        if model.elements:
            model.skeleton.jacobians(data.pin)
            f0, C, K = element_matrices(model, data, t, cache)
            for b in model.bodies:
                if b.n_f:
                    rows, Mi = slice(n + b.qf.start, n + b.qf.stop), b.dyn.m_ff_inv
                    bvec[rows] += Mi @ f0[b.qf]
                    A[rows, :n] -= Mi @ K[b.qf]
                    A[rows, n:] -= Mi @ C[b.qf]
        return A, bvec

    return form


def _form_is_constant(form, times=(0.0, 0.3183, 2.7183)) -> bool:
    """True if the linear form is the same at a few unrelated times (to 1e-12 of its size). Constant-rate
    drivers alone do not make it constant: a spin on a spinning parent, a slider on a turntable or
    gravity seen from a turning frame change the frame motion in body axes."""
    A0, b0 = form(times[0])
    size = max(float(np.abs(A0).max(initial=0.0)), float(np.abs(b0).max(initial=0.0)), 1e-300)
    for t in times[1:]:
        A, b = form(t)
        if np.abs(A - A0).max(initial=0.0) > 1e-12 * size or np.abs(b - b0).max(initial=0.0) > 1e-12 * size:
            return False
    return True


def harmonic_forcing(model, form, t_end: float, *, allow_constant: bool = False):
    """ẏ = A y + b(t) with A constant and b(t) a sum of harmonics, b0 + Σ (u cos νt + w sin νt): the forcing
    of harmonic drivers seen through constant spins (a shaken base under a spinning shaft: frequencies
    ω_h and ω_h ± Ω). Returns (A, b0, [(ν, u, w), ...]) if that reproduces the linear form at check times to
    1e-11 of its size, else None (the frequencies tried: every harmonic driver's ω_h, ω_h ± Ω and Ω for every
    constant spin Ω; any other time dependence fails the check). ``allow_constant``: also without harmonic
    drivers (a forcing at the spin alone: an unbalance seen from the non-rotating frame)."""
    drivers = [d for d, _, _ in model.drivers]
    if form is None or not drivers or not all(d.constant_rate or d.harmonic_frequency for d in drivers):
        return None
    spins = sorted({abs(float(d.steady()[1])) for d in drivers if d.is_rate} - {0.0})
    harm = sorted({float(d.harmonic_frequency) for d in drivers if d.harmonic_frequency})
    if not harm and not (allow_constant and spins):
        return None
    nus = set(harm) | set(spins)
    for h in harm:
        for o in spins:
            nus |= {h + o, abs(h - o)}
    nus = sorted(x for x in nus if x > 0)
    T = max(float(t_end), 1e-9)
    rng = np.random.default_rng(12345)
    m = 2 * len(nus) + 1
    t_fit = np.sort(rng.uniform(0.0, T, 2 * m + 4))
    t_chk = rng.uniform(0.0, T, 5)
    A0, _ = form(0.0)
    rows, bs = [], []
    for t in t_fit:
        A, b = form(float(t))
        if np.abs(A - A0).max(initial=0.0) > 1e-12 * max(np.abs(A0).max(initial=0.0), 1e-300):
            return None
        rows.append(np.concatenate([[1.0], np.cos(np.multiply(nus, t)), np.sin(np.multiply(nus, t))]))
        bs.append(b)
    X, *_ = np.linalg.lstsq(np.array(rows), np.array(bs), rcond=None)
    size = max(float(np.abs(np.array(bs)).max(initial=0.0)), 1e-300)
    for t in t_chk:
        A, b = form(float(t))
        r = np.concatenate([[1.0], np.cos(np.multiply(nus, t)), np.sin(np.multiply(nus, t))])
        if (np.abs(A - A0).max(initial=0.0) > 1e-12 * max(np.abs(A0).max(initial=0.0), 1e-300)
                or np.abs(r @ X - b).max() > 1e-11 * size):
            return None
    k = len(nus)
    terms = [(nus[i], X[1 + i], X[1 + k + i]) for i in range(k)
             if np.abs(X[1 + i]).max() + np.abs(X[1 + k + i]).max() > 1e-14 * size]
    return A0, X[0], terms


class Corotation:
    """The non-rotating frame of spinning rotors: ξ = R(t) q with each flexible body's y/z coordinate pairs
    turned by its constant spin Ω about its x axis, R(t) = exp(t 𝒥_Ω) (axial and torsion coordinates left),
    and on states z = G(t) y, G = [[R, 0], [R 𝒥_Ω, R]]: ξ̇ = R (q̇ + 𝒥_Ω q). A body-frame linear form
    ẏ = A(t) y + b(t) becomes ż = (Ġ G⁻¹ + G A G⁻¹) z + G b, constant for an axisymmetric rotor on bearings that
    do not turn (anisotropic ones included): the non-rotating formulation of rotordynamics.

    ``iy``, ``iz`` (k,) the pairs' indices and ``rate`` (k,) their spin (rad/s); n the coordinates."""

    def __init__(self, n: int, iy, iz, rate):
        self.n, self.iy, self.iz, self.rate = n, np.asarray(iy, int), np.asarray(iz, int), np.asarray(rate, float)
        J = np.zeros((n, n))
        J[self.iz, self.iy], J[self.iy, self.iz] = self.rate, -self.rate
        self.J = J

    def R(self, t: float) -> np.ndarray:
        R = np.eye(self.n)
        c, s = np.cos(self.rate * t), np.sin(self.rate * t)
        R[self.iy, self.iy], R[self.iy, self.iz], R[self.iz, self.iy], R[self.iz, self.iz] = c, -s, s, c
        return R

    def G(self, t: float) -> np.ndarray:
        n, R = self.n, self.R(t)
        G = np.zeros((2 * n, 2 * n))
        G[:n, :n] = G[n:, n:] = R
        G[n:, :n] = R @ self.J
        return G

    def form(self, body_form):
        """t -> (Ã, b̃): the linear form in z."""
        n = self.n

        def form(t):
            A, b = body_form(t)
            G = self.G(t)
            Gi = np.zeros_like(G)
            Gi[:n, :n] = Gi[n:, n:] = G[:n, :n].T
            Gi[n:, :n] = -self.J @ G[:n, :n].T
            Gdot = np.zeros_like(G)
            Gdot[:n, :n] = Gdot[n:, n:] = self.J @ G[:n, :n]
            Gdot[n:, :n] = self.J @ self.J @ G[:n, :n]
            return Gdot @ Gi + G @ A @ Gi, G @ b
        return form

    def to_body(self, t: np.ndarray, Z: np.ndarray) -> np.ndarray:
        """States y (n_t, 2n) from z (n_t, 2n) at times t: q = Rᵀ ξ, q̇ = Rᵀ ξ̇ − 𝒥 q."""
        n, iy, iz = self.n, self.iy, self.iz
        Y = np.array(Z, float, copy=True)
        c, s = np.cos(np.outer(t, self.rate)), np.sin(np.outer(t, self.rate))
        for off in (0, n):
            a, b = Z[:, off + iy], Z[:, off + iz]
            Y[:, off + iy], Y[:, off + iz] = c * a + s * b, -s * a + c * b
        qy, qz = Y[:, iy].copy(), Y[:, iz].copy()
        Y[:, n + iy] += self.rate * qz
        Y[:, n + iz] -= self.rate * qy
        return Y


AVERAGE_LIMIT = 1e-6
"""Largest relative change of the non-rotating frame's matrix over a turn that is averaged (a rotor's small
departure from axisymmetry, its unbalance: the average over four quarter turns is its constant part, the
departure being a second harmonic of the spin); beyond it the frame does not make the problem time-invariant."""


def corotating(model, form, t_end: float):
    """(Corotation, forcing, departure) if the linear form is time-invariant in the non-rotating frame of its
    spinning flexible bodies up to a harmonic forcing (``harmonic_forcing`` there): forcing = (Ã, b0, terms) in
    z, departure the relative change of Ã over a turn that was averaged (≤ ``AVERAGE_LIMIT``); else None."""
    from .dynamics import kinematics
    if form is None or not all(d.constant_rate or d.harmonic_frequency for d, _, _ in model.drivers):
        return None
    data = make_data(model)
    n = model.n_f
    kinematics(model, data, 0.0, np.zeros(2 * n), jacobians=False)
    iy, iz, rate = [], [], []
    for b in model.bodies:
        if not b.n_f or b.shapes is None:
            continue
        w = model.skeleton.frame_motion(data.pin, b.frame)[0][3:]
        if np.linalg.norm(w[1:]) > 1e-12 * max(np.linalg.norm(w), 1.0):
            return None                        # not a spin about the body's x axis
        for i, j in b.shapes.pairs():
            iy.append(b.qf.start + i)
            iz.append(b.qf.start + j)
            rate.append(float(w[0]))
    if not iy or not any(rate):
        return None
    rot = Corotation(n, iy, iz, rate)
    zform = rot.form(form)
    period = 2.0 * np.pi / max(abs(r) for r in rate if r)
    quarter = [zform(k * period / 4.0)[0] for k in range(4)]
    A_avg = sum(quarter) / 4.0
    size = max(float(np.abs(A_avg).max()), 1e-300)
    departure = max(float(np.abs(Q - A_avg).max()) for Q in quarter) / size
    if departure > AVERAGE_LIMIT:
        return None
    if departure > 1e-12:
        # the departure must be the turn's own (a second harmonic of the spin), not another time dependence
        rng = np.random.default_rng(2718)
        for t in rng.uniform(0.0, max(float(t_end), period), 5):
            if float(np.abs(zform(float(t))[0] - A_avg).max()) > AVERAGE_LIMIT * size:
                return None
        averaged = lambda t: (A_avg, zform(t)[1])     # noqa: E731
    else:
        averaged = zform
    forcing = harmonic_forcing(model, averaged, t_end, allow_constant=True)
    if forcing is None:
        return None
    return rot, forcing, departure


def make_problem(model, y0: np.ndarray, t_end: float | None = None) -> Problem:
    """The problem of a model from the (consistent) initial state y0 (``t_end``: the span over which a
    harmonic forcing is identified, see ``harmonic_forcing``)."""
    f = rhs(model)
    form = linear_form(model)
    invariant = (form is not None and all(d.constant_rate for d, _, _ in model.drivers)
                 and _form_is_constant(form))
    forcing = None if invariant or t_end is None else harmonic_forcing(model, form, t_end)
    rotation = None
    if not invariant and forcing is None and t_end is not None:
        found = corotating(model, form, t_end)
        if found is not None:
            rotation = found[0]
            A, b0, terms = found[1]
            forcing = (A, b0, terms)
            rotation.departure = found[2]
    project = Projector(model, make_data(model), y0) if model.n_constraints else None
    return Problem(rhs=f, y0=np.asarray(y0, float), n_q=model.n_pos, scale=state_scale(model), corotation=rotation,
                   second_order=model.second_order_form, linear_form=form,
                   jacobian=(lambda t, y: form(t)[0]) if form is not None else None,
                   time_invariant=invariant, project=project, forcing=forcing,
                   diagnose=None if model.fast_prescribed else (lambda t, y: mass_matrix_diagnosis(model, t, y)))
