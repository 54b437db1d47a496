"""Linearisation about steady spin against closed forms, the classical model, damping theory and a
time simulation of the same scenario."""
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
from scipy.optimize import brentq

import flexmb
from builders import SEED_A, SEED_E, SEED_I, SEED_L, SEED_RHO, Sim, seed_scenario, shaft_body
from flexmb.run.engine import simulate
from flexmb.errors import ModelError
from flexmb.analysis.modes import Linearizer, modes
from flexmb.description.spec import BodyInitial, Damping, Formulation, PointMass, SolverSpec

REPO = Path(__file__).resolve().parents[1]

RPM = 2 * np.pi / 60
SPEEDS = np.array([0.0, 1000, 2250, 2443, 5000, 9773, 10000, 25000]) * RPM


def omega_n(k):
    """Pinned-pinned Euler-Bernoulli: ω_n,k = (kπ/ℓ)² sqrt(EI/(ρA))."""
    return (k * np.pi / SEED_L) ** 2 * np.sqrt(SEED_E * SEED_I / (SEED_RHO * SEED_A))


def scen(n=3, **kw):
    body = kw.pop("body", None) or shaft_body(axial=0, bending=n, **kw)
    return seed_scenario(spin=("speed", {"speed": 100.0}), body=body)


def test_body_frame_whirl_is_omega_n_minus_plus_omega_for_every_mode():
    """Euler-Bernoulli, pinned-pinned, Coriolis kept: body-frame roots |ω_n,k ∓ ω| for every k."""
    n = 4
    camp = modes(scen(n), SPEEDS, "body")
    for i, w in enumerate(SPEEDS):
        ref = np.sort([abs(omega_n(k) - w) for k in range(1, n + 1)] + [omega_n(k) + w for k in range(1, n + 1)])
        # the modes decouple per k and the matrices are exact to round-off: 1e-9 relative to ω_n,4
        np.testing.assert_allclose(camp.frequencies[i], ref, rtol=0, atol=1e-9 * omega_n(n))
        np.testing.assert_allclose(camp.growth_rates[i], 0.0, atol=1e-9 * omega_n(n))


def test_inertial_frame_frequencies_are_independent_of_speed():
    n = 3
    camp = modes(scen(n), SPEEDS, "inertial")
    ref = np.sort(np.repeat([omega_n(k) for k in range(1, n + 1)], 2))
    for i in range(len(SPEEDS)):
        np.testing.assert_allclose(camp.frequencies[i], ref, rtol=1e-10)
        labels = sorted(camp.whirl[i])
        assert labels == ["backward"] * n + ["forward"] * n
    # critical speeds (1x line crosses a forward branch) are the ω_n,k within the swept range
    expect = [omega_n(k) for k in range(1, n + 1) if omega_n(k) < SPEEDS.max()]   # 2443, 9773, 21990 rpm
    np.testing.assert_allclose(camp.critical_speeds, expect, rtol=1e-8)


def test_single_plane_divergence_and_coupled_stability():
    """Without the out-of-plane bending (no Coriolis coupling): growth rate sqrt(ω² − ω_n²) above ω_n
    and zero below (section 8.1); with both planes no positive growth rate at any speed."""
    speeds = np.linspace(0, 25000, 101) * RPM
    single = modes(scen(2, directions=("y",)), speeds, "body")
    for i, w in enumerate(speeds):
        g = np.nanmax(single.growth_rates[i])
        expect = max(np.sqrt(max(w**2 - omega_n(k) ** 2, 0.0)) for k in (1, 2))
        assert abs(g - expect) < 1e-8 * omega_n(2), (w, g, expect)
    coupled = modes(scen(2), speeds, "body")
    assert np.nanmax(coupled.growth_rates) < 1e-9 * omega_n(2)


def rayleigh_whirl(k, Omega):
    """Closed-form Rayleigh whirl speeds of a pinned shaft, mode k (inertial frame):
    (ρA + ρIκ²) w² ∓ 2ρIκ²Ω w − EIκ⁴ = 0, κ = kπ/ℓ; returns (forward, backward) > 0."""
    kap = k * np.pi / SEED_L
    a, b, c = SEED_RHO * SEED_A + SEED_RHO * SEED_I * kap**2, 2 * SEED_RHO * SEED_I * kap**2 * Omega, SEED_E * SEED_I * kap**4
    fw = (b + np.sqrt(b * b + 4 * a * c)) / (2 * a)
    bw = (-b + np.sqrt(b * b + 4 * a * c)) / (2 * a)
    return fw, bw


