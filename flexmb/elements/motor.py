"""``motor``: a joint motor with a linear torque-speed curve, T = T_s (1 − ω/ω0) (stall torque T_s at
rest, zero at the no-load speed ω0, braking above it), on an undriven revolute (N m, rad/s) or
prismatic (N, m/s) joint. All of its power T ω is work (it is the energy source of a run-up)."""
from __future__ import annotations

from ..description.schema import Field, FieldKind
from .base import FORCES, ForceElement


@FORCES.register("motor")
class Motor(ForceElement):
    FIELDS = {"joint": Field(FieldKind.JOINT, required=True),
              "stall_torque": Field(FieldKind.QUANTITY, "joint_force_or_torque", required=True),
              "no_load_speed": Field(FieldKind.QUANTITY, "joint_speed", required=True, check="positive")}
    JOINT = "joint"

    def __init__(self, name, params, source=""):
        super().__init__(name, params, source)
        self.Ts = float(self.params["stall_torque"])
        self.w0 = float(self.params["no_load_speed"])

    def joint_force(self, t, q, v):
        return self.Ts * (1.0 - v / self.w0)
