"""Know the cost before paying it: memory, time scale and wall time of a run, estimated before it starts.

- ``memory_estimate(scenario)`` (before the model is built, from the file alone): the peak memory of a
  ``flexmb run`` process: the interpreter with its libraries (``BASE_BYTES``), each flexible body's set-up
  (its shape matrices at the quadrature points and the invariants, which grow with n_f²), the output
  histories (samples × values per sample × the ``COPIES`` a run keeps: the integrator's array, the measured
  outputs, the results, the HDF5 writer's buffers) and the animation's keyframes (the deformed surface of
  every flexible body at every keyframe, ``ANIMATION_COPIES`` arrays of it while the page is built);
  ``check_memory`` refuses (``ModelError``, exit 2) a run that needs more than ``MEMORY_FRACTION`` of the
  memory available, saying how much and what to change. ``memory_estimate(scenario, drawn=...)`` refines the
  animation's share once the bodies' surfaces are known.
- ``fastest_time_scale(model, problem)``: the largest |eigenvalue| of the model linearised at t = 0 (the
  Jacobian of the first-order right-hand side: mass, every stiffness and damping - force elements, the
  bodies' elastic coordinates, the motion of their frames; constraints enter through their Lagrange
  multipliers, they have no penalty stiffness) and what sets it: the force element or the body whose
  stiffness and damping carry the most of that eigenvector's energy. An explicit method's step is at most
  ``DOP853_STABILITY`` / |λ|.
- ``work_estimate(model, problem, scenario)`` (after the model, before the integration): the whole run's wall
  time in parts - start-up, the build (measured), the integration (the steps from a short probe of the very
  integrator the run uses, ``PROBE_STEPS`` steps, which sees both the stability limit and the accuracy the
  tolerances ask for; its cost per step from the same probe) and the outputs (the measurements probed on a
  few samples, the results file, the animation and the plots from a cost model in units of this machine's
  speed, ``machine_speed``). ``check_work`` refuses a run whose estimate exceeds the wall-time limit
  (``solver.max_wall_time``, default ``MAX_WALL_S``) naming what sets its time scale and what to change, and
  one whose fastest motion turns through more radians than double precision can follow (``MAX_PHASE``);
  the caller warns above ``WARN_S`` and shows the estimate beside the progress bar.

Costs are measured in processor time of this thread over many repetitions (a single wall-clock timing of a
few microseconds is noise on a loaded machine) and turned into wall time by the contention measured at the
same time (``contention``); the step count does not depend on timing at all: two estimates of one run agree.
A probe that reaches the end of the run (a short run) is the run: ``simulate`` takes its result
(``WorkEstimate.completed``) instead of integrating again.
"""
from __future__ import annotations

import dataclasses
import math
import os
import time
from dataclasses import dataclass, field

import numpy as np

from ..errors import ModelError

MEMORY_FRACTION = 0.8
"""Refuse a run that needs more than this share of the available memory."""
COPIES = 4
"""Copies of the output histories a run holds at once (integrator array, measured outputs, results, the
HDF5 writer's buffers)."""
BASE_BYTES = 175 * 2**20
"""Resident memory of a ``flexmb run`` process before it holds any result: Python, numpy, scipy, Pinocchio,
h5py and flexmb itself (measured: 165-185 MB after the build of the shipped scenarios' small models)."""
ANIMATION_COPIES = 2.25
"""Arrays of (keyframes × surface vertices × 3) doubles alive at once while the animation is built (the
deformed vertices and their squares; measured 2.2 on shaft_base: 144 MB for 1668 frames of 1610 vertices)."""
REDUCED_COPIES = 2.25
"""More of them for a body with more elastic coordinates than the animation's morph targets (its displacement
history and the error of its dominant shapes, ``flexmb.viz.scene._reduce``)."""
DOP853_STABILITY = 6.0
"""|h λ| DOP853 stays stable for: its stability region reaches 5.96 on the imaginary axis and 6.4-6.8 in
every other direction of the left half-plane (computed from its Butcher tableau)."""
EVALS_PER_STEP = 12
"""Right-hand sides per DOP853 step (12 stages; dense output adds 3 per output step)."""
WARN_S = 600.0
"""Warn when the estimated run exceeds this (s)."""
MAX_WALL_S = 3600.0
"""Refuse a run estimated to take longer than this wall time (s) unless ``solver.max_wall_time`` raises it."""
MAX_PHASE = 1e14
"""Refuse a run whose fastest motion turns through more radians than this: at ω t ~ 1e14 double precision
keeps no digit of its phase, whatever the method (exact propagation included)."""
PROBE_STEPS = 40
"""Steps of the integration probe (the step count it extrapolates comes from its second half, after the
step-size controller has found its step)."""
PROBE_MIN_STEPS = 8
"""Steps the probe takes whatever they cost (fewer tell nothing of the controller's step)."""
PROBE_CPU_S = 1.0
"""The probe stops after this much processor time once it has ``PROBE_MIN_STEPS`` steps (s): only models whose
steps cost 25 ms or more reach it (the shipped ones take 0.3-8 ms), so that the probe, and the step count it
gives, do not depend on the machine's load."""
JACOBIAN_S = 0.5
"""Processor time (s) the central-difference Jacobian (two right-hand sides per state component) may take; a
model whose Jacobian would take longer is linearised from its mass, stiffness and damping matrices instead
(``_structural_eigenpair``: without the frames' motion)."""

# The cost model of what a run does besides integrating and measuring: processor seconds of one thread on
# the calibration machine (2 cores), fitted to the shipped scenarios (the animation within 1.6x of each, the
# plots within 1.25x); ``machine_speed`` scales them to the machine the estimate runs on.
START_S = 0.8
"""Interpreter start-up and the imports of ``flexmb run`` before the estimate (1.0-1.1 processor s measured, of
which scipy.integrate, 0.26 s, is imported within the estimate and counted there)."""
SAVE_S, SAVE_S_PER_BYTE = 0.05, 1.0 / 150e6
"""``results.h5``: a fixed part and 150 MB/s (0.04-0.08 s measured on the shipped scenarios)."""
ANIMATION_S, ANIMATION_S_PER_NODE_FRAME = 0.005, 1.5e-5
ANIMATION_S_PER_VERTEX_FRAME, ANIMATION_S_PER_VERTEX_FRAME_COORDINATE = 5.4e-9, 1.16e-8
"""``animation.html``: a fixed part, each moving node (bodies, joints, element and constraint anchors, points)
per keyframe, and the deformed surfaces per vertex and keyframe, plus per vertex, keyframe and elastic
coordinate (the shapes' product with the coordinates, the reduction to the dominant shapes)."""
PLOTS_S_PER_FIGURE, PLOTS_S_PER_PANEL, PLOTS_S_PER_PANEL_SAMPLE = 0.09, 0.07, 1.3e-6
"""``plots/*.png``, drawn by the plot worker while the animation is written: per figure, per panel (an axes:
one coordinate, joint, point, energy plot) and per plotted sample of a panel."""
REFERENCE_S = 0.66e-3
"""Least processor time of ``_reference_work`` on the calibration machine (s; its median there was 0.68 ms)."""


