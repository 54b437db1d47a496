"""Every shipped scenario through the real CLI (loader + engine + outputs) on a short horizon, and
bad inputs giving exit 2 with one line naming file, line, key path, expected and found."""
from __future__ import annotations

import json
import shutil
import subprocess
import sys
from pathlib import Path

import h5py
import numpy as np
import pytest

from flexmb import cli

REPO = Path(__file__).resolve().parents[1]
SCENARIOS = sorted((REPO / "scenarios").glob("*.yaml"))


def test_scenarios_are_shipped():
    names = {p.stem for p in SCENARIOS}
    assert {"shaft_base", "shaft_base_60hz", "shaft_const_2250", "shaft_const_10000", "shaft_const_25000",
            "shaft_ramp_2250", "shaft_single_plane"} <= names
    for p in SCENARIOS:   # each starts with a comment saying what it shows and what to expect
        head = p.read_text().splitlines()[:3]
        assert all(line.startswith("#") for line in head), p.name
        assert "Expect" in p.read_text(), p.name


@pytest.mark.parametrize("path", SCENARIOS, ids=[p.stem for p in SCENARIOS])
def test_every_scenario_runs_through_the_cli(path, tmp_path, capsys):
    out = tmp_path / "run"
    code = cli.main(["run", str(path), "--out", str(out), "--quiet", "--set", "solver.t_end=0.004 s",
                     "--set", "solver.output_step=2e-4 s"])
    assert code == 0, capsys.readouterr().err
    summary = json.loads((out / "summary.json").read_text())
    assert summary["status"] == "complete" and abs(summary["time_reached"] - 0.004) < 1e-12
    with h5py.File(out / "results.h5") as f:
        t = f["time"][()]
        assert t[0] == 0.0 and abs(t[-1] - 0.004) < 1e-12
        for body in f["bodies"]:
            q = f["bodies"][body]["q_f"][()]
            assert q.shape == (len(t), len(f["bodies"][body]["q_f"].attrs["names"]))
            assert np.all(np.isfinite(q))
            R = f["bodies"][body]["rotation"][()]
            np.testing.assert_allclose(R[-1] @ R[-1].T, np.eye(3), atol=1e-9)
    has_bending = any(np.any(np.isin(f_kinds, "bending")) for f_kinds in _kinds(out / "results.h5"))
    assert bool(list((out / "plots").glob("*_bending.png"))) == has_bending
    assert (out / "plots" / "energy.png").exists() == (summary["energy"] is not None)
    assert (out / "animation.html").exists()


def _kinds(path):
    with h5py.File(path) as f:
        return [[k.decode() if isinstance(k, bytes) else str(k) for k in g.attrs["coordinate_kinds"]]
                for g in f["bodies"].values()]


def test_check_verb_on_the_main_job(capsys):
    """Plain ``check`` validates and estimates the memory; ``--build`` also builds the model and estimates the
    work (exact propagation here)."""
    assert cli.main(["check", str(REPO / "scenarios" / "shaft_base.yaml")]) == 0
    out = capsys.readouterr().out.splitlines()
    assert out[0] == "OK: shaft_base (1 body, 2 joints, 5 elastic coordinates): valid"
    assert out[1].startswith("estimated memory: ") and "5002 output samples x 68 values" in out[1]
    assert cli.main(["check", "--build", str(REPO / "scenarios" / "shaft_base.yaml")]) == 0
    out = capsys.readouterr().out.splitlines()
    assert out[0] == "OK: shaft_base (1 body, 2 joints, 5 elastic coordinates)"
    assert out[-1].startswith("estimated work (exact): ")


def test_plain_check_imports_no_model_code():
    """``flexmb check`` reads the file without Pinocchio, scipy or pint (what makes it start in a fraction of a
    second); ``--build`` needs them. The imports are the measurable cause; the time itself is measured in
    benchmarks/bench_startup.py, not here."""
    import subprocess
    import sys
    code = ("import sys; from flexmb import cli; cli.main(sys.argv[1:]); "
            "print(sorted(m for m in ('pinocchio', 'scipy', 'pint', 'h5py', 'matplotlib') if m in sys.modules))")
    main = str(REPO / "scenarios" / "shaft_base.yaml")
    plain = subprocess.run([sys.executable, "-c", code, "check", main], capture_output=True, text=True, check=True)
    assert plain.stdout.splitlines()[-1] == "[]", plain.stdout
    built = subprocess.run([sys.executable, "-c", code, "check", "--build", main], capture_output=True, text=True,
                           check=True)
    assert "'pinocchio'" in built.stdout.splitlines()[-1], built.stdout


GOOD = """name: t
bodies:
  shaft: {{model: {model}}}
joints:
  base: {{type: prismatic, axis: y, parent: world}}
  spin: {{type: revolute, axis: x, parent: {parent}, child: shaft}}
drivers:
  base: {{harmonic: {{amplitude: 1.27e-5 m, frequency: 1000 Hz}}}}
  spin: {{{driver}: {speed}}}
solver: {{t_end: 0.01 s, output_step: 1e-4 s, {solver_extra}}}
"""


