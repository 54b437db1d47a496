"""The energy balance's quadrature (``flexmb.run.measure``): the cumulative Simpson rule over the output
samples and its Richardson estimate, which the run reports beside the balance error."""
from __future__ import annotations

import numpy as np
import pytest

from flexmb.run.measure import cumulative, quadrature_error
from flexmb.results.data import Results


@pytest.mark.parametrize("per_period", [5, 10, 40])
def test_richardson_estimate_matches_the_true_error(per_period):
    """p = sin(ωt) sampled per_period times a period: the estimate is within a factor 2 of the true
    largest error of the cumulative integral (1 − cos ωt)/ω (Richardson assumes the h⁴ regime; at 5
    samples a period it is at its edge, hence the factor)."""
    w = 2 * np.pi * 1000.0
    t = np.linspace(0.0, 0.02, 20 * per_period + 1)
    p = np.sin(w * t)
    true = np.abs(cumulative(t, p) - (1 - np.cos(w * t)) / w).max()
    est = quadrature_error(t, p)
    assert 0.5 * true < est < 2.0 * true, (true, est)


def test_error_falls_as_the_fourth_power_of_the_step():
    w = 2 * np.pi * 1000.0
    errs = []
    for n in (400, 800, 1600):
        t = np.linspace(0.0, 0.02, n + 1)
        errs.append(np.abs(cumulative(t, np.sin(w * t)) - (1 - np.cos(w * t)) / w).max())
    rates = np.log2(np.array(errs[:-1]) / np.array(errs[1:]))
    assert np.all(rates > 3.5), rates


def test_summary_reports_the_largest_balance_error():
    t = np.linspace(0, 1, 11)
    be = np.sin(7 * t) * 1e-6
    E = {k: np.zeros_like(t) for k in ("kinetic", "strain", "gravity", "springs", "work", "dissipated")}
    E["kinetic"] = 2.0 + 0 * t
    E["balance_error"] = be
    res = Results(name="x", time=t, bodies={}, joints={}, energy=E, extra={"energy_quadrature_error": 5e-7})
    s = res.energy_summary()
    assert s["balance_error_max"] == pytest.approx(np.abs(be).max())
    assert s["balance_error_max_relative"] == pytest.approx(np.abs(be).max() / 2.0)
    assert s["quadrature_error_max"] == 5e-7 and s["balance_error"] == be[-1]
