"""The ``flexmb`` command line: ``run``, ``check``, ``view``, ``modes``.

Exit codes: 0 success; 2 bad input (``ScenarioError``/``ModelError`` or a usage error), one line
per problem, and files flexmb cannot use (``flexmb.files.storage.FileError``: an ``--out`` it cannot write or
without room for the results, checked before the run; a write that failed after it, the results then
kept in a rescue folder that is named; a results file that cannot be read); 3 the simulation failed
(partial results kept in ``results.partial.h5``); 1 anything else; 130 interrupted: Ctrl-C (SIGINT),
SIGTERM or SIGHUP, handled alike (as ``flexmb sweep`` does): what the integration reached is kept in
``results.partial.h5`` with status 'interrupted' (its message names the signal) and an earlier run's
``results.h5`` is left as it was; a signal that was ignored when flexmb started (``nohup``) stays ignored.
No traceback is printed unless ``--debug``.

The scenario loader and the engine are reached through :func:`load_scenario` and
:func:`run_simulation` below, looked up at call time (so tests can monkeypatch them).
"""
from __future__ import annotations

import argparse
import contextlib
import importlib
import signal
import sys
import threading
import time
from pathlib import Path

from .. import __version__
from ..errors import ModelError, ScenarioError, SimulationFailed
from ..files.storage import FileError, WriteFailed

EXIT_OK, EXIT_INTERNAL, EXIT_INPUT, EXIT_SIMULATION, EXIT_INTERRUPTED = 0, 1, 2, 3, 130
OUTPUT_MARGIN_BYTES = 4 << 20
"""Room asked for beyond the histories' estimate: the animation page (meshcat's viewer, 0.85 MB, and the scene)
and the plots."""


class Terminated(KeyboardInterrupt):
    """SIGTERM or SIGHUP, raised where Ctrl-C raises ``KeyboardInterrupt`` so that it is handled alike
    (the integrators keep what they reached); ``signum`` is the signal."""

    def __init__(self, signum: int):
        self.signum = signum
        super().__init__(f"terminated by {signal.Signals(signum).name}")


_received: list[int] = []          # the terminating signals received during this command


def _on_terminate(signum, frame):
    _received.append(signum)
    raise Terminated(signum)


