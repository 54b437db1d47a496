"""What the results say about the model itself: each body's surface with its shape functions at the
vertices and its supports (so that viewers draw a run from its results alone), and the warnings a run
owes its reader (deflections beyond the small-deflection range of the linear FFR body)."""
from __future__ import annotations

import numpy as np

from ..results.data import Drawing
from ..results.surface import BODY_COLOUR, body_mesh

SMALL_DEFLECTION = 0.10
"""Largest elastic displacement, as a fraction of the body's length, that the linear floating-frame
model (small deformation about the reference frame) is meant for; beyond it a run gets a warning."""


def drawings(model) -> dict[str, Drawing]:
    """{body: Drawing} of a model's bodies."""
    out = {}
    for b in model.bodies:
        surface = getattr(b.shapes, "surface", None)
        if surface is not None:                     # a meshed solid: its boundary facets and nodal shapes
            v, f, n, S = surface()
            colours = np.tile(BODY_COLOUR, (len(v), 1))
            size = float(np.max(v.max(axis=0) - v.min(axis=0)))
            out[b.name] = Drawing(v, f, n, colours, S, [(np.asarray(p, float), kind) for p, kind in b.shapes.supports()],
                                  size)
            continue
        mesh = body_mesh(b.spec)
        if b.shapes is not None:
            S = b.shapes.evaluate(mesh.vertices)
            supports = [(np.asarray(p, float), kind) for p, kind in b.shapes.supports()]
        else:
            S = np.zeros((mesh.n_vertices, 3, 0))
            supports = []
        out[b.name] = Drawing(mesh.vertices, mesh.faces, mesh.normals, mesh.colors, S, supports, mesh.size)
    return out


def _stiffening_hint(b) -> str:
    """A hint for a body whose shapes could carry geometric stiffening but do not."""
    sh = b.shapes
    if sh is None or not sh.supports_geometric_stiffening or sh.geometric_stiffening:
        return ""
    return ("; if axial loads act on it (spin about an axis across it, gravity or thrust along it), set "
            "shapes.beam_modes.geometric_stiffening: true (without it the spin softens the bending and the "
            "motion diverges above the first bending frequency)")


def small_deflection_warnings(model, results) -> list[str]:
    """One line per flexible body whose elastic displacement exceeds SMALL_DEFLECTION of its length (after the
    scenario loader's own warnings, ``Scenario.warnings``)."""
    out = list(getattr(model.scenario, "warnings", ()))
    t = np.asarray(results.time, float)
    for b in model.bodies:
        br = results.bodies[b.name]
        if not b.n_f or br.drawing is None or not len(t):
            continue
        S = br.drawing.shapes
        pick = np.unique(np.linspace(0, len(S) - 1, min(len(S), 400)).astype(int))
        Sp = S[pick].reshape(-1, b.n_f)                             # (3 n_p, n_f)
        q = np.asarray(br.q_f, float)
        L = b.spec.length or br.length
        # |S(P) q| <= |S(P)|_F |q|: only the samples whose bound passes the limit are computed point by point
        # (a run in the small-deflection range costs one norm per sample, not 3 n_p n_f products)
        with np.errstate(over="ignore", invalid="ignore"):
            bound = np.sqrt((S[pick] ** 2).sum(axis=(1, 2)).max()) * np.sqrt((q ** 2).sum(axis=1))
        d = np.where(np.isfinite(bound), bound, np.inf)
        near = np.flatnonzero(~(bound <= SMALL_DEFLECTION * L))
        if near.size:
            with np.errstate(over="ignore", invalid="ignore"):
                d[near] = np.sqrt(((q[near] @ Sp.T).reshape(near.size, len(pick), 3) ** 2).sum(-1)).max(axis=1)
            d[near] = np.where(np.isfinite(d[near]), d[near], np.inf)
        k = int(np.argmax(d))
        if d[k] > SMALL_DEFLECTION * L:
            first = int(np.argmax(d > SMALL_DEFLECTION * L))
            big = "non-finite" if not np.isfinite(d[k]) else f"{d[k]:.3g} m ({100 * d[k] / L:.3g} % of its length)"
            out.append(f"body '{b.name}': elastic displacement beyond the small-deflection range of the "
                       f"floating-frame model ({100 * SMALL_DEFLECTION:g} % of its length {L:g} m) from t = "
                       f"{t[first]:.4g} s, largest {big} at t = {t[k]:.4g} s: results past there are not "
                       f"physical" + _stiffening_hint(b))
    return out
