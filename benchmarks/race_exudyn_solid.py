"""flexmb's ``fe_solid`` body against Exudyn's ObjectFFRFreducedOrder on the same tetrahedral mesh and the same
modes: the frequencies of both (to 1e-6 relative) and each code's cost of 1 s at a constant speed at equal
accuracy (1e-6 of the amplitude against the exact solution of its own reduced equations), side by side in one run.

Run:  python benchmarks/race_exudyn_solid.py [--quick] [--full] [--json benchmarks/results/race_exudyn_solid.json]
Needs Exudyn (the ``bench`` extra); without it flexmb is timed alone.

Case: scenarios/shaft_base_solid.yaml (models/seed_shaft_solid.yaml: the seed shaft, 1 m, 20 mm, steel, as
quadratic tetrahedra on a cylinder mesh 40 along x 4 across, 6561 nodes, 19 683 DOFs; the surface nodes of both end
faces held in y and z, the centre of the face at x = 0 in x; 4 modes, mode.1/mode.3 bending in y, mode.2/mode.4 in
z) with the base standing still (``drivers.base: {speed: 0 m/s}``), 2250 rpm (also 10000 and 25000 rpm), 1 s,
samples every 1e-4 s, released at rest in the shaft frame from 0.25 mm on mode.1 and mode.3.

The same mesh and modes. Exudyn is given flexmb's own finite-element model: ``FEMinterface.nodes['Position']`` are
``node_positions`` of the mesh, ``massMatrix``/``stiffnessMatrix`` the scipy sparse matrices of flexmb's ``assemble``
(Exudyn 1.13 takes scipy CSR), built here from the mesh generator, not read out of flexmb's body; the held DOFs are
found with the same rule (``surface_nodes`` within each support's radius; checked equal to flexmb's). The modes are
Exudyn's own: ``FEMinterface.ComputeEigenmodes`` (its sparse shift-invert eigsh) on the held matrices, put back
into the full DOF vector with zeros at the held DOFs; the frequency check therefore compares two eigen-solutions of
the same matrices (flexmb's eigsh at tol 1e-11 with its own shift; Exudyn's at sigma = 0). Exudyn's modes are
M-orthonormal and mixed within each near-degenerate pair; flexmb's are scaled to a largest nodal component of 1 and
turned to pure y and z planes, so everything is compared in physical displacements: the initial state is the same
nodal field (flexmb's 0.25 mm on mode.1 + mode.3, M-projected on Exudyn's modes), and the accuracy is the lateral
displacement of the axis nodes at x = L/4 and L/2 in the shaft frame, max over the samples of |u - u_ref| / max
|u_ref|, u_ref the exact solution of that code's own reduced equations at constant spin,
Psi'M Psi q'' + 2 Psi'M W Psi q' + Psi'(K + M W W) Psi q = -Psi'M W W x (W = Omega e_x x; eigen-solution), with
Psi = flexmb's basis for flexmb, Exudyn's modes for Exudyn (Exudyn's own Psi'M Psi and Psi'K Psi; flexmb's
symmetrised, as it does). A held fe_solid in flexmb also carries the geometric stiffness of the spin's prestress,
Gamma(0, 0, W W) (flexmb.bodies.ffr); Exudyn's FFRF body has none. flexmb's reference then adds that term, taken
from flexmb's own shape set (``second_order_work``: not checked independently here); everything else in it is
formed here from the full FE matrices. flexmb: exact propagation, so its error is round-off. Printed apart: the two
exact solutions' difference (the physics: the stiffening), and the same without flexmb's stiffening term (the two
eigen-solutions of the same matrices: a few 1e-7 of the amplitude over 1 s).

Exudyn as in race_exudyn.py: reference frame a Tait-Bryan node held by CoordinateConstraints (position and tilts
zero, spin rate at the speed) for the implicit trapezoidal rule (TrapezoidalIndex2, fixed h = 1e-4 s / n, modified
Newton, dense solver, the fast module); for the adaptive explicit DOPRI5 the frame carried by a 1e12 kg, 1e12 kg m^2
rigid body. The trapezoidal step for 1e-6 is predicted from 1 s runs at coarse steps (order-2 fit); its cost is
measured over 1 s at 2250 rpm (every speed with --full) or over 0.02 s (0.01 s with --quick) and scaled to 1 s (the
cost per step is constant: printed per run); the output says which numbers are measured and which extrapolated.
DOPRI5: the first tolerance whose 1 s run reaches 1e-6, measured. Times: CPU (process) time, one BLAS thread;
flexmb's integration best of 7 batches (timing.per_call); its whole load + simulate (all outputs, energy balance)
best of 3 with the reduced body from its disk cache (FLEXMB_CACHE set to a fresh temporary directory by this script)
and best of 2 with the cache off (FLEXMB_CACHE=off: the body rebuilt: assembly, holds, eigen-solve, invariants).
Build times, measured apart: flexmb's shape set with the cache off (best of 2); Exudyn's side: the same assembly
(flexmb's ``assemble``, the same function), Exudyn's eigen-solve and its ObjectFFRFreducedOrderInterface.
"""
from __future__ import annotations

