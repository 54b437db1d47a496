"""The command line with the loader and the engine replaced by fakes (``cli.load_scenario``
and ``cli.run_simulation`` are the seams ``flexmb.cli`` calls)."""
from __future__ import annotations

import io
import json
import re
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import flexmb
from flexmb import cli
from flexmb.errors import ModelError, ScenarioError, SimulationFailed
from flexmb.results import BodyResult, JointResult, Results
from flexmb.scenario.spec import (BeamModes, BodySpec, Boundary, DriverKind, DriverSpec, Geometry,
                                  JointSpec, JointType, Material, OutputsSpec, Scenario, Section,
                                  SolverSpec)

REPO = Path(__file__).resolve().parents[1]
T_END = 0.05
AMP = 0.25e-3                           # (m) amplitude of y.1 in the fake engine's output


def make_scenario(*, plots=True, animation=True) -> Scenario:
    shaft = BodySpec(name="shaft", kind="flexible",
                     geometry=Geometry(1.0, Section("circle", 0.02)),
                     material=Material(2.07e11, 7700.0),
                     shapes=BeamModes(Boundary.PINNED_PINNED, axial=1, bending=2))
    joints = {"base": JointSpec("base", JointType.PRISMATIC, "world", axis=np.array([0, 1.0, 0])),
              "spin": JointSpec("spin", JointType.REVOLUTE, "base", child="shaft",
                                axis=np.array([1.0, 0, 0]))}
    drivers = {"base": DriverSpec("base", DriverKind.HARMONIC,
                                  {"amplitude": 1.27e-5, "frequency": 1000.0, "phase": 0.0,
                                   "offset": 0.0}),
               "spin": DriverSpec("spin", DriverKind.SPEED, {"speed": 235.619, "initial": 0.0})}
    return Scenario(name="shaft_fake", description="fake shaft for the CLI tests",
                    bodies={"shaft": shaft}, joints=joints, drivers=drivers, initial_bodies={},
                    initial_joints={}, solver=SolverSpec(t_end=T_END, output_step=1e-4),
                    outputs=OutputsSpec(plots=plots, animation=animation),
                    source="scenarios/fake.yaml", resolved_yaml="name: shaft_fake\n")


def make_results(n: int = 501, t_stop: float = T_END, scale: float = 1.0) -> Results:
    t = np.linspace(0.0, t_stop, n)
    names = ("axial.1", "y.1", "y.2", "z.1", "z.2")
    q = np.zeros((n, 5))
    q[:, 1] = scale * AMP * np.cos(2 * np.pi * 40 * t)
    q[:, 2] = scale * 1e-5 * np.sin(2 * np.pi * 1000 * t)
    q[:, 3] = scale * 1e-4 * np.sin(2 * np.pi * 40 * t)
    rot = np.tile(np.eye(3), (n, 1, 1))
    body = BodyResult(names, q, np.gradient(q, t, axis=0), np.zeros((n, 3)), rot)
    w = 2 * np.pi * 1000
    joints = {"base": JointResult((1.27e-5 * np.sin(w * t))[:, None],
                                  (1.27e-5 * w * np.cos(w * t))[:, None]),
              "spin": JointResult((235.619 * t)[:, None], np.full((n, 1), 235.619))}
    return Results(name="shaft_fake", time=t, bodies={"shaft": body}, joints=joints,
                   steps=321, rhs_evaluations=4000, wall_time_s=0.25, t_end=T_END)


class Fakes:
    def __init__(self, monkeypatch, scenario=None):
        self.scenario = scenario or make_scenario()
        self.load_calls: list = []
        self.progress_calls = 0
        self.simulate = self._complete
        monkeypatch.setattr(cli, "load_scenario", self._load)
        monkeypatch.setattr(cli, "run_simulation", lambda sc, progress: self.simulate(sc, progress))

    def _load(self, path, overrides):
        self.load_calls.append((path, overrides))
        if isinstance(self.scenario, Exception):
            raise self.scenario
        return self.scenario

    def _complete(self, sc, progress):
        for t in np.linspace(0, T_END, 5):
            progress(t, T_END)
            self.progress_calls += 1
        return make_results()


@pytest.fixture
def fakes(monkeypatch):
    return Fakes(monkeypatch)


def snapshot(directory: Path) -> dict[str, bytes]:
    return {str(p.relative_to(directory)): p.read_bytes()
            for p in sorted(directory.rglob("*")) if p.is_file()}


def run_ok(out: Path, *extra: str) -> None:
    assert cli.main(["run", "scenarios/fake.yaml", "--out", str(out), "--quiet", *extra]) == 0