def test_consistent_rotary_inertia_equals_rayleigh_and_classical():
    n = 3
    speeds = np.array([0.0, 2250.0, 10000.0, 25000.0]) * RPM
    cons = modes(scen(n, rotary="consistent"), speeds, "inertial")
    body_cl = replace(shaft_body(axial=0, bending=n, rotary="consistent"), formulation=Formulation.CLASSICAL)
    clas = modes(scen(body=body_cl), speeds, "inertial")
    for i, w in enumerate(speeds):
        ref = np.sort(np.concatenate([rayleigh_whirl(k, w) for k in range(1, n + 1)]))
        # sine modes diagonalise the Rayleigh beam exactly: round-off, 1e-9 relative
        np.testing.assert_allclose(cons.frequencies[i], ref, rtol=1e-9)
        np.testing.assert_allclose(clas.frequencies[i], ref, rtol=1e-9)
    # forward whirl speeds rise with the speed (gyroscopic stiffening), backward ones fall
    fw1 = [rayleigh_whirl(1, w)[0] for w in speeds]
    assert np.all(np.diff(fw1) > 0)


def test_linear_rotary_inertia_differs_by_exactly_the_dropped_term():
    """K_linear − K_consistent = −ω² M_r (the centrifugal stiffening ρIω²ψ² that a linear S_t drops);
    M and C equal. On the first whirl speed at 25000 rpm this is a ≈1.3 % softening."""
    n = 2
    lin_l = Linearizer(scen(n, rotary="linear"))
    lin_c = Linearizer(scen(n, rotary="consistent"))
    kap = np.arange(1, n + 1) * np.pi / SEED_L
    Mr = np.diag(np.tile(SEED_RHO * SEED_I * kap**2 * SEED_L / 2, 2))
    for w in (0.0, 5000 * RPM, 25000 * RPM):
        a, b = lin_l.linear_model(w), lin_c.linear_model(w)
        np.testing.assert_allclose(a.M, b.M, rtol=1e-12, atol=1e-15)
        np.testing.assert_allclose(a.C, b.C, rtol=1e-12, atol=1e-12)
        np.testing.assert_allclose(a.K - b.K, -w**2 * Mr, rtol=1e-9, atol=1e-9 * np.abs(b.K).max())
    w = 25000 * RPM
    f_lin = modes(scen(1, rotary="linear"), [w], "inertial").frequencies[0]
    f_con = modes(scen(1, rotary="consistent"), [w], "inertial").frequencies[0]
    soft = 1 - f_lin / f_con
    assert 0.010 < soft.max() < 0.016, soft


def test_classical_matrices_equal_consistent_multibody_at_constant_speed():
    """At constant spin the body-frame classical model (eq. 5 transformed) and the consistent FFR body
    have the same M, C, K (the FFR body adds only what the classical derivation lacks: α terms)."""
    body = shaft_body(axial=1, bending=3, rotary="consistent")
    a = Linearizer(scen(body=body)).linear_model(12000 * RPM)
    b = Linearizer(scen(body=replace(body, formulation=Formulation.CLASSICAL))).linear_model(12000 * RPM)
    for X, Y in ((a.M, b.M), (a.C, b.C), (a.K, b.K)):
        np.testing.assert_allclose(X, Y, rtol=0, atol=1e-10 * np.abs(Y).max())


