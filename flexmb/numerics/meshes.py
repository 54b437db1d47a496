"""Tetrahedral meshes: built-in boxes and cylinders along x, files read by meshio, their checks (flat, folded
elements) and the nodes of linear and quadratic elements on them (vertices, then edge midpoints in scikit-fem's
edge order), which of them are on the surface, and the nodes a region (a sphere about a point) catches.

Below the scenario layer: the validator checks supports and interfaces against a mesh before any body is built.
Meshes run along the body's x axis from 0 to the length, the section centred on it:
- ``box_mesh(size, cells)``: a tensor grid of ``cells`` = (n_x, n_y, n_z) bricks, each split into six tetrahedra
  about a diagonal (Kuhn's subdivision), the diagonal mirrored across the box's mid-planes, so that the mesh has
  the box's own mirror symmetries (and, for a square section, the y ↔ z swap): a symmetric body gets exactly
  symmetric modes (its two bending planes exactly degenerate, no spurious coupling between them or between a
  lateral load and the bending stiffness) — a grid with one diagonal direction everywhere breaks these at O(h);
- ``cylinder_mesh(length, diameter, cells_along, cells_across)``: a square grid of the section mapped onto the
  disk by the elliptical grid mapping (Fong 2014: (u, v) ↦ (u √(1 − v²/2), v √(1 − u²/2)), which keeps every
  cell convex and the boundary nodes on the circle), swept along x; the faceted boundary lies inside the circle,
  so the mesh's area falls short of πd²/4 by its chordal error (reported by ``mesh_volume``).
"""
from __future__ import annotations

import functools

import numpy as np

from ..errors import ModelError


def _skfem():
    try:
        import skfem
    except ImportError as exc:                      # pragma: no cover - a dependency of the package
        raise ModelError("solid finite elements need scikit-fem (pip install scikit-fem)") from exc
    return skfem


def box_mesh(size, cells):
    """A tetrahedral mesh of the box [0, L] x [−w/2, w/2] x [−h/2, h/2] (size = (L, w, h), m) with cells =
    (n_x, n_y, n_z) bricks."""
    skfem = _skfem()
    L, w, h = (float(s) for s in size)
    nx, ny, nz = (int(c) for c in cells)
    if min(L, w, h) <= 0 or min(nx, ny, nz) < 1:
        raise ModelError(f"box mesh: expected positive sizes and at least one cell each way, got {size}, {cells}")
    return symmetric_tensor_mesh(np.linspace(0, L, nx + 1), np.linspace(-w / 2, w / 2, ny + 1),
                                 np.linspace(-h / 2, h / 2, nz + 1))


def symmetric_tensor_mesh(xs, ys, zs):
    """Tetrahedra of the tensor grid xs × ys × zs: each brick split into six about the diagonal from its corner
    nearest the grid's centre to the opposite one (Kuhn's subdivision, mirrored across the mid-planes: neighbouring
    bricks share their faces' diagonals, so the mesh is conforming, and it is symmetric under the grid's mirror
    symmetries)."""
    import itertools
    skfem = _skfem()
    xs, ys, zs = (np.asarray(a, float) for a in (xs, ys, zs))
    n = (len(xs), len(ys), len(zs))
    X, Y, Z = np.meshgrid(xs, ys, zs, indexing="ij")
    p = np.vstack([X.ravel(), Y.ravel(), Z.ravel()])
    idx = np.arange(p.shape[1]).reshape(n)
    cells = np.array(list(itertools.product(*(range(k - 1) for k in n))))          # (n_c, 3) brick indices
    # per axis, the brick's corner the diagonal starts from: its low side below the mid-plane, its high side above
    flip = cells >= (np.array(n) - 1) / 2.0                                        # (n_c, 3)
    start = cells + flip
    step = np.where(flip, -1, 1)
    tets = []
    for perm in itertools.permutations(range(3)):
        corner = start.copy()
        verts = [idx[tuple(corner.T)]]
        for axis in perm:
            corner = corner.copy()
            corner[:, axis] += step[:, axis]
            verts.append(idx[tuple(corner.T)])
        tets.append(np.stack(verts))
    t = np.concatenate(tets, axis=1)
    used = np.unique(t)
    if used.size != p.shape[1]:                                                    # pragma: no cover
        raise ModelError("box mesh: internal error (unused nodes)")
    return skfem.MeshTet(p, t)


