"""Know the cost before paying it: runs that cannot fit in memory or cannot finish are refused before
they start (exit 2, one line naming the file and what to change, nothing written); a long run is announced
before it starts; the work estimate is a true lower bound on the steps taken."""
from __future__ import annotations

import json
from pathlib import Path

import pytest

import flexmb
from flexmb import cli
from flexmb.budget import WARN_S, memory_estimate, work_estimate

REPO = Path(__file__).resolve().parents[1]
MAIN = str(REPO / "scenarios" / "shaft_base.yaml")


@pytest.mark.parametrize("override,needle", [
    ("solver.output_step=1e-12 s", r"shaft_base.yaml: solver.output_step: this run needs about .* GB of memory and "
                                   r".* is available: 5e\+11 output samples .* raise solver.output_step"),
    ("bodies.shaft.shapes.beam_modes.bending=100000", r"shaft_base.yaml:\d+:\d+: bodies.shaft.shapes: this run needs "
                                                      r"about .* GB .*200001 elastic coordinates.*use fewer modes"),
    ("bodies.shaft.geometry.length=1e-30 m", r"shaft_base.yaml: this run cannot be resolved: its fastest motion "
                                             r"\(.* rad/s: the highest elastic mode of body 'shaft'\) turns through "
                                             r".* rad over the run.*check the model's sizes and units"),
    ("bodies.shaft.geometry.length=3e-5 m", r"shaft_base.yaml: this run cannot finish: it needs at least .* steps "
                                             r"\(fastest motion .* rad/s: the highest elastic mode of body 'shaft'\)"
                                             r".*check the model's sizes and units"),
], ids=["output-step", "modes", "length-typo", "length-typo-small"])
def test_runs_that_cannot_fit_or_finish_are_refused_before_they_start(tmp_path, capsys, override, needle):
    """The issue's three: a MemoryError (exit 1) twice and a run for ever, each now exit 2 in well under a
    second, one line, nothing written; ``flexmb check`` refuses them the same way."""
    import re
    extra = ["--set", "solver.method=dop853"] if "3e-5 m" in override else []     # exact would not take long
    verbs = [["run", MAIN, "--out", str(tmp_path / "out"), "--quiet"], ["check", "--build", MAIN]]
    if "length" not in override:        # memory is estimated from the file alone: the plain check refuses it too
        verbs.append(["check", MAIN])
    for verb in verbs:
        code = cli.main(verb + ["--set", override] + extra)
        err = capsys.readouterr().err.strip()
        assert code == 2 and len(err.splitlines()) == 1, err
        assert re.search(needle, err), err
    assert not (tmp_path / "out").exists()


def test_memory_estimate_counts_outputs_and_setup():
    """The main job: 5001 samples (+1 for rounding) of 68 values, 4 copies: 10.9 MB of outputs; the set-up of
    5 modes is far smaller."""
    est = memory_estimate(flexmb.load(MAIN))
    assert est.samples == 5002 and est.per_sample == 68
    assert est.outputs == pytest.approx(8 * 5002 * 68 * 4)
    assert est.setup < est.outputs


@pytest.mark.parametrize("name", ["shaft_base", "shaft_ramp_25000", "kane_spinup", "slider_crank"])
def test_work_estimate_is_a_lower_bound_on_the_steps(name):
    """The steps a run takes are at least the estimate (the stability limit of DOP853 on the fastest
    motion); the estimate is stored in the summary."""
    from builders import Sim
    sc = flexmb.load(str(REPO / "scenarios" / f"{name}.yaml"), overrides={"solver.t_end": "0.02 s"})
    s = Sim(sc)
    res = flexmb.simulate(sc)
    est = work_estimate(s.model, s.problem, sc, method=res.extra["method"])
    assert res.steps >= est.steps
    assert res.summary()["work_estimate"]["steps_at_least"] == pytest.approx(est.steps)


def test_a_long_run_is_announced_before_it_starts():
    """A seed shaft with 40 modes per direction run up over 1000 s: estimated above the warning threshold; the
    progress object hears it (and the estimate) before the integration starts (the test stops the run there)."""
    sc = flexmb.load(MAIN, overrides={"bodies.shaft.shapes.beam_modes.bending": "40", "solver.t_end": "1000 s",
                                      "solver.output_step": "0.01 s",      # a run-up: integrated, not exact
                                      "drivers.spin": "{ramp_exp: {final_speed: 2250 rpm, tau: 12 1/s}}"})

    class Stop(Exception):
        pass

    class Progress:
        estimate = ""
        heard = []

        def notice(self, line):
            self.heard.append(line)
            raise Stop

        def __call__(self, t, t_end):
            raise AssertionError("the run started before the notice")
    p = Progress()
    with pytest.raises(Stop):
        flexmb.simulate(sc, progress=p)
    assert p.estimate.startswith("est. >= ") and len(p.heard) == 1
    assert p.heard[0].startswith("this run will take long: at least ")
    secs = json.loads(json.dumps(p.heard))                       # plain text, one line
    assert "\n" not in secs[0] and WARN_S == 600.0
