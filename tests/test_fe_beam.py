"""Beam finite elements (flexmb/shapes/fe_beam.py, the foundation of the coming beam_fe shape set): the
pinned-pinned beam's frequencies converge to the analytic Euler-Bernoulli, Rayleigh and Timoshenko values at
the fitted rates; the element matrices are symmetric with the right rigid-body content."""
from __future__ import annotations

import math

import numpy as np
import pytest

from flexmb.shapes.beam_elements import assemble, frequencies, mass_rotary, mass_translational, stiffness

E, G, RHO, L = 2.07e11, 7.96e10, 7700.0, 1.0


def _section(d):
    return math.pi * d * d / 4, math.pi * d ** 4 / 64


def analytic(kind, d, k):
    """Pinned-pinned frequency of mode k: Euler-Bernoulli (kπ/L)²√(EI/ρA); Rayleigh (rotary inertia)
    √(EIκ⁴/(ρA + ρIκ²)); Timoshenko (κ_s = 5/6): the lower root of
    (κ_sGAκ² − ρAω²)(EIκ² + κ_sGA − ρIω²) = (κ_sGAκ)² with κ = kπ/L."""
    A, I = _section(d)
    kk = k * math.pi / L
    if kind == "euler_bernoulli":
        return kk * kk * math.sqrt(E * I / (RHO * A))
    if kind == "rayleigh":
        return math.sqrt(E * I * kk ** 4 / (RHO * A + RHO * I * kk * kk))
    kG = 5 / 6 * G * A
    a, b, c = RHO * A * RHO * I, -(RHO * A * (E * I * kk * kk + kG) + RHO * I * kG * kk * kk), kG * E * I * kk ** 4
    return math.sqrt((-b - math.sqrt(b * b - 4 * a * c)) / (2 * a))


def errors(kind, d, meshes, modes=(1, 2, 3)):
    A, I = _section(d)
    kw = {"euler_bernoulli": {}, "rayleigh": {"rotary": True}, "timoshenko": {"timoshenko": True}}[kind]
    out = []
    for n in meshes:
        K, M = assemble(n, L, E, G, RHO, A, I, **kw)
        f = frequencies(K, M, held=[0, 2 * n])[:len(modes)]
        out.append(np.abs(f / np.array([analytic(kind, d, k) for k in modes]) - 1))
    return np.array(out)


@pytest.mark.parametrize("kind", ["euler_bernoulli", "rayleigh"])
def test_hermite_elements_converge_at_fourth_order(kind):
    """Cubic Hermite elements with consistent mass: the frequency error falls as h⁴ (fitted over 8 -> 16 -> 32
    elements, modes 1-3: 3.96 to 4.00; tolerance ±0.1), 6e-8 on mode 1 with 32 elements."""
    e = errors(kind, 0.02, (8, 16, 32))
    rates = np.log2(e[:-1] / e[1:])
    assert np.all(np.abs(rates - 4.0) < 0.1), rates
    assert e[-1, 0] < 1e-7


def test_timoshenko_elements_converge_to_the_timoshenko_frequencies():
    """A thick shaft (d = 0.2 m on 1 m: shear matters, the first frequency 0.8 % below Rayleigh's): the
    interdependent-interpolation element converges to the Timoshenko frequency at the fitted rate 2.00
    (32 -> 256 elements; its Φ = 12EI/(κGAh²) grows as the elements shrink, and the asymptotic rate is
    second order), 4.3e-7 at 256 elements; a thin one (d = 0.02 m) to 3e-5 with 32 elements."""
    e = errors("timoshenko", 0.2, (32, 64, 128, 256), modes=(1,))
    rates = np.log2(e[:-1, 0] / e[1:, 0])
    assert np.all(np.abs(rates - 2.0) < 0.05), rates
    assert e[-1, 0] < 1e-6
    assert analytic("timoshenko", 0.2, 1) < 0.995 * analytic("rayleigh", 0.2, 1)
    assert errors("timoshenko", 0.02, (32,))[0].max() < 3e-5


@pytest.mark.parametrize("phi", [0.0, 0.3, 5.0])
def test_element_matrices_are_symmetric_with_rigid_body_content(phi):
    """K symmetric, positive semi-definite with exactly the two rigid-body modes (translation and the
    rotation w = θ x) in its null space; the translational mass gives the element mass ρAL to a rigid
    translation and the rotary mass ρI L to a rigid rotation... of the sections (θ = 1, w = x)."""
    h, EI, rhoA, rhoI = 0.1, 3.0, 2.0, 0.01
    K = stiffness(1.0, EI, h, phi)
    Mt, Mr = mass_translational(rhoA, h, phi), mass_rotary(rhoI, h, phi)
    for X in (K, Mt, Mr):
        np.testing.assert_allclose(X, X.T, rtol=0, atol=1e-14 * np.abs(X).max())
    ev = np.linalg.eigvalsh(K)
    assert abs(ev[0]) < 1e-10 * ev[-1] and abs(ev[1]) < 1e-10 * ev[-1] and ev[2] > 1e-6 * ev[-1]
    trans = np.array([1.0, 0.0, 1.0, 0.0])
    rot = np.array([0.0, 1.0, h, 1.0])                        # w = x, θ = 1 about the first node
    np.testing.assert_allclose(K @ trans, 0, atol=1e-9 * np.abs(K).max())
    np.testing.assert_allclose(K @ rot, 0, atol=1e-9 * np.abs(K).max())
    assert trans @ Mt @ trans == pytest.approx(rhoA * h, rel=1e-12)
    assert rot @ Mr @ rot == pytest.approx(rhoI * h, rel=1e-12)
    assert rot @ Mt @ rot == pytest.approx(rhoA * h ** 3 / 3, rel=1e-12)