# ---------------------------------------------------------------------------- run
def test_run_writes_every_file(fakes, tmp_path, capsys):
    out = tmp_path / "runs" / "x"
    code = cli.main(["run", "scenarios/fake.yaml", "--out", str(out),
                     "--set", "drivers.spin.speed=10000 rpm", "--set", "solver.t_end=0.05 s"])
    captured = capsys.readouterr()
    assert code == 0, captured.err
    assert fakes.load_calls == [("scenarios/fake.yaml",
                                 ["drivers.spin.speed=10000 rpm", "solver.t_end=0.05 s"])]
    assert fakes.progress_calls == 5
    assert "\r" not in captured.err                      # stderr is not a terminal: no bar
    files = sorted(str(p.relative_to(out)) for p in out.rglob("*") if p.is_file())
    assert files == ["animation.html", "plots/joints.png", "plots/shaft_bending.png",
                     "results.h5", "summary.json"]      # axial coordinates all zero: no figure
    assert (out / "plots" / "shaft_bending.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    back = Results.load(out / "results.h5")
    np.testing.assert_array_equal(back["shaft"].q_f, make_results()["shaft"].q_f)
    assert back.scenario_yaml == "name: shaft_fake\n"    # filled from the scenario
    assert back.extra["joint_types"] == {"base": "prismatic", "spin": "revolute"}
    summary = json.loads((out / "summary.json").read_text())
    assert summary["name"] == "shaft_fake" and summary["t_end"] == T_END
    assert summary["steps"] == 321 and summary["wall_time_s"] == 0.25
    assert summary["max_abs"]["shaft"]["y.1"] == pytest.approx(AMP, rel=1e-12)
    page = (out / "animation.html").read_text()
    assert "<title>shaft_fake - flexmb animation</title>" in page and "MeshCat.Viewer" in page
    assert re.search(r"<(script|link|img|iframe)[^>]*(src|href)=", page) is None   # nothing fetched
    # the printed summary: facts, the mm table, every file written
    assert "shaft_fake: simulated 0.05 s of 0.05 s in 321 steps" in captured.out
    row = next(line for line in captured.out.splitlines() if " y.1 " in line)
    assert row.split() == ["shaft", "y.1", "0.25"]
    for name in ("results.h5", "summary.json", "shaft_bending.png", "joints.png", "animation.html"):
        assert name in captured.out
    assert not [p for p in out.parent.iterdir() if p.name.startswith(".")]   # no temporary left


def test_default_out_dir_and_flags(fakes, tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    assert cli.main(["run", "s.yaml", "--quiet", "--no-plots", "--no-animation"]) == 0
    assert capsys.readouterr().out == ""                 # --quiet prints nothing
    out = tmp_path / "runs" / "shaft_fake"
    assert sorted(p.name for p in out.iterdir()) == ["results.h5", "summary.json"]


def test_rerun_removes_stale_plots(fakes, tmp_path):
    out = tmp_path / "run"
    run_ok(out)
    (out / "plots" / "old_body_bending.png").write_bytes(b"stale")
    (out / "notes.txt").write_text("mine")
    run_ok(out)
    assert sorted(p.name for p in (out / "plots").iterdir()) == ["joints.png",
                                                                 "shaft_bending.png"]
    assert (out / "notes.txt").read_text() == "mine"     # not ours: left alone
    fakes.scenario = make_scenario(plots=False)          # the scenario's outputs are honoured
    run_ok(out)
    assert not (out / "plots").exists() and (out / "animation.html").exists()


def test_progress_bar_draws_on_a_terminal_and_throttles():
    stream = io.StringIO()
    bar = cli.ProgressBar(enabled=True, stream=stream)
    for t in np.linspace(0, 1.0, 1000):                  # 1000 calls within ~ms: few redraws
        bar(t, 1.0)
    drawn = stream.getvalue()
    assert drawn.count("\r") <= 3 and "100%" in drawn and "\n" not in drawn
    bar.clear()
    assert stream.getvalue().endswith("\r\x1b[K")
    quiet = io.StringIO()
    cli.ProgressBar(enabled=False, stream=quiet)(0.5, 1.0)
    assert quiet.getvalue() == ""


# ---------------------------------------------------------------------------- errors
def test_scenario_error_exit_2_one_line(fakes, tmp_path, capsys):
    line = "scenarios/x.yaml:14:7: drivers.spin.speed: expected a speed (e.g. '2250 rpm'), got 'fast'"
    fakes.scenario = ScenarioError([line])
    assert cli.main(["run", "scenarios/x.yaml", "--out", str(tmp_path / "o")]) == 2
    captured = capsys.readouterr()
    assert captured.err == line + "\n" and captured.out == ""
    assert not (tmp_path / "o").exists()


def test_several_problems_one_line_each(fakes, capsys):
    problems = ["a.yaml:1:1: name: expected a string, got 3",
                "a.yaml:4:3: joints.spin.axis: expected x, y or z, got 'w'\n(continued)"]
    fakes.scenario = ScenarioError(problems)
    assert cli.main(["check", "a.yaml"]) == 2
    assert capsys.readouterr().err.splitlines() == [
        problems[0], "a.yaml:4:3: joints.spin.axis: expected x, y or z, got 'w'; (continued)"]


def test_model_error_from_the_engine_is_exit_2(fakes, tmp_path, capsys):
    def bad(sc, progress):
        raise ModelError("models/shaft.yaml:3:5: geometry.length: expected > 0 m, got -1 m")
    fakes.simulate = bad
    assert cli.main(["run", "s.yaml", "--out", str(tmp_path / "o")]) == 2
    assert capsys.readouterr().err == \
        "models/shaft.yaml:3:5: geometry.length: expected > 0 m, got -1 m\n"


def test_set_without_equals_is_a_usage_error(fakes, capsys):
    assert cli.main(["run", "s.yaml", "--set", "drivers.spin.speed"]) == 2
    assert "expected KEY=VALUE" in capsys.readouterr().err
    assert fakes.load_calls == []


def test_simulation_failed_keeps_the_earlier_run(fakes, tmp_path, capsys):
    out = tmp_path / "run"
    run_ok(out)
    before = snapshot(out)

    def failing(sc, progress):
        partial = make_results(n=101, t_stop=0.01, scale=3.0)
        partial["shaft"].q_f[-1, 1] = np.nan
        raise SimulationFailed("state became non-finite (y.1)", t_fail=0.01, partial=partial)

    fakes.simulate = failing
    assert cli.main(["run", "s.yaml", "--out", str(out)]) == 3
    err = capsys.readouterr().err.splitlines()
    assert err[0] == "flexmb: simulation failed at t = 0.01 s: state became non-finite (y.1)"
    assert "results.partial.h5" in err[1] and "summary.partial.json" in err[1]
    after = snapshot(out)
    assert set(after) == set(before) | {"results.partial.h5", "summary.partial.json"}
    assert {k: after[k] for k in before} == before       # earlier files byte-identical
    partial = Results.load(out / "results.partial.h5")
    assert partial.status == "failed" and partial.time[-1] == pytest.approx(0.01)
    summary = json.loads((out / "summary.partial.json").read_text())
    assert summary["status"] == "failed" and summary["t_end"] == T_END
    assert summary["max_abs"]["shaft"]["y.1"] == pytest.approx(3 * AMP, rel=1e-12)
    # a later successful run clears the stale partial files
    fakes.simulate = fakes._complete
    run_ok(out)
    assert not (out / "results.partial.h5").exists()


def test_failure_while_plotting_leaves_the_directory_untouched(fakes, tmp_path, monkeypatch,
                                                                capsys):
    out = tmp_path / "run"
    run_ok(out)
    before = snapshot(out)
    import flexmb.viz.plots

    def broken(results, out_dir):
        (Path(out_dir) / "plots").mkdir(exist_ok=True)
        (Path(out_dir) / "plots" / "half.png").write_bytes(b"half")
        raise RuntimeError("font cache exploded")

    monkeypatch.setattr(flexmb.viz.plots, "plot_results", broken)
    fakes.simulate = lambda sc, progress: make_results(scale=2.0)
    assert cli.main(["run", "s.yaml", "--out", str(out)]) == 1
    assert capsys.readouterr().err == ("flexmb: internal error: RuntimeError: font cache "
                                       "exploded (run with --debug for the traceback)\n")
    assert snapshot(out) == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["run"]   # temporary removed
    with pytest.raises(RuntimeError, match="font cache"):
        cli.main(["run", "s.yaml", "--out", str(out), "--debug"])
    assert snapshot(out) == before


def test_keyboard_interrupt_exit_130(fakes, tmp_path, capsys):
    def interrupted(sc, progress):
        raise KeyboardInterrupt
    fakes.simulate = interrupted
    out = tmp_path / "o"
    assert cli.main(["run", "s.yaml", "--out", str(out)]) == 130
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "interrupted" in err
    assert not out.exists()


# ---------------------------------------------------------------------------- other verbs
def test_check(fakes, capsys):
    assert cli.main(["check", "s.yaml", "--set", "a.b=1"]) == 0
    assert capsys.readouterr().out == "OK: shaft_fake (1 bodies, 2 joints, 5 elastic coordinates)\n"
    assert fakes.load_calls == [("s.yaml", ["a.b=1"])]


def test_python_dash_m():
    env = {**os.environ, "PYTHONPATH": str(REPO) + os.pathsep + os.environ.get("PYTHONPATH", "")}
    proc = subprocess.run([sys.executable, "-m", "flexmb", "check", "no-such-file.yaml"], cwd=REPO, env=env,
                          capture_output=True, text=True, timeout=60)
    assert proc.returncode == 2
    assert "no-such-file.yaml" in proc.stderr
    proc = subprocess.run([sys.executable, "-m", "flexmb", "--version"], cwd=REPO, env=env,
                          capture_output=True, text=True, timeout=60)
    assert proc.returncode == 0 and proc.stdout.strip() == f"flexmb {flexmb.__version__}"
