"""Know the cost before paying it: runs that cannot fit in memory, cannot be resolved or would take longer than
the wall-time limit are refused before they start (exit 2, one line naming the file, the key of what sets the
cost and what to change, nothing written); a long run is announced before it starts; the fastest time scale
counts every stiffness (checked against closed forms); the estimates of steps, time and memory are close to
what a run takes and the same from one call to the next (the 2x over every shipped scenario is
tests/test_estimates.py, slow)."""
from __future__ import annotations

import json
import math
import re
import time
from pathlib import Path

import numpy as np
import pytest

import flexmb
from flexmb import cli
from flexmb.run.budget import WARN_S, memory_estimate, work_estimate
from flexmb.errors import ModelError

REPO = Path(__file__).resolve().parents[1]
MAIN = str(REPO / "scenarios" / "shaft_base.yaml")
SOMMERFELD = str(REPO / "scenarios" / "rotor_sommerfeld_pass.yaml")
STIFF_BUSHING = "forces.left.stiffness=[1e16 N/m, 1e16 N/m, 1e16 N/m]"


def _limited(path, overrides: dict, seconds: float):
    """``path`` loaded with ``overrides`` and ``solver.max_wall_time`` set to ``seconds`` (the key a user writes)."""
    return flexmb.load(path, overrides={**overrides, "solver.max_wall_time": f"{seconds!r} s"})


@pytest.mark.parametrize("override,needle", [
    ("solver.output_step=1e-12 s", r"shaft_base.yaml: solver.output_step: this run needs about .* GB of memory and "
                                   r".* is available: 5e\+11 output samples .* raise solver.output_step"),
    ("bodies.shaft.shapes.beam_modes.bending=100000", r"shaft_base.yaml:\d+:\d+: bodies.shaft.shapes: this run needs "
                                                      r"about .* GB .*200001 elastic coordinates.*use fewer modes"),
    ("bodies.shaft.geometry.length=1e-30 m", r"shaft_base.yaml:\d+:\d+: bodies.shaft.shapes: this run cannot be "
                                             r"resolved: its fastest motion \(.* rad/s: the elastic coordinates of "
                                             r"body 'shaft'.*\) turns through .* rad over the run.*check the model's"),
    ("bodies.shaft.geometry.length=3e-5 m", r"shaft_base.yaml:\d+:\d+: bodies.shaft.shapes: this run would take about "
                                            r".* beyond the limit of 1 h \(solver.max_wall_time\); expected fewer "
                                            r"elastic coordinates .*generalized_alpha.*check the model's sizes"),
], ids=["output-step", "modes", "length-typo", "length-typo-small"])
def test_runs_that_cannot_fit_or_finish_are_refused_before_they_start(tmp_path, capsys, override, needle):
    """The issue's three: a MemoryError (exit 1) twice and a run for ever, each now exit 2 in seconds, one line,
    nothing written; ``flexmb check`` refuses them the same way."""
    extra = ["--set", "solver.method=dop853"] if "3e-5 m" in override else []     # exact would not take long
    verbs = [["check", "--build", MAIN], ["run", MAIN, "--out", str(tmp_path / "out"), "--quiet"]]
    if "length" not in override:        # memory is estimated from the file alone: the plain check refuses it too
        verbs.append(["check", MAIN])
    for verb in verbs:
        code = cli.main(verb + ["--set", override] + extra)
        err = capsys.readouterr().err.strip()
        assert code == 2 and len(err.splitlines()) == 1, err
        assert re.search(needle, err), err
    assert not (tmp_path / "out").exists()


