"""Analytic beam modes and the beam shape set.

Published roots: e.g. Blevins, *Formulas for Natural Frequency and Mode Shape* (1979), table 8-1;
Rao, *Vibration of Continuous Systems* (2007), table 11.1 (beta_n l to 12 decimals).
"""
from __future__ import annotations

import math

import numpy as np
import pytest

from flexmb.errors import ModelError
from flexmb.numerics.quadrature import line_rule
from flexmb.description.spec import BeamModes, Boundary, Geometry, Material, RotaryInertia, Section
from flexmb.shapes import BeamShapeSet, axial_mode, beta_length, bending_mode, section_properties

B = Boundary
ALL = list(Boundary)
NONTRIVIAL = [B.CLAMPED_FREE, B.CLAMPED_CLAMPED, B.FREE_FREE]
N_MAX = 40
LENGTH = 1.3
ENDS = {B.PINNED_PINNED: ((0, 2), (0, 2)), B.CLAMPED_FREE: ((0, 1), (2, 3)),
        B.CLAMPED_CLAMPED: ((0, 1), (0, 1)), B.FREE_FREE: ((2, 3), (2, 3))}


def _modes(boundary, n_max=N_MAX, length=LENGTH):
    return [bending_mode(boundary, n, length) for n in range(1, n_max + 1)]


def _gram(funcs, length, kappa):
    """int_0^l f_a f_b dx for sampled functions (columns), with the rule sized for kappa."""
    x, w = line_rule(length, kappa)
    f = np.stack([g(x) for g in funcs], axis=1)
    return (f * w[:, None]).T @ f


# ----------------------------------------------------------------------------- roots
@pytest.mark.parametrize("boundary, published", [
    (B.CLAMPED_FREE, (1.875104068712, 4.694091132974)),
    (B.CLAMPED_CLAMPED, (4.730040744863, 7.853204624096)),
    (B.FREE_FREE, (4.730040744863, 7.853204624096)),
])
def test_published_roots(boundary, published):
    """beta_n l against the 12-decimal published values; tolerance 1e-12 = rounding of the
    12th decimal (the root itself is found to 4 ulp)."""
    for n, value in enumerate(published, start=1):
        assert abs(beta_length(boundary, n) - value) <= 1e-12
        assert bending_mode(boundary, n, LENGTH).beta * LENGTH == pytest.approx(value, abs=1e-12)


@pytest.mark.parametrize("boundary", NONTRIVIAL)
def test_roots_characteristic_and_asymptote(boundary):
    """Every root up to n = 40 satisfies the characteristic equation (clamped-free
    1 + cos L cosh L = 0, else cos L cosh L = 1) scaled by 1/cosh L to a few ulp of L (the scaled
    function has slope ~1, so the residual is the error in L); lies within 2.1 exp(-L0) of the
    asymptote L0 = (2n -+ 1) pi / 2 (the correction is 2 exp(-L0) (1 + O(exp(-L0))), 2 % above
    2 exp(-L0) at clamped-free n = 2), plus 4 ulp for the rounding of L and L0, with sign
    (-1)^(n+1) where the correction exceeds that rounding; and equals L0 to the last bit once
    2 exp(-L0) is below half an ulp (n >= 11 or 12)."""
    eps = np.finfo(float).eps
    cf = boundary is B.CLAMPED_FREE
    for n in range(1, N_MAX + 1):
        L = beta_length(boundary, n)
        L0 = (2 * n - 1) * math.pi / 2 if cf else (2 * n + 1) * math.pi / 2
        residual = math.cos(L) + 1 / math.cosh(L) if cf else math.cos(L) - 1 / math.cosh(L)
        assert abs(residual) <= 8 * eps * L
        delta, correction = L - L0, 2 * math.exp(-L0)
        if correction <= 0.5 * eps * L0:
            assert L == L0
            continue
        assert abs(delta) <= 1.05 * correction + 4 * eps * L0
        if correction > 8 * eps * L0:
            assert np.sign(delta) == (-1) ** (n + 1)


