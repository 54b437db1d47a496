"""Generalized-α: an implicit, second-order structural integrator with controllable numerical
damping of the high frequencies, for stiff models (many modes, axial modes) where an explicit method
is limited by stability rather than accuracy.

Chung & Hulbert, "A time integration algorithm for structural dynamics with improved numerical
dissipation: the generalized-α method", J. Appl. Mech. 60 (1993) 371-375; in the form of Arnold &
Brüls, "Convergence of the generalized-α scheme for constrained mechanical systems", Multibody Syst.
Dyn. 18 (2007) 185-202, with the acceleration-level unknown q̈ = g(t, q, v):

    (1 − α_m) a_{n+1} + α_m a_n = (1 − α_f) q̈_{n+1} + α_f q̈_n
    q_{n+1} = q_n + h v_n + h² (½ − β) a_n + h² β a_{n+1}
    v_{n+1} = v_n + h (1 − γ) a_n + h γ a_{n+1}
    q̈_{n+1} = g(t_{n+1}, q_{n+1}, v_{n+1})      (solved by Newton's method)

α_m = (2ρ∞ − 1)/(ρ∞ + 1), α_f = ρ∞/(ρ∞ + 1), γ = ½ + α_f − α_m, β = ¼ (γ + ½)²: second order, unconditionally
stable, spectral radius ρ∞ at h ω → ∞ (ρ∞ = 1: no numerical damping). Fixed step; the step is adjusted
down so that output times fall on steps. The Jacobian ∂g/∂(q, v) is formed by finite differences and
reused across steps while Newton converges quickly (modified Newton); when the problem is linear
(``Problem.linear_form``) its exact matrix serves instead. A constrained problem's projection is
applied after every step (the index-1 equations of the constraints drift by the step's error).
"""
from __future__ import annotations

import math

import numpy as np

from .base import IntegrationResult, record_drift


def coefficients(rho_inf: float) -> tuple[float, float, float, float]:
    """(α_m, α_f, γ, β) for the spectral radius at infinity ρ∞ ∈ [0, 1]."""
    am = (2.0 * rho_inf - 1.0) / (rho_inf + 1.0)
    af = rho_inf / (rho_inf + 1.0)
    gamma = 0.5 + af - am
    beta = 0.25 * (gamma + 0.5) ** 2
    return am, af, gamma, beta


def _jacobian(g, t, y, n, f0):
    """∂q̈/∂y (n, 2n) by forward differences of g(t, y) = q̈ (f0 = g(t, y))."""
    J = np.empty((n, 2 * n))
    scale = np.maximum(np.abs(y), 1e-8 * max(np.abs(y).max(), 1e-12))
    for j in range(2 * n):
        e = 1e-7 * scale[j]
        yp = y.copy()
        yp[j] += e
        J[:, j] = (g(t, yp) - f0) / e
    return J


