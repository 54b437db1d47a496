"""The README's documented call of the unbalance response works as written: ``flexmb.analysis.modes.unbalance_response(sc,
speeds)`` after a plain ``import flexmb`` in a fresh interpreter (it raised AttributeError unless flexmb.analysis.modes had
been imported first), with the speeds as an array or any spec ``modes`` takes."""
from __future__ import annotations

import json
import os
import re
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def _readme_call() -> str:
    """The README's Python expression for the unbalance response (the one place it is documented)."""
    text = (ROOT / "README.md").read_text()
    calls = set(re.findall(r"`(flexmb\.analysis\.modes\.unbalance_response\([^`]*\))`", text))
    assert len(calls) == 1, calls
    return calls.pop()


def test_readme_unbalance_response_call_in_a_fresh_interpreter():
    """The stepped rotor (README's Bode plot): the call as written, speeds an rpm range and then a list of quantities,
    in a subprocess that imports nothing but flexmb; the disks' largest amplitude is at the 2821 rpm critical speed
    (grid of 100 rpm: within one step)."""
    call = _readme_call()
    assert call == "flexmb.analysis.modes.unbalance_response(sc, speeds)"
    code = "\n".join([
        "import json, numpy as np",
        "import flexmb",
        f"sc = flexmb.load({str(ROOT / 'scenarios' / 'stepped_rotor.yaml')!r})",
        "out = {}",
        "for speeds in ('500:5000:46 rpm', ['2000 rpm', '2821 rpm', 300.0]):",
        f"    resp = {call}",
        "    U = resp.points['disk1']",
        "    out[str(speeds)] = [resp.speeds.tolist(), np.abs(U).max(axis=1).tolist()]",
        "print(json.dumps(out))"])
    env = dict(os.environ, PYTHONPATH=str(ROOT) + os.pathsep + os.environ.get("PYTHONPATH", ""))
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env, cwd=ROOT)
    assert r.returncode == 0, r.stderr
    data = json.loads(r.stdout)
    speeds, amp = data["500:5000:46 rpm"]
    rpm = [w * 60 / (2 * 3.141592653589793) for w in speeds]
    peak = rpm[amp.index(max(amp))]
    assert abs(peak - 2821) <= 100
    speeds, amp = data[str(['2000 rpm', '2821 rpm', 300.0])]
    assert len(speeds) == 3 and abs(speeds[1] * 60 / (2 * 3.141592653589793) - 2821) < 1e-9 and speeds[2] == 300.0
