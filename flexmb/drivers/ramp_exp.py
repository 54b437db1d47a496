"""``ramp_exp``: v = V (1 − e^(−τ t)), a = V τ e^(−τ t), q = q0 + V (t − (1 − e^(−τ t))/τ)
(seed paper eqs. 45-46)."""
from __future__ import annotations

import math

from ..description.schema import Field, FieldKind
from ..description.units import Kind
from .base import DRIVERS, Driver


@DRIVERS.register("ramp_exp")
class RampExp(Driver):
    FIELDS = {"final_speed": Field(FieldKind.QUANTITY, "joint_speed", required=True),
              "tau": Field(FieldKind.QUANTITY, Kind.RATE, required=True, check="positive")}

    def __init__(self, joint, params):
        super().__init__(joint, params)
        self.V, self.tau = float(self.params["final_speed"]), float(self.params["tau"])

    def evaluate(self, t):
        V, tau = self.V, self.tau
        em1 = math.expm1(-tau * t)
        return self.q0 + V * (t + em1 / tau), -V * em1, V * tau * (em1 + 1.0)

    def steady(self):
        return self.q0, self.V

    @property
    def is_rate(self):
        return True
