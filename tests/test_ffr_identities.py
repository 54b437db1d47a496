"""The FFR body's algebra against independent computations, for arbitrary shape functions.

A body here is a discrete cloud of weighted points with *random* shape matrices: every identity
below holds exactly for such a body, so the FFR assembly from invariants (no quadrature in the
time loop) is checked for "any shape functions", not only for beam modes.

- M̄(q_f) and Q̄_v against the direct point sums ∫ρ LᵀL and −∫ρ Lᵀ(ω̃v̄ + ω̃²ū + 2ω̃Sq̇) (round-off).
- Q̄_v against the Lagrangian terms d/dt(∂T/∂q̇) − ∂T/∂q of T = ½ wᵀM̄w in coordinates
  q = [R, rotation vector θ, q_f], by central finite differences.
- The precomputed linear form for prescribed reference motion against the flexible rows of the
  full partitioned equations.
"""
import numpy as np
import pinocchio as pin
import pytest

from flexmb.bodies.ffr import FFRBody, FFRInvariants, skew

RNG_SEED = 20261213


def random_body(n_p=40, n_f=4, seed=RNG_SEED):
    rng = np.random.default_rng(seed)
    pts = rng.normal(size=(n_p, 3)) * [0.5, 0.1, 0.08] + [0.4, 0.02, -0.01]
    wts = rng.uniform(0.5, 1.5, n_p) * 1e-3
    rho = 7700.0
    S = rng.normal(size=(n_p, 3, n_f))
    K = rng.normal(size=(n_f, n_f))
    K = K @ K.T + n_f * np.eye(n_f)
    inv = FFRInvariants.from_quadrature(pts, wts, rho, S, K * 1e4)
    return FFRBody(inv), pts, wts * rho, S


def direct(pts, rw, S, q, w):
    """M̄ and Q̄_v by explicit sums over the points (independent of the invariants)."""
    v, om, qd = w[:3], w[3:6], w[6:]
    n_f = S.shape[2]
    M = np.zeros((6 + n_f, 6 + n_f))
    Q = np.zeros(6 + n_f)
    Om = skew(om)
    for p in range(len(rw)):
        u = pts[p] + S[p] @ q
        L = np.hstack([np.eye(3), -skew(u), S[p]])
        M += rw[p] * L.T @ L
        acc = Om @ v + Om @ Om @ u + 2.0 * Om @ S[p] @ qd
        Q -= rw[p] * L.T @ acc
    return M, Q


def test_mass_matrix_and_qv_equal_point_sums():
    body, pts, rw, S = random_body()
    rng = np.random.default_rng(1)
    for _ in range(5):
        q = rng.normal(size=body.n_f) * 0.05
        w = rng.normal(size=6 + body.n_f) * [1, 1, 1, 30, 20, 10, 1, 1, 1, 1]
        M_ref, Q_ref = direct(pts, rw, S, q, w)
        M = body.mass_matrix(q)
        # round-off: sums of ~40 terms of size ~1, relative 1e-12 is generous
        np.testing.assert_allclose(M, M_ref, rtol=0, atol=1e-12 * np.abs(M_ref).max())
        np.testing.assert_allclose(body.quadratic_velocity(q, w), Q_ref, rtol=0,
                                   atol=1e-12 * np.abs(Q_ref).max())
        # M̄ symmetric positive definite
        np.testing.assert_allclose(M, M.T, atol=1e-14 * np.abs(M).max())
        assert np.linalg.eigvalsh(M).min() > 0


def _B(q):
    """w = B(q) q̇ for q = [R (world), θ rotation vector, q_f]: v̄ = Aᵀ Ṙ, ω̄ = J_r(θ) θ̇."""
    A = pin.exp3(q[3:6])
    n = len(q)
    B = np.eye(n)
    B[:3, :3] = A.T
    B[3:6, 3:6] = pin.Jexp3(q[3:6])
    return B


