"""``flexmb sweep`` and ``flexmb.sweep``: the dataset equals single runs case by case, failing cases are
recorded and the rest complete, a resumed sweep recomputes nothing, the local pool, this process and a Dask
``LocalCluster`` (2 worker processes, started and closed here) give the same dataset; bad --vary keys or
values and a wrong scheduler address stop with exit 2 and one line before any case runs; ``flexmb modes
--vary`` gives the critical-speed map (against the closed form)."""
from __future__ import annotations

import json
import math
import re
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

import flexmb
from flexmb import cli
from flexmb.analysis.sweep import make_axis, parse_spec, plan, resumed_count

REPO = Path(__file__).resolve().parents[1]
SHAFT = str(REPO / "scenarios" / "shaft_const_2250.yaml")
SINGLE = str(REPO / "scenarios" / "shaft_single_plane.yaml")
SHORT = ["solver.t_end=0.004 s", "solver.output_step=2e-4 s"]
SPEEDS = "1000, 2250, 5000 rpm"


def test_specs_parse_to_overrides_and_si_values():
    """Ranges include both ends; a trailing unit applies to bare numbers; coordinates are in SI (pint's base
    units); text values stay text; repeated values and malformed specs are refused."""
    a = make_axis("drivers.spin.speed", "0:10000:3 rpm")
    assert a.items == ("0.0 rpm", "5000.0 rpm", "10000.0 rpm") and a.unit == "rad/s"
    np.testing.assert_allclose(a.values, [0.0, 5000 * math.pi / 30, 10000 * math.pi / 30], rtol=1e-15)
    b = make_axis("forces.left.stiffness", "1e4, 2e4 N/m")
    assert b.items == ("1e4 N/m", "2e4 N/m") and b.values == (1e4, 2e4)
    assert make_axis("k", "20 mm, 3 cm").values == (0.02, 0.03)
    c = make_axis("bodies.shaft.shapes.beam_modes.boundary", "pinned-pinned, clamped-free")
    assert c.values == ("pinned-pinned", "clamped-free") and not c.numeric
    assert parse_spec([1, 2.5]) == ("1.0", "2.5")
    for bad in ("1:2", "a:b:c", "0:1:1.5", "", "3 rpm, 3 rpm"):
        with pytest.raises(ValueError):
            make_axis("k", bad)
    cases = plan([a, b])
    assert len(cases) == 6 and cases[1].overrides == ("drivers.spin.speed=0.0 rpm", "forces.left.stiffness=2e4 N/m")
    assert cases[5].position == (2, 1)
    with pytest.raises(ValueError, match="--zip pairs the values"):
        plan([a, b], zip_axes=True)


def test_sweep_equals_single_runs_case_by_case(tmp_path):
    """The local pool (2 processes) over 3 speeds: ``max_abs`` is what each case's own ``flexmb.simulate``
    gives (exactly: the same deterministic computation), each case's run directory holds its results."""
    ds = flexmb.sweep(SHAFT, {"drivers.spin.speed": SPEEDS}, out=tmp_path / "s", workers=2, overrides=SHORT)
    assert ds["max_abs"].dims == ("drivers.spin.speed", "coordinate")
    np.testing.assert_allclose(ds["drivers.spin.speed"].values, np.array([1000, 2250, 5000]) * math.pi / 30)
    assert list(ds["status"].values) == [0, 0, 0]
    for i, rpm in enumerate((1000, 2250, 5000)):
        res = flexmb.simulate(flexmb.load(SHAFT, overrides=dict(o.split("=", 1) for o in SHORT)
                                          | {"drivers.spin.speed": f"{rpm} rpm"}))
        for j, name in enumerate(ds["coordinate"].values):
            body, coord = str(name).split("/")
            k = res[body].names.index(coord)
            assert ds["max_abs"].values[i, j] == np.abs(res[body].q_f[:, k]).max()
        run = tmp_path / "s" / "runs" / str(ds["case"].values[i])
        assert (run / "results.h5").is_file() and (run / "outcome.json").is_file()
    back = xr.open_dataset(tmp_path / "s" / "sweep.h5", engine="h5netcdf")
    np.testing.assert_array_equal(back["max_abs"].values, ds["max_abs"].values)
    assert back["drivers.spin.speed"].attrs["units"] == "rad/s"


def test_a_failing_case_is_recorded_and_the_rest_complete_and_a_rerun_resumes(tmp_path):
    """The single-plane shaft diverges as cosh(√(ω² − ω_n²) t): at 1e7 rpm (growth rate 1e6 1/s) its state
    overflows within 1e-3 s (exit 3, recorded with its message); the other cases complete. Run again: every case is read
    back (none recomputed, their outcome files untouched)."""
    out = tmp_path / "s"
    vary = {"drivers.spin.speed": "1000, 1e7, 3000 rpm"}
    ds = flexmb.sweep(SINGLE, vary, out=out, workers=2, overrides=SHORT)
    assert list(ds["status"].values) == [0, 3, 0]
    assert "non-finite" in str(ds["message"].values[1])
    assert np.isfinite(ds["max_abs"].values[[0, 2]]).all()
    stamps = {p: p.stat().st_mtime_ns for p in out.glob("runs/*/outcome.json")}
    again = flexmb.sweep(SINGLE, vary, out=out, workers=2, overrides=SHORT)
    assert resumed_count(again) == 3
    assert {p: p.stat().st_mtime_ns for p in out.glob("runs/*/outcome.json")} == stamps
    xr.testing.assert_identical(again.drop_vars("wall_time_s").drop_attrs(), ds.drop_vars("wall_time_s").drop_attrs())


