"""Parameter sweeps: one scenario run for every combination of values of some of its keys.

A sweep is a list of *cases*, each the scenario with overrides (``flexmb.load``'s two forms, a dict
``{dotted.key: value}`` or a list of ``"KEY=VALUE"``, everywhere). Cases run on a local process pool
(``workers``), in this process (``workers=1``), or on a Dask distributed cluster (a ``client`` or a scheduler
address); every case writes its own run directory ``<out>/runs/<case>/`` (results.h5, summary.json, and
``outcome.json`` last, atomically). A sweep run again resumes: a case is read back instead of run only if its
outcome says ``finished`` (it ran to its end: complete, the simulation failed, or the model could not be
built; never an interrupted case, a lost one or an unexpected error) and its fingerprint is unchanged: the
hash of flexmb's version, the overrides, ``keep`` and the content of every file the scenario reads (the
scenario, its model files, mesh files: ``Scenario.inputs``). The outcomes gather into one dataset,
``<out>/sweep.h5``, that ``xarray.open_dataset(path, engine="h5netcdf")`` reads:

- one dimension per varied key, named by its dotted path, with the values in SI units as coordinates
  (pint's base units: rad/s for rpm, m for mm, Hz stays 1/s); with ``zip`` one dimension ``case`` along
  which every key is a coordinate;
- a dimension ``coordinate`` labelled ``<body>/<coordinate name>``;
- ``max_abs`` (varied dims..., coordinate): the largest |q_f| over the run (NaN where a case has none),
  ``status`` (the case's exit code: 0, 2 bad input, 3 the simulation failed, 1 anything else),
  ``message`` (text), ``case`` (the run directory's name), ``wall_time_s``.

A failing case is recorded and the sweep goes on. On the local pool a worker process that dies (killed,
out of memory, a crash) takes only its own case with it: the worker is replaced and the case runs again, at
most ``RETRIES`` times more, then it is recorded lost (status 1, message ``lost: ...``). SIGINT, SIGTERM and
SIGHUP stop the sweep in every mode (``SweepInterrupted``): the running cases are recorded interrupted, not
finished, and no sweep.h5 is written; a Dask scheduler that goes away stops it too (``SchedulerLost``).
Cases are deterministic, so the dataset is the same whatever the scheduler and the number of workers
(tested). The workers of a Dask cluster write into the output directory: they need to see the same file
system (true of a LocalCluster, of a cluster on shared storage).
"""
from __future__ import annotations

import hashlib
import itertools
import json
import os
import re
import signal
import threading
import time
import uuid
from collections import Counter, deque
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..errors import FlexmbError, ModelError, ScenarioError

OUTCOME = "outcome.json"
DATASET = "sweep.h5"
KEEP_GROUPS = ("bodies", "joints", "points", "forces", "constraints", "energy")
_NUMBER = re.compile(r"^\s*([-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?)\s*$")
_NUMBER_UNIT = re.compile(r"^\s*([-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?)\s*([A-Za-z/].*)?$")


# ---------------------------------------------------------------------------- what varies
@dataclass(frozen=True)
class Axis:
    """One varied key: the YAML texts given to the loader (``items``), their SI values (``values``: floats,
    or the texts themselves for non-numeric values) and the SI unit of those."""
    key: str
    items: tuple[str, ...]
    values: tuple
    unit: str

    @property
    def numeric(self) -> bool:
        return all(isinstance(v, float) for v in self.values)


def _si(item: str) -> tuple[object, str]:
    """(SI value, unit) of one item: a bare number, a number with a unit (pint's base units), or text."""
    from ..description.units import ureg
    if _NUMBER.match(item):
        return float(item), ""
    try:
        q = ureg.Quantity(item)
    except Exception:                                  # noqa: BLE001 - not a quantity: a text value
        return item, ""
    if not isinstance(q, ureg.Quantity):
        return float(q), ""
    b = q.to_base_units()
    return float(b.magnitude), f"{b.units:~}".replace(" ", "")


def parse_spec(spec) -> tuple[str, ...]:
    """The items of a SPEC: a range ``start:stop:count [unit]`` (both ends included) or a list
    ``a, b, c [unit]`` (a trailing unit applies to the bare numbers), or a Python list of values.

    Raises ``ValueError`` with what was expected and found.
    """
    def fail(detail=""):
        return ValueError("expected a list ('0, 2250, 10000 rpm') or a range start:stop:count "
                          f"('0:25000:51 rpm'){detail}, got {spec!r}")
    if isinstance(spec, (list, tuple)):
        if not spec:
            raise fail()
        return tuple(v if isinstance(v, str) else repr(float(v)) if isinstance(v, (int, float)) and
                     not isinstance(v, bool) else str(v) for v in spec)
    if isinstance(spec, bool) or not isinstance(spec, (str, int, float)):
        raise fail()
    if isinstance(spec, (int, float)):
        return (repr(float(spec)),)
    text = spec.strip()
    sep = ":" if ":" in text else ","
    parts = [p.strip() for p in text.split(sep)]
    if not parts or any(not p for p in parts):
        raise fail()
    last = _NUMBER_UNIT.match(parts[-1])
    unit = (last.group(2) or "").strip() if last else ""
    if unit:
        parts[-1] = last.group(1)
    if sep == ":":
        if len(parts) != 3 or not all(_NUMBER.match(p) for p in parts):
            raise fail()
        try:
            n = int(parts[2])
        except ValueError:
            raise fail(" (the count must be an integer)") from None
        a, b = float(parts[0]), float(parts[1])
        if n < 1 or (n == 1 and a != b):
            raise fail(" (count >= 2 for a range)")
        return tuple(f"{v!r} {unit}".strip() for v in np.linspace(a, b, n).tolist())
    return tuple(f"{p} {unit}" if unit and _NUMBER.match(p) else p for p in parts)


def parse_vary(text: str) -> Axis:
    """``KEY=SPEC`` -> ``Axis``; ValueError with the reason."""
    key, sep, spec = text.partition("=")
    key = key.strip()
    if not sep or not key or not spec.strip():
        raise ValueError(f"expected KEY=SPEC (e.g. drivers.spin.speed='0:10000:11 rpm'), got {text!r}")
    return make_axis(key, spec)


def key_overrides(key: str, value) -> list[str]:
    """``KEY=VALUE`` overrides of one axis value: a key may name several scenario keys separated by commas
    (``forces.left.stiffness,forces.right.stiffness``), all set to the value (two bearings varied together)."""
    return [f"{k.strip()}={value}" for k in key.split(",")]


def make_axis(key: str, spec) -> Axis:
    items = parse_spec(spec)
    if len(set(items)) != len(items):
        raise ValueError(f"the values of {key} repeat: {', '.join(items)}")
    sis = [_si(i) for i in items]
    units = {u for v, u in sis if isinstance(v, float)}
    if len(units) > 1:
        raise ValueError(f"the values of {key} have different units ({', '.join(sorted(units))}): give one unit")
    return Axis(key, items, tuple(v for v, _ in sis), units.pop() if units else "")


