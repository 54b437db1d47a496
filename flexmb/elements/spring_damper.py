"""``spring_damper``: a linear spring and damper between two body points.

With d = p2 − p1, ℓ = |d|, e = d/ℓ and ℓ̇ = e·(v2 − v1), the tension T = k (ℓ − ℓ0) + c ℓ̇ pulls the
points together: F1 = T e, F2 = −T e. Stored energy ½ k (ℓ − ℓ0)², dissipation c ℓ̇². ``free_length``
ℓ0 defaults to the distance of the two points in the initial (consistent) configuration.
"""
from __future__ import annotations

import math

import numpy as np

from ..description import schema as S
from ..description.units import Kind
from .base import ZERO3, FORCES, ForceElement


@FORCES.register("spring_damper")
class SpringDamper(ForceElement):
    FIELDS = {"body1": S.body(world=True), "at1": S.point("body1"),
              "body2": S.body(world=True), "at2": S.point("body2"),
              "stiffness": S.quantity(Kind.STIFFNESS, required=True, check="nonnegative"),
              "damping": S.quantity(Kind.DAMPING, default=0.0, check="nonnegative"),
              "free_length": S.quantity(Kind.LENGTH, check="nonnegative",
                                        doc="default: the initial distance of the points")}
    POINTS = (("body1", "at1"), ("body2", "at2"))

    def __init__(self, name, params, source=""):
        super().__init__(name, params, source)
        self.k = float(self.params["stiffness"])
        self.c = float(self.params.get("damping") or 0.0)
        fl = self.params.get("free_length")
        self._l0 = None if fl is None else float(fl)

    @property
    def l0(self) -> float:
        """The free length ℓ0 (m): ``free_length``, or the initial distance of the points once bound."""
        if self._l0 is None:
            raise self._unbound("its default free length")
        return self._l0

    def _bind(self, X0):
        if self._l0 is None:
            self._l0 = float(np.linalg.norm(X0[1].p - X0[0].p))

    def _geometry(self, X):
        d = X[1].p - X[0].p
        length = math.sqrt(float(d @ d))
        e = d / length if length > 1e-15 else ZERO3
        return length, e, float(e @ (X[1].v - X[0].v))

    def wrenches(self, t, X):
        length, e, rate = self._geometry(X)
        T = self.k * (length - self.l0) + self.c * rate
        return [(T * e, ZERO3), (-T * e, ZERO3)]

    def potential(self, X):
        length, _, _ = self._geometry(X)
        return 0.5 * self.k * (length - self.l0) ** 2

    def powers(self, t, X, q=0.0, v=0.0):
        _, _, rate = self._geometry(X)
        return 0.0, self.c * rate * rate