def _check_lagrange(body, T, seed):
    """Bᵀ(M̄ Ḃ q̇ − Q̄_v) = Ṁ_q q̇ − ∂T/∂q with M_q = Bᵀ M̄ B (Lagrange's equations in [R, θ, q_f]) at random
    states, by central differences of the kinetic energy T(q, q̇)."""
    n = 6 + body.n_f
    rng = np.random.default_rng(seed)

    def Mq(q):
        B = _B(q)
        return B.T @ body.mass_matrix(q[6:]) @ B

    for _ in range(3):
        q = np.concatenate([rng.normal(size=3), rng.normal(size=3) * 0.7, rng.normal(size=body.n_f) * 0.05])
        qd = rng.normal(size=n) * np.r_[1, 1, 1, 20, 20, 20, np.ones(body.n_f)]
        h = 1e-6
        Mdot = (Mq(q + h * qd) - Mq(q - h * qd)) / (2 * h)
        dTdq = np.array([(T(q + h * e, qd) - T(q - h * e, qd)) / (2 * h) for e in np.eye(n)])
        lag = Mdot @ qd - dTdq
        B = _B(q)
        Bdot_qd = ((_B(q + h * qd) - _B(q - h * qd)) / (2 * h)) @ qd
        ours = B.T @ (body.mass_matrix(q[6:]) @ Bdot_qd - body.quadratic_velocity(q[6:], B @ qd))
        # central differences with h = 1e-6 on O(1)-curvature functions: error ~1e-9 relative;
        # 1e-6 relative to the largest term leaves a margin for the finite-difference noise.
        np.testing.assert_allclose(ours, lag, rtol=0, atol=1e-6 * np.abs(lag).max())


def test_qv_matches_lagrangian_terms():
    """Q̄_v = the Lagrangian terms of T = ½ wᵀM̄w."""
    body, *_ = random_body(n_f=3, seed=7)

    def T(q, qd):
        w = _B(q) @ qd
        return 0.5 * w @ body.mass_matrix(q[6:]) @ w

    _check_lagrange(body, T, seed=2)


def random_frame_states(n_f, *, seed, count):
    """``count`` random (q_f, q̇_f, frame velocity V, frame acceleration Ȧ, gravity g) in body axes."""
    rng = np.random.default_rng(seed)
    for _ in range(count):
        yield (rng.normal(size=n_f) * 0.02, rng.normal(size=n_f), rng.normal(size=6) * [1, 1, 1, 100, 10, 5],
               rng.normal(size=6) * [10, 10, 10, 300, 30, 20], rng.normal(size=3) * 9.81)


def test_prescribed_linear_form_equals_flexible_rows():
    """q̈_f from the precomputed linear form = solution of the f-rows of M̄ ẇ = Q̄_v + Q̄_e − k q
    with the reference acceleration given."""
    body, *_ = random_body(n_f=5, seed=11)
    inv = body.inv
    for q, qd, V, Ad, g in random_frame_states(body.n_f, seed=3, count=5):
        M = body.mass_matrix(q)
        Q = body.quadratic_velocity(q, np.concatenate([V, qd])) + body.gravity_force(q, g)
        Q[6:] += body.elastic_force(q, qd)
        qdd_ref = np.linalg.solve(M[6:, 6:], Q[6:] - M[6:, :6] @ Ad)
        c = FFRBody.coefficients(V[:3], V[3:], Ad[:3], Ad[3:], g)
        np.testing.assert_allclose(body.qdd_prescribed(c, q, qd), qdd_ref, rtol=1e-10,
                                   atol=1e-10 * np.abs(qdd_ref).max())
        np.testing.assert_allclose(body.generalized_force_prescribed(c, q, qd), inv.m_ff @ qdd_ref,
                                   rtol=1e-10, atol=1e-10 * np.abs(inv.m_ff @ qdd_ref).max())


def test_rigid_invariants_match_pinocchio_inertia():
    """FFRInvariants.rigid gives the spatial inertia Pinocchio builds from (m, c, I_c)."""
    rng = np.random.default_rng(4)
    m, c = 3.2, rng.normal(size=3)
    X = rng.normal(size=(3, 3))
    Ic = X @ X.T + np.eye(3)
    body = FFRBody(FFRInvariants.rigid(m, c, Ic))
    Mb = body.mass_matrix(np.zeros(0))
    np.testing.assert_allclose(Mb, pin.Inertia(m, c, Ic).matrix(), rtol=1e-13, atol=1e-13)


