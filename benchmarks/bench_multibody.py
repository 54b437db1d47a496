"""Cost of the multibody scenarios: µs per right-hand-side evaluation and wall time per simulated second,
each against a peer measured in the same run on the same machine.

Run:  python benchmarks/bench_multibody.py [--json benchmarks/results/multibody.json] [--quick]

Cases and peers (the peers are hand-written for one system each, no generality):
- arm_link_fall: the flexible arm + tip link on a joint on the arm's tip point; peer: the independent
  particle model of tests/reference/planar_arm_link.py (d'Alembert over the arm's mass particles, numpy).
- arm_link_closed: the same closed by a revolute constraint (free joint + 5 equations, multipliers,
  projection); same peer.
- slider_crank: Simeon's flexible slider crank (a planar revolute constraint, two undriven joints); peer:
  the Test Set's reduced equations of the same mechanism (tests/reference/slider_crank_testset.py).
- rotor_sommerfeld_pass: the unbalanced rigid rotor on two bushings run up by a motor for 200 s (the full
  run-up, target <= 20 s wall); peer: the Jeffcott rotor with the same motor written as 6 first-order ODEs.
Timings: best of 7 batches in process (CPU) time, because this virtual machine's speed wanders; wall times
of whole integrations: median of 3.
"""
from __future__ import annotations

import argparse
import math
import os
import sys
import time

import numpy as np
from scipy.integrate import solve_ivp
from timing import per_call, write_json  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "tests"))

import flexmb  # noqa: E402
from flexmb.run.engine import prepare  # noqa: E402
from flexmb.model.system import make_problem  # noqa: E402

SCEN = os.path.join(HERE, "..", "scenarios")


def wall(f, repeats=3) -> float:
    out = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        f()
        out.append(time.perf_counter() - t0)
    return float(np.median(out))


def ours(name, t_end):
    sc = flexmb.load(os.path.join(SCEN, f"{name}.yaml"), overrides={"solver.t_end": f"{t_end} s"})
    model, y0, _ = prepare(sc)
    pb = make_problem(model, y0)
    y = y0.copy()
    y[model.nq_u:model.n_pos] += 1e-5
    rhs_us = per_call(lambda: pb.rhs(0.013, y))
    res = {}

    def go():
        res["r"] = flexmb.simulate(sc)
    w = wall(go)
    r = res["r"]
    return {"rhs_us": rhs_us, "wall_s": w, "simulated_s": t_end, "wall_per_simulated_s": w / t_end,
            "rhs_evaluations": r.rhs_evaluations, "steps": r.steps}, r


def peer_arm(t_end, rtol):
    from reference.planar_arm_link import ArmLinkParams, PlanarArmLinkModel, simulate_reference
    par = ArmLinkParams()
    m = PlanarArmLinkModel(par)
    y = np.zeros(2 * (2 + par.n))
    y[2:2 + par.n] = 1e-5
    rhs_us = per_call(lambda: m.rhs(0.013, y))
    t = np.linspace(0, t_end, int(round(t_end / 1e-3)) + 1)
    w = wall(lambda: simulate_reference(ArmLinkParams(), t, rtol=rtol, atol=rtol * 1e-6, model=m))
    return {"rhs_us": rhs_us, "wall_s": w, "wall_per_simulated_s": w / t_end}


def peer_crank(res, t_end, rtol):
    from reference.slider_crank_testset import SliderCrank
    m = SliderCrank()
    t = res.time
    y0 = np.array([0.0, res.joints["slide"].q[0, 0], *res["rod"].q_f[0],
                   150.0 + res.joints["crank_pin"].v[0, 0], res.joints["slide"].v[0, 0], *res["rod"].q_f_dot[0]])
    rhs_us = per_call(lambda: m.rhs(0.013, y0))
    w = wall(lambda: solve_ivp(m.rhs, (0, t_end), y0, method="DOP853", rtol=rtol, atol=rtol * 1e-6, t_eval=t))
    return {"rhs_us": rhs_us, "wall_s": w, "wall_per_simulated_s": w / t_end}


