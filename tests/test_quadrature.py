"""Quadrature rules: exactness against closed forms.

Along the length the rule must integrate products of two modes of wavenumber up to
``max_wavenumber`` to round-off; across the section polynomials in (y, z) up to degree 4.
"""
from __future__ import annotations

import math

import numpy as np
import pytest

from flexmb.errors import ModelError
from flexmb.numerics.quadrature import OMEGA_SEGMENT, POINTS_PER_SEGMENT, line_rule, section_rule, volume_rule
from flexmb.description.spec import Geometry, Section

CIRCLE = Section("circle", 0.04)
ANNULUS = Section("annulus", 0.05, 0.03)


def _monomial_closed_form(a: int, b: int, r_i: float, r_o: float) -> float:
    """int y^a z^b dA over r_i <= r <= r_o: (r_o^(d+2) - r_i^(d+2)) / (d + 2) times
    int cos^a sin^b dtheta = 2 G((a+1)/2) G((b+1)/2) / G((a+b+2)/2) (a, b even; else 0)."""
    if a % 2 or b % 2:
        return 0.0
    d = a + b
    ang = 2.0 * math.gamma((a + 1) / 2) * math.gamma((b + 1) / 2) / math.gamma((d + 2) / 2)
    return (r_o ** (d + 2) - r_i ** (d + 2)) / (d + 2) * ang


def test_line_rule_size_and_weights():
    """20 Gauss points per segment, n_seg = ceil(kappa l / 10); weights sum to l."""
    length, kappa = 2.5, 40 * math.pi / 2.5
    x, w = line_rule(length, kappa)
    n_seg = math.ceil(kappa * length / OMEGA_SEGMENT)
    assert n_seg == 13 and x.shape == w.shape == (POINTS_PER_SEGMENT * n_seg,)
    assert np.all(np.diff(x) > 0) and 0.0 < x[0] and x[-1] < length
    # sum of positive weights: a few ulps of the length
    assert abs(w.sum() - length) <= 1e-14 * length
    assert line_rule(length, 0.0)[0].size == POINTS_PER_SEGMENT


@pytest.mark.parametrize("length", [1.0, 2.5, 0.3])
def test_line_rule_sine_products(length):
    """int_0^l sin(a pi x / l) sin(b pi x / l) dx = l/2 delta_ab for a, b <= 40.

    Tolerance 1e-14 relative to l/2: the rule's truncation error is < 1e-18 (module
    docstring); what remains is the rounding of the phases n pi x / l (up to 40 pi) and of the
    260-term sums (measured 3.7e-15 at l = 1)."""
    n = np.arange(1, 41)
    x, w = line_rule(length, 40 * math.pi / length)
    s = np.sin(np.outer(x, n) * math.pi / length)
    gram = (s * w[:, None]).T @ s
    assert np.abs(gram - 0.5 * length * np.eye(40)).max() <= 1e-14 * 0.5 * length


@pytest.mark.parametrize("kappa_l", [0.5, 7.0, 40 * math.pi, 400.0])
def test_line_rule_at_its_limit(kappa_l):
    """Integrands of wavenumber exactly 2 kappa (the worst product of two modes):
    int cos(2 k x) = sin(2 k l) / (2 k); int exp(-2 k x) = (1 - exp(-2 k l)) / (2 k);
    int x cos(2 k x) (a polynomial factor, as in first moments of inertia).
    Tolerance 1e-14 relative to l (the size of |integrand| times the length)."""
    length = 1.7
    k = kappa_l / length
    x, w = line_rule(length, k)
    assert abs(w @ np.cos(2 * k * x) - math.sin(2 * k * length) / (2 * k)) <= 1e-14 * length
    assert abs(w @ np.exp(-2 * k * x) - (-math.expm1(-2 * k * length)) / (2 * k)) <= 1e-14 * length
    exact = (length * math.sin(2 * k * length) / (2 * k)
             + (math.cos(2 * k * length) - 1.0) / (2 * k) ** 2)
    assert abs(w @ (x * np.cos(2 * k * x)) - exact) <= 1e-14 * length ** 2


