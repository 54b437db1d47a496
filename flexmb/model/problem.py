"""What the system hands a solver: a ``Problem``.

A problem is the first-order ODE ẏ = rhs(t, y) on y = [q, v] with what a solver may exploit:

- ``second_order``: q̇ = v exactly (no quaternions), as an implicit structural method needs;
- ``linear_form(t)``: (A(t), b(t)) with ẏ = A y + b when the problem is linear in y (every reference
  motion prescribed), else None; ``jacobian(t, y)``: ∂ẏ/∂y when known analytically, else None;
- ``time_invariant``: A and b do not depend on t (constant speeds, no forcing);
- ``project(t, y) -> (y, drift)``: put a state back on the constraint manifold (positions, then
  velocities) and report how far it was (None without constraints);
- ``scale``: per component, the size at which an absolute error is resolved (atol = rtol · scale).
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable

import numpy as np


@dataclass
class Problem:
    rhs: Callable[[float, np.ndarray], np.ndarray]
    y0: np.ndarray
    n_q: int                                        # position-like entries first, then velocities
    scale: np.ndarray
    second_order: bool = True
    linear_form: Callable | None = None
    jacobian: Callable | None = None
    time_invariant: bool = False
    project: Callable | None = None
    diagnose: Callable | None = None                # (t, y) -> a reason the model broke down there, or ""
    forcing: tuple | None = None                    # (A, b0, [(ν, u, w)]): ẏ = A y + b0 + Σ u cos νt + w sin νt
    corotation: object | None = None                # forcing is in z = G(t) y (``flexmb.model.system.Corotation``)
    drift: dict = field(default_factory=lambda: {"position": 0.0, "velocity": 0.0, "projections": 0})


def output_times(t_end: float, step: float) -> np.ndarray:
    """0, step, 2 step, ..., t_end (t_end always included), (n,) s: the times a run records."""
    n = int(np.floor(t_end / step + 1e-9))
    t = np.arange(n + 1) * step
    if t_end - t[-1] > 1e-12 * max(1.0, t_end):
        t = np.append(t, t_end)
    return t