def test_damping_instability_onset_closed_form():
    """Stationary (external) viscous damping c_e and rotating (internal) damping c_i on a mode of
    natural frequency ω_n: instability above Ω = ω_n (1 + c_e/c_i) (Crandall, "The physical nature of
    rotor instability mechanisms", ASME 1983; Genta, "Dynamics of Rotating Systems", Springer 2005,
    sec. 'rotating damping'). With flexmb's definitions c_e = 2ζ_e ω_1 m and c_i = 2ζ_i k/ω_1, for the
    first mode c_e/c_i = ζ_e/ζ_i. Found here by root-finding on the largest growth rate."""
    ze, zi = 0.01, 0.04
    body = replace(shaft_body(axial=1, bending=2), damping=Damping(ze, zi))
    lin = Linearizer(scen(body=body))

    def growth(w):
        return np.linalg.eigvals(lin.linear_model(w).state_matrix()).real.max()

    assert growth(0.5 * omega_n(1)) < 0 and growth(2.0 * omega_n(1)) > 0
    onset = brentq(growth, 0.5 * omega_n(1), 2.0 * omega_n(1), xtol=1e-10)
    # the first natural frequency of this body is the first bending mode (the axial one is higher)
    np.testing.assert_allclose(onset, omega_n(1) * (1 + ze / zi), rtol=1e-8)
    # internal damping alone: onset at the first critical speed; external alone: always stable
    lin_i = Linearizer(scen(body=replace(body, damping=Damping(0.0, zi))))
    g = [np.linalg.eigvals(lin_i.linear_model(f * omega_n(1)).state_matrix()).real.max() for f in (0.99, 1.01)]
    assert g[0] < 0 < g[1]
    camp = modes(scen(body=replace(body, damping=Damping(ze, 0.0))), np.linspace(0, 25000, 26) * RPM, "body")
    assert np.nanmax(camp.growth_rates) < 0


def test_eccentric_mass_forcing_eqs_24_30():
    """A point mass m_p at (x_p, e_y, e_z) makes the equations non-homogeneous: the right side is
    Ī_θ1ᵀα − S_ω0 (eq. 31) with S_ω0 = −ω² ∫ρ[y S_2ᵀ + z S_3ᵀ] (24) and Ī_θ1ᵀα = α∫ρ(z S_2ᵀ − y S_3ᵀ) (30)."""
    mp, xp, ey, ez = 0.05, 0.3, 0.004, -0.002
    body = replace(shaft_body(axial=1, bending=2), point_masses=(PointMass(mp, np.array([xp, ey, ez])),))
    V, tau = 8000 * RPM, 12.0
    sc = seed_scenario(spin=("ramp_exp", {"final_speed": V, "tau": tau}), body=body)
    system = Sim(sc)
    names = system.flex.names
    m_ff = system.flex.dyn.m_ff
    for t in (0.01, 0.1):
        w, al = V * (1 - np.exp(-tau * t)), V * tau * np.exp(-tau * t)
        f0 = m_ff @ system.rhs(t, np.zeros(2 * system.n_f))[system.n_f:]
        ref = np.zeros(len(names))
        for i, nm in enumerate(names):
            d, k = nm.split(".")
            phi = np.sin(int(k) * np.pi * xp / SEED_L)
            if d == "y":
                ref[i] = w**2 * mp * ey * phi + al * mp * ez * phi
            elif d == "z":
                ref[i] = w**2 * mp * ez * phi - al * mp * ey * phi
        np.testing.assert_allclose(f0, ref, rtol=0, atol=1e-10 * np.abs(ref).max())


def test_modes_agree_with_time_simulation():
    """Eigenvalues from `modes` equal those read from a time simulation of the same scenario: the
    sampled state of a linear time-invariant system obeys y_{k+1} = Φ y_k, Φ = exp(A h); Φ is fitted
    to the simulated trajectory by least squares and s = log(eig Φ)/h (exact for noise-free data)."""
    w = 10000 * RPM
    body = replace(shaft_body(axial=0, bending=2), damping=Damping(0.002, 0.004))
    rng = np.random.default_rng(5)
    sc = seed_scenario(spin=("speed", {"speed": w}), body=body, t_end=0.02, output_step=5e-5, rtol=1e-12)
    names = ("y.1", "y.2", "z.1", "z.2")
    sc = replace(sc, initial_bodies={"shaft": BodyInitial(dict(zip(names, rng.normal(size=4) * 1e-4)),
                                                          dict(zip(names, rng.normal(size=4) * 0.05)))},
                 solver=SolverSpec(0.02, 5e-5, 1e-12, 1e-18))
    res = simulate(sc)
    Y = np.hstack([res["shaft"].q_f, res["shaft"].q_f_dot])
    Phi = np.linalg.lstsq(Y[:-1], Y[1:], rcond=None)[0].T
    s_sim = np.log(np.linalg.eigvals(Phi).astype(complex)) / 5e-5
    s_lin = np.linalg.eigvals(Linearizer(sc).linear_model(w).state_matrix())
    key = lambda z: (round(z.imag, 3), z.real)  # noqa: E731
    s_sim, s_lin = sorted(s_sim, key=key), sorted(s_lin, key=key)
    # rtol 1e-12 integration: the fitted eigenvalues agree to ~1e-6 of the largest frequency
    np.testing.assert_allclose(np.array(s_sim), np.array(s_lin), rtol=0, atol=1e-6 * np.abs(s_lin).max())


