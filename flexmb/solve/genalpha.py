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
reused across steps while Newton converges quickly (modified Newton).
"""
from __future__ import annotations

import math

import numpy as np

from .integrate import IntegrationResult


def coefficients(rho_inf: float) -> tuple[float, float, float, float]:
    """(α_m, α_f, γ, β) for the spectral radius at infinity ρ∞ ∈ [0, 1]."""
    am = (2.0 * rho_inf - 1.0) / (rho_inf + 1.0)
    af = rho_inf / (rho_inf + 1.0)
    gamma = 0.5 + af - am
    beta = 0.25 * (gamma + 0.5) ** 2
    return am, af, gamma, beta


def _jacobian(rhs, t, y, n, f0):
    """∂q̈/∂y (n, 2n) by forward differences of the acceleration part of rhs."""
    J = np.empty((n, 2 * n))
    scale = np.maximum(np.abs(y), 1e-8 * max(np.abs(y).max(), 1e-12))
    for j in range(2 * n):
        e = 1e-7 * scale[j]
        yp = y.copy()
        yp[j] += e
        J[:, j] = (rhs(t, yp)[n:] - f0) / e
    return J


def integrate_generalized_alpha(rhs, y0, t_out, *, step: float, rho_inf: float = 0.9, tol: float = 1e-10,
                                progress=None, max_newton: int = 8) -> IntegrationResult:
    """Integrate y = [q, v] with q̇ = v, v̇ = g(t, q, v) = rhs(t, y)[n:] over the output times ``t_out``.

    step (s): largest step; each output interval is split into equal steps no longer than it.
    tol: Newton tolerance on the acceleration, relative to its size.
    """
    y0 = np.asarray(y0, float)
    n = len(y0) // 2
    t_out = np.asarray(t_out, float)
    am, af, gamma, beta = coefficients(rho_inf)
    nfev = [0]

    def g(t, y):
        nfev[0] += 1
        return rhs(t, y)

    Y = np.empty((len(t_out), 2 * n))
    Y[0] = y0
    q, v = y0[:n].copy(), y0[n:].copy()
    t = float(t_out[0])
    acc = g(t, y0)[n:]             # q̈_n
    a = acc.copy()                 # the auxiliary acceleration a_n (= q̈_0 at the start)
    J = None
    steps = 0
    status, message, t_fail = "complete", "", None
    k = 1
    try:
        while k < len(t_out):
            span = t_out[k] - t_out[k - 1]
            m = max(1, math.ceil(span / step - 1e-9))
            h = span / m
            c_q, c_v = h * h * beta * (1 - af) / (1 - am), h * gamma * (1 - af) / (1 - am)
            for _ in range(m):
                t1 = t + h
                # predictor: q̈_{n+1} = q̈_n
                x = acc.copy()
                fresh = False
                for it in range(max_newton):
                    a1 = ((1 - af) * x + af * acc - am * a) / (1 - am)
                    q1 = q + h * v + h * h * ((0.5 - beta) * a + beta * a1)
                    v1 = v + h * ((1 - gamma) * a + gamma * a1)
                    y1 = np.concatenate([q1, v1])
                    f = g(t1, y1)[n:]
                    r = x - f
                    if not np.all(np.isfinite(r)):
                        raise FloatingPointError("the state became non-finite (inf or nan)")
                    if J is None or (it >= 3 and not fresh):
                        J = _jacobian(g, t1, y1, n, f)
                        fresh = True
                    S = np.eye(n) - (J[:, :n] * c_q + J[:, n:] * c_v)
                    dx = np.linalg.solve(S, -r)
                    x += dx
                    if np.linalg.norm(dx) <= tol * (np.linalg.norm(x) + 1e-300) or np.linalg.norm(r) == 0.0:
                        break
                else:
                    raise FloatingPointError(f"Newton's method did not converge in {max_newton} iterations "
                                             f"at t = {t1:.6g} s (step {h:.3g} s too long?)")
                a1 = ((1 - af) * x + af * acc - am * a) / (1 - am)
                q = q + h * v + h * h * ((0.5 - beta) * a + beta * a1)
                v = v + h * ((1 - gamma) * a + gamma * a1)
                acc, a, t = x, a1, t1
                steps += 1
            Y[k, :n], Y[k, n:] = q, v
            if progress is not None:
                progress(t, float(t_out[-1]))
            k += 1
    except FloatingPointError as exc:
        status, message, t_fail = "failed", str(exc), t
    except KeyboardInterrupt:
        status, message, t_fail = "interrupted", "interrupted by the user", t
    return IntegrationResult(t_out[:k], Y[:k], steps, nfev[0], status, message, t_fail)
