"""Exact propagation (``solver.method: exact``, picked by ``auto`` for linear time-invariant problems):
against the closed form of the whirling shaft to 1e-10, against the adaptive solution to the adaptive
tolerance, and ``auto`` never picks it for a time-varying or nonlinear problem."""
from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pytest

import flexmb
from builders import SEED_A, SEED_E, SEED_I, SEED_L, SEED_RHO, seed_scenario, shaft_body
from flexmb import cli
from flexmb.run.engine import simulate

REPO = Path(__file__).resolve().parents[1]
RPM = 2 * np.pi / 60


def _with_method(sc, method, rtol=None):
    sv = dataclasses.replace(sc.solver, method=method, rtol=rtol or sc.solver.rtol)
    return dataclasses.replace(sc, solver=sv)


@pytest.mark.parametrize("rpm", [2250, 25000])
def test_exact_propagation_equals_the_closed_form_whirl(rpm):
    """Constant spin, q(0) = q0 on y.1 and y.2 (eq. 42: ζ = q0[(ω_n+ω)e^{i(ω_n−ω)t} + (ω_n−ω)e^{−i(ω_n+ω)t}]/(2ω_n)),
    0.5 s: exact propagation to 1e-10 of the amplitude (round-off of 2500 matrix products; measured ~1e-12), the
    adaptive DOP853 at rtol 1e-11 only to about 1e-8 (its global error over 0.5 s)."""
    q0, omega = 0.25e-3, rpm * RPM
    sc = seed_scenario(spin=("speed", {"speed": omega}), body=shaft_body(axial=1, bending=2),
                       q0={"y.1": q0, "y.2": q0}, t_end=0.5, output_step=2e-4, rtol=1e-11)
    res = simulate(_with_method(sc, "auto"))
    assert res.extra["method"] == "exact" and res.rhs_evaluations == 0
    t, sh = res.time, res["shaft"]
    for k in (1, 2):
        wn = (k * np.pi / SEED_L) ** 2 * np.sqrt(SEED_E * SEED_I / (SEED_RHO * SEED_A))
        zeta = q0 * ((wn + omega) * np.exp(1j * (wn - omega) * t) + (wn - omega) * np.exp(-1j * (wn + omega) * t)) / (2 * wn)
        amp = q0 * max(1.0, omega / wn)
        np.testing.assert_allclose(sh.coordinate(f"y.{k}"), zeta.real, rtol=0, atol=1e-10 * amp)
        np.testing.assert_allclose(sh.coordinate(f"z.{k}"), zeta.imag, rtol=0, atol=1e-10 * amp)


def test_exact_equals_the_adaptive_solution_to_its_tolerance():
    """shaft_const_10000 (0.5 s): the adaptive DOP853 at rtol 1e-8 and 1e-11 differ from exact propagation by
    at most 2e-6 and 2e-9 of the amplitude (its error falls with its tolerance towards the exact one); the
    energy balance of the exact run holds to 1e-9 of the kinetic energy."""
    sc = flexmb.load(str(REPO / "scenarios" / "shaft_const_10000.yaml"))
    ex = simulate(_with_method(sc, "exact"))
    amp = np.abs(ex["shaft"].q_f).max()
    errs = []
    for rtol in (1e-8, 1e-11):
        ad = simulate(_with_method(sc, "dop853", rtol))
        errs.append(np.abs(ad["shaft"].q_f - ex["shaft"].q_f).max() / amp)
    assert errs[0] < 2e-6 and errs[1] < 2e-9 and errs[1] < errs[0]
    assert np.abs(ex.energy["balance_error"]).max() < 1e-9 * np.abs(ex.energy["kinetic"]).max()


@pytest.mark.parametrize("name,method", [
    ("shaft_const_2250", "exact"),             # constant spin, no forces: linear time-invariant
    ("shaft_ramp_2250", "dop853"),             # a ramp: time-varying
    ("shaft_base", "exact"),                   # harmonic base under a constant spin: exactly integrable forcing
    ("free_tube", "dop853"),                   # a free joint: nonlinear
    ("arm_link_closed", "dop853"),             # a constraint
    ("rotor_sommerfeld_pass", "dop853"),       # force elements and a motor
    ("kane_spinup", "dop853"),                 # spin-up: time-varying
], ids=lambda x: x if isinstance(x, str) else "")
def test_auto_picks_exact_only_for_linear_time_invariant_problems(name, method):
    sc = flexmb.load(str(REPO / "scenarios" / f"{name}.yaml"), overrides={"solver.t_end": "0.002 s",
                                                                          "solver.output_step": "1e-3 s"})
    res = simulate(sc)
    assert res.extra["method"] == method and res.summary()["method"] == method


def test_exact_asked_for_a_time_varying_problem_is_exit_2(tmp_path, capsys):
    code = cli.main(["run", str(REPO / "scenarios" / "shaft_ramp_2250.yaml"), "--set", "solver.method=exact",
                     "--out", str(tmp_path / "o"), "--quiet"])
    err = capsys.readouterr().err.strip()
    assert code == 2 and len(err.splitlines()) == 1
    assert "solver.method: exact needs a linear time-invariant problem" in err


def test_harmonic_base_forcing_is_propagated_exactly():
    """The main job (2250 rpm, base shaken at 1000 Hz): the forcing in the shaft frame is a sum of harmonics
    at ω_b ± Ω (identified and checked to 1e-11 of its size), carried by oscillator states in one
    time-invariant augmented system; exact propagation equals DOP853 at rtol 1e-11 to 1e-9 of the amplitude
    (measured 4.6e-11). A ramp under the same base is not exactly integrable: auto runs dop853."""
    sc = flexmb.load(str(REPO / "scenarios" / "shaft_base.yaml"), overrides={"solver.t_end": "0.1 s"})
    ex = simulate(sc)
    assert ex.extra["method"] == "exact"
    ad = simulate(_with_method(sc, "dop853", 1e-11))
    amp = np.abs(ad["shaft"].q_f).max()
    assert np.abs(ex["shaft"].q_f - ad["shaft"].q_f).max() < 1e-9 * amp
    ramp = flexmb.load(str(REPO / "scenarios" / "shaft_base.yaml"),
                       overrides={"solver.t_end": "0.01 s", "drivers.spin": "{ramp_exp: {final_speed: 2250 rpm, tau: 12 1/s}}"})
    assert simulate(ramp).extra["method"] == "dop853"