def _write(tmp_path, **kw):
    model = tmp_path / "models" / "shaft.yaml"
    model.parent.mkdir(exist_ok=True)
    shutil.copy(REPO / "models" / "seed_shaft.yaml", model)
    vals = dict(model="models/shaft.yaml", parent="base", driver="speed", speed="2250 rpm", solver_extra="rtol: 1e-8")
    vals.update(kw)
    p = tmp_path / "s.yaml"
    p.write_text(GOOD.format(**vals))
    return p


def _line_of(path, needle):
    for i, line in enumerate(Path(path).read_text().splitlines(), 1):
        if needle in line:
            return i
    raise AssertionError(needle)


@pytest.mark.parametrize("kw,needle,expect", [
    (dict(solver_extra="rtoll: 1e-8"), "rtoll", ["solver.rtoll", "unknown key 'rtoll'", "did you mean 'rtol'"]),
    (dict(driver="sped"), "sped", ["drivers.spin.sped", "unknown driver 'sped'", "did you mean 'speed'"]),
    (dict(speed="2250 kg"), "2250 kg", ["drivers.spin.speed", "expected an angular speed", "'2250 kg'"]),
    (dict(parent="bsae"), "bsae", ["joints.spin.parent", "unknown joint or body 'bsae'", "did you mean 'base'"]),
    (dict(model="models/nope.yaml"), "nope", ["bodies.shaft.model", "nope.yaml"]),
])
def test_bad_input_exit_2_one_line(tmp_path, capsys, kw, needle, expect):
    p = _write(tmp_path, **kw)
    out = tmp_path / "out"
    code = cli.main(["run", str(p), "--out", str(out), "--quiet"])
    err = capsys.readouterr().err.strip()
    assert code == 2
    assert "\n" not in err and "Traceback" not in err
    assert err.startswith(f"{p}:{_line_of(p, needle)}:"), err
    for e in expect:
        assert e in err, err
    assert not out.exists()          # nothing written for bad input


def test_negative_length_in_model_names_the_model_file(tmp_path, capsys):
    p = _write(tmp_path)
    model = tmp_path / "models" / "shaft.yaml"
    model.write_text(model.read_text().replace("length: 1 m", "length: -1 m"))
    assert cli.main(["check", str(p)]) == 2
    err = capsys.readouterr().err.strip()
    assert "\n" not in err
    assert f"{model}:{_line_of(model, 'length: -1 m')}:" in err
    assert "geometry.length" in err and "expected a positive length" in err and "-1 m" in err


def test_non_finite_state_exit_3_keeps_partial_and_earlier_run(tmp_path, capsys):
    """The single-plane shaft far above its critical speed overflows: exit 3, the time and the reason
    printed, the partial history kept, an earlier run's results untouched."""
    scen = REPO / "scenarios" / "shaft_single_plane.yaml"
    out = tmp_path / "run"
    assert cli.main(["run", str(scen), "--out", str(out), "--quiet", "--no-plots"]) == 0
    before = (out / "results.h5").read_bytes()
    code = cli.main(["run", str(scen), "--out", str(out), "--quiet", "--no-plots",
                     "--set", "drivers.spin.speed=60000 rpm", "--set", "solver.t_end=2 s"])
    err = capsys.readouterr().err
    assert code == 3, err
    assert "simulation failed at t =" in err
    assert (out / "results.h5").read_bytes() == before
    with h5py.File(out / "results.partial.h5") as f:
        t = f["time"][()]
        q = f["bodies"]["shaft"]["q_f"][()]
        assert f.attrs["status"] == "failed"
    assert 0.05 < t[-1] < 2.0 and np.all(np.isfinite(q))
    # γ = sqrt(ω² − ω_n²) at 60000 rpm ≈ 6.28e3 1/s: overflow of 0.25 mm·cosh(γt) near t ≈ 0.11 s
    gamma = np.sqrt((60000 * np.pi / 30) ** 2 - 255.86**2)
    assert abs(t[-1] - (np.log(2.0) + np.log(np.finfo(float).max) - np.log(0.25e-3)) / gamma) < 0.01


def test_console_script_main_job_subprocess(tmp_path):
    """The installed console script, as a user runs it (short horizon)."""
    exe = shutil.which("flexmb") or sys.executable
    cmd = [exe] if exe.endswith("flexmb") else [exe, "-m", "flexmb"]
    r = subprocess.run(cmd + ["run", str(REPO / "scenarios" / "shaft_base.yaml"), "--out", str(tmp_path / "o"),
                              "--set", "solver.t_end=0.01 s"], capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    assert "y.1" in r.stdout and "results.h5" in r.stdout