import atexit
import contextlib
import os
import shutil
import sys
import tempfile
import time

import numpy as np

sys.path.insert(0, os.path.dirname(__file__))
from exudyn_ffrf import (DT, Q0, RPM, T_END, TARGET, ExactFFRF, ffrf_arguments, log_summary,  # noqa: E402
                         race_solvers, rel_err, start_race)
from timing import per_call, write_json  # noqa: E402

CACHE_DIR = tempfile.mkdtemp(prefix="flexmb_cache_race_")
atexit.register(shutil.rmtree, CACHE_DIR, True)
os.environ["FLEXMB_CACHE"] = CACHE_DIR       # a fresh, empty cache: the first build is a cold one

import flexmb  # noqa: E402
from flexmb.run.engine import output_times, preflight  # noqa: E402
from flexmb.shapes import shape_set  # noqa: E402
from flexmb.numerics.meshes import cylinder_mesh, node_positions, surface_nodes, within  # noqa: E402
from flexmb.shapes.solid_elements import assemble  # noqa: E402
from flexmb.solve.integrate import integrate  # noqa: E402

SCEN = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "scenarios", "shaft_base_solid.yaml")
L, D, E, RHO, NU = 1.0, 0.020, 2.07e11, 7700.0, 0.3
CELLS_ALONG, CELLS_ACROSS, ELEMENT = 40, 4, "quadratic"
SUPPORTS = (((0.0, 0, 0), 10.1e-3, "yz"), ((L, 0, 0), 10.1e-3, "yz"), ((0.0, 0, 0), 0.1e-3, "x"))
XP = np.array([L / 4, L / 2])                 # measured points on the axis
Q0_F = np.array([Q0, 0.0, Q0, 0.0])           # mode.1 and mode.3 (bending in y)


def overrides(rpm):
    return {"drivers.base": "{speed: 0 m/s}", "drivers.spin.speed": f"{rpm} rpm", "solver.t_end": f"{T_END} s",
            "solver.output_step": f"{DT} s"}


@contextlib.contextmanager
def cache(value):
    old = os.environ.get("FLEXMB_CACHE")
    os.environ["FLEXMB_CACHE"] = value
    try:
        yield
    finally:
        os.environ["FLEXMB_CACHE"] = old


# ---------------------------------------------------------------- the finite-element model, built once
def fe_model():
    """Nodes (n, 3), K, M (scipy CSR), held DOF mask, axis DOFs (y, z at L/4 and L/2), build CPU s."""
    c0 = time.process_time()
    mesh = cylinder_mesh(L, D, CELLS_ALONG, CELLS_ACROSS)
    K, M, _ = assemble(mesh, youngs_modulus=E, poisson_ratio=NU, density=RHO, element=ELEMENT)
    cpu = time.process_time() - c0
    X = node_positions(mesh, ELEMENT)
    surf = surface_nodes(mesh, ELEMENT)
    held = np.zeros(K.shape[0], bool)
    for at, radius, dirs in SUPPORTS:
        ids = surf[within(X[:, surf], at, radius)]
        for d in dirs:
            held[3 * ids + "xyz".index(d)] = True
    axis = [int(np.flatnonzero((np.abs(X[1]) < 1e-12) & (np.abs(X[2]) < 1e-12) & (np.abs(X[0] - x) < 1e-9))[0])
            for x in XP]
    pts = np.array([[3 * a + 1, 3 * a + 2] for a in axis]).ravel()
    return {"X": np.ascontiguousarray(X.T), "K": K.tocsr(), "M": M.tocsr(), "held": held, "pts": pts,
            "assemble_s": cpu}