def test_a_bushing_far_too_stiff_is_refused_at_its_key(tmp_path, capsys):
    """The issue's bushing of 1e16 N/m (``check --build`` said "at least 1 step (nothing moves)" and the run went on
    for ever): its stiffness sets the model's fastest time scale, 3.2e7 1/s, the explicit step is held to 6/|λ|, so
    1e9 steps over the 200 s; refused before the run at the element's line and key, naming the implicit method and
    the limit; with generalized-α and a step of 0.01 s the same model is accepted."""
    needle = (r"rotor_sommerfeld_pass.yaml:22:3: forces.left.stiffness: this run would take about [\d.]+ (days|years) "
              r"\(about 1.\d+e\+09 steps of dop853: an explicit step is held to 6/\|lambda\| = 1.9e-07 s by the "
              r"fastest time scale of the model at t = 0, \|lambda\| = 3.16e\+07 1/s, set by force element 'left' "
              r"\(bushing\)\), "
              r"beyond the limit of 1 h \(solver.max_wall_time\); expected a softer element .*solver.method: "
              r"generalized_alpha with a step .* or a higher solver.max_wall_time \(now 1 h\)")
    for verb in (["check", "--build", SOMMERFELD], ["run", SOMMERFELD, "--out", str(tmp_path / "out"), "--quiet"]):
        t0 = time.perf_counter()
        code = cli.main(verb + ["--set", STIFF_BUSHING])
        err = capsys.readouterr().err.strip()
        assert code == 2 and len(err.splitlines()) == 1, err
        assert re.search(needle, err), err
        assert time.perf_counter() - t0 < 30          # seconds, not days (the build and the estimate, loaded machine)
    assert not (tmp_path / "out").exists()
    code = cli.main(["check", "--build", SOMMERFELD, "--set", STIFF_BUSHING, "--set", "solver.method=generalized_alpha",
                     "--set", "solver.step=0.01 s"])
    out = capsys.readouterr().out.splitlines()
    assert code == 0 and out[-1].startswith("estimated work (generalized_alpha): 2e+04 steps of generalized-alpha")


def test_fastest_time_scale_of_a_rotor_on_bushings_is_the_closed_form():
    """The Sommerfeld rotor balanced (10 kg, translations y and z on two bushings k = 800 N/m, c = 2.53 N s/m each): the
    translational mode m s² + 2c s + 2k = 0 has |s| = sqrt(2k/m) = 12.649 1/s; with the left bushing at k1 = 1e8 N/m,
    |s| = sqrt((k1 + k)/m), set by 'left'. The Jacobian is central differences of force laws linear in the state:
    exact to round-off, hence 1e-6."""
    for k1, named in ((800.0, None), (1e8, "left")):
        sc = flexmb.load(SOMMERFELD, overrides={"forces.left.stiffness": f"[{k1} N/m, {k1} N/m, {k1} N/m]",
                                                "bodies.rotor.com": "[0, 0, 0]"})    # balanced: no spin coupling
        from builders import Sim

        from flexmb.run.budget import fastest_time_scale
        s = Sim(sc)
        scale = fastest_time_scale(s.model, s.problem)
        assert scale.rate == pytest.approx(math.sqrt((k1 + 800.0) / 10.0), rel=1e-6)
        assert scale.kind == "element"
        if named:
            assert scale.what == "force element 'left' (bushing)" and scale.key == "forces.left.stiffness"
            assert scale.source.endswith("rotor_sommerfeld_pass.yaml:22:3")


def test_fastest_time_scale_of_a_clamped_rod_is_its_axial_mode(tmp_path):
    """The steel arm (models/arm.yaml: 1 m, clamped-free, 1 axial + 3 bending modes) on a joint held at rest: its
    fastest time scale is the axial mode, whose shape sin(pi x / 2L) is the exact eigenfunction, so
    |λ| = (pi / 2L) sqrt(E / rho) = 8144 1/s to the quadrature's accuracy (1e-6); named with its coordinate."""
    path = tmp_path / "rod.yaml"
    path.write_text(f"""name: rod
bodies:
  arm: {{model: {REPO / 'models' / 'arm.yaml'}}}
joints:
  root: {{type: revolute, axis: y, parent: world, child: arm}}
drivers:
  root: {{speed: 0 rad/s}}
solver: {{t_end: 0.01 s, output_step: 1e-3 s, method: dop853}}
""")
    from builders import Sim

    from flexmb.run.budget import fastest_time_scale
    s = Sim(flexmb.load(path))
    scale = fastest_time_scale(s.model, s.problem)
    assert scale.rate == pytest.approx(math.pi / 2 * math.sqrt(2.07e11 / 7700), rel=1e-6)
    assert scale.what == "the elastic coordinates of body 'arm' (mostly 'axial.1')" and scale.key == "bodies.arm.shapes"


