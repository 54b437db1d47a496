"""The implicit generalized-α integrator: second-order convergence, numerical damping of unresolved
high frequencies controlled by ρ∞, agreement with the adaptive default, and its limits."""
from dataclasses import replace

import numpy as np
import pytest

from builders import SEED_A, SEED_E, SEED_I, SEED_L, SEED_RHO, free_scenario, seed_scenario, shaft_body
from flexmb.run.engine import simulate
from flexmb.errors import ModelError
from flexmb.description.spec import BodyInitial, SolverSpec

RPM = 2 * np.pi / 60
W_N = (np.pi / SEED_L) ** 2 * np.sqrt(SEED_E * SEED_I / (SEED_RHO * SEED_A))


def whirl_error(h, rho_inf=0.9):
    """Max error of y.1 against the closed form of eq. (42) at 2250 rpm over 0.05 s."""
    w, q0 = 2250 * RPM, 0.25e-3
    sc = seed_scenario(spin=("speed", {"speed": w}), body=shaft_body(axial=0, bending=1), q0={"y.1": q0},
                       t_end=0.05, output_step=1e-3)
    sc = replace(sc, solver=SolverSpec(0.05, 1e-3, 1e-12, None, "generalized_alpha", h, rho_inf))
    res = simulate(sc)
    t = res.time
    zeta = q0 * ((W_N + w) * np.exp(1j * (W_N - w) * t) + (W_N - w) * np.exp(-1j * (W_N + w) * t)) / (2 * W_N)
    return np.abs(res["shaft"].coordinate("y.1") - zeta.real).max()


def test_second_order_convergence():
    """Halving the step divides the error by 4: observed order 2.0 ± 0.1 (h ω = 0.1 .. 0.025 on the
    fastest whirl, the asymptotic range)."""
    hs = [2e-4, 1e-4, 5e-5]
    errs = [whirl_error(h) for h in hs]
    rates = np.log2(np.array(errs[:-1]) / np.array(errs[1:]))
    assert np.all(np.abs(rates - 2.0) < 0.1), (errs, rates)


@pytest.mark.parametrize("rho_inf", [0.0, 0.3, 0.6, 0.9, 1.0])
def test_spectral_radius_at_infinity_is_rho_inf(rho_inf):
    """Measured, not restated: the integrator's own step applied to q̈ = −ω²q is a linear map of
    (q, h v, h² a); its 3 x 3 amplification matrix, built column by column from unit states, must have
    the characteristic polynomial (λ + ρ∞)³ when every frequency is unresolved (Chung & Hulbert 1993:
    principal and spurious roots all at −ρ∞ for h ω → ∞). At h ω = 1e4 the coefficients differ from the
    limit by O(1/(h ω)²) (measured 1.6e-7 at most; tolerance 1e-6; at larger h ω the Newton solve on
    an iteration matrix of size (h ω)² loses the digits instead); the roots of a triple root are far
    more sensitive (cube root of the perturbation), so the coefficients are compared."""
    from flexmb.solve.genalpha import Stepper
    w, h = 1.0, 1e4
    st = Stepper(lambda t, y: np.array([-w * w * y[0]]), 1, rho_inf, tol=1e-15)
    A = np.empty((3, 3))
    for j, (q, v, a) in enumerate(np.eye(3)):
        q1, v1, _, a1 = st.step(h, h, np.array([q]), np.array([v / h]), np.array([-w * w * q]),
                                np.array([a / h ** 2]))
        A[:, j] = [q1[0], h * v1[0], h * h * a1[0]]
    np.testing.assert_allclose(np.poly(A), np.poly([-rho_inf] * 3), atol=1e-6)


def test_resolved_frequencies_keep_their_amplitude():
    """The other end: at h ω = 1e-2 the principal eigenvalues of the same matrix have modulus 1 to
    O((h ω)³) and phase h ω to O((h ω)³) (second order: the relative period error is O((h ω)²))."""
    from flexmb.solve.genalpha import Stepper
    w, h = 1.0, 1e-2
    st = Stepper(lambda t, y: np.array([-w * w * y[0]]), 1, 0.6, tol=1e-15)
    A = np.empty((3, 3))
    for j, (q, v, a) in enumerate(np.eye(3)):
        q1, v1, _, a1 = st.step(h, h, np.array([q]), np.array([v / h]), np.array([-w * w * q]),
                                np.array([a / h ** 2]))
        A[:, j] = [q1[0], h * v1[0], h * h * a1[0]]
    lam = np.linalg.eigvals(A)
    principal = lam[np.argsort(-np.abs(lam))[:2]]
    assert np.all(np.abs(np.abs(principal) - 1.0) < 1e-5)
    assert np.all(np.abs(np.abs(np.angle(principal)) - w * h) < 1e-5)


def _osc(w):
    return lambda t, y: np.array([y[1], -w * w * y[0]])


def test_unresolved_axial_mode_is_damped_and_resolved_mode_kept():
    """Step 1e-4 s: the axial mode (16 289 rad/s, h ω = 1.6) is unresolved and its amplitude decays
    (ρ∞ = 0.5); the resolved bending mode (h ω ≈ 0.03) keeps its amplitude to 0.1 %."""
    sc = seed_scenario(spin=("speed", {"speed": 0.0}), body=shaft_body(axial=1, bending=1, directions=("y",)))
    sc = replace(sc, initial_bodies={"shaft": BodyInitial({"axial.1": 1e-5, "y.1": 1e-4})},
                 solver=SolverSpec(0.05, 1e-4, 1e-12, None, "generalized_alpha", 1e-4, 0.5))
    res = simulate(sc)
    ax = np.abs(res["shaft"].coordinate("axial.1"))
    assert ax[-50:].max() < 1e-3 * 1e-5            # decayed by > 1000x in 0.05 s
    y = res["shaft"].coordinate("y.1")
    assert abs(np.abs(y[-200:]).max() / 1e-4 - 1.0) < 1e-3


def test_agrees_with_dop853_on_the_main_job():
    sc = seed_scenario(spin=("speed", {"speed": 2250 * RPM}),
                       base=("harmonic", {"amplitude": 1.27e-5, "frequency": 1000.0}),
                       body=shaft_body(axial=1, bending=2), q0={"y.1": 2.5e-4, "y.2": 2.5e-4},
                       t_end=0.02, output_step=1e-4, rtol=1e-11)
    ref = simulate(sc)["shaft"].q_f
    ga = simulate(replace(sc, solver=SolverSpec(0.02, 1e-4, 1e-12, None, "generalized_alpha", 2.5e-6, 1.0)))
    # second order at h = 2.5e-6 s: h ω = 0.016 on the 1000 Hz forcing, relative error ~1e-4
    assert np.abs(ga["shaft"].q_f - ref).max() < 2e-4 * np.abs(ref).max()


def test_free_flyer_is_refused():
    sc = free_scenario(shaft_body(name="beam", boundary="free-free"))
    sc = replace(sc, solver=SolverSpec(0.01, 1e-3, 1e-9, None, "generalized_alpha", 1e-4, 0.9))
    with pytest.raises(ModelError, match="generalized_alpha"):
        simulate(sc)
