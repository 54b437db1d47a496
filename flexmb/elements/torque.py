"""``torque``: an applied torque, either on a body (``body``, optional ``at`` whose axes
``axes: body`` refers to; a 3-vector T(t) in world or body axes) or on a joint's coordinate
(``joint``; a scalar T(t), N m on a revolute joint, N on a prismatic one). The joint must not be
driven. All of its power is work."""
from __future__ import annotations

import numpy as np

from ..description import schema as S
from ..description.schema import Field, FieldKind
from ..description.units import Kind
from .base import ZERO3, FORCES, ForceElement


@FORCES.register("torque")
class Torque(ForceElement):
    FIELDS = {"body": S.body(required=False), "at": S.point("body"),
              "joint": S.joint(required=False),
              "torque": Field(FieldKind.SIGNAL, "joint_force_or_torque", required=True, size=0,
                              body_unit=Kind.TORQUE),
              "axes": S.choice(("world", "body"), default="world")}
    POINTS = (("body", "at"),)
    JOINT = "joint"

    @classmethod
    def check(cls, params):
        has_body, has_joint = params.get("body") is not None, params.get("joint") is not None
        if has_body == has_joint:
            return [("", "expected exactly one of 'body' (a torque on a body) and 'joint' (a torque on "
                         f"a joint's coordinate), got {'both' if has_body else 'neither'}")]
        return []

    def __init__(self, name, params, source=""):
        super().__init__(name, params, source)
        self.signal = self.params["torque"]
        self.body_axes = self.params.get("axes", "world") == "body"

    def wrenches(self, t, X):
        if not X:
            return []
        T = np.asarray(self.signal(t), float)
        return [(ZERO3, X[0].A @ T if self.body_axes else T)]

    def joint_force(self, t, q, v):
        return float(self.signal(t)) if self.joint is not None else 0.0