@contextlib.contextmanager
def _terminate_like_interrupt():
    """SIGTERM and SIGHUP raise ``Terminated`` inside the block (main thread only; restored after); one that is
    ignored on entry (``nohup``) stays ignored."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    previous = {}
    try:
        for name in ("SIGTERM", "SIGHUP"):
            if hasattr(signal, name):
                sig = getattr(signal, name)
                if signal.getsignal(sig) is not signal.SIG_IGN:
                    previous[sig] = signal.signal(sig, _on_terminate)
        yield
    finally:
        for sig, handler in previous.items():
            signal.signal(sig, handler)


# ---------------------------------------------------------------------------- seams
def load_scenario(path, overrides):
    """``flexmb.scenario.load_scenario(path, overrides)``; ``overrides`` is the list of the
    ``--set`` arguments, each ``'dotted.key=YAML value'``."""
    return importlib.import_module("flexmb.scenario").load_scenario(path, overrides)


def run_simulation(scenario, progress):
    """``flexmb.run.engine.simulate(scenario, progress=progress)``, looked up at call time (tests patch it)."""
    return importlib.import_module("flexmb.run.engine").simulate(scenario, progress=progress)


# ---------------------------------------------------------------------------- arguments
def _key_value(text: str) -> str:
    key, sep, _ = text.partition("=")
    if not sep or not key.strip():
        raise argparse.ArgumentTypeError(
            f"expected KEY=VALUE (e.g. drivers.spin.speed='10000 rpm'), got {text!r}")
    return text


def _positive(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        value = float("nan")
    if not (value > 0 and value != float("inf")):
        raise argparse.ArgumentTypeError(f"expected a positive number, got {text!r}")
    return value


def _host(text: str) -> str:
    """An IP address (or 'localhost') for ``view --host``."""
    import ipaddress
    if text == "localhost":
        return "127.0.0.1"
    try:
        return str(ipaddress.ip_address(text))
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected an IP address (e.g. 127.0.0.1, 0.0.0.0 or ::1), "
                                         f"got {text!r}") from None


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="flexmb", description="Flexible-multibody dynamics (floating frame of reference).")
    parser.add_argument("--version", action="version", version=f"flexmb {__version__}")
    verbs = parser.add_subparsers(dest="verb", metavar="VERB", required=True)

    def add_set(p):
        p.add_argument("--set", dest="overrides", action="append", default=[], type=_key_value,
                       metavar="KEY=VALUE",
                       help="override a scenario key by its dotted path; VALUE is parsed as "
                            "YAML (repeatable)")

    def add_animation_options(p):
        p.add_argument("--scale", type=_positive, metavar="X",
                       help="exaggerate the elastic deflections X times in the animation "
                            "(default: automatic, the largest about 7 %% of the body length)")
        p.add_argument("--slow-motion", type=_positive, metavar="X",
                       help="play the animation X times slower than real time (default: "
                            "automatic, from the fastest spin or vibration)")

    def add_debug(p):
        p.add_argument("--debug", action="store_true",
                       help="show the traceback of an unexpected error")

    run = verbs.add_parser("run", help="simulate a scenario and write the results",
                           description="Simulate a scenario; write results.h5, summary.json, "
                                       "plots/*.png and animation.html into the run directory.")
    run.add_argument("scenario", metavar="SCENARIO", help="scenario YAML file")
    run.add_argument("--out", metavar="DIR", type=Path,
                     help="run directory (default: runs/<scenario name>/)")
    add_set(run)
    run.add_argument("--no-plots", action="store_true", help="do not write plots/*.png")
    run.add_argument("--no-animation", action="store_true", help="do not write animation.html")
    run.add_argument("--quiet", action="store_true", help="no progress bar and no summary")
    add_animation_options(run)
    add_debug(run)

    check = verbs.add_parser(
        "check", help="validate a scenario (fast); --build: also build the model",
        description="Validate the file (keys, units, values, references; the run's memory estimated) in a "
                    "fraction of a second. With --build, also do what a run does before it integrates: build "
                    "the model, make the initial state consistent and estimate the work.")
    check.add_argument("scenario", metavar="SCENARIO", help="scenario YAML file")
    check.add_argument("--build", action="store_true",
                       help="also build the model, make the initial state consistent and estimate the work")
    add_set(check)
    add_debug(check)

    view = verbs.add_parser("view", help="play a run in a meshcat server on this machine",
                            description="Start a meshcat server on localhost (127.0.0.1: only this machine "
                                        "can reach it), print its URL and play the run's results there until "
                                        "Ctrl-C.")
    view.add_argument("dir", metavar="DIR", type=Path,
                      help="run directory (with results.h5, or results.partial.h5)")
    view.add_argument("--host", default="127.0.0.1", metavar="ADDRESS", type=_host,
                      help="the address the viewer's web server listens on (default 127.0.0.1, this machine "
                           "only; e.g. 0.0.0.0 makes it reachable from the network, with a warning)")
    add_animation_options(view)
    add_debug(view)

    from .modes import add_parser as add_modes_parser
    add_modes_parser(verbs, _key_value)
    from .sweep import add_parser as add_sweep_parser
    add_sweep_parser(verbs, _key_value)
    return parser


# ---------------------------------------------------------------------------- entry point
def main(argv: list[str] | None = None) -> int:
    """Run the command line; returns the exit code (the console script exits with it)."""
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as exc:          # argparse: usage errors exit 2, --help/--version 0
        return int(exc.code or 0) if not isinstance(exc.code, str) else EXIT_INPUT
    handler = {"run": _run, "check": _check, "view": _view, "modes": _modes, "sweep": _sweep}[args.verb]
    _received.clear()
    try:
        with _terminate_like_interrupt():
            return handler(args)
    except KeyboardInterrupt as exc:
        _err(f"flexmb: {exc}" if isinstance(exc, Terminated) else "flexmb: interrupted")
        return EXIT_INTERRUPTED
    except FileError as exc:
        if getattr(args, "debug", False):
            raise
        _err(f"flexmb: {_one_line(str(exc))}")
        return EXIT_INPUT
    except (ScenarioError, ModelError) as exc:
        if getattr(args, "debug", False):
            raise
        _report_input_error(exc)
        return EXIT_INPUT
    except Exception as exc:  # noqa: BLE001 - the last line of defence
        if getattr(args, "debug", False):
            raise
        _err(f"flexmb: internal error: {type(exc).__name__}: {_one_line(str(exc))} "
             f"(run with --debug for the traceback)")
        return EXIT_INTERNAL


def _err(line: str) -> None:
    try:
        print(line, file=sys.stderr, flush=True)
    except (OSError, ValueError):      # a terminal gone (SIGHUP) must not turn an exit code into a traceback
        pass


def _seconds(t) -> str:
    try:
        return f"{float(t):.6g}"
    except (TypeError, ValueError):
        return str(t)


def _one_line(text: str) -> str:
    return "; ".join(part.strip() for part in str(text).splitlines() if part.strip())


def _report_input_error(exc: Exception) -> None:
    """One line per problem; the problems already read ``file:line:col: key: ...``."""
    problems = getattr(exc, "problems", None) or str(exc).splitlines() or [type(exc).__name__]
    for problem in problems:
        if _one_line(problem):
            _err(_one_line(problem))


def _view(args) -> int:
    from ..run.output import PARTIAL_RESULTS, RESULTS
    from ..results.data import Results
    from ..viz.live import serve
    from ..viz.scene import build_scene

    run_dir = Path(args.dir)
    path = run_dir / RESULTS
    if not path.is_file():
        path = run_dir / PARTIAL_RESULTS
    if not path.is_file():
        _err(f"flexmb view: {run_dir}: no {RESULTS} (or {PARTIAL_RESULTS}) there; "
             f"run 'flexmb run SCENARIO --out {run_dir}' first")
        return EXIT_INPUT
    results = Results.load(path)          # a file it cannot read: ResultsError, one line naming it (exit 2)
    try:
        scene = build_scene(results, scale=args.scale, slow_motion=args.slow_motion)
    except ValueError as exc:
        _err(f"flexmb view: {path}: {exc}")
        return EXIT_INPUT
    return serve(scene, host=args.host)


def _modes(args) -> int:
    from .modes import run
    return run(args, load_scenario)


def _sweep(args) -> int:
    from .sweep import run
    return run(args, _isatty)


def _elastic_count(scenario) -> int:
    return sum(b.n_f for b in scenario.bodies.values())


def _check(args) -> int:
    """Validate the file and estimate the run's memory (no model: numpy and the scenario modules only, so it
    starts in a fraction of a second); with ``--build`` also do what a run does before it integrates (build
    the model, make the initial state consistent, estimate the work): every bad input a run would refuse is
    then refused here."""
    sc = load_scenario(args.scenario, list(args.overrides))
    counts = [(len(sc.bodies), "body", "bodies"), (len(sc.joints), "joint", "joints")]
    counts += [(len(getattr(sc, k, {}) or {}), one, many) for k, one, many in
               (("constraints", "constraint", "constraints"), ("forces", "force element", "force elements"))
               if getattr(sc, k, {})]
    counts.append((_elastic_count(sc), "elastic coordinate", "elastic coordinates"))
    what = "(" + ", ".join(f"{n} {one if n == 1 else many}" for n, one, many in counts) + ")"
    for w in getattr(sc, "warnings", ()):         # what the loader accepted but the user should know (as run says)
        _err(f"flexmb: warning: {w}")
    if not args.build:
        memory = importlib.import_module("flexmb.run.budget").check_memory(sc)
        print(f"OK: {sc.name} {what}: valid")
        print(f"estimated memory: {memory.describe()}; 'flexmb check --build' also builds the model")
        return EXIT_OK
    model, _, rep, _, method, work = importlib.import_module("flexmb.run.engine").preflight(sc)
    for body in getattr(model, "bodies", ()) or ():
        info = getattr(getattr(body, "shapes", None), "build_info", None)
        if isinstance(info, dict) and info.get("rebuilt"):
            _err(f"flexmb: note: body '{getattr(body, 'name', '?')}': {info['rebuilt']}")
    print(f"OK: {sc.name} {what}")
    if rep is not None and rep.position_change + rep.velocity_change > 0:
        print(rep.describe())
    print(f"estimated work ({method}): {work.describe()}")
    return EXIT_OK


def _run(args) -> int:
    from ..viz.worker import PlotWorker

    sc = load_scenario(args.scenario, list(args.overrides))
    out_dir = args.out if args.out is not None else Path("runs") / sc.name
    _check_out_dir(sc, out_dir)
    outputs = getattr(sc, "outputs", None)
    plots = bool(getattr(outputs, "plots", True)) and not args.no_plots
    with PlotWorker() if plots else contextlib.nullcontext() as plotter:
        return _run_with(args, sc, out_dir, outputs, plots, plotter)


def _check_out_dir(sc, out_dir) -> None:
    """Before the run spends its time: ``FileError`` (exit 2) if the run directory cannot be written (a write
    probe) or its file system has clearly less room than the results need (the output histories once, from
    ``flexmb.run.budget.memory_estimate``, plus ``OUTPUT_MARGIN_BYTES``)."""
    from ..files.storage import check_writable
    check_writable(out_dir, what="the results")            # the write probe
    budget = importlib.import_module("flexmb.run.budget")
    try:
        estimate = budget.memory_estimate(sc)
    except Exception:  # noqa: BLE001 - the estimate only sizes the check; the run's own checks refuse a bad one
        return
    # a run that cannot fit in memory is refused for that first (its own message, as the run would give it)
    budget.check_memory(sc)
    check_writable(out_dir, need_bytes=estimate.outputs / budget.COPIES + OUTPUT_MARGIN_BYTES, what="the results")


def _run_with(args, sc, out_dir, outputs, plots: bool, plotter) -> int:
    from ..run.output import write_partial, write_run

    bar = ProgressBar(enabled=not args.quiet and _isatty(sys.stderr))
    try:
        results = run_simulation(sc, bar)
        bar.clear()
        _annotate(results, sc)
        _notes(results)
        if results.status == "interrupted":
            return _interrupted(results, out_dir)
        report: dict = {}
        try:
            files = write_run(
                results, out_dir, plots=plots,
                animation=bool(getattr(outputs, "animation", True)) and not args.no_animation,
                scale=args.scale, slow_motion=args.slow_motion, report=report, plotter=plotter)
        except WriteFailed as exc:
            return _rescued(results, out_dir, exc)
    except SimulationFailed as exc:
        bar.clear()
        _err(f"flexmb: simulation failed at t = {_seconds(exc.t_fail)} s: {_one_line(str(exc))}")
        if exc.partial is not None:
            partial = exc.partial
            partial.status = "failed"
            partial.message = partial.message or _one_line(str(exc))
            _annotate(partial, sc)
            try:
                files = write_partial(partial, out_dir)
            except WriteFailed as failed:
                _rescued(partial, out_dir, failed, partial=True)
                return EXIT_SIMULATION
            _err(f"flexmb: what was computed (up to t = {partial.time_reached:.6g} s) is in "
                 f"{files['results']} and {files['summary']}; earlier results in {out_dir} "
                 f"were left unchanged")
        else:
            _err("flexmb: the engine returned no partial results; nothing was written")
        if args.debug:
            raise
        return EXIT_SIMULATION
    except KeyboardInterrupt as exc:
        bar.clear()
        how = str(exc) if isinstance(exc, Terminated) else "interrupted"
        if getattr(exc, "written", None):          # the signal came while the finished outputs were moved in
            _err(f"flexmb: {how} after the outputs were written; {out_dir} holds this run, complete")
        else:
            _err(f"flexmb: {how}; {out_dir} left unchanged")
        return EXIT_INTERRUPTED
    finally:
        bar.clear()
    for w in results.warnings:                   # printed even with --quiet: they qualify the results
        _err(f"flexmb: warning: {w}")
    if not args.quiet:
        print(format_summary(results, files, animation=report.get("animation")))
    return EXIT_OK


def _interrupted(results, out_dir) -> int:
    """Ctrl-C (or SIGTERM, SIGHUP) during the integration: keep what was computed as results.partial.h5
    (status 'interrupted'); an earlier run's results.h5 and summary.json stay as they were."""
    from ..run.output import write_partial

    how = f"terminated by {signal.Signals(_received[-1]).name}" if _received else "interrupted"
    results.message = results.message or "interrupted by the user"
    if len(results.time) == 0:
        _err(f"flexmb: {how} before the first output time; {out_dir} left unchanged")
        return EXIT_INTERRUPTED
    try:
        files = write_partial(results, out_dir)
    except WriteFailed as exc:
        _rescued(results, out_dir, exc, partial=True)
        return EXIT_INTERRUPTED
    _err(f"flexmb: {how} at t = {results.time_reached:.6g} s of {results.t_end:.6g} s; "
         f"what was computed is in {files['results']} and {files['summary']} (status "
         f"'interrupted'); earlier results in {out_dir} were left unchanged")
    return EXIT_INTERRUPTED


