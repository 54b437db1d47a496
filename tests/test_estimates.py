"""The estimates hold on every shipped scenario: each one run through ``flexmb run`` in a subprocess (the long
ones cut short, the estimate then being the estimate of that cut), its wall time and peak memory (the
run's own peak resident memory, VmHWM, or its plot worker's if larger) within 2x of the estimate the run
itself made before it integrated (``summary.json``: ``work_estimate.run_s``, ``peak_memory_bytes``).

The 2x is the issue's goal. Each run's estimate is made in its own process, at its start: the machine's load
then (the contention, ``flexmb.run.budget.contention``) is part of it, so the comparison holds on a loaded machine
as long as the load does not change much during one run. The table of estimates and measurements is printed
(pytest -s shows it), with the contention the estimate measured and the processor time the run took (its
plot worker's included): a wall time far from its estimate with a processor time close to it is a load that
changed during the run."""
from __future__ import annotations

import json
import os
import subprocess
import sys
import time
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
SCENARIOS = sorted((REPO / "scenarios").glob("*.yaml"))
CUTS = {                       # t_end of the scenarios whose full run takes more than about 15 s on 2 cores
    "arm_link_closed": "0.2 s",
    "arm_link_fall": "0.3 s",
    "double_pendulum": "0.2 s",
    "rotor_sommerfeld_pass": "60 s",
    "rotor_sommerfeld_stall": "60 s",
}
FACTOR = 2.0                   # the goal: estimates within 2x of what a run takes


_REPORTING = """
import resource, sys
from flexmb.cli import main
code = main(sys.argv[2:])
with open("/proc/self/status") as f:        # this process's peak since its exec (its own memory only)
    hwm = next(int(line.split()[1]) for line in f if line.startswith("VmHWM:"))
kids = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss     # the plot worker (kB)
with open(sys.argv[1], "w") as f:
    f.write(f"{hwm} {kids}")
sys.exit(code)
"""
"""``flexmb run`` that writes its own peak resident memory (kB) and its children's on exit. Not the rusage of the
test's child: ru_maxrss survives exec, and a child spawned from pytest (vfork, then exec) starts with pytest's
own peak, several hundred MB late in the suite, which is not the run's."""


def _run(path: Path, out: Path) -> dict:
    """Run ``flexmb run`` on ``path`` in a subprocess; (wall s, peak resident bytes, processor s, summary)."""
    report = out.with_suffix(".peak")
    args = [sys.executable, "-c", _REPORTING, str(report), "run", str(path), "--out", str(out), "--quiet"]
    if path.stem in CUTS:
        args += ["--set", f"solver.t_end={CUTS[path.stem]}"]
    env = dict(os.environ)
    env["PYTHONPATH"] = str(REPO) + (os.pathsep + env["PYTHONPATH"] if env.get("PYTHONPATH") else "")
    t0 = time.perf_counter()
    proc = subprocess.Popen(args, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    _, status, usage = os.wait4(proc.pid, 0)          # this child's processor time (it waited for the plot worker)
    wall = time.perf_counter() - t0
    err = proc.stderr.read().decode()
    proc.stderr.close()
    assert os.waitstatus_to_exitcode(status) == 0, err
    own, kids = (int(x) for x in report.read_text().split())
    summary = json.loads((out / "summary.json").read_text())
    return {"wall": wall, "rss": max(own, kids) * 1024.0, "cpu": usage.ru_utime + usage.ru_stime, "summary": summary}


@pytest.mark.slow
def test_time_and_memory_estimates_within_2x_on_every_shipped_scenario(tmp_path):
    rows, bad = [], []
    t_start = time.perf_counter()
    for path in SCENARIOS:
        m = _run(path, tmp_path / path.stem)
        est = m["summary"]["work_estimate"]
        t_ratio = est["run_s"] / m["wall"]
        m_ratio = est["peak_memory_bytes"] / m["rss"]
        rows.append(f"{path.stem:28s} {CUTS.get(path.stem, ''):>6s} {est['run_s']:8.2f} {m['wall']:8.2f} {t_ratio:6.2f}"
                    f" {est['peak_memory_bytes'] / 2**20:8.0f} {m['rss'] / 2**20:8.0f} {m_ratio:6.2f}"
                    f" {est['contention']:6.2f} {m['cpu']:7.2f}")
        if not (1 / FACTOR <= t_ratio <= FACTOR and 1 / FACTOR <= m_ratio <= FACTOR):
            bad.append(rows[-1])
    table = "\n".join([f"{'scenario':28s} {'cut':>6s} {'est s':>8s} {'wall s':>8s} {'ratio':>6s} {'est MB':>8s} "
                       f"{'peak MB':>8s} {'ratio':>6s} {'cont.':>6s} {'cpu s':>7s}", *rows,
                       f"total {time.perf_counter() - t_start:.0f} s"])
    print("\n" + table)
    assert not bad, "estimates beyond 2x:\n" + "\n".join(bad) + "\n\n" + table
