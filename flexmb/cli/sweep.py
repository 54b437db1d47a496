"""``flexmb sweep``: run a scenario for every combination of values of some of its keys, on a local process
pool or a Dask distributed cluster; one dataset ``sweep.h5`` (xarray) and per-case run directories.

Exit codes (``EXIT_CODES``): 0 every case complete; 3 the sweep ran to its end but some case did not complete
(bad combination, simulation failed, unexpected error, or lost with its worker process after the retries):
sweep.h5 records which; 2 bad input before any case ran; 130 stopped by SIGINT (Ctrl-C), SIGTERM or SIGHUP
(the running cases recorded interrupted, not finished; no sweep.h5); 1 the sweep could not go on (the Dask
scheduler went away, or the local pool's workers die as they start; no sweep.h5) or an internal error. Each stop prints one line saying how to resume (run
the same command again: finished cases are read back).
"""
from __future__ import annotations

import contextlib
import logging
import sys
import time
from pathlib import Path

EXIT_CODES = ("exit codes: 0 every case complete; 3 the sweep ran to its end but some case did not complete "
              "(failed, or lost with its worker process after the retries; sweep.h5 says which); 2 bad input, "
              "nothing run; 130 stopped by Ctrl-C, SIGTERM or SIGHUP (running cases recorded interrupted, not "
              "finished); 1 the sweep could not go on (the Dask scheduler went away, the pool's workers die as they start) "
              "or an internal error. Run the same command again to "
              "resume: only finished cases whose files (scenario, models, meshes) and overrides are unchanged "
              "are read back.")


def add_parser(verbs, key_value=str) -> None:
    p = verbs.add_parser(
        "sweep", help="run a scenario over a grid of values of some of its keys (local pool or Dask)",
        description="Run the scenario for every combination of the --vary values (or, with --zip, for the "
                    "values paired in order); write DIR/sweep.h5 (xarray, engine h5netcdf: max |q_f| per "
                    "case and coordinate, status and message) and DIR/runs/<case>/. Failing cases are recorded "
                    "and the sweep goes on; a case whose worker process dies runs again (twice at most), then is "
                    "recorded lost; run it again to resume (finished cases are not recomputed).",
        epilog=EXIT_CODES)
    p.add_argument("scenario", metavar="SCENARIO", help="scenario YAML file")
    p.add_argument("--vary", metavar="KEY=SPEC", action="append", default=[], required=True,
                   help="a dotted key and its values: a list ('0, 2250, 10000 rpm') or a range start:stop:count "
                        "('0:25000:51 rpm') (repeatable: the grid of all combinations)")
    p.add_argument("--zip", action="store_true", help="pair the --vary lists value by value instead of the grid")
    p.add_argument("--out", metavar="DIR", type=Path, default=None,
                   help="sweep directory (default: runs/<scenario name>_sweep/)")
    p.add_argument("--workers", metavar="N", type=_count, default=None,
                   help="local worker processes (default: the CPU count; 1 runs the cases in this process)")
    p.add_argument("--scheduler", metavar="ADDRESS", default=None,
                   help="a Dask distributed scheduler (e.g. tcp://10.0.0.5:8786) to run the cases on "
                        "(default: the scenario's dask.scheduler, else the local pool)")
    p.add_argument("--keep", metavar="WHAT", default="all",
                   help="histories each case keeps in its results.h5: all (default), none (summary.json only) or "
                        "a comma list of bodies, joints, points, forces, constraints, energy")
    p.add_argument("--set", dest="overrides", metavar="KEY=VALUE", action="append", default=[], type=key_value,
                   help="override a scenario key for every case (repeatable)")
    p.add_argument("--no-plots", action="store_true", help="do not write plots/sweep.png")
    p.add_argument("--quiet", action="store_true", help="no progress bar and no summary")
    p.add_argument("--debug", action="store_true", help="show the traceback of an unexpected error")


def _count(text: str) -> int:
    import argparse
    try:
        n = int(text)
    except ValueError:
        n = 0
    if n < 1:
        raise argparse.ArgumentTypeError(f"expected a number of workers >= 1, got {text!r}")
    return n


class CaseBar:
    """``progress(done, total, failed)`` drawing one line on stderr."""
    WIDTH = 30

    def __init__(self, enabled: bool):
        self.enabled = enabled
        self.t0 = time.monotonic()
        self.first = None
        self.drawn = False

    def __call__(self, done: int, total: int, failed: int) -> None:
        if self.first is None:
            self.first = done                       # resumed cases do not count for the estimate
        if not self.enabled:
            return
        frac = done / total if total else 1.0
        ran = done - self.first
        left = total - done
        eta = f", ~{(time.monotonic() - self.t0) / ran * left:.0f} s left" if ran and left else ""
        fill = int(round(frac * self.WIDTH))
        sys.stderr.write(f"\r[{'#' * fill}{'.' * (self.WIDTH - fill)}] {done}/{total} cases"
                         f"{f', {failed} failed' if failed else ''}{eta}\x1b[K")
        sys.stderr.flush()
        self.drawn = True

    def clear(self):
        if self.drawn:
            sys.stderr.write("\r\x1b[K")
            sys.stderr.flush()
            self.drawn = False


