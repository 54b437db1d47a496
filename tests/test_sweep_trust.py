"""A sweep records nothing as finished that did not finish, loses no case silently, resumes only what is
unchanged, and takes its overrides in the two forms ``flexmb.load`` takes.

- Stop signals (SIGINT, SIGTERM, SIGHUP to the process group), in this process (``--workers 1``) and on the
  local pool: the sweep stops, the running cases are recorded interrupted (never finished, the engine's cut
  history kept as results.partial.h5 with status 'interrupted'), exit 130 with one line, and the next run reads
  none of them back.
- The fingerprint covers every file the scenario reads, by content (a model file, a mesh file), and flexmb's
  version: after an edit nothing is read back.
- A pool worker that dies takes only its own case: the other workers' cases complete once, the case runs
  again, a case that always kills its worker is lost after the retries; the CLI exits 3.
- A Dask scheduler killed mid-sweep: one line on stderr (what happened, how to resume), exit 1.
- ``overrides`` as a dict or as ``KEY=VALUE`` strings give the same sweep (and the same ``modes_sweep``); the
  README's documented call runs as written.
"""
from __future__ import annotations

import json
import os
import re
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

import flexmb
import flexmb.analysis.sweep as sweeps
from flexmb import cli
from flexmb.errors import ScenarioError
from flexmb.analysis.sweep import resumed_count

REPO = Path(__file__).resolve().parents[1]
CODE = str(Path(flexmb.__file__).resolve().parents[1])     # the flexmb under test, for the subprocesses
SHAFT = str(REPO / "scenarios" / "shaft_const_2250.yaml")
SHORT = ["solver.t_end=0.004 s", "solver.output_step=2e-4 s"]
# dop853 on the seed shaft integrates ~0.035 s of simulated time per wall second here: 20 s of simulated time
# keeps every case running for minutes, far longer than the few seconds before the signal
LONG = ["solver.method=dop853", "solver.t_end=20 s"]
GRACE_S = getattr(sweeps, "GRACE_S", 10.0)   # how long the workers get to record a stop (flexmb 0.6.0 had none)


def _sets(overrides):
    return sum((["--set", s] for s in overrides), [])


def _outcome(case_dir: Path) -> dict | None:
    try:
        return json.loads((case_dir / "outcome.json").read_text())
    except (OSError, ValueError):
        return None


def _wait_running(out: Path, n: int, proc, timeout=20.0) -> None:
    """Until ``n`` cases run (their outcome.json says so), or ``timeout`` s (flexmb 0.6.0 wrote nothing while a
    case ran: then the cases are taken to run by then; they start within ~5 s on a busy machine)."""
    t0 = time.monotonic()
    while time.monotonic() - t0 < timeout:
        if sum(1 for d in out.glob("runs/case*") if (_outcome(d) or {}).get("running")) >= n:
            return
        if proc.poll() is not None:
            pytest.fail(f"the sweep ended early: {proc.communicate()}")
        time.sleep(0.05)


def _reset_signals():                        # the child starts as from a terminal, whatever the test runner ignores
    for s in (signal.SIGINT, signal.SIGTERM, signal.SIGHUP):
        signal.signal(s, signal.SIG_DFL)


def _probe_resume(out, vary, overrides):
    """How many cases the next run of the same sweep reads back (it is stopped at its first progress report,
    which comes after the finished cases are read and before any case runs)."""
    seen = []

    def probe(done, total, failed):
        seen.append(done)
        raise KeyboardInterrupt
    with pytest.raises(KeyboardInterrupt):
        flexmb.sweep(SHAFT, vary, out=out, workers=1, overrides=overrides, progress=probe)
    return seen[0]


