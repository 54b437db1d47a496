"""Time simulation of a scenario: model -> consistent initial state -> problem -> integration ->
measurements -> ``Results`` (which carry what viewers need to draw the run)."""
from __future__ import annotations

import time

import numpy as np

from .describe import small_deflection_warnings
from .collect import collect
from ..model.dynamics import make_data
from ..errors import ModelError, SimulationFailed
from ..model.prepare import prepare  # noqa: F401 - the one prepare step (``flexmb.model.prepare``), also flexmb.run.engine.prepare
from ..model.problem import output_times  # noqa: F401 - also flexmb.run.engine.output_times
from ..results.data import Results
from ..description.spec import Scenario
from ..solve.integrate import integrate
from ..model.system import make_problem


def resolve_method(method: str, problem, scenario) -> str:
    """The integrator that runs: ``auto`` is ``exact`` for a linear time-invariant problem (every reference
    motion prescribed at constant rates, no force elements, constraints or free joints: the problem's
    linear form is constant) or one whose only time dependence is a harmonic forcing (a shaken base under a
    constant spin: ``harmonic_forcing``), and ``dop853`` otherwise; ``exact`` asked for on another problem is
    bad input."""
    lti = bool(problem.time_invariant and problem.linear_form is not None) or problem.forcing is not None
    if method == "auto":
        return "exact" if lti else "dop853"
    if method == "exact" and not lti:
        raise ModelError(f"{scenario.source or 'scenario'}: solver.method: exact needs a linear time-invariant "
                         "problem (every joint driven at a constant rate, no force elements, constraints or free "
                         "joints); this one varies in time or is nonlinear: use auto or dop853")
    return method


def check_mass_matrix(model, y0) -> None:
    """Refuse a model whose mass matrix is singular at the start (``ModelError``): elastic coordinates that
    repeat a motion of a body's free frame (a finite-element body's rigid motions, kept because no support
    holds them, on a body whose frame is itself free to move that way)."""
    from ..model.dynamics import accelerations
    data = make_data(model)
    try:
        accelerations(model, data, 0.0, y0)
    except Exception:                       # noqa: BLE001 - the run itself will say what is wrong
        return
    ev = np.linalg.eigvalsh(0.5 * (data.M + data.M.T))
    if ev[-1] > 0 and ev[0] > 1e-10 * ev[-1]:
        return
    sing = f"the mass matrix is singular at the start (eigenvalues {ev[0]:.3g} to {ev[-1]:.3g})"
    for b in model.bodies:
        rigid = b.shapes.rigid_coordinates if b.shapes is not None else ()
        if rigid:
            raise ModelError(f"{b.spec.source}: bodies.{b.name}.shapes.{b.spec.shapes.type_name}.supports: expected "
                             f"supports holding the rigid motions ({', '.join(rigid)}) that repeat the free motion of "
                             f"the body's reference frame ({sing}), got none; e.g. supports: [{{at: 0 m}}] (the frame "
                             "then follows that node), or drive the frame")
    raise ModelError(f"{sing}: a body without inertia in a direction its joint leaves free?")


def preflight(scenario: Scenario):
    """Everything a run does before it integrates, refusing what it cannot do (``ModelError``): the memory
    it needs (before the model, whose set-up may be what cannot fit), the model and its consistent initial
    state, the problem, the integrator that will run and the work estimate. Returns (model, y0,
    consistency, problem, method, work); ``flexmb check --build`` and ``simulate`` share it."""
    from .budget import check_memory, check_work, work_estimate
    started = time.perf_counter()
    check_memory(scenario)
    model, y0, consistency = prepare(scenario)
    if not model.fast_prescribed:
        check_mass_matrix(model, y0)
    sv = scenario.solver
    problem = make_problem(model, y0, t_end=sv.t_end if sv.method in ("auto", "exact") else None)
    method = resolve_method(sv.method, problem, scenario)
    if method == "generalized_alpha" and not model.second_order_form:
        raise ModelError("solver.method: generalized_alpha needs configuration rates equal to velocities; "
                         "free (free-flyer) joints use quaternions: use method: dop853")
    work = check_work(work_estimate(model, problem, scenario, method=method, built_s=time.perf_counter() - started),
                      scenario.source, model)
    return model, y0, consistency, problem, method, work