def test_interrupted_sweep_keeps_finished_cases_and_resumes(tmp_path):
    """Ctrl-C (a KeyboardInterrupt in this process after the second case): no sweep.h5 is written, the two
    finished cases stay; the next run reads them back and runs only the third."""
    out = tmp_path / "s"

    def stop(done, total, failed):
        if done == 2:
            raise KeyboardInterrupt
    with pytest.raises(KeyboardInterrupt):
        flexmb.sweep(SHAFT, {"drivers.spin.speed": SPEEDS}, out=out, workers=1, overrides=SHORT, progress=stop)
    assert not (out / "sweep.h5").exists() and len(list(out.glob("runs/*/outcome.json"))) == 2
    ds = flexmb.sweep(SHAFT, {"drivers.spin.speed": SPEEDS}, out=out, workers=1, overrides=SHORT)
    assert resumed_count(ds) == 2 and list(ds["status"].values) == [0, 0, 0]


def test_grid_and_zip_layouts(tmp_path):
    """Two keys: a 2 x 2 grid, one dimension per key (dotted names, SI values); --zip: one dimension
    'case_index' along which both keys are coordinates."""
    vary = {"drivers.spin.speed": "1000, 2250 rpm", "initial.shaft.q_f.y.1": "0.1, 0.2 mm"}
    g = flexmb.sweep(SHAFT, vary, out=tmp_path / "g", workers=1, overrides=SHORT)
    assert g["max_abs"].shape == (2, 2, 5) and g["status"].dims == ("drivers.spin.speed", "initial.shaft.q_f.y.1")
    np.testing.assert_allclose(g["initial.shaft.q_f.y.1"].values, [1e-4, 2e-4])
    z = flexmb.sweep(SHAFT, vary, out=tmp_path / "z", workers=1, overrides=SHORT, zip=True)
    assert z["max_abs"].dims == ("case_index", "coordinate") and z.sizes["case_index"] == 2
    np.testing.assert_array_equal(z["max_abs"].values[0], g["max_abs"].values[0, 0])
    np.testing.assert_array_equal(z["max_abs"].values[1], g["max_abs"].values[1, 1])


@pytest.fixture(scope="module")
def cluster():
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as lc, distributed.Client(lc) as client:
        yield lc, client


def test_local_cluster_equals_local_pool_and_this_process(tmp_path, cluster):
    """The same sweep (a failing case included) on a Dask LocalCluster of 2 worker processes, on the local
    pool and in this process: identical datasets (apart from wall times); on the cluster, a rerun
    recomputes nothing; the CLI reaches the cluster by its address."""
    lc, client = cluster
    vary = {"drivers.spin.speed": "1000, 1e7, 3000 rpm"}
    d = flexmb.sweep(SINGLE, vary, client=client, out=tmp_path / "d", overrides=SHORT)
    p = flexmb.sweep(SINGLE, vary, out=tmp_path / "p", workers=2, overrides=SHORT)
    one = flexmb.sweep(SINGLE, vary, out=tmp_path / "one", workers=1, overrides=SHORT)
    for other in (p, one):
        xr.testing.assert_identical(d.drop_vars("wall_time_s").drop_attrs(), other.drop_vars("wall_time_s").drop_attrs())
    assert list(d["status"].values) == [0, 3, 0]
    for i, rpm in ((0, 1000), (2, 3000)):                 # and each case equals its own single run
        res = flexmb.simulate(flexmb.load(SINGLE, overrides=dict(o.split("=", 1) for o in SHORT)
                                          | {"drivers.spin.speed": f"{rpm} rpm"}))
        np.testing.assert_array_equal(d["max_abs"].values[i], np.abs(res["shaft"].q_f).max(0))
    again = flexmb.sweep(SINGLE, vary, client=client, out=tmp_path / "d", overrides=SHORT)
    assert resumed_count(again) == 3
    code = cli.main(["sweep", SINGLE, "--vary", "drivers.spin.speed=1000, 3000 rpm", "--scheduler",
                     lc.scheduler_address, "--out", str(tmp_path / "c"), "--quiet", "--no-plots"] +
                    sum((["--set", s] for s in SHORT), []))
    assert code == 0
    c = xr.open_dataset(tmp_path / "c" / "sweep.h5", engine="h5netcdf")
    np.testing.assert_array_equal(c["max_abs"].values, d["max_abs"].values[[0, 2]])