def ritz_frequencies(M, K, Psi):
    """sqrt of the eigenvalues of (Psi'K Psi, Psi'M Psi): the Rayleigh-Ritz frequencies of a basis on the full
    matrices (upper bounds of the exact ones: the lower of two is the more accurate)."""
    import scipy.linalg
    return np.sqrt(scipy.linalg.eigh(Psi.T @ (K @ Psi), Psi.T @ (M @ Psi), eigvals_only=True))


def spin_stiffening(s, om):
    """flexmb's geometric stiffness of the spin's prestress, Gamma(0, 0, W) = sum_ij W_ij Gamma[6 + 3i + j] with
    W = (Omega e_x)~^2 (flexmb.bodies.ffr), if its shape set has one (a held fe_solid does), else None."""
    if not getattr(s, "has_second_order", False):
        return None
    from flexmb.bodies.ffr import gamma_fields
    pts, mw, _ = s.mass_rule(RHO)
    gam = s.second_order_work(pts, mw, gamma_fields(pts))
    W = np.diag([0.0, -om * om, -om * om])
    return sum(W[i, j] * gam[6 + 3 * i + j] for i in range(3) for j in range(3))


def points_of(Psi, pts):
    return lambda q: (q @ Psi[pts].T).reshape(len(q), len(XP), 2)  # noqa: E731


# ---------------------------------------------------------------- flexmb
def flexmb_build(repeats):
    """CPU s of flexmb's shape set built with the cache off (best of ``repeats``), and the shape set built once
    more into the fresh cache (a build: it has K and M), so that every later load has these very modes (each
    eigen-solve starts ARPACK from a random vector: two builds differ in their last digits)."""
    sc = flexmb.load(SCEN, overrides=overrides(2250))
    best = float("inf")
    with cache("off"):
        for _ in range(repeats):
            c0 = time.process_time()
            shape_set(sc.bodies["shaft"])
            best = min(best, time.process_time() - c0)
    s = shape_set(sc.bodies["shaft"])
    if s.from_cache or not hasattr(s, "K"):
        raise RuntimeError(f"expected a fresh build into the empty cache {CACHE_DIR}")
    return s, best


def race_flexmb(rpm, s, fe, repeats, log):
    ov = {**overrides(rpm)}
    sc = flexmb.load(SCEN, overrides=ov)
    _, _, _, problem, method, _ = preflight(sc)       # the reduced body from the cache (filled on first use)
    t_out = output_times(T_END, DT)
    r = integrate(problem, t_out, method=method)
    t_int = per_call(lambda: integrate(problem, t_out, method=method)) * 1e-6
    whole = {}
    for key, where, n in (("simulate_cold_s", "off", max(1, repeats - 1)), ("simulate_s", CACHE_DIR, repeats)):
        best = float("inf")
        with cache(where):
            for _ in range(n):
                c0 = time.process_time()
                res = flexmb.simulate(flexmb.load(SCEN, overrides=ov))
                best = min(best, time.process_time() - c0)
        whole[key] = best
    names = list(res["shaft"].names)
    cols = [names.index(f"mode.{k}") for k in (1, 2, 3, 4)]
    q = r.y[:, cols]                               # the state starts with q_f; res: the last run, on s's modes
    Kg = spin_stiffening(s, rpm * RPM)
    exact = ExactFFRF(fe["X"], s.M, s.K, s.basis, rpm * RPM, Q0_F, Kg)
    pts = points_of(s.basis, fe["pts"])
    err = [rel_err(pts(a), pts(exact(t))) for t, a in ((r.t, q), (res.time, res["shaft"].q_f[:, cols]))]
    plain = ExactFFRF(fe["X"], s.M, s.K, s.basis, rpm * RPM, Q0_F) if Kg is not None else exact
    return {"method": method, "error": err[0], "error_simulate": err[1], "integration_s": t_int, **whole,
            "spin_stiffening": Kg is not None, "t": r.t, "u": pts(q), "u_exact": pts(exact(r.t)),
            "u_exact_unstiffened": pts(plain(r.t))}