@pytest.mark.parametrize("boundary", NONTRIVIAL)
def test_root_leading_correction(boundary):
    """L - L0 = (-1)^(n+1) 2 exp(-L0) (1 + O(exp(-L0))) for n = 4..7 (clamped-free from
    L0 = 11, clamped-clamped/free-free from L0 = 14); rtol 1e-3 bounds the O(exp(-L0)) term
    (<= 3e-5 here) plus the root's own 4-ulp error relative to delta (<= 2e-4 at n = 7)."""
    cf = boundary is B.CLAMPED_FREE
    for n in range(4, 8):
        L0 = (2 * n - 1) * math.pi / 2 if cf else (2 * n + 1) * math.pi / 2
        delta = beta_length(boundary, n) - L0
        assert delta == pytest.approx((-1) ** (n + 1) * 2 * math.exp(-L0), rel=1e-3)


def test_pinned_pinned_is_sine():
    """phi_n = sin(n pi x / l), beta = n pi / l; tolerance 4 eps n pi absolute: the two ways
    of rounding the phase (beta x vs n pi x / l) differ by a few ulp of n pi."""
    x = np.linspace(0.0, LENGTH, 1001)
    for n in (1, 2, 7, 40):
        m = bending_mode(B.PINNED_PINNED, n, LENGTH)
        assert m.beta == n * math.pi / LENGTH
        assert np.abs(m.phi(x) - np.sin(n * math.pi * x / LENGTH)).max() <= 4 * np.finfo(float).eps * n * math.pi


# ----------------------------------------------------------------------------- modes
@pytest.mark.parametrize("boundary", ALL)
@pytest.mark.parametrize("n", [1, 2, 3, 10, 25, 40])
def test_boundary_conditions(boundary, n):
    """The vanishing derivatives at each end, scaled by beta^k (phi^(k) ~ beta^k since
    max |phi| = 1), are below 1e-12 (the brief asks ~1e-9; measured <= 5e-15 up to n = 40,
    which is what the stable basis buys: the textbook form gives O(1) errors at n = 40)."""
    m = bending_mode(boundary, n, LENGTH)
    for x_end, orders in zip((0.0, LENGTH), ENDS[boundary]):
        for k in orders:
            assert abs(m.derivative(x_end, k)) <= 1e-12 * m.beta ** k, (x_end, k)


@pytest.mark.parametrize("boundary", ALL)
@pytest.mark.parametrize("n", [1, 2, 5, 20, 40])
def test_derivative_chain_and_ode(boundary, n):
    """Each derivative against an 8th-order central difference of the one below, with
    h = 0.05 / beta: truncation (beta h)^8 / 630 ~ 6e-14 and round-off ~ eps / (beta h) ~ 1e-14,
    relative to beta^(k+1); tolerance 1e-11. With d4phi == beta^4 phi (to 1e-13 relative to
    beta^4) this checks the ODE phi'''' = beta^4 phi independently of the analytic derivatives."""
    m = bending_mode(boundary, n, LENGTH)
    h = 0.05 / m.beta
    c = np.array([1 / 280, -4 / 105, 1 / 5, -4 / 5, 0.0, 4 / 5, -1 / 5, 4 / 105, -1 / 280])
    offsets = np.arange(-4, 5) * h
    x = np.linspace(4 * h, LENGTH - 4 * h, 97)
    for k in range(4):
        fd = (m.derivative(x[:, None] + offsets[None, :], k) @ c) / h
        assert np.abs(fd - m.derivative(x, k + 1)).max() <= 1e-11 * m.beta ** (k + 1), k
    assert np.abs(m.d4phi(x) - m.beta ** 4 * m.phi(x)).max() <= 1e-13 * m.beta ** 4


@pytest.mark.parametrize("boundary", ALL)
def test_orthogonality_up_to_40(boundary):
    """int phi_a phi_b dx = 0 for a != b, n <= 40, to 1e-10 relative to sqrt(G_aa G_bb)
    (measured ~4e-15). The textbook cosh/sinh form fails this from n ~ 10 on."""
    modes = _modes(boundary)
    g = _gram([m.phi for m in modes], LENGTH, modes[-1].beta)
    d = np.sqrt(np.diag(g))
    assert np.abs(g / np.outer(d, d) - np.eye(N_MAX)).max() <= 1e-10