def peer_rotor(t_end, rtol):
    """Jeffcott rotor: centre (y, z), spin angle θ; unbalance U = M e; two bearings k, c each; motor."""
    M, e, Ip, k, c, Ts, w0 = 10.0, 2e-3, 0.2, 1600.0, 2 * 2.53, 0.32, 25.3
    Iz = Ip + M * e * e                 # about the spin axis through the centre

    def rhs(t, s):
        y, z, th, vy, vz, w = s
        ct, st = math.cos(th), math.sin(th)
        T = Ts * (1.0 - w / w0)
        Mm = np.array([[M, 0.0, -M * e * st], [0.0, M, M * e * ct], [-M * e * st, M * e * ct, Iz]])
        f = np.array([M * e * w * w * ct - k * y - c * vy, M * e * w * w * st - k * z - c * vz, T])
        a = np.linalg.solve(Mm, f)
        return np.array([vy, vz, w, a[0], a[1], a[2]])
    s0 = np.zeros(6)
    rhs_us = per_call(lambda: rhs(0.013, s0 + 1e-3))
    w = wall(lambda: solve_ivp(rhs, (0, t_end), s0, method="DOP853", rtol=rtol, atol=rtol * 1e-6,
                               t_eval=np.linspace(0, t_end, int(t_end / 0.01) + 1)), repeats=1)
    return {"rhs_us": rhs_us, "wall_s": w, "wall_per_simulated_s": w / t_end}


def main(argv=None):
    ap = argparse.ArgumentParser()
    ap.add_argument("--json", default=None)
    ap.add_argument("--quick", action="store_true", help="shorter integrations (0.1 s arm, 0.05 s crank, 20 s rotor)")
    a = ap.parse_args(argv)
    rows = []
    t_arm = 0.1 if a.quick else 0.3
    for name in ("arm_link_fall", "arm_link_closed"):
        o, _ = ours(name, t_arm)
        p = peer_arm(t_arm, 1e-9)
        rows.append({"case": name, "ours": o, "peer": p, "peer_name": "particle model (numpy)"})
    t_cr = 0.05 if a.quick else 0.1
    o, r = ours("slider_crank", t_cr)
    rows.append({"case": "slider_crank", "ours": o, "peer": peer_crank(r, t_cr, 1e-9),
                 "peer_name": "Test Set reduced equations (numpy)"})
    t_rot = 20.0 if a.quick else 200.0
    sc = flexmb.load(os.path.join(SCEN, "rotor_sommerfeld_pass.yaml"), overrides={"solver.t_end": f"{t_rot} s"})
    model, y0, _ = prepare(sc)
    pb = make_problem(model, y0)
    rhs_us = per_call(lambda: pb.rhs(0.013, y0 + 1e-4))
    t0 = time.perf_counter()
    r = flexmb.simulate(sc)
    w = time.perf_counter() - t0
    o = {"rhs_us": rhs_us, "wall_s": w, "simulated_s": t_rot, "wall_per_simulated_s": w / t_rot,
         "rhs_evaluations": r.rhs_evaluations, "steps": r.steps}
    rows.append({"case": "rotor_sommerfeld_pass", "ours": o, "peer": peer_rotor(t_rot, 1e-7),
                 "peer_name": "Jeffcott rotor + motor, 6 ODEs (numpy)"})
    print(f"{'case':24s} {'ours µs/rhs':>12s} {'peer µs/rhs':>12s} {'ratio':>6s} {'ours s/sim s':>13s} "
          f"{'peer s/sim s':>13s} {'ratio':>6s}  peer")
    for row in rows:
        o, p = row["ours"], row["peer"]
        print(f"{row['case']:24s} {o['rhs_us']:12.1f} {p['rhs_us']:12.1f} {o['rhs_us'] / p['rhs_us']:6.2f} "
              f"{o['wall_per_simulated_s']:13.3f} {p['wall_per_simulated_s']:13.3f} "
              f"{o['wall_per_simulated_s'] / p['wall_per_simulated_s']:6.2f}  {row['peer_name']}")
    print(f"rotor run-up {t_rot:g} s simulated in {rows[-1]['ours']['wall_s']:.1f} s wall "
          f"({rows[-1]['ours']['steps']} steps, {rows[-1]['ours']['rhs_evaluations']} evaluations)")
    write_json(a.json, rows)


if __name__ == "__main__":
    main()
