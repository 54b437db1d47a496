"""Surface meshes of bodies and their deformed positions, r = R + A (ū0 + S q_f).

A body's mesh holds its undeformed surface in body coordinates (the vertices are the ū0 of
points on the surface):

- a beam-like body (circle or annulus section, x from 0 to the length) becomes a tube: the outer
  surface with ``n_along`` sections and ``n_around`` vertices around each, an end cap at x = 0 and
  at x = length (a disc, or a ring for an annulus) and, for an annulus, the inner surface;
- a rigid body given only by mass, centre of mass and inertia becomes a small cube marker at its
  centre of mass, with the side of a steel cube of that mass (kept between 1 cm and 10 cm).

The displacement of every vertex per unit elastic coordinate is the body's own shape matrix at
that point (``BeamShapeSet.evaluate``), so the section tilts with the slope when the shape set has
``rotary_inertia: linear``. Side and cap vertices are separate (a crease at the rim: different
normals); the seam of the tube is shared (smooth shading all around).

Vertex colours: a light steel colour with one dark stripe along the tube (two of the
``n_around`` facets), so that the spin of a round shaft can be seen.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

N_ALONG = 64       # sections along a tube: enough to show the bending of the first few modes
N_AROUND = 24      # vertices around a section: looks round at the sizes drawn

BODY_COLOUR = (0.93, 0.55, 0.22)      # copper-orange: stands out against meshcat's blue background
STRIPE_COLOUR = (0.35, 0.16, 0.05)
RIGID_COLOUR = (0.75, 0.75, 0.78)
STEEL_DENSITY = 7800.0                # (kg/m^3) sizes the marker cube of a mass-only rigid body


@dataclass(frozen=True)
class SurfaceMesh:
    """An undeformed surface in body coordinates.

    vertices : (n_v, 3) body coordinates ū0 (m)
    normals : (n_v, 3) unit outward normals
    faces : (n_t, 3) vertex indices, counter-clockwise seen from outside
    colors : (n_v, 3) RGB in [0, 1]
    size : a characteristic length (m): the tube's length or the marker's side
    """
    vertices: np.ndarray
    normals: np.ndarray
    faces: np.ndarray
    colors: np.ndarray
    size: float

    @property
    def n_vertices(self) -> int:
        return int(self.vertices.shape[0])


# ---------------------------------------------------------------------------- building blocks
def tube_mesh(length: float, r_outer: float, r_inner: float = 0.0, *, n_along: int = N_ALONG,
              n_around: int = N_AROUND, stripe: bool = True,
              colour=BODY_COLOUR) -> SurfaceMesh:
    """Tube along x from 0 to ``length`` (m), outer radius ``r_outer``, inner ``r_inner`` (0: solid).

    Vertices: the outer surface (``(n_along + 1) * n_around``), then per end cap a ring at the outer
    radius and either a centre vertex (solid) or a ring at the inner radius (annulus), then for an
    annulus the inner surface.
    """
    if not (length > 0 and r_outer > 0 and 0 <= r_inner < r_outer):
        raise ValueError(f"tube_mesh: expected length > 0 and 0 <= r_inner < r_outer, got "
                         f"{length}, {r_inner}, {r_outer}")
    x = np.linspace(0.0, length, n_along + 1)
    th = 2.0 * np.pi * np.arange(n_around) / n_around
    c, s = np.cos(th), np.sin(th)
    verts, norms, faces, cols = [], [], [], []
    count = 0

    def add(v, n, col):
        nonlocal count
        verts.append(np.asarray(v, float))
        norms.append(np.asarray(n, float))
        cols.append(np.asarray(col, float))
        start = count
        count += len(verts[-1])
        return start

    def ring_colours(k):
        col = np.tile(colour, (k, 1))
        if stripe:
            col[:2] = STRIPE_COLOUR
        return col

    def surface(radius, outward):
        X = np.repeat(x, n_around)
        Y = np.tile(radius * c, n_along + 1)
        Z = np.tile(radius * s, n_along + 1)
        sign = 1.0 if outward else -1.0
        N = np.stack([np.zeros_like(X), sign * np.tile(c, n_along + 1),
                      sign * np.tile(s, n_along + 1)], axis=1)
        start = add(np.stack([X, Y, Z], axis=1), N, np.tile(ring_colours(n_around), (n_along + 1, 1)))
        i = np.arange(n_along)[:, None]
        j = np.arange(n_around)[None, :]
        a = start + i * n_around + j
        b = start + i * n_around + (j + 1) % n_around
        a2, b2 = a + n_around, b + n_around
        tri = np.concatenate([np.stack([a, b, b2], -1).reshape(-1, 3),
                              np.stack([a, b2, a2], -1).reshape(-1, 3)])
        faces.append(tri if outward else tri[:, ::-1])

    def cap(x0, nx):
        ring_o = np.stack([np.full(n_around, x0), r_outer * c, r_outer * s], axis=1)
        normal = np.tile([nx, 0.0, 0.0], (n_around, 1))
        o = add(ring_o, normal, ring_colours(n_around))
        j = np.arange(n_around)
        jn = (j + 1) % n_around
        if r_inner > 0:
            ring_i = np.stack([np.full(n_around, x0), r_inner * c, r_inner * s], axis=1)
            i0 = add(ring_i, normal, ring_colours(n_around))
            tri = np.concatenate([np.stack([o + j, i0 + j, i0 + jn], 1),
                                  np.stack([o + j, i0 + jn, o + jn], 1)])
        else:
            ctr = add([[x0, 0.0, 0.0]], [[nx, 0.0, 0.0]], [colour])
            tri = np.stack([np.full(n_around, ctr), o + jn, o + j], 1)
        faces.append(tri if nx < 0 else tri[:, ::-1])

    surface(r_outer, True)
    cap(0.0, -1.0)
    cap(length, 1.0)
    if r_inner > 0:
        surface(r_inner, False)
    return SurfaceMesh(np.concatenate(verts), np.concatenate(norms),
                       np.concatenate(faces).astype(np.int64), np.concatenate(cols), float(length))


def box_mesh(lengths, *, center=(0.0, 0.0, 0.0), colour=RIGID_COLOUR) -> SurfaceMesh:
    """Axis-aligned box with sides ``lengths`` (m) centred at ``center`` (flat-shaded)."""
    h = 0.5 * np.asarray(lengths, float)
    ctr = np.asarray(center, float)
    verts, norms, faces = [], [], []
    for axis in range(3):
        for sign in (-1.0, 1.0):
            n = np.zeros(3)
            n[axis] = sign
            u, v = [k for k in range(3) if k != axis]
            quad = []
            for a, b in ((-1, -1), (1, -1), (1, 1), (-1, 1)):
                p = np.zeros(3)
                p[axis], p[u], p[v] = sign * h[axis], a * h[u], b * h[v]
                quad.append(ctr + p)
            start = len(verts)
            verts.extend(quad)
            norms.extend([n] * 4)
            # (u, v, axis) is right-handed for axis 0 and 2 (x: y,z; z: x,y), left-handed for y.
            ccw = (sign > 0) == (axis != 1)
            tri = [[0, 1, 2], [0, 2, 3]] if ccw else [[0, 2, 1], [0, 3, 2]]
            faces.extend([[start + t for t in f] for f in tri])
    return SurfaceMesh(np.array(verts), np.array(norms), np.array(faces, dtype=np.int64),
                       np.tile(colour, (len(verts), 1)), float(2 * h.max()))


def cone_mesh(height: float, radius: float, *, n_around: int = 16, colour=RIGID_COLOUR,
              tip_at_origin: bool = True) -> SurfaceMesh:
    """Cone along +z: tip at the origin and base at z = -height (a bearing pointing up at a
    support point) when ``tip_at_origin``, else base at z = 0 and tip at z = height."""
    th = 2.0 * np.pi * np.arange(n_around) / n_around
    c, s = np.cos(th), np.sin(th)
    z_tip, z_base = (0.0, -height) if tip_at_origin else (height, 0.0)
    slope = radius / height
    side_n = np.stack([c, s, np.full(n_around, slope)], 1) / math.sqrt(1 + slope ** 2)
    base = np.stack([radius * c, radius * s, np.full(n_around, z_base)], 1)
    tips = np.tile([0.0, 0.0, z_tip], (n_around, 1))
    verts = np.concatenate([base, tips, base, [[0.0, 0.0, z_base]]])
    norms = np.concatenate([side_n, side_n, np.tile([0, 0, -1.0], (n_around + 1, 1))])
    j = np.arange(n_around)
    jn = (j + 1) % n_around
    side = np.stack([j, jn, n_around + j], 1)
    b0, ctr = 2 * n_around, 3 * n_around
    bottom = np.stack([np.full(n_around, ctr), b0 + jn, b0 + j], 1)
    return SurfaceMesh(verts, norms, np.concatenate([side, bottom]).astype(np.int64),
                       np.tile(colour, (len(verts), 1)), float(max(height, 2 * radius)))


def transformed(mesh: SurfaceMesh, rotation, translation) -> SurfaceMesh:
    """``mesh`` with every vertex mapped by p -> rotation p + translation."""
    Rm = np.asarray(rotation, float)
    return SurfaceMesh(mesh.vertices @ Rm.T + np.asarray(translation, float), mesh.normals @ Rm.T,
                       mesh.faces, mesh.colors, mesh.size)


def merged(meshes) -> SurfaceMesh:
    """One mesh from several (vertex indices shifted)."""
    meshes = list(meshes)
    offsets = np.cumsum([0] + [m.n_vertices for m in meshes[:-1]])
    return SurfaceMesh(np.concatenate([m.vertices for m in meshes]),
                       np.concatenate([m.normals for m in meshes]),
                       np.concatenate([m.faces + o for m, o in zip(meshes, offsets)]),
                       np.concatenate([m.colors for m in meshes]),
                       max(m.size for m in meshes))


# ---------------------------------------------------------------------------- bodies
def body_mesh(spec, *, n_along: int = N_ALONG, n_around: int = N_AROUND) -> SurfaceMesh:
    """The undeformed surface of a body description (``flexmb.scenario.spec.BodySpec``)."""
    if spec.geometry is not None:
        from ..quadrature import section_radii
        r_i, r_o = section_radii(spec.geometry.section)
        return tube_mesh(float(spec.geometry.length), r_o, r_i, n_along=n_along,
                         n_around=n_around, stripe=True)
    if spec.inertia is not None:
        side = min(max((float(spec.inertia.mass) / STEEL_DENSITY) ** (1 / 3), 0.01), 0.1)
        return box_mesh((side, side, side), center=np.asarray(spec.inertia.com, float))
    raise ValueError(f"body {spec.name!r}: neither geometry nor inertia to draw")


def body_shapes(spec):
    """The body's shape set (``BeamShapeSet``), or None for a body without elastic coordinates."""
    if spec.kind != "flexible" or spec.shapes is None:
        return None
    from ..shapes import BeamShapeSet
    return BeamShapeSet(spec.shapes, spec.geometry, spec.material)


