"""Start-up cost of the command line: ``flexmb --help``, ``flexmb check`` and ``flexmb check --build`` in fresh
processes, against the floor any numpy program pays (``python -c "import numpy"``) measured the same way.

Run:  python benchmarks/bench_startup.py [--repeat 7] [--json benchmarks/results/startup.json]

Each command runs ``--repeat`` times in a fresh interpreter (``sys.executable``); the best wall time is reported
(this virtual machine's speed wanders; the fastest run is the least disturbed, the peers get the same). Two settings:
"cached" — the bytecode of every module is written on the first run and read afterwards (a normal installation;
``PYTHONDONTWRITEBYTECODE`` unset, the cache under a temporary ``PYTHONPYCACHEPREFIX`` so that the checkout stays
clean), and "as set here" — the environment as it is (this development machine sets ``PYTHONDONTWRITEBYTECODE=1``,
so flexmb's own modules, an editable checkout without bytecode, are compiled from source at every start; numpy's
and the other installed packages' bytecode is read).
Case: scenarios/shaft_base.yaml. Target (issue 10): ``--help`` and ``check`` in <= 0.3 s.
"""
from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
import time

from timing import write_json

REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), ".."))
MAIN = os.path.join(REPO, "scenarios", "shaft_base.yaml")
CASES = {
    "python (interpreter alone)": ["-c", "pass"],
    "import numpy (peer)": ["-c", "import numpy"],
    "flexmb --help": ["-m", "flexmb", "--help"],
    "flexmb check": ["-m", "flexmb", "check", MAIN],
    "flexmb check --build": ["-m", "flexmb", "check", "--build", MAIN],
}


def best_wall(args, env, repeat):
    best = float("inf")
    for _ in range(repeat):
        t0 = time.perf_counter()
        subprocess.run([sys.executable, *args], env=env, cwd=REPO, check=True, stdout=subprocess.DEVNULL)
        best = min(best, time.perf_counter() - t0)
    return best


def main(argv=None):
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeat", type=int, default=7)
    ap.add_argument("--json", default=None)
    args = ap.parse_args(argv)
    out = {}
    with tempfile.TemporaryDirectory() as cache:
        settings = {
            "cached": {**{k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"},
                       "PYTHONPYCACHEPREFIX": cache},
            "as set here": dict(os.environ),
        }
        for label, env in settings.items():
            for name, cmd in CASES.items():               # first run: writes the cache where it is allowed
                subprocess.run([sys.executable, *cmd], env=env, cwd=REPO, check=True, stdout=subprocess.DEVNULL)
            out[label] = {name: best_wall(cmd, env, args.repeat) for name, cmd in CASES.items()}
    print(f"start-up, best of {args.repeat} fresh processes (wall s); target <= 0.3 s for --help and check")
    print(f"{'':28s} {'cached bytecode':>16s} {'environment as set here':>24s}")
    for name in CASES:
        print(f"{name:28s} {out['cached'][name]:16.3f} {out['as set here'][name]:24.3f}")
    write_json(args.json, out)


if __name__ == "__main__":
    main()
