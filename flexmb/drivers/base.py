"""The driver interface and its registry."""
from __future__ import annotations

import math
from typing import ClassVar

from ..registry import Registry
from ..description.schema import Field

DRIVERS: Registry = Registry("driver")
TWO_PI = 2.0 * math.pi


class Driver:
    """A prescribed scalar joint motion. ``evaluate(t) -> (q, v, a)``.

    Class attributes: ``FIELDS`` the keys of its mapping (units of kind 'joint_position' /
    'joint_speed' / ... take the joint's: rad or m); ``SCALAR`` the key meant when the driver's value
    is written bare (``speed: 2250 rpm``); ``INITIAL`` whether ``drivers.<joint>.initial`` (the start
    position) applies.
    """
    type_name: ClassVar[str]
    FIELDS: ClassVar[dict[str, Field]] = {}
    SCALAR: ClassVar[str | None] = None
    INITIAL: ClassVar[bool] = True

    def __init__(self, joint: str, params: dict):
        self.joint = joint
        self.params = dict(params)
        self.q0 = float(self.params.get("initial", 0.0))

    def evaluate(self, t: float) -> tuple[float, float, float]:
        raise NotImplementedError

    def steady(self) -> tuple[float, float] | None:
        """(q, v) of the steady motion this driver settles to, for a linearisation: a rate driver
        gives (start, final rate); a driver without a steady rate gives its mean position and 0."""
        raise NotImplementedError

    @property
    def is_rate(self) -> bool:
        """True if it drives a steady rate (a spin that a Campbell diagram may sweep)."""
        return False

    @property
    def constant_rate(self) -> bool:
        """True if v(t) is constant and a(t) = 0 for all t (the motion adds no time dependence to a
        linear problem)."""
        return False

    @property
    def harmonic_frequency(self) -> float:
        """Angular frequency (rad/s) of a motion that is a pure harmonic about a fixed position, else 0:
        such a motion enters a linear problem as an exactly integrable forcing."""
        return 0.0


def make_driver(spec) -> Driver:
    """The driver of a ``DriverSpec`` (joint, kind, params)."""
    return DRIVERS[str(spec.kind)](spec.joint, spec.params)