def test_line_rule_undersized_fails():
    """The previous test discriminates: a rule sized for 0.4 k (100 instead of 260 points) misses
    int cos(2 k x + 0.3) by ~2e-7 (measured), far above the 1e-14 tolerance, while the rule sized
    for k meets it (~2e-15 measured, round-off of the phase 2 k x)."""
    length, k = 1.0, 123.0
    exact = (math.sin(2 * k * length + 0.3) - math.sin(0.3)) / (2 * k)
    x, w = line_rule(length, 0.4 * k)
    assert abs(w @ np.cos(2 * k * x + 0.3) - exact) > 1e-10
    x, w = line_rule(length, k)
    assert abs(w @ np.cos(2 * k * x + 0.3) - exact) <= 1e-14 * length


@pytest.mark.parametrize("section", [CIRCLE, ANNULUS], ids=["circle", "annulus"])
def test_section_rule_degree4_exact(section):
    """Every monomial y^a z^b with a + b <= 4 against its closed form; area, second moment
    I = int y^2 = int z^2 and polar moment J = int (y^2 + z^2) among them.
    Tolerance 1e-14 relative to r_o^(d+2) (the scale of the integral)."""
    r_i, r_o = section.inner_diameter / 2, section.outer_diameter / 2
    yz, w = section_rule(section)
    assert yz.shape == (w.size, 2) and w.size == 3 * 8
    for d in range(5):
        for a in range(d + 1):
            b = d - a
            got = w @ (yz[:, 0] ** a * yz[:, 1] ** b)
            assert abs(got - _monomial_closed_form(a, b, r_i, r_o)) <= 1e-14 * r_o ** (d + 2), (a, b)
    area = math.pi * (r_o ** 2 - r_i ** 2)
    second = math.pi * (r_o ** 4 - r_i ** 4) / 4
    assert w.sum() == pytest.approx(area, rel=1e-14)
    assert w @ yz[:, 0] ** 2 == pytest.approx(second, rel=1e-14)
    assert w @ (yz ** 2).sum(axis=1) == pytest.approx(2 * second, rel=1e-14)


def test_section_rule_higher_degree():
    """section_degree=6: degree-6 monomials exact (4 radial points, 8 angles), same tolerance."""
    yz, w = section_rule(ANNULUS, degree=6)
    r_i, r_o = 0.015, 0.025
    for a in range(7):
        got = w @ (yz[:, 0] ** a * yz[:, 1] ** (6 - a))
        assert abs(got - _monomial_closed_form(a, 6 - a, r_i, r_o)) <= 1e-14 * r_o ** 8


@pytest.mark.parametrize("section", [CIRCLE, ANNULUS], ids=["circle", "annulus"])
def test_volume_rule(section):
    """Sum of weights = A l; int x dV = A l^2 / 2; int y^2 dV = I l; int (y^2 + z^2) dV = J l;
    int y^2 sin^2(k x) dV = I l / 2 with k = 40 pi / l (mode product times section moment).
    Tolerance 1e-13 relative (products of two exact rules, a few thousand terms)."""
    length = 1.2
    geo = Geometry(length, section)
    r_i, r_o = section.inner_diameter / 2, section.outer_diameter / 2
    area, second = math.pi * (r_o ** 2 - r_i ** 2), math.pi * (r_o ** 4 - r_i ** 4) / 4
    k = 40 * math.pi / length
    p, w = volume_rule(geo, max_wavenumber=k)
    assert p.shape == (w.size, 3) and w.size == 24 * 20 * math.ceil(k * length / OMEGA_SEGMENT)
    x, y, z = p.T
    assert w.sum() == pytest.approx(area * length, rel=1e-13)
    assert w @ x == pytest.approx(area * length ** 2 / 2, rel=1e-13)
    assert w @ y ** 2 == pytest.approx(second * length, rel=1e-13)
    assert w @ (y ** 2 + z ** 2) == pytest.approx(2 * second * length, rel=1e-13)
    assert w @ (y ** 2 * np.sin(k * x) ** 2) == pytest.approx(second * length / 2, rel=1e-13)
    # odd moments vanish (mirror-symmetric points): relative to r_o A l
    assert abs(w @ y) <= 1e-15 * r_o * area * length
    assert abs(w @ (y * z)) <= 1e-15 * r_o ** 2 * area * length


def test_bad_section_is_reported():
    with pytest.raises(ModelError, match=r"invalid kind 'square'. Valid kinds: \['circle', 'annulus', 'rectangle', 'general'\]"):
        section_rule(Section("square", 0.1))
    with pytest.raises(ModelError, match="expected 0 < inner_diameter < outer_diameter"):
        section_rule(Section("annulus", 0.1, 0.2))
    with pytest.raises(ModelError, match="a 'circle' section has no bore"):
        section_rule(Section("circle", 0.1, 0.05))
