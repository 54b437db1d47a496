"""flexmb against Exudyn on the seed shaft: 1 s at a constant speed, each code's cost at equal accuracy (1e-6 of the
amplitude against the exact solution of its own model) and their ratio, from one run.

Run:  python benchmarks/race_exudyn.py [--quick] [--full] [--json benchmarks/results/race_exudyn.json]
Exudyn (``pip install exudyn``; the ``bench`` extra) is for this benchmark only; without it flexmb is timed alone.

Case: scenarios/shaft_const_2250.yaml (also at 10000 and 25000 rpm), 1 s, samples every 1e-4 s, released at rest
in the shaft frame from 0.25 mm in y.1 and y.2 (modes scaled to a largest lateral displacement of 1). flexmb: its
analytic modes (2 bending per plane + 1 axial), exact propagation. Exudyn: ObjectFFRFreducedOrder on a solid shaft
built here (27-node hexahedra, 40 x 2 x 2, Poisson 0.3; a square section of the same second moment, side 17.47 mm,
density 7924 kg/m^3 for the same mass per length; u_y = u_z = 0 on both end faces, u_x on the axis at x = 0), its
2 lowest bending modes per plane split into y and z and scaled as flexmb's; reference frame: a Tait-Bryan node held
by CoordinateConstraints (position and tilts zero, spin rate at the speed) for the implicit trapezoidal rule
(TrapezoidalIndex2, fixed steps h = 1e-4 s / n, modified Newton, dense solver, the fast module); for the adaptive
explicit DOPRI5, whose solvers do not hold these constraints, the frame carried by a 1e12 kg, 1e12 kg m^2 rigid body.
Accuracy, the same for both: lateral displacement of the axis at x = L/4 and L/2 in the shaft frame, max over the
samples of |u - u_ref| / max |u_ref|, u_ref the exact solution of that code's own model: eq. (42) for flexmb; for
Exudyn the eigen-solution of its reduced equations at constant spin, Psi'M Psi q'' + 2 Psi'M W Psi q' + Psi'(K + M W W)
Psi q = 0 (W = Omega e_x x, the same FE matrices), to which its error falls as h^2 (printed). The trapezoidal step
for 1e-6 is predicted from 1 s runs at coarse steps (order-2 fit); its cost there is measured over 1 s (2250 rpm;
every speed with --full) or over 0.02 s and scaled to 1 s (the cost per step is constant: printed per run); the
output says which numbers are measured and which extrapolated. DOPRI5: the first tolerance whose 1 s run reaches
1e-6, measured. Times: CPU (process) time, one BLAS thread; flexmb's integration best of 7 batches
(timing.per_call), its whole load + simulate (all outputs, energy balance) best of 3. The models differ physically
(3-D solid: shear, rotary inertia): printed apart.
"""
from __future__ import annotations

import os
import sys
import time

import numpy as np
import scipy.sparse as sp
from scipy.sparse.linalg import eigsh

sys.path.insert(0, os.path.dirname(__file__))
from exudyn_ffrf import (DT, Q0, RPM, T_END, TARGET, ExactFFRF, ffrf_arguments, log_summary,  # noqa: E402
                         race_solvers, rel_err, start_race)
from timing import per_call, write_json  # noqa: E402

import flexmb  # noqa: E402
from flexmb.run.engine import output_times, preflight  # noqa: E402
from flexmb.solve.integrate import integrate  # noqa: E402

SCEN = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "scenarios", "shaft_const_2250.yaml")
L, D, E, RHO, NU = 1.0, 0.020, 2.07e11, 7700.0, 0.3
A, I = np.pi * D**2 / 4, np.pi * D**4 / 64
SIDE = (12 * I) ** 0.25                       # square of the same second moment
RHO_SQ = RHO * A / SIDE**2                    # same mass per length
NX, NS = 40, 2                                # hexahedra along, across
XP = np.array([L / 4, L / 2])                 # measured points on the axis


# ---------------------------------------------------------------- flexmb
def closed_form(t, om):
    """eq. (42) for y.1, y.2 released from q0: (n, 4) = y.1, y.2, z.1, z.2."""
    q = []
    for k in (1, 2):
        wn = (k * np.pi / L) ** 2 * np.sqrt(E * I / (RHO * A))
        q.append(Q0 * ((wn + om) * np.exp(1j * (wn - om) * t) + (wn - om) * np.exp(-1j * (wn + om) * t)) / (2 * wn))
    q = np.array(q).T
    return np.hstack([q.real, q.imag])


def flexmb_points(q):                          # y.1, y.2, z.1, z.2 -> (n, 2 points, y z)
    S = np.sin(np.outer(XP, [1, 2]) * np.pi / L)
    return np.stack([q[:, :2] @ S.T, q[:, 2:] @ S.T], axis=-1)