def _rescued(results, out_dir, exc: WriteFailed, *, partial: bool = False) -> int:
    """A write into the run directory failed: keep the results in a rescue folder and say where, in one
    line. Returns exit code 2 (the run directory given cannot hold the results)."""
    from ..run.output import rescue
    kept = rescue(results, partial=partial)
    where = (f"the results are kept in {kept['results']} and {kept['summary']}" if kept is not None else
             "no other folder could take the results either (tried "
             + ", ".join(str(p) for p in importlib.import_module("flexmb.files.storage").rescue_folders()) + ")")
    _err(f"flexmb: {_one_line(str(exc))}; nothing of this run was left in {out_dir} (an earlier run there is "
         f"as it was); {where}")
    return EXIT_INPUT


def _notes(results) -> None:
    """Lines about the run's files that are not warnings about the results: a body's cache entry that was
    damaged and rebuilt (printed even with --quiet)."""
    for name, info in (results.extra.get("bodies_built") or {}).items():
        if isinstance(info, dict) and info.get("rebuilt"):
            _err(f"flexmb: note: body '{name}': {info['rebuilt']}")


def _annotate(results, scenario) -> None:
    """Give the results what the plots and the file use from the scenario, if missing."""
    extra = results.extra
    joints = getattr(scenario, "joints", {}) or {}
    if "joint_types" not in extra and joints and not all(jr.type for jr in results.joints.values()):
        extra["joint_types"] = {n: str(getattr(j, "type", "")) for n, j in joints.items()}
    if "driven_joints" not in extra:
        extra["driven_joints"] = list(getattr(scenario, "drivers", {}) or {})
    if "description" not in extra and getattr(scenario, "description", ""):
        extra["description"] = scenario.description
    if not results.scenario_yaml:
        results.scenario_yaml = getattr(scenario, "resolved_yaml", "") or ""
    if not results.t_end:
        solver = getattr(scenario, "solver", None)
        results.t_end = float(getattr(solver, "t_end", 0.0) or 0.0)