@pytest.mark.parametrize("sig,workers", [(signal.SIGINT, 1), (signal.SIGTERM, 2), (signal.SIGHUP, 2)])
def test_a_stop_signal_to_the_process_group_records_running_cases_interrupted(tmp_path, sig, workers):
    """The signal reaches the sweep and its workers (as Ctrl-C does in a terminal): exit 130 within the grace
    time, one line on stderr; every running case recorded interrupted (status 130, not finished) with its cut
    history in results.partial.h5 (status 'interrupted'), none finished, no results.h5, no case started after
    the signal, no sweep.h5; the next run reads none of them back."""
    out = tmp_path / "s"
    vary = "drivers.spin.speed=1000, 2000, 3000 rpm"
    proc = subprocess.Popen([sys.executable, "-m", "flexmb", "sweep", SHAFT, "--vary", vary, "--out", str(out),
                             "--workers", str(workers), "--quiet", "--no-plots"] + _sets(LONG),
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, start_new_session=True,
                            preexec_fn=_reset_signals, env=dict(os.environ, PYTHONPATH=CODE))
    try:
        _wait_running(out, workers, proc)
        time.sleep(3.0)                  # into the integration (preflight takes ~0.3 s alone, more on a busy machine)
        t_signal = time.monotonic()
        os.killpg(proc.pid, sig)
        stdout, stderr = proc.communicate(timeout=GRACE_S + 20)
        stopped_in = time.monotonic() - t_signal
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.communicate()
    assert proc.returncode == 130, (stdout, stderr)
    lines = stderr.strip().splitlines()
    assert len(lines) == 1, stderr
    assert re.match(rf"flexmb sweep: interrupted \({signal.Signals(sig).name}\): 0 of 3 cases finished and kept in "
                    rf".*; {workers} running case\(s\) recorded interrupted \(not finished\); sweep.h5 not written; "
                    r"run the same sweep again to resume$", lines[0]), lines[0]
    assert stopped_in < GRACE_S, stopped_in     # the workers stopped when asked, not by the kill
    assert not (out / "sweep.h5").exists()
    running = sorted(d for d in out.glob("runs/case*") if (d / "outcome.json").exists())
    assert len(running) == workers                     # the cases that ran; nothing started after the signal
    for d in running:
        o = _outcome(d)
        assert o["finished"] is False and o["status"] == 130 and not o.get("running"), o
        m = re.match(r"interrupted at t = ([0-9.e+-]+) s of 20 s", o["message"])
        # in this process the case has had the 3 s to itself: it is into its integration; a pool worker shares
        # the cores and may still be at t = 0 on a busy machine (recorded interrupted all the same)
        assert m and (0 < float(m.group(1)) < 20 if workers == 1 else 0 <= float(m.group(1)) < 20), o["message"]
        assert not (d / "results.h5").exists()
        part = flexmb.Results.load(d / "results.partial.h5")
        assert part.status == "interrupted" and part.time[-1] == pytest.approx(float(m.group(1)), rel=1e-5)
    assert _probe_resume(out, {"drivers.spin.speed": "1000, 2000, 3000 rpm"}, LONG) == 0


# ---------------------------------------------------------------------------- what a resume reads back
def _copy_scenario(tmp_path) -> Path:
    """The seed shaft scenario and its model in tmp_path (models/ beside scenarios/, as in the repository)."""
    (tmp_path / "models").mkdir()
    (tmp_path / "scenarios").mkdir()
    (tmp_path / "models" / "seed_shaft.yaml").write_text((REPO / "models" / "seed_shaft.yaml").read_text())
    sc = tmp_path / "scenarios" / "shaft.yaml"
    sc.write_text(Path(SHAFT).read_text())
    return sc


def test_a_resume_reruns_every_case_after_a_model_file_changes(tmp_path):
    """The model file (not the scenario, not the overrides) gets another diameter: no case is read back, and
    the rerun's amplitudes are the new model's (each case equals its own single run of the edited files)."""
    sc = _copy_scenario(tmp_path)
    out, vary = tmp_path / "s", {"drivers.spin.speed": "1000, 3000 rpm"}
    first = flexmb.sweep(str(sc), vary, out=out, workers=1, overrides=SHORT)
    assert resumed_count(flexmb.sweep(str(sc), vary, out=out, workers=1, overrides=SHORT)) == 2
    model = tmp_path / "models" / "seed_shaft.yaml"
    text = model.read_text()
    assert "0.020 m" in text
    model.write_text(text.replace("0.020 m", "0.025 m"))
    again = flexmb.sweep(str(sc), vary, out=out, workers=1, overrides=SHORT)
    assert resumed_count(again) == 0
    assert not np.allclose(again["max_abs"].values, first["max_abs"].values)
    for i, rpm in enumerate((1000, 3000)):
        res = flexmb.simulate(flexmb.load(sc, overrides=SHORT + [f"drivers.spin.speed={rpm} rpm"]))
        for j, name in enumerate(again["coordinate"].values):
            body, coord = str(name).split("/")
            assert again["max_abs"].values[i, j] == np.abs(res[body].q_f[:, res[body].names.index(coord)]).max()


