"""Time of a Campbell diagram (``flexmb.modes``) of the seed shaft against the number of modes.

Run:  python benchmarks/bench_campbell.py [--json benchmarks/results/campbell.json]

Case: the seed shaft (1 axial mode + n bending modes per direction), 200 speeds 0-25000 rpm, inertial
and body frames (the axisymmetric shaft in its complex whirl coordinate; critical speeds by Brent's method on
the same cached solutions); flexmb's times include building the model and the linearisation, best of 3 after
a warm-up. The linearised matrices at each
speed come from the precomputed invariants (one 16-term contraction per speed), so the cost is the
eigenproblem of the 2 n_f first-order system. Peer, same run: numpy's eigvals of the same state
matrices, precomputed (the floor for any code that solves the same eigenproblems).
"""
from __future__ import annotations

import argparse
import os
import sys
import time

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "tests"))
from builders import seed_scenario, shaft_body  # noqa: E402

from flexmb.analysis.modes import Linearizer, modes  # noqa: E402
from timing import write_json  # noqa: E402


def main(argv=None):
    ap = argparse.ArgumentParser()
    ap.add_argument("--json", default=None)
    ap.add_argument("--bending", default="2,5,10,20")
    args = ap.parse_args(argv)
    speeds = np.linspace(0, 25000, 200) * np.pi / 30
    rows = []
    for nb in [int(x) for x in args.bending.split(",")]:
        sc = seed_scenario(spin=("speed", {"speed": 100.0}), body=shaft_body(axial=1, bending=nb))
        modes(sc, speeds[:3], "inertial")                      # warm-up (imports, first calls)
        t_modes = t_body = t_peer = np.inf
        for _ in range(3):                                     # best of 3, each a fresh linearisation
            t0 = time.perf_counter()
            camp = modes(sc, speeds, "inertial")
            t_modes = min(t_modes, time.perf_counter() - t0)
            t0 = time.perf_counter()
            camp_b = modes(sc, speeds, "body")
            t_body = min(t_body, time.perf_counter() - t0)
            lin = Linearizer(sc)
            A = [lin.linear_model(w).state_matrix() for w in speeds]
            t0 = time.perf_counter()
            for a in A:
                np.linalg.eigvals(a)
            t_peer = min(t_peer, time.perf_counter() - t0)
        n_f = lin.n
        rows.append({"n_f": n_f, "bending_per_direction": nb, "speeds": len(speeds), "inertial_s": t_modes,
                     "body_s": t_body, "peer_eigvals_s": t_peer, "critical_speeds": len(camp.critical_speeds)})
        print(f"n_f = {n_f:3d} ({nb:2d} bending/direction): 200 speeds inertial frame {t_modes:6.3f} s "
              f"(body frame {t_body:6.3f} s); peer eigvals alone {t_peer:6.3f} s; "
              f"{len(camp.critical_speeds)} critical speeds", flush=True)
        del camp_b
    write_json(args.json, rows)


if __name__ == "__main__":
    main()
