"""``beam_fe``: shape functions of a stepped shaft from 3-D beam finite elements, reduced to a few coordinates.

The model. Nodes along the body's x axis (segment ends and equal elements within each segment), six degrees
of freedom per node in body axes, (u, v, w, θx, θy, θz): displacements and small rotations of the section. In
each element the axial displacement u and the twist θx are linear; each bending plane (v, θz) and (w, −θy) uses
the element of ``flexmb.shapes.beam_elements`` (Timoshenko's interdependent interpolation with the shear parameter
Φ = 12 E I / (κ G A h²) of that plane, or Φ = 0 for Euler–Bernoulli). A material point at (x, y, z) of the section
moves as the section does, rigidly:

    ū(x, y, z) = (u − y θz + z θy,  v − z θx,  w + y θx)        (no warping; rotary inertia always present)

Rigid disks turn with the section at their position: a point r from the section's centre moves by
(u, v, w) + θ × r. Stiffness: EA, GJ (J the section's torsion constant) and the bending elements; mass: the
volume integral of ρ ūᵀū with the element shape functions (Gauss–Legendre along each element, exact for the
polynomial degrees involved, times the section rules of ``flexmb.numerics.quadrature``), so it equals the consistent
element matrices of Friswell et al. (2010, §5.4) — a test checks this — plus the disks.

Reduction, one family at a time (axial u; torsion θx; bending y: v, θz; bending z: w, θy), which a straight shaft
with centred sections keeps uncoupled, with the supported degrees of freedom held:
- ``modes``: the lowest modes of the held shaft; whatever rigid motion the supports leave (a shaft on bearings
  modelled as force elements keeps its translation and tilt relative to the reference frame) is included
  exactly, as the first coordinates;
- ``craig_bampton``: the interface nodes' degrees of freedom with their static constraint modes
  (Ψ = −K_II⁻¹K_IB) and the lowest ``modes`` fixed-interface modes. The reduced basis is then diagonalised
  (its own modes: coordinates stay modal, and the interface nodes still move exactly as the full model's
  static response to interface forces).
Each coordinate is scaled to a largest nodal translation (axial: u; torsion: θx in rad; bending: v or w) of
1, the extreme nearest x = 0 positive. An axisymmetric shaft gets the same z-plane shapes as y-plane ones
(mapped), so that its y/z pairs are exactly axisymmetric. The disks' unbalance (``offset``) is left out of
the reduction (the basis of the balanced rotor) and kept in the inertia invariants.

The invariants of the FFR body follow from ``mass_rule``: the quadrature points of the shaft with their mass
weights and shape matrices S(P) = (element interpolation) · (reduced basis), and six points per disk with the
disk's mass, centre of mass and inertia moved by its rigid attachment (module ``_disk_cloud``).
"""
from __future__ import annotations

import math

import numpy as np

from ..errors import ModelError
from ..numerics.quadrature import gauss_legendre, section_rule
from ..numerics.rotations import skew
from ..description.spec import BeamFE, BeamTheory, Geometry, Material, Reduction
from . import SHAPES
from .base import Coordinate, CoordinateKind, ShapeSet, tilt_work
from .beam_modes import section_properties
from .beam_elements import interpolation, stiffness as bending_stiffness

GAUSS_POINTS = 6
"""Gauss-Legendre points per element: exact to degree 11 (products of two cubics times x² at most)."""

FAMILIES = ("axial", "torsion", "y", "z")
_COMPONENTS = {"axial": (0,), "torsion": (3,), "y": (1, 5), "z": (2, 4)}     # nodal DOFs of each family
_DIRECTION_INDEX = {d: i for i, d in enumerate(("x", "y", "z", "rx", "ry", "rz"))}
_KIND = {"axial": CoordinateKind.AXIAL, "torsion": CoordinateKind.TORSION, "y": CoordinateKind.BENDING,
         "z": CoordinateKind.BENDING}
_DIRECTION = {"axial": "x", "torsion": "x", "y": "y", "z": "z"}


