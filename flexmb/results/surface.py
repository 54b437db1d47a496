"""Surfaces of bodies for drawing: triangle meshes in body coordinates (pure numpy).

- a beam-like body (circle or annulus section, x from 0 to the length) is a tube: the outer surface with
  ``n_along`` sections and ``n_around`` vertices around each, an end cap at x = 0 and at x = length (a
  disc, or a ring for an annulus) and, for an annulus, the inner surface; a rectangular section gives a
  prism (four flat faces with ``n_along`` sections, two end caps), its +z face darker;
- a rigid body given only by mass, centre of mass and inertia is its equivalent ellipsoid of inertia (the
  uniform solid ellipsoid of that mass and inertia), at its centre of mass.

Side and cap vertices are separate (a crease at the rim: different normals); the seam of the tube is
shared (smooth shading all around). Vertex colours: a light copper colour with one dark stripe along the
tube (two of the ``n_around`` facets), so that the spin of a round shaft can be seen. The engine stores
each body's surface and its shape functions at the vertices in the results (``flexmb.results.data.Drawing``);
the viewers draw markers with the same building blocks.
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
    """The undeformed surface of a body description (``flexmb.description.spec.BodySpec``); a rigid body
    is drawn in a different colour than a flexible one."""
    if spec.geometry is not None:
        rigid = str(spec.kind) == "rigid"
        geo = spec.geometry
        L = float(geo.length)
        colour = RIGID_COLOUR if rigid else BODY_COLOUR
        pieces = []
        for x0, x1, sec in geo.pieces:          # a stepped shaft: one tube (or prism) per step
            along = 8 if rigid else max(4, int(round(n_along * (x1 - x0) / L)))
            pieces.append(transformed(_section_mesh(sec, x1 - x0, along, n_around, colour), np.eye(3),
                                      [x0, *sec.offset]))                # the section's centre, off the axis
        disks = getattr(spec.shapes, "disks", ()) if spec.shapes is not None else ()
        for d in disks:                         # rigid disks (beam_fe): drawn as the solid disk of their inertia
            from ..shapes.beam_fe import disk_size
            r, h = disk_size(d)
            pieces.append(transformed(tube_mesh(h, r, 0.0, n_along=1, n_around=2 * n_around, stripe=True,
                                                colour=RIGID_COLOUR), np.eye(3), [d.at - 0.5 * h, *d.offset]))
        mesh = pieces[0] if len(pieces) == 1 else merged(pieces)
        return mesh
    if spec.inertia is not None:
        ri = spec.inertia
        return inertia_ellipsoid(float(ri.mass), np.asarray(ri.com, float), np.asarray(ri.inertia, float))
    raise ValueError(f"body {spec.name!r}: neither geometry nor inertia to draw")


def _section_mesh(sec, length: float, along: int, n_around: int, colour) -> SurfaceMesh:
    """A tube (round section) or prism (a rectangle, or a general section as its box) along x from 0."""
    from ..numerics.quadrature import section_radii
    if sec.round:
        r_i, r_o = section_radii(sec)
        return tube_mesh(length, r_o, r_i, n_along=along, n_around=n_around, stripe=True, colour=colour)
    return prism_mesh(length, *sec.box, n_along=along, colour=colour)


MIN_SEMI_AXIS = 0.005
"""(m) smallest semi-axis drawn for a body given by mass and inertia (a point mass stays visible)."""


def inertia_ellipsoid(mass: float, com: np.ndarray, inertia: np.ndarray, *, colour=RIGID_COLOUR) -> SurfaceMesh:
    """The uniform solid ellipsoid with the body's mass and inertia tensor about its centre of mass: in
    principal axes a_i² = 5 (I_j + I_k − I_i) / (2 m) (a disk-like rotor becomes a flat disk, a rod a
    cigar), semi-axes at least ``MIN_SEMI_AXIS``."""
    I, R = np.linalg.eigh(0.5 * (inertia + inertia.T))
    tr = I.sum()
    semi = np.sqrt(np.maximum(5.0 * (tr - 2.0 * I) / (2.0 * mass), 0.0))
    semi = np.maximum(semi, MIN_SEMI_AXIS)
    ball = sphere_mesh(1.0, colour=colour)
    verts = (ball.vertices * semi) @ R.T + com
    normals = (ball.normals / semi) @ R.T
    normals /= np.linalg.norm(normals, axis=1)[:, None]
    return SurfaceMesh(verts, normals, ball.faces, ball.colors, float(2 * semi.max()))


def prism_mesh(length: float, width: float, height: float, *, n_along: int = N_ALONG,
               colour=BODY_COLOUR) -> SurfaceMesh:
    """A box along x from 0 to ``length`` with a ``width`` (y) x ``height`` (z) section centred on the
    x axis: four faces, each with ``n_along`` sections (flat normals), and two end caps."""
    x = np.linspace(0.0, length, n_along + 1)
    hy, hz = 0.5 * width, 0.5 * height
    corners = np.array([[hy, -hz], [hy, hz], [-hy, hz], [-hy, -hz]])       # counter-clockwise seen from +x
    verts, norms, faces, cols = [], [], [], []
    count = 0
    for k in range(4):
        a, b = corners[k], corners[(k + 1) % 4]
        edge = b - a
        nrm = np.array([0.0, edge[1], -edge[0]]) / np.linalg.norm(edge)  # outward
        V = np.concatenate([np.stack([x, np.full_like(x, a[0]), np.full_like(x, a[1])], 1),
                            np.stack([x, np.full_like(x, b[0]), np.full_like(x, b[1])], 1)])
        i = np.arange(n_along)
        f = np.concatenate([np.stack([count + i, count + i + 1, count + n_along + 2 + i], 1),
                            np.stack([count + i, count + n_along + 2 + i, count + n_along + 1 + i], 1)])
        if nrm @ np.cross([1.0, 0, 0], [0, *edge]) < 0:
            f = f[:, ::-1]
        c = np.tile(STRIPE_COLOUR if k == 1 else colour, (len(V), 1))
        verts.append(V), norms.append(np.tile(nrm, (len(V), 1))), faces.append(f), cols.append(c)
        count += len(V)
    for x0, nx in ((0.0, -1.0), (length, 1.0)):
        V = np.stack([np.full(4, x0), corners[:, 0], corners[:, 1]], 1)
        f = np.array([[0, 1, 2], [0, 2, 3]]) + count
        if nx < 0:
            f = f[:, ::-1]
        verts.append(V), norms.append(np.tile([nx, 0.0, 0.0], (4, 1))), faces.append(f)
        cols.append(np.tile(colour, (4, 1)))
        count += 4
    return SurfaceMesh(np.concatenate(verts), np.concatenate(norms), np.concatenate(faces).astype(np.int64),
                       np.concatenate(cols), float(length))


def sphere_mesh(radius: float, *, colour=RIGID_COLOUR, center=(0.0, 0.0, 0.0), n: int = 12) -> SurfaceMesh:
    """A UV sphere of ``radius`` (m) with ``n`` latitude bands and 2 n longitudes."""
    th = np.linspace(0.0, np.pi, n + 1)
    ph = 2.0 * np.pi * np.arange(2 * n) / (2 * n)
    st, ct = np.sin(th)[:, None], np.cos(th)[:, None]
    N = np.stack([st * np.cos(ph)[None, :], st * np.sin(ph)[None, :], np.broadcast_to(ct, (n + 1, 2 * n))],
                 axis=-1).reshape(-1, 3)
    m = 2 * n
    i = np.arange(n)[:, None]
    j = np.arange(m)[None, :]
    a, b = i * m + j, i * m + (j + 1) % m
    faces = np.concatenate([np.stack([a, a + m, b + m], -1).reshape(-1, 3),
                            np.stack([a, b + m, b], -1).reshape(-1, 3)])
    return SurfaceMesh(radius * N + np.asarray(center, float), N, faces.astype(np.int64),
                       np.tile(colour, (len(N), 1)), 2.0 * radius)


def sweep_mesh(curve: np.ndarray, radius: float, *, n_around: int = 8, colour=RIGID_COLOUR) -> SurfaceMesh:
    """A tube of ``radius`` swept along the polyline ``curve`` (k, 3) (open ends): springs, wires."""
    curve = np.asarray(curve, float)
    tang = np.gradient(curve, axis=0)
    tang /= np.linalg.norm(tang, axis=1)[:, None]
    ref = np.array([0.0, 0.0, 1.0]) if abs(tang[0, 2]) < 0.9 else np.array([0.0, 1.0, 0.0])
    verts, norms = [], []
    th = 2.0 * np.pi * np.arange(n_around) / n_around
    u = np.cross(tang[0], ref)
    u /= np.linalg.norm(u)
    for p, t in zip(curve, tang):
        u = u - (u @ t) * t                    # parallel transport of the normal
        u /= np.linalg.norm(u)
        w = np.cross(t, u)
        ring = np.cos(th)[:, None] * u + np.sin(th)[:, None] * w
        verts.append(p + radius * ring)
        norms.append(ring)
    k = len(curve)
    i = np.arange(k - 1)[:, None]
    j = np.arange(n_around)[None, :]
    a, b = i * n_around + j, i * n_around + (j + 1) % n_around
    faces = np.concatenate([np.stack([a, b, b + n_around], -1).reshape(-1, 3),
                            np.stack([a, b + n_around, a + n_around], -1).reshape(-1, 3)])
    V = np.concatenate(verts)
    return SurfaceMesh(V, np.concatenate(norms), faces.astype(np.int64), np.tile(colour, (len(V), 1)),
                       float(np.ptp(curve, axis=0).max()))


def coil_mesh(*, turns: int = 8, coil_radius: float = 0.1, wire_radius: float = 0.012,
              colour=RIGID_COLOUR) -> SurfaceMesh:
    """A helical spring along x from 0 to 1 (unit length: scale its x to the spring's length), with
    straight leads of 0.1 at both ends."""
    s = np.linspace(0.1, 0.9, 24 * turns + 1)
    ang = 2.0 * np.pi * turns * (s - 0.1) / 0.8
    helix = np.stack([s, coil_radius * np.cos(ang), coil_radius * np.sin(ang)], axis=1)
    curve = np.vstack([[0.0, coil_radius, 0.0], helix, [1.0, coil_radius, 0.0]])
    curve[0, 1] = curve[-1, 1] = 0.0
    return sweep_mesh(curve, wire_radius, colour=colour)