def test_wrong_scheduler_address_is_exit_2(tmp_path, capsys):
    """Given with --scheduler or in the scenario's dask section: exit 2, one line, nothing run."""
    code = cli.main(["sweep", SHAFT, "--vary", f"drivers.spin.speed={SPEEDS}", "--scheduler", "tcp://127.0.0.1:9",
                     "--out", str(tmp_path / "s"), "--quiet"])
    err = capsys.readouterr().err.strip()
    assert code == 2 and len(err.splitlines()) == 1
    assert err.startswith("--scheduler tcp://127.0.0.1:9: cannot reach a Dask scheduler there")
    assert not (tmp_path / "s" / "runs").exists()
    p = tmp_path / "with_dask.yaml"
    p.write_text(Path(SHAFT).read_text().replace("../models/", f"{REPO / 'models'}/")
                 + "dask: {scheduler: 'tcp://127.0.0.1:9'}\n")
    code = cli.main(["sweep", str(p), "--vary", f"drivers.spin.speed={SPEEDS}", "--out", str(tmp_path / "t"), "--quiet"])
    err = capsys.readouterr().err.strip()
    assert code == 2 and len(err.splitlines()) == 1, err
    assert err.startswith(f"{p}: dask.scheduler tcp://127.0.0.1:9: cannot reach a Dask scheduler there"), err
    assert cli.main(["check", str(p)]) == 0


@pytest.mark.parametrize("vary,needle", [
    ("drivers.spin.sped=1000 rpm", r"^--vary drivers.spin.sped=1000 rpm: drivers.spin.sped: unknown driver 'sped'; "
                                   r"did you mean 'speed'\?"),
    ("drivers.spin.speed=1000, 20 mm", r"^--vary drivers.spin.speed=1000 mm: drivers.spin.speed: expected an angular "
                                       r"speed \(e.g. '2250 rpm'\), got '1000 mm'"),
    ("initial.shaft.q_f.y.1=1, 2 rpm", r"^--vary initial.shaft.q_f.y.1=1 rpm: .*expected a length"),
    ("drivers.spin.speed=0:1000:x rpm", r"--vary drivers.spin.speed=0:1000:x rpm: expected a list"),
    ("drivers.spin.speed", r"--vary drivers.spin.speed: expected KEY=SPEC"),
])
def test_bad_vary_is_exit_2_with_one_line_before_any_case(tmp_path, capsys, vary, needle):
    code = cli.main(["sweep", SHAFT, "--vary", vary, "--out", str(tmp_path / "s"), "--quiet"])
    err = capsys.readouterr().err.strip()
    assert code == 2
    assert len(err.splitlines()) == 1, err
    assert re.search(needle, err), err
    assert not (tmp_path / "s").exists()


def test_cli_sweep_writes_the_dataset_plot_and_summary(tmp_path, capsys):
    out = tmp_path / "s"
    code = cli.main(["sweep", SINGLE, "--vary", "drivers.spin.speed=1000, 1e7 rpm", "--out", str(out),
                     "--workers", "1", "--keep", "bodies"] + sum((["--set", s] for s in SHORT), []))
    text = capsys.readouterr().out
    assert code == 3 and "2 cases (0 finished before, read back), 1 complete, 1 failed" in text   # 3: a case failed
    assert (out / "plots" / "sweep.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    r = flexmb.Results.load(out / "runs" / "case0000" / "results.h5")
    assert r.joints == {} and "shaft" in r.bodies
    summary = json.loads((out / "runs" / "case0000" / "summary.json").read_text())
    assert summary["status"] == "complete"


def test_modes_vary_gives_the_critical_speed_map(tmp_path, capsys):
    """Critical speeds of the seed shaft against its diameter: the Euler-Bernoulli pinned shaft's
    ω_k = (kπ/L)² (d/4) √(E/ρ) for each d (no rotary inertia, inertial frame), to 1e-6."""
    out = tmp_path / "m"
    code = cli.main(["modes", str(REPO / "scenarios" / "campbell_seed.yaml"), "--vary",
                     "bodies.shaft.geometry.section.circle.diameter=10, 20, 30 mm", "--speeds", "0:40000:41 rpm",
                     "--out", str(out), "--json"])
    data = json.loads(capsys.readouterr().out)
    assert code == 0 and data["key"] == "bodies.shaft.geometry.section.circle.diameter"
    E, rho, L = 2.07e11, 7700.0, 1.0
    for d, crit in zip(data["values_si"], data["critical_speeds_rad_s"]):
        ref = [(k * math.pi / L) ** 2 * d / 4 * math.sqrt(E / rho) for k in (1, 2, 3)]
        ref = [w for w in ref if w <= 40000 * math.pi / 30]
        np.testing.assert_allclose(crit, ref, rtol=1e-6)
    ds = xr.open_dataset(out / "modes_sweep.h5", engine="h5netcdf")
    assert ds["frequencies"].dims == ("bodies.shaft.geometry.section.circle.diameter", "speed", "mode")
    assert (out / "critical_speed_map.png").is_file()
