"""``force``: an applied force at a body point, F(t) constant, harmonic or tabulated, in world axes or
in the body point's axes (``axes: body``: they turn with the body and, on a flexible body, with the
section at the point). All of its power F·v is work."""
from __future__ import annotations

import numpy as np

from ..description import schema as S
from ..description.units import Kind
from .base import ZERO3, FORCES, ForceElement


@FORCES.register("force")
class PointForce(ForceElement):
    FIELDS = {"body": S.body(), "at": S.point("body"),
              "force": S.signal(Kind.FORCE, 3),
              "axes": S.choice(("world", "body"), default="world")}
    POINTS = (("body", "at"),)

    def __init__(self, name, params, source=""):
        super().__init__(name, params, source)
        self.signal = self.params["force"]
        self.body_axes = self.params.get("axes", "world") == "body"
        # in world axes the generalized force J_pᵀ F(t) does not depend on the state (J_p = A S_P): exact in a
        # linear form; in body axes F turns with the point
        self.linear_in_state = not self.body_axes

    def wrenches(self, t, X):
        F = np.asarray(self.signal(t), float)
        return [(X[0].A @ F if self.body_axes else F, ZERO3)]
