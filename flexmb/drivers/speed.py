"""``speed``: constant rate, q = initial + speed t, v = speed, a = 0."""
from __future__ import annotations

from ..description.schema import Field, FieldKind
from .base import DRIVERS, Driver


@DRIVERS.register("speed")
class Speed(Driver):
    FIELDS = {"speed": Field(FieldKind.QUANTITY, "joint_speed", required=True)}
    SCALAR = "speed"

    def __init__(self, joint, params):
        super().__init__(joint, params)
        self.speed = float(self.params["speed"])

    def evaluate(self, t):
        return self.q0 + self.speed * t, self.speed, 0.0

    def steady(self):
        return self.q0, self.speed

    @property
    def is_rate(self):
        return True

    @property
    def constant_rate(self):
        return True
