"""Cost of a run-up (time-varying speed: no exact propagation) against the bare reduced equations.

Run:  python benchmarks/bench_runup.py [--repeat 3] [--json benchmarks/results/runup.json]

Case: scenarios/shaft_ramp_2250.yaml (the seed shaft spun up as Vs (1 - exp(-τt)), Vs = 2250 rpm, τ = 12 1/s,
q0 = 0.25 mm on y.1 and y.2), 0.5 s at rtol 1e-9, 5001 output samples, in this process (``flexmb.simulate``:
integration and the outputs it keeps, no files). Peer, same run: the paper's reduced equations for the same 5
coordinates (pinned-pinned sine modes) hand-written in numpy with the speed's closed form,
    m q̈ − 2ω S̃ q̇ + (k − ω² Ŝ − ω̇ S̃) q = 0,
integrated by scipy's solve_ivp(DOP853) at the same rtol and atol on the same output times. Reported: seconds
(best of ``--repeat``), the ratio, and the largest difference of the two solutions (the same physics: it must be
at the tolerance level).
"""
from __future__ import annotations

import argparse
import os
import sys
import time

import numpy as np

from timing import write_json

REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), ".."))
E, RHO, D, L = 2.07e11, 7700.0, 0.020, 1.0
VS, TAU = 2250 * np.pi / 30, 12.0


def peer(t_out, rtol, atol):
    from scipy.integrate import solve_ivp
    A, I = np.pi * D ** 2 / 4, np.pi * D ** 4 / 64
    m_e = RHO * A * L / 2
    k = np.array([E * A * np.pi ** 2 / (2 * L)] + [E * I * (j * np.pi / L) ** 4 * L / 2 for j in (1, 2)] * 2)
    St = np.zeros((5, 5))
    St[1, 3] = St[2, 4] = m_e
    St[3, 1] = St[4, 2] = -m_e
    Sh = np.diag([0, m_e, m_e, m_e, m_e])
    Kd = np.diag(k)

    def f(t, y):
        e = np.exp(-TAU * t)
        w, wd = VS * (1 - e), VS * TAU * e
        q, qd = y[:5], y[5:]
        F = 2 * w * (St @ qd) - (Kd - w * w * Sh - wd * St) @ q
        return np.concatenate([qd, F / m_e])
    y0 = np.zeros(10)
    y0[1] = y0[2] = 0.25e-3
    s = solve_ivp(f, (0, t_out[-1]), y0, method="DOP853", rtol=rtol, atol=atol, t_eval=t_out)
    return s.y[:5].T, s.nfev


def main(argv=None):
    import flexmb
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--json", default=None)
    args = ap.parse_args(argv)
    sc = flexmb.load(os.path.join(REPO, "scenarios", "shaft_ramp_2250.yaml"))
    flexmb.simulate(sc)                                              # warm-up
    ours = theirs = np.inf
    for _ in range(args.repeat):
        t0 = time.perf_counter()
        res = flexmb.simulate(sc)
        ours = min(ours, time.perf_counter() - t0)
        atol = res.extra.get("atol_used", 1e-9 * 1e-6)
        t0 = time.perf_counter()
        q_peer, nfev = peer(np.asarray(res.time), sc.solver.rtol, 1e-15)
        theirs = min(theirs, time.perf_counter() - t0)
    from flexmb.run.engine import output_times, preflight
    from flexmb.solve.integrate import integrate
    model, y0, _, problem, method, _ = preflight(sc)
    t_out = output_times(sc.solver.t_end, sc.solver.output_step)
    integ = np.inf
    for _ in range(args.repeat):
        t0 = time.perf_counter()
        integrate(problem, t_out, method=method, rtol=sc.solver.rtol, atol=sc.solver.atol)
        integ = min(integ, time.perf_counter() - t0)
    q = np.asarray(res.bodies["shaft"].q_f)
    diff = float(np.abs(q - q_peer).max() / np.abs(q_peer).max())
    out = {"flexmb_simulate_s": ours, "flexmb_integration_s": integ, "peer_reduced_dop853_s": theirs, "ratio": ours / theirs,
           "flexmb_steps": res.steps, "flexmb_rhs_evaluations": res.rhs_evaluations, "peer_rhs_evaluations": nfev,
           "max_relative_difference": diff, "method": res.extra.get("method")}
    print(f"shaft_ramp_2250 (0.5 s, rtol {sc.solver.rtol:g}): flexmb {ours:.3f} s ({res.extra.get('method')}, "
          f"{res.steps} steps, {res.rhs_evaluations} evaluations); peer reduced equations + DOP853 {theirs:.3f} s "
          f"({nfev} evaluations); ratio {ours / theirs:.2f} (target <= 1.5); solutions differ by {diff:.1e} "
          "(relative to the largest coordinate)")
    print(f"  of which the integration alone {integ:.3f} s (ratio {integ / theirs:.2f}); the rest is the outputs at "
          f"{len(t_out)} samples (frames, points, driver forces, energy balance)")
    write_json(args.json, out)


if __name__ == "__main__":
    main()
