"""flexmb against Exudyn on two multibody models, the same equations in both codes: each code's CPU cost per
simulated second at equal accuracy (1e-6, and 1e-4, of chosen outputs against a tight reference of its own model),
side by side in one run.

Run:  python benchmarks/race_exudyn_multibody.py [--quick] [--check-dopri]
                                                [--json benchmarks/results/race_exudyn_multibody.json]
Exudyn (``pip install exudyn``; the ``bench`` extra) is for this benchmark only; without it flexmb is timed alone.

Models (scenarios/ as they are; nothing under benchmarks/models is needed):
1. slider_crank.yaml, 0.1 s (0.05 s with --quick), samples every 1e-4 s: rigid crank driven at 150 rad/s, elastic rod
   (pinned-pinned modes sin(pi x/l), sin(2 pi x/l) in y on its chord frame, axially rigid), slider on the x axis,
   rod end and slider joined by a planar revolute constraint. Outputs: the slider's x and the rod's mid-point
   deflection y.1.
2. shaft_motor_runup.yaml, 1.6 s (0.4 s with --quick), samples every 2e-4 s: the seed shaft (pinned-pinned modes y.1,
   y.2, z.1, z.2, no axial mode) with a 2 g unbalance on an undriven spin joint, motor T = Ts (1 - w/w0), external
   damping ratio 0.01. Outputs: the spin speed and the mid-span lateral displacement (y.1, z.1) in shaft axes.

The same model in Exudyn. Each flexible body is an ObjectFFRFreducedOrder whose "mesh" is flexmb's own mass
quadrature of that body (``shape_set(...).mass_rule``: 180 points on the rod, 20 stations x 9 section points; 480 on
the shaft, 20 x 24, plus the unbalance as one more point) with a lumped (diagonal) mass matrix of its weights and
the mode basis flexmb's shape functions at those points (``evaluate``); Psi'K Psi is set to flexmb's k_ff (the
modes are analytic: no finite-element stiffness is involved). Exudyn's nodal-based FFRF of point masses then has
flexmb's invariants term by term (Psi'M Psi equal to 2e-16; the totals, first moments and inertia the same sums),
so both codes integrate the same equations: their tight references agree to 8e-11 (crank) and 5e-11 (shaft) of
the outputs (printed as the model difference; each code's reference error is of that order). The other bodies and joints: crank an ObjectRigidBody (node at its centre of mass) on an
ObjectJointRevoluteZ to ground, its speed a velocity-level CoordinateConstraint on its rotation coordinate; rod frame
on an ObjectJointRevoluteZ at the crank pin (MarkerNodeRigid on the frame node: the modes vanish there); slider a
mass point held in y and z; the rod end a zero-mass mesh node at (0.3, 0, 0) (modes zero) joined to the slider by an
ObjectJointSpherical constraining x and y. Initial state: flexmb's consistent one (t = 0 of its results). Shaft: the
frame node at the origin held in x, y, z and both tilts by CoordinateConstraints (implicit solvers); the motor, being
linear, is a LoadCoordinate Ts on the spin coordinate plus a CoordinateSpringDamper of damping Ts/w0 to ground (the
same torque, no Python callback); flexmb's external damping, -beta rho (S q' + w x S q) on every mass point (beta =
flexmb's body.beta), is beta m_ff on Exudyn's dampingMatrixReduced plus a forceUserFunction (Python, called at every
evaluation) for its circulatory part on the modes and its torque on the spin; Exudyn has no native item for it.

Solvers and accuracy. Error of a run: for each output max_t |u - u_ref| / max_t |u_ref| (the displacement of the
shaft as the norm of (y, z)), the larger of the two outputs; u_ref that code's own reference on the same output
times. flexmb: its default method (DOP853; printed), reference at rtol 1e-12, cost at the loosest rtol of 1e-2,
1e-3, ... that reaches each target (on the crank the loosest tried already does: an upper bound). Exudyn (the fast module, dense solver, modified Newton): TrapezoidalIndex2 and
GeneralizedAlpha (spectral radius 0.9) at fixed steps h = output step / n: the n for a target predicted from two
coarse runs (order-2 fit) and then measured; DOPRI5 (shaft only: Exudyn's explicit solvers do not hold joints, so
the closed loop of the slider crank is out of their reach) with relative tolerance tol and absolute tolerance tol x
1e-4 (m, rad, m/s, rad/s), the loosest of 1e-2, 1e-3, ... reaching each target. Exudyn writes its outputs at
step points (it has no dense output): "DOPRI5" caps the step at the output step, so that it gives every output
sample as flexmb does; "DOPRI5_long_steps" caps it at 50 output steps and is judged at its own, sparser step points
(a lenient measure, its own best case). For
DOPRI5 the shaft's frame is carried by a rigid body of 1e12 kg and 1e12 kg m^2 about y and z (0 about the spin) on
the same node instead of constraints (as benchmarks/race_exudyn.py does): with the CoordinateConstraints, which
Exudyn's explicit solver eliminates, its deflection came out wrong (printed when run: --check-dopri). Exudyn's
references: crank, TrapezoidalIndex2 at two fine steps, Richardson-extrapolated (h^2); shaft, DOPRI5 at tol 1e-12
written at every step, a cubic Hermite spline of the outputs and their rates read at the output times (DOPRI5's
samples fall on step points, not on the output times; its runs are compared to the same spline at their own sample
times). Times: CPU (process) time, one BLAS thread; flexmb's integration alone (``integrate`` on a prepared problem,
as ``simulate`` calls it) and its whole load + simulate (all outputs, energy balance) best of 3 (1 with --quick);
Exudyn's SolveDynamic best of 2 (1 with --quick) at the chosen setting. Every cost is measured over the whole span
above and divided by it; nothing is extrapolated.
"""
from __future__ import annotations

