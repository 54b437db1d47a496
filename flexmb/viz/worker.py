"""Plots drawn by a second process while the run goes on.

``flexmb run`` starts the worker before it simulates: a fresh interpreter (``python -m
flexmb.viz.worker``) that imports matplotlib and the plotting code (about half a second) on the
machine's other core while this process integrates. After the run, ``results.h5`` is written first and
the worker draws ``plots/*.png`` from it while this process builds the animation page.

Protocol: one JSON line per request on the worker's stdin, ``{"results": path, "out": dir}``, one JSON
line back, ``{"ok": [file names]}`` or ``{"error": message}`` (with ``"os_error": errno`` when writing failed,
raised again as that ``OSError`` here); the worker exits at the end of its input.
It ignores Ctrl-C (the parent stops it). A worker that cannot start or that dies is replaced by drawing
in this process (the same plots, later); an error raised by the plotting code itself is an error of the
run, as it would be in this process.
"""
from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path


class PlotError(RuntimeError):
    """The plotting code failed (in the worker)."""


class PlotWorker:
    """The parent's handle on the worker process; a context manager that always stops it."""

    def __init__(self):
        self.proc: subprocess.Popen | None = None
        self._pending = False
        root = str(Path(__file__).resolve().parents[2])         # the directory holding flexmb/
        env = dict(os.environ)
        env["PYTHONPATH"] = root + (os.pathsep + env["PYTHONPATH"] if env.get("PYTHONPATH") else "")
        try:
            self.proc = subprocess.Popen([sys.executable, "-m", "flexmb.viz.worker"], env=env,
                                         stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                                         stderr=subprocess.DEVNULL, text=True)
        except OSError:
            self.proc = None

    def submit(self, results_path, out_dir) -> bool:
        """Ask for the plots of ``results_path`` in ``out_dir/plots``; False if the worker is gone."""
        if self.proc is None or self.proc.poll() is not None:
            return False
        try:
            self.proc.stdin.write(json.dumps({"results": str(results_path), "out": str(out_dir)}) + "\n")
            self.proc.stdin.flush()
        except (OSError, ValueError):
            return False
        self._pending = True
        return True

    def collect(self) -> list[str] | None:
        """The file names the worker wrote, or None if it died without answering.
        Raises ``PlotError`` if the plotting code failed there."""
        if not self._pending:
            return None
        self._pending = False
        try:
            line = self.proc.stdout.readline()
            answer = json.loads(line) if line else None
        except (OSError, ValueError):
            answer = None
        if not isinstance(answer, dict):
            return None
        if isinstance(answer.get("os_error"), int):      # a full disk there is a full disk here
            raise OSError(answer["os_error"], os.strerror(answer["os_error"]))
        if "error" in answer:
            raise PlotError(f"plots: {answer['error']}")
        return [str(n) for n in answer.get("ok", [])]

    def close(self) -> None:
        if self.proc is None:
            return
        proc, self.proc = self.proc, None
        try:
            proc.stdin.close()
            proc.wait(timeout=5)
        except (OSError, ValueError, subprocess.TimeoutExpired):
            proc.kill()
            proc.wait()
        finally:
            proc.stdout.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
        return False


def _serve() -> int:
    import signal
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    import matplotlib.backends.backend_agg  # noqa: F401  (the imports are the head start)
    import matplotlib.figure  # noqa: F401

    from ..results.data import Results
    from .plots import plot_results
    for line in sys.stdin:
        try:
            req = json.loads(line)
            res = Results.load(req["results"])
            names = [p.name for p in plot_results(res, req["out"])]
            answer = {"ok": names}
        except Exception as exc:                      # reported to the parent, which fails the run
            answer = {"error": f"{type(exc).__name__}: {' '.join(str(exc).split())}"}
            if isinstance(exc, OSError) and isinstance(exc.errno, int):
                answer["os_error"] = exc.errno
        sys.stdout.write(json.dumps(answer) + "\n")
        sys.stdout.flush()
    return 0


if __name__ == "__main__":
    sys.exit(_serve())
