"""Beam finite elements for one bending plane (the bending part of the ``beam_fe`` shape set).

Two nodes, two degrees of freedom each, (w, θ) with θ = dw/dx (Euler–Bernoulli) or the section rotation
(Timoshenko), on an element of length L:

- stiffness, Timoshenko with the shear parameter Φ = 12 E I / (κ G A L²) (Φ = 0: Euler–Bernoulli):
  K = E I / ((1 + Φ) L³) [[12, 6L, −12, 6L], [6L, (4 + Φ)L², −6L, (2 − Φ)L²], [−12, −6L, 12, −6L],
  [6L, (2 − Φ)L², −6L, (4 + Φ)L²]];
- translational mass (consistent, with the Timoshenko interpolation's Φ terms) and rotary-inertia mass of the
  sections, ρA L / (840 (1 + Φ)²) [...] and ρI / (30 (1 + Φ)² L) [...] — the element matrices of Friswell,
  Penny, Garvey & Lees, *Dynamics of Rotating Machines* (2010), section 5.4 (Φ = 0 gives the classical
  Hermite-cubic matrices ρAL/420 [...] and ρI/(30L) [...]).

``interpolation`` gives the element's shape functions (the displacement w and the section rotation θ along
the element) from which these matrices follow (∫ρA N_wᵀN_w, ∫ρI N_θᵀN_θ, ∫EI N_θ'ᵀN_θ' + κGA (N_w' − N_θ)ᵀ(…));
the ``beam_fe`` shape set evaluates them at body points and integrates its inertia invariants with them.

``assemble`` strings elements along x into global matrices (DOF order w0, θ0, w1, θ1, ...); ``frequencies``
solves the generalized eigenproblem with some DOFs held. The tests check the elements' convergence to the
analytic Euler–Bernoulli and Timoshenko frequencies at the fitted rate.
"""
from __future__ import annotations

import numpy as np


def interpolation(xi, L: float, phi: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
    """Shape functions of the element at local coordinates ``xi`` = s / L in [0, 1]: N_w (n, 4) and N_θ (n, 4)
    with w(s) = N_w · (w1, θ1, w2, θ2) and θ(s) = N_θ · (w1, θ1, w2, θ2). Timoshenko's interdependent
    interpolation (the exact static solution of the shear beam between its nodes; Φ = 0: the Hermite cubics
    with θ = dw/ds):
    N_w = [1 − 3ξ² + 2ξ³ + Φ(1 − ξ), L(ξ − 2ξ² + ξ³ + Φ(ξ − ξ²)/2), 3ξ² − 2ξ³ + Φξ, L(−ξ² + ξ³ − Φ(ξ − ξ²)/2)]/(1 + Φ),
    N_θ = [6(ξ² − ξ)/L, 1 − 4ξ + 3ξ² + Φ(1 − ξ), 6(ξ − ξ²)/L, −2ξ + 3ξ² + Φξ]/(1 + Φ)."""
    x = np.asarray(xi, float)
    c = 1.0 / (1.0 + phi)
    x2, x3 = x * x, x * x * x
    Nw = c * np.stack([1 - 3 * x2 + 2 * x3 + phi * (1 - x),
                       L * (x - 2 * x2 + x3 + 0.5 * phi * (x - x2)),
                       3 * x2 - 2 * x3 + phi * x,
                       L * (-x2 + x3 - 0.5 * phi * (x - x2))], axis=-1)
    Nt = c * np.stack([6 * (x2 - x) / L, 1 - 4 * x + 3 * x2 + phi * (1 - x),
                       6 * (x - x2) / L, -2 * x + 3 * x2 + phi * x], axis=-1)
    return Nw, Nt


def stiffness(E: float, I: float, L: float, phi: float = 0.0) -> np.ndarray:
    """Element bending stiffness (4, 4), N/m and N m/rad units per DOF pair."""
    c = E * I / ((1.0 + phi) * L ** 3)
    return c * np.array([[12.0, 6 * L, -12.0, 6 * L],
                         [6 * L, (4 + phi) * L * L, -6 * L, (2 - phi) * L * L],
                         [-12.0, -6 * L, 12.0, -6 * L],
                         [6 * L, (2 - phi) * L * L, -6 * L, (4 + phi) * L * L]])


def mass_translational(rhoA: float, L: float, phi: float = 0.0) -> np.ndarray:
    """Consistent translational mass (4, 4) of the element (kg, kg m, kg m²)."""
    p = phi
    m1 = 312 + 588 * p + 280 * p * p
    m2 = (44 + 77 * p + 35 * p * p) * L
    m3 = 108 + 252 * p + 140 * p * p
    m4 = -(26 + 63 * p + 35 * p * p) * L
    m5 = (8 + 14 * p + 7 * p * p) * L * L
    m6 = -(6 + 14 * p + 7 * p * p) * L * L
    M = np.array([[m1, m2, m3, m4],
                  [m2, m5, -m4, m6],
                  [m3, -m4, m1, -m2],
                  [m4, m6, -m2, m5]])
    return rhoA * L / (840.0 * (1 + p) ** 2) * M


def mass_rotary(rhoI: float, L: float, phi: float = 0.0) -> np.ndarray:
    """Rotary-inertia mass (4, 4) of the element's sections (ρI: mass moment per length about the bending
    axis, kg m)."""
    p = phi
    r1 = 36.0
    r2 = (3 - 15 * p) * L
    r3 = (4 + 5 * p + 10 * p * p) * L * L
    r4 = (-1 - 5 * p + 5 * p * p) * L * L
    M = np.array([[r1, r2, -r1, r2],
                  [r2, r3, -r2, r4],
                  [-r1, -r2, r1, -r2],
                  [r2, r4, -r2, r3]])
    return rhoI / (30.0 * (1 + p) ** 2 * L) * M


def assemble(n_el: int, length: float, E: float, G: float | None, rho: float, A: float, I: float, *,
             kappa: float = 5.0 / 6.0, timoshenko: bool = False, rotary: bool = False):
    """Global (K, M), (2 (n_el + 1))² each, of a uniform beam of n_el equal elements (DOFs w_i, θ_i)."""
    L = length / n_el
    phi = 12 * E * I / (kappa * G * A * L * L) if timoshenko else 0.0
    ke = stiffness(E, I, L, phi)
    me = mass_translational(rho * A, L, phi) + (mass_rotary(rho * I, L, phi) if rotary or timoshenko else 0.0)
    n = 2 * (n_el + 1)
    K = np.zeros((n, n))
    M = np.zeros((n, n))
    for e in range(n_el):
        s = slice(2 * e, 2 * e + 4)
        K[s, s] += ke
        M[s, s] += me
    return K, M


def frequencies(K: np.ndarray, M: np.ndarray, held=()) -> np.ndarray:
    """Natural frequencies (rad/s), ascending, with the DOFs ``held`` fixed."""
    import scipy.linalg
    free = np.setdiff1d(np.arange(len(K)), np.asarray(held, int))
    w2 = scipy.linalg.eigh(K[np.ix_(free, free)], M[np.ix_(free, free)], eigvals_only=True)
    return np.sqrt(np.maximum(w2, 0.0))