def test_the_fingerprint_covers_mesh_files_by_content_and_flexmbs_version(tmp_path, monkeypatch):
    """A case recorded finished is read back while every file its scenario reads is unchanged; rewriting the
    mesh file with another bar (the same file name), or another flexmb version, and it is not. (The case's record is made by ``run_case`` itself with the engine replaced by a stub: what is tested
    is the resume decision, which loads the scenario and never runs the engine.)"""
    meshio = pytest.importorskip("meshio")
    from flexmb.numerics.meshes import box_mesh
    mesh = tmp_path / "bar.msh"

    def write_box(length):
        m = box_mesh((length, 0.02, 0.02), (4, 1, 1))
        meshio.write(mesh, meshio.Mesh(m.p.T, [("tetra", m.t.T)]), file_format="gmsh22", binary=False)
    write_box(0.3)
    sc = tmp_path / "bar.yaml"
    sc.write_text("""name: bar
bodies:
  bar:
    kind: flexible
    material: {youngs_modulus: 2.07e11 Pa, density: 7700 kg/m^3, poisson_ratio: 0.3}
    shapes:
      fe_solid:
        mesh: {file: bar.msh}
        supports: [{at: [0, 0, 0], radius: 14.2 mm}]
        reduction: {method: modes, modes: 3}
joints:
  root: {type: fixed, parent: world, child: bar}
solver: {t_end: 0.01 s, output_step: 1e-3 s}
""")
    flexmb.load(sc)                                      # the scenario itself is valid

    class Done:                                          # what simulate returns, reduced to what run_case reads
        status, warnings, bodies = "complete", [], {}

        def summary(self):
            return {"status": "complete"}
    monkeypatch.setattr("flexmb.run.engine.simulate", lambda scenario: Done())
    case = tmp_path / "s" / "runs" / "case0000"
    o = sweeps.run_case(str(sc), ["solver.t_end=0.02 s"], str(case), keep="none")
    assert o["finished"] is True and o["status"] == 0
    inputs = dict(flexmb.load(sc).inputs)
    assert str(mesh) in inputs and str(sc) in inputs
    assert sweeps.resumable(str(sc), {"solver.t_end": "0.02 s"}, case, "none") is not None   # same, dict form
    assert sweeps.resumable(str(sc), ["solver.t_end=0.02 s"], case, "all") is None           # another keep
    text = mesh.read_text()
    write_box(0.4)                                       # the same file name, another bar
    assert mesh.read_text() != text
    assert sweeps.resumable(str(sc), ["solver.t_end=0.02 s"], case, "none") is None
    mesh.write_text(text)                                # back as it was: read back again
    assert sweeps.resumable(str(sc), ["solver.t_end=0.02 s"], case, "none") is not None
    monkeypatch.setattr("flexmb._version.__version__", "0.0.0-other")
    assert sweeps.resumable(str(sc), ["solver.t_end=0.02 s"], case, "none") is None


def test_outcomes_of_unfinished_kinds_are_never_read_back(tmp_path):
    """An outcome file without ``finished: true`` (flexmb 0.6.0's format, a running or interrupted record) is
    not read back even when its fingerprint matches."""
    case = tmp_path / "runs" / "case0000"
    o = sweeps.run_case(SHAFT, SHORT, str(case))
    assert o["finished"] is True and sweeps.resumable(SHAFT, SHORT, case) is not None
    rec = json.loads((case / "outcome.json").read_text())
    for change in ({"finished": False}, {"running": True, "finished": False}):
        (case / "outcome.json").write_text(json.dumps(rec | change))
        assert sweeps.resumable(SHAFT, SHORT, case) is None
    old = {k: v for k, v in rec.items() if k != "finished"}
    (case / "outcome.json").write_text(json.dumps(old))
    assert sweeps.resumable(SHAFT, SHORT, case) is None


# ---------------------------------------------------------------------------- a worker that dies
KILLS_ALWAYS, KILLS_ONCE = "3000 rpm", "2000 rpm"     # the items as given in the --vary list


