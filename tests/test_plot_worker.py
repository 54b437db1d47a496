"""The plot worker (``flexmb.viz.worker``): the plots it draws in its own process are the ones drawn in
this process, byte for byte; a worker that died is replaced by drawing here; an error of the plotting
code there is an error of the run (and the run directory is left as it was)."""
from __future__ import annotations

from pathlib import Path

import pytest

import flexmb
from flexmb.run.output import write_run
from flexmb.viz.worker import PlotError, PlotWorker

REPO = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def results():
    sc = flexmb.load(REPO / "scenarios" / "arm_link_fall.yaml",
                     overrides={"solver.t_end": "0.02 s", "solver.output_step": "1e-3 s"})
    return flexmb.simulate(sc)


def _pngs(run: Path) -> dict[str, bytes]:
    return {p.name: p.read_bytes() for p in sorted((run / "plots").glob("*.png"))}


def test_worker_draws_the_same_plots(results, tmp_path):
    write_run(results, tmp_path / "here", plots=True, animation=False)
    with PlotWorker() as worker:
        assert worker.proc is not None
        files = write_run(results, tmp_path / "there", plots=True, animation=False, plotter=worker)
    here, there = _pngs(tmp_path / "here"), _pngs(tmp_path / "there")
    assert set(here) == {"arm_axial.png", "arm_bending.png", "joints.png", "points.png", "energy.png"}
    assert there == here                     # same code, same data (through results.h5): same bytes
    assert {k for k in files if k.startswith("plots/")} == {f"plots/{n}" for n in here}


def test_dead_worker_falls_back_to_drawing_here(results, tmp_path):
    with PlotWorker() as worker:
        worker.proc.kill()
        worker.proc.wait()
        write_run(results, tmp_path / "run", plots=True, animation=False, plotter=worker)
    assert set(_pngs(tmp_path / "run")) == {"arm_axial.png", "arm_bending.png", "joints.png", "points.png", "energy.png"}


def test_plotting_error_in_the_worker_fails_the_run(results, tmp_path):
    with PlotWorker() as worker:
        assert worker.submit(tmp_path / "missing.h5", tmp_path)
        with pytest.raises(PlotError, match="missing.h5"):
            worker.collect()
    # and through write_run: an earlier run stays as it was
    run = tmp_path / "run"
    write_run(results, run, plots=False, animation=False)
    before = (run / "results.h5").read_bytes()

    class Broken(PlotWorker):
        def submit(self, results_path, out_dir):
            return super().submit(Path(out_dir) / "no-such-file.h5", out_dir)

    with Broken() as worker, pytest.raises(PlotError):
        write_run(results, run, plots=True, animation=False, plotter=worker)
    assert (run / "results.h5").read_bytes() == before and not (run / "plots").exists()


def test_the_file_keeps_what_the_plots_read(results, tmp_path):
    """The worker draws from results.h5: what the plots read from ``extra`` (the driven joints, which
    mark a joint panel 'driven') must come back from the file."""
    from flexmb.results.data import Results
    results.save(tmp_path / "r.h5")
    back = Results.load(tmp_path / "r.h5")
    assert back.extra["driven_joints"] == results.extra["driven_joints"]
    assert {n: j.type for n, j in back.joints.items()} == {n: j.type for n, j in results.joints.items()}