def shear_coefficient(section, nu: float) -> float:
    """Timoshenko shear coefficient κ (Cowper 1966, *J. Appl. Mech.* 33, table 1): solid circle
    6(1 + ν)/(7 + 6ν); hollow circle, m = d_i/d_o, 6(1 + ν)(1 + m²)² / ((7 + 6ν)(1 + m²)² + (20 + 12ν)m²);
    rectangle 10(1 + ν)/(12 + 11ν). A general section needs it given (``shear_coefficient``)."""
    if section.kind == "rectangle":
        return 10.0 * (1 + nu) / (12.0 + 11.0 * nu)
    if section.kind in ("circle", "annulus"):
        m2 = (float(section.inner_diameter) / float(section.outer_diameter)) ** 2
        return 6.0 * (1 + nu) * (1 + m2) ** 2 / ((7 + 6 * nu) * (1 + m2) ** 2 + (20 + 12 * nu) * m2)
    raise ModelError("shear_coefficient: a general section has no shear coefficient of its own; give "
                     "shapes.beam_fe.shear_coefficient (or use theory: euler_bernoulli)")


def element_field(xi, h: float, phi_y: float, phi_z: float) -> np.ndarray:
    """N (n, 6, 12): the section's (u, v, w, θx, θy, θz) at local coordinates xi in [0, 1] of an element of
    length h, per element DOF (node 1's six, then node 2's)."""
    xi = np.atleast_1d(np.asarray(xi, float))
    N = np.zeros((xi.size, 6, 12))
    lin = np.stack([1.0 - xi, xi], axis=-1)
    N[:, 0, [0, 6]] = lin
    N[:, 3, [3, 9]] = lin
    Nw, Nt = interpolation(xi, h, phi_y)                    # plane y: (v, θz) = element (w, θ)
    N[:, 1, [1, 5, 7, 11]] = Nw
    N[:, 5, [1, 5, 7, 11]] = Nt
    Nw, Nt = interpolation(xi, h, phi_z)                    # plane z: (w, −θy) = element (w, θ)
    sgn = np.array([1.0, -1.0, 1.0, -1.0])
    N[:, 2, [2, 4, 8, 10]] = Nw * sgn
    N[:, 4, [2, 4, 8, 10]] = -Nt * sgn
    return N


def point_field(N: np.ndarray, yz: np.ndarray) -> np.ndarray:
    """(n, 3, k): displacement of points at section coordinates yz (n, 2) from the section fields N (n, 6, k):
    (u − y θz + z θy, v − z θx, w + y θx)."""
    y, z = yz[:, 0, None], yz[:, 1, None]
    P = np.empty((N.shape[0], 3, N.shape[2]))
    P[:, 0] = N[:, 0] - y * N[:, 5] + z * N[:, 4]
    P[:, 1] = N[:, 1] - z * N[:, 3]
    P[:, 2] = N[:, 2] + y * N[:, 3]
    return P


def _disk_cloud(disk) -> tuple[np.ndarray, np.ndarray]:
    """Six points (relative to the disk's section centre) and masses with the disk's mass, centre of mass
    (its offset) and inertia diag(I_p, I_d, I_d) about it: m/6 each at ±a e_x, ±r e_y, ±r e_z with
    r² = 3 I_p / (2 m) and a² = 3 (I_d − I_p/2) / m."""
    m, Ip, Id = float(disk.mass), float(disk.polar_inertia), float(disk.diametral_inertia)
    r = math.sqrt(1.5 * Ip / m)
    a = math.sqrt(max(3.0 * (Id - 0.5 * Ip) / m, 0.0))
    pts = np.array([[a, 0, 0], [-a, 0, 0], [0, r, 0], [0, -r, 0], [0, 0, r], [0, 0, -r]], float)
    pts[:, 1:] += np.asarray(disk.offset, float)
    return pts, np.full(6, m / 6.0)