def race_flexmb(rpm, repeats):
    ov = {"solver.t_end": f"{T_END} s", "solver.output_step": f"{DT} s", "drivers.spin.speed": f"{rpm} rpm"}
    sc = flexmb.load(SCEN, overrides=ov)
    _, _, _, problem, method, _ = preflight(sc)
    t_out = output_times(T_END, DT)
    r = integrate(problem, t_out, method=method)
    t_int = per_call(lambda: integrate(problem, t_out, method=method)) * 1e-6
    whole = float("inf")
    for _ in range(repeats):
        c0 = time.process_time()
        res = flexmb.simulate(flexmb.load(SCEN, overrides=ov))
        whole = min(whole, time.process_time() - c0)
    cols = [res["shaft"].names.index(n) for n in ("y.1", "y.2", "z.1", "z.2")]
    q = r.y[:, cols]                          # the state starts with q_f
    err = [rel_err(flexmb_points(a), flexmb_points(closed_form(t, rpm * RPM)))
           for t, a in ((r.t, q), (res.time, res["shaft"].q_f[:, cols]))]
    return {"method": method, "error": err[0], "error_simulate": err[1], "integration_s": t_int, "simulate_s": whole,
            "t": r.t, "q": q}


# ---------------------------------------------------------------- the solid shaft for Exudyn
def hex27(hx, hy, hz):
    """Stiffness and consistent mass (81 x 81, nodes in (x, y, z) tensor order, 3 dof each) of a box."""
    g, w = np.polynomial.legendre.leggauss(3)
    N = lambda s: np.array([s * (s - 1) / 2, 1 - s * s, s * (s + 1) / 2])  # noqa: E731
    dN = lambda s: np.array([s - 0.5, -2 * s, s + 0.5])  # noqa: E731
    lam, mu = E * NU / ((1 + NU) * (1 - 2 * NU)), E / (2 * (1 + NU))
    C = np.block([[lam + 2 * mu * np.eye(3), np.zeros((3, 3))], [np.zeros((3, 3)), mu * np.eye(3)]])
    J = np.array([hx, hy, hz]) / 2
    K, m = np.zeros((81, 81)), np.zeros((27, 27))
    for a, wa in zip(g, w):
        for b, wb in zip(g, w):
            for c, wc in zip(g, w):
                n = np.einsum("i,j,k->ijk", N(a), N(b), N(c)).ravel()
                d = [np.einsum("i,j,k->ijk", *f).ravel() / J[i] for i, f in
                     enumerate([(dN(a), N(b), N(c)), (N(a), dN(b), N(c)), (N(a), N(b), dN(c))])]
                B = np.zeros((6, 81))
                for i, (r, s) in enumerate([(0, 0), (1, 1), (2, 2), (1, 2), (0, 2), (0, 1)]):  # xx yy zz yz xz xy
                    B[i, r::3], B[i, s::3] = d[s], d[r]
                dV = wa * wb * wc * J.prod()
                K += B.T @ C @ B * dV
                m += RHO_SQ * np.outer(n, n) * dV
    return K, np.kron(m, np.eye(3))


