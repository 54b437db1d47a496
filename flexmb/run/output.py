"""The run directory: everything is written aside first, then moved into place.

``write_run`` builds ``results.h5``, ``summary.json``, ``plots/*.png`` and ``animation.html`` in a
fresh temporary directory next to the run directory (same parent, hence same file system, named
``.<name>.tmp-XXXX``) and moves them in only once all of them were written: a failure while
writing (a plot that raises, a full disk, Ctrl-C) removes the temporary directory and leaves the
run directory as it was. Each file is moved with ``os.replace`` (atomic per file); ``plots/`` is
replaced as a whole, so plots of an earlier run that this run does not make disappear.

``write_partial`` is for a failed simulation: it writes ``results.partial.h5`` and
``summary.partial.json`` only, and never touches an earlier run's ``results.h5``/``summary.json``.

Every file is written through ``flexmb.files.storage.atomic_write`` (a temporary name in the same folder, renamed into
place when complete). The temporary directory is made beside the run directory, or inside it when only the run
directory itself can be written. The moves into place run with Ctrl-C, SIGTERM and SIGHUP held back (a few
milliseconds): a signal arriving then is delivered once the directory is whole again. A write that fails (a
full disk, a read-only file system) raises ``flexmb.files.storage.WriteFailed`` naming the file and the reason, with
nothing of this run left behind; ``rescue`` then keeps ``results.h5`` and ``summary.json`` in a folder that
works (``flexmb.files.storage.rescue_folders``).
"""
from __future__ import annotations

import contextlib
import json
import os
import shutil
import signal
import tempfile
import threading
import time
from pathlib import Path

from ..files.storage import WriteFailed, atomic_write, os_reason, rescue_folders

RESULTS = "results.h5"
SUMMARY = "summary.json"
PLOTS = "plots"
ANIMATION = "animation.html"
PARTIAL_RESULTS = "results.partial.h5"
PARTIAL_SUMMARY = "summary.partial.json"


def write_run(results, out_dir, *, plots: bool, animation: bool, scale: float | None = None,
              slow_motion: float | None = None, report: dict | None = None,
              plotter=None) -> dict[str, Path]:
    """Write a completed run into ``out_dir`` (created if missing), all or nothing.

    Parameters
    ----------
    results : flexmb.Results
    out_dir : path-like
        The run directory.
    plots, animation : bool
        Whether to write ``plots/*.png`` and ``animation.html``. Files of these kinds left by an
        earlier run in ``out_dir`` are removed when this run does not write them, as are an
        earlier failed run's ``results.partial.h5``/``summary.partial.json``: after success the
        directory describes this run only. Other files in ``out_dir`` are left alone.
    scale, slow_motion : float, optional
        The animation's exaggeration of deflections and its slow-motion factor (default:
        chosen automatically, see ``flexmb.viz.scene``).
    report : dict, optional
        Filled with ``{'animation': AnimationInfo}`` (size, frames, factors) when given.
    plotter : flexmb.viz.worker.PlotWorker, optional
        Draws the plots in its own process (from ``results.h5``) while this one writes the animation;
        without it, or if it is gone, the plots are drawn here.

    Returns
    -------
    dict
        ``{'results': Path, 'summary': Path, 'plots/<file>.png': Path, ..., 'animation': Path}``,
        the final paths.
    """
    out_dir = Path(out_dir)
    current = out_dir
    deferred: list[int] = []
    try:
        tmp = _staging_dir(out_dir)
    except OSError as exc:
        raise WriteFailed(out_dir, os_reason(exc)) from exc
    try:
        current = out_dir / RESULTS
        results.save(tmp / RESULTS)
        current = out_dir / SUMMARY
        _write_json(results.summary(), tmp / SUMMARY)
        plot_names: list[str] | None = None
        pending = plots and plotter is not None and plotter.submit(tmp / RESULTS, tmp)
        if animation:
            from ..viz.animation import write_animation
            current = out_dir / ANIMATION
            info = write_animation(results, tmp / ANIMATION, scale=scale, slow_motion=slow_motion)
            if report is not None:
                report["animation"] = info
        current = out_dir / PLOTS
        if pending:
            plot_names = plotter.collect()
        if plots and plot_names is None:
            from ..viz.plots import plot_results
            plot_names = [p.name for p in plot_results(results, tmp)]
        current = out_dir
        with held_signals() as deferred:
            written = _move_into_place(tmp, out_dir, plot_names or [], animation=animation)
    except OSError as exc:
        raise WriteFailed(current, os_reason(exc)) from exc
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    if deferred:                 # Ctrl-C (or SIGTERM) during the moves: delivered now, the directory whole
        try:
            signal.raise_signal(deferred[0])
        except KeyboardInterrupt as exc:
            exc.written = written
            raise
    return written


