"""Signals: time functions of applied loads (a constant, a harmonic, or a table interpolated
linearly), scalar or 3-vector, in SI units. ``Signal(t)`` returns a float or an array (3,).

- constant: ``value``;
- harmonic: ``offset + amplitude sin(2 pi frequency t + phase)``;
- table: piecewise-linear through ``(times[k], values[k])``, held constant before the first and after
  the last time (times strictly increasing).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

TWO_PI = 2.0 * math.pi


class Signal:
    """A load history; ``__call__(t)`` gives its value at time t (s)."""
    size: int = 1

    def __call__(self, t: float):
        raise NotImplementedError



@dataclass(frozen=True, eq=False)
class Constant(Signal):
    value: object            # float or (3,) array
    size: int = 1

    def __call__(self, t: float):
        return self.value



@dataclass(frozen=True, eq=False)
class Harmonic(Signal):
    amplitude: object        # float or (3,)
    frequency: float         # Hz
    phase: float = 0.0       # rad
    offset: object = 0.0
    size: int = 1

    def __call__(self, t: float):
        return self.offset + self.amplitude * math.sin(TWO_PI * self.frequency * t + self.phase)



@dataclass(frozen=True, eq=False)
class Table(Signal):
    times: np.ndarray        # (k,) s, increasing
    values: np.ndarray       # (k,) or (k, 3)
    size: int = 1

    def __call__(self, t: float):
        ts, vs = self.times, self.values
        if t <= ts[0]:
            return vs[0] if self.size == 1 else vs[0].copy()
        if t >= ts[-1]:
            return vs[-1] if self.size == 1 else vs[-1].copy()
        i = int(np.searchsorted(ts, t)) - 1
        s = (t - ts[i]) / (ts[i + 1] - ts[i])
        return (1.0 - s) * vs[i] + s * vs[i + 1]