def solid_shaft():
    """Nodes, M, K of the hexahedral shaft, and its 4 bending modes (columns y.1, y.2, z.1, z.2), the axis nodes."""
    xs, ss = np.linspace(0, L, 2 * NX + 1), np.linspace(-SIDE / 2, SIDE / 2, 2 * NS + 1)
    X = np.stack(np.meshgrid(xs, ss, ss, indexing="ij"), -1).reshape(-1, 3)
    idx = np.arange(len(X)).reshape(len(xs), len(ss), len(ss))
    Ke, Me = hex27(L / NX, SIDE / NS, SIDE / NS)
    el = np.array([idx[2 * i:2 * i + 3, 2 * j:2 * j + 3, 2 * k:2 * k + 3].ravel()
                   for i in range(NX) for j in range(NS) for k in range(NS)])
    dofs = (3 * el[:, :, None] + np.arange(3)).reshape(len(el), -1)
    rows, cols, n = np.repeat(dofs, 81, axis=1).ravel(), np.tile(dofs, 81).ravel(), 3 * len(X)
    K = sp.csr_matrix((np.tile(Ke.ravel(), len(el)), (rows, cols)), shape=(n, n))
    M = sp.csr_matrix((np.tile(Me.ravel(), len(el)), (rows, cols)), shape=(n, n))
    ends = np.flatnonzero((X[:, 0] < 1e-12) | (X[:, 0] > L - 1e-12))
    free = np.setdiff1d(np.arange(n), np.r_[3 * ends + 1, 3 * ends + 2, 3 * idx[0, NS, NS]])
    w2, V = eigsh(K[free][:, free], k=6, M=M[free][:, free], sigma=0, which="LM")
    P, ax, modes = np.zeros((n, 4)), idx[:, NS, NS], {}
    P[free] = V[:, np.argsort(w2)[:4]]
    for k in (1, 2):                          # each degenerate pair -> pure y and pure z at the crest
        pair, crest = P[:, 2 * k - 2:2 * k], ax[len(ax) // (2 * k)]
        Q = pair @ np.linalg.inv(pair[[3 * crest + 1, 3 * crest + 2]])
        for c, name in ((0, "y"), (1, "z")):
            col = Q[:, c]
            modes[f"{name}.{k}"] = col / np.abs(col[3 * ax + 1 + c]).max() * np.sign(col[3 * crest + 1 + c])
    Psi = np.array([modes[n] for n in ("y.1", "y.2", "z.1", "z.2")]).T
    return X, M, K, Psi, ax


def race_exudyn(exu, eii, shaft, cms, rpm, full, quick, log):
    X, M, K, Psi, ax = shaft
    om = rpm * RPM
    q0 = [Q0, Q0, 0.0, 0.0]
    exact = ExactFFRF(X, M, K, Psi, om, q0)
    pts = np.array([[3 * ax[int(round(x / L * 2 * NX))] + c for c in (1, 2)] for x in XP]).ravel()
    points = lambda q: (q @ Psi[pts].T).reshape(len(q), len(XP), 2)  # noqa: E731
    return race_solvers(exu, eii, cms, q0, om, exact, points, full, quick, log), exact, points


def main(argv=None):
    args = ffrf_arguments(__doc__, argv)
    log, limits, exu, eii, versions = start_race()
    if exu is not None:
        from exudyn.FEM import FEMinterface, ObjectFFRFreducedOrderInterface
    log(versions)
    rows = []
    with limits:
        if exu is not None:
            c0 = time.process_time()
            shaft = solid_shaft()
            fem = FEMinterface()
            fem.nodes, fem.massMatrix, fem.stiffnessMatrix = {"Position": shaft[0]}, shaft[1], shaft[2]
            fem.modeBasis = {"matrix": shaft[3], "type": "NormalModes"}
            cms = ObjectFFRFreducedOrderInterface(fem, rigidBodyNodeType="NodeType.RotationRxyz")
            Mr, Kr = shaft[3].T @ (shaft[1] @ shaft[3]), shaft[3].T @ (shaft[2] @ shaft[3])
            we = list(np.sqrt(np.diag(Kr) / np.diag(Mr))[:2])
            wf = [(k * np.pi / L) ** 2 * np.sqrt(E * I / (RHO * A)) for k in (1, 2)]
            log(f"Exudyn's solid shaft: {len(shaft[0])} nodes, {NX * NS * NS} hexahedra of 27 nodes; modes and reduced "
                f"body in {time.process_time() - c0:.2f} s (not raced). At rest flexmb {wf[0]:.3f}, {wf[1]:.3f} rad/s, "
                f"the solid {we[0]:.3f}, {we[1]:.3f} ({we[0] / wf[0] - 1:+.1e}, {we[1] / wf[1] - 1:+.1e}: shear, "
                "rotary inertia)")
        for rpm in ((2250,) if args.quick else (2250, 10000, 25000)):
            log(f"\n{rpm} rpm, {T_END:g} s, samples every {DT:g} s; error = max |u - u_exact| / max |u_exact|, axis "
                "at x = L/4, L/2")
            f = race_flexmb(rpm, 1 if args.quick else 3)
            log(f"  flexmb ({f['method']}): error {f['error']:.1e} against eq. (42) ({f['error_simulate']:.1e} from "
                f"simulate); integration {f['integration_s'] * 1e3:.2f} ms; load + simulate (all outputs) "
                f"{f['simulate_s']:.3f} s")
            row = {"rpm": rpm, "flexmb": {k: v for k, v in f.items() if k not in ("t", "q")}}
            if exu is not None:
                log("  Exudyn ObjectFFRFreducedOrder:")
                x, exact, points = race_exudyn(exu, eii, shaft, cms, rpm, args.full or (rpm == 2250 and not args.quick),
                                               args.quick, log)
                dphys, d10 = (rel_err(points(exact(f["t"][:k])), flexmb_points(f["q"][:k])) for k in (None, 101))
                row.update({"exudyn": x, "frequencies_flexmb": wf, "frequencies_exudyn": we, "model_difference": dphys,
                            "model_difference_10ms": d10})
                for key, name in (("trapezoidal", "trapezoidal"), ("dopri5", "DOPRI5")):
                    c, e = x[key]["cpu_s_per_simulated_s"], x[key]["error"]
                    row[f"ratio_{key}"] = [c / f["integration_s"], c / f["simulate_s"]]
                    log(f"  RATIO at {TARGET:g}, Exudyn {name} ({c:.3g} s, error {e:.2e}) / flexmb: "
                        f"{c / f['integration_s']:,.0f}x its integration, {c / f['simulate_s']:,.2f}x its whole run")
                log(f"  models: the two exact solutions differ by {d10:.1e} of the amplitude over the first 10 ms, "
                    f"{dphys:.2f} over 1 s (phase drift from the frequencies above)")
            rows.append(row)
    if exu is not None:
        log_summary(log, rows, "whole load + simulate")
    write_json(args.json, rows)


if __name__ == "__main__":
    main()