def cylinder_mesh(length: float, diameter: float, cells_along: int, cells_across: int):
    """A tetrahedral mesh of the cylinder 0 <= x <= length, y² + z² <= (d/2)²: ``cells_across`` squares across the
    section mapped onto the disk (the module docstring), ``cells_along`` along x."""
    skfem = _skfem()
    L, r = float(length), 0.5 * float(diameter)
    if L <= 0 or r <= 0 or int(cells_along) < 1 or int(cells_across) < 1:
        raise ModelError(f"cylinder mesh: expected a positive length and diameter and at least one cell each way, "
                         f"got {length}, {diameter}, {cells_along}, {cells_across}")
    s = np.linspace(-1.0, 1.0, int(cells_across) + 1)
    m = symmetric_tensor_mesh(np.linspace(0, L, int(cells_along) + 1), s, s)
    x, u, v = m.p
    p = np.vstack([x, r * u * np.sqrt(1 - 0.5 * v * v), r * v * np.sqrt(1 - 0.5 * u * u)])
    return skfem.MeshTet(p, m.t)


def read_mesh(path: str):
    """The tetrahedra of a mesh file (gmsh .msh, VTK/VTU, Abaqus .inp, … whatever meshio reads), straight-sided:
    a quadratic mesh's corner nodes only (the quadratic element puts its own mid-edge nodes back). Raises
    ``ModelError`` (one line) for an unreadable file or one without tetrahedra."""
    skfem = _skfem()
    try:
        import meshio
    except ImportError as exc:                      # pragma: no cover - a dependency of the package
        raise ModelError("mesh files need meshio (pip install meshio)") from exc
    import contextlib
    import io

    from ..files.inputs import MESH_LIMIT, InputFileError, check_regular
    try:
        check_regular(path, "a mesh file", MESH_LIMIT)   # a FIFO, a device or a huge file: never handed to meshio
    except InputFileError as exc:
        raise ModelError(f"cannot read the mesh file {path}: {exc}") from None
    said = io.StringIO()
    try:
        with contextlib.redirect_stdout(said), contextlib.redirect_stderr(said):
            m = meshio.read(path)
    except (Exception, SystemExit) as exc:          # noqa: BLE001 - meshio raises many kinds, and exits for some
        own = "" if isinstance(exc, SystemExit) else str(exc).strip()
        printed = said.getvalue().strip().splitlines()
        why = own.splitlines()[0] if own else (printed[-1] if printed else type(exc).__name__)
        raise ModelError(f"cannot read the mesh file {path}: {why.removeprefix('Error: ')}") from None
    tets = [c.data[:, :4] for c in m.cells if c.type in ("tetra", "tetra10")]
    if not tets or not sum(len(t) for t in tets):
        kinds = ", ".join(sorted({c.type for c in m.cells})) or "no cells"
        raise ModelError(f"the mesh file {path} has no tetrahedra (found: {kinds})")
    t = np.concatenate(tets).astype(np.int64)
    used = np.unique(t)
    renum = np.full(len(m.points), -1, np.int64)
    renum[used] = np.arange(len(used))
    p = np.asarray(m.points, float)[used]
    if p.shape[1] == 2:
        raise ModelError(f"the mesh file {path} is two-dimensional; expected 3-D points")
    return skfem.MeshTet(np.ascontiguousarray(p.T), np.ascontiguousarray(renum[t].T))


def build_mesh(spec):
    """The scikit-fem mesh of a ``SolidMesh`` description (``flexmb.description.spec``), cached by it."""
    return _build_mesh(spec)


@functools.lru_cache(maxsize=4)
def _build_mesh(spec):
    if spec.kind == "box":
        return box_mesh(spec.size, spec.cells)
    if spec.kind == "cylinder":
        return cylinder_mesh(spec.size[0], spec.size[1], *spec.cells)
    return read_mesh(spec.file)


def signed_volumes(mesh) -> np.ndarray:
    p, t = mesh.p, mesh.t
    a, b, c, d = (p[:, t[k]] for k in range(4))
    return np.einsum("ij,ij->j", b - a, np.cross(c - a, d - a, axis=0)) / 6.0