@pytest.mark.parametrize("boundary", [B.CLAMPED_FREE, B.FREE_FREE])
def test_mass_integral_closed_form(boundary):
    """With the textbook normalisation (clamped-free tip = 2, free-free end = 2) int phi^2 = l,
    so with max |phi| = 1 at that end: int phi^2 dx = l / 4 for every n; rtol 1e-13."""
    modes = _modes(boundary)
    g = _gram([m.phi for m in modes], LENGTH, modes[-1].beta)
    np.testing.assert_allclose(np.diag(g), LENGTH / 4, rtol=1e-13)


@pytest.mark.parametrize("boundary", ALL)
def test_normalisation(boundary):
    """max |phi| = 1 with the extreme value +1: phi(x_extreme) = 1 (4 ulp), |phi| <= 1 + 4 eps beta l
    on a dense grid (20 points per half wave; the mirror extreme of a symmetric mode carries the
    rounding of the phase beta x, ~eps beta l, measured 7e-15 at free-free n = 27),
    phi'(x_extreme) = 0 unless it is an end (1e-12 beta).
    Tie rule: clamped-free extreme at the tip, free-free at x = 0, clamped-clamped at the first
    interior peak (the outer peaks are the largest, by ~7 % for n = 40)."""
    eps = np.finfo(float).eps
    for m in _modes(boundary):
        x = np.linspace(0.0, LENGTH, 20 * (m.n + 2) + 1)
        assert abs(m.phi(m.x_extreme) - 1.0) <= 4 * eps
        assert np.abs(m.phi(x)).max() <= 1.0 + 4 * eps * m.beta * LENGTH
        if 0.0 < m.x_extreme < LENGTH:
            assert abs(m.dphi(m.x_extreme)) <= 1e-12 * m.beta
            assert m.x_extreme <= LENGTH / 2          # mirror ties go to the end nearer x = 0
        expected = {B.CLAMPED_FREE: LENGTH, B.FREE_FREE: 0.0}.get(boundary)
        if expected is not None:
            assert m.x_extreme == expected


@pytest.mark.parametrize("n", [1, 2, 3])
def test_matches_textbook_form(n):
    """For small beta l the textbook forms are still accurate (loss ~ eps exp(beta l) <= 1e-12):
    clamped-free cosh - cos - s (sinh - sin), s = (cosh L + cos L)/(sinh L + sin L), scaled by its
    tip value; free-free cosh + cos - s (sinh + sin), s = (cosh L - cos L)/(sinh L - sin L), scaled
    by its value at 0. Tolerance 1e-11 absolute."""
    x = np.linspace(0.0, LENGTH, 201)
    m = bending_mode(B.CLAMPED_FREE, n, LENGTH)
    b, L = m.beta, m.beta * LENGTH
    s = (math.cosh(L) + math.cos(L)) / (math.sinh(L) + math.sin(L))
    tb = np.cosh(b * x) - np.cos(b * x) - s * (np.sinh(b * x) - np.sin(b * x))
    assert np.abs(m.phi(x) - tb / tb[-1]).max() <= 1e-11
    m = bending_mode(B.FREE_FREE, n, LENGTH)
    b, L = m.beta, m.beta * LENGTH
    s = (math.cosh(L) - math.cos(L)) / (math.sinh(L) - math.sin(L))
    tb = np.cosh(b * x) + np.cos(b * x) - s * (np.sinh(b * x) + np.sin(b * x))
    assert np.abs(m.phi(x) - tb / tb[0]).max() <= 1e-11


@pytest.mark.parametrize("boundary, kind, k1", [
    (B.PINNED_PINNED, "sin", math.pi), (B.CLAMPED_CLAMPED, "sin", math.pi),
    (B.CLAMPED_FREE, "sin", math.pi / 2), (B.FREE_FREE, "cos", math.pi)])