@pytest.mark.parametrize("n_f", [0, 3])
def test_momentum_rows_are_mass_matrix_rows(n_f):
    body, pts, rw, S = random_body(n_f=max(n_f, 1), seed=5)
    q = np.full(body.n_f, 0.01)
    w = np.arange(6 + body.n_f, dtype=float)
    p, h = body.momentum_body(q, w)
    u = pts + np.einsum("pia,a->pi", S, q)
    vP = w[:3] + np.cross(w[3:6], u) + np.einsum("pia,a->pi", S, w[6:])
    np.testing.assert_allclose(p, rw @ vP, rtol=1e-12)
    np.testing.assert_allclose(h, (rw[:, None] * np.cross(u, vP)).sum(0), rtol=1e-12)


# ---------------------------------------------------------------------------- second-order fields
def random_second_order_body(n_p=30, n_f=3, seed=17):
    """A point cloud with a random first-order field S and a random symmetric second-order field
    𝒮_ab (ū = ū0 + S q + ½ 𝒮(q, q)), its invariants Γ[f] = Σ_p m_p F_f(p)·𝒮 computed from the points."""
    rng = np.random.default_rng(seed)
    pts = rng.normal(size=(n_p, 3)) * [0.5, 0.1, 0.08] + [0.4, 0.02, -0.01]
    rw = rng.uniform(0.5, 1.5, n_p)
    S = rng.normal(size=(n_p, 3, n_f))
    S2 = rng.normal(size=(n_p, 3, n_f, n_f))
    S2 = 0.5 * (S2 + S2.transpose(0, 1, 3, 2))

    def work(points, mw, fields):
        return np.einsum("p,fpi,piab->fab", mw, fields, S2)

    K = rng.normal(size=(n_f, n_f))
    inv = FFRInvariants.from_quadrature(pts, rw, 1.0, S, K @ K.T + np.eye(n_f), work)
    return FFRBody(inv), pts, rw, S, S2


def kinetic_second_order(pts, rw, S, S2, q, w):
    """T = ½ Σ m |v̄ + ω̄ × ū + S q̇|² + Σ m V0·(ω̄ × ū2 + ū̇2), V0 = v̄ + ω̄ × ū0: the kinetic energy
    kept to second order in (q, q̇) (ū in the first term is ū0 + S q), summed over the points."""
    v, om, qd = w[:3], w[3:6], w[6:]
    u = pts + np.einsum("pia,a->pi", S, q)
    vel = v + np.cross(om, u) + np.einsum("pia,a->pi", S, qd)
    u2 = 0.5 * np.einsum("piab,a,b->pi", S2, q, q)
    u2d = np.einsum("piab,a,b->pi", S2, q, qd)
    V0 = v + np.cross(om, pts)
    return 0.5 * rw @ (vel * vel).sum(1) + rw @ (V0 * (np.cross(om, u2) + u2d)).sum(1)


def test_second_order_mass_matrix_is_the_kinetic_energys():
    """M̄*(q) from the invariants (S_t*, Σ*, m_Rf*, I_θf*) equals the Hessian in w of the kinetic energy
    summed over the points (T is exactly quadratic in w: polarisation with unit vectors; round-off)."""
    body, pts, rw, S, S2 = random_second_order_body()
    n = 6 + body.n_f
    rng = np.random.default_rng(8)
    q = rng.normal(size=body.n_f) * 0.1
    E = np.eye(n)
    T = [kinetic_second_order(pts, rw, S, S2, q, e) for e in E]
    H = np.array([[kinetic_second_order(pts, rw, S, S2, q, E[i] + E[j]) - T[i] - T[j] if i != j else 2 * T[i]
                   for j in range(n)] for i in range(n)])
    np.testing.assert_allclose(body.mass_matrix(q), H, rtol=0, atol=1e-12 * np.abs(H).max())


def test_second_order_qv_matches_lagrangian_terms():
    """With a second-order field, Q̄_v (Boltzmann-Hamel terms of T*, module docstring of ffr.py) equals
    the Lagrangian terms of the point-summed kinetic energy (not of the body's own M̄*)."""
    body, pts, rw, S, S2 = random_second_order_body(seed=23)

    def T(q, qd):
        return kinetic_second_order(pts, rw, S, S2, q[6:], _B(q) @ qd)

    _check_lagrange(body, T, seed=6)


