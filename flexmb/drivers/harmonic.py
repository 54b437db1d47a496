"""``harmonic``: q = offset + X sin(2 π f t + phase)."""
from __future__ import annotations

import math

from ..description.schema import Field, FieldKind
from ..description.units import Kind
from .base import DRIVERS, TWO_PI, Driver


@DRIVERS.register("harmonic")
class Harmonic(Driver):
    FIELDS = {"amplitude": Field(FieldKind.QUANTITY, "joint_position", required=True),
              "frequency": Field(FieldKind.QUANTITY, Kind.FREQUENCY, required=True, check="positive"),
              "phase": Field(FieldKind.QUANTITY, Kind.ANGLE, default=0.0),
              "offset": Field(FieldKind.QUANTITY, "joint_position", default=0.0)}
    INITIAL = False

    def __init__(self, joint, params):
        super().__init__(joint, params)
        p = self.params
        self.X, self.w = float(p["amplitude"]), TWO_PI * float(p["frequency"])
        self.phase, self.offset = float(p.get("phase", 0.0)), float(p.get("offset", 0.0))

    def evaluate(self, t):
        X, w = self.X, self.w
        ph = w * t + self.phase
        s, c = math.sin(ph), math.cos(ph)
        return self.offset + X * s, X * w * c, -X * w * w * s

    def steady(self):
        return self.offset, 0.0

    @property
    def harmonic_frequency(self):
        return self.w
