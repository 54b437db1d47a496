"""Explicit (dop853) vs implicit (generalized_alpha) on a stiff model: the seed shaft with 1 axial and 20
bending modes per direction (highest bending mode 1.0e5 rad/s, axial 1.6e4 rad/s), 2250 rpm on the
1000 Hz base, 0.05 s, released from 0.25 mm on y.1 and y.2.

Run:  python benchmarks/bench_stiff.py

Reported: wall time, steps, right-hand-side evaluations, and the difference of y.1, y.2 (the physically
resolved response) from a tight dop853 reference. The explicit method's step is bounded by stability on
the fastest mode; the implicit one steps over it (damping it with ρ∞ < 1).
"""
from __future__ import annotations

import os
import sys
import time
from dataclasses import replace

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "tests"))
from builders import seed_scenario, shaft_body  # noqa: E402

from flexmb.run.engine import simulate  # noqa: E402
from flexmb.description.spec import SolverSpec  # noqa: E402


def main():
    sc = seed_scenario(spin=("speed", {"speed": 2250 * np.pi / 30}),
                       base=("harmonic", {"amplitude": 1.27e-5, "frequency": 1000.0}),
                       body=shaft_body(axial=1, bending=20), q0={"y.1": 2.5e-4, "y.2": 2.5e-4},
                       t_end=0.05, output_step=1e-4)
    names = None
    runs = [("dop853 rtol 1e-11 (reference)", SolverSpec(0.05, 1e-4, 1e-11)),
            ("dop853 rtol 1e-7", SolverSpec(0.05, 1e-4, 1e-7)),
            ("generalized_alpha h 2e-5 s, rho_inf 0.8", SolverSpec(0.05, 1e-4, 1e-10, None, "generalized_alpha", 2e-5, 0.8)),
            ("generalized_alpha h 1e-5 s, rho_inf 0.8", SolverSpec(0.05, 1e-4, 1e-10, None, "generalized_alpha", 1e-5, 0.8))]
    ref = None
    for label, sv in runs:
        t0 = time.perf_counter()
        r = simulate(replace(sc, solver=sv))
        dt = time.perf_counter() - t0
        names = r["shaft"].names
        cols = [names.index("y.1"), names.index("y.2")]
        q = r["shaft"].q_f[:, cols]
        if ref is None:
            ref = q
        err = np.abs(q - ref).max() / np.abs(ref).max()
        print(f"{label:42s} {dt:6.2f} s  {r.steps:6d} steps  {r.rhs_evaluations:7d} RHS  "
              f"max rel. difference of y.1, y.2 from the reference {err:.1e}", flush=True)


if __name__ == "__main__":
    main()