def test_second_order_linear_form_equals_flexible_rows():
    """The prescribed linear form's Γ(a0) q terms are the flexible rows of the full second-order
    equations: M̄* ẇ = Q̄_v* + gravity − k q solved for q̈ with the reference acceleration given."""
    body, *_ = random_second_order_body(n_f=4, seed=29)
    for q, qd, V, Ad, g in random_frame_states(body.n_f, seed=9, count=4):
        M, Q = body.evaluate(q, np.concatenate([V, qd]), g)
        qdd_ref = np.linalg.solve(M[6:, 6:], Q[6:] - M[6:, :6] @ Ad)
        c = FFRBody.coefficients(V[:3], V[3:], Ad[:3], Ad[3:], g)
        # the linear form keeps the Γ terms to first order in q: the full equations' m_Rf* = S̄ + Γq
        # multiply Ad, which the linear form has exactly; agreement to round-off
        np.testing.assert_allclose(body.qdd_prescribed(c, q, qd), qdd_ref, rtol=1e-10,
                                   atol=1e-10 * np.abs(qdd_ref).max())


# ---------------------------------------------------------------------------- many states at once
def _damped(body):
    """The same invariants with material and external damping (β and γ both non-zero)."""
    from flexmb.description.spec import Damping
    return FFRBody(body.inv, Damping(external_ratio=0.02, internal_ratio=0.01))


@pytest.mark.parametrize("kind", ["first-order", "second-order", "damped", "damped-second-order", "rigid"])
def test_evaluate_batch_equals_evaluate(kind):
    """``evaluate_batch`` (the outputs' path: every sample at once) equals ``evaluate`` (the time loop's, one
    state) at 20 random states, with and without gravity and the elastic/damping forces: M̄ and Q to 1e-13 of
    their size (round-off: the same terms summed in another order)."""
    from flexmb.bodies.ffr import RigidBody
    if kind == "rigid":
        body = RigidBody(FFRInvariants.rigid(2.5, np.array([0.1, -0.02, 0.03]), np.diag([0.01, 0.02, 0.025])))
    else:
        body = (random_second_order_body()[0] if "second" in kind else random_body()[0])
        if "damped" in kind:
            body = _damped(body)
            assert body.beta > 0 and body.gamma > 0
    rng = np.random.default_rng(5)
    n = 20
    Q = rng.normal(size=(n, body.n_f)) * 0.05
    W = rng.normal(size=(n, 6 + body.n_f)) * np.r_[[1, 1, 1, 30, 20, 10], np.ones(body.n_f)]
    G = rng.normal(size=(n, 3)) * 9.81
    for g, forces in ((None, True), (G, True), (G, False)):
        Mb, Qb = body.evaluate_batch(Q, W, g, forces=forces)
        for k in range(n):
            M1, Q1 = body.evaluate(Q[k], W[k], None if g is None else g[k], forces=forces)
            np.testing.assert_allclose(Mb[k], M1, rtol=0, atol=1e-13 * np.abs(M1).max())
            np.testing.assert_allclose(Qb[k], Q1, rtol=0, atol=1e-13 * np.abs(Q1).max())


def test_damping_power_batch_equals_the_forces_power():
    """The damping forces' power of many states at once equals, per state, w·(Q_all − Q_conservative) + q̇ᵀ k q
    from the single-state ``evaluate`` (1e-13 of the largest term), and is <= 0 for material damping alone (the
    external damping also does work on the spin; only its sign-free value is checked there)."""
    from flexmb.description.spec import Damping
    base = random_body()[0]
    rng = np.random.default_rng(9)
    Q = rng.normal(size=(30, base.n_f)) * 0.05
    W = rng.normal(size=(30, 6 + base.n_f)) * np.r_[[1, 1, 1, 30, 20, 10], np.ones(base.n_f)]
    for damping in (Damping(external_ratio=0.02, internal_ratio=0.01), Damping(internal_ratio=0.03)):
        body = FFRBody(base.inv, damping)
        P = body.damping_power_batch(Q, W, chunk=7)               # several chunks
        for k in range(len(W)):
            Qa = body.evaluate(Q[k], W[k], None, forces=True)[1]
            Qc = body.evaluate(Q[k], W[k], None, forces=False)[1]
            terms = np.r_[W[k] * (Qa - Qc), W[k, 6:] * (body.inv.k_ff @ Q[k])]
            assert P[k] == pytest.approx(terms.sum(), abs=1e-13 * np.abs(terms).max())
        if not damping.external_ratio:
            assert np.all(P <= 1e-12 * np.abs(P).max())
    assert not np.any(base.damping_power_batch(Q, W))             # undamped: no power