def _dying_run_case(scenario_path, overrides, case_dir, keep="all"):
    """``run_case`` whose worker process dies (os._exit(7)) on the case at KILLS_ALWAYS every time and on the
    case at KILLS_ONCE the first time; every call is logged (one line: case name) beside the case directory."""
    case_dir = Path(case_dir)
    case_dir.parent.mkdir(parents=True, exist_ok=True)
    with open(case_dir.parent / "calls.log", "a") as f:
        f.write(case_dir.name + "\n")
    speed = dict(overrides)["drivers.spin.speed"]
    once = case_dir.parent / f"{case_dir.name}.killed-once"
    if speed == KILLS_ALWAYS or (speed == KILLS_ONCE and not once.exists()):
        once.touch()
        time.sleep(0.3)                  # the other worker is busy with its own case meanwhile
        os._exit(7)
    return _REAL_RUN_CASE(scenario_path, overrides, case_dir, keep)


_REAL_RUN_CASE = sweeps.run_case          # taken when this module is imported (here, and in each pool worker)


@pytest.fixture
def dying_workers(monkeypatch):
    """``flexmb.analysis.sweep.run_case`` replaced by ``_dying_run_case``: the pool sends the function it finds there
    (pickled by name, so the workers import this module and run it)."""
    monkeypatch.setattr(sweeps, "run_case", _dying_run_case)


def test_a_killed_worker_costs_only_its_own_case(tmp_path, dying_workers, monkeypatch, capsys):
    """Four cases on two workers; one worker dies on its first try at 2000 rpm, and at 3000 rpm every time:
    1000 and 4000 rpm run once and complete (equal to a clean sweep), 2000 rpm runs twice and completes,
    3000 rpm runs 1 + RETRIES times and is recorded lost (status 1, 'lost: ... exited with code 7'); the CLI
    says so on stderr and exits 3."""
    out = tmp_path / "s"
    code = cli.main(["sweep", SHAFT, "--vary", "drivers.spin.speed=1000, 2000, 3000, 4000 rpm", "--out", str(out),
                     "--workers", "2", "--quiet", "--no-plots"] + _sets(SHORT))
    err = capsys.readouterr().err.strip().splitlines()
    assert code == 3
    assert len(err) == 1 and err[0].startswith("flexmb sweep: 1 of 4 cases did not complete (1 lost with their "
                                               "worker process)"), err
    ds = xr.open_dataset(out / "sweep.h5", engine="h5netcdf")
    assert list(ds["status"].values) == [0, 0, 1, 0]
    assert re.match(rf"lost: its worker process died {1 + sweeps.RETRIES} time\(s\) running it \(last: exited "
                    r"with code 7\)", str(ds["message"].values[2])), str(ds["message"].values[2])
    calls = (out / "runs" / "calls.log").read_text().split()
    assert {c: calls.count(c) for c in set(calls)} == {"case0000": 1, "case0001": 2, "case0002": 1 + sweeps.RETRIES,
                                                       "case0003": 1}
    monkeypatch.setattr(sweeps, "run_case", _REAL_RUN_CASE)
    clean = flexmb.sweep(SHAFT, {"drivers.spin.speed": "1000, 2000, 4000 rpm"}, out=tmp_path / "c", workers=1,
                         overrides=SHORT)
    np.testing.assert_array_equal(ds["max_abs"].values[[0, 1, 3]], clean["max_abs"].values)
    assert _outcome(out / "runs" / "case0002") is None or _outcome(out / "runs" / "case0002")["finished"] is False


def _dies_on_start(conn):
    os._exit(5)


def test_workers_that_die_as_they_start_stop_the_sweep_with_one_line(tmp_path, monkeypatch, capsys):
    """Worker processes that die before they start (as a script's without its ``__main__`` guard do): no case
    is charged or recorded lost; after START_FAILURES deaths the sweep stops, exit 1 and one line naming the
    cause and the way out; nothing is recorded in the case directories."""
    monkeypatch.setattr(sweeps, "_worker_main", _dies_on_start)
    out = tmp_path / "s"
    code = cli.main(["sweep", SHAFT, "--vary", "drivers.spin.speed=1000, 2000, 3000 rpm", "--out", str(out),
                     "--workers", "2", "--quiet", "--no-plots"] + _sets(SHORT))
    err = capsys.readouterr().err.strip().splitlines()
    assert code == 1 and len(err) == 1, err
    assert err[0].startswith(f"flexmb sweep: the local pool's worker processes die as they start "
                             f"({sweeps.START_FAILURES} times, last: exited with code 5)"), err[0]
    assert "__main__" in err[0] and not list(out.glob("runs/*/outcome.json"))