# ---------------------------------------------------------------- Exudyn
def exudyn_body(fe, log):
    """Exudyn's modes of the held matrices (its own eigen-solver) and its reduced-order body interface."""
    from exudyn.FEM import FEMinterface, ObjectFFRFreducedOrderInterface
    K, M, held = fe["K"], fe["M"], fe["held"]
    free = np.flatnonzero(~held)
    c0 = time.process_time()
    held_fem = FEMinterface()                     # the held model: the free DOFs' rows and columns
    held_fem.massMatrix, held_fem.stiffnessMatrix = M[free][:, free].tocsr(), K[free][:, free].tocsr()
    held_fem.ComputeEigenmodes(4, excludeRigidBodyModes=0, useSparseSolver=True)
    order = np.argsort(held_fem.eigenValues)
    Psi = np.zeros((K.shape[0], 4))
    Psi[free] = held_fem.modeBasis["matrix"][:, order]
    w = np.sqrt(np.asarray(held_fem.eigenValues)[order])
    t_eig = time.process_time() - c0
    c0 = time.process_time()
    fem = FEMinterface()
    fem.nodes = {"Position": fe["X"]}
    fem.massMatrix, fem.stiffnessMatrix = M, K
    fem.modeBasis = {"matrix": Psi, "type": "NormalModes"}
    cms = ObjectFFRFreducedOrderInterface(fem, rigidBodyNodeType="NodeType.RotationRxyz")
    t_cms = time.process_time() - c0
    return {"Psi": Psi, "frequencies": w, "cms": cms, "eig_s": t_eig, "cms_s": t_cms}


def race_exudyn(exu, eii, fe, body, q0, rpm, full, quick, log):
    om = rpm * RPM
    cms = body["cms"]
    exact = ExactFFRF(fe["X"], fe["M"], fe["K"], body["Psi"], om, q0,
                      reduced=(np.asarray(cms.massMatrixReduced), np.asarray(cms.stiffnessMatrixReduced)))
    points = points_of(body["Psi"], fe["pts"])
    return race_solvers(exu, eii, cms, q0, om, exact, points, full, quick, log), exact, points