def test_axial_modes(boundary, kind, k1):
    """Fixed ends psi = 0, free ends psi' = 0 (1e-13 relative to k: one rounding of k l);
    psi'' = -k^2 psi; max psi = +1; orthogonality to 1e-13 relative (round-off of the rule)."""
    modes = [axial_mode(boundary, n, LENGTH) for n in range(1, N_MAX + 1)]
    assert modes[0].kind == kind and modes[0].k * LENGTH == pytest.approx(k1, rel=1e-15)
    fixed_right = boundary in (B.PINNED_PINNED, B.CLAMPED_CLAMPED)
    for m in modes:
        if kind == "sin":
            assert m.psi(0.0) == 0.0 and m.psi(LENGTH / (2 * m.n - 1 if not fixed_right else 2 * m.n)) \
                == pytest.approx(1.0, abs=1e-15)
        else:
            assert m.psi(0.0) == 1.0 and m.dpsi(0.0) == 0.0
        right = m.psi(LENGTH) if fixed_right else m.dpsi(LENGTH) / m.k
        assert abs(right) <= 1e-13
    x = np.linspace(0, LENGTH, 11)
    assert np.allclose(modes[3].ddpsi(x), -modes[3].k ** 2 * modes[3].psi(x), rtol=0, atol=1e-12 * modes[3].k ** 2)
    g = _gram([m.psi for m in modes], LENGTH, modes[-1].k)
    d = np.sqrt(np.diag(g))
    assert np.abs(g / np.outer(d, d) - np.eye(N_MAX)).max() <= 1e-13


# ----------------------------------------------------------------------------- shape set
STEEL = Material(youngs_modulus=2.1e11, density=7850.0)
TUBE = Geometry(LENGTH, Section("annulus", 0.05, 0.03))


def test_section_properties():
    """Circle A = pi d^2/4, I = pi d^4/64; annulus pi (d_o^4 - d_i^4)/64; J = 2 I (rtol 1e-15)."""
    p = section_properties(Section("circle", 0.04))
    assert p.area == pytest.approx(math.pi * 0.04 ** 2 / 4, rel=1e-15)
    assert p.second_moment == pytest.approx(math.pi * 0.04 ** 4 / 64, rel=1e-15)
    p = section_properties(TUBE.section)
    assert p.area == pytest.approx(math.pi * (0.05 ** 2 - 0.03 ** 2) / 4, rel=1e-15)
    assert p.second_moment == pytest.approx(math.pi * (0.05 ** 4 - 0.03 ** 4) / 64, rel=1e-15)
    assert p.polar_moment == 2 * p.second_moment


@pytest.mark.parametrize("boundary", ALL)
def test_stiffness_closed_form(boundary):
    """k_ff: bending diagonal E I beta_k^4 int phi_k^2 (integrate phi'' phi'' by parts twice; the
    boundary terms vanish for these supports), axial diagonal E A k^2 l / 2 (l / 2 = int psi^2);
    off-diagonals and axial-bending / y-z couplings 0. Tolerances: diagonal rtol 1e-12 (the
    quadrature is exact to round-off; measured ~1e-14 at n = 40), off-diagonal 1e-10 relative to
    sqrt(k_aa k_bb); coupling blocks exactly 0 (never assembled)."""
    n_a, n_b = 3, N_MAX
    shapes = BeamShapeSet(BeamModes(boundary, axial=n_a, bending=n_b), TUBE, STEEL)
    k = shapes.stiffness()
    assert k.shape == (shapes.n_f, shapes.n_f) and np.array_equal(k, k.T)
    props = shapes.section_properties()
    E = STEEL.youngs_modulus
    ax = [E * props.area * m.k ** 2 * LENGTH / 2 for m in shapes.axial_modes]
    g = np.diag(_gram([m.phi for m in shapes.bending_modes], LENGTH, shapes.max_wavenumber))
    bend = [E * props.second_moment * m.beta ** 4 * gi for m, gi in zip(shapes.bending_modes, g)]
    np.testing.assert_allclose(np.diag(k), ax + bend + bend, rtol=1e-12)
    d = np.sqrt(np.diag(k))
    off = k / np.outer(d, d) - np.eye(shapes.n_f)
    assert np.abs(off).max() <= 1e-10
    y, z = slice(n_a, n_a + n_b), slice(n_a + n_b, None)
    assert not k[:n_a, n_a:].any() and not k[y, z].any()