import argparse
import math
import os
import sys
import time

import numpy as np
import scipy.sparse as sp

sys.path.insert(0, os.path.dirname(__file__))
from exudyn_ffrf import rel_err, start_race  # noqa: E402
from timing import write_json  # noqa: E402

import flexmb  # noqa: E402
from flexmb.run.engine import output_times, preflight  # noqa: E402
from flexmb.shapes import shape_set  # noqa: E402
from flexmb.solve.integrate import integrate  # noqa: E402

SCEN = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "scenarios")
TARGETS = (1e-6, 1e-4)
RTOL_REF, RTOLS = 1e-12, (1e-2, 1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10, 1e-11)
TOLS = RTOLS                                  # Exudyn DOPRI5: relative tolerances (absolute: x ATOL_SCALE)
DOPRI5_MAX_STEPS = {"DOPRI5": 1, "DOPRI5_long_steps": 50}   # x the output step: DOPRI5's largest step
ATOL_SCALE = 1e-4
GA_RHO = 0.9


def best_cpu(f, repeats):
    best, out = float("inf"), None
    for _ in range(repeats):
        c0 = time.process_time()
        out = f()
        best = min(best, time.process_time() - c0)
    return best, out


def error(u, ref):
    """{output: max_t |u - ref| / max_t |ref|} and the largest; outputs (n,) or (n, 2)."""
    e = {}
    for k in ref:
        a, b = np.asarray(u[k], float), np.asarray(ref[k], float)
        a, b = (a[:, None, None], b[:, None, None]) if a.ndim == 1 else (a[:, None, :], b[:, None, :])
        e[k] = rel_err(a, b)
    return max(e.values()), e


# ---------------------------------------------------------------- the two cases, flexmb's side
class Case:
    name: str
    scen: str
    dt: float

    def __init__(self, t_end):
        self.t_end = t_end
        self.ov = {"solver.t_end": f"{t_end} s", "solver.output_step": f"{self.dt} s"}

    def load(self, rtol):
        return flexmb.load(os.path.join(SCEN, self.scen), overrides={**self.ov, "solver.rtol": rtol})


class Crank(Case):
    name, scen, dt, outputs = "slider_crank", "slider_crank.yaml", 1e-4, ("slider_x", "rod_mid_y")

    @staticmethod
    def outputs_of(res):
        return {"slider_x": res.joints["slide"].q[:, 0], "rod_mid_y": res.points["rod_middle"].displacement[:, 1]}


class Shaft(Case):
    name, scen, dt, outputs = "shaft_motor_runup", "shaft_motor_runup.yaml", 2e-4, ("spin_speed", "mid_span_yz")

    @staticmethod
    def outputs_of(res):
        return {"spin_speed": res.joints["spin"].v[:, 0], "mid_span_yz": res.points["mid_span"].displacement[:, 1:]}