def _isatty(stream) -> bool:
    try:
        return stream.isatty()
    except (AttributeError, ValueError):
        return False


# ---------------------------------------------------------------------------- output text
def format_summary(results, files: dict[str, Path], *, animation=None) -> str:
    """The text ``flexmb run`` prints: run facts, max |q_f| table (mm), files written and, given
    the animation's ``AnimationInfo``, what the animation shows."""
    frame = results.extra.get("exact_frame") or {}
    avg = frame.get("averaged_departure", 0.0)
    how = (f"by exact propagation (a linear problem, time-invariant or harmonically forced"
           + (f" in the {frame['frame']} frame" if frame else "")
           + f": one matrix exponential, {results.steps} output steps"
           + (f"; the rotor's departure from axisymmetry, {avg:.2g} of its matrix over a turn (its unbalance), "
              "averaged out of the matrix, the forcing kept whole" if avg > 1e-12 else "")
           + ")" if results.extra.get("method") == "exact" else
           f"in {results.steps} steps ({results.rhs_evaluations} right-hand-side evaluations"
           + (f", {results.extra['method']}" if results.extra.get("method") not in (None, "dop853") else "") + ")")
    lines = [f"{results.name}: simulated {results.time_reached:.6g} s of {results.t_end:.6g} s "
             f"{how}, wall time {results.wall_time_s:.3g} s"]
    for name, info in (results.extra.get("bodies_built") or {}).items():
        how = (f"loaded from the cache in {info['seconds'] * 1e3:.3g} ms" if info["from_cache"] else
               f"built in {info['seconds']:.3g} s" + (" (cached for the next runs)" if info.get("cache") else "")
               + (" - rebuilt: the cache entry was unusable" if info.get("rebuilt") else ""))
        lines.append(f"body '{name}': {info['dofs']} finite-element degrees of freedom reduced to "
                     f"{info['coordinates']} coordinates, {how}")
    if results.extra.get("consistency_message"):
        lines.append(results.extra["consistency_message"])
    drift = results.extra.get("constraint_drift")
    if drift:
        lines.append(f"constraint drift before projection: at most {drift['max_position']:.2g} (positions, "
                     f"m or rad) and {drift['max_velocity']:.2g} (velocities) over {drift['projections']} "
                     "steps")
    e = results.energy_summary()
    if e is not None:
        rel = e["balance_error_relative"]
        lines.append(f"energy at the end (J): kinetic {e['kinetic']:.6g}, strain {e['strain']:.6g}, gravity "
                     f"{e['gravity']:.6g}, springs {e['springs']:.6g}; work in {e['work']:.6g}, dissipated "
                     f"{e['dissipated']:.6g}; balance error {e['balance_error']:.3g}"
                     + (f" ({rel:.2g} of the largest term)" if rel is not None else ""))
        bmax, quad = e.get("balance_error_max"), e.get("quadrature_error_max")
        if bmax is not None and e.get("balance_error_max_relative") is not None:
            line = (f"  balance error over the run: at most {bmax:.3g} J "
                    f"({e['balance_error_max_relative']:.2g} of the largest term)")
            if quad is not None and quad > 0.1 * bmax:
                line += (f", mostly the quadrature of the powers over the output samples (estimated "
                         f"{quad:.2g} J; it shrinks as output_step^4)")
            lines.append(line)
    rows = [(body, coord, value) for body, per in results.max_abs().items()
            for coord, value in per.items()]
    if rows:
        wb = max(len("body"), *(len(b) for b, _, _ in rows))
        wc = max(len("coordinate"), *(len(c) for _, c, _ in rows))
        lines.append("max |q_f| over time:")
        lines.append(f"  {'body':<{wb}}  {'coordinate':<{wc}}  {'(mm)':>12}")
        for body, coord, value in rows:
            text = "n/a" if value is None else f"{value * 1e3:.6g}"
            lines.append(f"  {body:<{wb}}  {coord:<{wc}}  {text:>12}")
    lines.append("files written:")
    lines.extend(f"  {path}" for path in files.values())
    if animation is not None:
        lines.append(f"animation: {animation.frames} frames, deflections x{animation.scale:g}, "
                     f"slow motion {animation.slow_motion:g}x, {animation.size_bytes / 1e6:.2g} MB; "
                     f"open {files.get('animation', 'animation.html')} in a browser, or "
                     f"'flexmb view {Path(files['results']).parent}'")
    return "\n".join(lines)