def boundary_volume(mesh) -> float:
    """Volume enclosed by the mesh's boundary facets, (1/3) ∮ x·n dA with each facet's normal pointing away
    from its own tetrahedron: equal to the sum of the elements' volumes for a valid mesh, smaller when elements
    overlap (an inverted element folds the mesh over itself)."""
    p = mesh.p
    f = mesh.facets[:, mesh.boundary_facets()]
    t = mesh.t[:, mesh.f2t[0, mesh.boundary_facets()]]
    a, b, c = (p[:, f[k]] for k in range(3))
    n = 0.5 * np.cross(b - a, c - a, axis=0)
    inner = p[:, t].sum(axis=1) / 4.0                                   # the tetrahedron's centroid
    sgn = np.sign(np.einsum("ij,ij->j", n, (a + b + c) / 3.0 - inner))
    return float(np.einsum("ij,ij->j", sgn * n, (a + b + c) / 3.0).sum() / 3.0)


def mesh_problem(mesh) -> str:
    """What is wrong with a mesh for the elements ('' if nothing): flat or inverted (overlapping) tetrahedra."""
    if mesh.t.shape[1] == 0:
        return "the mesh has no tetrahedra"
    flat = flat_elements(mesh)
    if flat:
        return f"expected tetrahedra with a volume, got {flat} flat ones (four nodes in a plane)"
    vol = np.abs(signed_volumes(mesh))
    enclosed = boundary_volume(mesh)
    if vol.sum() > enclosed * (1 + 1e-9) + 1e-12 * vol.sum():
        s = np.sign(signed_volumes(mesh))
        few = int(min(np.sum(s > 0), np.sum(s < 0)))
        return (f"expected elements that do not overlap, got a mesh folded over itself (elements' volume "
                f"{vol.sum():.6g} m^3 against {enclosed:.6g} m^3 inside its surface; {few} elements turned the "
                f"other way: inverted)")
    return ""


def node_positions(mesh, element: str) -> np.ndarray:
    """(3, n_nodes) positions of the element's nodes: the vertices, then (quadratic) the edges' midpoints in
    scikit-fem's edge order (the numbering of its scalar basis)."""
    if element == "linear":
        return mesh.p
    e = mesh.edges
    return np.hstack([mesh.p, 0.5 * (mesh.p[:, e[0]] + mesh.p[:, e[1]])])


def surface_nodes(mesh, element: str) -> np.ndarray:
    """Indices (into ``node_positions``) of the nodes on the boundary."""
    bf = mesh.boundary_facets()
    out = [np.unique(mesh.facets[:, bf])]
    if element == "quadratic":
        out.append(mesh.p.shape[1] + _boundary_edges(mesh))
    return np.unique(np.concatenate(out))


def _boundary_edges(mesh) -> np.ndarray:
    """Edges of the boundary facets (both ends on the facet)."""
    bf = mesh.facets[:, mesh.boundary_facets()]
    pairs = np.concatenate([np.sort(bf[[i, j]], axis=0) for i, j in ((0, 1), (1, 2), (0, 2))], axis=1)
    edges = np.sort(mesh.edges, axis=0)
    key = edges[0] * (mesh.p.shape[1] + 1) + edges[1]
    want = np.unique(pairs[0] * (mesh.p.shape[1] + 1) + pairs[1])
    return np.flatnonzero(np.isin(key, want))


def within(nodes: np.ndarray, at, radius: float) -> np.ndarray:
    """Indices of the nodes (3, n) within ``radius`` of the point ``at`` (a relative 1e-9 to spare)."""
    d = np.linalg.norm(nodes - np.asarray(at, float)[:, None], axis=0)
    return np.flatnonzero(d <= float(radius) * (1 + 1e-9))


def nearest_distance(nodes: np.ndarray, at) -> float:
    return float(np.linalg.norm(nodes - np.asarray(at, float)[:, None], axis=0).min())


def turn_arms(r: np.ndarray) -> np.ndarray:
    """(k, 3, 3): the matrices X_i of θ ↦ θ × r_i for arms r (k, 3) (a point at arm r from a centre that turns by a
    small θ moves by X θ)."""
    out = np.zeros((len(r), 3, 3))
    x, y, z = r[:, 0], r[:, 1], r[:, 2]
    out[:, 0, 1], out[:, 0, 2] = z, -y
    out[:, 1, 0], out[:, 1, 2] = -z, x
    out[:, 2, 0], out[:, 2, 1] = y, -x
    return out


