"""Analytic Euler-Bernoulli (bending) and rod (axial) modes of a uniform beam, and the
shape set S(x, y, z) of a beam-like body built from them.

Bending modes solve ``phi'''' = beta**4 phi`` on ``[0, length]``, ``beta**4 = rho A omega**2 / (E I)``.
They are written in the basis

    phi(x) = a exp(-beta x) + b exp(-beta (length - x)) + c cos(beta x) + d sin(beta x),

which spans the same space as the textbook cosh/sinh/cos/sin form but has every term bounded by 1
on the beam. The textbook form ``cosh - cos - sigma (sinh - sin)`` cancels two numbers of size
``exp(beta length) / 2`` and loses all digits for ``beta length >~ 20``; in this basis the growing
exponential is ``exp(beta length) exp(-beta (length - x))`` with the huge factor absorbed in ``b``,
and ``(a, b, c, d)`` is the null vector of a 4 x 4 boundary-condition matrix whose entries are all
O(1), so modes are accurate to round-off for any mode number.

Normalisation (bending and axial): ``max over [0, length] of |phi| == 1`` and the extreme value is
``+1``; when mirror symmetry makes the extreme occur twice (or, for long clamped-clamped modes,
many times to round-off), the occurrence nearest ``x = 0`` is the one made ``+1``. Pinned-pinned
modes are exactly ``sin(n pi x / length)``.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..errors import ModelError
from ..numerics.quadrature import line_rule, section_radii, volume_rule
from ..description.spec import BeamModes, Boundary, Geometry, Material, RotaryInertia, Section
from .base import Coordinate, CoordinateKind, ShapeSet, tilt_work

_EPS = np.finfo(float).eps

# End conditions as the derivative orders that vanish there.
_CLAMPED, _PINNED, _FREE = (0, 1), (0, 2), (2, 3)
_ENDS = {
    Boundary.PINNED_PINNED: (_PINNED, _PINNED),
    Boundary.CLAMPED_FREE: (_CLAMPED, _FREE),
    Boundary.CLAMPED_CLAMPED: (_CLAMPED, _CLAMPED),
    Boundary.FREE_FREE: (_FREE, _FREE),
}


def _boundary(boundary) -> Boundary:
    try:
        return Boundary(boundary)
    except ValueError:
        raise ModelError(f"Invalid boundary {boundary!r}. Valid boundaries: "
                         f"{[b.value for b in Boundary]}") from None


def _check_mode(n, length) -> tuple[int, float]:
    if isinstance(n, bool) or int(n) != n or n < 1:
        raise ModelError(f"mode number: expected an integer >= 1, got {n!r}")
    length = float(length)
    if not (np.isfinite(length) and length > 0.0):
        raise ModelError(f"length: expected a positive length (m), got {length!r}")
    return int(n), length


# --------------------------------------------------------------------------- roots
def _characteristic(boundary: Boundary):
    """Scaled characteristic function f(L) of L = beta * length (O(1) for any L) and the
    asymptotic root of mode n: clamped-free ``cos L + 1/cosh L`` (``1 + cos L cosh L = 0``),
    clamped-clamped / free-free ``cos L - 1/cosh L`` (``cos L cosh L = 1``)."""
    if boundary is Boundary.CLAMPED_FREE:
        return (lambda L: math.cos(L) + 1.0 / math.cosh(L)), (lambda n: (2 * n - 1) * math.pi / 2)
    return (lambda L: math.cos(L) - 1.0 / math.cosh(L)), (lambda n: (2 * n + 1) * math.pi / 2)


def beta_length(boundary, n: int) -> float:
    """Dimensionless eigenvalue ``beta * length`` of bending mode ``n`` (>= 1, elastic modes only).

    Pinned-pinned: ``n pi``. Otherwise the root of the scaled characteristic function
    bracketed by ``asymptote +- 0.5`` and refined with Brent's method; the asymptote
    ``(2n -+ 1) pi / 2`` differs from the root by about ``2 exp(-asymptote)``, so once that is
    below half an ulp the asymptote itself is returned (n >= 11 or 12).
    """
    boundary = _boundary(boundary)
    n, _ = _check_mode(n, 1.0)
    if boundary is Boundary.PINNED_PINNED:
        return n * math.pi
    f, asymptote = _characteristic(boundary)
    x0 = asymptote(n)
    if 2.0 * math.exp(-x0) <= 0.5 * _EPS * x0:
        return x0
    from scipy.optimize import brentq     # here, not at import: `flexmb check` reads no scipy
    return brentq(f, x0 - 0.5, x0 + 0.5, xtol=1e-300, rtol=4 * _EPS, maxiter=200)


# --------------------------------------------------------------------------- bending modes
def _basis(s: np.ndarray, u: np.ndarray, k: int) -> tuple[np.ndarray, ...]:
    """k-th derivatives (divided by beta**k) of exp(-s), exp(-u), cos s, sin s (s = beta x,
    u = beta (length - x))."""
    cos_s, sin_s = np.cos(s), np.sin(s)
    trig = ((cos_s, sin_s), (-sin_s, cos_s), (-cos_s, -sin_s), (sin_s, -cos_s))[k % 4]
    return ((-1.0) ** k * np.exp(-s), np.exp(-u), trig[0], trig[1])


def _bc_matrix(boundary: Boundary, L: float) -> np.ndarray:
    """(4, 4) boundary-condition matrix: rows are the vanishing (scaled) derivatives at the two
    ends, columns the basis functions; all entries are O(1)."""
    rows = []
    for (s, u), orders in zip(((0.0, L), (L, 0.0)), _ENDS[boundary]):
        for k in orders:
            rows.append([float(v) for v in _basis(np.float64(s), np.float64(u), k)])
    return np.array(rows)


@dataclass(frozen=True)
class BendingMode:
    """One analytic Euler-Bernoulli mode of a uniform beam on ``[0, length]``.

    ``phi(x) = a exp(-beta x) + b exp(-beta (length - x)) + c cos(beta x) + d sin(beta x)``
    with ``coefficients = (a, b, c, d)``, normalised to ``max |phi| = 1`` (extreme value +1).
    Evaluation is vectorised; ``x`` (m) should lie in ``[0, length]``.
    """
    boundary: Boundary
    n: int
    length: float                   # (m)
    beta: float                     # (1/m)
    coefficients: tuple[float, float, float, float]
    x_extreme: float                # (m) where phi == +1

    def derivative(self, x, order: int) -> np.ndarray:
        """``d^order phi / dx^order`` at ``x`` (m), units 1/m**order; same shape as ``x``."""
        x = np.asarray(x, dtype=float)
        s = self.beta * x
        u = self.beta * (self.length - x)
        a, b, c, d = self.coefficients
        g = _basis(s, u, order)
        return self.beta ** order * (a * g[0] + b * g[1] + c * g[2] + d * g[3])

    def phi(self, x) -> np.ndarray:
        return self.derivative(x, 0)

    def dphi(self, x) -> np.ndarray:
        return self.derivative(x, 1)

    def ddphi(self, x) -> np.ndarray:
        return self.derivative(x, 2)

    def d3phi(self, x) -> np.ndarray:
        return self.derivative(x, 3)

    def d4phi(self, x) -> np.ndarray:
        return self.derivative(x, 4)


def _extreme(f, df, length: float, n: int) -> tuple[float, float]:
    """Point and value of the extreme of |f| on [0, length] (the one nearest 0 on ties).

    Dense symmetric sampling (64 points per half wave) locates every local maximum of |f|
    within 10 % of the largest sample; each is refined by Brent's method on a sign change of
    ``df`` in the neighbouring sample intervals (endpoints are candidates as they are).
    """
    from scipy.optimize import brentq
    xs = np.linspace(0.0, length, 64 * (n + 2) + 1)
    a = np.abs(f(xs))
    padded = np.concatenate([[-1.0], a, [-1.0]])
    local = (a >= padded[:-2]) & (a >= padded[2:]) & (a >= 0.9 * a.max())
    candidates = set()
    for i in np.flatnonzero(local):
        candidates.add(float(xs[i]))
        for j0, j1 in ((i - 1, i), (i, i + 1)):
            if 0 <= j0 and j1 < xs.size:
                d0, d1 = float(df(xs[j0])), float(df(xs[j1]))
                if d0 * d1 < 0.0:
                    candidates.add(brentq(lambda x: float(df(x)), xs[j0], xs[j1],
                                          xtol=1e-15 * length, rtol=4 * _EPS))
    cand = np.array(sorted(candidates))
    vals = f(cand)
    big = np.abs(vals).max()
    i = int(np.flatnonzero(np.abs(vals) >= big * (1.0 - 1e-12))[0])
    return float(cand[i]), float(vals[i])


def bending_mode(boundary, n: int, length: float) -> BendingMode:
    """Elastic bending mode ``n`` (>= 1) of a uniform beam of ``length`` (m).

    Free-free: the two rigid-body modes are excluded, ``n = 1`` is the first flexible mode.
    Pinned-pinned: ``phi = sin(n pi x / length)`` exactly.
    """
    boundary = _boundary(boundary)
    n, length = _check_mode(n, length)
    L = beta_length(boundary, n)
    beta = L / length
    if boundary is Boundary.PINNED_PINNED:
        return BendingMode(boundary, n, length, beta, (0.0, 0.0, 0.0, 1.0), length / (2 * n))
    _, sv, vh = np.linalg.svd(_bc_matrix(boundary, L))
    if not sv[-1] <= 1e-12 * sv[0] < sv[-2]:
        raise ModelError(f"bending_mode({boundary.value!r}, {n}): boundary-condition matrix is not "
                         f"singular with a 1-D null space (singular values {sv})")
    raw = BendingMode(boundary, n, length, beta, tuple(float(v) for v in vh[-1]), 0.0)
    x_ext, value = _extreme(raw.phi, raw.dphi, length, n)
    return BendingMode(boundary, n, length, beta, tuple(float(v) / value for v in vh[-1]), x_ext)


# --------------------------------------------------------------------------- axial modes
@dataclass(frozen=True)
class AxialMode:
    """One analytic rod (axial) mode on ``[0, length]``: ``psi = sin(k x)`` (fixed-fixed,
    fixed-free) or ``cos(k x)`` (free-free); ``max |psi| = 1`` with the extreme nearest 0 equal
    to +1. Vectorised; ``x`` in m."""
    boundary: Boundary
    n: int
    length: float                   # (m)
    k: float                        # (1/m) wavenumber
    kind: str                       # 'sin' | 'cos'

    def psi(self, x) -> np.ndarray:
        kx = self.k * np.asarray(x, dtype=float)
        return np.sin(kx) if self.kind == "sin" else np.cos(kx)

    def dpsi(self, x) -> np.ndarray:
        kx = self.k * np.asarray(x, dtype=float)
        return self.k * np.cos(kx) if self.kind == "sin" else -self.k * np.sin(kx)

    def ddpsi(self, x) -> np.ndarray:
        return -self.k ** 2 * self.psi(x)


def axial_mode(boundary, n: int, length: float) -> AxialMode:
    """Axial mode ``n`` (>= 1) for the axial counterpart of the bending supports:
    pinned-pinned, clamped-clamped -> fixed-fixed ``sin(n pi x / l)``; clamped-free ->
    fixed-free ``sin((2n - 1) pi x / (2 l))``; free-free -> ``cos(n pi x / l)`` (rigid
    translation excluded)."""
    boundary = _boundary(boundary)
    n, length = _check_mode(n, length)
    if boundary is Boundary.CLAMPED_FREE:
        return AxialMode(boundary, n, length, (2 * n - 1) * math.pi / (2 * length), "sin")
    kind = "cos" if boundary is Boundary.FREE_FREE else "sin"
    return AxialMode(boundary, n, length, n * math.pi / length, kind)


# --------------------------------------------------------------------------- section
@dataclass(frozen=True)
class SectionProperties:
    area: float                     # A (m^2)
    second_moment_y: float          # I_y = ∫ z² dA (m^4): bending in z
    second_moment_z: float          # I_z = ∫ y² dA (m^4): bending in y
    polar_moment: float             # I_y + I_z (m^4), the polar moment of area (mass)
    torsion_constant: float = 0.0   # J (m^4) of G J (round: I_p; rectangle: Roark; general: as given)

    @property
    def second_moment(self) -> float:
        """I of an axisymmetric section (I_y = I_z); ModelError otherwise."""
        if abs(self.second_moment_y - self.second_moment_z) > 1e-12 * self.polar_moment:
            raise ModelError("the section is not axisymmetric (I_y != I_z): no single second moment")
        return self.second_moment_y

    def bending(self, direction: str) -> float:
        """The second moment that resists bending in body direction 'y' (I_z) or 'z' (I_y)."""
        return self.second_moment_z if direction == "y" else self.second_moment_y


def section_properties(section: Section) -> SectionProperties:
    """Circle: ``A = pi d^2 / 4``, ``I = pi d^4 / 64``; annulus: ``A = pi (d_o^2 - d_i^2) / 4``,
    ``I = pi (d_o^4 - d_i^4) / 64``; rectangle w (y) x h (z): ``A = w h``, ``I_z = h w^3 / 12``,
    ``I_y = w h^3 / 12`` and the torsion constant ``J = a b^3 (1/3 - 0.21 (b/a)(1 - b^4 / (12 a^4)))``
    (a >= b the sides; Roark's Formulas for Stress and Strain, table 10.7, within 4 %); general: as
    given (J = I_y + I_z if no polar_moment)."""
    r_i, r_o = section_radii(section)
    if section.kind == "general":
        iy, iz = float(section.second_moment_y), float(section.second_moment_z)
        return SectionProperties(float(section.area), iy, iz, iy + iz, float(section.polar_moment) or iy + iz)
    if section.kind == "rectangle":
        w, h = float(section.width), float(section.height)
        a, b = max(w, h), min(w, h)
        J = a * b ** 3 * (1.0 / 3.0 - 0.21 * (b / a) * (1.0 - b ** 4 / (12.0 * a ** 4)))
        return SectionProperties(w * h, w * h ** 3 / 12.0, h * w ** 3 / 12.0, w * h * (w * w + h * h) / 12.0, J)
    area = math.pi * (r_o ** 2 - r_i ** 2)
    second = math.pi * (r_o ** 4 - r_i ** 4) / 4.0
    return SectionProperties(area, second, second, 2.0 * second, 2.0 * second)


# --------------------------------------------------------------------------- shape set
_SUPPORTS = {Boundary.PINNED_PINNED: ("pinned", "pinned"), Boundary.CLAMPED_FREE: ("clamped", None),
             Boundary.CLAMPED_CLAMPED: ("clamped", "clamped"), Boundary.FREE_FREE: (None, None)}


class BeamShapeSet(ShapeSet):
    """Shape functions ``S(x, y, z)`` (3 x n_f) of a beam-like body from analytic modes.

    Columns in ``names`` order (``coordinate_names(modes)``): axial k -> ``[psi_k(x), 0, 0]``;
    bending y.k -> ``[-y phi_k'(x), phi_k(x), 0]``; z.k -> ``[-z phi_k'(x), 0, phi_k(x)]``, where
    the ``-y phi'`` / ``-z phi'`` terms (plane sections tilting with the slope, the seed paper's
    S_t of eq. 34) are present only for ``rotary_inertia == 'linear'``.

    Parameters
    ----------
    modes : BeamModes
    geometry : Geometry
    material : Material
    """

    def __init__(self, modes: BeamModes, geometry: Geometry, material: Material):
        problems = []
        boundary = rotary = None
        try:
            boundary = _boundary(modes.boundary)
        except ModelError as exc:
            problems.append(str(exc))
        try:
            rotary = RotaryInertia(modes.rotary_inertia)
        except ValueError:
            problems.append(f"Invalid rotary_inertia {modes.rotary_inertia!r}. Valid values: "
                            f"{[r.value for r in RotaryInertia]}")
        for key in ("axial", "bending"):
            v = getattr(modes, key)
            if isinstance(v, bool) or int(v) != v or v < 0:
                problems.append(f"{key}: expected a number of modes >= 0, got {v!r}")
        bad = [d for d in modes.bending_directions if d not in ("y", "z")]
        if bad or len(set(modes.bending_directions)) != len(modes.bending_directions):
            problems.append(f"bending_directions: invalid {list(modes.bending_directions)}. "
                            "Valid directions: ['y', 'z'] (each at most once)")
        if not (np.isfinite(material.youngs_modulus) and material.youngs_modulus > 0.0):
            problems.append(f"youngs_modulus: expected a positive modulus (Pa), got "
                            f"{material.youngs_modulus!r}")
        try:
            props = section_properties(geometry.section)
        except ModelError as exc:
            problems.append(str(exc))
        if modes.geometric_stiffening and not modes.bending:
            problems.append("geometric_stiffening: this shape set has no second-order field to stiffen "
                            "(the axial shortening comes from bending modes; bending is 0)")
        if problems:
            raise ModelError("\n".join(problems))
        self.modes = modes
        self.geometry = geometry
        self.material = material
        self.boundary = boundary
        self.rotary_inertia = rotary
        self.directions = tuple(d for d in ("y", "z") if d in modes.bending_directions)
        coords = [Coordinate(f"axial.{k}", CoordinateKind.AXIAL, "x", k) for k in range(1, modes.axial + 1)]
        for d in self.directions:
            coords += [Coordinate(f"{d}.{k}", CoordinateKind.BENDING, d, k)
                       for k in range(1, modes.bending + 1)]
        self.coordinates = tuple(coords)
        assert self.names == modes.names()
        length = float(geometry.length)
        self.axial_modes = tuple(axial_mode(boundary, k, length) for k in range(1, modes.axial + 1))
        self.bending_modes = tuple(bending_mode(boundary, k, length)
                                   for k in range(1, modes.bending + 1)) if self.directions else ()
        self._props = props

    @classmethod
    def size_estimate(cls, modes: BeamModes, geometry: Geometry) -> tuple[int, int]:
        """(n_f, quadrature points) of the shape set a description would build, without building it
        (for the memory estimate of a run): wavenumbers from the modes' asymptotic roots."""
        from ..numerics.quadrature import POINTS_PER_SEGMENT, line_segments, section_rule
        n_f = int(modes.axial) + int(modes.bending) * len(modes.bending_directions)
        L = float(geometry.length)
        kappa = max(modes.axial * math.pi, (modes.bending + 0.5) * math.pi) / L if L > 0 else 0.0
        n_x = POINTS_PER_SEGMENT * line_segments(L, kappa)
        return n_f, n_x * len(section_rule(geometry.section)[1])

    @property
    def max_wavenumber(self) -> float:
        """Largest wavenumber (1/m) among the modes (``beta`` or ``k``); size quadrature with it."""
        ks = [m.k for m in self.axial_modes] + [m.beta for m in self.bending_modes]
        return max(ks, default=0.0)

    def section_properties(self) -> SectionProperties:
        return self._props

    def volume_rule(self) -> tuple[np.ndarray, np.ndarray]:
        """Points (n_p, 3) and volume weights (n_p,) over the beam, exact for the invariants."""
        return volume_rule(self.geometry, max_wavenumber=self.max_wavenumber)

    def contains(self, points, *, rtol: float = 1e-9) -> np.ndarray:
        """True where points lie within 0 <= x <= length and within the outer radius of the section's
        centre (a hollow section's bore included: its plane moves with the section)."""
        return self.geometry.contains(points, rtol)

    def supports(self) -> list[tuple[np.ndarray, str]]:
        L = float(self.geometry.length)
        oy, oz = self.geometry.section.offset
        return [(np.array([x, oy, oz]), kind) for x, kind in zip((0.0, L), _SUPPORTS[self.boundary])
                if kind is not None]

    def rotations(self, points) -> np.ndarray:
        """Ψ (n_p, 3, n_f): the small rotation of the section through each point per unit coordinate
        (y.k: (0, 0, φ_k'), z.k: (0, −φ_k', 0), axial: 0), whatever ``rotary_inertia`` says."""
        return self.section_rotations(points)[0]

    def _blocks(self) -> list[tuple[slice, str]]:
        """(column slice, 'axial' | 'y' | 'z') in ``names`` order."""
        out, start = [], 0
        n_a, n_b = len(self.axial_modes), len(self.bending_modes)
        if n_a:
            out.append((slice(0, n_a), "axial"))
        start = n_a
        for d in self.directions:
            if n_b:
                out.append((slice(start, start + n_b), d))
            start += n_b
        return out

    def evaluate(self, points) -> np.ndarray:
        """Shape matrices at body points.

        Parameters
        ----------
        points : array_like, shape (n_p, 3)
            Body coordinates (x, y, z) (m) inside the undeformed volume.

        Returns
        -------
        S : ndarray, shape (n_p, 3, n_f)
            Displacement (m) per unit elastic coordinate.
        """
        p = np.asarray(points, dtype=float)
        if p.ndim != 2 or p.shape[1] != 3:
            raise ValueError(f"evaluate: expected points of shape (n_p, 3), got {p.shape}")
        x = p[:, 0]
        S = np.zeros((p.shape[0], 3, self.n_f))
        phi = dphi = None
        if self.bending_modes:
            phi = np.stack([m.phi(x) for m in self.bending_modes], axis=1)
            if self.rotary_inertia is not RotaryInertia.NONE:
                dphi = np.stack([m.dphi(x) for m in self.bending_modes], axis=1)
        for cols, kind in self._blocks():
            if kind == "axial":
                S[:, 0, cols] = np.stack([m.psi(x) for m in self.axial_modes], axis=1)
                continue
            oy, oz = self.geometry.section.offset             # lever arm from the section centroid
            row, coord = (1, p[:, 1] - oy) if kind == "y" else (2, p[:, 2] - oz)
            S[:, row, cols] = phi
            if dphi is not None:
                S[:, 0, cols] = -coord[:, None] * dphi
        return S

    @property
    def has_second_order(self) -> bool:
        """True if the shape set carries second-order displacements (``rotary_inertia: consistent``
        and/or ``geometric_stiffening``)."""
        return self.rotary_inertia is RotaryInertia.CONSISTENT or self.geometric_stiffening

    @property
    def geometric_stiffening(self) -> bool:
        return bool(self.modes.geometric_stiffening)

    @property
    def supports_geometric_stiffening(self) -> bool:
        """The axial shortening field exists only with bending modes."""
        return bool(self.bending_modes)

    def shortening(self, x) -> np.ndarray:
        """C (n_x, n_f, n_f) with C_ab(x) = ∫₀ˣ (v_a′ v_b′ + w_a′ w_b′) dξ: the axial shortening of the
        bent beam's centroidal line, ū2_x(x) = −½ qᵀ C(x) q (inextensible centroid, the section carried
        along rigidly). Measured from x = 0 (the clamped end of a clamped-free beam; for other supports
        a choice of the body frame's origin along x). Each interval [0, x] gets the composite
        Gauss-Legendre rule of the whole length scaled to it, so every C(x) is exact to round-off."""
        x = np.atleast_1d(np.asarray(x, float))
        n = self.n_f
        C = np.zeros((x.size, n, n))
        if not self.bending_modes:
            return C
        L = float(self.geometry.length)
        t, w_t = line_rule(L, self.max_wavenumber)                      # on [0, L]
        xi = x[:, None] * (t / L)[None, :]                              # (n_x, n_in) on [0, x]
        w = x[:, None] * (w_t / L)[None, :]
        d = np.stack([m.dphi(xi) for m in self.bending_modes], axis=-1)   # (n_x, n_in, n_b)
        dw = d * w[..., None]
        block = np.einsum("xpa,xpb->xab", dw, d)
        block = 0.5 * (block + block.transpose(0, 2, 1))
        for cols, kind in self._blocks():
            if kind != "axial":
                C[:, cols, cols] = block
        return C

    def section_rotations(self, points) -> tuple[np.ndarray, np.ndarray]:
        """Small rotation of the cross-section per unit coordinate and the lever arm of each point.

        Returns psi (n_p, 3, n_f): rotation vector of the section through each point (y.k: (0, 0, φ_k'),
        z.k: (0, −φ_k', 0), axial: 0), and s (n_p, 3): the point's position in its section relative to
        the centroid, (0, y − o_y, z − o_z). To first order a point moves by ψ × s (the −y φ' terms of
        ``evaluate``); to second order it also moves by ½ ψ × (ψ × s), towards the axis.
        """
        p = np.asarray(points, dtype=float)
        x = p[:, 0]
        oy, oz = self.geometry.section.offset
        s = np.zeros_like(p)
        s[:, 1] = p[:, 1] - oy
        s[:, 2] = p[:, 2] - oz
        psi = np.zeros((p.shape[0], 3, self.n_f))
        if self.bending_modes:
            dphi = np.stack([m.dphi(x) for m in self.bending_modes], axis=1)
            for cols, kind in self._blocks():
                if kind == "y":
                    psi[:, 2, cols] = dphi
                elif kind == "z":
                    psi[:, 1, cols] = -dphi
        return psi, s

    def second_order_work(self, points, mass_weights, fields) -> np.ndarray:
        """Γ[f] = ∫ρ F_f · 𝒮 dV (n_fields, n_f, n_f) for the second-order displacement ū2 = ½ qᵀ𝒮q.

        ``fields`` (n_fields, n_p, 3) are vector fields over the points (e.g. the reference
        acceleration of undeformed points per unit coefficient); ``mass_weights`` (n_p,) are ρ dV.

        Two fields add up, each present if asked for:
        - tilting sections (``rotary_inertia: consistent``): ū2 = ½ ψ × (ψ × s), 𝒮_ab = sym(ψ_a × (ψ_b × s));
          by ψ_a × (ψ_b × s) = ψ_b (ψ_a·s) − s (ψ_a·ψ_b): F·𝒮_ab = sym[(F·ψ_b)(ψ_a·s) − (F·s)(ψ_a·ψ_b)];
        - geometric stiffening: ū2 = −½ qᵀC(x)q e_x (``shortening``), F·𝒮_ab = −F_x C_ab(x); the points
          of one station share C, so it is evaluated once per distinct x.
        """
        fields = np.asarray(fields, float)
        w = np.asarray(mass_weights, float)
        if self.rotary_inertia is RotaryInertia.CONSISTENT:
            out = tilt_work(*self.section_rotations(points), w, fields)
        else:
            out = np.zeros((fields.shape[0], self.n_f, self.n_f))
        if self.geometric_stiffening and self.bending_modes:
            x = np.asarray(points, float)[:, 0]
            xs, inverse = np.unique(x, return_inverse=True)
            C = self.shortening(xs)                                        # (n_s, n_f, n_f)
            moments = np.stack([np.bincount(inverse, weights=w * F[:, 0], minlength=xs.size)
                                for F in fields])                          # ∫ρ F_x per station
            out -= np.einsum("fs,sab->fab", moments, C)
        return out

    def stiffness(self) -> np.ndarray:
        """Modal stiffness ``k_ff`` (n_f, n_f), symmetric, in N/m.

        Axial block ``E A int psi_a' psi_b' dx``; bending blocks ``E I int phi_a'' phi_b'' dx`` per
        direction; no axial-bending or y-z coupling. Integrated with ``line_rule`` sized for the
        highest mode (exact to round-off).
        """
        E = float(self.material.youngs_modulus)
        x, w = line_rule(self.geometry.length, self.max_wavenumber)
        k_ff = np.zeros((self.n_f, self.n_f))
        for cols, kind in self._blocks():
            if kind == "axial":
                g, scale = np.stack([m.dpsi(x) for m in self.axial_modes], axis=1), E * self._props.area
            else:
                g, scale = np.stack([m.ddphi(x) for m in self.bending_modes], axis=1), \
                    E * self._props.bending(kind)
            block = scale * (g * w[:, None]).T @ g
            k_ff[cols, cols] = 0.5 * (block + block.T)
        return k_ff


from . import SHAPES  # noqa: E402  (registration; the registry lives in the package)

SHAPES.register("beam_modes")(BeamShapeSet)
