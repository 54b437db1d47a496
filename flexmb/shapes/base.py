"""The shape-set interface: what every family of shape functions gives the engine.

A shape set describes the deformation field of one flexible body, ū = ū0 + S(ū0) q_f, over the
body's volume, and everything that follows from it:

- ``coordinates``: per elastic coordinate its name, kind (axial, bending, torsion) and direction; the
  engine and the plots ask these, never the names;
- ``evaluate(points)`` S (n_p, 3, n_f) and ``rotations(points)`` Ψ (n_p, 3, n_f), the small rotation of
  the material (a section of a beam) at body points: a marker at P moves by S(P) q_f and turns by
  Ψ(P) q_f;
- ``stiffness()`` k_ff, ``volume_rule()`` the quadrature points and weights over the body's volume that
  integrate its inertia invariants exactly (``mass_rule`` adds concentrated parts such as rigid disks), and optionally second-order displacements
  (``has_second_order``, ``second_order_work``);
- ``contains(points)`` whether points lie in (or on) the volume the shapes are defined over, and
  ``supports()`` how the body's ends are held (for drawing).
"""
from __future__ import annotations

from dataclasses import dataclass
from enum import StrEnum

import numpy as np


class CoordinateKind(StrEnum):
    AXIAL = "axial"
    BENDING = "bending"
    TORSION = "torsion"


@dataclass(frozen=True)
class Coordinate:
    """One elastic coordinate: ``name`` (e.g. 'y.2'), ``kind``, ``direction`` of the displacement in
    body axes ('x', 'y', 'z'; for torsion the axis) and ``order`` (mode number within its family)."""
    name: str
    kind: CoordinateKind
    direction: str
    order: int


class ShapeSet:
    """Base class of shape sets (see the module docstring)."""
    type_name: str
    coordinates: tuple[Coordinate, ...] = ()

    @property
    def names(self) -> tuple[str, ...]:
        return tuple(c.name for c in self.coordinates)

    @property
    def n_f(self) -> int:
        return len(self.coordinates)

    def evaluate(self, points) -> np.ndarray:
        raise NotImplementedError

    def rotations(self, points) -> np.ndarray:
        raise NotImplementedError

    def stiffness(self) -> np.ndarray:
        raise NotImplementedError

    def volume_rule(self) -> tuple[np.ndarray, np.ndarray]:
        raise NotImplementedError

    def contains(self, points, *, rtol: float = 1e-9) -> np.ndarray:
        raise NotImplementedError

    def mass_rule(self, density: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(points (n_p, 3), mass weights (n_p,) kg, S (n_p, 3, n_f)) that integrate the body's inertia
        invariants exactly: the volume rule with the density, unless the set carries concentrated parts
        (a finite-element shaft's rigid disks)."""
        pts, wts = self.volume_rule()
        return pts, np.asarray(wts, float) * density, self.evaluate(pts)

    def supports(self) -> list[tuple[np.ndarray, str]]:
        """(point, 'pinned' | 'clamped') of each held end, body reference coordinates."""
        return []

    @property
    def rigid_coordinates(self) -> tuple[str, ...]:
        """Names of coordinates that are rigid motions of the body (no strain: a finite-element body's
        translation and tilt that no support holds); none for modes of a held or free-free beam."""
        return ()

    @property
    def has_second_order(self) -> bool:
        return False

    def second_order_work(self, points, mass_weights, fields) -> np.ndarray:
        return np.zeros((np.shape(fields)[0], self.n_f, self.n_f))

    @property
    def geometric_stiffening(self) -> bool:
        """Whether the set carries the second-order shortening field (asked for by its description)."""
        return False

    @property
    def supports_geometric_stiffening(self) -> bool:
        """Whether the set has a second-order shortening field to offer."""
        return False

    def pairs(self, kind: CoordinateKind = CoordinateKind.BENDING) -> list[tuple[int, int]]:
        """Index pairs (y-coordinate, z-coordinate) of the same order and kind: the two planes of an
        axisymmetric body's bending (used for whirl directions and axisymmetry)."""
        by = {(c.kind, c.order): i for i, c in enumerate(self.coordinates) if c.direction == "y"}
        out = []
        for i, c in enumerate(self.coordinates):
            if c.direction == "z" and c.kind is kind and (kind, c.order) in by:
                out.append((by[(kind, c.order)], i))
        return sorted(out)


def gamma_fields(u0: np.ndarray) -> np.ndarray:
    """The 15 unit fields of the zeroth-order reference acceleration a0(ū0) = a + ᾱ × ū0 + ω̃² ū0,
    per coefficient: e_i (for a_i), ẽ_k ū0 (for ᾱ_k), e_i ū0_j (for W_ij = (ω̃²)_ij, i-major);
    shape (15, n_p, 3)."""
    n = len(u0)
    F = np.zeros((15, n, 3))
    for i in range(3):
        F[i, :, i] = 1.0
        F[3 + i] = np.cross(np.eye(3)[i], u0)
        for j in range(3):
            F[6 + 3 * i + j, :, i] = u0[:, j]
    return F


def tilt_work(psi: np.ndarray, s: np.ndarray, mass_weights: np.ndarray, fields: np.ndarray) -> np.ndarray:
    """Γ[f] = ∫ρ F_f·𝒮 dV (n_fields, n_f, n_f) of the second-order displacement of points carried by small
    rotations: a point at arm s from the centre of the part that turns by ψ q (a beam's section, a rigid
    disk) moves by ψ × s to first order and by ½ (ψq) × ((ψq) × s) to second (towards the axis), so
    𝒮_ab = sym(ψ_a × (ψ_b × s)) and, by ψ_a × (ψ_b × s) = ψ_b (ψ_a·s) − s (ψ_a·ψ_b),
    F·𝒮_ab = sym[(F·ψ_b)(ψ_a·s) − (F·s)(ψ_a·ψ_b)].

    psi (n_p, 3, n_f), s (n_p, 3), mass_weights (n_p,) ρ dV, fields (n_fields, n_p, 3)."""
    w = np.asarray(mass_weights, float)
    fields = np.asarray(fields, float)
    n_p, _, n_f = psi.shape
    ps = np.matmul(s[:, None, :], psi)[:, 0] * w[:, None]           # ρ dV ψ_a·s   (n_p, n_f)
    pf = np.matmul(fields[:, :, None, :], psi[None])[:, :, 0]        # F·ψ_b        (n_fields, n_p, n_f)
    X = np.matmul(ps.T[None], pf)                                   # ∫ (ψ_a·s)(F·ψ_b), batched over fields
    wf = (fields * s[None]).sum(axis=-1) * w[None, :]               # ρ dV F·s     (n_fields, n_p)
    for i in range(3):                                              # ∫ (F·s)(ψ_a·ψ_b) subtracted, per axis
        c = np.flatnonzero(np.abs(psi[:, i, :]).max(axis=0) > 0)   # over the coordinates that turn about it
        if c.size:
            B = psi[:, i, c]
            X[:, c[:, None], c[None, :]] -= np.matmul(B.T[None] * wf[:, None, :], B[None])
    return 0.5 * (X + X.transpose(0, 2, 1))