def main(argv=None):
    args = ffrf_arguments(__doc__, argv)
    log, limits, exu, eii, versions = start_race()
    log(f"{versions}; FLEXMB_CACHE={CACHE_DIR} (fresh)")
    out = {}
    with limits:
        fe = fe_model()
        s, t_build = flexmb_build(1 if args.quick else 2)
        same = {"nodes": float(np.abs(fe["X"].T - s.nodes).max()),
                "K": float(abs(fe["K"] - s.K).max() / abs(fe["K"]).max()),
                "M": float(abs(fe["M"] - s.M).max() / abs(fe["M"]).max()),
                "held_equal": bool(np.array_equal(fe["held"], getattr(s, "_held", fe["held"])))}
        n_nodes, n_held = len(fe["X"]), int(fe["held"].sum())
        log(f"mesh: cylinder {CELLS_ALONG} x {CELLS_ACROSS}, {ELEMENT} tetrahedra, {n_nodes} nodes, {3 * n_nodes} "
            f"DOFs, {n_held} held; this script's K, M, nodes against flexmb's body: |dK|/max {same['K']:.1e}, |dM|/max "
            f"{same['M']:.1e}, |dx| {same['nodes']:.1e} m, held DOFs equal: {same['held_equal']}")
        log(f"build (CPU s): flexmb shape set, cache off {t_build:.2f} (assembly alone {fe['assemble_s']:.2f})")
        out.update({"n_nodes": n_nodes, "n_dofs": 3 * n_nodes, "n_held": n_held, "same_model": same,
                    "build": {"flexmb_shape_set_s": t_build, "assemble_s": fe["assemble_s"]},
                    "frequencies_flexmb": s.frequencies.tolist()})
        if exu is not None:
            body = exudyn_body(fe, log)
            wf, we = np.asarray(s.frequencies), body["frequencies"]
            rel = we / wf - 1
            out["frequencies_exudyn"], out["frequencies_rel_diff"] = we.tolist(), rel.tolist()
            out["build"].update({"exudyn_eigenmodes_s": body["eig_s"], "exudyn_reduced_body_s": body["cms_s"],
                                 "exudyn_total_s": fe["assemble_s"] + body["eig_s"] + body["cms_s"]})
            log(f"build (CPU s): Exudyn: the same assembly {fe['assemble_s']:.2f} + ComputeEigenmodes "
                f"{body['eig_s']:.2f} + ObjectFFRFreducedOrderInterface {body['cms_s']:.2f} = "
                f"{out['build']['exudyn_total_s']:.2f}")
            rf, re_ = ritz_frequencies(fe["M"], fe["K"], s.basis), ritz_frequencies(fe["M"], fe["K"], body["Psi"])
            out["ritz_flexmb"], out["ritz_exudyn"] = rf.tolist(), re_.tolist()
            log("frequencies (rad/s), non-rotating, held: each code's eigen-solver; then the Rayleigh-Ritz values of "
                "each basis on the same full matrices (the lower is the more accurate)")
            for k, (a, b, r, ra, rb) in enumerate(zip(wf, we, rel, rf, re_)):
                log(f"  mode.{k + 1}: flexmb {a:.9f}  Exudyn {b:.9f}  relative difference {r:+.1e};  Ritz flexmb "
                    f"{ra:.9f}  Exudyn {rb:.9f} ({rb / ra - 1:+.1e})")
            # Exudyn's release: flexmb's initial nodal field, M-projected on Exudyn's modes
            u0 = s.basis @ Q0_F
            Psi = body["Psi"]
            q0e = np.linalg.solve(Psi.T @ (fe["M"] @ Psi), Psi.T @ (fe["M"] @ u0))
            resid = float(np.abs(Psi @ q0e - u0).max() / np.abs(u0).max())
            log(f"Exudyn's initial modal coordinates {np.array2string(q0e, precision=6)} m (same nodal field to "
                f"{resid:.1e} of its largest component)")
            out["exudyn_q0"], out["initial_field_residual"] = q0e.tolist(), resid
        rows = []
        for rpm in ((2250,) if args.quick else (2250, 10000, 25000)):
            log(f"\n{rpm} rpm, {T_END:g} s, samples every {DT:g} s; error = max |u - u_exact| / max |u_exact|, axis "
                "at x = L/4, L/2")
            f = race_flexmb(rpm, s, fe, 1 if args.quick else 3, log)
            log(f"  flexmb ({f['method']}): error {f['error']:.1e} against its reduced equations' eigen-solution "
                f"({f['error_simulate']:.1e} from simulate); integration {f['integration_s'] * 1e3:.2f} ms; load + "
                f"simulate (all outputs) {f['simulate_s']:.3f} s with the cached body, {f['simulate_cold_s']:.3f} s "
                "with the cache off")
            row = {"rpm": rpm, "flexmb": {k: v for k, v in f.items() if not k.startswith("t") and
                                           not k.startswith("u")}}
            if exu is not None:
                log("  Exudyn ObjectFFRFreducedOrder:")
                x, exact, points = race_exudyn(exu, eii, fe, body, q0e, rpm,
                                               args.full or (rpm == 2250 and not args.quick), args.quick, log)
                ue = points(exact(f["t"]))
                dphys, dsame = rel_err(ue, f["u_exact"]), rel_err(ue, f["u_exact_unstiffened"])
                d10 = rel_err(ue[:101], f["u_exact"][:101])
                row.update({"exudyn": x, "model_difference": dphys, "model_difference_10ms": d10,
                            "same_equations_difference": dsame})
                for key, name in (("trapezoidal", "trapezoidal"), ("dopri5", "DOPRI5")):
                    c, e = x[key]["cpu_s_per_simulated_s"], x[key]["error"]
                    row[f"ratio_{key}"] = [c / f["integration_s"], c / f["simulate_s"], c / f["simulate_cold_s"]]
                    log(f"  RATIO at {TARGET:g}, Exudyn {name} ({c:.3g} s, error {e:.2e}) / flexmb: "
                        f"{c / f['integration_s']:,.0f}x its integration, {c / f['simulate_s']:,.2f}x its whole run "
                        f"(cached body), {c / f['simulate_cold_s']:,.2f}x with the body rebuilt")
                log(f"  models: the two exact solutions (each code's reduced equations) differ by {d10:.1e} of the "
                    f"amplitude over the first 10 ms, {dphys:.1e} over 1 s"
                    + (" (flexmb's spin stiffening of the held solid, which Exudyn's FFRF body has not); without "
                       f"that term, on flexmb's modes, {dsame:.1e} (the two eigen-solutions)" if f["spin_stiffening"]
                       else ""))
            rows.append(row)
        out["rows"] = rows
    if exu is not None:
        log_summary(log, rows, "whole load + simulate (cached body) / whole run with the body rebuilt")
    write_json(args.json, out)


if __name__ == "__main__":
    main()
