"""Time simulation of a scenario: build the system, integrate, collect ``Results``."""
from __future__ import annotations

import time

import numpy as np

from .errors import ModelError, SimulationFailed
from .results import BodyResult, JointResult, Results
from .scenario.spec import Scenario
from .solve.integrate import integrate
from .system import System


def output_times(t_end: float, step: float) -> np.ndarray:
    """0, step, 2 step, ..., t_end (t_end always included)."""
    n = int(np.floor(t_end / step + 1e-9))
    t = np.arange(n + 1) * step
    if t_end - t[-1] > 1e-12 * max(1.0, t_end):
        t = np.append(t, t_end)
    return t


def collect(system: System, t: np.ndarray, Y: np.ndarray) -> tuple[dict, dict]:
    """Body and joint histories at the output times (kinematics recomputed from the drivers)."""
    skel = system.skel
    n = len(t)
    pos = {s.name: np.empty((n, 3)) for s in system.slots}
    rot = {s.name: np.empty((n, 3, 3)) for s in system.slots}
    jq = {name: np.empty((n, ji.nq)) for name, ji in skel.joints.items()}
    jv = {name: np.empty((n, ji.nv)) for name, ji in skel.joints.items()}
    for k in range(n):
        q, v, a = system.joint_state(float(t[k]), Y[k])
        skel.kinematics(q, v, a)
        for s in system.slots:
            pos[s.name][k], rot[s.name][k] = skel.frame_placement(s.frame_id)
        for name, ji in skel.joints.items():
            jq[name][k] = q[ji.idx_q:ji.idx_q + ji.nq]
            jv[name][k] = v[ji.idx_v:ji.idx_v + ji.nv]
    a0 = system.nq_u
    c0 = system.n_pos + system.nv_u
    bodies = {}
    for s in system.slots:
        bodies[s.name] = BodyResult(
            names=s.names,
            q_f=np.ascontiguousarray(Y[:, a0 + s.sl.start:a0 + s.sl.stop]),
            q_f_dot=np.ascontiguousarray(Y[:, c0 + s.sl.start:c0 + s.sl.stop]),
            position=pos[s.name], rotation=rot[s.name])
    joints = {name: JointResult(q=jq[name], v=jv[name]) for name in skel.joints}
    return bodies, joints


def simulate(scenario: Scenario, *, progress=None) -> Results:
    """Integrate ``scenario`` from 0 to ``solver.t_end``.

    Returns ``Results`` (status 'complete', or 'interrupted' after Ctrl-C during the integration,
    holding the outputs up to there); raises ``SimulationFailed`` with the partial ``Results``
    when the state becomes non-finite.
    """
    wall0 = time.perf_counter()
    system = System(scenario)
    sv = scenario.solver
    t_out = output_times(sv.t_end, sv.output_step)
    y0 = system.initial_state()
    if sv.method == "generalized_alpha" and not system.second_order_form:
        raise ModelError("solver.method: generalized_alpha needs configuration rates equal to velocities; "
                         "free (free-flyer) joints use quaternions: use method: dop853")
    res = integrate(system.rhs, y0, t_out, method=sv.method, rtol=sv.rtol, atol=sv.atol, progress=progress,
                    step=sv.step, rho_inf=sv.rho_inf)
    bodies, joints = collect(system, res.t, res.y)
    out = Results(
        name=scenario.name, time=res.t, bodies=bodies, joints=joints,
        scenario_yaml=scenario.resolved_yaml, status=res.status, message=res.message,
        steps=res.steps, rhs_evaluations=res.nfev, wall_time_s=time.perf_counter() - wall0,
        t_end=sv.t_end,
        extra={"joint_types": {n: str(t) for n, t in system.joint_types.items()},
               "description": scenario.description})
    if res.status == "failed":
        raise SimulationFailed(res.message, t_fail=res.t_fail, partial=out)
    if res.status == "interrupted":     # Ctrl-C: the history up to the last output time is kept
        out.message = f"{res.message or 'interrupted'} at t = {out.time_reached:.6g} s"
    return out