class Stepper:
    """One generalized-α step at a time for q̈ = g(t, q, v) (``g(t, y)`` returns q̈ for y = [q, v]).

    State: (q, v, acc = q̈_n, a = the auxiliary acceleration a_n). ``step(t, h, q, v, acc, a)`` returns
    the next (q, v, acc, a) by Newton's method on q̈_{n+1}; ``linear(t) -> (A, b)`` (optional) gives the
    exact Jacobian of a linear problem, formed once per step (once per run if ``time_invariant``)."""

    def __init__(self, g, n: int, rho_inf: float, *, tol: float = 1e-10, max_newton: int = 8, linear=None,
                 time_invariant: bool = False):
        self.g, self.n, self.tol, self.max_newton, self.linear = g, n, tol, max_newton, linear
        self.time_invariant = time_invariant
        self.am, self.af, self.gamma, self.beta = coefficients(rho_inf)
        self.J = None

    def step(self, t1: float, h: float, q, v, acc, a):
        am, af, gamma, beta, n = self.am, self.af, self.gamma, self.beta, self.n
        c_q, c_v = h * h * beta * (1 - af) / (1 - am), h * gamma * (1 - af) / (1 - am)
        x = acc.copy()                                   # predictor: q̈_{n+1} = q̈_n
        fresh = False
        if self.linear is not None and (self.J is None or not self.time_invariant):
            self.J = self.linear(t1)[0][n:]
        for it in range(self.max_newton):
            a1 = ((1 - af) * x + af * acc - am * a) / (1 - am)
            q1 = q + h * v + h * h * ((0.5 - beta) * a + beta * a1)
            v1 = v + h * ((1 - gamma) * a + gamma * a1)
            y1 = np.concatenate([q1, v1])
            f = self.g(t1, y1)
            r = x - f
            if not np.all(np.isfinite(r)):
                raise FloatingPointError("the state became non-finite (inf or nan)")
            if self.linear is None and (self.J is None or (it >= 3 and not fresh)):
                self.J = _jacobian(self.g, t1, y1, n, f)
                fresh = True
            J = self.J
            S = np.eye(n) - (J[:, :n] * c_q + J[:, n:] * c_v)
            dx = np.linalg.solve(S, -r)
            x += dx
            size = max(np.linalg.norm(x), np.linalg.norm(acc), 1e-300)   # acc: the last step's
            if np.linalg.norm(dx) <= self.tol * size or np.linalg.norm(r) == 0.0:
                break
        else:
            raise FloatingPointError(f"Newton's method did not converge in {self.max_newton} iterations "
                                     f"at t = {t1:.6g} s (step {h:.3g} s too long?)")
        a1 = ((1 - af) * x + af * acc - am * a) / (1 - am)
        q = q + h * v + h * h * ((0.5 - beta) * a + beta * a1)
        v = v + h * ((1 - gamma) * a + gamma * a1)
        return q, v, x, a1


def integrate_generalized_alpha(problem, t_out, *, step: float, rho_inf: float = 0.9, tol: float = 1e-10,
                                progress=None, max_newton: int = 8) -> IntegrationResult:
    """Integrate y = [q, v] with q̇ = v, v̇ = g(t, q, v) = rhs(t, y)[n:] over the output times ``t_out``.

    step (s): largest step; each output interval is split into equal steps no longer than it.
    tol: Newton tolerance on the acceleration, relative to its size.
    """
    rhs, project = problem.rhs, problem.project
    y0 = np.asarray(problem.y0, float)
    n = problem.n_q
    t_out = np.asarray(t_out, float)
    nfev = [0]

    def g(t, y):
        nfev[0] += 1
        return rhs(t, y)[n:]

    stepper = Stepper(g, n, rho_inf, tol=tol, max_newton=max_newton, linear=problem.linear_form,
                      time_invariant=problem.time_invariant)
    Y = np.empty((len(t_out), 2 * n))
    Y[0] = y0
    q, v = y0[:n].copy(), y0[n:].copy()
    t = float(t_out[0])
    acc = g(t, y0)                 # q̈_n
    a = acc.copy()                 # the auxiliary acceleration a_n (= q̈_0 at the start)
    steps = 0
    status, message, t_fail = "complete", "", None
    k = 1
    try:
        while k < len(t_out):
            span = t_out[k] - t_out[k - 1]
            m = max(1, math.ceil(span / step - 1e-9))
            h = span / m
            for _ in range(m):
                q, v, acc, a = stepper.step(t + h, h, q, v, acc, a)
                t = t + h
                if project is not None:
                    yp, dr = project(t, np.concatenate([q, v]))
                    q, v = yp[:n], yp[n:]
                    acc = g(t, yp)
                    record_drift(problem, dr)
                steps += 1
            Y[k, :n], Y[k, n:] = q, v
            if progress is not None:
                progress(t, float(t_out[-1]))
            k += 1
    except FloatingPointError as exc:
        status, message, t_fail = "failed", str(exc), t
    except KeyboardInterrupt as exc:      # Ctrl-C, or SIGTERM/SIGHUP raised alike by the CLI ('terminated by ...')
        status, message, t_fail = "interrupted", str(exc) or "interrupted by the user", t
    return IntegrationResult(t_out[:k], Y[:k], steps, nfev[0], status, message, t_fail)