def vertex_shapes(mesh: SurfaceMesh, shapes) -> np.ndarray:
    """S at the mesh vertices, (n_v, 3, n_f) (m per unit coordinate); (n_v, 3, 0) without shapes."""
    if shapes is None:
        return np.zeros((mesh.n_vertices, 3, 0))
    return shapes.evaluate(mesh.vertices)


def sample_index(time, t: float) -> int:
    """Index of the output time equal to ``t`` (s) within 1e-9 of the output spacing."""
    time = np.asarray(time, float)
    if time.size == 0:
        raise ValueError("the results hold no output time")
    k = int(np.argmin(np.abs(time - t)))
    spacing = float(np.min(np.diff(time))) if time.size > 1 else 1.0
    if abs(time[k] - t) > 1e-9 * max(spacing, 1e-300) + 1e-15:
        raise ValueError(f"t = {t!r} s is not an output time; output times run from "
                         f"{time[0]:.6g} to {time[-1]:.6g} s (nearest: {time[k]:.9g} s)")
    return k


def deformed_vertices(results, body: str, mesh: SurfaceMesh, shapes=None, *, time=None,
                      index=None, scale: float = 1.0, S=None) -> np.ndarray:
    """World positions r = R + A (ū0 + scale S(ū0) q_f) of the mesh vertices at an output time.

    Parameters
    ----------
    results : flexmb.Results
    body : str
        Body name in ``results``.
    mesh : SurfaceMesh
        The body's undeformed surface (``body_mesh``): its vertices are the ū0.
    shapes : BeamShapeSet or None
        The body's own shape set (``body_shapes``); None for a rigid body.
    time, index :
        The output time (s, must be one of ``results.time``) or its index; exactly one.
    scale : float
        Exaggeration of the elastic displacement (1: true scale).
    S : ndarray (n_v, 3, n_f), optional
        ``vertex_shapes(mesh, shapes)`` if already computed.

    Returns
    -------
    ndarray (n_v, 3)
        World coordinates (m).
    """
    if (time is None) == (index is None):
        raise ValueError("deformed_vertices: give exactly one of time= and index=")
    k = sample_index(results.time, time) if index is None else int(index)
    b = results[body]
    R = np.asarray(b.position[k], float)
    A = np.asarray(b.rotation[k], float)
    u = mesh.vertices.copy()
    q = np.asarray(b.q_f[k], float)
    if q.size:
        S = vertex_shapes(mesh, shapes) if S is None else S
        if S.shape[2] != q.size:
            raise ValueError(f"body {body!r}: the shape set has {S.shape[2]} functions but the "
                             f"results hold {q.size} elastic coordinates")
        u = u + scale * (S @ q)
    return R + u @ A.T
