"""Quadrature rules along a beam and over its volume (length x circular/annular section).

Along the length the rule is composite Gauss-Legendre: ``POINTS_PER_SEGMENT`` = 20 points on
each of ``n_seg`` equal segments, with ``n_seg`` the smallest integer such that
``max_wavenumber * h <= OMEGA_SEGMENT`` = 10 (``h = length / n_seg``). The integrand the rule is
sized for is a product of two modes of wavenumber up to ``kappa = max_wavenumber`` (1/m), i.e.
``cos(2 kappa x + c)``, ``exp(+-2 kappa x)`` and their mixtures; mapped to [-1, 1] one segment sees
``cos(omega t)`` with ``omega = kappa h <= 10``, for which the 20-point Gauss-Legendre error is
2.8e-19 (computed in 40-digit arithmetic), i.e. far below double round-off, with room for a
low-degree polynomial factor in x (first moments, ``x**2`` terms of inertia integrals).

Across the section (polar coordinates, ``y = r cos(theta)``, ``z = r sin(theta)``) the rule is
Gauss-Legendre in ``r`` on ``[r_i, r_o]`` with the ``r dr`` Jacobian folded into the weights, times
equally spaced angles (the trapezoid rule, exact for trigonometric polynomials of degree below the
number of angles). A monomial ``y**a z**b`` of degree ``d = a + b`` becomes ``r**(d+1)`` times a
trigonometric polynomial of degree ``d``, so ``ceil((d + 2) / 2)`` radial points and more than ``d``
angles integrate it exactly; the angle count is rounded up to a multiple of 4 so that the points are
mirror-symmetric about both the y and the z axis.

A ``general`` section is known only by its area and second moments, which is all the inertia invariants
need (their integrands are polynomials of degree <= 2 in y and z: ū0 ū0ᵀ, S with its −y φ' terms, and
the second-order fields): four points (±√(2 I_z/A), 0), (0, ±√(2 I_y/A)) of weight A/4 reproduce A,
the zero first moments and product moment, and I_y, I_z exactly (odd moments vanish by symmetry).
"""
from __future__ import annotations

import functools
import math

import numpy as np

from ..errors import ModelError
from ..description.spec import Geometry, Section

POINTS_PER_SEGMENT = 20
"""Gauss-Legendre points per segment of the composite rule along the length."""

OMEGA_SEGMENT = 10.0
"""Largest ``max_wavenumber * h`` (rad) allowed on one segment of length ``h``."""


def section_radii(section: Section) -> tuple[float, float]:
    """Inner and outer radius (m) of a 'circle' or 'annulus' section, validated (a rectangle: 0 and
    the half diagonal, its bounding radius).

    Raises
    ------
    ModelError
        Listing every problem with the section (unknown kind, non-positive or inconsistent
        diameters).
    """
    problems = []
    kinds = ("circle", "annulus", "rectangle", "general")
    if section.kind == "general":
        vals = {"area": section.area, "second_moment_y": section.second_moment_y,
                "second_moment_z": section.second_moment_z}
        bad = [f"{k} {v!r}" for k, v in vals.items() if not (np.isfinite(v) and v > 0)]
        if bad or not (np.isfinite(section.polar_moment) and section.polar_moment >= 0):
            raise ModelError(f"section: expected a positive area and second moments (and a polar moment "
                             f">= 0, 0 = not given), got {', '.join(bad) or 'polar_moment ' + repr(section.polar_moment)}")
        w, h = section.box
        return 0.0, 0.5 * math.hypot(w, h)
    if section.kind == "rectangle":
        w, h = float(section.width), float(section.height)
        if not (np.isfinite(w) and w > 0 and np.isfinite(h) and h > 0):
            raise ModelError(f"section: expected a positive width and height (m), got {w!r}, {h!r}")
        return 0.0, 0.5 * math.hypot(w, h)
    d_o, d_i = float(section.outer_diameter), float(section.inner_diameter)
    if section.kind not in kinds:
        problems.append(f"section.kind: invalid kind {section.kind!r}. Valid kinds: {list(kinds)}")
    if not (np.isfinite(d_o) and d_o > 0.0):
        problems.append(f"section.outer_diameter: expected a positive length (m), got {d_o!r}")
    if section.kind == "circle" and d_i != 0.0:
        problems.append(f"section.inner_diameter: a 'circle' section has no bore, got {d_i!r} "
                        "(use kind 'annulus')")
    if section.kind == "annulus" and not (np.isfinite(d_i) and 0.0 < d_i < d_o):
        problems.append(f"section.inner_diameter: expected 0 < inner_diameter < outer_diameter "
                        f"({d_o!r} m), got {d_i!r}")
    if problems:
        raise ModelError("\n".join(problems))
    return 0.5 * d_i, 0.5 * d_o


def line_segments(length: float, max_wavenumber: float) -> int:
    """Segments of the composite rule: the fewest with ``max_wavenumber * h <= OMEGA_SEGMENT``."""
    return max(1, math.ceil(float(max_wavenumber) * float(length) / OMEGA_SEGMENT))


@functools.lru_cache(maxsize=64)
def gauss_legendre(n: int) -> tuple[np.ndarray, np.ndarray]:
    """Gauss–Legendre abscissae and weights on [−1, 1] (numpy's ``leggauss``), computed once per n (read-only)."""
    t, w = np.polynomial.legendre.leggauss(n)
    t.setflags(write=False)
    w.setflags(write=False)
    return t, w