def race_flexmb(case, repeats, log):
    """Reference, the rtol search and the costs at each target."""
    sc = case.load(RTOL_REF)
    res = flexmb.simulate(sc)
    ref = case.outputs_of(res)
    runs, found = [], {}
    for rtol in RTOLS:
        r = flexmb.simulate(case.load(rtol))
        e, each = error(case.outputs_of(r), ref)
        runs.append({"rtol": rtol, "error": e, "errors": each, "steps": r.steps, "rhs_evaluations": r.rhs_evaluations})
        log(f"    flexmb rtol {rtol:.0e}: {r.steps:6d} steps, {r.rhs_evaluations:7d} evaluations, error {e:.2e} "
            f"({', '.join(f'{k} {v:.1e}' for k, v in each.items())})")
        for tg in TARGETS:
            if tg not in found and e <= tg:
                found[tg] = runs[-1]
        if all(tg in found for tg in TARGETS):
            break
    out = {"method": res.extra["method"], "reference_rtol": RTOL_REF, "reference_steps": res.steps, "runs": runs}
    for tg in TARGETS:
        if tg not in found:
            out[str(tg)] = {"reached": False}
            continue
        rtol = found[tg]["rtol"]
        scn = case.load(rtol)
        _, _, _, problem, method, _ = preflight(scn)
        t_out = output_times(scn.solver.t_end, scn.solver.output_step)
        sv = scn.solver
        t_int, _ = best_cpu(lambda: integrate(problem, t_out, method=method, rtol=sv.rtol, atol=sv.atol,
                                              step=sv.step, rho_inf=sv.rho_inf), repeats)
        t_sim, _ = best_cpu(lambda: flexmb.simulate(case.load(rtol)), repeats)
        out[str(tg)] = {"reached": True, "rtol": rtol, "error": found[tg]["error"], "steps": found[tg]["steps"],
                        "integration_s_per_s": t_int / case.t_end, "simulate_s_per_s": t_sim / case.t_end}
        log(f"    flexmb at {tg:g}: rtol {rtol:.0e} (error {found[tg]['error']:.2e}), integration {t_int:.3f} s, "
            f"load + simulate {t_sim:.3f} s over {case.t_end:g} s")
    return out, res, ref


# ---------------------------------------------------------------- Exudyn: the same bodies
def lumped_ffrf(body_spec, extra_points=(), extra_masses=()):
    """Nodes, lumped masses and modes of a flexmb flexible body's mass quadrature (+ extra points: point masses, or
    zero-mass marker nodes), and its k_ff: the inputs of an Exudyn ObjectFFRFreducedOrder of the same invariants."""
    sh = shape_set(body_spec)
    pts, mw, S = sh.mass_rule(body_spec.material.density)
    if len(extra_points):
        at = np.asarray(extra_points, float)
        pts, mw = np.vstack([pts, at]), np.r_[mw, np.asarray(extra_masses, float)]
        S = np.concatenate([S, sh.evaluate(at)])
    return pts, mw, S, np.asarray(sh.stiffness(), float)


def exudyn_body(X, mw, S, k_ff):
    from exudyn.FEM import FEMinterface, ObjectFFRFreducedOrderInterface
    n = 3 * len(X)
    fem = FEMinterface()
    fem.nodes = {"Position": np.asarray(X, float)}
    fem.massMatrix = sp.diags(np.repeat(mw, 3)).tocsr()
    fem.stiffnessMatrix = sp.csr_matrix((n, n))            # replaced by k_ff below (analytic modes)
    fem.modeBasis = {"matrix": S.reshape(n, -1), "type": "NormalModes"}
    cms = ObjectFFRFreducedOrderInterface(fem, rigidBodyNodeType="NodeType.RotationRxyz", roundMassMatrix=0,
                                          roundStiffnessMatrix=0)
    cms.stiffnessMatrixReduced = k_ff.copy()
    return cms