@pytest.mark.parametrize("name,overrides", [
    ("arm_link_fall", {}), ("slider_crank", {}), ("free_tube", {}),
    ("rotor_sommerfeld_pass", {"forces.left.stiffness": "[1e8 N/m, 1e8 N/m, 1e8 N/m]"})])
def test_the_structural_linearisation_agrees_with_the_jacobian(monkeypatch, name, overrides):
    """A model whose Jacobian would take too many right-hand sides is linearised from its mass, stiffness and
    damping matrices on the motions its constraints allow (no frame motion): the same fastest time scale and
    source as the Jacobian within 1e-3 (at t = 0 the frames' motion is the only difference: the slider crank's
    crank turning at 150 rad/s, 1.1e-4)."""
    from builders import Sim

    import flexmb.run.budget as budget
    s = Sim(flexmb.load(str(REPO / "scenarios" / f"{name}.yaml"), overrides=overrides))
    full = budget.fastest_time_scale(s.model, s.problem)
    monkeypatch.setattr(budget, "JACOBIAN_S", 0.0)
    structural = budget.fastest_time_scale(s.model, s.problem)
    assert structural.rate == pytest.approx(full.rate, rel=1e-3) and structural.what == full.what


def test_the_wall_time_limit_is_the_users():
    """The limit is solver.max_wall_time (default 1 h): a limit below a short run's estimate refuses it, naming the
    key; one of 1e7 s (the longest time the loader takes) above the stiff rotor's
    estimate (a 1e14 N/m bushing: about ten days) lets it pass the preflight."""
    from flexmb.run.engine import preflight
    sc = _limited(MAIN, {"solver.t_end": "0.01 s"}, 1e-3)
    with pytest.raises(ModelError, match=r"shaft_base.yaml: this run would take about .* beyond the limit of 0.001 s "
                                         r"\(solver.max_wall_time\); expected .*a higher solver.max_wall_time"):
        preflight(sc)
    sc = _limited(SOMMERFELD, {"forces.left.stiffness": "[1e14 N/m, 1e14 N/m, 1e14 N/m]"}, 1e7)
    assert sc.solver.max_wall_time == 1e7
    work = preflight(sc)[-1]
    assert work.limit == 1e7 and 86400 < work.run_seconds < 1e7


def test_memory_estimate_counts_outputs_setup_libraries_and_animation():
    """The main job: 5001 samples (+1 for rounding) of 68 values, 4 copies: 10.9 MB of outputs; the set-up of
    5 modes is far smaller; the interpreter and libraries and the animation's keyframes are counted too."""
    from flexmb.run.budget import ANIMATION_COPIES, BASE_BYTES, keyframes
    est = memory_estimate(flexmb.load(MAIN))
    assert est.samples == 5002 and est.per_sample == 68
    assert est.outputs == pytest.approx(8 * 5002 * 68 * 4)
    assert est.setup < est.outputs
    frames = keyframes(flexmb.load(MAIN), 5002)[0]
    assert est.animation == pytest.approx(ANIMATION_COPIES * frames * 1610 * 3 * 8)      # 1610 vertices drawn
    assert est.total == pytest.approx(BASE_BYTES + est.outputs + est.setup + est.animation)