@dataclass(frozen=True)
class Case:
    """One run: its index, run directory name, its own overrides (``KEY=VALUE``: the varied keys' values;
    the sweep's common overrides are applied before them) and position in the grid."""
    index: int
    name: str
    overrides: tuple[str, ...]
    position: tuple[int, ...]


def plan(axes: list[Axis], *, zip_axes: bool = False, base=()) -> list[Case]:
    """The cases: every combination of the axes' values (the first axis slowest), or with ``zip_axes``
    the i-th value of every axis together (equal lengths required); each case's overrides are ``base``
    (``KEY=VALUE`` for every case) followed by its own values."""
    if not axes:
        raise ValueError("nothing to vary: give at least one --vary KEY=SPEC")
    keys = [a.key for a in axes]
    if len(set(keys)) != len(keys):
        raise ValueError(f"a key is varied twice: {', '.join(keys)}")
    if zip_axes:
        n = {len(a.items) for a in axes}
        if len(n) != 1:
            raise ValueError("--zip pairs the values: every --vary needs as many values, got "
                             + ", ".join(f"{a.key}: {len(a.items)}" for a in axes))
        positions = [(i,) for i in range(n.pop())]
        combos = [tuple(a.items[i] for a in axes) for (i,) in positions]
    else:
        positions = list(itertools.product(*(range(len(a.items)) for a in axes)))
        combos = [tuple(a.items[i] for a, i in zip(axes, p)) for p in positions]
    width = max(4, len(str(len(positions) - 1)))
    return [Case(k, f"case{k:0{width}d}", tuple(base) + tuple(o for a, v in zip(axes, combo)
                                                               for o in key_overrides(a.key, v)), pos)
            for k, (pos, combo) in enumerate(zip(positions, combos))]


def validate(scenario_path, base_overrides, axes: list[Axis]) -> None:
    """Load the scenario with each value of each key alone (the others at the scenario's own values):
    a bad key or value stops the sweep before any case runs (``ScenarioError``: the loader's lines,
    prefixed with the --vary it came from). ``base_overrides``: either form (``override_pairs``)."""
    from ..scenario import load_scenario
    base = override_pairs(base_overrides)
    for a in axes:
        for item in a.items:
            try:
                load_scenario(scenario_path, loadable(base, _split(key_overrides(a.key, item))))
            except (ScenarioError, ModelError) as exc:
                lines = getattr(exc, "problems", None) or str(exc).splitlines()
                raise ScenarioError([f"--vary {a.key}={item}: {line.replace(f'--set {a.key}', a.key, 1)}"
                                     for line in lines]) from None


# ---------------------------------------------------------------------------- overrides
def override_pairs(overrides) -> tuple[tuple[str, object], ...]:
    """The overrides in either of ``load_scenario``'s two forms as ``(key, value)`` pairs, in order.

    Parameters
    ----------
    overrides : dict, list of str, str or None
        ``{dotted.key: value}`` (text values are YAML, anything else is used as it is) or ``["KEY=VALUE",
        ...]`` (the CLI's ``--set``; VALUE is YAML text; one string alone is a list of one), exactly as
        ``flexmb.load`` takes them.

    Returns
    -------
    tuple of (str, object)
        The keys stripped, the values as given (a list item's VALUE stays text): the pairs mean to the loader
        what ``overrides`` means.

    Raises
    ------
    ScenarioError
        One line per item that is not ``KEY=VALUE``, or a value of another type.
    """
    from ..description.units import show_value
    if overrides is None:
        return ()
    if isinstance(overrides, Mapping):
        return tuple((str(k).strip(), v) for k, v in overrides.items())
    if isinstance(overrides, str):
        overrides = [overrides]
    if not isinstance(overrides, (list, tuple)):
        raise ScenarioError([f"overrides: expected a dict {{dotted.key: value}} or a list of 'KEY=VALUE' strings, "
                             f"got {type(overrides).__name__} {show_value(overrides)}"])
    pairs, bad = [], []
    for item in overrides:
        if not isinstance(item, str) or "=" not in item:
            bad.append(f"--set {show_value(item)}: expected KEY=VALUE (e.g. drivers.spin.speed='10000 rpm')")
            continue
        k, v = item.split("=", 1)
        pairs.append((k.strip(), v))
    if bad:
        raise ScenarioError(bad)
    return tuple(pairs)


def loadable(*groups) -> dict:
    """One dict for ``load_scenario`` from groups of ``(key, value)`` pairs, applied in order: a key given
    again takes its later value and its later place (as a later ``--set`` of the same key wins)."""
    out: dict = {}
    for pairs in groups:
        for k, v in pairs:
            out.pop(k, None)
            out[k] = v
    return out


def _split(items) -> tuple[tuple[str, str], ...]:
    """``KEY=VALUE`` strings of an axis -> pairs (the keys are checked when the axis is made)."""
    return tuple((k.strip(), v) for k, _, v in (s.partition("=") for s in items))


# ---------------------------------------------------------------------------- one case
def fingerprint(scenario_path, overrides, inputs, keep: str = "all") -> str:
    """What a case's result depends on, hashed (SHA-256, hex): flexmb's version, the scenario file's absolute
    path, the overrides (either form, ``override_pairs``), the content of every file the loader read for the
    case (``Scenario.inputs``: the scenario, its model files, mesh files; their SHA-256) and ``keep``."""
    from .._version import __version__
    doc = {"flexmb": __version__, "scenario": os.path.abspath(os.fspath(scenario_path)),
           "overrides": [[k, v] for k, v in loadable(override_pairs(overrides)).items()],
           "inputs": [[str(p), str(h)] for p, h in inputs], "keep": keep}
    return hashlib.sha256(json.dumps(doc, default=repr, sort_keys=True).encode()).hexdigest()