def tie_rank(nodes: np.ndarray, at) -> int:
    """Rank of the rigid tie of these nodes (3, k) to the point ``at``: 6 when their motion u_i = u + θ × r_i fixes
    the point's translation and rotation (at least three nodes not in one line)."""
    r = (nodes - np.asarray(at, float)[:, None]).T
    if not len(r):
        return 0
    A = np.concatenate([np.tile(np.eye(3), (len(r), 1, 1)), turn_arms(r)], axis=2).reshape(-1, 6)
    sv = np.linalg.svd(A / max(np.abs(A).max(), 1.0), compute_uv=False)
    return int(np.sum(sv > 1e-9 * sv[0]))


def mesh_volume(mesh) -> float:
    """Volume (m³) of a tetrahedral mesh."""
    p, t = mesh.p, mesh.t
    a, b, c, d = (p[:, t[k]] for k in range(4))
    return float(np.abs(np.einsum("ij,ij->j", b - a, np.cross(c - a, d - a, axis=0))).sum() / 6.0)


def flat_elements(mesh) -> int:
    """How many tetrahedra are flat (volume below 1e-12 of the mean: four nodes in a plane; either orientation
    of the node order is a valid element for the assembly, which integrates with |det J|)."""
    p, t = mesh.p, mesh.t
    a, b, c, d = (p[:, t[k]] for k in range(4))
    vol = np.abs(np.einsum("ij,ij->j", b - a, np.cross(c - a, d - a, axis=0))) / 6.0
    return int(np.sum(vol <= 1e-12 * vol.mean()))


def build_bytes(elements: int, vertices: int, element: str) -> float:
    """Bytes a solid body's build needs beyond its invariants, from its mesh's counts: the element arrays of the
    assembly (five of (n_e, 3 n_k, 3 n_k) 8-byte numbers), K and M, and the factorization's fill (about
    30 n^(4/3) entries for n degrees of freedom in reverse Cuthill-McKee order: 64 million measured for a
    61 000-DOF shaft; bulkier bodies fill more)."""
    n_k = 10 if element == "quadratic" else 4
    nodes = vertices + (7 * vertices if element == "quadratic" else 0)        # edges ≈ 7 vertices in a tet mesh
    n = 3.0 * nodes
    element_arrays = 5.0 * elements * (3 * n_k) ** 2 * 8
    matrices = 2.0 * elements * (3 * n_k) ** 2 * 12 / 4                       # K, M after summing duplicates
    return element_arrays + matrices + 30.0 * n ** (4.0 / 3.0) * 12


def available_bytes() -> float:
    """Memory available to this process (bytes): the system's available pages (8 GB if unknown)."""
    import os
    try:
        return float(os.sysconf("SC_AVPHYS_PAGES") * os.sysconf("SC_PAGE_SIZE"))
    except (ValueError, OSError, AttributeError):
        return float(8 << 30)


class TetLocator:
    """Which tetrahedron of a mesh holds a point: ``locator(points)`` -> (element (n,), inside (n,)), the element
    whose barycentric coordinates are least negative, inside when it contains the point to 1e-9 of the mesh's
    size. ``a`` (n_t, 3) each element's first vertex, ``inv`` (n_t, 3, 3) the inverse of its edge matrix."""

    def __init__(self, mesh):
        p, t = mesh.p, mesh.t
        self.a = p[:, t[0]].T
        A = np.stack([p[:, t[1]].T - self.a, p[:, t[2]].T - self.a, p[:, t[3]].T - self.a], axis=2)
        self.inv = np.linalg.inv(A)
        self.size = float(np.max(p.max(axis=1) - p.min(axis=1)))

    def __call__(self, points) -> tuple[np.ndarray, np.ndarray]:
        points = np.atleast_2d(np.asarray(points, float))
        cells = np.empty(len(points), np.int64)
        ok = np.empty(len(points), bool)
        for i, x in enumerate(points):                      # few points (body points), all elements at once
            lam = np.einsum("tij,tj->ti", self.inv, x - self.a)
            lmin = np.minimum(lam.min(axis=1), 1.0 - lam.sum(axis=1))
            c = int(np.argmax(lmin))
            cells[i] = c
            h = np.linalg.norm(np.linalg.inv(self.inv[c]), axis=0).max()
            ok[i] = lmin[c] >= -1e-9 * self.size / max(h, 1e-300)
        return cells, ok
