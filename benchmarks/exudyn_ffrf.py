"""What the two Exudyn races share (benchmarks/race_exudyn.py on the seed shaft, race_exudyn_solid.py on
flexmb's own solid mesh): the accuracy measure, the exact solution of a reduced FFRF model at constant spin, one
Exudyn run of an ObjectFFRFreducedOrder (trapezoidal rule with the frame held by constraints, or DOPRI5 with the frame
on a heavy rigid body), the search for each Exudyn solver's cost at 1e-6, importing Exudyn, and the start every
Exudyn race makes (its log, one BLAS thread, the versions line; also race_exudyn_multibody.py)."""
from __future__ import annotations

import contextlib
import math
import sys
import time

import numpy as np
import scipy.sparse as sp

DT, T_END, TARGET = 1e-4, 1.0, 1e-6          # output step, simulated time, accuracy both codes are held to
Q0 = 0.25e-3                                  # (m) release amplitude: the modal scale of Exudyn's tolerances
RPM = np.pi / 30


def rel_err(u, ref):
    """max_t,P |u - ref| / max_t,P |ref| of lateral (y, z) displacements shaped (n, points, 2)."""
    return float(np.linalg.norm(u - ref, axis=-1).max() / np.linalg.norm(ref, axis=-1).max())


class ExactFFRF:
    """Exact solution of the reduced FFRF equations (modes Psi, full M, K, nodes X (n, 3)) at a constant spin about
    x, released from q0 at rest in the shaft frame."""

    def __init__(self, X, M, K, Psi, om, q0, Kg=None, reduced=None):
        W = sp.kron(sp.eye(len(X)), sp.csr_matrix(np.array([[0, 0, 0], [0, 0, -om], [0, om, 0]])), format="csr")
        MW = M @ W
        sym = lambda a: 0.5 * (a + a.T)  # noqa: E731
        # Psi'K Psi carries round-off of about 1e-10 of its size (K's entries, ~1e10 N/m, cancel to the modes'
        # 1e5..1e6): its antisymmetric part is dropped, as flexmb does; ``reduced`` = (Psi'M Psi, Psi'K Psi) as a
        # code uses them (Exudyn's own), so that the reference is that code's equations to the last digit
        Mr, Kr = reduced if reduced is not None else (sym(Psi.T @ (M @ Psi)), sym(Psi.T @ (K @ Psi)))
        G = Psi.T @ (MW @ Psi)
        G, Kt = G - G.T, Kr + sym(Psi.T @ (MW @ (W @ Psi)))
        if Kg is not None:                    # a geometric stiffness of the spin's prestress (flexmb's, if any)
            Kt = Kt + sym(Kg)
        f = -Psi.T @ (MW @ (W @ X.ravel()))   # centrifugal load on the modes (zero by symmetry, kept)
        self.nm = nm = len(Mr)
        self.qs = np.linalg.solve(Kt, f)
        A = np.block([[np.zeros((nm, nm)), np.eye(nm)], [-np.linalg.solve(Mr, Kt), -np.linalg.solve(Mr, G)]])
        self.lam, self.V = np.linalg.eig(A)
        self.c = np.linalg.solve(self.V, np.r_[np.asarray(q0, float) - self.qs, np.zeros(nm)])

    def __call__(self, t):
        return ((np.exp(np.outer(t, self.lam)) * self.c) @ self.V[:self.nm].T).real + self.qs


