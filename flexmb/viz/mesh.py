"""Deformed positions of the bodies' surfaces, r = R + A (ū0 + S q_f), from a run's results.

The surfaces and the body's own shape functions at their vertices come with the results
(``flexmb.results.data.Drawing``, built by ``flexmb.results.surface``): the displacement of every vertex per unit
elastic coordinate is the body's shape matrix at that point, so the section tilts with the slope when
the shape set tilts it (``rotary_inertia: linear``).
"""
from __future__ import annotations

import numpy as np

from ..results.surface import SurfaceMesh, box_mesh, cone_mesh, merged, transformed, tube_mesh


def drawing_mesh(drawing) -> SurfaceMesh:
    """The ``SurfaceMesh`` of a results ``Drawing``."""
    return SurfaceMesh(np.asarray(drawing.vertices, float), np.asarray(drawing.normals, float),
                       np.asarray(drawing.faces, np.int64), np.asarray(drawing.colors, float),
                       float(drawing.size))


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


def deformed_vertices(results, body: str, *, time=None, index=None, scale: float = 1.0) -> np.ndarray:
    """World positions r = R + A (ū0 + scale S(ū0) q_f) of a body's surface vertices at an output time.

    Parameters
    ----------
    results : flexmb.Results
    body : str
        Body name in ``results`` (with its ``drawing``).
    time, index :
        The output time (s, must be one of ``results.time``) or its index; exactly one.
    scale : float
        Exaggeration of the elastic displacement (1: true scale).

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
    u = np.asarray(b.drawing.vertices, float).copy()
    q = np.asarray(b.q_f[k], float)
    if q.size:
        S = np.asarray(b.drawing.shapes, float)
        if S.shape[2] != q.size:
            raise ValueError(f"body {body!r}: the shape set has {S.shape[2]} functions but the "
                             f"results hold {q.size} elastic coordinates")
        u = u + scale * (S @ q)
    return R + u @ A.T