def solve(exu, mbs, dt, t_end, solver, n_sub=None, tol=None, write_every_step=False, max_step=1):
    ss = exu.SimulationSettings()
    ti = ss.timeIntegration
    ti.endTime, ti.verboseMode = t_end, 0
    if tol is None:
        ti.numberOfSteps = int(round(t_end / dt)) * n_sub
    else:                                      # DOPRI5: numberOfSteps sets its largest step
        ti.numberOfSteps = max(1, int(round(t_end / (dt * max_step))))
    ti.newton.useModifiedNewton = True
    if solver == "GeneralizedAlpha":
        ti.generalizedAlpha.spectralRadius = GA_RHO
    if tol is not None:
        ti.relativeTolerance, ti.absoluteTolerance, ti.minimumStepSize = tol, tol * ATOL_SCALE, 1e-14
    ss.solution.file.write = False
    ss.solution.sensors.writePeriod = 0.0 if write_every_step else dt
    ss.linearSolver.solverType = exu.LinearSolverType.EXUdense
    c0 = time.process_time()
    mbs.SolveDynamic(ss, solverType=getattr(exu.DynamicSolverType, solver))
    return time.process_time() - c0, int(mbs.sys["dynamicSolver"].it.currentStepIndex) - 1


def crank_exudyn(exu, eii, sc, res):
    """A builder: (mbs, read) for one run; read() -> (t, outputs)."""
    X, mw, S, k_ff = lumped_ffrf(sc.bodies["rod"], [[0.30, 0.0, 0.0]], [0.0])
    S[-1] = 0.0                                            # the rod end: sin(pi), sin(2 pi) to round-off
    cms = exudyn_body(X, mw, S, k_ff)
    crank, slider = sc.bodies["crank"], sc.bodies["slider"]
    om = float(res.joints["crank_pivot"].v[0, 0])          # the driven crank speed, 150 rad/s
    l1 = float(sc.joints["crank_pin"].at[0])
    com = float(crank.inertia.com[0])
    w2 = om + float(res.joints["crank_pin"].v[0, 0])
    x30, v30 = float(res.joints["slide"].q[0, 0]), float(res.joints["slide"].v[0, 0])
    q0, qd0 = res["rod"].q_f[0], res["rod"].q_f_dot[0]
    s_mid = shape_set(sc.bodies["rod"]).evaluate(np.array([[0.15, 0.0, 0.0]]))[0, 1]   # rod_middle's y per mode

    def build():
        SC = exu.SystemContainer()
        mbs = SC.AddSystem()
        ground = mbs.AddObject(eii.ObjectGround())
        mgc = mbs.AddMarker(eii.MarkerNodeCoordinate(nodeNumber=mbs.AddNode(eii.NodePointGround()), coordinate=0))
        mgr = mbs.AddMarker(eii.MarkerBodyRigid(bodyNumber=ground, localPosition=[0, 0, 0]))
        nC = mbs.AddNode(eii.NodeRigidBodyRxyz(referenceCoordinates=[com, 0, 0, 0, 0, 0],
                                              initialVelocities=[0, com * om, 0, 0, 0, om]))
        ci, J = crank.inertia, np.asarray(crank.inertia.inertia, float)
        oC = mbs.AddObject(eii.ObjectRigidBody(nodeNumber=nC, mass=float(ci.mass), inertia=[
            J[0, 0], J[1, 1], J[2, 2], J[1, 2], J[0, 2], J[0, 1]]))
        mC0 = mbs.AddMarker(eii.MarkerBodyRigid(bodyNumber=oC, localPosition=[-com, 0, 0]))
        mC1 = mbs.AddMarker(eii.MarkerBodyRigid(bodyNumber=oC, localPosition=[l1 - com, 0, 0]))
        mbs.AddObject(eii.ObjectJointRevoluteZ(markerNumbers=[mgr, mC0]))
        mbs.AddObject(eii.CoordinateConstraint(markerNumbers=[mgc, mbs.AddMarker(eii.MarkerNodeCoordinate(
            nodeNumber=nC, coordinate=5))], velocityLevel=True, offset=om))
        o = cms.AddObjectFFRFreducedOrder(mbs, positionRef=[l1, 0, 0], initialVelocity=[0, l1 * om, 0],
                                          initialAngularVelocity=[0, 0, w2])
        mbs.SetNodeParameter(o["nGenericODE2"], "initialCoordinates", [float(v) for v in q0])
        mbs.SetNodeParameter(o["nGenericODE2"], "initialCoordinates_t", [float(v) for v in qd0])
        mR = mbs.AddMarker(eii.MarkerNodeRigid(nodeNumber=o["nRigidBody"]))
        mbs.AddObject(eii.ObjectJointRevoluteZ(markerNumbers=[mC1, mR]))
        mEnd = mbs.AddMarker(eii.MarkerSuperElementPosition(bodyNumber=o["oFFRFreducedOrder"],
                                                            meshNodeNumbers=[len(X) - 1], weightingFactors=[1.0]))
        nS = mbs.AddNode(eii.NodePoint(referenceCoordinates=[x30, 0, 0], initialVelocities=[v30, 0, 0]))
        mbs.AddObject(eii.ObjectMassPoint(nodeNumber=nS, mass=float(slider.inertia.mass)))
        for c in (1, 2):
            mbs.AddObject(eii.CoordinateConstraint(markerNumbers=[mgc, mbs.AddMarker(eii.MarkerNodeCoordinate(
                nodeNumber=nS, coordinate=c))]))
        mbs.AddObject(eii.ObjectJointSpherical(markerNumbers=[mEnd, mbs.AddMarker(eii.MarkerNodePosition(
            nodeNumber=nS))], constrainedAxes=[1, 1, 0]))
        s1 = mbs.AddSensor(eii.SensorNode(nodeNumber=nS, storeInternal=True,
                                          outputVariableType=exu.OutputVariableType.Position))
        s2 = mbs.AddSensor(eii.SensorNode(nodeNumber=o["nGenericODE2"], storeInternal=True,
                                          outputVariableType=exu.OutputVariableType.Coordinates))
        mbs.Assemble()

        def read():
            d1, d2 = mbs.GetSensorStoredData(s1), mbs.GetSensorStoredData(s2)
            return d1[:, 0], {"slider_x": d1[:, 1], "rod_mid_y": d2[:, 1:] @ s_mid}
        return mbs, read
    return build


