"""Drivers: prescribed joint motion q(t), v(t), a(t) in closed form (never by differencing).

Every driver is a pure function of time. Units follow the joint: rad, rad/s, rad/s^2 for a
revolute joint; m, m/s, m/s^2 for a prismatic one.

Profiles (T = duration, V = final speed):

- ``speed``:    q = q0 + V t,  v = V,  a = 0
- ``ramp_exp``: v = V (1 - e^(-tau t)),  a = V tau e^(-tau t),  q = q0 + V (t - (1 - e^(-tau t))/tau)
  (seed paper eqs. 45-46)
- ``harmonic``: q = offset + X sin(2 pi f t + phase)
- ``spin_up``:  v = V (t/T - sin(2 pi t/T)/(2 pi)) for t < T, then V; a = (V/T)(1 - cos(2 pi t/T)):
  speed and acceleration are continuous, acceleration is zero at both ends.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

from ..scenario.spec import DriverKind, DriverSpec

TWO_PI = 2.0 * math.pi


@dataclass(frozen=True)
class Driver:
    """A prescribed scalar joint motion. ``evaluate(t) -> (q, v, a)``."""
    joint: str
    kind: DriverKind
    params: dict

    def evaluate(self, t: float) -> tuple[float, float, float]:
        p = self.params
        k = self.kind
        if k is DriverKind.SPEED:
            V = p["speed"]
            return p.get("initial", 0.0) + V * t, V, 0.0
        if k is DriverKind.RAMP_EXP:
            V, tau = p["final_speed"], p["tau"]
            e = math.exp(-tau * t)
            return p.get("initial", 0.0) + V * (t + math.expm1(-tau * t) / tau), -V * math.expm1(-tau * t), V * tau * e
        if k is DriverKind.HARMONIC:
            X, w = p["amplitude"], TWO_PI * p["frequency"]
            ph = w * t + p.get("phase", 0.0)
            s, c = math.sin(ph), math.cos(ph)
            return p.get("offset", 0.0) + X * s, X * w * c, -X * w * w * s
        if k is DriverKind.SPIN_UP:
            V, T = p["final_speed"], p["duration"]
            q0 = p.get("initial", 0.0)
            if t >= T:
                return q0 + V * (0.5 * T + (t - T)), V, 0.0
            x = TWO_PI * t / T
            q = V * (t * t / (2.0 * T) + T / (TWO_PI * TWO_PI) * (math.cos(x) - 1.0))
            v = V * (t / T - math.sin(x) / TWO_PI)
            a = V / T * (1.0 - math.cos(x))
            return q0 + q, v, a
        raise ValueError(f"unknown driver kind {k!r}")  # unreachable: the loader validates kinds


def make_driver(spec: DriverSpec) -> Driver:
    return Driver(joint=spec.joint, kind=DriverKind(spec.kind), params=dict(spec.params))