@pytest.mark.parametrize("rotary", [RotaryInertia.NONE, RotaryInertia.LINEAR])
def test_evaluate_columns(rotary):
    """S has shape (n_p, 3, n_f) and the documented columns: axial [psi, 0, 0]; y.k
    [-y phi' (linear only), phi, 0]; z.k [-z phi' (linear only), 0, phi] (exact: same arithmetic)."""
    modes = BeamModes(B.CLAMPED_FREE, axial=2, bending=3, rotary_inertia=rotary)
    shapes = BeamShapeSet(modes, TUBE, STEEL)
    assert shapes.names == ("axial.1", "axial.2", "y.1", "y.2", "y.3", "z.1", "z.2", "z.3")
    assert shapes.n_f == 8
    rng = np.random.default_rng(7)
    pts = np.column_stack([rng.uniform(0, LENGTH, 50), rng.uniform(-0.02, 0.02, (50, 2))])
    S = shapes.evaluate(pts)
    assert S.shape == (50, 3, 8)
    x, y, z = pts.T
    lin = rotary is RotaryInertia.LINEAR
    for j, m in enumerate(shapes.axial_modes):
        np.testing.assert_array_equal(S[:, :, j], np.column_stack([m.psi(x), 0 * x, 0 * x]))
    for j, m in enumerate(shapes.bending_modes):
        tilt_y = -y * m.dphi(x) if lin else 0 * x
        tilt_z = -z * m.dphi(x) if lin else 0 * x
        np.testing.assert_array_equal(S[:, :, 2 + j], np.column_stack([tilt_y, m.phi(x), 0 * x]))
        np.testing.assert_array_equal(S[:, :, 5 + j], np.column_stack([tilt_z, 0 * x, m.phi(x)]))


def test_single_direction_and_empty():
    """Only z bending: names z.1..; axial-only sets have no bending columns."""
    shapes = BeamShapeSet(BeamModes(B.PINNED_PINNED, axial=0, bending=2, bending_directions=("z",)),
                          TUBE, STEEL)
    assert shapes.names == ("z.1", "z.2")
    S = shapes.evaluate([[0.3, 0.01, 0.02]])
    np.testing.assert_array_equal(S[0, 1], 0.0)
    assert S[0, 2, 0] == pytest.approx(math.sin(math.pi * 0.3 / LENGTH), abs=1e-15)
    k = shapes.stiffness()
    assert k.shape == (2, 2) and k[0, 0] > 0
    shapes = BeamShapeSet(BeamModes(B.FREE_FREE, axial=1, bending=0), TUBE, STEEL)
    assert shapes.names == ("axial.1",) and shapes.evaluate(np.zeros((4, 3))).shape == (4, 3, 1)


def test_errors_name_the_problem():
    with pytest.raises(ModelError, match=r"Invalid boundary 'hinged'. Valid boundaries: \['pinned-pinned'"):
        bending_mode("hinged", 1, 1.0)
    with pytest.raises(ModelError, match="expected an integer >= 1, got 0"):
        bending_mode(B.FREE_FREE, 0, 1.0)
    with pytest.raises(ModelError, match="expected a positive length"):
        axial_mode(B.FREE_FREE, 1, -1.0)
    with pytest.raises(ModelError) as err:
        BeamShapeSet(BeamModes(B.FREE_FREE, axial=-1, bending=2, bending_directions=("x",)),
                     Geometry(1.0, Section("square", 0.1)), STEEL)
    msg = str(err.value)
    assert "axial: expected a number of modes >= 0, got -1" in msg
    assert "bending_directions: invalid ['x']. Valid directions: ['y', 'z']" in msg
    assert "invalid kind 'square'" in msg
    with pytest.raises(ValueError, match=r"expected points of shape \(n_p, 3\), got \(3,\)"):
        BeamShapeSet(BeamModes(B.FREE_FREE, axial=1, bending=1), TUBE, STEEL).evaluate([1.0, 0, 0])