def _recorded(case_dir: Path) -> dict | None:
    try:
        out = json.loads((Path(case_dir) / OUTCOME).read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None
    return out if isinstance(out, dict) else None


def finished(case_dir: Path, fingerprint: str | None) -> dict | None:
    """The recorded outcome of a case that finished with this fingerprint, or None (no outcome, another
    fingerprint, or a case recorded as not finished: interrupted, an unexpected error, an unreadable
    scenario; an outcome file of flexmb < 0.6.1 has no ``finished`` and counts as not finished)."""
    out = _recorded(case_dir)
    if out is None or out.get("finished") is not True or fingerprint is None:
        return None
    return out if out.get("fingerprint") == fingerprint else None


def resumable(scenario_path, overrides, case_dir, keep: str = "all") -> dict | None:
    """The outcome of a case to read back instead of running it: recorded finished, with the fingerprint the
    case has now (the scenario loaded again with its overrides: every file it reads hashed as it is now).
    None when there is none or anything it depends on changed (or the case no longer loads)."""
    from ..scenario import load_scenario
    out = _recorded(case_dir)
    if out is None or out.get("finished") is not True:
        return None
    overrides = loadable(override_pairs(overrides))
    try:
        sc = load_scenario(scenario_path, overrides)
    except (ScenarioError, ModelError):
        return None
    return finished(case_dir, fingerprint(scenario_path, overrides, sc.inputs, keep))


def _one_line(exc) -> str:
    return " ".join("; ".join(getattr(exc, "problems", None) or str(exc).splitlines()).split())


def _record(case_dir: Path, out: dict) -> dict:
    """Write the outcome file atomically (temporary file + rename: ``flexmb.results.data.atomic_write``); NaN is
    written as null. The outcome file is the last file a case writes."""
    from ..run.output import _write_json
    case_dir.mkdir(parents=True, exist_ok=True)
    clean = dict(out, max_abs={k: (v if v is not None and np.isfinite(v) else None)
                               for k, v in out.get("max_abs", {}).items()},
                 overrides=json.loads(json.dumps(out.get("overrides", {}), default=repr)))
    w = clean.get("wall_time_s")
    clean["wall_time_s"] = w if w is not None and np.isfinite(w) else None
    _write_json(clean, case_dir / OUTCOME)
    return dict(out, resumed=False)


def run_case(scenario_path: str, overrides, case_dir: str, keep: str = "all") -> dict:
    """Run one case in this process and record it in ``case_dir/outcome.json``.

    Parameters
    ----------
    scenario_path : str
        The scenario file.
    overrides : dict or list of str
        The case's overrides, either form (``override_pairs``).
    case_dir : str
        Its run directory: outcome.json first says the case is running (not finished), then results.h5 and
        summary.json are written (or the partial files of a failed or interrupted run), then outcome.json
        again, last and atomically, with the outcome.
    keep : str
        The histories results.h5 keeps (``check_keep``).

    Returns
    -------
    dict
        ``{status, message, max_abs, wall_time_s, fingerprint, overrides, finished, resumed}``: ``status`` the
        case's exit code (0 complete, 2 bad input, 3 the simulation failed, 1 anything else), ``max_abs``
        ``{'body/coordinate': m or rad}``, ``finished`` whether a later run may read it back instead of running
        it (true for 0, 3 and a model the loader read but could not build; false for 1 and for a scenario that
        did not load). A case already finished with the same fingerprint is read back (``resumed``). Never
        raises for a failing case: the failure is the outcome.

    Raises
    ------
    KeyboardInterrupt
        Ctrl-C (or SIGTERM/SIGHUP, turned into it by the sweep) during the case: recorded first as interrupted
        (``finished`` false, status 130, what was integrated in results.partial.h5 with status
        'interrupted'), never as finished.
    """
    from ..run.engine import simulate
    from ..errors import SimulationFailed
    from ..run.output import PARTIAL_RESULTS, write_partial, write_run, _write_json
    from ..scenario import load_scenario
    case_dir = Path(case_dir)
    overrides = loadable(override_pairs(overrides))
    t0 = time.perf_counter()

    def outcome(status, message, max_abs=None, *, fp=None, done=True):
        return {"status": status, "message": message, "max_abs": max_abs or {},
                "wall_time_s": time.perf_counter() - t0, "fingerprint": fp, "overrides": overrides,
                "finished": done}

    fp = None
    try:
        try:
            sc = load_scenario(scenario_path, overrides)
        except (ScenarioError, ModelError) as exc:     # which files it reads is unknown: never read back
            (case_dir / OUTCOME).unlink(missing_ok=True)
            return _record(case_dir, outcome(2, _one_line(exc), done=False))
        fp = fingerprint(scenario_path, overrides, sc.inputs, keep)
        done = finished(case_dir, fp)
        if done is not None:
            return dict(done, resumed=True)
        _record(case_dir, outcome(1, f"running since {time.strftime('%Y-%m-%d %H:%M:%S')} in process "
                                     f"{os.getpid()}; not finished", fp=fp, done=False) | {"running": True})
        try:
            res = simulate(sc)
        except SimulationFailed as exc:
            message, max_abs = " ".join(str(exc).split()), {}
            if exc.partial is not None:
                exc.partial.status, exc.partial.message = "failed", exc.partial.message or message
                max_abs = _max_abs(exc.partial)
                write_partial(_kept(exc.partial, keep), case_dir)
            return _record(case_dir, outcome(3, message, max_abs, fp=fp))
        if res.status == "interrupted":
            message = (f"interrupted at t = {res.time_reached:.6g} s of {res.t_end:.6g} s; not finished: "
                       "the next run of the sweep runs it again")
            if len(res.time):
                res.message = res.message or "interrupted"
                write_partial(_kept(res, keep), case_dir)
                message += f" (what was integrated is in {PARTIAL_RESULTS}, status 'interrupted')"
            _record(case_dir, outcome(130, message, _max_abs(res), fp=fp, done=False))
            raise _Recorded
        max_abs = _max_abs(res)
        if keep == "none":                  # summary.json only; no other run's histories left beside it
            case_dir.mkdir(parents=True, exist_ok=True)
            _write_json(res.summary(), case_dir / "summary.json")
            for stale in ("results.h5", PARTIAL_RESULTS, "summary.partial.json"):
                (case_dir / stale).unlink(missing_ok=True)
        else:
            write_run(_kept(res, keep), case_dir, plots=False, animation=False)
        return _record(case_dir, outcome(0, "; ".join(res.warnings), max_abs, fp=fp))
    except _Recorded:
        raise KeyboardInterrupt from None
    except KeyboardInterrupt:
        _record(case_dir, outcome(130, "interrupted before its integration ended; not finished: the next run "
                                       "of the sweep runs it again", fp=fp, done=False))
        raise
    except (ScenarioError, ModelError) as exc:          # the model did not build: deterministic, read back
        return _record(case_dir, outcome(2, _one_line(exc), fp=fp))
    except Exception as exc:                   # noqa: BLE001 - a case's failure is its outcome
        return _record(case_dir, outcome(1, f"{type(exc).__name__}: {' '.join(str(exc).split())}", fp=fp,
                                         done=False))


class _Recorded(Exception):
    """Internal: the interrupted case is recorded; ``run_case`` raises KeyboardInterrupt."""


def _max_abs(res) -> dict:
    out = {}
    for body, br in res.bodies.items():
        q = np.asarray(br.q_f, float)
        for i, name in enumerate(br.names):
            col = q[:, i]
            col = col[np.isfinite(col)]
            out[f"{body}/{name}"] = float(np.abs(col).max()) if col.size else float("nan")
    return out


def _kept(res, keep: str):
    """The results with only the histories ``keep`` asks for: 'all', or a comma list of groups (the time
    is always kept; 'none' writes no results.h5 at all, only summary.json)."""
    if keep in ("all", "none"):
        return res
    groups = {g.strip() for g in keep.split(",")}
    for g in KEEP_GROUPS:
        if g not in groups:
            setattr(res, g, {} if g != "energy" else None)
    return res


def check_keep(keep: str) -> str:
    if keep in ("all", "none"):
        return keep
    bad = [g for g in keep.split(",") if g.strip() not in KEEP_GROUPS]
    if bad or not keep.strip():
        raise ValueError(f"--keep: expected all, none or a comma list of {', '.join(KEEP_GROUPS)}, got {keep!r}")
    return keep


# ---------------------------------------------------------------------------- stopping
SIGNALS = tuple(getattr(signal, n) for n in ("SIGINT", "SIGTERM", "SIGHUP") if hasattr(signal, n))
RETRIES = 2           # a case whose worker process dies runs again at most this many times, then it is lost
GRACE_S = 10.0        # after a stop signal, how long the workers get to record their cases interrupted
START_FAILURES = 3    # worker processes dying as they start (per worker once one started): the pool gives up


class SweepInterrupted(KeyboardInterrupt):
    """Ctrl-C, SIGTERM or SIGHUP stopped a sweep. ``signal``: its name; ``finished``: the cases finished and
    on disk (read back by the next run); ``interrupted``: the cases that were running, recorded interrupted
    (not finished); ``total``; ``out_dir``. No sweep.h5 is written; running the sweep again resumes."""

    def __init__(self, signal_name: str, finished: int, interrupted: int, total: int, out_dir, *,
                 how: str = "recorded interrupted (not finished)"):
        self.signal, self.finished, self.interrupted, self.total = signal_name, finished, interrupted, total
        self.out_dir, self.how = Path(out_dir), how
        super().__init__(self.line())

    def line(self) -> str:
        return (f"interrupted ({self.signal}): {self.finished} of {self.total} cases finished and kept in "
                f"{self.out_dir / 'runs'}; {self.interrupted} running case(s) {self.how}; sweep.h5 not written; "
                "run the same sweep again to resume")


class SchedulerLost(FlexmbError):
    """The Dask scheduler went away during a sweep: the cases it had are lost. ``finished``, ``total``,
    ``out_dir``, ``address``. No sweep.h5 is written; running the sweep again resumes."""

    def __init__(self, address: str, finished: int, total: int, out_dir, reason: str):
        self.address, self.finished, self.total, self.out_dir = address, finished, total, Path(out_dir)
        super().__init__(
            f"lost the Dask scheduler {address} ({reason}): {finished} of {total} cases finished and kept in "
            f"{self.out_dir / 'runs'}; sweep.h5 not written; start the scheduler again (or leave out the "
            "scheduler to use the local pool) and run the same sweep again to resume")


class stop_on_signals:
    """Context manager: SIGINT, SIGTERM and SIGHUP raise ``KeyboardInterrupt`` in the main thread (a signal
    that was ignored when it was entered, as under ``nohup``, stays ignored); ``signal`` holds the name of the
    first one received. Entered again while active (or outside the main thread) it changes nothing and gives
    the active one."""
    _active = None

    def __init__(self):
        self.signal = None
        self._old = {}

    def __enter__(self):
        if stop_on_signals._active is not None:
            return stop_on_signals._active
        if threading.current_thread() is not threading.main_thread():
            return self
        for s in SIGNALS:
            old = signal.getsignal(s)
            if old is not signal.SIG_IGN:
                self._old[s] = signal.signal(s, self._handler)
        stop_on_signals._active = self
        return self

    def _handler(self, signum, frame):
        self.signal = self.signal or signal.Signals(signum).name
        raise KeyboardInterrupt(self.signal)

    def __exit__(self, *exc):
        if stop_on_signals._active is self:
            for s, old in self._old.items():
                signal.signal(s, old)
            self._old.clear()
            stop_on_signals._active = None
        return False


# ---------------------------------------------------------------------------- the local pool
def _pool_context():
    """Worker processes forked from a server that has imported the engine once ('forkserver', preloaded:
    a worker starts in milliseconds and never shares a parent's threads); 'spawn' where there is none."""
    import multiprocessing
    try:
        ctx = multiprocessing.get_context("forkserver")
    except ValueError:                              # not on this platform
        return multiprocessing.get_context("spawn")
    ctx.set_forkserver_preload(["flexmb.analysis.sweep", "flexmb.run.engine", "flexmb.scenario", "flexmb.run.output"])
    return ctx


def _worker_main(conn) -> None:
    """A pool worker: run ``(function, args)`` jobs from ``conn`` until it closes or sends None. A stop signal
    (SIGINT, SIGTERM, SIGHUP, unless ignored when the worker started; SIGUSR1: the parent's stop request)
    interrupts the running case once and is ignored between cases: the parent decides when the pool stops.
    Sends ``('ready', pid)`` once started, then replies ``('done', outcome)``, ``('interrupted', None)`` or
    ``('error', text)`` to each job."""
    armed = [False]

    def stop(signum, frame):
        if armed[0]:
            armed[0] = False
            raise KeyboardInterrupt(signal.Signals(signum).name)
    for s in SIGNALS:
        if signal.getsignal(s) is not signal.SIG_IGN:
            signal.signal(s, stop)
    if hasattr(signal, "SIGUSR1"):
        signal.signal(signal.SIGUSR1, stop)
    try:
        conn.send(("ready", os.getpid()))
    except (OSError, ValueError):
        return
    while True:
        try:
            job = conn.recv()
        except (EOFError, OSError):
            return
        if job is None:
            return
        fn, args = job
        try:
            try:
                armed[0] = True
                reply = ("done", fn(*args))
            finally:
                armed[0] = False
        except KeyboardInterrupt:
            reply = ("interrupted", None)
        except BaseException as exc:               # noqa: BLE001 - reported, the worker goes on
            reply = ("error", f"{type(exc).__name__}: {' '.join(str(exc).split())}")
        try:
            conn.send(reply)
        except (OSError, ValueError):
            return


class _Worker:
    """One pool process, its end of the pipe and the case it runs (an index, or None when idle)."""

    def __init__(self, ctx):
        self.conn, child = ctx.Pipe()
        self.proc = ctx.Process(target=_worker_main, args=(child,), daemon=True, name="flexmb-sweep-worker")
        self.proc.start()
        child.close()
        self.case = None
        self.ready = False                 # it said it started (a death before that is no case's fault)

    def receive(self):
        """The worker's reply to its job; ``"pending"`` while it has none yet and lives; None if it died
        without one."""
        try:
            while self.conn.poll(0):
                msg = self.conn.recv()
                if msg[0] == "ready":
                    self.ready = True
                    continue
                return msg
        except (EOFError, OSError):
            return None
        return "pending" if self.proc.is_alive() else None

    def died_how(self) -> str:
        self.proc.join(1.0)
        code = self.proc.exitcode
        if code is None:
            return "stopped answering"
        if code < 0:
            try:
                return f"killed by {signal.Signals(-code).name}"
            except ValueError:
                return f"killed by signal {-code}"
        return f"exited with code {code}"

    def close(self, *, kill: bool = False) -> None:
        if self.proc.is_alive() and not kill:
            try:
                self.conn.send(None)
            except (OSError, ValueError):
                pass
            self.proc.join(2.0)
        if self.proc.is_alive():
            self.proc.kill()
            self.proc.join(2.0)
        self.conn.close()


def _lost(deaths: int, how: str) -> dict:
    """The outcome of a case whose worker process died ``deaths`` times (not written: the next run runs it)."""
    return {"status": 1, "message": f"lost: its worker process died {deaths} time(s) running it (last: {how}); "
                                    "not finished: the next run of the sweep runs it again",
            "max_abs": {}, "wall_time_s": float("nan"), "resumed": False, "finished": False, "lost": True}


def _error(text: str) -> dict:
    return {"status": 1, "message": text, "max_abs": {}, "wall_time_s": float("nan"), "resumed": False,
            "finished": False}


def _run_pool(fn, jobs: dict, n: int, done, *, retries: int = RETRIES) -> None:
    """Run ``fn(*jobs[i])`` for every i on ``n`` worker processes, ``done(i, outcome)`` as each ends. A worker
    that dies takes only its own case with it: the worker is replaced and the case runs again, at most
    ``retries`` times more, then it is lost (``_lost``). A stop signal (``KeyboardInterrupt`` here, or a
    worker reporting its case interrupted): no more cases start, the running ones are asked to stop and get
    ``GRACE_S`` to record themselves interrupted (a second signal cuts that short), then the workers are
    killed; raises ``_Stopped`` with the cases that were running."""
    from multiprocessing.connection import wait
    ctx = _pool_context()
    pending = deque(jobs)
    deaths: Counter = Counter()
    workers: list[_Worker] = []
    stopped: list = []                                # cases their workers reported interrupted
    failed_starts: list = []                          # how the workers that died starting died
    started = [False]                                 # whether any worker of this pool started

    def start(w, i) -> bool:
        try:
            w.conn.send((fn, jobs[i]))
        except (OSError, ValueError):                # the worker is gone: the caller replaces it
            return False
        except Exception as exc:                   # noqa: BLE001 - cannot be pickled: the case's failure
            done(i, _error(f"cannot send the case to a worker: {type(exc).__name__}: {exc}"))
            return True
        w.case = i
        return True

    try:
        while pending or any(w.case is not None for w in workers):
            for w in list(workers):                   # idle workers that died are replaced
                if w.case is None and not w.proc.is_alive():
                    workers.remove(w)
                    w.close(kill=True)
            while pending and (len(workers) < n or any(w.case is None for w in workers)):
                w = next((w for w in workers if w.case is None), None)
                if w is None:
                    w = _Worker(ctx)
                    workers.append(w)
                i = pending.popleft()
                if not start(w, i):
                    pending.appendleft(i)
                    workers.remove(w)
                    w.close(kill=True)
            busy = [w for w in workers if w.case is not None]
            if not busy:
                continue
            ready = set(wait([w.conn for w in busy] + [w.proc.sentinel for w in busy]))
            for w in busy:
                if w.conn not in ready and w.proc.sentinel not in ready:
                    continue
                reply, i = w.receive(), w.case
                started[0] = started[0] or w.ready
                if reply == "pending":
                    continue
                if reply is None:                     # the worker died with the case
                    w.case = None
                    how = w.died_how()
                    workers.remove(w)
                    w.close(kill=True)
                    if not w.ready:                   # it died starting: the pool's failure, not the case's
                        pending.appendleft(i)
                        failed_starts.append(how)
                        if len(failed_starts) >= START_FAILURES * (n if started[0] else 1):
                            raise PoolFailed(failed_starts)
                        continue
                    deaths[i] += 1
                    if deaths[i] <= retries:
                        pending.appendleft(i)
                    else:
                        done(i, _lost(deaths[i], how))
                    continue
                kind, value = reply
                w.case = None
                if kind == "interrupted":             # someone stopped this case: the sweep stops
                    stopped.append(i)
                    raise KeyboardInterrupt("a worker was interrupted")
                done(i, value if kind == "done" else _error(f"the case's worker failed: {value}"))
    except KeyboardInterrupt:
        running = stopped + _stop_workers(workers, done)
        raise _Stopped(running) from None
    finally:
        for w in workers:
            w.close(kill=w.case is not None)


class PoolFailed(FlexmbError):
    """The local pool's worker processes die as they start (``START_FAILURES`` times with none started, or that
    many per worker): no case can run there. ``how``: how each died."""

    def __init__(self, how):
        self.how = list(how)
        super().__init__(
            f"the local pool's worker processes die as they start ({len(self.how)} times, last: {self.how[-1]}); "
            "nothing was run there. In a script, start the sweep under `if __name__ == '__main__':` (the workers "
            "import the main module); or run the cases in this process (workers=1, --workers 1)")


class _Stopped(Exception):
    """Internal: the pool stopped on a signal; ``running``: the cases that were running."""

    def __init__(self, running):
        super().__init__(running)
        self.running = running


def _stop_workers(workers, done) -> list:
    """Ask the busy workers to stop (SIGUSR1, or SIGINT without it) and collect their replies for at most
    ``GRACE_S`` (a case that finished meanwhile is ``done``); returns the cases that were running."""
    from multiprocessing.connection import wait
    busy = [w for w in workers if w.case is not None]
    running = [w.case for w in busy]
    ask = getattr(signal, "SIGUSR1", signal.SIGINT)
    for w in busy:
        try:
            os.kill(w.proc.pid, ask)
        except OSError:
            pass
    deadline = time.monotonic() + GRACE_S
    try:
        while busy and time.monotonic() < deadline:
            ready = set(wait([w.conn for w in busy] + [w.proc.sentinel for w in busy],
                             timeout=max(0.0, deadline - time.monotonic())))
            for w in [w for w in busy if w.conn in ready or w.proc.sentinel in ready]:
                reply = w.receive()
                if reply == "pending":
                    continue
                if reply is not None and reply[0] == "done":
                    done(w.case, reply[1])
                    running.remove(w.case)
                busy.remove(w)
                if reply is not None:
                    w.case = None
    except KeyboardInterrupt:                         # a second signal: stop waiting
        pass
    return running


# ---------------------------------------------------------------------------- running many
def _connect(scheduler, where="--scheduler"):
    """A ``distributed.Client`` for an address; ``ScenarioError`` (exit 2) if it cannot connect. ``where``
    names where the address came from (the option, or the scenario's ``dask.scheduler``)."""
    try:
        from distributed import Client
    except ImportError:
        raise ScenarioError([f"{where}: Dask distributed is not installed: pip install 'flexmb[dask]'"]) from None
    try:
        return Client(scheduler, timeout="5s")
    except Exception as exc:                   # noqa: BLE001 - any failure to connect is bad input
        raise ScenarioError([f"{where} {scheduler}: cannot reach a Dask scheduler there "
                             f"({type(exc).__name__}: {' '.join(str(exc).split())})"]) from None


def _scheduler_gone(client, exc) -> str | None:
    """Why the cluster lost a case, if it is the scheduler that went away (else None: the case's own loss)."""
    if getattr(exc, "reason", None) == "scheduler-connection-lost":
        return "the connection to it was lost"
    status = str(getattr(client, "status", "running"))
    if status not in ("running", "Status.running"):
        return f"the client is {status.split('.')[-1]}"
    return None


def execute(scenario_path, cases: list[Case], out_dir: Path, *, keep="all", workers=None, client=None,
            progress=None, overrides=(), retries: int = RETRIES) -> list[dict]:
    """Run the cases (reading back the finished ones, ``resumable``) and return their outcomes in case order.

    ``overrides``: applied to every case before its own (either form). ``progress(done, total, failed)`` after
    each case. On the local pool a case whose worker process dies runs again (``retries`` times at most), then
    is recorded lost (status 1, ``lost``); the other workers' cases go on.

    Raises
    ------
    SweepInterrupted
        On SIGINT/SIGTERM/SIGHUP (``stop_on_signals``) or a KeyboardInterrupt from ``progress``: the sweep
        stops in every mode; the running cases are recorded interrupted (not finished) in this process and on
        the local pool; on Dask they are cancelled.
    SchedulerLost
        The Dask scheduler went away.
    PoolFailed
        The local pool's worker processes die as they start.
    """
    scenario_path = os.fspath(scenario_path)
    runs = Path(out_dir) / "runs"
    base = override_pairs(overrides)
    args = [(scenario_path, loadable(base, _split(c.overrides)), os.fspath(runs / c.name), keep) for c in cases]
    outcomes: list[dict | None] = [None] * len(cases)
    failed = [0]

    def record(i, outcome):
        outcomes[i] = outcome
        failed[0] += bool(outcome["status"])
        tick()

    def tick():
        if progress is not None:
            progress(sum(o is not None for o in outcomes), len(cases), failed[0])

    with stop_on_signals() as stop:
        running = [0, "recorded interrupted (not finished)"]
        try:
            todo = []
            for i, a in enumerate(args):                  # finished cases are read, not sent anywhere
                done = resumable(*a)
                if done is not None:
                    outcomes[i] = dict(done, resumed=True)
                    failed[0] += bool(done["status"])
                else:
                    todo.append(i)
            tick()
            if not todo:
                return outcomes
            fn = run_case                     # looked up now: a test may monkeypatch flexmb.analysis.sweep.run_case
            if client is not None:
                _execute_dask(client, fn, cases, args, todo, record, outcomes, out_dir, running)
            elif (workers or os.cpu_count() or 1) == 1:
                for i in todo:
                    running[0] = 1
                    outcome = fn(*args[i])
                    running[0] = 0
                    record(i, outcome)
            else:
                try:
                    _run_pool(fn, {i: args[i] for i in todo}, min(workers or os.cpu_count() or 1, len(todo)),
                              record, retries=retries)
                except _Stopped as exc:
                    running[0] = len(exc.running)
                    raise KeyboardInterrupt from None
        except KeyboardInterrupt as exc:
            if isinstance(exc, SweepInterrupted):
                raise
            raise SweepInterrupted(stop.signal or "Ctrl-C", sum(1 for o in outcomes if o and o.get("finished")),
                                   running[0], len(cases), out_dir, how=running[1]) from None
    return outcomes


def _execute_dask(client, fn, cases, args, todo, record, outcomes, out_dir, running) -> None:
    from distributed import as_completed
    address = str(getattr(getattr(client, "scheduler", None), "address", None) or "?")
    token = uuid.uuid4().hex[:12]                 # keys of this call only: never another sweep's result
    futures = {client.submit(fn, *args[i], pure=False, key=f"flexmb-{cases[i].name}-{token}"): i for i in todo}
    try:
        for fut in as_completed(futures):
            i = futures[fut]
            try:
                outcome = fut.result()
            except Exception as exc:            # noqa: BLE001 - the cluster lost the case (or the scheduler)
                gone = _scheduler_gone(client, exc)
                if gone is not None:
                    raise SchedulerLost(address, sum(1 for o in outcomes if o and o.get("finished")),
                                        len(cases), out_dir, gone) from None
                outcome = _error(f"lost: the cluster lost it ({type(exc).__name__}: {' '.join(str(exc).split())}); "
                                 "not finished: the next run of the sweep runs it again")
                outcome["lost"] = True
            record(i, outcome)
    except KeyboardInterrupt:
        running[:] = [sum(1 for f in futures if not f.done()), "cancelled on the cluster (not finished)"]
        raise
    finally:
        for fut in futures:
            if not fut.done():
                fut.cancel()


# ---------------------------------------------------------------------------- the dataset
def dataset(axes: list[Axis], cases: list[Case], outcomes: list[dict], *, zip_axes=False, attrs=None):
    """The xarray Dataset of a sweep (module docstring)."""
    import xarray as xr
    names: list[str] = []
    for o in outcomes:
        for k in o["max_abs"]:
            if k not in names:
                names.append(k)
    if zip_axes:
        dims = ["case_index"]
        shape = (len(cases),)
    else:
        dims = [a.key for a in axes]
        shape = tuple(len(a.items) for a in axes)
    max_abs = np.full(shape + (len(names),), np.nan)
    status = np.full(shape, 1, dtype=np.int64)
    message = np.full(shape, "", dtype=object)
    case = np.full(shape, "", dtype=object)
    wall = np.full(shape, np.nan)
    for c, o in zip(cases, outcomes):
        at = c.position
        for j, k in enumerate(names):
            v = o["max_abs"].get(k)
            max_abs[at + (j,)] = np.nan if v is None else v
        w = o.get("wall_time_s")
        status[at], message[at], case[at], wall[at] = int(o["status"]), o["message"], c.name, np.nan if w is None else w
    coords = {"coordinate": ("coordinate", np.array(names, dtype=object))}
    for i, a in enumerate(axes):
        vals = np.array(a.values, float) if a.numeric else np.array(a.values, dtype=object)
        dim = dims[0] if zip_axes else a.key
        coords[a.key] = (dim, vals, {"units": a.unit or "1", "given_as": json.dumps(list(a.items))})
    ds = xr.Dataset(
        {"max_abs": (dims + ["coordinate"], max_abs, {"units": "m or rad (the coordinate's own)",
                                                    "long_name": "largest |q_f| over the run"}),
         "status": (dims, status, {"long_name": "exit code of the case: 0 ok, 2 bad input, 3 simulation failed, 1 other"}),
         "message": (dims, message.astype(str)),
         "case": (dims, case.astype(str), {"long_name": "run directory under runs/"}),
         "wall_time_s": (dims, wall)},
        coords=coords, attrs=dict(attrs or {}))
    return ds


def write_dataset(ds, path: Path) -> Path:
    """Write all or nothing (``flexmb.files.storage.atomic_write``: a temporary file renamed into place)."""
    from ..files.storage import atomic_write
    return atomic_write(Path(path), lambda tmp: ds.to_netcdf(tmp, engine="h5netcdf", invalid_netcdf=True),
                        mode="path")


def _save_figure(fig, path) -> Path:
    """``fig`` as the PNG ``path``, written all or nothing."""
    from ..files.storage import atomic_write
    return atomic_write(Path(path), lambda f: fig.savefig(f, format="png"))


def plot_sweep(ds, path: Path, *, title: str = "") -> Path:
    """Amplitude against the varied key(s): one key (or zipped): lines of max |q_f| per coordinate (up to
    8, the largest); two or more keys: a map over the first two of the largest coordinate's max |q_f|
    (the maximum over any further keys). Failed cases are marked with crosses."""
    from matplotlib.figure import Figure
    fig = Figure(figsize=(9, 5), dpi=150)
    ax = fig.add_subplot(1, 1, 1)
    keys = [k for k in ds.coords if k != "coordinate"]
    dims = [d for d in ds["status"].dims]
    m = ds["max_abs"]
    order = np.argsort(-np.nan_to_num(m.max(dim=dims).values, nan=-1.0))
    scale, unit = 1e3, "mm"
    if len(dims) == 1:
        key = keys[0] if len(keys) == 1 else dims[0]
        x = ds[key].values if np.issubdtype(ds[key].dtype, np.number) else np.arange(ds.sizes[dims[0]])
        for j in order[:8]:
            ax.plot(x, m.isel(coordinate=j).values * scale, marker="o", ms=3, label=str(ds["coordinate"].values[j]))
        bad = ds["status"].values != 0
        if bad.any():
            ax.plot(x[bad], np.zeros(bad.sum()), "rx", ms=8, label="failed case (status != 0)")
        ax.set_xlabel(f"{key} ({ds[key].attrs.get('units', '')})")
        ax.set_ylabel(f"max |q_f| ({unit})")
        ax.legend(fontsize=7)
    else:
        j = int(order[0])
        z = m.isel(coordinate=j)
        extra = [d for d in dims[2:]]
        if extra:
            z = z.max(dim=extra)
        xk, yk = dims[1], dims[0]
        X, Y = ds[xk].values, ds[yk].values
        pc = ax.pcolormesh(X, Y, z.transpose(yk, xk).values * scale, shading="nearest")
        fig.colorbar(pc, ax=ax, label=f"max |{ds['coordinate'].values[j]}| ({unit})")
        st = ds["status"]
        if extra:
            st = st.max(dim=extra)
        bad = st.transpose(yk, xk).values != 0
        if bad.any():
            yy, xx = np.nonzero(bad)
            ax.plot(X[xx], Y[yy], "rx", ms=8)
        ax.set_xlabel(f"{xk} ({ds[xk].attrs.get('units', '')})")
        ax.set_ylabel(f"{yk} ({ds[yk].attrs.get('units', '')})")
    ax.set_title((title + "\n" if title else "") + "sweep: largest elastic amplitude per case", fontsize=10)
    ax.grid(True, alpha=0.4)
    fig.tight_layout()
    return _save_figure(fig, path)


def _base(scenario, overrides):
    """(scenario file, override pairs, the scenario loaded with them). A ``Scenario`` given instead of a path
    must be what its file gives with these overrides (a sweep loads every case from the file): one loaded
    with other overrides, or from a file that changed since, is refused, not silently replaced."""
    from ..scenario import load_scenario
    from ..description.units import show_value
    is_path = isinstance(scenario, (str, os.PathLike))
    source = scenario if is_path else getattr(scenario, "source", None)
    if not source:
        raise ScenarioError([f"scenario: expected a scenario file path or a Scenario loaded from a file, got "
                             f"{type(scenario).__name__} {show_value(scenario) if is_path else ''}".rstrip()])
    path = os.fspath(source)
    pairs = override_pairs(overrides)
    base = load_scenario(path, loadable(pairs))
    if not is_path and (getattr(scenario, "resolved_yaml", None) != base.resolved_yaml
                        or getattr(scenario, "inputs", None) != base.inputs):
        given = json.dumps(loadable(pairs), default=repr)
        raise ScenarioError([f"{path}: the Scenario given is not what this file gives with overrides={given} "
                             "(it was loaded with other overrides, or a file it reads changed since); a sweep "
                             "loads every case from the file: pass the file's path and its overrides"])
    return path, pairs, base


def sweep(scenario, vary, *, client=None, scheduler=None, workers=None, out=None, zip=False,  # noqa: A002
          keep="all", overrides=None, progress=None, plots=False, retries=RETRIES):
    """Run a sweep and return its xarray Dataset (also written to ``<out>/sweep.h5``).

    Parameters
    ----------
    scenario : str, os.PathLike or Scenario
        The scenario file (or a ``Scenario`` loaded from it with the same ``overrides``: every case is loaded
        from the file).
    vary : dict
        ``{dotted.key: SPEC}``: a list/range string as for ``--speeds`` ('0:30000:16 rpm', '1e5, 1e6 N/m') or a
        list of values.
    client : distributed.Client, optional
        Run the cases on its cluster; ``scheduler``: its address instead (default: the scenario's
        ``dask.scheduler``, else a local process pool of ``workers`` processes, the CPU count by default;
        ``workers=1``: in this process).
    out : path-like, optional
        The sweep directory (default ``runs/<name>_sweep``).
    zip : bool
        Pair the values instead of the grid.
    keep : str
        Which histories each case's results.h5 keeps ('all', 'none' or groups).
    overrides : dict or list of str, optional
        Applied to every case, in either form ``flexmb.load`` takes: ``{dotted.key: value}`` or
        ``["KEY=VALUE", ...]``, with the same meaning.
    progress : callable, optional
        ``progress(done, total, failed)`` after each case.
    plots : bool
        Also write ``plots/sweep.png``.
    retries : int
        How many times a case whose worker process died runs again before it is recorded lost.

    Returns
    -------
    xarray.Dataset
        See the module docstring; ``status`` != 0 marks the cases that did not complete.

    Raises
    ------
    ScenarioError
        Bad input, before any case runs.
    SweepInterrupted
        Ctrl-C, SIGTERM or SIGHUP (a ``KeyboardInterrupt``): finished cases stay, no sweep.h5 is written.
    SchedulerLost
        The Dask scheduler went away during the sweep.
    PoolFailed
        The local pool's worker processes die as they start (a script without its ``__main__`` guard).
    """
    from .._version import __version__
    path, pairs, base = _base(scenario, overrides)
    try:
        axes = [make_axis(k, v) for k, v in dict(vary).items()]
        cases = plan(axes, zip_axes=zip)
        keep = check_keep(keep)
    except ValueError as exc:
        raise ScenarioError([f"vary: {exc}"]) from None
    validate(path, loadable(pairs), axes)
    out_dir = Path(out) if out is not None else Path("runs") / f"{base.name}_sweep"
    own_client = None
    address = scheduler or (None if client is not None else base.dask_scheduler)
    if client is None and address:
        client = own_client = _connect(address, "--scheduler" if scheduler else f"{path}: dask.scheduler")
    try:
        outcomes = execute(path, cases, out_dir, keep=keep, workers=workers, client=client, progress=progress,
                           overrides=loadable(pairs), retries=retries)
    finally:
        if own_client is not None:
            own_client.close()
    attrs = {"scenario": path, "name": base.name, "description": base.description,
             "overrides": json.dumps([[k, v] for k, v in pairs], default=repr), "flexmb_version": __version__,
             "varied": json.dumps([a.key for a in axes]), "zip": int(bool(zip))}
    ds = dataset(axes, cases, outcomes, zip_axes=zip, attrs=attrs)
    out_dir.mkdir(parents=True, exist_ok=True)
    write_dataset(ds, out_dir / DATASET)
    if plots:
        plot_sweep(ds, out_dir / "plots" / "sweep.png", title=f"{base.name}: {base.description}")
    ds.attrs["resumed"] = sum(bool(o.get("resumed")) for o in outcomes)      # after writing: this call's own
    return ds


def resumed_count(ds) -> int:
    """How many cases of the last ``sweep`` call were read back instead of run."""
    return int(ds.attrs.get("resumed", 0))



# ---------------------------------------------------------------------------- modes over a second key
def modes_sweep(scenario, key: str, spec, *, speeds=None, frame=None, joint=None, overrides=None):
    """``flexmb.modes`` for every value of one more key (e.g. a bearing stiffness or a shaft diameter): an
    xarray Dataset with dims (key, speed, mode): ``frequencies`` (rad/s), ``growth_rates`` (1/s), ``whirl``,
    and ``critical_speeds`` (key, k) (rad/s, NaN-padded): the critical-speed map. The speeds are those of
    the first value's analysis (``speeds`` or the scenario's ``modes.speeds``) for every value.
    ``overrides``: applied to every value, in either form ``flexmb.load`` takes (a dict or ``KEY=VALUE``
    strings); ``scenario``: a file path, or a ``Scenario`` loaded from it with the same overrides."""
    import xarray as xr
    from .modes import modes
    from ..scenario import load_scenario
    path, pairs, _ = _base(scenario, overrides)
    try:
        axis = make_axis(key, spec)
    except ValueError as exc:
        raise ScenarioError([f"--vary {key}: {exc}"]) from None
    validate(path, loadable(pairs), [axis])
    camps = []
    for item in axis.items:
        sc = load_scenario(path, loadable(pairs, _split(key_overrides(key, item))))
        camp = modes(sc, speeds if not camps else camps[0].speeds, frame, joint=joint)
        camps.append(camp)
    m = max(c.frequencies.shape[1] for c in camps)
    k = max([len(c.critical_speeds) for c in camps] + [1])
    n_s = len(camps[0].speeds)
    F = np.full((len(camps), n_s, m), np.nan)
    G = np.full((len(camps), n_s, m), np.nan)
    W = np.full((len(camps), n_s, m), "", dtype=object)
    C = np.full((len(camps), k), np.nan)
    for i, c in enumerate(camps):
        F[i, :, :c.frequencies.shape[1]] = c.frequencies
        G[i, :, :c.growth_rates.shape[1]] = c.growth_rates
        W[i, :, :c.whirl.shape[1]] = c.whirl
        C[i, :len(c.critical_speeds)] = c.critical_speeds
    vals = np.array(axis.values, float) if axis.numeric else np.array(axis.values, dtype=object)
    ds = xr.Dataset(
        {"frequencies": ((key, "speed", "mode"), F, {"units": "rad/s"}),
         "growth_rates": ((key, "speed", "mode"), G, {"units": "1/s"}),
         "whirl": ((key, "speed", "mode"), W.astype(str)),
         "critical_speeds": ((key, "critical"), C, {"units": "rad/s"})},
        coords={key: (key, vals, {"units": axis.unit or "1", "given_as": json.dumps(list(axis.items))}),
                "speed": ("speed", camps[0].speeds, {"units": "rad/s"})},
        attrs={"scenario": path, "frame": camps[0].frame, "joint": camps[0].joint})
    return ds, camps


def plot_critical_speed_map(ds, path: Path, *, title: str = "") -> Path:
    """Critical speeds (rpm) against the varied key: one line per critical speed (ordered)."""
    from matplotlib.figure import Figure
    key = [d for d in ds["critical_speeds"].dims if d != "critical"][0]
    fig = Figure(figsize=(9, 4.5), dpi=150)
    ax = fig.add_subplot(1, 1, 1)
    x = ds[key].values if np.issubdtype(ds[key].dtype, np.number) else np.arange(ds.sizes[key])
    C = ds["critical_speeds"].values * 60.0 / (2.0 * np.pi)
    for j in range(C.shape[1]):
        if np.isfinite(C[:, j]).any():
            ax.plot(x, C[:, j], marker="o", ms=3, label=f"critical speed {j + 1}")
    if np.issubdtype(np.asarray(x).dtype, np.number) and np.all(np.asarray(x) > 0) and np.max(x) > 100 * np.min(x):
        ax.set_xscale("log")                       # e.g. a bearing stiffness over decades
    ax.set_xlabel(f"{key} ({ds[key].attrs.get('units', '')})")
    ax.set_ylabel("critical speed (rpm)")
    ax.set_title((title + "\n" if title else "") + "critical-speed map (1x line crossing a forward whirl branch)",
                 fontsize=10)
    ax.grid(True, alpha=0.4)
    if ax.get_legend_handles_labels()[0]:
        ax.legend(fontsize=8)
    fig.tight_layout()
    return _save_figure(fig, path)