def shaft_exudyn(exu, eii, sc, model):
    spec = sc.bodies["shaft"]
    pm = spec.point_masses
    X, mw, S, k_ff = lumped_ffrf(spec, [p.position for p in pm], [p.mass for p in pm])
    cms = exudyn_body(X, mw, S, k_ff)
    dyn = model.bodies[0].dyn
    beta, nm = float(dyn.beta), S.shape[2]
    motor = model.elements[0].obj
    Ts, w0 = float(motor.Ts), float(motor.w0)
    s_mid = shape_set(spec).evaluate(np.array([[0.5, 0.0, 0.0]]))[0]             # (3, n_f): mid-span per mode
    # the external damping force -beta m_i (S_i q' + w x S_i q) on every point, w = (w, 0, 0), S_i = rows (0, A, B):
    # its torque about x, sum m_i (u_i x v_i)_x with u_i = X_i + S_i q, and its generalized force on the modes
    A, B = S[:, 1, :], S[:, 2, :]
    mA, mB = mw[:, None] * A, mw[:, None] * B
    c_v = (mw * X[:, 1]) @ B - (mw * X[:, 2]) @ A          # t_x = c_v.q' + w c_q.q + q'P_v q' + w q'P_q q
    c_q = (mw * X[:, 1]) @ A + (mw * X[:, 2]) @ B
    P_v, P_q = A.T @ mB - B.T @ mA, A.T @ mA + B.T @ mB
    G_x = B.T @ mA - A.T @ mB                              # modal: -beta (m_ff q' + w G_x q)
    check = float(np.abs(G_x - dyn.G[0]).max() / np.abs(dyn.G[0]).max())

    def damping(mbs, t, item, q, q_t):
        q, qt = np.asarray(q), np.asarray(q_t)
        w, qf, qd = qt[3], q[6:], qt[6:]
        f = np.zeros(6 + nm)
        f[3] = -beta * (c_v @ qd + w * (c_q @ qf) + qf @ P_v @ qd + w * (qf @ P_q @ qf))
        f[6:] = -beta * w * (G_x @ qf)
        return f

    def build(heavy=False, constrained_explicit=False, every_step=False):
        SC = exu.SystemContainer()
        mbs = SC.AddSystem()
        mg = mbs.AddMarker(eii.MarkerNodeCoordinate(nodeNumber=mbs.AddNode(eii.NodePointGround()), coordinate=0))
        o = cms.AddObjectFFRFreducedOrderWithUserFunctions(exu, mbs, UFforce=damping, massProportionalDamping=beta)
        nR = o["nRigidBody"]
        if heavy and not constrained_explicit:             # DOPRI5: the frame's translations and tilts on 1e12
            mbs.AddObject(eii.ObjectRigidBody(nodeNumber=nR, mass=1e12, inertia=[0, 1e12, 1e12, 0, 0, 0]))
        else:
            for c in (0, 1, 2, 4, 5):
                mbs.AddObject(eii.CoordinateConstraint(markerNumbers=[mg, mbs.AddMarker(eii.MarkerNodeCoordinate(
                    nodeNumber=nR, coordinate=c))]))
        mspin = mbs.AddMarker(eii.MarkerNodeCoordinate(nodeNumber=nR, coordinate=3))
        mbs.AddObject(eii.CoordinateSpringDamper(markerNumbers=[mg, mspin], stiffness=0.0, damping=Ts / w0))
        mbs.AddLoad(eii.LoadCoordinate(markerNumber=mspin, load=Ts))
        sens = [mbs.AddSensor(eii.SensorNode(nodeNumber=n, storeInternal=True, outputVariableType=v))
                for n, v in ((nR, exu.OutputVariableType.Coordinates_t), (nR, exu.OutputVariableType.Coordinates_tt),
                             (o["nGenericODE2"], exu.OutputVariableType.Coordinates),
                             (o["nGenericODE2"], exu.OutputVariableType.Coordinates_t))]
        mbs.Assemble()

        def read(rates=False):
            v, a, q, qd = (mbs.GetSensorStoredData(s) for s in sens)
            u = {"spin_speed": v[:, 4], "mid_span_yz": q[:, 1:] @ s_mid[1:].T}
            if rates:
                return v[:, 0], u, {"spin_speed": a[:, 4], "mid_span_yz": qd[:, 1:] @ s_mid[1:].T}
            return v[:, 0], u
        return mbs, read
    return build, {"beta": beta, "G_x_vs_flexmb": check}


