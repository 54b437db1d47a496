"""Know the cost before paying it: memory and work of a run, estimated before it starts.

- ``memory_estimate(scenario)`` (before the model is built): the output histories (samples × values per
  sample × the copies a run keeps: the integrator's array, the measured outputs, the results written) and
  each flexible body's set-up (its shape matrices at the quadrature points and the invariants, which grow
  with n_f²); ``check_memory`` refuses (``ModelError``, exit 2) a run that needs more than
  ``MEMORY_FRACTION`` of the memory available, saying how much and what to change.
- ``work_estimate(model, problem, scenario)`` (after the model, before the integration): a lower bound on
  the steps from the fastest motion the model has (its highest elastic frequency plus the fastest spin, or the
  fastest harmonic driver) and the method's limit (DOP853's stability interval hω ≲ ``DOP853_STABILITY``;
  generalized-α: t_end / step), times the measured cost of one right-hand side. ``check_work`` refuses runs
  beyond ``REFUSE_S`` (a typo in a length makes the fastest frequency absurd), and the caller warns above
  ``WARN_S`` and shows the estimate beside the progress bar.
"""
from __future__ import annotations

import math
import os
import time
from dataclasses import dataclass

import numpy as np

from .errors import ModelError

MEMORY_FRACTION = 0.8
"""Refuse a run that needs more than this share of the available memory."""
COPIES = 4
"""Copies of the output histories a run holds at once (integrator array, measured outputs, results, the
HDF5 writer's buffers)."""
DOP853_STABILITY = 6.0
"""|h ω| DOP853 stays stable for on the imaginary axis (its stability region reaches about 6)."""
EVALS_PER_STEP = 12
"""Right-hand sides per DOP853 step (12 stages; dense output adds 3 per output step)."""
WARN_S = 600.0
"""Warn when the estimated integration time exceeds this (s)."""
REFUSE_S = 30 * 86400.0
"""Refuse a run estimated to take longer than this (s): 30 days is a typo, not a plan."""
MAX_PHASE = 1e14
"""Refuse a run whose fastest motion turns through more radians than this: at ω t ~ 1e14 double precision
keeps no digit of its phase, whatever the method (exact propagation included)."""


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
    return f"{n / 2**30:.3g} GB" if n >= 2**26 else f"{n / 2**20:.3g} MB"


def _body_setup_bytes(spec) -> tuple[float, int]:
    """(bytes, n_f) of one flexible body's set-up from its description, from its shape set's own size
    estimate (n_f and quadrature points; a shape set without one counts 0): S at the points (and a weighted
    copy), the shape tables, H (9 n²) twice, Z and Zm (32 n²), the flat invariants of the full equations
    (21 n²), Γ (15 n²) and its work fields."""
    shapes = getattr(spec, "shapes", None)
    if shapes is None:
        return 0.0, 0
    from .shapes import SHAPES
    cls = SHAPES[shapes.type_name]
    size = getattr(cls, "size_estimate", None)
    if size is None:
        return 0.0, 0
    n_f, n_p = size(shapes, spec.geometry)
    build = getattr(cls, "build_bytes", None)
    extra = float(build(shapes)) if build is not None else 0.0
    return 8.0 * (3 * n_p * n_f * 3 + 80.0 * n_f * n_f + 15 * n_p * 3) + extra, n_f


@dataclass
class MemoryEstimate:
    total: float               # bytes
    outputs: float
    setup: float
    samples: int
    per_sample: int
    largest_body: str = ""
    largest_n_f: int = 0

    def describe(self) -> str:
        return (f"{_gb(self.total)} ({self.samples} output samples x {self.per_sample} values, {_gb(self.outputs)}; "
                f"set-up {_gb(self.setup)})")


def memory_estimate(scenario) -> MemoryEstimate:
    sv = scenario.solver
    samples = int(math.floor(sv.t_end / sv.output_step + 1e-9)) + 2 if sv.output_step > 0 else 2
    setup, per_sample = 0.0, 0
    big, big_n = "", 0
    for name, b in scenario.bodies.items():
        s, n_f = _body_setup_bytes(b)
        setup += s
        per_sample += 2 * n_f + 12 + 6              # q_f, q̇_f, frame position and rotation, energy terms
        if n_f > big_n:
            big, big_n = name, n_f
    per_sample += 20 * len(scenario.joints) + 6 * len(getattr(scenario.outputs, "points", {}) or {})
    per_sample += 12 * (len(scenario.forces) + len(scenario.constraints))
    outputs = 8.0 * samples * per_sample * COPIES
    return MemoryEstimate(outputs + setup, outputs, setup, samples, per_sample, big, big_n)