def exudyn_run(exu, eii, cms, q0, om, t_end, n_sub=None, tol=None):
    """Exudyn from the release up to t_end: trapezoidal rule at h = DT / n_sub, frame held by constraints, or (tol
    given) DOPRI5, frame on a heavy rigid body. Times, modal coordinates, CPU s, steps."""
    SC = exu.SystemContainer()
    mbs = SC.AddSystem()
    o = cms.AddObjectFFRFreducedOrder(mbs, initialAngularVelocity=[om, 0, 0])
    nR = o["nRigidBody"]
    mbs.SetNodeParameter(o["nGenericODE2"], "initialCoordinates", [float(v) for v in q0])
    if tol is None:
        mg = mbs.AddMarker(eii.MarkerNodeCoordinate(nodeNumber=mbs.AddNode(eii.NodePointGround()), coordinate=0))
        for c in range(6):                    # x, y, z, then the Tait-Bryan angles: spin (rate held), two tilts
            mc = mbs.AddMarker(eii.MarkerNodeCoordinate(nodeNumber=nR, coordinate=c))
            mbs.AddObject(eii.CoordinateConstraint(markerNumbers=[mg, mc], velocityLevel=c == 3,
                                                   offset=om if c == 3 else 0.0))
    else:
        mbs.AddObject(eii.ObjectRigidBody(nodeNumber=nR, mass=1e12, inertia=[1e12] * 3 + [0] * 3))
    sensor = mbs.AddSensor(eii.SensorNode(nodeNumber=o["nGenericODE2"], storeInternal=True,
                                          outputVariableType=exu.OutputVariableType.Coordinates))
    mbs.Assemble()
    ss = exu.SimulationSettings()
    ti = ss.timeIntegration
    ti.endTime, ti.verboseMode = t_end, 0
    ti.numberOfSteps = int(round(t_end / DT)) * (n_sub or 1)     # DOPRI5: its largest step is DT
    ti.newton.useModifiedNewton = True
    if tol is not None:
        ti.relativeTolerance, ti.absoluteTolerance, ti.minimumStepSize = tol, tol * Q0, 1e-14
    ss.solution.file.write, ss.solution.sensors.writePeriod = False, DT
    ss.linearSolver.solverType = exu.LinearSolverType.EXUdense
    c0 = time.process_time()
    mbs.SolveDynamic(ss, solverType=exu.DynamicSolverType.TrapezoidalIndex2 if tol is None
                     else exu.DynamicSolverType.DOPRI5)
    cpu = time.process_time() - c0
    d = mbs.GetSensorStoredData(sensor)
    return d[:, 0], d[:, 1:], cpu, int(mbs.sys["dynamicSolver"].it.currentStepIndex) - 1


def race_solvers(exu, eii, cms, q0, om, exact, points, full, quick, log):
    """Exudyn's cost at 1e-6 with both solvers: the trapezoidal step for 1e-6 from an order-2 fit of 1 s runs at
    coarse steps, its cost measured over 1 s (``full``) or over a short run scaled to 1 s; DOPRI5's first tolerance
    whose 1 s run reaches 1e-6. Accuracy: ``points`` (lateral displacements) of Exudyn's modal history against
    ``exact``. Returns {"runs", "trapezoidal", "dopri5"}."""
    runs = []

    def run(t_end, what, n_sub=None, tol=None):
        t, q, cpu, steps = exudyn_run(exu, eii, cms, q0, om, t_end, n_sub, tol)
        err = rel_err(points(q), points(exact(t))) if t_end == T_END else None
        runs.append({"solver": "DOPRI5" if tol else "TrapezoidalIndex2", "n_sub": n_sub, "tol": tol,
                     "t_end_s": t_end, "steps": steps, "cpu_s": cpu, "us_per_step": cpu / steps * 1e6, "error": err,
                     "what": what})
        log(f"    {f'h = {DT / n_sub:9.3e} s' if tol is None else f'DOPRI5 tol {tol:.0e}':16s} {steps:>9d} steps over "
            f"{t_end:g} s {cpu:8.2f} s CPU {cpu / steps * 1e6:6.2f} us/step  error "
            f"{'-' if err is None else f'{err:.2e}'}  ({what})")
        return err

    w_fast = float(np.abs(exact.lam.imag).max())
    n0 = math.ceil(DT / math.sqrt(12 * 1e-2 / w_fast**3))     # a coarse step: error about 1e-2
    errs = [run(T_END, "measured", n) for n in ((n0, 2 * n0) if not full or quick else (n0, 2 * n0, 4 * n0))]
    order = math.log(errs[-2] / errs[-1], 2)
    n_last = runs[-1]["n_sub"]
    n_star = math.ceil(n_last * math.sqrt(errs[-1] / TARGET) * 1.02)
    predicted = errs[-1] * (n_last / n_star) ** 2
    if full:
        error = run(T_END, "measured: 1 s at the step for 1e-6", n_star)
        cost, how = runs[-1]["cpu_s"], f"measured (1 s run; the fit predicted {predicted:.2e})"
    else:
        t_short = 0.01 if quick else 0.02
        run(t_short, f"measured over {t_short} s", n_star)
        cost, error = runs[-1]["cpu_s"] * T_END / t_short, predicted
        how = f"extrapolated ({t_short} s run x {T_END / t_short:g}; error predicted from the order-2 fit)"
    trap = {"order": order, "h_star_s": DT / n_star, "error_predicted": predicted, "error": error,
            "cpu_s_per_simulated_s": cost, "how": how}
    log(f"    trapezoidal: observed order {order:.3f}; for {TARGET:g}: h = {DT / n_star:.3e} s "
        f"({T_END * n_star / DT:.3g} steps), error {error:.2e} ({'measured' if full else 'predicted'}), "
        f"{cost:.1f} s per simulated s, {how}")
    for tol in (1e-8, 3e-9, 1e-9, 3e-10):      # DOPRI5: the first tolerance whose 1 s run reaches 1e-6
        if run(T_END, "measured", tol=tol) <= TARGET:
            break
    b = runs[-1]
    dopri = {"tol": b["tol"], "error": b["error"], "cpu_s_per_simulated_s": b["cpu_s"], "steps": b["steps"],
             "how": "measured (1 s run)" if b["error"] <= TARGET else "measured; 1e-6 NOT reached"}
    return {"runs": runs, "trapezoidal": trap, "dopri5": dopri}