def test_modes_refuses_free_joints_and_asymmetric_inertial_frame():
    from builders import free_scenario
    with pytest.raises(ModelError, match="prescribed reference motion"):
        modes(free_scenario(shaft_body(name="beam", boundary="free-free")), [0.0])
    with pytest.raises(ModelError, match="axisymmetric"):
        modes(scen(2, directions=("y",)), [0.0, 100.0], "inertial")


def test_off_axis_section_forcing():
    """A circular section whose centroid is at (e, 0) off the x axis: ∫ρ y S_2ᵀ dV = ρA e ∫φ_k dx, so the
    right side of eq. (31) is ω² ρA e ∫φ_k on y.k and −α ρA e ∫φ_k on z.k (eqs. 24, 30)."""
    from flexmb.description.spec import Section
    e = 0.003
    body = shaft_body(axial=0, bending=3)
    body = replace(body, geometry=replace(body.geometry, section=Section("circle", 0.02, 0.0, (e, 0.0))))
    V, tau = 6000 * RPM, 12.0
    system = Sim(seed_scenario(spin=("ramp_exp", {"final_speed": V, "tau": tau}), body=body))
    names = system.flex.names
    m_ff = system.flex.dyn.m_ff
    t = 0.05
    w, al = V * (1 - np.exp(-tau * t)), V * tau * np.exp(-tau * t)
    f0 = m_ff @ system.rhs(t, np.zeros(2 * system.n_f))[system.n_f:]
    ref = np.zeros(len(names))
    for i, nm in enumerate(names):
        d, k = nm.split(".")
        int_phi = SEED_L * (1 - np.cos(int(k) * np.pi)) / (int(k) * np.pi)
        ref[i] = (w**2 if d == "y" else -al) * SEED_RHO * SEED_A * e * int_phi
    np.testing.assert_allclose(f0, ref, rtol=0, atol=1e-10 * np.abs(ref).max())


@pytest.mark.parametrize("name", ["campbell_seed", "campbell_rotary_consistent", "shaft_internal_damping",
                                  "campbell_rotary_linear"])
def test_complex_whirl_coordinate_equals_the_general_eigenproblem(name):
    """Axisymmetric rotors are solved in ζ = q_y + i q_z (half the size, no eigenvectors: the whirl sense is
    the sign of Im s); the frequencies, growth rates and forward/backward labels equal the general
    eigenproblem's (eigenvectors for the sense) at every speed but 0 (where the pairs are degenerate and
    ``modes`` takes the senses from a tiny speed either way), to 1e-9 relative. A rotor that is not
    axisymmetric (one bending plane) keeps the general path."""
    from flexmb.analysis.modes import Linearizer
    lin = Linearizer(flexmb.load(str(REPO / "scenarios" / f"{name}.yaml")))
    assert lin._complex_split() is not None
    for w in (50.0, 300.0, 1000.0, 2500.0):
        rows = []
        for structured in (True, False):
            s, sig, bend, kinds, _ = lin.eigen(w, labels=True, structured=structured)
            keep = s.imag >= -1e-9 * max(1.0, np.abs(s).max())
            o = np.lexsort((s.real[keep], np.abs(s.imag[keep])))
            rows.append((s[keep][o], sig[keep][o], kinds[keep][o]))
        (sa, ga, ka), (sb, gb, kb) = rows
        np.testing.assert_allclose(sa, sb, rtol=1e-9, atol=1e-9 * np.abs(sb).max())
        assert (ga == gb).all() and (ka == kb).all()
    single = Linearizer(flexmb.load(str(REPO / "scenarios" / "campbell_single_plane.yaml")))
    assert single._complex_split() is None


@pytest.mark.parametrize("name, hermitian", [("campbell_seed.yaml", True), ("rotor_two_disks.yaml", True),
                                             ("shaft_internal_damping.yaml", False)])