def spline(t, u, du):
    """Cubic Hermite splines of the outputs (values and rates at the step points)."""
    from scipy.interpolate import CubicHermiteSpline
    keep = np.r_[True, np.diff(t) > 0]
    return {k: CubicHermiteSpline(t[keep], u[k][keep], du[k][keep], axis=0) for k in u}


def fixed_step_search(run, solver, n0, ref_at, t_end, repeats, log):
    """Two coarse runs, the order-2 prediction of n for each target, then the run at that n (measured, best of
    ``repeats``). run(solver, n) -> (cpu, steps, t, outputs)."""
    runs = []

    def go(n, what, reps=1):
        best = None
        for _ in range(reps):
            cpu, steps, t, u = run(solver, n)
            best = cpu if best is None else min(best, cpu)
        e, each = error(u, ref_at(t))
        runs.append({"n_sub": n, "steps": steps, "cpu_s": best, "us_per_step": best / steps * 1e6, "error": e,
                     "errors": each, "what": what})
        log(f"    {solver:18s} n = {n:4d} {steps:8d} steps {best:8.2f} s CPU {best / steps * 1e6:6.1f} us/step  "
            f"error {e:.2e}  ({what})")
        return e
    e1, e2 = go(n0, "coarse"), go(2 * n0, "coarse")
    order = math.log(e1 / e2, 2)
    out = {"order": order, "runs": runs}
    for tg in TARGETS:
        n = max(1, math.ceil(2 * n0 * math.sqrt(e2 / tg) * 1.02))
        hit = next((r for r in runs if r["n_sub"] == n), None)
        if hit is None or repeats > 1:
            go(n, f"at the step predicted for {tg:g}", repeats)
            hit = runs[-1]
        while hit["error"] > tg:                          # the fit was optimistic: 20 % finer until it holds
            n = math.ceil(n * 1.2)
            go(n, f"refined for {tg:g}", repeats)
            hit = runs[-1]
        out[str(tg)] = {"n_sub": hit["n_sub"], "error": hit["error"], "steps": hit["steps"],
                        "cpu_s_per_simulated_s": hit["cpu_s"] / t_end}
    log(f"    {solver}: observed order {order:.2f}")
    return out