def test_cli_exit_3_when_a_case_fails(tmp_path, capsys):
    """A case whose simulation fails (non-finite state at 1e7 rpm) is recorded, the others complete, the CLI
    exits 3 with one line on stderr."""
    code = cli.main(["sweep", str(REPO / "scenarios" / "shaft_single_plane.yaml"), "--vary",
                     "drivers.spin.speed=1000, 1e7 rpm", "--out", str(tmp_path / "s"), "--workers", "1", "--quiet",
                     "--no-plots"] + _sets(SHORT))
    err = capsys.readouterr().err.strip().splitlines()
    assert code == 3 and len(err) == 1 and err[0].startswith("flexmb sweep: 1 of 2 cases did not complete;"), err


# ---------------------------------------------------------------------------- a Dask scheduler that dies
def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def test_killing_the_dask_scheduler_is_one_line_and_exit_1(tmp_path):
    """A scheduler and one worker process (subprocesses on 127.0.0.1), a sweep of long cases on them, the
    scheduler killed (SIGKILL) while a case runs: the sweep ends by itself with exit 1 and one line naming the
    scheduler, what was kept and how to resume; no sweep.h5."""
    pytest.importorskip("distributed")
    port = _free_port()
    address = f"tcp://127.0.0.1:{port}"
    env = dict(os.environ, PYTHONPATH=CODE)
    procs = []

    def spawn(*args):
        p = subprocess.Popen([sys.executable, "-m", *args], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                             start_new_session=True, env=env, cwd=tmp_path)
        procs.append(p)
        return p
    try:
        scheduler = spawn("distributed.cli.dask_scheduler", "--host", "127.0.0.1", "--port", str(port),
                          "--no-dashboard")
        spawn("distributed.cli.dask_worker", address, "--nworkers", "1", "--nthreads", "1", "--no-dashboard")
        out = tmp_path / "s"
        sweep = subprocess.Popen([sys.executable, "-m", "flexmb", "sweep", SHAFT, "--vary",
                                  "drivers.spin.speed=1000, 2000 rpm", "--scheduler", address, "--out", str(out),
                                  "--no-plots"] + _sets(LONG), stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                                 text=True, start_new_session=True, env=env)
        procs.append(sweep)
        _wait_running(out, 1, sweep)
        os.killpg(scheduler.pid, signal.SIGKILL)
        stdout, stderr = sweep.communicate(timeout=60)   # the client gives up reconnecting after 5 s
    finally:
        for p in procs:
            if p.poll() is None:
                os.killpg(p.pid, signal.SIGKILL)
            p.wait()
    lines = stderr.strip().splitlines()
    assert sweep.returncode == 1, (stdout, stderr)
    assert len(lines) == 1, stderr
    assert lines[0].startswith(f"flexmb sweep: lost the Dask scheduler {address} ("), lines[0]
    assert lines[0].endswith("0 of 2 cases finished and kept in " + str(out / "runs") + "; sweep.h5 not written; "
                             "start the scheduler again (or leave out the scheduler to use the local pool) and run "
                             "the same sweep again to resume"), lines[0]
    assert not (out / "sweep.h5").exists() and stdout == ""


# ---------------------------------------------------------------------------- one form for overrides
def test_overrides_as_a_dict_or_as_key_value_strings_give_the_same_sweep(tmp_path):
    """``flexmb.sweep(overrides=...)`` takes what ``flexmb.load`` takes: a dict of YAML texts, a list of
    KEY=VALUE, a dict with a non-text value (used as it is: 0.004 is 0.004 s), one KEY=VALUE string; all four
    give the dataset of the list form, and the second of them reads the first's cases back (same meaning,
    same fingerprint)."""
    vary = {"drivers.spin.speed": "1000, 3000 rpm"}
    ref = flexmb.sweep(SHAFT, vary, out=tmp_path / "list", workers=1, overrides=SHORT)
    assert list(ref["status"].values) == [0, 0]
    forms = [{"solver.t_end": "0.004 s", "solver.output_step": "2e-4 s"},
             {"solver.t_end": 0.004, "solver.output_step": 2e-4}]
    for k, form in enumerate(forms):
        ds = flexmb.sweep(SHAFT, vary, out=tmp_path / f"d{k}", workers=1, overrides=form)
        xr.testing.assert_identical(ds.drop_vars("wall_time_s").drop_attrs(), ref.drop_vars("wall_time_s").drop_attrs())
    assert resumed_count(flexmb.sweep(SHAFT, vary, out=tmp_path / "list", workers=1, overrides=forms[0])) == 2
    one = flexmb.sweep(SHAFT, {"drivers.spin.speed": "1000 rpm"}, out=tmp_path / "one", workers=1,
                       overrides="solver.t_end=0.004 s")
    two = flexmb.sweep(SHAFT, {"drivers.spin.speed": "1000 rpm"}, out=tmp_path / "two", workers=1,
                       overrides={"solver.t_end": "0.004 s"})
    xr.testing.assert_identical(one.drop_vars("wall_time_s").drop_attrs(), two.drop_vars("wall_time_s").drop_attrs())


