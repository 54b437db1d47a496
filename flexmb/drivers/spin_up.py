"""``spin_up``: v = V (t/T − sin(2π t/T)/(2π)) for t < T, then V; a = (V/T)(1 − cos(2π t/T)):
speed and acceleration are continuous and the acceleration is zero at both ends."""
from __future__ import annotations

import math

from ..description.schema import Field, FieldKind
from ..description.units import Kind
from .base import DRIVERS, TWO_PI, Driver


@DRIVERS.register("spin_up")
class SpinUp(Driver):
    FIELDS = {"final_speed": Field(FieldKind.QUANTITY, "joint_speed", required=True),
              "duration": Field(FieldKind.QUANTITY, Kind.TIME, required=True, check="positive")}

    def __init__(self, joint, params):
        super().__init__(joint, params)
        self.V, self.T = float(self.params["final_speed"]), float(self.params["duration"])

    def evaluate(self, t):
        V, T, q0 = self.V, self.T, self.q0
        if t >= T:
            return q0 + V * (0.5 * T + (t - T)), V, 0.0
        x = TWO_PI * t / T
        q = V * (t * t / (2.0 * T) + T / (TWO_PI * TWO_PI) * (math.cos(x) - 1.0))
        return q0 + q, V * (t / T - math.sin(x) / TWO_PI), V / T * (1.0 - math.cos(x))

    def steady(self):
        return self.q0, self.V

    @property
    def is_rate(self):
        return True
