"""Processes: ``flexmb view`` starts a loopback meshcat server, prints its URL, serves the page and
stops cleanly on Ctrl-C (the server with it); Ctrl-C during ``flexmb run`` keeps what was
integrated as ``results.partial.h5`` (status 'interrupted') and leaves an earlier run intact.
Each waits a bounded time."""
from __future__ import annotations

import json
import os
import pty
import re
import select
import signal
import subprocess
import sys
import time
import urllib.error
import urllib.request
from pathlib import Path

import pytest

from flexmb import cli
from flexmb.results.data import Results

REPO = Path(__file__).resolve().parents[1]
SCENARIO = str(REPO / "scenarios" / "shaft_base.yaml")
ENV = {**os.environ, "PYTHONPATH": str(REPO) + os.pathsep + os.environ.get("PYTHONPATH", "")}


def snapshot(directory: Path) -> dict[str, bytes]:
    return {str(p.relative_to(directory)): p.read_bytes()
            for p in sorted(directory.rglob("*")) if p.is_file()}


def short_run(out: Path, *extra: str) -> None:
    assert cli.main(["run", SCENARIO, "--out", str(out), "--set", "solver.t_end=0.01 s",
                     "--quiet", *extra]) == 0


def read_until(proc, pattern: str, timeout: float) -> str:
    text, deadline = "", time.monotonic() + timeout
    while time.monotonic() < deadline:
        ready, _, _ = select.select([proc.stdout], [], [], 0.2)
        if ready:
            line = proc.stdout.readline()
            if not line and proc.poll() is not None:
                break
            text += line
            if re.search(pattern, text):
                return text
    raise AssertionError(f"{pattern!r} not printed within {timeout} s; got {text!r}")


def test_view_serves_on_loopback_and_stops_on_ctrl_c(tmp_path):
    run = tmp_path / "run"
    short_run(run, "--no-plots", "--no-animation")
    proc = subprocess.Popen([sys.executable, "-m", "flexmb", "view", str(run)], cwd=tmp_path,
                            env=ENV, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        text = read_until(proc, r"http://\S+/static/", timeout=60)
        url = re.search(r"(http://\S+/static/)", text).group(1)
        assert url.startswith("http://127.0.0.1:")             # loopback only
        with urllib.request.urlopen(url, timeout=10) as r:       # the viewer page is served
            assert r.status == 200 and b"MeshCat" in r.read()
        proc.send_signal(signal.SIGINT)
        out, err = proc.communicate(timeout=30)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
    assert proc.returncode == 0, err
    assert "server stopped" in out and "Traceback" not in err
    with pytest.raises(urllib.error.URLError):                  # the server died with it
        urllib.request.urlopen(url, timeout=5)


def test_view_without_results_is_exit_2(tmp_path, capsys):
    assert cli.main(["view", str(tmp_path / "nothing")]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "no results.h5" in err


def test_ctrl_c_keeps_partial_results_and_the_earlier_run(tmp_path):
    out = tmp_path / "run"
    short_run(out)
    before = snapshot(out)
    master, slave = pty.openpty()            # stderr on a terminal: the progress bar shows
    proc = subprocess.Popen(
        [sys.executable, "-m", "flexmb", "run", SCENARIO, "--out", str(out), "--set",
         "drivers.spin={ramp_exp: {final_speed: 2250 rpm, tau: 12 1/s}}",      # time-varying: integrated, not exact
         "--set", "solver.t_end=30 s", "--set", "solver.output_step=1e-3 s"],
        cwd=tmp_path, env=ENV, stdout=subprocess.PIPE, stderr=slave, text=True)
    os.close(slave)
    seen, deadline = b"", time.monotonic() + 60
    try:
        while b"t = " not in seen and time.monotonic() < deadline:   # integrating
            if select.select([master], [], [], 0.2)[0]:
                seen += os.read(master, 4096)
        assert b"t = " in seen, seen
        time.sleep(0.5)
        proc.send_signal(signal.SIGINT)
        proc.wait(timeout=60)
        while select.select([master], [], [], 0.2)[0]:
            try:
                chunk = os.read(master, 4096)
            except OSError:
                break
            if not chunk:
                break
            seen += chunk
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
        os.close(master)
    err = seen.decode(errors="replace")
    assert proc.returncode == 130, err
    assert "interrupted at t = " in err and "results.partial.h5" in err
    after = snapshot(out)
    assert {k: after[k] for k in before} == before                 # earlier run byte-identical
    assert set(after) == set(before) | {"results.partial.h5", "summary.partial.json"}
    partial = Results.load(out / "results.partial.h5")
    assert partial.status == "interrupted" and "interrupted" in partial.message
    assert 0 < partial.time_reached < 30 and len(partial.time) == len(partial["shaft"].q_f)
    assert partial.time[-1] == pytest.approx(round(partial.time[-1], 3), abs=1e-12)
    summary = json.loads((out / "summary.partial.json").read_text())
    assert summary["status"] == "interrupted" and summary["t_end"] == 30.0
