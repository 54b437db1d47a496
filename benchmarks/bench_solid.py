"""The solid body's costs: building the reduced body from a mesh (and reloading it from the cache), and its time
loop against a beam body with the same number of coordinates.

Run:  python benchmarks/bench_solid.py [--quick] [--json benchmarks/results/solid.json]

Build: the seed shaft as quadratic tetrahedra (models/seed_shaft_solid.yaml: pinned end faces, 4 modes) on
cylinder meshes of increasing size (degrees of freedom printed), wall and CPU time of the whole shape set (mesh,
assembly, supports, shift-invert Lanczos, Gauss-point rule, the 15 prestress solves) with the cache off, then the
same body built again into an empty cache and loaded back from it. Target (issue): 50 000 DOFs in <= 60 s, a
reload in <= 1 s.

Time loop: one right-hand side of the main job's system (prismatic y base at 1000 Hz, constant spin about x,
the shaft prescribed: eq. 13) and of the same body on a free joint (fully coupled), for the solid shaft (4
modes, prestress on) and for the beam_fe seed shaft (models/seed_shaft_fe.yaml with 2 bending modes per plane
and no axial mode: also 4 coordinates); µs per call, best of 7 batches (``timing.per_call``). The body equations
only see the invariants (sizes set by n_f), so the two should cost the same.
"""
from __future__ import annotations

import argparse
import os
import sys
import tempfile
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
sys.path.insert(0, os.path.join(HERE, "..", "tests"))
from timing import per_call, write_json  # noqa: E402

import flexmb  # noqa: E402
from flexmb.shapes import shape_set  # noqa: E402

SCEN = os.path.join(HERE, "..", "scenarios", "shaft_base_solid.yaml")
KEY = "bodies.shaft.shapes.fe_solid.mesh.cylinder."


def build(along, across):
    sc = flexmb.load(SCEN, {KEY + "cells_along": str(along), KEY + "cells_across": str(across)})
    os.environ["FLEXMB_CACHE"] = "off"
    w0, c0 = time.perf_counter(), time.process_time()
    s = shape_set(sc.bodies["shaft"])
    wall, cpu = time.perf_counter() - w0, time.process_time() - c0
    with tempfile.TemporaryDirectory() as d:
        os.environ["FLEXMB_CACHE"] = d
        shape_set(sc.bodies["shaft"])
        w0 = time.perf_counter()
        again = shape_set(sc.bodies["shaft"])
        reload = time.perf_counter() - w0
        assert again.from_cache
    del os.environ["FLEXMB_CACHE"]
    return {"cells": [along, across], "dofs": 3 * s.n_nodes, "build_wall_s": wall, "build_cpu_s": cpu,
            "reload_wall_s": reload, "first_hz": float(s.frequencies[0] / (2 * np.pi))}


def rhs_costs(path, overrides):
    from builders import Sim
    sc = flexmb.load(path, overrides)
    sim = Sim(sc)
    y = sim.initial_state()
    t_pres = per_call(lambda: sim.rhs(1.234e-3, y))
    free = dict(overrides)
    free.update({"joints": "{float: {type: free, parent: world, child: shaft}}", "drivers": "{}",
                 "initial.float": "{velocity: {linear: [0, 0.5 m/s, 0], angular: [300 rad/s, 1 rad/s, 2 rad/s]}}"})
    sf = Sim(flexmb.load(path, free))
    yf = sf.initial_state()
    t_free = per_call(lambda: sf.rhs(0.0, yf))
    return sim.n_f, t_pres, t_free


def main(argv=None):
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true", help="small meshes only")
    ap.add_argument("--json", default=None)
    args = ap.parse_args(argv)
    meshes = [(20, 2), (40, 4)] if args.quick else [(20, 2), (40, 4), (60, 6), (70, 6)]
    out = {"build": [], "loop": {}}
    for along, across in meshes:
        r = build(along, across)
        out["build"].append(r)
        print(f"mesh {along} x {across}: {r['dofs']:6d} DOFs  build {r['build_wall_s']:6.2f} s wall "
              f"({r['build_cpu_s']:6.2f} s CPU), reload {r['reload_wall_s'] * 1e3:6.1f} ms, "
              f"first frequency {r['first_hz']:.4f} Hz", flush=True)
    os.environ["FLEXMB_CACHE"] = tempfile.mkdtemp()
    n_s, p_s, f_s = rhs_costs(SCEN, {})
    beam = os.path.join(HERE, "..", "scenarios", "shaft_base_fe.yaml")
    n_b, p_b, f_b = rhs_costs(beam, {"bodies.shaft.shapes.beam_fe.reduction": "{method: modes, modes: 2}",
                                     "initial.shaft.q_f": "{y.1: 0.25e-3 m}"})
    out["loop"] = {"n_f": [n_s, n_b], "solid_prescribed_us": p_s, "beam_prescribed_us": p_b,
                   "solid_free_us": f_s, "beam_free_us": f_b}
    print(f"one right-hand side, n_f = {n_s} (solid) / {n_b} (beam_fe): prescribed {p_s:.1f} / {p_b:.1f} us "
          f"(ratio {p_s / p_b:.2f}), free {f_s:.1f} / {f_b:.1f} us (ratio {f_s / f_b:.2f})")
    write_json(args.json, out)


if __name__ == "__main__":
    main()