class ProgressBar:
    """``progress(t, t_end)`` callback drawing one line on stderr, at most ~10 redraws/s."""

    WIDTH = 30
    INTERVAL_S = 0.1

    def __init__(self, *, enabled: bool, stream=None):
        self.enabled = enabled
        self.stream = stream if stream is not None else sys.stderr
        self.estimate = ""                 # the engine's estimate of the work, shown beside the bar
        self._last = -1.0
        self._start = time.monotonic()
        self._drawn = False

    def __call__(self, t: float, t_end: float) -> None:
        if not self.enabled:
            return
        now = time.monotonic()
        if now - self._last < self.INTERVAL_S and t < t_end:
            return
        self._last = now
        frac = min(max(t / t_end, 0.0), 1.0) if t_end > 0 else 1.0
        filled = int(round(frac * self.WIDTH))
        elapsed = now - self._start
        eta = f", {elapsed * (1 - frac) / frac:.0f} s left" if 0.02 < frac < 1 else ""
        est = f" ({self.estimate})" if self.estimate else ""
        self.stream.write(f"\r[{'#' * filled}{'.' * (self.WIDTH - filled)}] {frac:4.0%} "
                          f"t = {t:.4g} / {t_end:.4g} s{eta}{est}\x1b[K")
        self.stream.flush()
        self._drawn = True

    def notice(self, line: str) -> None:
        """A line before the run (printed even with --quiet: it qualifies what follows)."""
        self.clear()
        print(f"flexmb: warning: {line}", file=self.stream, flush=True)

    def clear(self) -> None:
        if self._drawn:
            self.stream.write("\r\x1b[K")
            self.stream.flush()
            self._drawn = False


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())

from .._lazy import submodule_getattr  # noqa: E402

__getattr__ = submodule_getattr(__name__, __path__)
