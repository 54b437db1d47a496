"""Time integration behind one interface.

``integrate(problem, t_out, method=..., rtol=..., atol=...)`` integrates a ``flexmb.model.problem.Problem``
and returns the state at the output times ``t_out`` (from dense output, not by shortening steps), the
number of accepted steps and of right-hand-side evaluations, and a status. A problem with constraints
brings a projection: after every accepted step the state is put back on the constraint manifold (and
the drift before that is recorded in ``problem.drift``); the output samples are projected too. The default, ``dop853``, is the explicit Runge-Kutta
method of Dormand & Prince of order 8(5,3) with 7th-order dense output (Hairer, Nørsett & Wanner,
*Solving ODEs I*, sec. II.5), through scipy's implementation, stepped here one step at a time so
that a non-finite state stops the run at a known time with everything before it kept.
"""
from __future__ import annotations

from typing import Callable

import numpy as np

from ..description.spec import SOLVER_METHODS as METHODS
from .base import IntegrationResult, record_drift


def default_atol(rtol: float, scale):
    """Absolute tolerance when the scenario gives none: rtol times each component's scale (the
    problem's ``scale``: the size at which that component's error is resolved, see
    ``flexmb.model.system.state_scale``)."""
    return rtol * np.asarray(scale, float)


def as_problem(rhs, y0):
    """A plain (rhs, y0) as a ``Problem`` (unit scales scaled by 1e-6; no structure)."""
    from ..model.problem import Problem
    y0 = np.asarray(y0, float)
    return Problem(rhs, y0, len(y0) // 2, np.full(len(y0), 1e-6))


def integrate(problem, t_out: np.ndarray, *, method: str = "dop853", rtol: float = 1e-8,
              atol: float | None = None, progress: Callable[[float, float], None] | None = None,
              step: float | None = None, rho_inf: float = 0.9) -> IntegrationResult:
    """Integrate the problem's ẏ = rhs(t, y) from t_out[0] (where y = y0) to t_out[-1].

    ``dop853`` (adaptive, rtol/atol) or ``generalized_alpha`` (implicit, fixed ``step``, numerical
    damping ρ∞ = ``rho_inf``; needs y = [q, v] with q̇ = v, see ``genalpha``).
    """
    from scipy.integrate import DOP853

    from ..errors import ModelBreakdown

    if method not in METHODS:
        raise ValueError(f"unknown method {method!r}; valid: {', '.join(METHODS)}")
    rhs, y0, project = problem.rhs, np.asarray(problem.y0, float), problem.project
    if method == "exact":
        from .exact import propagate
        return propagate(problem, t_out, progress=progress)
    if method == "generalized_alpha":
        from .genalpha import integrate_generalized_alpha
        t_out = np.asarray(t_out, float)
        h = step if step is not None else float(np.min(np.diff(t_out))) if len(t_out) > 1 else 1.0
        with np.errstate(over="ignore", invalid="ignore"):
            return integrate_generalized_alpha(problem, t_out, step=h, rho_inf=rho_inf,
                                               tol=max(rtol, 1e-14), progress=progress)
    atol = default_atol(rtol, problem.scale) if atol is None else atol
    t_out = np.asarray(t_out, float)
    n = len(t_out)
    Y = np.empty((n, len(y0)))
    Y[0] = y0
    if n == 1:
        return IntegrationResult(t_out, Y, 0, 0, "complete")
    t_end = float(t_out[-1])
    nfev = [0]

    breakdown = []
    started = False

    def fun(t, y):
        nfev[0] += 1
        try:
            return rhs(t, y)
        except ModelBreakdown as exc:
            if not started:
                raise                               # the initial state itself is beyond the model's range
            # a trial stage beyond the range (an explicit step too long for a stiff body): an error estimate
            # this large makes the controller reject the step and shorten it; kept to explain a failure
            breakdown[:] = [exc]
            return np.full(len(y), 1e300)

    solver = DOP853(fun, float(t_out[0]), np.array(y0, float), t_end, rtol=rtol, atol=atol)
    started = True
    k = 1           # next output index to fill
    steps = 0
    status, message, t_fail = "complete", "", None
    try:
        with np.errstate(over="ignore", invalid="ignore"):   # a blow-up is reported, not warned
            while k < n:
                msg = solver.step()
                if solver.status == "failed" or not np.all(np.isfinite(solver.y)):
                    status, t_fail = "failed", float(solver.t)
                    if not np.all(np.isfinite(solver.y)):
                        message = "the state became non-finite (inf or nan)"
                    elif breakdown:
                        message = str(breakdown[0])
                    else:
                        message = f"the integrator gave up: {msg} (the solution is likely unbounded)"
                        why = problem.diagnose(float(solver.t), solver.y) if getattr(problem, "diagnose", None) else ""
                        if why:
                            message = f"the integrator gave up: {msg}; {why}"
                    break
                steps += 1
                t_now = solver.t
                if project is not None:
                    solver.y, dr = project(t_now, solver.y)
                    nfev[0] += 1
                    solver.f = rhs(t_now, solver.y)
                    record_drift(problem, dr)
                j = k
                while j < n and t_out[j] <= t_now:
                    j += 1
                if j > k:
                    if j == n and solver.status == "finished":
                        if n - 1 > k:
                            Y[k:n - 1] = solver.dense_output()(t_out[k:n - 1]).T
                        Y[n - 1] = solver.y
                    else:
                        Y[k:j] = solver.dense_output()(t_out[k:j]).T
                    k = j
                if progress is not None:
                    progress(t_now, t_end)
                if solver.status == "finished" and k < n:     # round-off at the end
                    Y[k:] = solver.y
                    k = n
    except KeyboardInterrupt as exc:      # Ctrl-C, or SIGTERM/SIGHUP raised alike by the CLI ('terminated by ...')
        status, message, t_fail = "interrupted", str(exc) or "interrupted by the user", float(solver.t)
    except ModelBreakdown as exc:
        status, message, t_fail = "failed", str(exc), float(solver.t)
    if project is not None:
        for i in range(1, k):
            Y[i] = project(float(t_out[i]), Y[i])[0]
    return IntegrationResult(t_out[:k], Y[:k], steps, nfev[0], status, message, t_fail)