def dopri_search(run, ref_at, t_end, repeats, log):
    runs, out = [], {}
    for tol in TOLS:
        cpu, steps, t, u = run(tol)
        e, each = error(u, ref_at(t))
        runs.append({"tol": tol, "steps": steps, "cpu_s": cpu, "error": e, "errors": each})
        log(f"    DOPRI5 tol {tol:.0e} {steps:8d} steps {cpu:8.2f} s CPU {cpu / steps * 1e6:6.1f} us/step  error {e:.2e}")
        for tg in TARGETS:
            if str(tg) not in out and e <= tg:
                for _ in range(repeats - 1):
                    cpu = min(cpu, run(tol)[0])
                out[str(tg)] = {"tol": tol, "error": e, "steps": steps, "cpu_s_per_simulated_s": cpu / t_end}
        if all(str(tg) in out for tg in TARGETS):
            break
    out["runs"] = runs
    return out


def race_crank_exudyn(exu, eii, case, res, flex_ref, quick, repeats, log):
    sc = case.load(RTOL_REF)
    build = crank_exudyn(exu, eii, sc, res)

    def run(solver, n):
        mbs, read = build()
        cpu, steps = solve(exu, mbs, case.dt, case.t_end, solver, n_sub=n)
        t, u = read()
        return cpu, steps, t, u
    n_ref = 40 if quick else 80                             # Richardson on h and h/2: O(h^4)
    c0 = time.process_time()
    _, _, t1, u1 = run("TrapezoidalIndex2", n_ref)
    _, _, t2, u2 = run("TrapezoidalIndex2", 2 * n_ref)
    ref = {k: (4 * u2[k] - u1[k]) / 3 for k in u1}
    e_rich, _ = error(u2, ref)
    log(f"    Exudyn reference: TrapezoidalIndex2 at h = dt/{n_ref} and dt/{2 * n_ref}, Richardson-extrapolated "
        f"({time.process_time() - c0:.1f} s; the finer run differs from it by {e_rich:.1e})")
    ref_at = lambda t: ref                                  # noqa: E731  (fixed steps: the same output times)
    out = {"reference": f"TrapezoidalIndex2 h = dt/{n_ref}, dt/{2 * n_ref}, Richardson",
           "reference_finer_run_error": e_rich}
    for solver in ("TrapezoidalIndex2", "GeneralizedAlpha"):
        out[solver] = fixed_step_search(run, solver, 10, ref_at, case.t_end, repeats, log)
    out["model_difference"], out["model_difference_each"] = error(ref, flex_ref)
    return out


