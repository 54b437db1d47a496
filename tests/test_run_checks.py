"""What a run tells its reader beyond the histories: the small-deflection warning, and the error control's
per-component absolute tolerances (angles and quaternion entries at radian scale, elastic coordinates at a
fraction of the body's size, rates at their coordinate's scale times a frequency)."""
from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

import flexmb
from flexmb import cli
from flexmb.run.engine import prepare
from flexmb.model.system import ELASTIC_SCALE, make_problem, state_scale

REPO = Path(__file__).resolve().parents[1]


def test_deflections_beyond_the_small_deflection_range_are_warned(tmp_path, capsys):
    """The single-plane shaft above its critical speed grows as cosh(182 t) from 0.25 mm: beyond 10 % of
    its 1 m length after about 0.033 s. The run still completes (it is what the model says), but the
    output and summary.json say that the results past there are not physical."""
    out = tmp_path / "run"
    code = cli.main(["run", str(REPO / "scenarios" / "shaft_single_plane.yaml"), "--out", str(out), "--quiet",
                     "--no-animation", "--no-plots"])
    err = capsys.readouterr().err
    assert code == 0
    assert "warning: body 'shaft': elastic displacement beyond the small-deflection range" in err
    summary = json.loads((out / "summary.json").read_text())
    (w,) = summary["warnings"]
    t_from = float(w.split("from t = ")[1].split(" s")[0])
    # cosh(182.3 t) 0.25 mm = 0.1 m -> t = arccosh(400)/182.3 = 0.0365 s (the largest point of the
    # section is on the surface; y.2 adds a little): within the output step and the mode mix
    assert t_from == pytest.approx(np.arccosh(400) / 182.3, abs=2e-3)


def test_a_run_within_range_has_no_warning():
    res = flexmb.simulate(flexmb.load(str(REPO / "scenarios" / "shaft_const_2250.yaml"),
                                      overrides={"solver.t_end": "0.01 s"}))
    assert res.warnings == [] and res.summary()["warnings"] == []


def test_absolute_tolerances_follow_each_components_scale():
    """Free tube: position entries at the model size (1 m), quaternion entries and angular rates at 1,
    elastic coordinates at 1e-6 of the 1 m length, their rates at that times the first frequency. With
    the old single atol (1e-6 rtol for everything) a quaternion entry crossing zero was resolved to
    1e-6 of what its size warrants."""
    model, y0, _ = prepare(flexmb.load(str(REPO / "scenarios" / "free_tube.yaml")))
    s = state_scale(model)
    q_u, q_f, v_u, qd_f = model.split(s)
    np.testing.assert_array_equal(q_u, [1, 1, 1, 1, 1, 1, 1])
    np.testing.assert_array_equal(v_u, [1, 1, 1, 1, 1, 1])
    np.testing.assert_allclose(q_f, ELASTIC_SCALE * 1.0)
    from flexmb.bodies.ffr import first_frequency
    np.testing.assert_allclose(qd_f, ELASTIC_SCALE * first_frequency(model.body("tube").dyn.inv))
    pb = make_problem(model, y0)
    from flexmb.solve.integrate import default_atol
    np.testing.assert_allclose(default_atol(1e-9, pb.scale), 1e-9 * s)


def _problem(text_or_path, tmp_path=None, overrides=None):
    if tmp_path is not None:
        p = tmp_path / "s.yaml"
        p.write_text(text_or_path)
        text_or_path = p
    model, y0, _ = prepare(flexmb.load(str(text_or_path), overrides=overrides))
    return make_problem(model, y0)


def test_time_invariant_flag(tmp_path):
    """Constant spin about the shaft's axis: the linear form is constant (the implicit integrator forms
    its matrix once). A harmonic base, or a constant spin carried by a constantly turning parent (the
    shaft's angular velocity turns in its own axes), make it time-dependent: the flag must say so."""
    pb = _problem(REPO / "scenarios" / "shaft_const_2250.yaml")
    assert pb.linear_form is not None and pb.time_invariant
    assert not _problem(REPO / "scenarios" / "shaft_base.yaml").time_invariant
    shaft = (REPO / "models" / "seed_shaft.yaml").as_posix()
    pb = _problem(f"""
name: turntable
description: a spinning shaft on a turning table, both at constant speed
bodies: {{shaft: {{model: {shaft}}}}}
joints:
  table: {{type: revolute, axis: z, parent: world}}
  spin: {{type: revolute, axis: x, parent: table, child: shaft}}
drivers: {{table: {{speed: 30 rad/s}}, spin: {{speed: 2250 rpm}}}}
solver: {{t_end: 0.01 s, output_step: 1e-3 s}}
""", tmp_path)
    assert pb.linear_form is not None and not pb.time_invariant
    A0, _ = pb.linear_form(0.0)
    A1, _ = pb.linear_form(0.05)
    assert np.abs(A1 - A0).max() > 1e-6 * np.abs(A0).max()        # it really changes (4e-5 here)