def check_memory(scenario) -> MemoryEstimate:
    """``ModelError`` (exit 2) if the run cannot fit; else the estimate."""
    est = memory_estimate(scenario)
    avail = available_memory()
    if est.total > MEMORY_FRACTION * avail:
        src = scenario.source or "scenario"
        if est.outputs >= est.setup:
            where = f"{src}: solver.output_step"
            what = (f"{est.samples:.3g} output samples x {est.per_sample} values (t_end {scenario.solver.t_end:g} s "
                    f"/ output_step {scenario.solver.output_step:g} s) take {_gb(est.outputs)}; raise "
                    "solver.output_step")
        else:
            spec = scenario.bodies[est.largest_body]
            where = f"{getattr(spec, 'source', '') or src}: bodies.{est.largest_body}.shapes"
            from .shapes import SHAPES
            hint = getattr(SHAPES[spec.shapes.type_name], "setup_hint", "its invariants grow with n_f^2; use fewer "
                           "modes")
            what = (f"the set-up of body '{est.largest_body}' with {est.largest_n_f} elastic coordinates takes "
                    f"{_gb(est.setup)} ({hint})")
        raise ModelError(f"{where}: this run needs about {_gb(est.total)} of memory and {_gb(avail)} is "
                         f"available: {what}")
    return est


@dataclass
class WorkEstimate:
    steps: float               # a lower bound
    omega: float               # rad/s, the fastest motion
    what: str                  # what moves that fast
    rhs_s: float               # one right-hand side (s), measured
    seconds: float             # steps x evaluations x rhs_s
    cycles: float = 0.0        # radians the fastest motion turns through over the run (ω t_end)

    def describe(self) -> str:
        if not self.rhs_s:                                  # exact propagation: no right-hand sides
            return (f"{self.steps:.3g} output steps by exact propagation (fastest motion {self.omega:.3g} rad/s: "
                    f"{self.what}), about {_duration(self.seconds)}")
        return (f"at least {self.steps:.3g} steps (fastest motion {self.omega:.3g} rad/s: {self.what}), about "
                f"{_duration(self.seconds)} at {self.rhs_s * 1e6:.0f} us per evaluation")


def _duration(s: float) -> str:
    if not math.isfinite(s):
        return "for ever"
    for unit, size in (("years", 365.25 * 86400), ("days", 86400), ("h", 3600), ("min", 60)):
        if s >= size:
            return f"{s / size:.3g} {unit}"
    return f"{s:.2g} s"


def work_estimate(model, problem, scenario, method: str | None = None) -> WorkEstimate:
    """A lower bound on the integration's cost (module docstring); ``method`` the integrator that will run
    (default: the scenario's)."""
    import scipy.linalg
    omega, what = 0.0, "nothing moves"
    for b in model.bodies:
        inv = getattr(b.dyn, "inv", None)
        if inv is None or not b.n_f:
            continue
        with np.errstate(all="ignore"):
            try:
                w2 = scipy.linalg.eigh(inv.k_ff, inv.m_ff, eigvals_only=True)
                w = math.sqrt(max(float(np.nanmax(w2)), 0.0))
            except (np.linalg.LinAlgError, ValueError):
                w = float("inf")
        if not math.isfinite(w) or w > omega:
            omega, what = w, f"the highest elastic mode of body '{b.name}'"
    spin = 0.0
    forcing = 0.0
    for drv, _, _ in model.drivers:
        if drv.is_rate:
            spin = max(spin, abs(float(drv.steady()[1])))
        forcing = max(forcing, float(drv.harmonic_frequency))
    fast = omega + spin
    if forcing > fast:
        fast, what = forcing, "a harmonic driver"
    sv = scenario.solver
    method = method or sv.method
    cycles = fast * sv.t_end if math.isfinite(fast) else float("inf")
    if method == "exact":
        samples = sv.t_end / sv.output_step
        return WorkEstimate(max(samples, 1.0), fast, what, 0.0, samples * 2e-6, cycles)
    if method == "generalized_alpha" and sv.step:
        steps = sv.t_end / sv.step
        evals = 3.0
    else:
        steps = sv.t_end * fast / DOP853_STABILITY if math.isfinite(fast) else float("inf")
        evals = float(EVALS_PER_STEP)
    y = np.array(problem.y0, float)
    t0 = time.perf_counter()
    n = 0
    while n < 5 or (time.perf_counter() - t0 < 0.005 and n < 200):
        problem.rhs(0.0, y)
        n += 1
    rhs_s = (time.perf_counter() - t0) / n
    seconds = steps * evals * rhs_s if math.isfinite(steps) else float("inf")
    return WorkEstimate(max(steps, 1.0), fast, what, rhs_s, seconds, cycles)


def check_work(est: WorkEstimate, source: str = "") -> WorkEstimate:
    """``ModelError`` (exit 2) for a run that cannot finish (beyond ``REFUSE_S``)."""
    if not est.cycles <= MAX_PHASE:
        raise ModelError(f"{source or 'scenario'}: this run cannot be resolved: its fastest motion ({est.omega:.3g} "
                         f"rad/s: {est.what}) turns through {est.cycles:.3g} rad over the run, beyond "
                         "what double precision can follow (1e14); check the model's sizes and units (a length or a "
                         "modulus off by orders of magnitude makes the fastest mode absurd)")
    if not est.seconds <= REFUSE_S:
        raise ModelError(f"{source or 'scenario'}: this run cannot finish: it needs {est.describe()}; check the model's sizes and units "
                         "(a length or a modulus off by orders of magnitude makes the fastest mode absurd), use "
                         "fewer modes, or solver.method: generalized_alpha with a step")
    return est
