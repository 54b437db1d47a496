"""``fe_solid``: shape functions of a 3-D solid from tetrahedral finite elements, reduced to a few coordinates.

The model. Linear or quadratic tetrahedra (``flexmb.shapes.solid_elements``: isotropic elasticity, the consistent
mass matrix), three displacement degrees of freedom per node in body axes. Supports hold the surface nodes within
their radius in the directions they name (u = 0 there: a sphere about the centre of an end face catches that
face, not the nodes inside the body behind it). An interface is a body point P tied rigidly to the surface nodes
within its radius (a rigid coupling, as an RBE2 element or Abaqus' kinematic coupling): each tied node moves as
u_i = u_P + θ_P × (x_i − P), so the interface has six degrees of freedom (u_P, θ_P), and the joint, force
element or output at P sees exactly the motion of the patch it is tied to. The full model's degrees of freedom
are then z (free nodal displacements, the interfaces' six each), u = T z.

Reduction:
- ``modes``: the lowest modes of the held model (shift-invert Lanczos, ``scipy.sparse.linalg.eigsh``). Rigid motions
  that no support holds are included exactly (M-orthonormal translations and rotations) as the first coordinates;
- ``craig_bampton``: the interfaces' degrees of freedom with their static constraint modes Ψ = −K_II⁻¹ K_IB and the
  lowest ``modes`` fixed-interface modes; the reduced basis is then diagonalised (its own modes).
Each coordinate is scaled to a largest nodal displacement component of 1 (positive). Near-degenerate pairs of
bending modes (a round or square section's two planes, which the mesh splits by round-off or its own slight
asymmetry) are turned within their pair to the combinations with the least and the most y-motion, so that they
read as bending in y and in z, the z member's sign set so that it is the y member turned by +90° about x (as for
a beam's y.k and z.k: the non-rotating frame of a spinning body turns the pair that way); the reduced stiffness
then has the small coupling of the split.

The coordinates are ``mode.1`` … in order of frequency; each carries the kind and direction its motion shows
(axial when x-motion dominates, torsion when the motion is tangential about the x axis, else bending in y or z),
used for whirl directions and axisymmetry only.

Invariants: ``mass_rule`` gives the elements' Gauss points (the rule of the basis, exact for the mass of the
element's polynomials: degree 4 for quadratic elements on straight-sided tetrahedra, so ∫ρ SᵀS = Φᵀ M Φ and the
first and second moments are exact), their weights ρ |det J| w and S = N Φ there. S(P) and Ψ(P) = ½ ∇ × u at a
body point from the element that contains it (an interface point: its own six degrees of freedom).
"""
from __future__ import annotations

import numpy as np

from ..errors import ModelError
from ..description.spec import FESolid, Reduction, SOLID_DIRECTIONS
from . import SHAPES
from .base import Coordinate, CoordinateKind, ShapeSet
from ..numerics.meshes import build_mesh, node_positions, surface_nodes, tie_rank, turn_arms, within
from .solid_elements import assemble, field_values

PAIR_TOLERANCE = 2e-3
"""Relative frequency split below which two bending modes are taken as one pair of planes."""