def test_undamped_gyroscopic_campbell_by_the_hermitian_pencil(name, hermitian):
    """An undamped axisymmetric rotor's whirl block (M, K Hermitian, C skew-Hermitian) is solved as the
    Hermitian-definite pencil of its non-rotating form (``Linearizer._gyroscopic_eigvals``: eigvalsh in place of
    eigvals): over 0-3000 rad/s its frequencies equal the general path's to 1e-10 relative (measured 7e-13), its
    growth rates are zero (the general path's are round-off, up to 1e-10 1/s), the whirl senses (at speed) and
    critical speeds the same; a damped rotor keeps the general path (its block is not skew-Hermitian)."""
    from pathlib import Path

    import flexmb
    from flexmb.analysis.modes import Linearizer
    sc = flexmb.load(Path(__file__).resolve().parents[1] / "scenarios" / name)
    assert (Linearizer(sc)._gyro is not None) is hermitian
    speeds = np.linspace(0.0, 3000.0, 41)
    a = flexmb.modes(sc, speeds=speeds, frame="inertial")
    orig = Linearizer._gyroscopic_block
    try:
        Linearizer._gyroscopic_block = lambda self: None
        b = flexmb.modes(sc, speeds=speeds, frame="inertial")
    finally:
        Linearizer._gyroscopic_block = orig
    fa, fb = np.asarray(a.frequencies), np.asarray(b.frequencies)
    assert np.abs(fa - fb).max() <= 1e-10 * np.abs(fb).max()
    assert np.abs(np.asarray(a.growth_rates) - np.asarray(b.growth_rates)).max() <= 1e-9
    if hermitian:
        lat = np.asarray(a.kinds[0]) == "lateral"
        assert np.abs(np.asarray(a.growth_rates)[:, lat]).max() == 0.0
    def labelled(c):                      # (frequency, whirl) per speed, in an order that degenerate pairs share
        top = float(np.abs(np.asarray(c.frequencies)).max())
        return [sorted(zip(np.round(np.asarray(f) / top, 9), w)) for f, w in zip(c.frequencies, c.whirl)]

    assert labelled(a)[1:] == labelled(b)[1:]           # (at rest forward and backward coincide)
    np.testing.assert_allclose(a.critical_speeds, b.critical_speeds, rtol=1e-9)


@pytest.mark.parametrize("name, frame", [("campbell_seed.yaml", "body"), ("campbell_seed.yaml", "inertial"),
                                         ("rotor_two_disks.yaml", "inertial"), ("campbell_rotary_consistent.yaml",
                                                                                 "inertial")])
def test_batched_campbell_rows_equal_the_per_speed_rows(name, frame, monkeypatch):
    """The rows of every speed at once (``Linearizer.rows``, an axisymmetric rotor's complex whirl block) and the
    critical speeds' grid from the same batch equal the per-speed ``_row`` / ``eigen`` path bit for bit: frequencies, growth rates, whirl labels (at rest from the tiny
    speed), kinds, planes and critical speeds."""
    import flexmb
    from flexmb.analysis import modes as linear
    sc = flexmb.load(str(REPO / "scenarios" / name))
    speeds = np.concatenate([[0.0], np.linspace(50.0, 3000.0, 37)])
    used, rows = [], linear.Linearizer.rows
    monkeypatch.setattr(linear.Linearizer, "rows", lambda self, s, f: used.append(rows(self, s, f)) or used[-1])
    fast = linear.modes(sc, speeds, frame)
    assert used and used[0] is not None                         # the batched rows were the ones used
    monkeypatch.setattr(linear.Linearizer, "rows", lambda self, speeds, frame: None)
    monkeypatch.setattr(linear.Linearizer, "eigen_batch", lambda self, speeds: None)   # critical speeds too
    plain = linear.modes(sc, speeds, frame)
    np.testing.assert_array_equal(fast.frequencies, plain.frequencies)
    np.testing.assert_array_equal(fast.growth_rates, plain.growth_rates)
    assert fast.whirl.tolist() == plain.whirl.tolist()
    assert fast.kinds.tolist() == plain.kinds.tolist() and fast.planes.tolist() == plain.planes.tolist()
    assert fast.critical_speeds == plain.critical_speeds and fast.notes == plain.notes