def line_rule(length: float, max_wavenumber: float) -> tuple[np.ndarray, np.ndarray]:
    """Composite Gauss-Legendre rule on ``[0, length]``.

    Exact to round-off for products of two modes with wavenumber up to ``max_wavenumber``
    (see the module docstring for the rule and its error).

    Parameters
    ----------
    length : float
        Length (m), > 0.
    max_wavenumber : float
        Largest wavenumber (1/m) of the modes whose products are to be integrated
        (``beta`` of a bending mode, ``k`` of an axial mode), >= 0.

    Returns
    -------
    x : ndarray, shape (n,)
        Abscissae (m), increasing.
    w : ndarray, shape (n,)
        Weights (m), summing to ``length``.
    """
    length = float(length)
    max_wavenumber = float(max_wavenumber)
    if not (np.isfinite(length) and length > 0.0):
        raise ModelError(f"line_rule: expected a positive length (m), got {length!r}")
    if not (np.isfinite(max_wavenumber) and max_wavenumber >= 0.0):
        raise ModelError(f"line_rule: expected max_wavenumber >= 0 (1/m), got {max_wavenumber!r}")
    n_seg = line_segments(length, max_wavenumber)
    t, w_ref = gauss_legendre(POINTS_PER_SEGMENT)
    h = length / n_seg
    left = h * np.arange(n_seg)
    x = (left[:, None] + 0.5 * h * (t[None, :] + 1.0)).ravel()
    w = np.broadcast_to(0.5 * h * w_ref, (n_seg, POINTS_PER_SEGMENT)).ravel().copy()
    return x, w


def section_rule(section: Section, *, degree: int = 4) -> tuple[np.ndarray, np.ndarray]:
    """Product rule over a section centred on the x axis: polar for a circle or annulus, Gauss-Legendre
    in y and z (ceil((degree + 1)/2) points each) for a rectangle; the four-point moment rule of the module
    docstring for a general section (exact for its given moments whatever ``degree``).

    Parameters
    ----------
    section : Section
    degree : int
        Polynomials in (y, z) up to this total degree are integrated exactly.

    Returns
    -------
    yz : ndarray, shape (n_s, 2)
        Points (m) in the section plane.
    w : ndarray, shape (n_s,)
        Weights (m^2), summing to the area.
    """
    if int(degree) != degree or degree < 0:
        raise ModelError(f"section_rule: expected a degree >= 0, got {degree!r}")
    if section.kind == "general":
        section_radii(section)                      # validates
        a = float(section.area)
        ry, rz = math.sqrt(2.0 * section.second_moment_z / a), math.sqrt(2.0 * section.second_moment_y / a)
        yz = np.array([[ry, 0.0], [-ry, 0.0], [0.0, rz], [0.0, -rz]])
        return yz, np.full(4, 0.25 * a)
    if section.kind == "rectangle":
        section_radii(section)                      # validates
        n = (int(degree) + 2) // 2
        t, w_t = gauss_legendre(n)
        hy, hz = 0.5 * float(section.width), 0.5 * float(section.height)
        Y, Z = np.meshgrid(hy * t, hz * t, indexing="ij")
        W = np.outer(hy * w_t, hz * w_t)
        return np.stack([Y.ravel(), Z.ravel()], axis=1), W.ravel()
    r_i, r_o = section_radii(section)
    n_r = (int(degree) + 3) // 2                    # ceil((degree + 2) / 2)
    n_theta = 4 * ((int(degree) + 4) // 4)          # > degree, multiple of 4
    t, w_t = gauss_legendre(n_r)
    r = 0.5 * (r_o + r_i) + 0.5 * (r_o - r_i) * t
    w_r = 0.5 * (r_o - r_i) * w_t * r               # r dr
    theta = 2.0 * np.pi * np.arange(n_theta) / n_theta
    c, s = np.cos(theta), np.sin(theta)
    # exact zeros on the axes keep the rule mirror-symmetric to the last bit
    on_axis = np.arange(n_theta) % (n_theta // 4) == 0
    c[on_axis], s[on_axis] = np.rint(c[on_axis]), np.rint(s[on_axis])
    yz = np.stack([np.outer(r, c).ravel(), np.outer(r, s).ravel()], axis=1)
    w = np.outer(w_r, np.full(n_theta, 2.0 * np.pi / n_theta)).ravel()
    return yz, w


def volume_rule(geometry: Geometry, *, max_wavenumber: float,
                section_degree: int = 4) -> tuple[np.ndarray, np.ndarray]:
    """Tensor rule over the body volume ``[0, length] x section``.

    ``line_rule(length, max_wavenumber)`` along x times ``section_rule(section,
    degree=section_degree)`` across; the weights sum to the volume.

    Parameters
    ----------
    geometry : Geometry
    max_wavenumber : float
        Largest wavenumber (1/m) of the modes whose products are to be integrated.
    section_degree : int
        Polynomials in (y, z) up to this total degree are integrated exactly.

    Returns
    -------
    points : ndarray, shape (n_p, 3)
        Body coordinates (x, y, z) (m), x-major (all section points of the first station first).
    weights : ndarray, shape (n_p,)
        Volume weights (m^3).
    """
    x, w_x = line_rule(geometry.length, max_wavenumber)
    yz, w_s = section_rule(geometry.section, degree=section_degree)
    n_x, n_s = x.size, w_s.size
    points = np.empty((n_x, n_s, 3))
    points[:, :, 0] = x[:, None]
    points[:, :, 1:] = yz[None, :, :] + np.asarray(geometry.section.offset, float)   # centroid off the axis
    weights = np.outer(w_x, w_s)
    return points.reshape(n_x * n_s, 3), weights.ravel()