def available_memory() -> int:
    """Bytes of memory available (Linux: MemAvailable; else the physical memory)."""
    try:
        with open("/proc/meminfo") as f:
            for line in f:
                if line.startswith("MemAvailable:"):
                    return int(line.split()[1]) * 1024
    except OSError:
        pass
    try:
        return int(os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES"))
    except (ValueError, OSError, AttributeError):
        return 8 << 30


def _gb(n: float) -> str:
    return f"{n / 2**30:.3g} GB" if n >= 2**30 else f"{n / 2**20:.3g} MB"


# -------------------------------------------------------------------------------------------- memory
def _body_setup_bytes(spec) -> tuple[float, int]:
    """(bytes, n_f) of one flexible body's set-up from its description, from its shape set's own size
    estimate (n_f and quadrature points; a shape set without one counts 0): S at the points (and a weighted
    copy), the shape tables, H (9 n²) twice, Z and Zm (32 n²), the flat invariants of the full equations
    (21 n²), Γ (15 n²) and its work fields."""
    shapes = getattr(spec, "shapes", None)
    if shapes is None:
        return 0.0, 0
    from ..shapes import SHAPES
    cls = SHAPES[shapes.type_name]
    size = getattr(cls, "size_estimate", None)
    if size is None:
        return 0.0, 0
    n_f, n_p = size(shapes, spec.geometry)
    build = getattr(cls, "build_bytes", None)
    extra = float(build(shapes)) if build is not None else 0.0
    return 8.0 * (3 * n_p * n_f * 3 + 80.0 * n_f * n_f + 15 * n_p * 3) + extra, n_f


SOLID_SURFACE_VERTICES = 32.0
"""Drawn vertices of a meshed solid per (mesh vertices)^(2/3): its boundary facets, three vertices each
(measured 25 on the solid cantilever, 40 on the solid shaft)."""


def _drawn_vertices(spec) -> int:
    """Vertices of a flexible body's drawing, from its description (the animation deforms them all)."""
    if spec.shapes is None or not spec.n_f:
        return 0
    mesh = getattr(spec.shapes, "mesh", None)
    if mesh is not None and getattr(mesh, "vertices", 0):
        return int(SOLID_SURFACE_VERTICES * float(mesh.vertices) ** (2.0 / 3.0))
    try:
        from ..results.surface import body_mesh
        return int(body_mesh(spec).n_vertices)
    except Exception:                                # noqa: BLE001 - an estimate: a tube of the default size
        from ..results.surface import N_ALONG, N_AROUND
        return (N_ALONG + 1) * (N_AROUND + 1) + 2 * (N_AROUND + 1)


def keyframes(scenario, samples: int) -> tuple[float, int, int]:
    """(estimate, least, most) keyframes of the animation: between the samples (or ``MAX_FRAMES``) and the
    frames the fastest spin known before the run alone asks for (drivers' speeds, motors' no-load speeds,
    undriven joints' initial rates: the slow motion plays the fastest motion at ``SCREEN_FREQUENCY``, and a
    faster elastic motion, only known after the run, slows it down more); the estimate is their geometric mean,
    within the square root of their ratio of either."""
    from ..viz.playback import KEYFRAMES_PER_SECOND, MAX_FRAMES, SCREEN_FREQUENCY, nice_ceil
    sv = scenario.solver
    most = max(1, min(samples, MAX_FRAMES))
    spin = 0.0
    for d in scenario.drivers.values():
        p = d.params
        for k in ("speed", "final_speed"):
            if k in p:
                spin = max(spin, abs(float(p[k])))
    for f in scenario.forces.values():                 # a motor drives its joint up to about its no-load speed
        if f.params.get("no_load_speed") is not None:
            spin = max(spin, abs(float(f.params["no_load_speed"])))
    for name, ini in (getattr(scenario, "initial_joints", None) or {}).items():   # undriven joints' initial rates
        w = getattr(ini, "angular_velocity", None)
        if w is not None:
            spin = max(spin, float(np.linalg.norm(w)))
        elif getattr(scenario.joints.get(name), "type", None) is not None and \
                str(scenario.joints[name].type).endswith("revolute"):
            spin = max(spin, abs(float(getattr(ini, "v", 0.0))))
    f = spin / (2 * math.pi)
    slow = nice_ceil(f / SCREEN_FREQUENCY) if f > SCREEN_FREQUENCY else 1.0
    least = max(1, min(most, int(sv.t_end * KEYFRAMES_PER_SECOND * slow) + 1))
    return math.sqrt(least * most), least, most


@dataclass
class MemoryEstimate:
    total: float               # bytes: the peak of the run's process
    outputs: float
    setup: float
    samples: int
    per_sample: int
    largest_body: str = ""
    largest_n_f: int = 0
    base: float = float(BASE_BYTES)
    animation: float = 0.0
    frames: float = 0.0        # the animation's keyframes (estimate)

    def describe(self) -> str:
        parts = [f"{self.samples} output samples x {self.per_sample} values, {_gb(self.outputs)}",
                 f"set-up {_gb(self.setup)}"]
        if self.animation:
            parts.append(f"animation about {self.frames:.3g} keyframes, {_gb(self.animation)}")
        parts.append(f"interpreter and libraries {_gb(self.base)}")
        return f"{_gb(self.total)} ({'; '.join(parts)})"


def memory_estimate(scenario, drawn: dict[str, int] | None = None) -> MemoryEstimate:
    """The peak memory of a run of ``scenario`` (module docstring); ``drawn``: {body: vertices of its drawing}
    once they are known (else estimated from the description)."""
    sv = scenario.solver
    samples = int(math.floor(sv.t_end / sv.output_step + 1e-9)) + 2 if sv.output_step > 0 else 2
    from ..viz.playback import MAX_MORPH_TARGETS
    setup, per_sample = 0.0, 0
    big, big_n = "", 0
    vertices = 0.0                                  # drawn vertices, weighted by the copies the animation keeps
    for name, b in scenario.bodies.items():
        s, n_f = _body_setup_bytes(b)
        setup += s
        per_sample += 2 * n_f + 12 + 6              # q_f, q̇_f, frame position and rotation, energy terms
        if n_f > big_n:
            big, big_n = name, n_f
        if b.n_f:
            v = drawn[name] if drawn is not None and name in drawn else _drawn_vertices(b)
            vertices += v * (ANIMATION_COPIES + (REDUCED_COPIES if b.n_f > MAX_MORPH_TARGETS else 0.0))
    per_sample += 20 * len(scenario.joints) + 6 * len(getattr(scenario.outputs, "points", {}) or {})
    per_sample += 12 * (len(scenario.forces) + len(scenario.constraints))
    outputs = 8.0 * samples * per_sample * COPIES
    animation, frames = 0.0, 0.0
    if getattr(scenario.outputs, "animation", True) and vertices:
        frames = keyframes(scenario, samples)[0]
        animation = frames * vertices * 3 * 8.0
    total = BASE_BYTES + outputs + setup + animation
    return MemoryEstimate(total, outputs, setup, samples, per_sample, big, big_n, float(BASE_BYTES), animation,
                          frames)


def check_memory(scenario) -> MemoryEstimate:
    """``ModelError`` (exit 2) if the run cannot fit; else the estimate."""
    est = memory_estimate(scenario)
    avail = available_memory()
    if est.total > MEMORY_FRACTION * avail:
        src = scenario.source or "scenario"
        if est.outputs >= max(est.setup, est.animation):
            where = f"{src}: solver.output_step"
            what = (f"{est.samples:.3g} output samples x {est.per_sample} values (t_end {scenario.solver.t_end:g} s "
                    f"/ output_step {scenario.solver.output_step:g} s) take {_gb(est.outputs)}; raise "
                    "solver.output_step")
        elif est.animation > est.setup:
            where = f"{src}: outputs.animation"
            what = (f"the animation's {est.frames:.3g} keyframes of the deformed bodies take {_gb(est.animation)}; "
                    "set outputs.animation: false (or raise solver.output_step)")
        else:
            spec = scenario.bodies[est.largest_body]
            where = f"{getattr(spec, 'source', '') or src}: bodies.{est.largest_body}.shapes"
            from ..shapes import SHAPES
            hint = getattr(SHAPES[spec.shapes.type_name], "setup_hint", "its invariants grow with n_f^2; use fewer "
                           "modes")
            what = (f"the set-up of body '{est.largest_body}' with {est.largest_n_f} elastic coordinates takes "
                    f"{_gb(est.setup)} ({hint})")
        raise ModelError(f"{where}: this run needs about {_gb(est.total)} of memory and {_gb(avail)} is "
                         f"available: {what}")
    return est


# -------------------------------------------------------------------------------------------- time scale
@dataclass(frozen=True)
class TimeScale:
    """The fastest time scale of the model linearised at t = 0.

    rate : float
        |λ| (1/s) of the eigenvalue of largest magnitude of the first-order system.
    eigenvalue : complex
        That eigenvalue (1/s): imaginary part a frequency (rad/s), real part a growth (> 0) or decay rate.
    what : str
        What sets it, for people ("force element 'left' (bushing)", "the elastic coordinates of body 'arm'
        (mostly 'u1')").
    key : str
        The key path of what sets it ("forces.left.stiffness", "bodies.arm.shapes"), '' if nothing in particular.
    source : str
        'file:line:col' of that key, '' if unknown.
    kind : str
        'element', 'body', 'model' (no single source carries it) or 'none' (nothing moves).
    """
    rate: float
    eigenvalue: complex = 0j
    what: str = "nothing moves"
    key: str = ""
    source: str = ""
    kind: str = "none"

    @property
    def explicit_step(self) -> float:
        """The longest stable step of DOP853 on this time scale (s)."""
        return DOP853_STABILITY / self.rate if self.rate > 0 else math.inf


def _jacobian(problem, t: float = 0.0) -> np.ndarray:
    """∂ẏ/∂y (n, n) at (t, y0): the linear form's matrix where the problem has one, else central differences
    at a step 1e-6 of each component's scale (exact for the linear parts, which hold the stiffness)."""
    y0 = np.array(problem.y0, float)
    if problem.jacobian is not None:
        return np.array(problem.jacobian(t, y0), float)
    n = len(y0)
    s = np.maximum(np.abs(y0), np.asarray(problem.scale, float))
    J = np.empty((n, n))
    for j in range(n):
        h = 1e-6 * s[j]
        yp, ym = y0.copy(), y0.copy()
        yp[j] += h
        ym[j] -= h
        J[:, j] = (problem.rhs(t, yp) - problem.rhs(t, ym)) / (2 * h)
    return J


def _structural_eigenpair(M: np.ndarray, sources: list, G: np.ndarray | None = None) -> tuple[complex, np.ndarray]:
    """(λ, x): the eigenvalue of largest magnitude of λ² M x + λ C x + K x = 0 with K, C the sums of the sources'
    (bodies' and force elements') stiffness and damping, on the motions the constraints' rows G allow (x = N ξ,
    G N = 0), and its displacement x (nu,): the linearisation without the frames' motion, for a model whose
    Jacobian would cost too many right-hand sides."""
    nu = len(M)
    K = sum((src[4] for src in sources), np.zeros((nu, nu)))
    C = sum((src[5] for src in sources), np.zeros((nu, nu)))
    N = np.eye(nu)
    if G is not None and len(G):
        _, sv, Vt = np.linalg.svd(G)
        rank = int(np.sum(sv > 1e-10 * max(float(sv.max(initial=0.0)), 1e-300)))
        N = Vt[rank:].T
    M, K, C = N.T @ M @ N, N.T @ K @ N, N.T @ C @ N
    nu = len(M)
    A = np.zeros((2 * nu, 2 * nu))
    A[:nu, nu:] = np.eye(nu)
    A[nu:, :nu] = -np.linalg.solve(M, K)
    A[nu:, nu:] = -np.linalg.solve(M, C)
    with np.errstate(all="ignore"):
        lam, V = np.linalg.eig(A)
    k = int(np.argmax(np.abs(lam)))
    return complex(lam[k]), N @ V[:nu, k]


def _sources(model, y0: np.ndarray) -> tuple[np.ndarray | None, list, np.ndarray | None]:
    """(M (nu, nu), [(what, key, source, kind, K (nu, nu), C (nu, nu), object), ...], G (m, nu)) at the initial
    state: the mass matrix, the stiffness and damping each body's elastic coordinates and each force element
    contribute (elements through their points' Jacobians, ``flexmb.model.dynamics.element_matrices``; joint elements
    by central differences of their joint force) and the constraints' rows."""
    from ..model.dynamics import accelerations, element_matrices, kinematics, make_data
    nu, a0 = model.nu, model.nv_u
    data = make_data(model)
    M = G = None
    try:
        accelerations(model, data, 0.0, y0)
        M = 0.5 * (data.M + data.M.T)
        G = data.G.copy() if model.n_constraints else None
    except Exception:                               # noqa: BLE001 - the attribution is a courtesy
        pass
    out = []
    for b in model.bodies:
        if not b.n_f or getattr(b.dyn, "inv", None) is None:
            continue
        K, C = np.zeros((nu, nu)), np.zeros((nu, nu))
        sl = slice(a0 + b.qf.start, a0 + b.qf.stop)
        K[sl, sl] = b.dyn.inv.k_ff
        D = getattr(b.dyn, "D", None)
        if D is not None:
            C[sl, sl] = D
        out.append((f"the elastic coordinates of body '{b.name}'", f"bodies.{b.name}.shapes", b.spec.source, "body",
                    K, C, b))
    kinematics(model, data, 0.0, y0)
    for e in model.elements:
        K, C = np.zeros((nu, nu)), np.zeros((nu, nu))
        try:
            if e.markers:
                _, C, K = element_matrices(dataclasses.replace(model, elements=(e,)), data, 0.0)
            if e.joint_u is not None:
                jq = model.joints[e.obj.joint].index.idx_q
                q, v = float(data.q[jq]), float(data.v[e.joint_v])
                hq, hv = 1e-6 * max(abs(q), 1.0), 1e-6 * max(abs(v), 1.0)
                force = e.obj.joint_force
                K[e.joint_u, e.joint_u] -= (force(0.0, q + hq, v) - force(0.0, q - hq, v)) / (2 * hq)
                C[e.joint_u, e.joint_u] -= (force(0.0, q, v + hv) - force(0.0, q, v - hv)) / (2 * hv)
        except Exception:                           # noqa: BLE001 - an element without a linearisation
            continue
        p = e.obj.params
        key = f"forces.{e.obj.name}"
        if p.get("stiffness") is not None and p.get("rotational_stiffness") is None:
            key += ".stiffness"
        elif p.get("rotational_stiffness") is not None and p.get("stiffness") is None:
            key += ".rotational_stiffness"
        out.append((f"force element '{e.obj.name}' ({e.obj.type_name})", key, e.obj.source,
                    "element", K, C, e))
    return M, out, G


def fastest_time_scale(model, problem, t: float = 0.0) -> TimeScale:
    """The fastest time scale of the model linearised at (t, y0) and what sets it (``TimeScale``).

    The eigenvector z of the eigenvalue λ of largest magnitude gives the velocity-space displacement
    x = z_u / λ; each source i (a body's elastic stiffness and damping, a force element's) carries
    |λ xᴴ C_i x + xᴴ K_i x| of the balance λ² xᴴ M x + λ xᴴ C x + xᴴ K x = 0: the largest names it. When the
    sources together carry less than a fifth of the inertial term, the time scale is the model's motion
    itself (spin, gyroscopic coupling): 'model'."""
    n = len(problem.y0)
    if not n:
        return TimeScale(0.0)
    try:
        M, sources, G = _sources(model, np.asarray(problem.y0, float))
    except Exception:                               # noqa: BLE001 - no attribution then
        M, sources, G = None, [], None
    try:
        if problem.jacobian is not None or 2 * n * _rhs_seconds(problem, 0.005) <= JACOBIAN_S or M is None:
            with np.errstate(all="ignore"):
                lam, V = np.linalg.eig(_jacobian(problem, t))
            k = int(np.argmax(np.abs(lam)))
            lam, z = complex(lam[k]), V[:, k]
            x = np.asarray(z[model.n_pos:], complex) / lam if lam != 0 else np.zeros(model.nu, complex)
        else:
            lam, x = _structural_eigenpair(M, sources, G)
    except Exception:                               # noqa: BLE001 - fall back to the bodies' modes
        return _modal_time_scale(model)
    rate = abs(lam)
    if not math.isfinite(rate):
        return TimeScale(math.inf, lam, "a non-finite linearisation", "", "", "model")
    if rate < 1e-12:
        return TimeScale(0.0, lam)
    best, share = None, 0.0
    if sources:
        w = [abs(lam * np.vdot(x, C @ x) + np.vdot(x, K @ x)) for _, _, _, _, K, C, _ in sources]
        k = int(np.argmax(w))
        inertia = abs(lam * lam * np.vdot(x, M @ x)) if M is not None else sum(w)
        share = w[k] / inertia if inertia > 0 else 0.0
        if share >= 0.2:
            best = sources[k]
    if best is None:
        return TimeScale(rate, lam, "the model's own motion at t = 0 (no single stiffness carries it)", "", "",
                         "model")
    what, key, source, kind, _, _, obj = best
    if kind == "body":
        xf = np.abs(x[model.nv_u + obj.qf.start:model.nv_u + obj.qf.stop])
        if xf.size and obj.names:
            what += f" (mostly '{obj.names[int(np.argmax(xf))]}')"
    return TimeScale(rate, lam, what, key, source, kind)


def _modal_time_scale(model) -> TimeScale:
    """The highest elastic frequency of the bodies alone (when the linearisation cannot be formed)."""
    import scipy.linalg
    best = TimeScale(0.0)
    for b in model.bodies:
        inv = getattr(b.dyn, "inv", None)
        if inv is None or not b.n_f:
            continue
        with np.errstate(all="ignore"):
            try:
                w = math.sqrt(max(float(np.nanmax(scipy.linalg.eigh(inv.k_ff, inv.m_ff, eigvals_only=True))), 0.0))
            except (np.linalg.LinAlgError, ValueError):
                w = math.inf
        if not math.isfinite(w) or w > best.rate:
            best = TimeScale(w, 1j * w, f"the elastic coordinates of body '{b.name}'", f"bodies.{b.name}.shapes",
                             b.spec.source, "body")
    return best


# -------------------------------------------------------------------------------------------- machine speed
CONTENTION_WINDOWS_S = 2.0
"""Processor seconds of integration and measurements above which the contention is also sampled in timed windows
(20 ms of work, most of a short run's estimate); a shorter run takes it from the estimate's own work, the
process's history and the load average alone (tests/test_estimates.py holds either within 2x of the runs).
With 0.5 s the seed shaft's run-up benchmark (0.6 s of integration) paid 20 ms for it, its ratio to the bare
equations 1.50 -> 1.59."""

_cpu = time.thread_time
"""Costs are measured in the processor time of this thread (``time.thread_time``: microseconds to read, where
the process-wide clock took up to milliseconds here): stable from one call to the next whatever else runs on
the machine; the wall time follows from it by the contention measured at the same time."""


def _reference_work() -> float:
    """A fixed piece of the work flexmb does (small numpy products in a Python loop); returns a checksum."""
    a = np.linspace(0.0, 1.0, 64).reshape(8, 8) / 8.0
    v = np.ones(8)
    acc = 0.0
    for _ in range(120):
        v = a @ v + 1.0
        acc += float(v[0])
        v = v / (1.0 + float(np.abs(v).max()))
    return acc


_SPEED: list[float] = []
"""``machine_speed()`` of this process, measured once (a processor's speed does not change within a process,
and a sweep that runs its cases in one process pays for the measurement once)."""


def machine_speed(repeats: int = 5) -> float:
    """This machine's processor time for a unit of work relative to the calibration machine's (> 1: slower):
    the least of ``repeats`` processor-time measurements of ``_reference_work`` (processor time: what other
    processes take of the machine does not count here, see ``contention``, but a process on the sibling
    hardware thread slows this one's processor time too: the least is the undisturbed one); measured once per
    process."""
    if _SPEED:
        return _SPEED[0]
    _reference_work()                                # warm
    times = []
    for _ in range(repeats):
        t0 = _cpu()
        _reference_work()
        times.append(_cpu() - t0)
    _SPEED.append(float(np.min(times)) / REFERENCE_S)     # the least disturbed (a busy sibling thread slows it)
    return _SPEED[0]


# -------------------------------------------------------------------------------------------- probes
class _ProbeDone(KeyboardInterrupt):
    """Raised by the probe's progress callback to end the probe (the integrators catch KeyboardInterrupt and
    return what they computed); a real Ctrl-C during the probe is told apart by the flag it leaves unset."""


@dataclass
class Probe:
    start: float            # s, simulated time the probe started at
    h: float                # s, the mean step of its second half
    step_s: float           # s, wall time per step over its second half
    steps: int              # steps it took
    finished: bool          # it reached the end of the run
    failed: bool = False
    result: object = None   # the IntegrationResult of a probe that ended the run (finished or failed)
    drift: dict | None = None   # its constraint drift record


def _probe(problem, t_out: np.ndarray, method: str, sv, y0=None) -> Probe | None:
    """Integrate from t_out[0] (state ``y0``, default the problem's) for ``PROBE_STEPS`` steps with the run's
    own integrator and tolerances; None if nothing could be learnt (a failure at the first step)."""
    from ..solve.integrate import integrate
    ts, ws = [], []
    t0 = _cpu()
    stopped = []

    def progress(t, t_end):
        ts.append(float(t))
        ws.append(_cpu())
        if len(ts) >= PROBE_STEPS or (len(ts) >= PROBE_MIN_STEPS and ws[-1] - t0 > PROBE_CPU_S):
            stopped.append(True)
            raise _ProbeDone

    trial = dataclasses.replace(problem, drift={"position": 0.0, "velocity": 0.0, "projections": 0},
                                y0=np.asarray(problem.y0 if y0 is None else y0, float))
    c0 = _cpu()
    try:
        with np.errstate(all="ignore"):
            res = integrate(trial, t_out, method=method, rtol=sv.rtol, atol=sv.atol, progress=progress,
                            step=sv.step, rho_inf=sv.rho_inf)
    except Exception:                               # noqa: BLE001 - the run itself will say what is wrong
        return None
    if res.status == "interrupted" and not stopped:
        raise KeyboardInterrupt                 # the user's, not the probe's
    start = float(t_out[0])
    if res.status in ("complete", "failed") and y0 is None:      # the probe was the whole run
        span = float(res.t[-1] - t_out[0]) if len(res.t) else 0.0
        steps = max(res.steps, 1)
        return Probe(start, span / steps if span > 0 else math.inf, (_cpu() - c0) / steps, res.steps,
                     res.status == "complete", res.status == "failed", res, trial.drift)
    if len(ts) < 2:
        return None
    k = len(ts) // 2
    span = ts[-1] - ts[k]
    n = len(ts) - 1 - k
    if n <= 0 or span <= 0:
        k, n, span = 0, len(ts) - 1, ts[-1] - ts[0]
    return Probe(start, span / n, (ws[-1] - ws[k]) / n, len(ts), res.status == "complete",
                 res.status == "failed")


def _steps_from(probes: list[Probe], t_end: float) -> float:
    """Steps over [t0, t_end] with the step varying linearly in 1/h between the probes (held beyond them)."""
    if len(probes) == 1:
        p = probes[0]
        return (t_end - p.start) / p.h
    total = 0.0
    pts = sorted(probes, key=lambda p: p.start)
    for a, b in zip(pts[:-1], pts[1:]):
        total += (b.start - a.start) * 0.5 * (1.0 / a.h + 1.0 / b.h)
    return total + (t_end - pts[-1].start) / pts[-1].h


def _time_varying(model) -> bool:
    """Drivers whose speed changes over the run (ramps, spin-ups: not constant, not harmonic)."""
    return any(not (d.constant_rate or d.harmonic_frequency) for d, _, _ in model.drivers)


def _motor_run_up(model, scenario, scale: TimeScale) -> float:
    """How many more steps than at its start a run needs whose motors run joints up from their initial rates
    towards their no-load speeds (an accuracy-limited step scales inversely with the fastest motion): the ratio
    of the fastest motion then, max(|λ|, no-load speeds), to the fastest at the start, max(|λ|, initial rates).
    The probe sees only the start of such a run (a rotor at rest); prescribed ramps are probed later on
    instead, and other models keep their step (1)."""
    motors = [e for e in model.elements if e.joint_u is not None and e.obj.params.get("no_load_speed") is not None]
    if not motors:
        return 1.0
    late = max(abs(float(e.obj.params["no_load_speed"])) for e in motors)
    start = 0.0
    for e in motors:
        ini = (getattr(scenario, "initial_joints", None) or {}).get(e.obj.joint)
        start = max(start, abs(float(getattr(ini, "v", 0.0) or 0.0)))
    rate = scale.rate if math.isfinite(scale.rate) else 0.0
    return max(rate, late) / max(rate, start, 1e-300) if max(rate, late) > 0 else 1.0


def _integration(model, problem, scenario, method: str, t_out: np.ndarray, scale: TimeScale):
    """(steps expected, processor seconds, rhs seconds, limited_by, done) of the integration; done = (result,
    drift record) when a probe was the whole run (a short run, or one that fails within the probe)."""
    sv = scenario.solver
    T = float(t_out[-1] - t_out[0])
    if method == "exact":
        from ..solve.integrate import integrate
        cost, done = [], None
        for m in (min(len(t_out), 17), min(len(t_out), 129)):
            t0 = _cpu()
            res = integrate(problem, t_out[:m], method="exact")
            cost.append((m, _cpu() - t0))
            if m == len(t_out):
                done = (res, None)
        (m1, c1), (m2, c2) = cost
        per = max((c2 - c1) / (m2 - m1), 0.0) if m2 > m1 else 0.0
        seconds = c1 + per * (len(t_out) - m1)
        return float(len(t_out) - 1), seconds, 0.0, "exact propagation (no steps)", done
    first = _probe(problem, t_out, method, sv)
    done = (first.result, first.drift) if first is not None and first.result is not None else None
    if method == "generalized_alpha":
        step = sv.step if sv.step else float(np.min(np.diff(t_out))) if len(t_out) > 1 else T
        per_interval = np.maximum(1, np.ceil(np.diff(t_out) / step - 1e-9))
        steps = float(per_interval.sum())
        if first is None:
            per_step = 3.0 * _rhs_seconds(problem)
        elif done is not None:
            per_step = first.step_s                   # per step of the whole (short) run
        else:                                         # the probe's progress counts output intervals
            per_step = first.step_s / max(float(per_interval[:max(first.steps, 1)].mean()), 1.0)
        return steps, steps * per_step, per_step / 3.0, f"fixed step {step:.3g} s", done
    if first is None:
        stab = T * scale.rate / DOP853_STABILITY if math.isfinite(scale.rate) else math.inf
        rhs_s = _rhs_seconds(problem)
        per_step = (EVALS_PER_STEP + 4) * rhs_s
        return max(stab, 1.0), max(stab, 1.0) * per_step, rhs_s, "stability", None
    probes = [first]
    if done is not None:                              # the run itself: its steps are known
        steps = float(max(first.steps, 1))
    else:
        steps = _steps_from([first], float(t_out[-1]))
        held = math.isfinite(scale.rate) and first.h * scale.rate > 0.5 * DOP853_STABILITY
        if model.fast_prescribed and _time_varying(model) and not held:
            # speeds that change over the run change an accuracy-held step: the middle and the end are probed
            # too, from the initial state; that sudden start overestimates the vibration a ramp builds up, and
            # t = 0 alone underestimates the faster end: the two extrapolations are averaged geometrically (a
            # step held by stability stays the fastest mode's, whatever the speed: not probed again)
            for f in (0.5, 0.9):
                j = int(np.searchsorted(t_out, t_out[0] + f * T))
                if 0 < j < len(t_out) - 1:
                    q = _probe(problem, t_out[j:], method, sv, y0=problem.y0)
                    if q is not None and not q.failed:
                        probes.append(q)
            if len(probes) > 1:
                steps = math.sqrt(steps * _steps_from(probes, float(t_out[-1])))
        else:
            steps *= _motor_run_up(model, scenario, scale)
    per_step = float(np.mean([q.step_s for q in probes]))
    limited = ("stability" if math.isfinite(scale.rate) and first.h * scale.rate > 0.5 * DOP853_STABILITY
               else "accuracy")
    return steps, steps * per_step, per_step / (EVALS_PER_STEP + 4), limited, done


def _rhs_seconds(problem, budget: float = 0.02) -> float:
    """Median wall time of one right-hand side at the initial state (s), over ``budget`` seconds."""
    y = np.array(problem.y0, float)
    times = []
    end = time.perf_counter() + budget
    while len(times) < 5 or (time.perf_counter() < end and len(times) < 400):
        t0 = _cpu()
        problem.rhs(0.0, y)
        times.append(_cpu() - t0)
    return float(np.median(times))


OUTPUT_PROBE = (8, 48)
"""Samples the measurements are timed on after a first call (imports, the bodies' drawings; a run of at most 48
samples is timed by that call alone): the difference gives the cost per sample, the rest the fixed part
(within 2x of the shipped scenarios' full measurements, where the cost per sample at 48 samples alone is up
to 5x too high)."""


def _outputs(model, problem, scenario, t_out: np.ndarray, speed: float) -> tuple[dict, dict]:
    """({part: seconds}, {body: drawn vertices}) of what a run does after the integration: the measurements
    (timed on ``OUTPUT_PROBE`` samples of the initial state), the results file, and the animation and the
    plots (drawn at the same time, by this process and the plot worker: the longer counts)."""
    from .collect import collect
    n = len(t_out)
    k1, k2 = OUTPUT_PROBE
    Y = np.tile(np.asarray(problem.y0, float), (min(n, k2), 1))
    with np.errstate(all="ignore"):
        t0 = _cpu()
        bodies = collect(model, t_out[:min(n, k2)], Y[:min(n, k2)])[0]    # a first call, as the run's is
        measure_s = _cpu() - t0
        if n > k2:
            def timed(k):
                t0 = _cpu()
                collect(model, t_out[:k], Y[:k])
                return _cpu() - t0
            c1, c2 = timed(k1), timed(k2)
            measure_s = c1 + max(c2 - c1, 0.0) / (k2 - k1) * (n - k1)
    drawn = {name: int(b.drawing.vertices.shape[0]) for name, b in bodies.items()
             if b.drawing is not None and b.q_f.shape[1]}
    mem = memory_estimate(scenario, drawn)
    outputs = getattr(scenario, "outputs", None)
    parts = {"measurements": measure_s}
    shapes_bytes = sum(8.0 * 3 * v * bodies[name].q_f.shape[1] for name, v in drawn.items())
    parts["results file"] = speed * (SAVE_S + SAVE_S_PER_BYTE * (mem.outputs / COPIES + shapes_bytes))
    draw = 0.0
    if getattr(outputs, "animation", True):
        nodes = (len(model.bodies) + len(model.joints) + 2 * sum(1 for e in model.elements if e.markers)
                 + 2 * len(model.constraints) + len(model.points))
        frames = keyframes(scenario, n)[0]
        n_f = {b.name: b.n_f for b in model.bodies}
        vertices = sum(drawn.values())
        draw = speed * (ANIMATION_S + frames * (nodes * ANIMATION_S_PER_NODE_FRAME
                                                + vertices * ANIMATION_S_PER_VERTEX_FRAME
                                                + sum(v * n_f[k] for k, v in drawn.items())
                                                * ANIMATION_S_PER_VERTEX_FRAME_COORDINATE))
    if getattr(outputs, "plots", True):
        figures, panels = _plot_panels(model)
        draw = max(draw, speed * (figures * PLOTS_S_PER_FIGURE + panels * (PLOTS_S_PER_PANEL
                                                                          + n * PLOTS_S_PER_PANEL_SAMPLE)))
    if draw:
        parts["animation and plots"] = draw
    return parts, mem


def _plot_panels(model) -> tuple[int, int]:
    """(figures, panels) ``flexmb.viz.plots.plot_results`` draws for the model: per flexible body its bending,
    axial and other coordinates (a figure each, an axes per coordinate), the joints' rates (free joints two
    axes), the recorded points and the energy balance (two axes)."""
    figures = panels = 0
    for b in model.bodies:
        coords = b.shapes.coordinates if b.shapes is not None and b.n_f else ()
        kinds = [("bending" if str(c.kind) == "bending" and c.direction in ("y", "z") else
                  "axial" if str(c.kind) == "axial" else "other") for c in coords]
        for k in ("bending", "axial", "other"):
            figures += k in kinds
        panels += len(kinds)
    if model.joints:
        figures += 1
        panels += sum(2 if str(j.spec.type).endswith("free") else 1 for j in model.joints.values())
    if model.points:
        figures += 1
        panels += len(model.points)
    return figures + 1, panels + 2


# -------------------------------------------------------------------------------------------- the estimate
@dataclass
class WorkEstimate:
    steps: float               # the steps expected (exact propagation: output steps)
    omega: float               # rad/s, the fastest motion: |λ| at t = 0, or a driver's spin or frequency
    what: str                  # what moves that fast
    rhs_s: float               # one right-hand side (s), measured (0: exact propagation)
    seconds: float             # s, the integration
    cycles: float = 0.0        # radians the fastest motion turns through over the run (|λ| t_end)
    steps_at_least: float = 1.0  # the stability bound t_end |λ| / DOP853_STABILITY (explicit methods)
    method: str = ""
    limited_by: str = ""       # what sets the step: 'stability', 'accuracy', a fixed step, exact propagation
    scale: TimeScale = field(default_factory=lambda: TimeScale(0.0))
    parts: dict = field(default_factory=dict)   # {part: seconds} of the whole run
    memory: MemoryEstimate | None = None
    limit: float = MAX_WALL_S  # s, the wall-time limit the run is held to
    limit_given: bool = False  # the scenario set it (solver.max_wall_time)
    contention: float = 1.0    # wall time per processor second measured over the estimate (``contention``)
    completed: tuple | None = field(default=None, repr=False)   # (IntegrationResult, drift) of a probe that
    #                            was the whole run: the run uses it instead of integrating again (same call)
    rtol: float = 0.0          # the run's relative tolerance

    @property
    def cpu_seconds(self) -> float:
        """The integration in processor seconds of one thread (what the estimate measures; stable from one call
        to the next whatever the machine's load)."""
        return self.seconds / self.contention

    @property
    def run_seconds(self) -> float:
        """The whole run's wall time (s): start-up, build, integration and outputs."""
        return float(sum(self.parts.values())) if self.parts else self.seconds

    def as_dict(self) -> dict:
        """The estimate as ``summary.json`` keeps it (JSON numbers; non-finite ones as null)."""
        def num(x):
            return float(x) if math.isfinite(x) else None
        out = {"method": self.method, "steps": num(self.steps), "steps_at_least": num(self.steps_at_least),
               "fastest_rad_s": num(self.omega), "fastest": self.what, "fastest_key": self.scale.key,
               "step_set_by": self.limited_by, "rhs_us": num(self.rhs_s * 1e6), "integration_s": num(self.seconds),
               "run_s": num(self.run_seconds), "parts_s": {k: num(v) for k, v in self.parts.items()},
               "limit_s": num(self.limit), "contention": num(self.contention)}
        if self.memory is not None:
            out["peak_memory_bytes"] = num(self.memory.total)
        return out

    def describe(self) -> str:
        s = self.scale
        fast = (f"fastest time scale |lambda| = {s.rate:.3g} 1/s at t = 0: {s.what}" if s.rate > 0
                else "fastest time scale: nothing moves at t = 0")
        if self.method == "exact":
            head = (f"{self.steps:.3g} output steps by exact propagation ({fast}), integration about "
                    f"{_duration(self.seconds)}")
        elif self.method == "generalized_alpha":
            head = (f"{self.steps:.3g} steps of generalized-alpha ({self.limited_by}; {fast}), integration about "
                    f"{_duration(self.seconds)}")
        else:
            head = (f"about {self.steps:.3g} steps, at least {self.steps_at_least:.3g} ({fast}; the step is set by "
                    f"{self.limited_by}), integration about {_duration(self.seconds)} at {self.rhs_s * 1e6:.0f} us "
                    "per evaluation")
        if not self.parts:
            return head
        parts = ", ".join(f"{k} {_duration(v)}" for k, v in self.parts.items())
        mem = f"; peak memory about {_gb(self.memory.total)}" if self.memory is not None else ""
        return f"{head}; the whole run about {_duration(self.run_seconds)} ({parts}){mem}"


def _duration(s: float) -> str:
    if not math.isfinite(s):
        return "for ever"
    for unit, size in (("years", 365.25 * 86400), ("days", 86400), ("h", 3600), ("min", 60)):
        if s >= size:
            return f"{s / size:.3g} {unit}"
    return f"{s:.2g} s"


def wall_limit(scenario) -> tuple[float, bool]:
    """(seconds, given) of the wall-time limit: ``solver.max_wall_time`` if the scenario sets it, else
    ``MAX_WALL_S``."""
    given = getattr(scenario.solver, "max_wall_time", None)
    if given is None:
        return MAX_WALL_S, False
    return float(given), True


def work_estimate(model, problem, scenario, method: str | None = None, built_s: float = 0.0,
                  outputs: bool = True) -> WorkEstimate:
    """The run's cost (module docstring); ``method`` the integrator that will run (default: the scenario's),
    ``built_s`` the wall time the build took (s), ``outputs``: also estimate the outputs (measurements, files,
    animation, plots) and the peak memory."""
    from ..model.problem import output_times
    t_start = time.perf_counter()
    c_start = _cpu()
    sv = scenario.solver
    method = method or sv.method
    scale = fastest_time_scale(model, problem)
    spin = max((abs(float(d.steady()[1])) for d, _, _ in model.drivers if d.is_rate), default=0.0)
    forcing = max((float(d.harmonic_frequency) for d, _, _ in model.drivers), default=0.0)
    fastest, what = scale.rate, scale.what
    if spin > fastest:
        fastest, what = spin, "the spin of a driven joint"
    if forcing > fastest:
        fastest, what = forcing, "a harmonic driver"
    cycles = fastest * sv.t_end if math.isfinite(fastest) else math.inf
    at_least = max(sv.t_end * scale.rate / DOP853_STABILITY, 1.0) if math.isfinite(scale.rate) else math.inf
    est = WorkEstimate(1.0, fastest, what, 0.0, 0.0, cycles, at_least, method, "", scale)
    est.limit, est.limit_given = wall_limit(scenario)
    est.rtol = float(sv.rtol)
    if not cycles <= MAX_PHASE:
        est.steps, est.seconds = math.inf, math.inf
        return est
    t_out = output_times(sv.t_end, sv.output_step)
    floor = None
    if method not in ("exact", "generalized_alpha") and math.isfinite(at_least) and at_least > PROBE_STEPS:
        rhs_s = _rhs_seconds(problem, 0.005)
        if at_least * EVALS_PER_STEP * rhs_s > est.limit:
            # even the longest stable steps would exceed the limit (in processor time, which wall time only
            # exceeds): the run is refused whatever a probe would say, so none is made
            floor = (at_least, at_least * (EVALS_PER_STEP + 4) * rhs_s, rhs_s, "stability", None)
    steps, cpu_s, rhs_s, limited, est.completed = floor or _integration(model, problem, scenario, method, t_out,
                                                                         scale)
    est.steps, est.rhs_s, est.limited_by = max(steps, 1.0), rhs_s, limited
    if method != "exact":
        est.steps_at_least = min(est.steps_at_least, est.steps)
    if outputs and math.isfinite(cpu_s):
        speed = min(machine_speed(), 10.0)
        out_parts, mem = _outputs(model, problem, scenario, t_out, speed)
        est.memory = mem
    wall, cpu = time.perf_counter() - t_start, _cpu() - c_start
    work_cpu = cpu_s + (out_parts["measurements"] if outputs and math.isfinite(cpu_s) else 0.0)
    load = est.contention = contention(wall, cpu, samples=2 if work_cpu > CONTENTION_WINDOWS_S else 0)
    est.seconds = cpu_s * load
    est.rhs_s = rhs_s * load
    if outputs and math.isfinite(cpu_s):
        start = START_S * speed * load
        age = _process_age()            # a fresh `flexmb run` has started up already: what it took, not a model
        if age is not None:
            start = min(start, max(age - built_s - wall, 0.0))
        est.parts = {"start-up": start, "build": built_s, "estimate": wall,
                     "integration": est.seconds, **{k: v * load for k, v in out_parts.items()}}
    return est


def _process_age() -> float | None:
    """Wall seconds since this process started (Linux: /proc), or None."""
    try:
        with open("/proc/self/stat") as f:
            fields = f.read().rsplit(")", 1)[1].split()
        with open("/proc/uptime") as f:
            uptime = float(f.read().split()[0])
        return uptime - float(fields[19]) / os.sysconf("SC_CLK_TCK")     # field 22: the start time, in ticks
    except (OSError, ValueError, IndexError, AttributeError):
        return None


def _process_history() -> float | None:
    """Wall time per processor second of this process since it started (Linux: /proc), or None (unknown, or
    less than half a processor second to tell from)."""
    age = _process_age()
    if age is None:
        return None
    t = os.times()
    cpu = t.user + t.system
    return age / cpu if cpu > 0.5 and age > 0 else None


def contention(wall: float, cpu: float, samples: int = 2, window: float = 0.01) -> float:
    """Wall time per processor second of this thread (1: a core of its own; 2: it shares one with another
    process), within [1, 8]: what turns the processor-time costs into wall time. The median of the stretch of
    work given (``wall``, ``cpu``: the estimate's own) and of ``samples`` windows of ``window`` seconds of
    ``_reference_work`` (a scheduler's time slice is a few milliseconds: one short window alone is noise), at
    most the ratio over the process's whole life (a ``flexmb run``: its start-up and build, seconds of
    history; a process that waited, a test session, has a larger one and leaves the windows to decide). That
    measurement sees the moment's bursts (the plot worker's own start-up, another process's): it is averaged
    geometrically with the share of the machine the last minute's load average leaves (load / cores)."""
    ratios = [wall / cpu] if cpu > 0 else []
    for _ in range(samples):
        t0, c0 = time.perf_counter(), _cpu()
        while time.perf_counter() - t0 < window:
            _reference_work()
        c = _cpu() - c0
        if c > 0:
            ratios.append((time.perf_counter() - t0) / c)
    ratio = float(np.median(ratios)) if ratios else 1.0
    history = _process_history()
    if history is not None:
        ratio = min(ratio, history)
    ratio = max(ratio, 1.0)
    try:
        ratio = math.sqrt(ratio * max(os.getloadavg()[0] / (os.cpu_count() or 1), 1.0))
    except (OSError, AttributeError):
        pass
    return min(max(ratio, 1.0), 8.0)


def _stiff(est: WorkEstimate) -> bool:
    """Whether the run would exceed its limit even at the longest stable step of an explicit method: its fastest
    time scale, not the accuracy asked, is then what to change."""
    if est.method in ("exact", "generalized_alpha") or not est.steps:
        return False
    return est.steps_at_least * (est.seconds / est.steps) > est.limit


def _remedy(est: WorkEstimate, model) -> str:
    """What to change, for a run that would take too long (after 'expected ')."""
    s = est.scale
    limit = f"a higher solver.max_wall_time (now {_duration(est.limit)})"
    implicit = ("solver.method: generalized_alpha with a step (implicit: its step is not held by the stiffness)"
                if model is not None and model.second_order_form else "")
    alternatives = " or ".join(x for x in (implicit, limit) if x)
    if est.method == "generalized_alpha":
        return f"a longer solver.step, a shorter solver.t_end or {limit}"
    if _stiff(est) and s.kind == "element":
        return ("a softer element (a force element much stiffer than the bodies it joins moves them as if rigid: a "
                f"stiffness this high is more than the dynamics needs), or {alternatives}")
    if _stiff(est) and s.kind == "body":
        return f"fewer elastic coordinates (the stiffest sets the step), or {alternatives}"
    if _stiff(est):
        return alternatives
    if est.method != "exact":
        return f"a looser solver.rtol (now {est.rtol:g}: the accuracy sets the step), a shorter solver.t_end or {limit}"
    return f"a shorter solver.t_end or a longer solver.output_step, or {limit}"


def _why(est: WorkEstimate) -> str:
    """Why the integration takes that long, for the refusal."""
    s = est.scale
    steps = f"about {est.steps:.3g} {'output steps' if est.method == 'exact' else 'steps'} of {est.method}"
    if _stiff(est) and s.rate > 0:
        return (f"{steps}: an explicit step is held to {DOP853_STABILITY:g}/|lambda| = {s.explicit_step:.3g} s by the "
                f"fastest time scale of the model at t = 0, |lambda| = {s.rate:.3g} 1/s, set by {s.what}")
    if est.method not in ("exact", "generalized_alpha"):
        return (f"{steps}, the step set by the accuracy asked (the fastest time scale, |lambda| = {s.rate:.3g} 1/s "
                f"at t = 0, set by {s.what}, would allow {s.explicit_step:.3g} s)")
    return steps


def check_work(est: WorkEstimate, source: str = "", model=None) -> WorkEstimate:
    """``ModelError`` (exit 2) for a run that cannot be resolved (beyond ``MAX_PHASE``) or whose estimated wall
    time exceeds the limit (``wall_limit``); a run held by a stiff element or body is refused at the file, line
    and key of what sets its time scale."""
    src = source or "scenario"
    if not est.cycles <= MAX_PHASE:
        if est.scale.source and est.scale.key and est.omega == est.scale.rate:
            src = f"{est.scale.source}: {est.scale.key}"
        raise ModelError(f"{src}: this run cannot be resolved: its fastest motion ({est.omega:.3g} "
                         f"rad/s: {est.what}) turns through {est.cycles:.3g} rad over the run, beyond "
                         "what double precision can follow (1e14); check the model's sizes and units (a length or a "
                         "modulus off by orders of magnitude makes the fastest mode absurd)")
    total = est.run_seconds
    if not total <= est.limit:
        s = est.scale
        where = src
        if s.source and s.key and _stiff(est):
            where = f"{s.source}: {s.key}"
        raise ModelError(f"{where}: this run would take about {_duration(total)} ({_why(est)}), beyond the "
                         f"limit of {_duration(est.limit)} (solver.max_wall_time); expected {_remedy(est, model)}; "
                         "check the model's sizes and units too (a length or a modulus off by orders of magnitude "
                         "makes the fastest mode absurd)")
    return est