def disk_size(disk) -> tuple[float, float]:
    """(radius, thickness) (m) of the uniform solid disk with the disk's mass and inertias (drawing; the
    thickness at least a tenth of the radius, so that a thin disk stays visible)."""
    m = float(disk.mass)
    r = math.sqrt(2.0 * float(disk.polar_inertia) / m)
    h2 = 12.0 * (float(disk.diametral_inertia) - 0.5 * float(disk.polar_inertia)) / m
    return r, max(math.sqrt(max(h2, 0.0)), 0.1 * r)


class BeamFEShapeSet(ShapeSet):
    """Shape functions of a ``beam_fe`` body (see the module docstring).

    Attributes: ``nodes`` (n_n,) m; ``K``, ``M`` the full FE matrices (6 n_n)² (M of the balanced rotor, disks
    included); ``basis`` (6 n_n, n_f) the reduced coordinates' nodal vectors; ``frequencies`` of the held,
    non-rotating shaft (rad/s), per family in coordinate order.
    """

    def __init__(self, spec: BeamFE, geometry: Geometry, material: Material):
        self.spec = spec
        self.geometry = geometry
        self.material = material
        E, G = float(material.youngs_modulus), float(material.shear_modulus)
        problems = []
        needs_g = spec.theory is BeamTheory.TIMOSHENKO or spec.torsion > 0
        if needs_g and not G > 0:
            problems.append("material.shear_modulus: expected a positive shear modulus (Pa) for "
                            + ("the Timoshenko shear" if spec.theory is BeamTheory.TIMOSHENKO else "torsion")
                            + ", got none")
        if problems:
            raise ModelError("\n".join(problems))
        nu = E / (2.0 * G) - 1.0 if G > 0 else 0.0
        self.nodes = spec.nodes()
        n_n = len(self.nodes)
        self.n_dof = 6 * n_n
        # elements: (node index, length, section, properties, Φ_y, Φ_z)
        self.elements = []
        i = 0
        for seg in spec.segments:
            props = section_properties(seg.section)
            h = seg.length / seg.elements
            kappa = 0.0
            if spec.theory is BeamTheory.TIMOSHENKO:
                kappa = spec.shear_coefficient or shear_coefficient(seg.section, nu)
            for _ in range(seg.elements):
                phi_y = phi_z = 0.0
                if kappa:
                    phi_y = 12.0 * E * props.second_moment_z / (kappa * G * props.area * h * h)
                    phi_z = 12.0 * E * props.second_moment_y / (kappa * G * props.area * h * h)
                self.elements.append((i, h, seg.section, props, phi_y, phi_z))
                i += 1
        self._dofs = np.array([np.arange(6 * e, 6 * e + 12) for e in range(len(self.elements))], int)
        self._shaft_rule()
        self.K = self._stiffness(E, G)
        self.M = self._mass(balanced=True)
        self._reduce()

    # ------------------------------------------------------------------ element quadrature
    def _shaft_rule(self) -> None:
        """Quadrature over the shaft: points (n_p, 3), volume weights (n_p,), element of each point and its
        section fields P (n_p, 3, 12) (point displacement per element DOF)."""
        t, w = gauss_legendre(GAUSS_POINTS)
        xi, wx = 0.5 * (t + 1.0), 0.5 * w
        pts, wts, elem, P, Ns = [], [], [], [], []
        for e, (i, h, sec, _, py, pz) in enumerate(self.elements):
            yz, ws = section_rule(sec, degree=4)
            N = element_field(xi, h, py, pz)                             # (g, 6, 12)
            x0 = self.nodes[i]
            n_g, n_s = len(xi), len(ws)
            Nrep = np.repeat(N, n_s, axis=0)                              # (g n_s, 6, 12), x-major
            YZ = np.tile(yz, (n_g, 1))
            P.append(point_field(Nrep, YZ))
            Ns.append(Nrep)
            p = np.empty((n_g * n_s, 3))
            p[:, 0] = np.repeat(x0 + h * xi, n_s)
            p[:, 1:] = YZ
            pts.append(p)
            wts.append(np.outer(h * wx, ws).ravel())
            elem.append(np.full(n_g * n_s, e))
        self._pts = np.concatenate(pts)
        self._wts = np.concatenate(wts)
        self._elem = np.concatenate(elem)
        self._P = np.concatenate(P)
        self._N = np.concatenate(Ns)

    def _stiffness(self, E: float, G: float) -> np.ndarray:
        K = np.zeros((self.n_dof, self.n_dof))
        T = np.diag([1.0, -1.0, 1.0, -1.0])
        for e, (i, h, _, props, py, pz) in enumerate(self.elements):
            ke = np.zeros((12, 12))
            bar = np.array([[1.0, -1.0], [-1.0, 1.0]]) / h
            ke[np.ix_([0, 6], [0, 6])] = E * props.area * bar
            ke[np.ix_([3, 9], [3, 9])] = G * props.torsion_constant * bar
            ke[np.ix_([1, 5, 7, 11], [1, 5, 7, 11])] = bending_stiffness(E, props.second_moment_z, h, py)
            ke[np.ix_([2, 4, 8, 10], [2, 4, 8, 10])] = T @ bending_stiffness(E, props.second_moment_y, h, pz) @ T
            d = self._dofs[e]
            K[np.ix_(d, d)] += ke
        return 0.5 * (K + K.T)

    def _disk_fields(self, balanced: bool):
        """Per disk: cloud points (6, 3) in body coordinates, masses (6,), element DOFs (12,), the points'
        displacement per element DOF (6, 3, 12) by rigid attachment to the section at the disk, that section's
        field N (6, 12) and the points' arms (6, 3) from its centre."""
        out = []
        for d in self.spec.disks:
            e, xi = self._locate(np.array([d.at]))
            i, h, _, _, py, pz = self.elements[e[0]]
            N = element_field(xi, h, py, pz)[0]                           # (6, 12) at the disk's section
            rel, m = _disk_cloud(d)
            if balanced:
                rel[:, 1:] -= np.asarray(d.offset, float)
            P = np.stack([N[:3] - skew(r) @ N[3:] for r in rel])          # u + θ × r
            pts = rel + np.array([d.at, 0.0, 0.0])
            out.append((pts, m, self._dofs[e[0]], P, N, rel))
        return out

    def _mass(self, balanced: bool) -> np.ndarray:
        rho = float(self.material.density)
        M = np.zeros((self.n_dof, self.n_dof))
        mw = rho * self._wts
        for e in range(len(self.elements)):
            sel = self._elem == e
            P = self._P[sel]
            Pf = P.reshape(-1, P.shape[2])
            me = (Pf * np.repeat(mw[sel], 3)[:, None]).T @ Pf                 # Σ_p m_p P_pᵀ P_p
            d = self._dofs[e]
            M[np.ix_(d, d)] += me
        for _, m, d, P, _, _ in self._disk_fields(balanced):
            Pf = P.reshape(-1, P.shape[2])
            M[np.ix_(d, d)] += (Pf * np.repeat(m, 3)[:, None]).T @ Pf
        return 0.5 * (M + M.T)

    def _locate(self, x) -> tuple[np.ndarray, np.ndarray]:
        """Element index and local coordinate in [0, 1] of positions x (m) along the shaft."""
        x = np.asarray(x, float)
        e = np.clip(np.searchsorted(self.nodes, x, side="right") - 1, 0, len(self.elements) - 1)
        h = np.array([self.elements[k][1] for k in e]) if np.ndim(e) else self.elements[int(e)][1]
        return e, np.clip((x - self.nodes[e]) / h, 0.0, 1.0)

    # ------------------------------------------------------------------ reduction
    def _family_dofs(self, fam: str) -> np.ndarray:
        return np.array([6 * i + c for i in range(len(self.nodes)) for c in _COMPONENTS[fam]], int)

    def _held_dofs(self) -> set:
        held = set()
        for i, x in enumerate(self.nodes):
            for d in self.spec.held(x):
                held.add(6 * i + _DIRECTION_INDEX[d])
        return held

    def _rigid(self, fam: str, free: np.ndarray) -> np.ndarray:
        """The family's rigid motions (over its free DOFs) that the supports allow, (n_free, r)."""
        dofs = self._family_dofs(fam)
        x = self.nodes
        if fam in ("axial", "torsion"):
            R = np.ones((len(dofs), 1))
        else:
            tilt = 1.0 if fam == "y" else -1.0                # θz = v', θy = −w'
            R = np.zeros((len(dofs), 2))
            R[0::2, 0] = 1.0
            R[0::2, 1] = x - 0.5 * x[-1]
            R[1::2, 1] = tilt
        keep = np.isin(dofs, free)
        Rh = R[~keep]
        if len(Rh):
            _, sv, vh = np.linalg.svd(Rh)
            rank = int(np.sum(sv > 1e-12 * max(sv.max(), 1.0)))
            R = R @ vh[rank:].T
        return R[keep]

    def _family_basis(self, fam: str, count: int, held: set) -> tuple[np.ndarray, np.ndarray]:
        """(Φ (n_fam_dofs, count), ω (count,)) of one family (see the module docstring)."""
        dofs = self._family_dofs(fam)
        free = np.array([d for d in dofs if d not in held], int)
        if count > len(free):
            raise ModelError(f"shapes.beam_fe: {count} {fam} coordinates asked for, but the {fam} family has only "
                             f"{len(free)} free degrees of freedom (refine the elements or ask for fewer)")
        K, M = self.K[np.ix_(free, free)], self.M[np.ix_(free, free)]
        import scipy.linalg
        if self.spec.method is Reduction.CRAIG_BAMPTON and self.spec.interfaces:
            at = [int(np.argmin(np.abs(self.nodes - x))) for x in self.spec.interfaces]
            bset = {6 * i + c for i in at for c in _COMPONENTS[fam]}
            B = np.array([k for k, d in enumerate(free) if d in bset], int)
            I = np.array([k for k, d in enumerate(free) if d not in bset], int)
            n_modes = count - len(B)
            if n_modes > len(I):
                raise ModelError(f"shapes.beam_fe: {n_modes} fixed-interface {fam} modes asked for, but only "
                                 f"{len(I)} interior degrees of freedom (refine the elements or ask for fewer)")
            T = np.zeros((len(free), len(B) + n_modes))
            if len(B):
                T[B, :len(B)] = np.eye(len(B))
                if len(I):
                    T[np.ix_(I, np.arange(len(B)))] = -np.linalg.solve(K[np.ix_(I, I)], K[np.ix_(I, B)])
            if n_modes:
                _, V = scipy.linalg.eigh(K[np.ix_(I, I)], M[np.ix_(I, I)], subset_by_index=(0, n_modes - 1))
                T[np.ix_(I, np.arange(len(B), len(B) + n_modes))] = V
            lam, V = scipy.linalg.eigh(T.T @ K @ T, T.T @ M @ T)
            Phi = T @ V
        else:
            lam, Phi = scipy.linalg.eigh(K, M, subset_by_index=(0, count - 1))
            R = self._rigid(fam, free)
            r = min(R.shape[1], count)
            if R.shape[1]:
                # the rigid motions exactly (eigh mixes a degenerate zero cluster with round-off)
                G = R.T @ M @ R
                R = R @ np.linalg.inv(np.linalg.cholesky(G)).T
                Phi[:, :r] = R[:, :r]
                lam[:r] = 0.0
        full = np.zeros((len(dofs), count))
        full[np.isin(dofs, free)] = Phi
        return self._normalise(fam, full), np.sqrt(np.maximum(lam, 0.0))

    @staticmethod
    def _normalise(fam: str, Phi: np.ndarray) -> np.ndarray:
        lead = Phi[0::2] if fam in ("y", "z") else Phi                   # the nodes' translations (twist)
        out = Phi.copy()
        for k in range(Phi.shape[1]):
            a = np.abs(lead[:, k])
            big = a.max()
            if big == 0.0:
                continue
            first = int(np.flatnonzero(a >= big * (1.0 - 1e-9))[0])
            out[:, k] *= 1.0 / lead[first, k]
        return out

    def _mirrored(self, held: set) -> bool:
        """Whether the z plane's bending problem is the y plane's mapped by (w, −θy) ↔ (v, θz)."""
        y, z = self._family_dofs("y"), self._family_dofs("z")
        D = np.tile([1.0, -1.0], len(self.nodes))
        for X in (self.K, self.M):
            A, B = X[np.ix_(y, y)], D[:, None] * X[np.ix_(z, z)] * D[None, :]
            if np.abs(A - B).max() > 1e-12 * np.abs(A).max():
                return False
        return all((a in held) == (b in held) for a, b in zip(y, z))

    def _reduce(self) -> None:
        counts = self.spec.family_counts()
        held = self._held_dofs()
        cols, freqs, coords = [], [], []
        mirrored = self._mirrored(held)
        basis_y = None
        for fam in FAMILIES:
            n = counts[fam]
            if not n:
                continue
            if fam == "z" and mirrored and basis_y is not None:
                Phi, w = basis_y[0] * np.tile([1.0, -1.0], len(self.nodes))[:, None], basis_y[1]
            else:
                Phi, w = self._family_basis(fam, n, held)
            if fam == "y":
                basis_y = (Phi, w)
            full = np.zeros((self.n_dof, n))
            full[self._family_dofs(fam)] = Phi
            cols.append(full)
            freqs.append(w)
            coords += [Coordinate(f"{fam}.{k}", _KIND[fam], _DIRECTION[fam], k) for k in range(1, n + 1)]
        self.basis = np.concatenate(cols, axis=1)
        self.frequencies = np.concatenate(freqs)
        self.coordinates = tuple(coords)
        assert self.names == self.spec.names()
        self._k_ff = self.basis.T @ self.K @ self.basis
        self._k_ff = 0.5 * (self._k_ff + self._k_ff.T)

    # ------------------------------------------------------------------ the shape-set interface
    @property
    def rigid_coordinates(self) -> tuple[str, ...]:
        top = float(self.frequencies.max(initial=0.0))
        return tuple(n for n, w in zip(self.names, self.frequencies) if w <= 1e-6 * top)

    def stiffness(self) -> np.ndarray:
        return self._k_ff.copy()

    def volume_rule(self) -> tuple[np.ndarray, np.ndarray]:
        return self._pts.copy(), self._wts.copy()

    def mass_rule(self, density: float):
        """(points, mass weights, S): the shaft's quadrature points and the disks' six-point clouds (with their
        unbalance), each with its shape matrix. Also keeps, for ``second_order_work``, each point's section
        rotation per coordinate and its arm from the centre of the part that turns."""
        B = self.basis[self._dofs[self._elem]]                            # (n_p, 12, n_f)
        S = np.matmul(self._P, B)                                         # (n_p, 3, n_f)
        psi = [np.matmul(self._N[:, 3:6], B)]
        arm = np.zeros_like(self._pts)
        arm[:, 1:] = self._pts[:, 1:]
        pts, mw, Ss, arms = [self._pts], [float(density) * self._wts], [S], [arm]
        for p, m, d, P, N, rel in self._disk_fields(balanced=False):
            pts.append(p)
            mw.append(m)
            Ss.append(np.matmul(P, self.basis[d]))
            psi.append(np.broadcast_to(N[3:6] @ self.basis[d], (len(p), 3, self.n_f)))
            arms.append(rel)
        self._rule = (np.concatenate(pts), np.concatenate(psi), np.concatenate(arms))
        return self._rule[0].copy(), np.concatenate(mw), np.concatenate(Ss)

    @property
    def has_second_order(self) -> bool:
        """Sections and disks turn: their points also move by ½ θ × (θ × s) (second order), which keeps the
        kinetic energy of the turning parts exact to second order (the gyroscopic and spin-softening terms
        of classical rotordynamics)."""
        return True

    def second_order_work(self, points, mass_weights, fields) -> np.ndarray:
        """Γ of the turning sections and disks (``tilt_work``). The points are ``mass_rule``'s (then any further
        points, such as point masses, which move with the section at their x)."""
        points = np.asarray(points, float)
        rule_pts, psi, arm = self._rule if hasattr(self, "_rule") else (np.zeros((0, 3)),) * 3
        n = len(rule_pts)
        if not (len(points) >= n and np.array_equal(points[:n], rule_pts)):
            n, psi, arm = 0, np.zeros((0, 3, self.n_f)), np.zeros((0, 3))
        if len(points) > n:
            F, yz, xs, _ = self._fields(points[n:])
            extra = points[n:] - np.stack([xs, np.zeros_like(xs), np.zeros_like(xs)], axis=1)
            psi = np.concatenate([psi, F[:, 3:6]])
            arm = np.concatenate([arm, extra])
        return tilt_work(psi, arm, mass_weights, fields)

    def _fields(self, points) -> tuple[np.ndarray, np.ndarray]:
        """Section fields (n_p, 6, n_f) at the sections the points move with, the points' section coordinates
        (n_p, 2), those sections' x and the points' own x: points on a disk (outside the shaft's outline,
        within the disk's drawn slab) move with the disk's section."""
        p = np.asarray(points, float)
        if p.ndim != 2 or p.shape[1] != 3:
            raise ValueError(f"evaluate: expected points of shape (n_p, 3), got {p.shape}")
        x = p[:, 0].copy()
        if self.spec.disks:
            off_shaft = ~self.geometry.contains(p)
            for d in self.spec.disks:
                r, h = disk_size(d)
                on = off_shaft & (np.abs(p[:, 0] - d.at) <= 0.5 * h * (1 + 1e-9))
                x[on] = d.at
        e, xi = self._locate(x)
        N = np.empty((len(p), 6, 12))
        for k in np.unique(e):
            sel = e == k
            _, h, _, _, py, pz = self.elements[k]
            N[sel] = element_field(xi[sel], h, py, pz)
        F = np.matmul(N, self.basis[self._dofs[e]])
        yz = p[:, 1:].copy()
        return F, yz, x, p[:, 0]

    def evaluate(self, points) -> np.ndarray:
        """S (n_p, 3, n_f) at body points: the section's motion at their x (a disk's points: the disk's)."""
        F, yz, xs, x = self._fields(points)
        S = point_field(F, yz)
        # a disk point off its section's plane turns with it: θ × (x − x_d) e_x = (0, θz, −θy)(x − x_d)
        dx = (x - xs)[:, None]
        S[:, 1] += dx * F[:, 5]
        S[:, 2] -= dx * F[:, 4]
        return S

    def rotations(self, points) -> np.ndarray:
        """Ψ (n_p, 3, n_f): the section's small rotation (θx, θy, θz) at the points."""
        return self._fields(points)[0][:, 3:6].copy()

    def contains(self, points, *, rtol: float = 1e-9) -> np.ndarray:
        p = np.atleast_2d(np.asarray(points, float))
        inside = self.geometry.contains(p, rtol)
        for d in self.spec.disks:
            r, h = disk_size(d)
            inside |= (np.abs(p[:, 0] - d.at) <= 0.5 * h * (1 + rtol)) & (np.hypot(p[:, 1], p[:, 2]) <= r * (1 + rtol))
        return inside

    def supports(self) -> list[tuple[np.ndarray, str]]:
        out = []
        for s in self.spec.supports:
            held = set(s.directions)
            if {"y", "z", "ry", "rz"} <= held:
                out.append((np.array([s.at, 0.0, 0.0]), "clamped"))
            elif {"y", "z"} <= held:
                out.append((np.array([s.at, 0.0, 0.0]), "pinned"))
        return out


SHAPES.register("beam_fe")(BeamFEShapeSet)