class SolidShapeSet(ShapeSet):
    """Shape functions of an ``fe_solid`` body (see the module docstring).

    Attributes: ``mesh`` (scikit-fem), ``nodes`` (3, n_n) m, ``K``, ``M`` the full FE matrices (3 n_n)² (sparse),
    ``basis`` (3 n_n, n_f) the coordinates' nodal displacements, ``interface_basis`` (n_i, 6, n_f) the interface
    points' (u, θ), ``frequencies`` (rad/s) of the held, non-rotating body per coordinate.
    """

    def __init__(self, spec: FESolid, geometry, material):
        self.spec = spec
        self.material = material
        E, G, rho = float(material.youngs_modulus), float(material.shear_modulus), float(material.density)
        if not G > 0:
            raise ModelError("material.poisson_ratio (or shear_modulus): a solid needs its Poisson ratio, got none")
        self._E, self._nu, self._rho = E, E / (2.0 * G) - 1.0, rho
        self.mesh = build_mesh(spec.mesh)
        self.nodes = node_positions(self.mesh, spec.element)
        self.n_nodes = self.nodes.shape[1]
        self._tet_maps()
        import time
        t0 = time.perf_counter()
        self.cache_file = cache_path(self._cache_key())
        self.from_cache = self._load()
        if not self.from_cache:
            self._build()
            self._save()
        self.build_info = {"dofs": 3 * self.n_nodes, "coordinates": self.n_f, "seconds": time.perf_counter() - t0,
                           "from_cache": bool(self.from_cache),
                           "cache": str(self.cache_file) if self.cache_file is not None else None}
        if self._cache_problem:
            self.build_info["rebuilt"] = self._cache_problem

    def _build(self) -> None:
        self.K, self.M, self._vb = assemble(self.mesh, youngs_modulus=self._E, poisson_ratio=self._nu,
                                            density=self._rho, element=self.spec.element)
        if self.K.shape[0] != 3 * self.n_nodes:                       # pragma: no cover - a scikit-fem change
            raise ModelError("fe_solid: the element's node numbering is not the expected one")
        self._transformation()
        self._lu = self._held_z()
        self._reduce()
        pts, wts = field_values(self._vb.global_coordinates()).reshape(3, -1).T, np.asarray(self._vb.dx, float).ravel()
        S = np.empty((len(wts), 3, self.n_f))
        for f in range(self.n_f):
            S[:, :, f] = field_values(self._vb.interpolate(self.basis[:, f])).reshape(3, -1).T
        self._rule = (np.ascontiguousarray(pts), wts, S)
        want = self.spec.geometric_stiffening
        if want and self._lu is None:
            raise ModelError("shapes.fe_solid.geometric_stiffening: expected supports that hold the body (the stress "
                             "of its reference acceleration needs a held body), got a body free to move rigidly; "
                             "add supports or set geometric_stiffening: false")
        on = want is not False and self._lu is not None
        self._gamma = self._prestress() if on else np.zeros((0, self.n_f, self.n_f))
        del self._lu

    def _prestress(self) -> np.ndarray:
        """Γ[f] (15, n_f, n_f) of the reference-acceleration fields F_f (``flexmb.shapes.base.gamma_fields``): the
        geometric stiffness of the stress that the inertial body force −ρ F_f causes in the held body,
        Γ[f]_ab = ∫ σ_jk ∂_j u^a_c ∂_k u^b_c dV (module docstring). F_f is linear in x, so its consistent load is
        exactly −M F_f(nodes); each is one solve with the factorized held stiffness."""
        from .base import gamma_fields
        lam = self._E * self._nu / ((1 + self._nu) * (1 - 2 * self._nu))
        mu = self._E / (2 * (1 + self._nu))
        F = gamma_fields(self.nodes.T)                                 # (15, n_n, 3)
        loads = -(self.M @ F.reshape(15, -1).T)                          # (3 n_n, 15)
        U = self._T @ self._lu.solve(np.ascontiguousarray(self._T.T @ loads))
        dx = np.asarray(self._vb.dx, float)
        modal = np.stack([self._vb.interpolate(self.basis[:, a]).grad for a in range(self.n_f)], axis=-1)
        out = np.empty((15, self.n_f, self.n_f))
        for f in range(15):
            g = self._vb.interpolate(U[:, f]).grad                       # (3 i, 3 j, n_e, n_q): ∂u_i/∂x_j
            eps = 0.5 * (g + g.transpose(1, 0, 2, 3))
            sig = 2 * mu * eps
            tr = eps[0, 0] + eps[1, 1] + eps[2, 2]
            for i in range(3):
                sig[i, i] += lam * tr
            out[f] = np.einsum("jkeq,cjeqa,ckeqb,eq->ab", sig, modal, modal, dx, optimize=True)
        return 0.5 * (out + out.transpose(0, 2, 1))

    # ------------------------------------------------------------------ the cache of the reduced body
    CACHE_FIELDS = ("basis", "interface_basis", "frequencies", "pairs", "kinds", "k_ff", "rule_points",
                    "rule_weights", "rule_S", "gamma")

    def _cache_key(self) -> str:
        """SHA-256 of everything the reduced body depends on: the description (mesh file by its digest), the
        material and the source of the modules that compute it (a change of the code is a new key)."""
        import hashlib
        import inspect
        from ..numerics import meshes
        from . import base, solid_elements as fe_solid
        h = hashlib.sha256()
        h.update(repr((self.spec, self._E, self._nu, self._rho)).encode())
        for mod in (meshes, base, fe_solid, inspect.getmodule(SolidShapeSet)):
            h.update(inspect.getsource(mod).encode())
        return h.hexdigest()

    def _load(self) -> bool:
        """Take the reduced body from its cache entry if there is one and it is whole: every field present
        with the shape this body needs, finite, and the SHA-256 of the fields' bytes equal to the one stored
        with them. An entry that is not (truncated, damaged, of another shape) is rebuilt and replaced; the
        reason goes into ``build_info['rebuilt']`` (the run prints it)."""
        self._cache_problem = None
        if self.cache_file is None or not self.cache_file.is_file():
            return False
        try:
            with np.load(self.cache_file, allow_pickle=False) as z:
                missing = [k for k in self.CACHE_FIELDS + ("digest",) if k not in z.files]
                if missing:
                    raise ValueError(f"expected the fields {', '.join(missing)}, got none")
                d = {k: z[k] for k in self.CACHE_FIELDS}
                digest = str(z["digest"])
            problem = self._cache_entry_problem(d) or (
                None if digest == _digest(d) else "expected the checksum stored with it, got another: its bytes "
                                                  "changed after it was written")
            if problem:
                raise ValueError(problem)
            coordinates = tuple(Coordinate(f"mode.{k + 1}", CoordinateKind(kd.split(":")[0]), kd.split(":")[1],
                                           k + 1) for k, kd in enumerate(d["kinds"].tolist()))
        except Exception as exc:                    # noqa: BLE001 - a damaged entry is rebuilt, and said so
            why = " ".join(str(exc).split()) or type(exc).__name__
            self._cache_problem = (f"the cache entry {self.cache_file} was unusable ({why}); it was rebuilt and "
                                   "replaced")
            return False
        self.basis, self.interface_basis, self.frequencies = d["basis"], d["interface_basis"], d["frequencies"]
        self._pairs = [tuple(int(i) for i in p) for p in d["pairs"]]
        self._k_ff = d["k_ff"]
        self._rule = (d["rule_points"], d["rule_weights"], d["rule_S"])
        self._gamma = d["gamma"]
        self.coordinates = coordinates
        return True

    def _cache_entry_problem(self, d: dict) -> str | None:
        """What is wrong with the fields ``d`` of a cache entry for this body ('expected ..., got ...'), or
        None."""
        n_f = len(self.spec.names())
        n_p = np.shape(d["rule_weights"])[0] if np.ndim(d["rule_weights"]) == 1 else -1
        want = {"basis": (3 * self.n_nodes, n_f), "interface_basis": (len(self.spec.interfaces), 6, n_f),
                "frequencies": (n_f,), "k_ff": (n_f, n_f), "kinds": (n_f,), "rule_points": (n_p, 3),
                "rule_weights": (n_p,), "rule_S": (n_p, 3, n_f)}
        for key, shape in want.items():
            if np.shape(d[key]) != shape:
                return f"expected '{key}' of shape {shape}, got {np.shape(d[key])}"
        if n_p <= 0 or n_p % max(self.mesh.t.shape[1], 1):
            return f"expected a quadrature rule of whole elements, got {n_p} points for {self.mesh.t.shape[1]} elements"
        if np.shape(d["gamma"]) not in ((0, n_f, n_f), (15, n_f, n_f)):
            return f"expected 'gamma' of shape (0 or 15, {n_f}, {n_f}), got {np.shape(d['gamma'])}"
        pairs = np.asarray(d["pairs"])
        if pairs.ndim != 2 or pairs.shape[1] != 2 or (pairs.size and (pairs.min() < 0 or pairs.max() >= n_f)):
            return f"expected 'pairs' of coordinate indices (k, 2) below {n_f}, got shape {pairs.shape}"
        for key in ("basis", "interface_basis", "frequencies", "k_ff", "rule_points", "rule_weights", "rule_S",
                    "gamma"):
            if not np.issubdtype(np.asarray(d[key]).dtype, np.floating) or not np.all(np.isfinite(d[key])):
                return f"expected finite numbers in '{key}', got {np.asarray(d[key]).dtype} with non-finite values"
        kinds = [str(k).split(":") for k in d["kinds"].tolist()]
        valid = {k.value for k in CoordinateKind}
        if any(len(k) != 2 or k[0] not in valid for k in kinds):
            return f"expected 'kinds' as 'kind:direction' with a kind of {sorted(valid)}, got {d['kinds'].tolist()}"
        return None

    def _save(self) -> None:
        if self.cache_file is None:
            return
        from ..files.storage import atomic_write
        d = {"basis": self.basis, "interface_basis": self.interface_basis, "frequencies": self.frequencies,
             "pairs": np.array(self._pairs, int).reshape(-1, 2), "k_ff": self._k_ff,
             "kinds": np.array([f"{c.kind.value}:{c.direction}" for c in self.coordinates]),
             "rule_points": self._rule[0], "rule_weights": self._rule[1], "rule_S": self._rule[2],
             "gamma": self._gamma}
        d = {k: np.asarray(v) for k, v in d.items()}
        try:                                         # written aside and renamed: never a half-written entry
            atomic_write(self.cache_file, lambda fh: np.savez(fh, digest=np.array(_digest(d)), **d))
        except OSError:                              # a read-only or full cache: no cache, no failure
            pass

    # ------------------------------------------------------------------ cost before paying it
    setup_hint = "the mesh's assembly and factorization; use a coarser mesh, or linear elements"

    @classmethod
    def size_estimate(cls, spec: FESolid, geometry=None) -> tuple[int, int]:
        """(n_f, quadrature points) of the body a description would build (the memory estimate of a run)."""
        per = 11 if spec.element == "quadratic" else 4
        return len(spec.names()), per * int(spec.mesh.elements)

    @classmethod
    def build_bytes(cls, spec: FESolid) -> float:
        """Bytes the build needs beyond the invariants (``flexmb.numerics.meshes.build_bytes``)."""
        from ..numerics.meshes import build_bytes
        return build_bytes(spec.mesh.elements, spec.mesh.vertices, spec.element)

    # ------------------------------------------------------------------ supports and rigid ties
    def _transformation(self) -> None:
        """T (3 n_n, n_z): full displacements from the free nodal DOFs and the interfaces' six each."""
        import scipy.sparse as sp
        n = 3 * self.n_nodes
        held = np.zeros(n, bool)
        surf = surface_nodes(self.mesh, self.spec.element)
        for s in self.spec.supports:
            ids = surf[within(self.nodes[:, surf], s.at, s.radius)]
            for d in s.directions:
                held[3 * ids + SOLID_DIRECTIONS.index(d)] = True
        slave = np.zeros(n, bool)
        ties = []
        for k, itf in enumerate(self.spec.interfaces):
            ids = surf[within(self.nodes[:, surf], itf.at, itf.radius)]
            if tie_rank(self.nodes[:, ids], itf.at) < 6:
                raise ModelError(f"fe_solid.reduction.interfaces[{k}]: the surface nodes within {itf.radius:g} m of "
                                 f"{list(itf.at)} do not fix a rigid motion (need three not in one line); expected a "
                                 "larger radius")
            dofs = (3 * ids[:, None] + np.arange(3)).ravel()
            if held[dofs].any() or slave[dofs].any():
                raise ModelError(f"fe_solid.reduction.interfaces[{k}]: ties nodes that a support holds or another "
                                 "interface ties; expected separate patches")
            slave[dofs] = True
            ties.append(ids)
        free = np.flatnonzero(~held & ~slave)
        n_z = len(free) + 6 * len(ties)
        rows, cols, vals = [free], [np.arange(len(free))], [np.ones(len(free))]
        for k, (ids, itf) in enumerate(zip(ties, self.spec.interfaces)):
            c0 = len(free) + 6 * k
            arm = self.nodes[:, ids].T - np.asarray(itf.at, float)
            X = turn_arms(arm)                                          # u_i = u_P + X_i θ_P
            for a in range(3):
                rows.append(3 * ids + a)
                cols.append(np.full(len(ids), c0 + a))
                vals.append(np.ones(len(ids)))
                for b in range(3):
                    rows.append(3 * ids + a)
                    cols.append(np.full(len(ids), c0 + 3 + b))
                    vals.append(X[:, a, b])
        T = sp.csr_matrix((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))), shape=(n, n_z))
        T.eliminate_zeros()
        self._T, self._free, self._held = T, free, held
        self._n_interface = len(ties)
        self._Kz = (T.T @ self.K @ T).tocsc()
        self._Mz = (T.T @ self.M @ T).tocsc()

    def _rigid_z(self) -> np.ndarray:
        """(n_z, r): the rigid motions (translations, rotations about the centre of the nodes) that the supports
        allow, in z coordinates, M-orthonormal."""
        c = self.nodes.mean(axis=1)
        R = np.zeros((self.n_nodes, 3, 6))
        R[:, :, :3] = np.eye(3)
        R[:, :, 3:] = turn_arms(self.nodes.T - c)                      # u = t + ω × r
        R = R.reshape(3 * self.n_nodes, 6)
        comb = np.eye(6)
        Rh = R[self._held]
        if Rh.shape[0]:
            _, sv, vh = np.linalg.svd(Rh, full_matrices=True)
            rank = int(np.sum(sv > 1e-12 * max(sv.max(), 1.0)))
            comb = vh[rank:].T
        n_z = self._Kz.shape[0]
        if not comb.shape[1]:
            return np.zeros((n_z, 0))
        Rz = np.zeros((n_z, 6))
        Rz[:len(self._free)] = R[self._free]
        for k, itf in enumerate(self.spec.interfaces):                  # the interface point's (u_P, θ_P)
            c0 = len(self._free) + 6 * k
            Rz[c0:c0 + 3, :3] = np.eye(3)
            Rz[c0:c0 + 3, 3:] = turn_arms((np.asarray(itf.at, float) - c)[None])[0]
            Rz[c0 + 3:c0 + 6, 3:] = np.eye(3)
        Rz = Rz @ comb
        G = Rz.T @ (self._Mz @ Rz)
        return Rz @ np.linalg.inv(np.linalg.cholesky(0.5 * (G + G.T))).T

    # ------------------------------------------------------------------ reduction
    def _eig(self, K, M, k: int, lu=None):
        """The k lowest (λ, V) of K v = λ M v (sparse, symmetric), M-orthonormal; ``lu`` a factorization of K
        when K is regular (shift 0), else a small negative shift makes K − σM definite (rigid modes)."""
        import scipy.linalg
        import scipy.sparse.linalg as sla
        n = K.shape[0]
        if k <= 0:
            return np.zeros(0), np.zeros((n, 0))
        if n <= 600 or k >= n - 1:
            lam, V = scipy.linalg.eigh(K.toarray(), M.toarray(), subset_by_index=(0, min(k, n) - 1))
            return lam, V
        sigma = 0.0
        if lu is None:
            sigma = -1e-6 * float(np.mean(K.diagonal()) / np.mean(M.diagonal()))
            lu = factorize(K - sigma * M)
        op = sla.LinearOperator(K.shape, matvec=lu.solve, dtype=float)
        v0 = np.random.default_rng(0).standard_normal(n)              # seeded: the same modes every build
        lam, V = sla.eigsh(K, k=k, M=M, sigma=sigma, which="LM", OPinv=op, ncv=min(n, max(2 * k + 1, k + 16)),
                           tol=1e-11, v0=v0)
        order = np.argsort(lam)
        return lam[order], V[:, order]

    def _held_z(self):
        """A factorization of the held stiffness K_z when the supports hold every rigid motion, else None."""
        import scipy.sparse.linalg as sla
        if self._rigid_z().shape[1]:
            return None
        return factorize(self._Kz)

    def _reduce(self) -> None:
        import scipy.linalg
        import scipy.sparse.linalg as sla
        spec = self.spec
        n_z = self._Kz.shape[0]
        n_b = 6 * self._n_interface
        count = len(spec.names())
        if count > n_z:
            raise ModelError(f"shapes.fe_solid: {count} coordinates asked for, but the held mesh has only {n_z} "
                             "degrees of freedom (refine the mesh or ask for fewer)")
        if spec.method is Reduction.CRAIG_BAMPTON:
            I = np.arange(n_z - n_b)
            B = np.arange(n_z - n_b, n_z)
            Kii, Kib = self._Kz[I][:, I].tocsc(), self._Kz[I][:, B]
            try:
                lu = factorize(Kii)
            except RuntimeError:
                raise ModelError("shapes.fe_solid: the interior is not held once the interfaces are fixed "
                                 "(Craig-Bampton needs K_II regular)") from None
            Psi = -lu.solve(Kib.toarray())
            _, Phi = self._eig(Kii, self._Mz[I][:, I].tocsc(), spec.modes, lu=lu)
            Tcb = np.zeros((n_z, n_b + spec.modes))
            Tcb[np.ix_(I, np.arange(n_b))] = Psi
            Tcb[np.ix_(B, np.arange(n_b))] = np.eye(n_b)
            Tcb[np.ix_(I, np.arange(n_b, n_b + spec.modes))] = Phi
            kr, mr = Tcb.T @ (self._Kz @ Tcb), Tcb.T @ (self._Mz @ Tcb)
            lam, V = scipy.linalg.eigh(0.5 * (kr + kr.T), 0.5 * (mr + mr.T))
            Z = Tcb @ V
            top = max(float(lam.max()), 1e-300)
            rigid = lam <= 1e-8 * top
            if rigid.any():                                            # rigid motions exactly (free body)
                R = self._rigid_z()
                r = min(R.shape[1], int(rigid.sum()))
                Z[:, :r] = R[:, :r]
                lam[:r] = 0.0
        else:
            R = self._rigid_z()
            lam, Z = self._eig(self._Kz, self._Mz, count, lu=None if R.shape[1] else self._lu)
            r = min(R.shape[1], count)
            if r:
                Z[:, :r] = R[:, :r]
                lam[:r] = 0.0
                E = Z[:, r:]
                E -= R[:, :r] @ (R[:, :r].T @ (self._Mz @ E))         # exactly M-orthogonal to them
        full = self._T @ Z                                              # (3 n_n, n_f)
        itf = Z[n_z - n_b:].reshape(self._n_interface, 6, -1) if n_b else np.zeros((0, 6, count))
        self._set_basis(full, itf, np.sqrt(np.maximum(lam, 0.0)))

    @staticmethod
    def _sign_scale(X: np.ndarray) -> float:
        """1 / (the mode's leading component): its largest nodal component, the first in node order among those
        within 1e-4 of the largest (a symmetric body's mode has several equal extremes; round-off must not pick
        another from build to build)."""
        a = np.abs(X)
        big = a.max()
        return 1.0 / X[int(np.flatnonzero(a >= big * (1 - 1e-4))[0])] if big > 0 else 1.0

    def _set_basis(self, full: np.ndarray, itf: np.ndarray, w: np.ndarray) -> None:
        import scipy.linalg
        n_f = full.shape[1]
        scale = np.array([self._sign_scale(full[:, k]) for k in range(n_f)])
        full = full * scale
        itf = itf * scale
        kinds = [self._kind(full[:, k]) for k in range(n_f)]
        pairs = []
        k = 0
        while k < n_f - 1:                          # near-degenerate bending pairs turned to the y and z planes
            a, b = k, k + 1
            if (kinds[a][0] is CoordinateKind.BENDING and kinds[b][0] is CoordinateKind.BENDING and w[a] > 0
                    and abs(w[b] - w[a]) <= PAIR_TOLERANCE * w[b]):
                X = full[:, [a, b]]
                Y = np.zeros_like(X)
                Y[1::3] = X[1::3]
                Mx = X.T @ (self.M @ X)
                My = X.T @ (self.M @ Y)
                mu, C = scipy.linalg.eigh(0.5 * (My + My.T), 0.5 * (Mx + Mx.T))
                C = C[:, ::-1]                                          # most y-motion first
                X2, I2 = X @ C, itf[:, :, [a, b]] @ C
                for j, col in enumerate((a, b)):
                    sc = self._sign_scale(X2[:, j])
                    full[:, col], itf[:, :, col] = X2[:, j] * sc, I2[:, :, j] * sc
                # the z member turned from the y one by +90° about x (as a beam's z.k from its y.k), so that the
                # pair's Coriolis coupling ∫ρ S_y · (e_x × S_z) is negative, as for φ e_y and φ e_z
                turned = np.zeros(len(full))
                turned[1::3], turned[2::3] = -full[2::3, b], full[1::3, b]          # e_x × u
                if full[:, a] @ (self.M @ turned) > 0:
                    full[:, b], itf[:, :, b] = -full[:, b], -itf[:, :, b]
                kinds[a] = (CoordinateKind.BENDING, "y")
                kinds[b] = (CoordinateKind.BENDING, "z")
                pairs.append((a, b))
                k += 2
                continue
            k += 1
        self.basis = full
        self.interface_basis = itf
        self.frequencies = w
        self._pairs = pairs
        self.coordinates = tuple(Coordinate(f"mode.{k + 1}", kd, d, k + 1) for k, (kd, d) in enumerate(kinds))
        k_ff = full.T @ (self.K @ full)
        self._k_ff = 0.5 * (k_ff + k_ff.T)

    def _kind(self, phi: np.ndarray) -> tuple[CoordinateKind, str]:
        """What a mode's motion shows (module docstring), from its mass-weighted components."""
        u = phi.reshape(self.n_nodes, 3)
        m = np.asarray(self.M.diagonal()[0::3])                         # positive nodal weights
        share = (m[:, None] * u * u).sum(axis=0)
        total = share.sum()
        if total == 0:
            return CoordinateKind.BENDING, "y"
        yz = self.nodes[1:].T
        r = np.hypot(yz[:, 0], yz[:, 1])
        with np.errstate(invalid="ignore", divide="ignore"):
            ut = np.where(r > 0, (-yz[:, 1] * u[:, 1] + yz[:, 0] * u[:, 2]) / r, 0.0)
        # twist: tangential motion growing with the radius (a rigid turn of each section), not a lateral shift
        tw = np.sum(m * r * ut) ** 2 / max(np.sum(m * r * r) * total, 1e-300)
        if share[0] >= 0.5 * total:
            return CoordinateKind.AXIAL, "x"
        if tw >= 0.5:
            return CoordinateKind.TORSION, "x"
        return CoordinateKind.BENDING, "y" if share[1] >= share[2] else "z"

    # ------------------------------------------------------------------ points in the mesh
    def _tet_maps(self) -> None:
        from ..numerics.meshes import TetLocator
        self._locator = TetLocator(self.mesh)

    def _find(self, points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(element, inside) of body points (n, 3) (``flexmb.numerics.meshes.TetLocator``)."""
        return self._locator(points)

    def _interface_of(self, points: np.ndarray) -> np.ndarray:
        out = np.full(len(points), -1)
        for k, itf in enumerate(self.spec.interfaces):
            d = np.linalg.norm(points - np.asarray(itf.at, float), axis=1)
            out[(d <= 1e-9 * self._locator.size) & (out < 0)] = k
        return out

    def _element_functions(self, cells: np.ndarray, points: np.ndarray):
        """(dofs (n, n_k), values (n, n_k), gradients (n, n_k, 3)) of the elements' nodal functions at points
        (n, 3) in cells: linear λ_i, or quadratic λ_i (2λ_i − 1) at the vertices and 4 λ_i λ_j at the edges
        (scikit-fem's local order (0,1), (1,2), (0,2), (0,3), (1,3), (2,3); its scalar numbering: vertices, then
        the mesh's edges)."""
        inv = self._locator.inv[cells]                                  # (n, 3, 3)
        l123 = np.einsum("nij,nj->ni", inv, points - self._locator.a[cells])
        lam = np.concatenate([1.0 - l123.sum(axis=1, keepdims=True), l123], axis=1)       # (n, 4)
        glam = np.concatenate([-inv.sum(axis=1, keepdims=True), inv], axis=1)             # (n, 4, 3)
        t = self.mesh.t[:, cells].T
        if self.spec.element == "linear":
            return t, lam, glam
        E = ((0, 1), (1, 2), (0, 2), (0, 3), (1, 3), (2, 3))
        vals = [lam[:, i] * (2 * lam[:, i] - 1) for i in range(4)] + [4 * lam[:, i] * lam[:, j] for i, j in E]
        grads = [(4 * lam[:, i] - 1)[:, None] * glam[:, i] for i in range(4)]
        grads += [4 * (lam[:, i, None] * glam[:, j] + lam[:, j, None] * glam[:, i]) for i, j in E]
        dofs = np.concatenate([t, self.mesh.p.shape[1] + self.mesh.t2e[:, cells].T], axis=1)
        return dofs, np.stack(vals, axis=1), np.stack(grads, axis=1)

    def _fields(self, points) -> tuple[np.ndarray, np.ndarray]:
        """(S (n, 3, n_f), Ψ (n, 3, n_f)) at body points."""
        p = np.atleast_2d(np.asarray(points, float))
        if p.ndim != 2 or p.shape[1] != 3:
            raise ValueError(f"evaluate: expected points of shape (n_p, 3), got {p.shape}")
        n_f = self.n_f
        S, Psi = np.zeros((len(p), 3, n_f)), np.zeros((len(p), 3, n_f))
        itf = self._interface_of(p)
        for i in np.flatnonzero(itf >= 0):
            S[i], Psi[i] = self.interface_basis[itf[i], :3], self.interface_basis[itf[i], 3:]
        rest = np.flatnonzero(itf < 0)
        if rest.size:
            cells, ok = self._find(p[rest])
            if not ok.all():
                bad = p[rest[np.flatnonzero(~ok)[0]]]
                raise ModelError(f"fe_solid: the point {bad.tolist()} m is not in the mesh (nor an interface point)")
            dofs, val, grad = self._element_functions(cells, p[rest])
            U = self.basis.reshape(self.n_nodes, 3, n_f)[dofs]              # (n, n_k, 3, n_f)
            S[rest] = np.einsum("nk,nkif->nif", val, U)
            Gu = np.einsum("nkj,nkif->nijf", grad, U)                        # ∂u_i/∂x_j
            Psi[rest, 0] = 0.5 * (Gu[:, 2, 1] - Gu[:, 1, 2])
            Psi[rest, 1] = 0.5 * (Gu[:, 0, 2] - Gu[:, 2, 0])
            Psi[rest, 2] = 0.5 * (Gu[:, 1, 0] - Gu[:, 0, 1])
        return S, Psi

    # ------------------------------------------------------------------ the shape-set interface
    def evaluate(self, points) -> np.ndarray:
        return self._fields(points)[0]

    def rotations(self, points) -> np.ndarray:
        return self._fields(points)[1]

    def stiffness(self) -> np.ndarray:
        return self._k_ff.copy()

    def volume_rule(self) -> tuple[np.ndarray, np.ndarray]:
        """The elements' Gauss points and |det J| w (the vector basis' rule)."""
        return self._rule[0].copy(), self._rule[1].copy()

    def mass_rule(self, density: float):
        """(Gauss points, ρ |det J| w, S = N Φ there): the consistent-mass invariants, exactly."""
        return self._rule[0].copy(), self._rule[1] * float(density), self._rule[2].copy()

    def contains(self, points, *, rtol: float = 1e-9) -> np.ndarray:
        p = np.atleast_2d(np.asarray(points, float))
        return self._find(p)[1] | (self._interface_of(p) >= 0)

    @property
    def has_second_order(self) -> bool:
        """A held body carries the geometric stiffness of the stress its reference acceleration causes (spin
        stiffening of a rotor's sections, the tension of a hanging or whirling bar) unless its description says
        ``geometric_stiffening: false``; a body that no support holds has no static stress state to take it from
        (module docstring)."""
        return len(self._gamma) > 0

    @property
    def geometric_stiffening(self) -> bool:
        return self.has_second_order

    @property
    def supports_geometric_stiffening(self) -> bool:
        return self.has_second_order

    def second_order_work(self, points, mass_weights, fields) -> np.ndarray:
        """Γ of ``_prestress`` for the reference-acceleration fields at the mass rule's points."""
        from .base import gamma_fields
        points = np.asarray(points, float)
        n = len(self._rule[0])
        if (points.shape != self._rule[0].shape or not np.array_equal(points, self._rule[0])
                or not np.array_equal(np.asarray(fields), gamma_fields(points))):
            raise ModelError("fe_solid: the prestress of a solid is known for its own reference-acceleration "
                             f"fields over its {n} quadrature points only (point masses on a solid are not built)")
        return self._gamma.copy()

    @property
    def rigid_coordinates(self) -> tuple[str, ...]:
        top = float(self.frequencies.max(initial=0.0))
        return tuple(n for n, w in zip(self.names, self.frequencies) if w <= 1e-6 * top)

    def pairs(self, kind: CoordinateKind = CoordinateKind.BENDING) -> list[tuple[int, int]]:
        return list(self._pairs) if kind is CoordinateKind.BENDING else []

    def supports(self) -> list[tuple[np.ndarray, str]]:
        out = []
        for s in self.spec.supports:                    # drawn where they hold the lateral motion
            held = set(s.directions)
            if held == set(SOLID_DIRECTIONS):
                out.append((np.asarray(s.at, float), "clamped"))
            elif {"y", "z"} <= held:
                out.append((np.asarray(s.at, float), "pinned"))
        return out

    def surface(self):
        """(vertices (n, 3), faces (m, 3), normals (n, 3), S (n, 3, n_f)) of the mesh's boundary facets, each
        facet with its own three vertices (flat shading) and outward normal."""
        mesh = self.mesh
        bf = mesh.boundary_facets()
        f = mesh.facets[:, bf]
        inner = mesh.p[:, mesh.t[:, mesh.f2t[0, bf]]].mean(axis=1)       # (3, m)
        a, b, c = (mesh.p[:, f[k]] for k in range(3))
        n = np.cross(b - a, c - a, axis=0)
        flip = np.einsum("ij,ij->j", n, (a + b + c) / 3.0 - inner) < 0
        f[[1, 2]] = np.where(flip, f[[2, 1]], f[[1, 2]])
        n[:, flip] *= -1.0
        n /= np.linalg.norm(n, axis=0)
        ids = f.T.ravel()
        verts = mesh.p[:, ids].T.copy()
        normals = np.repeat(n.T, 3, axis=0)
        faces = np.arange(len(ids), dtype=np.int64).reshape(-1, 3)
        S = self.basis.reshape(self.n_nodes, 3, self.n_f)[ids]
        return verts, faces, normals, S


class factorize:
    """A sparse LU of a symmetric positive definite matrix, its rows and columns in reverse Cuthill-McKee order
    (a narrow band for bodies meshed along their length) and factorized without pivoting (none is needed): on a
    61 000-DOF shaft 5 s and half the fill of SuperLU's default column ordering (33 s). ``solve(b)``."""

    def __init__(self, A):
        import scipy.sparse.csgraph as cg
        import scipy.sparse.linalg as sla
        A = A.tocsr()
        self.p = cg.reverse_cuthill_mckee(A, symmetric_mode=True)
        self.inv = np.argsort(self.p)
        self.lu = sla.splu(A[self.p][:, self.p].tocsc(), permc_spec="NATURAL", diag_pivot_thresh=0.0,
                           options={"SymmetricMode": True})

    def solve(self, b):
        b = np.asarray(b)
        return self.lu.solve(np.ascontiguousarray(b[self.p]))[self.inv]


def _digest(fields: dict) -> str:
    """SHA-256 (hex) of a cache entry's fields: each one's name, dtype, shape and bytes, in a fixed order."""
    import hashlib
    h = hashlib.sha256()
    for key in sorted(fields):
        a = np.ascontiguousarray(fields[key])
        h.update(f"{key}:{a.dtype.str}:{a.shape};".encode())
        h.update(a.tobytes())
    return h.hexdigest()


def cache_path(key: str):
    """Where the reduced body of this key is kept: ``$FLEXMB_CACHE`` (``off``: nowhere) or the user's cache
    directory (``$XDG_CACHE_HOME`` or ``~/.cache``)/flexmb/fe_solid."""
    import os
    from pathlib import Path
    root = os.environ.get("FLEXMB_CACHE")
    if root is not None and root.strip().lower() in ("off", "0", "none", ""):
        return None
    if root is None:
        root = os.path.join(os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache"),
                            "flexmb")
    return Path(root) / "fe_solid" / f"{key}.npz"


SHAPES.register("fe_solid")(SolidShapeSet)