def test_memory_estimate_of_the_animation_is_within_2x_of_what_it_allocates():
    """Peak of the memory the animation allocates (tracemalloc sees numpy's arrays) for the main job cut to
    0.2 s (2001 samples, 668 keyframes) against the estimate's animation share (its keyframes are estimated
    between what the drivers' spin alone asks for and the samples: within 2x)."""
    import tracemalloc

    from flexmb.viz.animation import write_animation
    sc = flexmb.load(MAIN, overrides={"solver.t_end": "0.2 s"})
    res = flexmb.simulate(sc)
    tracemalloc.start()
    try:
        write_animation(res, Path(flexmb.__file__).parent.parent / ".budget-test-animation.html")
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
        (Path(flexmb.__file__).parent.parent / ".budget-test-animation.html").unlink(missing_ok=True)
    est = memory_estimate(sc).animation
    assert 0.5 < est / peak < 2.0, (est, peak)


@pytest.mark.parametrize("name", ["shaft_base", "shaft_ramp_25000", "kane_spinup", "slider_crank"])
def test_work_estimate_brackets_the_steps(name):
    """The steps a run takes are at least the stability bound (DOP853's limit on the fastest time scale) and
    within 2x of the estimate (the probe runs the very integrator); the estimate is stored in the summary."""
    from flexmb.run.engine import preflight
    sc = flexmb.load(str(REPO / "scenarios" / f"{name}.yaml"), overrides={"solver.t_end": "0.02 s"})
    est = preflight(sc)[-1]
    res = flexmb.simulate(sc)
    assert est.steps_at_least <= res.steps and 0.5 < est.steps / res.steps < 2.0, (est.steps, res.steps)
    summary = res.summary()["work_estimate"]
    assert summary["steps"] == pytest.approx(est.steps)
    assert summary["steps_at_least"] == pytest.approx(est.steps_at_least)
    assert summary["run_s"] > summary["integration_s"] > 0 and summary["peak_memory_bytes"] > 0


def test_integration_and_measurement_estimates_are_close_to_the_run():
    """The issue's flexible arm (the double pendulum's kind: 28 s estimated, 53-82 s taken) cut to 0.05 s: the
    steps within 1.25x of the run's (the probe's extrapolation of a steady step), its processor time within 2x;
    the issue's overhung rotor (exact propagation: "about 0.01 s", 5.8 s taken): the measurements, most of
    its run, within 2x of their processor time. Processor time of this thread: the estimate's own unit,
    independent of the machine's load."""
    from builders import Sim

    from flexmb.run.engine import collect, output_times
    from flexmb.solve.integrate import integrate
    sc = flexmb.load(str(REPO / "scenarios" / "arm_link_fall.yaml"), overrides={"solver.t_end": "0.05 s"})
    s = Sim(sc)
    est = work_estimate(s.model, s.problem, sc, method="dop853")
    t_out = output_times(0.05, sc.solver.output_step)
    t0 = time.thread_time()
    res = integrate(s.problem, t_out, method="dop853", rtol=sc.solver.rtol)
    cpu = time.thread_time() - t0
    assert 0.8 < est.steps / res.steps < 1.25, (est.steps, res.steps)
    assert 0.5 < est.cpu_seconds / cpu < 2.0, (est.cpu_seconds, cpu)

    from flexmb.run.engine import preflight
    sc = flexmb.load(str(REPO / "scenarios" / "overhung_rotor.yaml"))
    model, _, _, problem, method, est = preflight(sc)
    assert method == "exact"
    t_out = output_times(sc.solver.t_end, sc.solver.output_step)
    Y = integrate(problem, t_out, method="exact").y
    t0 = time.thread_time()
    collect(model, t_out, Y)
    cpu = time.thread_time() - t0
    measured = est.parts["measurements"] / est.contention
    assert 0.5 < measured / cpu < 2.0, (measured, cpu)
    assert est.run_seconds > 20 * est.seconds      # exact propagation is the least of it


