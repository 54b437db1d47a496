"""Constraint equations between two body points, built from three kinds of scalar equation.

Points 1 and 2 have world positions p1, p2 and axes A1, A2 (world <- point axes), velocities ṗ and
angular velocities ω (world), and drift accelerations a, α (the accelerations when the unknown
accelerations are zero). With d = p2 − p1:

- ``fixed direction`` e (world):          g = e·d;            ġ = e·(ṗ2 − ṗ1)
- ``direction of point 1`` n = A1 n̂:      g = n·d;            ġ = n·(ṗ2 − ṗ1) + (n × d)·ω1
- ``angle`` u = A1 û, v = A2 v̂ (û ⊥ v̂ when the constraint holds):
                                         g = u·v;            ġ = (u × v)·(ω1 − ω2)

Each equation gives its residual g, its row of the Jacobian with respect to x1 = [ṗ1; ω1] and
x2 = [ṗ2; ω2] (g1, g2 (6,)), and the drift ζ of g̈ = g1·ẍ1 + g2·ẍ2 + ζ:
  fixed direction:  ζ = e·(a2 − a1)
  direction of 1:   ζ = n·(a2 − a1) + 2 (ω1 × n)·(ṗ2 − ṗ1) + (α1 × n + ω1 × (ω1 × n))·d
  angle:            ζ = [(ω1 × u) × v + u × (ω2 × v)]·(ω1 − ω2) + (u × v)·(α1 − α2).
The reaction on point 1 is the wrench Σ λ_k g1_k (force, torque in world axes).
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from ..registry import Registry

CONSTRAINTS: Registry = Registry("constraint")

FIXED, DIR1, ANGLE = "fixed direction", "direction of point 1", "angle"


@dataclass(frozen=True)
class Equation:
    """One scalar constraint equation: ``kind`` (FIXED, DIR1, ANGLE), its vectors (in world axes for
    FIXED, point-1 axes for DIR1 and for the first vector of ANGLE, point-2 axes for the second) and a
    label for messages (e.g. 'y', 'rotation about x')."""
    kind: str
    a: np.ndarray
    b: np.ndarray | None = None
    label: str = ""


class Closure:
    """A constraint type. ``NEEDS_AXIS``: it takes an ``axis`` (in point 1's axes)."""
    type_name: ClassVar[str]
    NEEDS_AXIS: ClassVar[bool] = False

    def __init__(self, name: str, *, axis=None, planar=None, source: str = ""):
        self.name = name
        self.axis = None if axis is None else np.asarray(axis, float)
        self.planar = None if planar is None else np.asarray(planar, float)
        self.source = source
        self.equations: tuple[Equation, ...] = ()
        self._plain: tuple = ()           # the equations as (kind, a, b) with float tuples (``bind``)
        self.bound = False                # ``bind`` has run

    @classmethod
    def check(cls, axis, planar) -> str | None:
        """A problem with the axis/plane combination, or None."""
        return None

    def bind(self, A1: np.ndarray, A2: np.ndarray) -> None:
        """Build the equations from the points' axes in the initial configuration: a vector fixed in
        point 2 that must stay aligned with one of point 1 is taken where point 1's is at t = 0, so the
        constraint keeps the relative orientation the two points have at the start (except what it
        leaves free). Once only (``flexmb.model.prepare.prepare`` binds every constraint of a model): a second call
        raises ``ModelNotPrepared``, as does ``evaluate`` before the first."""
        from ..errors import ModelNotPrepared
        if self.bound:
            raise ModelNotPrepared(f"constraints.{self.name}: bound a second time; a prepared model is frozen "
                                   "(its constraints take their equations from the initial configuration once)")
        self.bound = True
        self.equations = tuple(self.build(lambda u: A2.T @ (A1 @ u)))
        self._plain = tuple((e.kind, tuple(map(float, e.a)), None if e.b is None else tuple(map(float, e.b)))
                            for e in self.equations)

    def build(self, to_point2):
        raise NotImplementedError

    # ---------------------------------------------------------------------------------- evaluation
    def evaluate(self, s1, s2, *, need_drift=True):
        """Residuals g (m,), rows g1, g2 (m, 6) and drifts ζ (m,) for the point states s1, s2
        (objects with p, A, v, w, a, alpha in world axes). Plain float arithmetic: a constraint has at
        most 6 equations of 3-vectors, where numpy's per-call overhead would dominate."""
        if not self.bound:
            from ..errors import ModelNotPrepared
            raise ModelNotPrepared(f"constraints.{self.name}: used before its model was prepared (its equations "
                                   "come from the initial configuration: build models with flexmb.model.prepare.prepare, "
                                   "not build_model alone)")
        g, G1, G2, zeta = [], [], [], []
        p1, p2 = s1.p.tolist(), s2.p.tolist()
        d = (p2[0] - p1[0], p2[1] - p1[1], p2[2] - p1[2])
        A1 = s1.A.tolist()
        A2 = s2.A.tolist()
        w1, w2 = s1.w.tolist(), s2.w.tolist()
        if need_drift:
            v1, v2, a1, a2 = s1.v.tolist(), s2.v.tolist(), s1.a.tolist(), s2.a.tolist()
            al1, al2 = s1.alpha.tolist(), s2.alpha.tolist()
            dv = (v2[0] - v1[0], v2[1] - v1[1], v2[2] - v1[2])
            da = (a2[0] - a1[0], a2[1] - a1[1], a2[2] - a1[2])
            dw = (w1[0] - w2[0], w1[1] - w2[1], w1[2] - w2[2])
            dal = (al1[0] - al2[0], al1[1] - al2[1], al1[2] - al2[2])
        for kind, ea, eb in self._plain:
            if kind == FIXED:
                g.append(_dot(ea, d))
                G1.append((-ea[0], -ea[1], -ea[2], 0.0, 0.0, 0.0))
                G2.append((ea[0], ea[1], ea[2], 0.0, 0.0, 0.0))
                if need_drift:
                    zeta.append(_dot(ea, da))
            elif kind == DIR1:
                n = _mat(A1, ea)
                g.append(_dot(n, d))
                G1.append((-n[0], -n[1], -n[2], *_crs(n, d)))
                G2.append((n[0], n[1], n[2], 0.0, 0.0, 0.0))
                if need_drift:
                    wn = _crs(w1, n)
                    acc = _add(_crs(al1, n), _crs(w1, wn))
                    zeta.append(_dot(n, da) + 2.0 * _dot(wn, dv) + _dot(acc, d))
            else:
                u = _mat(A1, ea)
                v = _mat(A2, eb)
                uv = _crs(u, v)
                g.append(_dot(u, v))
                G1.append((0.0, 0.0, 0.0, *uv))
                G2.append((0.0, 0.0, 0.0, -uv[0], -uv[1], -uv[2]))
                if need_drift:
                    rate = _add(_crs(_crs(w1, u), v), _crs(u, _crs(w2, v)))
                    zeta.append(_dot(rate, dw) + _dot(uv, dal))
        if not need_drift:
            zeta = [0.0] * len(g)
        return np.array(g), np.array(G1).reshape(-1, 6), np.array(G2).reshape(-1, 6), np.array(zeta)


def _dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def _crs(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def _add(a, b):
    return (a[0] + b[0], a[1] + b[1], a[2] + b[2])


def _mat(A, x):
    """A x for a rotation given as nested lists."""
    return (A[0][0] * x[0] + A[0][1] * x[1] + A[0][2] * x[2], A[1][0] * x[0] + A[1][1] * x[1] + A[1][2] * x[2],
            A[2][0] * x[0] + A[2][1] * x[1] + A[2][2] * x[2])