def race_shaft_exudyn(exu, eii, case, res, flex_ref, quick, repeats, check_dopri, log):
    sc = case.load(RTOL_REF)
    model = preflight(sc)[0]
    build, info = shaft_exudyn(exu, eii, sc, model)
    log(f"    external damping beta = {info['beta']:.6g} 1/s (flexmb's); this script's G_x against flexmb's "
        f"{info['G_x_vs_flexmb']:.1e}")
    c0 = time.process_time()
    mbs, read = build(heavy=True, every_step=True)
    _, steps_ref = solve(exu, mbs, case.dt, case.t_end, "DOPRI5", tol=1e-12, write_every_step=True)
    t, u, du = read(rates=True)
    sp_ref = spline(t, u, du)
    ref_at = lambda tt: {k: s(tt) for k, s in sp_ref.items()}  # noqa: E731
    t_grid = output_times(case.t_end, case.dt)
    ref = ref_at(t_grid)
    log(f"    Exudyn reference: DOPRI5 tol 1e-12, {steps_ref} steps ({time.process_time() - c0:.1f} s), spline")
    out = {"reference": "DOPRI5 tol 1e-12 (frame on a 1e12 body), Hermite spline", "reference_steps": steps_ref,
           "dopri5_max_steps_x_output_step": DOPRI5_MAX_STEPS}

    def run(solver, n):
        mbs, read = build()
        cpu, steps = solve(exu, mbs, case.dt, case.t_end, solver, n_sub=n)
        t, u = read()
        return cpu, steps, t, u

    for key, factor in DOPRI5_MAX_STEPS.items():
        def run_dopri(tol, factor=factor):
            mbs, read = build(heavy=True)
            cpu, steps = solve(exu, mbs, case.dt, case.t_end, "DOPRI5", tol=tol, max_step=factor)
            t, u = read()
            return cpu, steps, t, u
        log(f"    {key}: largest step {factor} output step(s)")
        out[key] = dopri_search(run_dopri, ref_at, case.t_end, repeats, log)
    out["TrapezoidalIndex2"] = fixed_step_search(run, "TrapezoidalIndex2", 4, ref_at, case.t_end, repeats, log)
    if not quick:
        out["GeneralizedAlpha"] = fixed_step_search(run, "GeneralizedAlpha", 4, ref_at, case.t_end, repeats, log)
    if check_dopri:
        mbs, read = build(heavy=True, constrained_explicit=True)
        solve(exu, mbs, case.dt, case.t_end, "DOPRI5", tol=1e-9)
        tt, uu = read()
        e, each = error(uu, ref_at(tt))
        out["dopri5_with_coordinate_constraints_error"] = e
        log(f"    DOPRI5 tol 1e-9 with the frame held by CoordinateConstraints instead: error {e:.2e} ({each})")
    out["model_difference"], out["model_difference_each"] = error(ref, flex_ref)
    return out


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="0.05 s of the crank, 0.4 s of the run-up, one repeat")
    ap.add_argument("--check-dopri", action="store_true",
                    help="also run Exudyn's DOPRI5 with the shaft frame held by CoordinateConstraints")
    ap.add_argument("--json", default=None)
    args = ap.parse_args(argv)
    log, limits, exu, eii, versions = start_race()
    log(versions)
    reps_f, reps_x = (1, 1) if args.quick else (3, 2)
    cases = [Crank(0.05 if args.quick else 0.1), Shaft(0.4 if args.quick else 1.6)]
    rows = []
    with limits:
        for case in cases:
            log(f"\n{case.name}: {case.t_end:g} s, samples every {case.dt:g} s; error = max over "
                f"{' and '.join(case.outputs)} of max_t |u - u_ref| / max_t |u_ref|")
            f, res, flex_ref = race_flexmb(case, reps_f, log)
            row = {"case": case.name, "t_end_s": case.t_end, "output_step_s": case.dt, "flexmb": f}
            if exu is not None:
                log("  Exudyn:")
                if isinstance(case, Crank):
                    x = race_crank_exudyn(exu, eii, case, res, flex_ref, args.quick, reps_x, log)
                else:
                    x = race_shaft_exudyn(exu, eii, case, res, flex_ref, args.quick, reps_x, args.check_dopri, log)
                row["exudyn"] = x
                log(f"  models: the two references differ by {x['model_difference']:.1e} "
                    f"({', '.join(f'{k} {v:.1e}' for k, v in x['model_difference_each'].items())})")
            rows.append(row)
    log("\nsummary: CPU s per simulated s at equal accuracy (each code against its own reference); ratio = "
        "Exudyn / flexmb's integration, / flexmb's whole load + simulate")
    for row in rows:
        f = row["flexmb"]
        for tg in TARGETS:
            ft = f[str(tg)]
            if not ft["reached"]:
                log(f"  {row['case']:18s} {tg:g}: flexmb did not reach it")
                continue
            log(f"  {row['case']:18s} {tg:g}: flexmb ({f['method']}, rtol {ft['rtol']:.0e}) integration "
                f"{ft['integration_s_per_s']:8.3f}  simulate {ft['simulate_s_per_s']:8.3f}")
            for solver, x in row.get("exudyn", {}).items():
                if not isinstance(x, dict) or str(tg) not in x:
                    continue
                c = x[str(tg)]["cpu_s_per_simulated_s"]
                how = f"tol {x[str(tg)]['tol']:.0e}" if "tol" in x[str(tg)] else f"h = dt/{x[str(tg)]['n_sub']}"
                ratio = [c / ft["integration_s_per_s"], c / ft["simulate_s_per_s"]]
                x[str(tg)]["ratio_to_flexmb"] = ratio
                log(f"  {'':18s} {'':5s} Exudyn {solver:18s} ({how:12s}) {c:8.3f}  ratio {ratio[0]:6.2f} / "
                    f"{ratio[1]:6.2f}")
    write_json(args.json, rows)


if __name__ == "__main__":
    main()
