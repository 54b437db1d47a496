"""The force-element interface.

An element is built from its validated keys (SI values, ``flexmb.description.spec.ForceSpec.params``).
At each evaluation it receives the states of its body points (``MarkerState``: world position, axes,
velocity and angular velocity) and, for joint elements, the joint's coordinate and rate, and returns

- ``wrenches(t, X)``: per point the force F (N) and torque τ (N m) it applies there, world axes;
- ``joint_force(t, q, v)``: the generalized force on its joint's coordinate (N m or N);
- ``potential(X)``: the energy it stores (J);
- ``powers(t, X, q, v)``: (work, dissipated) power (W): what it feeds into the system beyond its own
  potential, and what it removes. The identity  P = −dV/dt + work − dissipated, with P the power of its
  wrenches (and joint force) on the motion, holds for every element (tested by finite differences).
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from ..registry import Registry
from ..description.schema import Field

FORCES: Registry = Registry("force element")
ZERO3 = np.zeros(3)


@dataclass
class MarkerState:
    """A body point's frame: p (3,) m, A (3, 3) axes -> world, v (3,) m/s, w (3,) rad/s (world)."""
    p: np.ndarray
    A: np.ndarray
    v: np.ndarray
    w: np.ndarray


class ForceElement:
    """Base class. ``FIELDS``: its keys; ``POINTS``: the (body key, point key) pairs naming its body
    points, in the order ``wrenches`` returns them; ``JOINT``: the key naming the joint it acts on."""
    type_name: ClassVar[str]
    FIELDS: ClassVar[dict[str, Field]] = {}
    POINTS: ClassVar[tuple[tuple[str, str], ...]] = ()
    JOINT: ClassVar[str | None] = None

    def __init__(self, name: str, params: dict, source: str = ""):
        self.name = name
        self.params = dict(params)
        self.source = source

    @classmethod
    def check(cls, params: dict) -> list[tuple[str, str]]:
        """Cross-key problems as (key, message) pairs (after each key passed its own check)."""
        return []

    def points(self) -> list[tuple[str, np.ndarray]]:
        """(body name, point) of each body point, in ``POINTS`` order (absent keys skipped)."""
        out = []
        for bkey, pkey in self.POINTS:
            if self.params.get(bkey) is not None:
                out.append((self.params[bkey], self.params.get(pkey)))
        return out

    @property
    def joint(self) -> str | None:
        return self.params.get(self.JOINT) if self.JOINT else None

    bound: bool = False
    """Whether ``bind`` has run (``flexmb.model.prepare.prepare`` binds every element of a model, once)."""

    def bind(self, X0: list[MarkerState]) -> None:
        """Called once, by ``flexmb.model.prepare.prepare``, with the initial (consistent) point states (e.g. a default
        free length: ``_bind``). A second call raises ``ModelNotPrepared`` (the model is frozen then)."""
        if self.bound:
            from ..errors import ModelNotPrepared
            raise ModelNotPrepared(f"forces.{self.name} ({self.type_name}): bound a second time; a prepared "
                                   "model is frozen (its elements take their initial state once)")
        self._bind(X0)
        self.bound = True

    def _bind(self, X0: list[MarkerState]) -> None:
        """What ``bind`` takes from the initial point states (nothing by default)."""

    def _unbound(self, what: str):
        """``ModelNotPrepared`` for an element used before ``bind`` gave it ``what``."""
        from ..errors import ModelNotPrepared
        return ModelNotPrepared(f"forces.{self.name} ({self.type_name}): used before its model was prepared "
                                f"({what} comes from the initial configuration: build models with "
                                "flexmb.model.prepare.prepare, not build_model alone)")

    def wrenches(self, t: float, X: list[MarkerState]) -> list[tuple[np.ndarray, np.ndarray]]:
        return [(ZERO3, ZERO3) for _ in X]

    def joint_force(self, t: float, q: float, v: float) -> float:
        return 0.0

    def potential(self, X: list[MarkerState]) -> float:
        return 0.0

    linear_in_state: ClassVar[bool] = False
    """Whether ``linearization`` is the same in every state with the same point positions and axes (true for
    linear springs and dampers whose coefficients do not follow the speed): it may then be computed once."""

    FD_STEP: ClassVar[float] = 1e-6
    """Step (m, rad, m/s, rad/s) of the central differences of ``linearization``: exact for wrenches linear in
    the point states, O(step²) for the others."""

    def linearization(self, t: float, X: list[MarkerState]) -> tuple[np.ndarray, np.ndarray]:
        """(A, B), each (n_p, 6, n_p, 6): the change of the wrenches [F; τ] at each point per change of every
        point's position and small rotation [δp; δφ] (A) and of its velocity and angular velocity [δv; δω]
        (B), world axes, rotations applied as A → exp(δφ) A. Central differences of ``wrenches``."""
        from ..numerics.rotations import exp3
        n = len(X)
        A = np.zeros((n, 6, n, 6))
        B = np.zeros((n, 6, n, 6))
        h = self.FD_STEP

        def moved(k, j, s):
            Y = [MarkerState(x.p, x.A, x.v, x.w) for x in X]
            y = Y[k]
            d = np.zeros(3)
            d[j % 3] = s * h
            if j < 3:
                y.p = y.p + d
            elif j < 6:
                y.A = exp3(d) @ y.A
            elif j < 9:
                y.v = y.v + d
            else:
                y.w = y.w + d
            W = self.wrenches(t, Y)
            return np.array([np.concatenate([F, T]) for F, T in W])

        for k in range(n):
            for j in range(12):
                col = (moved(k, j, 1.0) - moved(k, j, -1.0)) / (2.0 * h)
                (A if j < 6 else B)[:, :, k, j % 6] = col
        return A, B

    def powers(self, t: float, X: list[MarkerState], q: float = 0.0, v: float = 0.0) -> tuple[float, float]:
        """(work, dissipated) power (W); the default: all of its power is work."""
        P = sum(F @ x.v + T @ x.w for (F, T), x in zip(self.wrenches(t, X), X))
        if self.JOINT:
            P += self.joint_force(t, q, v) * v
        return float(P), 0.0