def test_modes_sweep_takes_both_forms(tmp_path):
    """``modes_sweep`` with the overrides as a dict and as KEY=VALUE strings: the same critical-speed map."""
    seed = str(REPO / "scenarios" / "campbell_seed.yaml")
    key, spec = "bodies.shaft.geometry.section.circle.diameter", "10, 20 mm"
    speeds = np.linspace(0, 40000, 41) * np.pi / 30
    a, _ = sweeps.modes_sweep(seed, key, spec, speeds=speeds, overrides=["bodies.shaft.shapes.beam_modes.bending=2"])
    b, _ = sweeps.modes_sweep(seed, key, spec, speeds=speeds, overrides={"bodies.shaft.shapes.beam_modes.bending": 2})
    c, _ = sweeps.modes_sweep(seed, key, spec, speeds=speeds)
    xr.testing.assert_identical(a, b)
    assert a.sizes["mode"] < c.sizes["mode"]             # the override took effect (2 bending modes, not 3)


def test_bad_overrides_and_a_scenario_loaded_with_other_overrides_are_refused(tmp_path):
    """Not KEY=VALUE, not a dict or list: one line each. A ``Scenario`` loaded with overrides is accepted with
    the same overrides and refused without them (the sweep loads each case from the file: they would be
    dropped silently)."""
    with pytest.raises(ScenarioError, match=r"^--set 'solver.t_end': expected KEY=VALUE"):
        flexmb.sweep(SHAFT, {"drivers.spin.speed": "1000 rpm"}, out=tmp_path / "a", overrides=["solver.t_end"])
    with pytest.raises(ScenarioError, match=r"^overrides: expected a dict \{dotted.key: value\} or a list"):
        flexmb.sweep(SHAFT, {"drivers.spin.speed": "1000 rpm"}, out=tmp_path / "b", overrides=42)
    sc = flexmb.load(SHAFT, overrides={"solver.t_end": "0.004 s"})
    with pytest.raises(ScenarioError, match=r"the Scenario given is not what this file gives with overrides=\{\}"):
        flexmb.sweep(sc, {"drivers.spin.speed": "1000 rpm"}, out=tmp_path / "c", workers=1)
    assert not (tmp_path / "c").exists()
    ds = flexmb.sweep(sc, {"drivers.spin.speed": "1000 rpm"}, out=tmp_path / "d", workers=1,
                      overrides=["solver.t_end=0.004 s"])
    assert list(ds["status"].values) == [0]


def _readme_calls() -> list[str]:
    text = (REPO / "README.md").read_text()
    calls = re.findall(r"`ds = (flexmb\.sweep\(.*?\))`", text, flags=re.S)
    assert calls, "the README documents a flexmb.sweep call"
    return [" ".join(c.split()) for c in calls]


def test_the_readmes_documented_call_runs_as_written(tmp_path, monkeypatch):
    """Each ``ds = flexmb.sweep(...)`` of the README, evaluated as written from a directory holding the
    repository's scenarios and models: every case complete, one dimension per varied key. (16 cases of 0.5 s
    simulated each, propagated exactly: ~7 s on the two-process pool here.)"""
    for name in ("scenarios", "models"):
        (tmp_path / name).symlink_to(REPO / name)
    monkeypatch.chdir(tmp_path)
    for call in _readme_calls():
        ds = eval(call, {"flexmb": flexmb})              # noqa: S307 - the README's own text
        assert (ds["status"].values == 0).all(), ds["message"].values
        assert set(ds["status"].dims) == set(json.loads(ds.attrs["varied"]))
