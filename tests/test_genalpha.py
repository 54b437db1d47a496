"""The implicit generalized-α integrator: second-order convergence, numerical damping of unresolved
high frequencies controlled by ρ∞, agreement with the adaptive default, and its limits."""
from dataclasses import replace

import numpy as np
import pytest

from builders import SEED_A, SEED_E, SEED_I, SEED_L, SEED_RHO, free_scenario, seed_scenario, shaft_body
from flexmb.engine import simulate
from flexmb.errors import ModelError
from flexmb.scenario.spec import BodyInitial, SolverSpec
from flexmb.solve.genalpha import coefficients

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


def test_parameters_chung_hulbert():
    """ρ∞ = 1 gives the trapezoidal rule (α_m = α_f = ½, γ = ½, β = ¼); second-order condition
    γ = ½ − α_m + α_f holds for every ρ∞."""
    np.testing.assert_allclose(coefficients(1.0), (0.5, 0.5, 0.5, 0.25))
    for r in (0.0, 0.3, 0.8):
        am, af, g, b = coefficients(r)
        assert abs(g - (0.5 - am + af)) < 1e-15 and abs(b - 0.25 * (g + 0.5) ** 2) < 1e-15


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
