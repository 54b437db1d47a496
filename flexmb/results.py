"""Results of a time simulation: typed containers, HDF5 file and summary.

Layout of ``results.h5`` (see the README):
``/time`` (n,), ``/bodies/<body>/{q_f, q_f_dot}`` (n, n_f) with attribute ``names``,
``/bodies/<body>/position`` (n, 3), ``/bodies/<body>/rotation`` (n, 3, 3),
``/joints/<joint>/{q, v}`` (n, nq) and (n, nv) in Pinocchio's conventions;
root attributes ``scenario`` (resolved YAML text), ``flexmb_version``, ``status``, ``message``.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np


@dataclass
class BodyResult:
    names: tuple[str, ...]          # elastic coordinate names, e.g. ('axial.1', 'y.1', 'z.1')
    q_f: np.ndarray                 # (n, n_f) m
    q_f_dot: np.ndarray             # (n, n_f) m/s, body frame
    position: np.ndarray            # (n, 3) m, reference frame origin in world
    rotation: np.ndarray            # (n, 3, 3) reference frame orientation A (body -> world)

    def coordinate(self, name: str) -> np.ndarray:
        """History (n,) of one elastic coordinate by name."""
        try:
            return self.q_f[:, self.names.index(name)]
        except ValueError:
            raise KeyError(f"no elastic coordinate {name!r}; valid: {list(self.names)}") from None


@dataclass
class JointResult:
    q: np.ndarray                   # (n, nq)
    v: np.ndarray                   # (n, nv)


@dataclass
class Results:
    name: str
    time: np.ndarray                # (n,) s
    bodies: dict[str, BodyResult]
    joints: dict[str, JointResult]
    scenario_yaml: str = ""
    status: str = "complete"        # 'complete' | 'failed' | 'interrupted'
    message: str = ""
    steps: int = 0                  # accepted integrator steps
    rhs_evaluations: int = 0
    wall_time_s: float = 0.0
    t_end: float = 0.0              # requested end time (s)
    extra: dict = field(default_factory=dict)

    def __getitem__(self, body: str) -> BodyResult:
        try:
            return self.bodies[body]
        except KeyError:
            raise KeyError(f"no body {body!r}; valid: {list(self.bodies)}") from None