def simulate(scenario: Scenario, *, progress=None) -> Results:
    """Integrate ``scenario`` from 0 to ``solver.t_end``.

    Returns ``Results`` (status 'complete', or 'interrupted' after Ctrl-C during the integration,
    holding the outputs up to there); raises ``SimulationFailed`` with the partial ``Results``
    when the state becomes non-finite.
    """
    from .budget import WARN_S
    wall0 = time.perf_counter()
    model, y0, consistency, problem, method, work = preflight(scenario)
    sv = scenario.solver
    t_out = output_times(sv.t_end, sv.output_step)
    if progress is not None and hasattr(progress, "estimate"):
        progress.estimate = f"est. {work.steps:.2g} steps, {work.run_seconds:.2g} s"
        if work.run_seconds > WARN_S and hasattr(progress, "notice"):
            progress.notice(f"this run will take long: {work.describe()}")
    if work.completed is not None:         # the estimate's probe was the whole (short) run: the same call's result
        res, drift = work.completed
        if drift is not None:
            problem.drift.update(drift)
    else:
        res = integrate(problem, t_out, method=method, rtol=sv.rtol, atol=sv.atol, progress=progress,
                        step=sv.step, rho_inf=sv.rho_inf)
    finite = np.all(np.isfinite(res.y), axis=1)
    keep = int(np.argmin(finite)) if not finite.all() else len(res.t)
    if keep < len(res.t) and res.status == "complete":     # the dense output overflowed between steps
        res.status, res.t_fail = "failed", float(res.t[keep])
        res.message = "the state became non-finite (inf or nan)"
    with np.errstate(over="ignore", invalid="ignore"):     # a run that blew up ends near overflow
        bodies, joints, points, forces, constraints, energy, note, quad = collect(model, res.t[:keep],
                                                                                res.y[:keep])
    if keep < len(res.t):                      # the non-finite tail of a failed run: state only
        bodies, joints, points, forces, constraints, energy = _pad(keep, len(res.t), res, model, bodies,
                                                                   joints, points, forces, constraints, energy)
    extra = {"description": scenario.description, "method": method,
             "driven_joints": [d.joint for d, _, _ in model.drivers]}
    if note:
        extra["energy_note"] = note
    built = {b.name: b.shapes.build_info for b in model.bodies if getattr(b.shapes, "build_info", None)}
    if built:
        extra["bodies_built"] = built
    rot = getattr(problem, "corotation", None)
    if method == "exact" and rot is not None:
        extra["exact_frame"] = {"frame": "non-rotating", "averaged_departure": float(rot.departure)}
    if quad is not None:
        extra["energy_quadrature_error"] = quad
    if model.n_constraints:
        extra["initial_consistency"] = consistency.as_dict()
        extra["constraint_drift"] = {"max_position": problem.drift["position"],
                                     "max_velocity": problem.drift["velocity"],
                                     "projections": problem.drift["projections"]}
    out = Results(
        name=scenario.name, time=res.t, bodies=bodies, joints=joints,
        scenario_yaml=scenario.resolved_yaml, status=res.status, message=res.message,
        steps=res.steps, rhs_evaluations=res.nfev, wall_time_s=time.perf_counter() - wall0,
        t_end=sv.t_end, extra=extra, points=points, forces=forces, constraints=constraints,
        energy=energy)
    out.warnings = small_deflection_warnings(model, out)
    out.extra["work_estimate"] = work.as_dict()
    if work.run_seconds > WARN_S:
        out.warnings.append(f"the run was estimated to need {work.describe()}")
    if model.n_constraints and consistency.position_change + consistency.velocity_change > 0:
        out.extra["consistency_message"] = consistency.describe()
    if res.status == "failed":
        raise SimulationFailed(res.message, t_fail=res.t_fail, partial=out)
    if res.status == "interrupted":     # Ctrl-C: the history up to the last output time is kept
        out.message = f"{res.message or 'interrupted'} at t = {out.time_reached:.6g} s"
    return out


def _pad(keep, n, res, model, bodies, joints, points, forces, constraints, energy):
    """Histories of length n whose samples from ``keep`` on are NaN (a failed run's blown-up tail);
    the elastic coordinates keep their (non-finite) values."""
    def pad(a):
        if a is None:
            return None
        out = np.full((n,) + a.shape[1:], np.nan)
        out[:keep] = a
        return out
    a0, c0 = model.nq_u, model.n_pos + model.nv_u
    for b in model.bodies:
        br = bodies[b.name]
        br.q_f = np.ascontiguousarray(res.y[:, a0 + b.qf.start:a0 + b.qf.stop])
        br.q_f_dot = np.ascontiguousarray(res.y[:, c0 + b.qf.start:c0 + b.qf.stop])
        br.position, br.rotation = pad(br.position), pad(br.rotation)
    for jr in joints.values():
        jr.q, jr.v, jr.position, jr.rotation = pad(jr.q), pad(jr.v), pad(jr.position), pad(jr.rotation)
        jr.driver_force = pad(jr.driver_force)
    for pr in points.values():
        pr.position, pr.displacement = pad(pr.position), pad(pr.displacement)
    for fr in forces.values():
        fr.force, fr.torque, fr.point1, fr.point2, fr.joint_force = (
            pad(fr.force), pad(fr.torque), pad(fr.point1), pad(fr.point2), pad(fr.joint_force))
    for cr in constraints.values():
        cr.force, cr.torque, cr.point1, cr.point2 = pad(cr.force), pad(cr.torque), pad(cr.point1), pad(cr.point2)
    if energy is not None:
        energy = {k: pad(v) for k, v in energy.items()}
    return bodies, joints, points, forces, constraints, energy
