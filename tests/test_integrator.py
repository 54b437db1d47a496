"""The time integrator: accuracy follows the tolerance; a non-finite state stops the run and keeps
what was computed; output times are exact (dense output)."""
import numpy as np

from flexmb.solve.integrate import as_problem, integrate


def _oscillator(w):
    return lambda t, y: np.array([y[1], -w * w * y[0]])


def test_error_follows_tolerance():
    """Harmonic oscillator over 50 periods: the global error falls with rtol. An adaptive 8th-order
    method with local error ~ rtol gives a global error roughly proportional to rtol; we require each
    100-fold tightening to gain at least 20x (a first-order error control would be caught by this)."""
    w = 100.0
    t = np.linspace(0.0, 50 * 2 * np.pi / w, 401)
    errs = []
    for rtol in (1e-5, 1e-7, 1e-9, 1e-11):
        res = integrate(as_problem(_oscillator(w), [1.0, 0.0]), t, rtol=rtol, atol=rtol * 1e-3)
        assert res.status == "complete"
        errs.append(np.abs(res.y[:, 0] - np.cos(w * t)).max())
    errs = np.array(errs)
    assert np.all(errs[:-1] / errs[1:] > 20), errs
    assert errs[-1] < 1e-9


def test_output_times_are_exact_and_complete():
    w = 7.0
    t = np.array([0.0, 0.1, 0.25, 0.2500001, 1.0])
    res = integrate(as_problem(_oscillator(w), [1.0, 0.0]), t, rtol=1e-12, atol=1e-14)
    np.testing.assert_array_equal(res.t, t)
    np.testing.assert_allclose(res.y[:, 0], np.cos(w * t), atol=1e-11)


def test_blow_up_stops_with_time_and_keeps_history():
    """ẏ = y² from y(0) = 1 blows up at t = 1: status 'failed', t_fail close to 1, the history before
    it kept and correct (y = 1/(1 − t))."""
    t = np.linspace(0.0, 2.0, 201)
    res = integrate(as_problem(lambda t, y: y * y, [1.0]), t, rtol=1e-10, atol=1e-12)
    assert res.status == "failed"
    assert abs(res.t_fail - 1.0) < 1e-6
    assert res.t[-1] <= 1.0 and len(res.t) >= 100          # nothing reported past the blow-up
    ok = res.t < 0.995                                     # away from the singularity
    np.testing.assert_allclose(res.y[ok, 0], 1.0 / (1.0 - res.t[ok]), rtol=1e-7)


def test_lean_prescribed_rhs_equals_the_plain_one():
    """The closure ``rhs_prescribed_lean`` (the time loop of prescribed models without force elements) equals
    ``rhs_prescribed`` to round-off at random states and times: a run-up, gravity, body points (virtual joints),
    a classical body (its frame-motion check kept: a tilting frame is refused the same way), a shaken base."""
    from pathlib import Path

    import pytest

    import flexmb
    from flexmb.model.dynamics import make_data, rhs, rhs_prescribed, rhs_prescribed_lean
    from flexmb.run.engine import preflight
    from flexmb.errors import ModelError
    repo = Path(__file__).resolve().parents[1]
    rng = np.random.default_rng(3)
    for name in ("shaft_ramp_2250.yaml", "hanging_rod.yaml", "shaft_base.yaml", "campbell_classical.yaml",
                 "kane_spinup.yaml"):
        model = preflight(flexmb.load(str(repo / "scenarios" / name)))[0]
        plain = make_data(model)
        lean = rhs_prescribed_lean(model, make_data(model))
        assert rhs(model).__qualname__.startswith("rhs_prescribed_lean"), name     # the one the runs use
        for _ in range(20):
            y = rng.normal(size=2 * model.n_f) * 1e-3
            t = float(rng.uniform(0.0, 0.5))
            a, b = rhs_prescribed(model, plain, t, y), lean(t, y)
            # the same operations but the coefficient vector's product taken at once: round-off of a sum of
            # terms as large as the largest entry
            np.testing.assert_allclose(b, a, rtol=0, atol=1e-13 * np.abs(a).max(), err_msg=name)
    tilted = preflight(flexmb.load(str(repo / "scenarios" / "campbell_classical.yaml")))[0]
    tilted.skeleton.model.frames[tilted.bodies[0].frame].placement.rotation = np.array(
        [[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]])     # its spin axis turned to the body's y axis
    with pytest.raises(ModelError, match="rotate about its x axis only"):
        rhs_prescribed_lean(tilted, make_data(tilted))(0.0, np.zeros(2 * tilted.n_f))