def import_exudyn(log):
    """(exudyn, exudyn.itemInterface, 'exudyn X.Y, ') or (None, None, '') with a line saying why (the race then
    times flexmb alone); Exudyn's fast module (no range checks) where the CPU has it."""
    try:
        sys.exudynFast = True
        import exudyn as exu
        import exudyn.itemInterface as eii
        return exu, eii, f"exudyn {exu.__version__}, "
    except Exception as exc:
        log(f"Exudyn skipped: cannot import it ({type(exc).__name__}: {str(exc)[:100]}); pip install exudyn "
            "(or pip install -e '.[bench]'). Timing flexmb alone.")
        return None, None, ""


def log_summary(log, rows, against: str) -> None:
    """The FFRF races' closing table: per speed Exudyn's trapezoidal and DOPRI5 cost at 1e-6 and their ratios to
    flexmb (``ratio_trapezoidal``, ``ratio_dopri5``: the integration first, then what ``against`` names)."""
    log(f"\nsummary: Exudyn CPU s per simulated s at 1e-6; ratios to flexmb's integration / {against}")
    for r in rows:
        t, d, rt, rd = r["exudyn"]["trapezoidal"], r["exudyn"]["dopri5"], r["ratio_trapezoidal"], r["ratio_dopri5"]
        trap = " / ".join([f"{rt[0]:8,.0f}x"] + [f"{x:5,.1f}x" for x in rt[1:]])
        dopri = " / ".join([f"{rd[0]:6,.0f}x"] + [f"{x:4,.2f}x" for x in rd[1:]])
        log(f"  {r['rpm']:>5d} rpm: trapezoidal {t['cpu_s_per_simulated_s']:6.1f} s ({t['how'].split(' (')[0]}) "
            f"{trap};  DOPRI5 {d['cpu_s_per_simulated_s']:5.2f} s ({d['how'].split(' (')[0]}) {dopri}")


def ffrf_arguments(doc: str, argv):
    """The command line of the two FFRF races (``--quick``, ``--full``, ``--json``)."""
    import argparse
    ap = argparse.ArgumentParser(description=doc.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="2250 rpm only, trapezoidal cost at its 1e-6 step from 0.01 s")
    ap.add_argument("--full", action="store_true", help="Exudyn's 1 s trapezoidal run at the 1e-6 step at every speed")
    ap.add_argument("--json", default=None)
    return ap.parse_args(argv)


def start_race():
    """(log, BLAS limit context, exudyn or None, exudyn.itemInterface or None, the versions line) for a race."""
    import flexmb
    log = lambda s="": print(s, flush=True)  # noqa: E731
    limits = one_blas_thread()
    exu, eii, who = import_exudyn(log)
    return log, limits, exu, eii, (f"{who}flexmb {flexmb.__version__}, numpy {np.__version__}, "
                                   f"python {sys.version.split()[0]}; CPU times")


def one_blas_thread():
    """A context holding BLAS to one thread (Exudyn runs on one thread), if threadpoolctl is there."""
    with contextlib.suppress(ImportError):
        from threadpoolctl import threadpool_limits
        return threadpool_limits(1)
    return contextlib.nullcontext()