def test_estimates_are_the_same_from_one_call_to_the_next():
    """Five estimates of one run: the same steps (the probe's step count does not depend on timing) and processor
    times within 2x of each other (processor time over 40 steps and cost models, not one wall-clock timing of a
    few microseconds: the issue's solid bar was "13 s" once and "2.36 min" the next time, 11x). 2x, not less: the
    processor time of the same 40 steps itself varies by up to 1.6x on a machine shared by several busy processes
    (measured: 0.54-0.87 s in five calls, caches and hyperthreads shared)."""
    from builders import Sim
    sc = flexmb.load(str(REPO / "scenarios" / "slider_crank.yaml"), overrides={"solver.t_end": "0.02 s"})
    s = Sim(sc)
    runs = [work_estimate(s.model, s.problem, sc, method="dop853") for _ in range(5)]
    assert len({r.steps for r in runs}) == 1
    cpu = [r.cpu_seconds for r in runs]
    assert max(cpu) / min(cpu) < 2.0, cpu
    outputs = [r.parts["animation and plots"] / r.contention for r in runs]
    assert max(outputs) / min(outputs) < 2.0, outputs


def test_check_build_prints_the_whole_run():
    """``flexmb check --build`` states the whole run's time in parts and its peak memory."""
    import contextlib
    import io
    buf = io.StringIO()
    with contextlib.redirect_stdout(buf):
        assert cli.main(["check", "--build", SOMMERFELD, "--set", "solver.t_end=1 s"]) == 0
    line = buf.getvalue().splitlines()[-1]
    assert re.match(r"estimated work \(dop853\): about [\d.e+]+ steps, at least [\d.e+]+ \(fastest time scale "
                    r"\|lambda\| = 12.[67] 1/s at t = 0: force element '(left|right)' \(bushing\); the step is set by "
                    r"accuracy\), integration about .*; the whole run about .* \(start-up .*, build .*, estimate .*, "
                    r"integration .*, measurements .*, results file .*, animation and plots .*\); peak memory about "
                    r"[\d.]+ MB$", line), line


def test_a_long_run_is_announced_before_it_starts():
    """A seed shaft with 40 modes per direction run up over 1000 s: estimated above the warning threshold (and the
    default limit, raised here); the progress object hears it (and the estimate) before the integration starts
    (the test stops the run there)."""
    sc = _limited(MAIN, {"bodies.shaft.shapes.beam_modes.bending": "40", "solver.t_end": "1000 s",
                         "solver.output_step": "0.01 s",      # a run-up: integrated, not exact
                         "drivers.spin": "{ramp_exp: {final_speed: 2250 rpm, tau: 12 1/s}}"}, 1e7)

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
    assert p.estimate.startswith("est. ") and len(p.heard) == 1
    assert p.heard[0].startswith("this run will take long: about ")
    secs = json.loads(json.dumps(p.heard))                       # plain text, one line
    assert "\n" not in secs[0] and WARN_S == 600.0
    assert np.isfinite(len(secs[0]))


def test_a_run_the_probe_completes_is_not_integrated_twice():
    """A short run (33 steps of the slider crank) ends inside the estimate's probe: the run takes the probe's
    result, which is the very call the run would make - the same samples bit for bit, the same steps,
    evaluations and constraint drift as integrating it directly."""
    from flexmb.run.engine import output_times, preflight
    from flexmb.solve.integrate import integrate
    sc = flexmb.load(str(REPO / "scenarios" / "slider_crank.yaml"),
                     overrides={"solver.t_end": "0.004 s", "solver.output_step": "2e-4 s"})
    res = flexmb.simulate(sc)
    model, _, _, problem, method, work = preflight(sc)
    assert work.completed is not None
    direct = integrate(problem, output_times(0.004, 2e-4), method=method, rtol=sc.solver.rtol)
    b = model.body("rod")
    assert np.array_equal(res.bodies["rod"].q_f, direct.y[:, model.nq_u + b.qf.start:model.nq_u + b.qf.stop])
    assert (res.steps, res.rhs_evaluations) == (direct.steps, direct.nfev)
    assert res.extra["constraint_drift"]["projections"] == problem.drift["projections"] == direct.steps