@contextlib.contextmanager
def _quiet_dask(scenario, overrides, scheduler):
    """Dask distributed's own log records (a lost scheduler logs tracebacks) are not shown during the sweep:
    the sweep says in one line what happened. distributed sets its loggers' levels when it is imported, so it
    is imported first when the sweep will use it (``--scheduler`` or the scenario's ``dask.scheduler``)."""
    if scheduler is None:
        from ..scenario import load_scenario
        scheduler = getattr(load_scenario(scenario, list(overrides)), "dask_scheduler", None)
    if scheduler:
        with contextlib.suppress(ImportError):
            import distributed  # noqa: F401
    names = ["distributed"] + [n for n in logging.root.manager.loggerDict if n.startswith("distributed.")]
    old = {n: logging.getLogger(n).level for n in names}
    for n in names:
        logging.getLogger(n).setLevel(logging.CRITICAL + 1)
    try:
        yield
    finally:
        for n, level in old.items():
            logging.getLogger(n).setLevel(level)


def run(args, isatty) -> int:
    """Run the verb (bad input propagates to the CLI's exit-code mapping; the rest: ``EXIT_CODES``)."""
    from ..errors import ScenarioError
    from ..analysis.sweep import DATASET, PoolFailed, SchedulerLost, SweepInterrupted, parse_vary, resumed_count, stop_on_signals, sweep
    vary = {}
    for text in args.vary:
        try:
            a = parse_vary(text)
        except ValueError as exc:
            raise ScenarioError([f"--vary {text}: {exc}"]) from None
        if a.key in vary:
            raise ScenarioError([f"--vary {text}: the key {a.key} is varied twice"])
        vary[a.key] = list(a.items)
    bar = CaseBar(enabled=not args.quiet and isatty(sys.stderr))
    t0 = time.perf_counter()
    where = args.out if args.out is not None else "runs/<name>_sweep"
    with stop_on_signals() as stop:
        try:
            with _quiet_dask(args.scenario, args.overrides, args.scheduler):
                ds = sweep(args.scenario, vary, scheduler=args.scheduler, workers=args.workers, out=args.out,
                           zip=args.zip, keep=args.keep, overrides=args.overrides, progress=bar,
                           plots=not args.no_plots)
        except SweepInterrupted as exc:
            bar.clear()
            print(f"flexmb sweep: {exc.line()}", file=sys.stderr)
            return 130
        except KeyboardInterrupt:                # before or after the cases ran (loading, writing sweep.h5)
            bar.clear()
            print(f"flexmb sweep: interrupted ({stop.signal or 'Ctrl-C'}); the finished cases are kept in "
                  f"{where}/runs; run the same command again to resume", file=sys.stderr)
            return 130
        except (SchedulerLost, PoolFailed) as exc:
            bar.clear()
            print(f"flexmb sweep: {exc}", file=sys.stderr)
            return 1
        finally:
            bar.clear()
    status = ds["status"].values.ravel()
    failed = [(str(c), int(s), str(m)) for c, s, m in zip(ds["case"].values.ravel(), status,
                                                         ds["message"].values.ravel()) if s != 0]
    lost = sum(1 for _, _, m in failed if m.startswith("lost:"))
    out = Path(args.out) if args.out is not None else Path("runs") / f"{ds.attrs['name']}_sweep"
    if not args.quiet:
        n = status.size
        print(f"{ds.attrs['name']}: {n} cases ({resumed_count(ds)} finished before, read back), "
              f"{n - len(failed)} complete, {len(failed)} failed" + (f" ({lost} lost)" if lost else "")
              + f", {time.perf_counter() - t0:.1f} s")
        for c, s, m in failed[:10]:
            print(f"  {c}: exit {s}: {m[:300]}")
        if len(failed) > 10:
            print(f"  ... and {len(failed) - 10} more (status and message in {out / DATASET})")
        print("files written:")
        print(f"  {out / DATASET}   (xarray.open_dataset(path, engine='h5netcdf'))")
        if not args.no_plots:
            print(f"  {out / 'plots' / 'sweep.png'}")
        print(f"  {out / 'runs'}/<case>/   (each case's results.h5, summary.json, outcome.json)")
    if failed:
        print(f"flexmb sweep: {len(failed)} of {status.size} cases did not complete"
              + (f" ({lost} lost with their worker process)" if lost else "")
              + f"; status and message per case in {out / DATASET}; running the same command again runs "
                "the lost and unexpectedly failed ones again", file=sys.stderr)
        return 3
    return 0