def _staging_dir(out_dir: Path) -> Path:
    """A fresh temporary directory on the run directory's file system: beside it (``.<name>.tmp-XXXX``), or
    inside it (``.flexmb-tmp-XXXX``) when only the run directory itself can be written."""
    parent = out_dir.parent
    try:
        parent.mkdir(parents=True, exist_ok=True)
        return Path(tempfile.mkdtemp(prefix=f".{out_dir.name}.tmp-", dir=parent))
    except OSError:
        if not out_dir.is_dir():
            raise
        return Path(tempfile.mkdtemp(prefix=".flexmb-tmp-", dir=out_dir))


HELD_SIGNALS = tuple(getattr(signal, name) for name in ("SIGINT", "SIGTERM", "SIGHUP") if hasattr(signal, name))


@contextlib.contextmanager
def held_signals():
    """Hold back ``HELD_SIGNALS`` inside the block: their handlers are replaced by ones that only note the
    signal (yielded list); the caller delivers a noted signal after the block (``signal.raise_signal``). Outside
    the main thread (where handlers cannot be set) nothing is held."""
    noted: list[int] = []
    if threading.current_thread() is not threading.main_thread():
        yield noted
        return
    previous = {}
    try:
        for sig in HELD_SIGNALS:
            previous[sig] = signal.signal(sig, lambda signum, frame: noted.append(signum))
        yield noted
    finally:
        for sig, handler in previous.items():
            signal.signal(sig, handler)


def write_partial(results, out_dir) -> dict[str, Path]:
    """Write what a failed simulation computed: ``results.partial.h5`` and
    ``summary.partial.json`` in ``out_dir`` (created if missing), each atomically.

    Returns ``{'results': Path, 'summary': Path}``.
    """
    out_dir = Path(out_dir)
    current = out_dir
    try:
        out_dir.mkdir(parents=True, exist_ok=True)
        current = out_dir / PARTIAL_RESULTS
        h5 = results.save(current)
        current = out_dir / PARTIAL_SUMMARY
        summary = _write_json(results.summary(), current)
    except OSError as exc:
        raise WriteFailed(current, os_reason(exc)) from exc
    return {"results": h5, "summary": summary}


def rescue(results, *, partial: bool = False) -> dict[str, Path] | None:
    """Keep ``results.h5`` and ``summary.json`` (``results.partial.h5``/``summary.partial.json`` with
    ``partial``) of a run whose run directory could not be written, in a new folder
    ``flexmb-rescue-<name>-<time>-XXXX`` of the first of ``flexmb.files.storage.rescue_folders`` that works.

    Returns ``{'results': Path, 'summary': Path}``, or None when no folder worked.
    """
    name = "".join(c if c.isalnum() or c in "-_." else "_" for c in str(results.name or "run"))[:60] or "run"
    stamp = time.strftime("%Y%m%d-%H%M%S")
    h5_name, json_name = (PARTIAL_RESULTS, PARTIAL_SUMMARY) if partial else (RESULTS, SUMMARY)
    for where in rescue_folders():
        folder = None
        try:
            folder = Path(tempfile.mkdtemp(prefix=f"flexmb-rescue-{name}-{stamp}-", dir=where))
            h5 = results.save(folder / h5_name)
            summary = _write_json(results.summary(), folder / json_name)
            return {"results": h5, "summary": summary}
        except OSError:
            if folder is not None:
                shutil.rmtree(folder, ignore_errors=True)
    return None


def _write_json(data: dict, path: Path) -> Path:
    """Write ``data`` as JSON atomically (``flexmb.results.data.atomic_write``)."""
    def write(f):
        json.dump(data, f, indent=2, allow_nan=False)
        f.write("\n")
    return atomic_write(path, write, mode="w")


def _move_into_place(tmp: Path, out_dir: Path, plot_names: list[str], *,
                     animation: bool) -> dict[str, Path]:
    out_dir.mkdir(parents=True, exist_ok=True)
    written: dict[str, Path] = {}
    # plots/ first, as a whole: the old folder is moved aside into tmp (deleted with it).
    old_plots = out_dir / PLOTS
    if old_plots.is_dir():
        os.replace(old_plots, tmp / ".old-plots")
    elif old_plots.exists():
        old_plots.unlink()
    if plot_names:
        os.replace(tmp / PLOTS, old_plots)
        for name in plot_names:
            written[f"{PLOTS}/{name}"] = old_plots / name
    if animation:
        os.replace(tmp / ANIMATION, out_dir / ANIMATION)
        written["animation"] = out_dir / ANIMATION
    else:
        (out_dir / ANIMATION).unlink(missing_ok=True)
    os.replace(tmp / SUMMARY, out_dir / SUMMARY)
    os.replace(tmp / RESULTS, out_dir / RESULTS)   # last: results.h5 marks the run as complete
    for stale in (PARTIAL_RESULTS, PARTIAL_SUMMARY):
        (out_dir / stale).unlink(missing_ok=True)
    written = {"results": out_dir / RESULTS, "summary": out_dir / SUMMARY, **written}
    return written
