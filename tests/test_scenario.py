"""Scenario loader: units, model includes, overrides and error messages (pinned by text).

Fixtures live in ``tests/data/scenario/``; expected line numbers are looked up in the fixture
text (``_line_of``) so that editing a fixture's comments does not silently break a test.
"""
from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np
import pytest
import yaml

from flexmb.errors import ScenarioError
from flexmb.scenario import coordinate_names, load_scenario
from flexmb.description.spec import BodyKind, FreeJointInitial, JointType, ScalarJointInitial
from flexmb.description.units import Kind, to_si, vector_to_si

DATA = Path(__file__).parent / "data" / "scenario"
SCENARIOS = Path(__file__).resolve().parents[1] / "scenarios"
RPM = 2.0 * math.pi / 60.0


def _f(name: str) -> str:
    """Fixture path as a string (the loader names files as given)."""
    return str(DATA / name)


def _line_of(name: str, needle: str) -> int:
    """1-based number of the first line of fixture ``name`` that contains ``needle``."""
    for i, line in enumerate((DATA / name).read_text().splitlines(), start=1):
        if needle in line:
            return i
    raise AssertionError(f"{needle!r} not in {name}")


def _problems(path, overrides=None) -> list[str]:
    with pytest.raises(ScenarioError) as info:
        load_scenario(path, overrides)
    err = info.value
    assert str(err) == "\n".join(err.problems)
    return err.problems


def _one(path, overrides=None) -> str:
    problems = _problems(path, overrides)
    assert len(problems) == 1, problems
    return problems[0]


# --------------------------------------------------------------------------- units

@pytest.mark.parametrize("value, kind, si", [
    ("2250 rpm", Kind.ANGULAR_SPEED, 2250 * RPM),              # 235.619449... rad/s
    ("0.005 in", Kind.LENGTH, 1.27e-4),
    ("1000 Hz", Kind.FREQUENCY, 1000.0),
    ("1000 Hz", Kind.ANGULAR_SPEED, 2000.0 * math.pi),         # pint alone would give 1000
    ("1 kHz", Kind.ANGULAR_SPEED, 2000.0 * math.pi),
    ("60 rpm", Kind.FREQUENCY, 1.0),                           # pint alone would give 2 pi
    (f"{2 * math.pi} rad/s", Kind.FREQUENCY, 1.0),             # pint alone would give 2 pi
    ("12 1/s", Kind.RATE, 12.0),
    ("12 1/s", Kind.ANGULAR_SPEED, 12.0),                      # plain 1/s is rad/s
    ("12 1/s", Kind.FREQUENCY, 12.0),                          # ... and Hz for a frequency
    ("180 deg/s", Kind.ANGULAR_SPEED, math.pi),
    ("90 deg", Kind.ANGLE, math.pi / 2),
    (0.5, Kind.ANGLE, 0.5),                                    # bare numbers are SI
    ("2.07e11 Pa", Kind.PRESSURE, 2.07e11),
    ("70 GPa", Kind.PRESSURE, 7.0e10),
    ("7700 kg/m^3", Kind.DENSITY, 7700.0),
    ("1e-9", Kind.DIMENSIONLESS, 1e-9),                        # PyYAML reads 1e-9 as a string
    ("0.02 kg m^2", Kind.INERTIA, 0.02),
    ("3 g", Kind.MASS, 0.003),
    ("9.81 m/s^2", Kind.ACCELERATION, 9.81),
    ("0.5 m/s", Kind.VELOCITY, 0.5),
    ("10 ms", Kind.TIME, 0.01),
    ("-5 mm", Kind.LENGTH, -0.005),
    (3, Kind.LENGTH, 3.0),
])
def test_to_si(value, kind, si):
    # 1e-15 relative: only floating-point rounding of the unit factors
    assert to_si(value, kind) == pytest.approx(si, rel=1e-15, abs=0.0)


@pytest.mark.parametrize("value, kind, message", [
    ("2250 kg", Kind.ANGULAR_SPEED, "expected an angular speed (e.g. '2250 rpm'), got '2250 kg'"),
    ("fast", Kind.ANGULAR_SPEED, "expected an angular speed (e.g. '2250 rpm'), got 'fast'"),
    ("m", Kind.LENGTH, "expected a length (e.g. '20 mm'), got 'm'"),          # no number
    ("2 m 3", Kind.LENGTH, "got '2 m 3'"),                                     # not 6 m
    (True, Kind.LENGTH, "got 'true'"),
    ([1, 2], Kind.LENGTH, "got '[1, 2]'"),
    (float("inf"), Kind.TIME, "expected a time (e.g. '0.5 s')"),
    ("1 rad", Kind.DIMENSIONLESS, "expected a dimensionless number"),
    ("1 m/s", Kind.ACCELERATION, "expected an acceleration (e.g. '9.81 m/s^2'), got '1 m/s'"),
])
def test_to_si_rejects(value, kind, message):
    with pytest.raises(ValueError) as info:
        to_si(value, kind)
    assert message in str(info.value)


def test_vector_to_si():
    v = vector_to_si([0, "0.5 m/s", "-2 km/h"], Kind.VELOCITY)
    np.testing.assert_allclose(v, [0.0, 0.5, -2.0 / 3.6], rtol=1e-15)
    with pytest.raises(ValueError, match=r"item 1: expected a velocity .* got '3 kg'"):
        vector_to_si([0, "3 kg", 0], Kind.VELOCITY)
    with pytest.raises(ValueError, match="expected a list of 3 values"):
        vector_to_si([0, 1], Kind.VELOCITY)


_COMPOUND = ["N*s/m", "N s/m", "N*m*s/rad", "N*m/rad", "kg m^2", "kg*m**2", "kg/m^3", "1/s", "1 / s", "m/s^2",
             "m/s**2", "km/h", "rad/s", "deg/s", "mm/s", "kN/mm", "N/mm", "lb*in^2", "g/cm^3", "m^-1", "s^-1", "Hz*s",
             "rad*Hz", "rpm/s", "kN*m", "kg m/s^2", "m/s/s", "N/m/s", "rad/rad", "m^2/m", "MPa*s", "W/rad", "J/rad",
             "1/min", "in/s", "ft/s^2", "t*m^2", "lb/in^3", "kg*mm^2", "N*m*s", "m*rad", "m 3", "m3", "kg m^", "1",
             "1 kg", "/s", "m//s", "s*", "meter/second"]


def test_common_units_without_pint_equal_pint():
    """The table of common units (read without importing pint) against pint itself: every table unit and
    products, quotients and powers of them, in every kind, give the same SI value (4e-16 relative: pint
    composes some factors, e.g. the foot as 12 inches, with one rounding more or less) or are refused by both.
    Strings the table does not read go to pint (checked: the same function answers)."""
    from flexmb.description import units
    seen = 0
    for text in [*units._UNITS, *_COMPOUND]:
        for kind in Kind:
            def fail():
                return ValueError("refused")
            try:
                fast = units._fast_si(1.7, text, kind)
            except units._Refused:
                fast = "refused"
            try:
                ref = units._pint_si(1.7, text, kind, fail)
            except ValueError:
                ref = "refused"
            if fast is None:                        # not in the table: to_si asks pint
                assert units._fast_unit(text) is None, text
                continue
            seen += 1
            if ref == "refused" or fast == "refused":
                assert fast == ref, (text, kind, fast, ref)
            else:
                assert fast == pytest.approx(ref, rel=4e-16, abs=0.0), (text, kind, fast, ref)
    assert seen > 2000                              # most of the corpus is read by the table
    for text in ("m 3", "m3", "kg m^", "1", "/s", "m//s", "s*", "1 kg"):
        assert units._fast_unit(text) is None, text  # left to pint (and refused there or read its way)


def test_check_imports_no_pint():
    """Loading the main job reads its units without importing pint (the start-up cost of ``flexmb check``);
    an unusual unit still works, through pint."""
    import subprocess
    code = ("import sys; from flexmb.scenario import load_scenario; load_scenario(sys.argv[1], []); "
            "print('pint' in sys.modules, 'scipy' in sys.modules, 'pinocchio' in sys.modules); "
            "from flexmb.description.units import to_si; print(to_si('3 yard', 'length'), 'pint' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code, str(SCENARIOS / "shaft_base.yaml")], capture_output=True,
                         text=True, check=True).stdout.split()
    assert out[:3] == ["False", "False", "False"], out
    assert float(out[3]) == pytest.approx(3 * 0.9144, rel=1e-12) and out[4] == "True"


# --------------------------------------------------------------------------- good scenarios

def test_good_scenario_in_si():
    sc = load_scenario(_f("good.yaml"))
    assert sc.name == "shaft_base" and sc.source == _f("good.yaml")
    assert sc.description.startswith("simply supported shaft")
    shaft = sc.bodies["shaft"]
    assert shaft.kind is BodyKind.FLEXIBLE
    assert shaft.geometry.length == 1.0
    assert shaft.geometry.section.kind == "circle"
    assert shaft.geometry.section.outer_diameter == 0.02
    assert shaft.material.youngs_modulus == 2.07e11           # '2.07e11 Pa' from the model
    assert shaft.material.density == 7800.0                   # the scenario's key wins
    modes = shaft.shapes
    assert (modes.boundary, modes.axial, modes.bending) == ("pinned-pinned", 1, 2)
    assert modes.bending_directions == ("y", "z") and modes.rotary_inertia == "none"
    # written child first: parents come first in the Scenario
    assert list(sc.joints) == ["base", "spin"]
    assert sc.joints["spin"].type is JointType.REVOLUTE and sc.joints["spin"].parent == "base"
    np.testing.assert_array_equal(sc.joints["spin"].axis, [1.0, 0.0, 0.0])
    np.testing.assert_array_equal(sc.joints["base"].axis, [0.0, 1.0, 0.0])
    np.testing.assert_array_equal(sc.joints["base"].origin_rotation, np.eye(3))
    spin, base = sc.drivers["spin"], sc.drivers["base"]
    assert spin.kind == "speed"
    assert spin.params == {"speed": pytest.approx(235.61944901923448, rel=1e-15), "initial": 0.0}
    assert base.kind == "harmonic"
    assert base.params == {"amplitude": pytest.approx(1.27e-4, rel=1e-15),  # 0.005 in
                           "frequency": 1000.0, "phase": 0.0, "offset": 0.0}
    assert sc.initial_bodies["shaft"].q_f == {"y.1": pytest.approx(2.5e-4, rel=1e-15),
                                              "y.2": pytest.approx(2.5e-4, rel=1e-15)}
    assert sc.initial_bodies["shaft"].q_f_dot == {}
    assert sc.initial_joints == {}                            # both joints are driven
    assert sc.solver.t_end == 0.5 and sc.solver.output_step == 1e-4
    assert sc.solver.rtol == 1e-9 and sc.solver.atol is None and sc.solver.method == "auto"
    assert (sc.outputs.plots, sc.outputs.animation) == (True, False)
    assert sc.gravity is None


def test_resolved_yaml_is_the_merged_tree_as_written():
    sc = load_scenario(_f("good.yaml"))
    tree = yaml.safe_load(sc.resolved_yaml)
    body = tree["bodies"]["shaft"]
    assert "model" not in body                                # included, so self-contained
    assert body["material"] == {"youngs_modulus": "2.07e11 Pa", "density": "7800 kg/m^3"}
    assert body["shapes"]["beam_modes"]["boundary"] == "pinned-pinned"
    assert tree["drivers"]["spin"] == {"speed": "2250 rpm"}
    assert list(tree) == ["name", "description", "bodies", "joints", "drivers", "initial",
                          "solver", "outputs"]


def test_model_path_is_relative_to_the_scenario_file():
    sc = load_scenario(_f("sub/ramp.yaml"))                   # model: ../models/shaft.yaml
    assert sc.bodies["shaft"].material.density == 7700.0
    ramp = sc.drivers["spin"]
    assert ramp.kind == "ramp_exp"
    assert ramp.params == {"final_speed": pytest.approx(10000 * RPM, rel=1e-15),
                           "tau": 12.0, "initial": 0.5}
    np.testing.assert_array_equal(sc.joints["spin"].axis, [1.0, 0.0, 0.0])   # [2, 0, 0] normalised
    hub = sc.bodies["hub"]
    assert hub.kind is BodyKind.RIGID and hub.inertia.mass == 2.0
    np.testing.assert_allclose(hub.inertia.com, [0.01, 0.0, 0.0], rtol=1e-15)
    np.testing.assert_allclose(hub.inertia.inertia, np.diag([0.002, 0.001, 0.001]), rtol=1e-15)
    tip = sc.joints["tip"]
    assert tip.type is JointType.FIXED and tip.axis is None and tip.child == "hub"
    np.testing.assert_allclose(tip.origin_position, [1.0, 0.0, 0.0])
    # 90 deg about z: the joint's x axis is the parent's y axis (1e-15: sin/cos rounding)
    np.testing.assert_allclose(tip.origin_rotation @ [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], atol=1e-15)
    np.testing.assert_allclose(sc.gravity, [0.0, 0.0, -9.81])
    assert sc.solver.atol == 1e-12 and sc.solver.output_step == 0.01
    assert sc.outputs.plots and sc.outputs.animation       # defaults


def test_free_floating_body_and_undriven_joints():
    sc = load_scenario(_f("free.yaml"))
    beam = sc.bodies["beam"]
    assert beam.geometry.section.kind == "annulus"
    assert beam.geometry.section.inner_diameter == pytest.approx(0.026, rel=1e-15)
    assert coordinate_names(beam.shapes) == ("y.1", "y.2", "y.3")
    assert sc.initial_bodies["beam"].q_f == {"y.1": 0.002}
    assert sc.initial_bodies["beam"].q_f_dot == {"y.2": 0.1}
    assert sc.bodies["arm"].kind is BodyKind.RIGID and sc.bodies["arm"].inertia is None
    np.testing.assert_array_equal(sc.bodies["rotor"].inertia.inertia, np.diag([0.01, 0.02, 0.02]))
    np.testing.assert_array_equal(sc.joints["hinge"].axis, [0.0, 0.0, -1.0])
    # an entry for every undriven non-fixed joint; the driven motor has none
    assert list(sc.initial_joints) == ["float", "hinge", "slide"]
    free = sc.initial_joints["float"]
    assert isinstance(free, FreeJointInitial)
    np.testing.assert_array_equal(free.position, [0.0, 0.0, 1.0])
    np.testing.assert_array_equal(free.rotation, np.eye(3))
    np.testing.assert_array_equal(free.linear_velocity, [0.0, 0.5, 0.0])
    np.testing.assert_array_equal(free.angular_velocity, [300.0, 0.0, 2.0])
    hinge = sc.initial_joints["hinge"]
    assert hinge.q == pytest.approx(math.pi / 6, rel=1e-15)   # 30 deg
    assert hinge.v == pytest.approx(2 * math.pi, rel=1e-15)   # 60 rpm
    assert sc.initial_joints["slide"] == ScalarJointInitial(0.0, 0.0)
    assert sc.drivers["motor"].params == {"final_speed": 300.0, "duration": 0.1, "initial": 0.0}


def test_shipped_seed_model_loads(tmp_path):
    model = Path(__file__).parents[1] / "models" / "seed_shaft.yaml"
    scen = tmp_path / "s.yaml"
    scen.write_text((DATA / "good.yaml").read_text().replace("models/shaft.yaml", str(model)))
    sc = load_scenario(scen)
    assert sc.bodies["shaft"].material.youngs_modulus == 2.07e11
    assert coordinate_names(sc.bodies["shaft"].shapes) == ("axial.1", "y.1", "y.2", "z.1", "z.2")


# --------------------------------------------------------------------------- overrides

def test_overrides_by_dotted_path():
    sc = load_scenario(_f("good.yaml"), {
        "drivers.spin.speed": "10000 rpm",
        "bodies.shaft.shapes.beam_modes.bending_directions": "[y]",   # into the model, a list
        "initial.shaft.q_f.y.1": "1 mm",                             # a dotted coordinate name
        "initial.shaft.q_f_dot.y.2": "2 m/s",                        # creates keys
        "solver.rtol": 1e-6,                                          # non-text values as given
    })
    assert sc.drivers["spin"].params["speed"] == pytest.approx(10000 * RPM, rel=1e-15)
    assert sc.bodies["shaft"].shapes.bending_directions == ("y",)
    assert sc.initial_bodies["shaft"].q_f == {"y.1": 0.001, "y.2": pytest.approx(2.5e-4)}
    assert sc.initial_bodies["shaft"].q_f_dot == {"y.2": 2.0}
    assert sc.solver.rtol == 1e-6
    tree = yaml.safe_load(sc.resolved_yaml)
    assert tree["drivers"]["spin"]["speed"] == "10000 rpm"
    assert tree["bodies"]["shaft"]["shapes"]["beam_modes"]["bending_directions"] == ["y"]


def test_overrides_as_set_options():
    sc = load_scenario(_f("good.yaml"), ["drivers.spin.speed=10000 rpm",
                                         "bodies.shaft.shapes.beam_modes.bending_directions=[z]",
                                         "initial.shaft.q_f={z.1: 1 mm}",
                                         "gravity=[0, -9.81 m/s^2, 0]",
                                         "gravity.2=1"])
    assert sc.drivers["spin"].params["speed"] == pytest.approx(10000 * RPM, rel=1e-15)
    assert coordinate_names(sc.bodies["shaft"].shapes) == ("axial.1", "z.1", "z.2")
    np.testing.assert_array_equal(sc.gravity, [0.0, -9.81, 1.0])


def test_override_of_the_model_path():
    sc = load_scenario(_f("good.yaml"), {"bodies.shaft.model": _f("models/tube.yaml"),
                                         "initial.shaft.q_f": "{y.3: 1 mm}"})
    assert sc.bodies["shaft"].shapes.boundary == "free-free"
    assert sc.bodies["shaft"].material.density == 7800.0      # the scenario's key still wins
    assert sc.initial_bodies["shaft"].q_f == {"y.3": 0.001}


def test_bad_override_value_names_the_option():
    msg = _one(_f("good.yaml"), ["drivers.spin.speed=fast"])
    assert msg == ("--set drivers.spin.speed: expected an angular speed (e.g. '2250 rpm'), "
                   "got 'fast'")


@pytest.mark.parametrize("overrides, expected", [
    (["solver.rtoll=1e-9"],
     "--set solver.rtoll: unknown key 'rtoll'; did you mean 'rtol'? valid keys: t_end, "
     "output_step, rtol, atol, method"),
    (["drivers.spin={sped: 2250 rpm}"],
     "--set drivers.spin: drivers.spin.sped: unknown driver 'sped'; did you mean 'speed'?"),
    (["bodies.shaft.shapes.beam_modes.bending_directions=[y, x]"],
     "--set bodies.shaft.shapes.beam_modes.bending_directions: expected a list of distinct "
     "directions from [y, z], got '[y, x]'"),
    (["initial.spin.q=1 rad"], "joint 'spin' is driven; its motion comes from drivers.spin"),
    (["solver.t_end.x=1"], "--set solver.t_end.x: cannot set a key inside solver.t_end"),
    (["gravity=[0, 0, 0]", "gravity.3=0"],
     "--set gravity.3: gravity is a list of 3 items; expected an index 0..2, got '3'"),
    (["outputs.plots.x=0"], "--set outputs.plots.x: cannot set a key inside outputs.plots: "
                            "expected a mapping there, got 'true'"),
    (["nokey"], "--set 'nokey': expected KEY=VALUE"),
    (["solver.t_end=[1"], "--set solver.t_end: invalid YAML value '[1'"),
    ({"solver.output_step": "1 s"},
     "--set solver.output_step: expected a time step no longer than t_end ('0.5 s'), got '1 s'"),
])
def test_bad_overrides(overrides, expected):
    assert expected in _one(_f("good.yaml"), overrides)


# --------------------------------------------------------------------------- bad input

def test_unknown_key_with_did_you_mean():
    line = _line_of("bad_unknown_key.yaml", "rtoll:")
    assert _one(_f("bad_unknown_key.yaml")) == (
        f"{_f('bad_unknown_key.yaml')}:{line}:3: solver.rtoll: unknown key 'rtoll'; "
        f"did you mean 'rtol'? valid keys: t_end, output_step, rtol, atol, method, step, rho_inf, max_wall_time")


def test_misspelt_driver():
    line = _line_of("bad_driver.yaml", "sped:")
    msg = _one(_f("bad_driver.yaml"))
    assert msg.startswith(f"{_f('bad_driver.yaml')}:{line}:")
    assert msg.endswith("drivers.spin.sped: unknown driver 'sped'; did you mean 'speed'? "
                        "valid: speed, ramp_exp, harmonic, spin_up")


def test_bad_unit():
    line = _line_of("bad_unit.yaml", "2250 kg")
    assert _one(_f("bad_unit.yaml")) == (
        f"{_f('bad_unit.yaml')}:{line}:12: drivers.spin.speed: expected an angular speed "
        f"(e.g. '2250 rpm'), got '2250 kg'")


def test_negative_lengths_name_the_file_holding_the_key():
    scen, model = _problems(_f("bad_negative.yaml"))
    assert scen.startswith(f"{_f('bad_negative.yaml')}:{_line_of('bad_negative.yaml', '-1 m')}:")
    assert "bodies.shaft.geometry.length: expected a positive length (e.g. '20 mm'), got '-1 m'" in scen
    # the negative diameter sits in the model file: the message names that file and line
    model_file = str(DATA / "models" / "bad_shaft.yaml")
    assert model.startswith(f"{model_file}:{_line_of('models/bad_shaft.yaml', '-20 mm')}:")
    assert ("bodies.other.geometry.section.circle.diameter: expected a positive length "
            "(e.g. '20 mm'), got '-20 mm'") in model


def test_missing_model_file():
    line = _line_of("missing_model.yaml", "no_such_shaft")
    msg = _one(_f("missing_model.yaml"))
    assert msg.startswith(f"{_f('missing_model.yaml')}:{line}:12: bodies.shaft.model: "
                          f"cannot read model file 'models/no_such_shaft.yaml'")
    assert "No such file" in msg


def test_nested_model_is_rejected():
    msg = _one(_f("nested_model.yaml"))
    assert msg.startswith(f"{DATA / 'models' / 'nested.yaml'}:2:1: bodies.shaft.model:")
    assert "a model file cannot include another model" in msg


def test_unknown_joint_parent():
    line = _line_of("bad_parent.yaml", "bsae")
    assert _one(_f("bad_parent.yaml")) == (
        f"{_f('bad_parent.yaml')}:{line}:43: joints.spin.parent: unknown joint or body 'bsae'; "
        f"did you mean 'base'? valid: world, base, shaft")


def test_joint_cycle_and_reserved_name():
    cycle, world = _problems(_f("bad_cycle.yaml"))
    assert f":{_line_of('bad_cycle.yaml', 'a: {')}:" in cycle
    assert "joints.a.parent: joints form a cycle: a -> b -> a" in cycle
    assert f":{_line_of('bad_cycle.yaml', 'world: {')}:3: joints.world: 'world' is reserved" in world


def test_unknown_initial_coordinate():
    line = _line_of("bad_initial.yaml", "y.3")
    assert _one(_f("bad_initial.yaml")) == (
        f"{_f('bad_initial.yaml')}:{line}:22: initial.shaft.q_f.y.3: unknown coordinate 'y.3'; "
        f"did you mean 'y.2'? valid: axial.1, y.1, y.2, z.1, z.2")


def test_every_problem_is_reported_together():
    f = "bad_many.yaml"
    problems = _problems(_f(f))
    expected = [
        (_line_of(f, "colour"), "colour: unknown key 'colour'; valid keys: name, description"),
        (_line_of(f, "tip:"), "joints.tip.axis: not allowed for a fixed joint"),
        (_line_of(f, "tip:"), "joints.tip.child: unknown body 'hubb'; valid: shaft"),
        (_line_of(f, "fast"), "drivers.spin.speed: expected an angular speed (e.g. '2250 rpm'), "
                              "got 'fast'"),
        (_line_of(f, "solver:"), "solver: missing required key 't_end'"),
        (_line_of(f, "rk4"), "solver.method: expected one of auto, dop853, generalized_alpha, exact, got 'rk4'"),
    ]
    assert len(problems) == len(expected), problems
    for msg, (line, text) in zip(problems, expected):  # sorted by position in the file
        assert msg.startswith(f"{_f(f)}:{line}:"), msg
        assert text in msg, msg


def test_missing_scenario_file():
    assert _one(_f("no_such.yaml")) == (
        f"{_f('no_such.yaml')}: cannot read scenario file: No such file or directory")


def test_yaml_syntax_error_gives_its_line():
    msg = _one(_f("bad_syntax.yaml"))
    assert msg.startswith(f"{_f('bad_syntax.yaml')}:{_line_of('bad_syntax.yaml', 'joints:')}:")
    assert "invalid YAML" in msg
    assert f"started at line {_line_of('bad_syntax.yaml', 'shaft: {model')}" in msg


def _write(tmp_path, text: str) -> str:
    p = tmp_path / "s.yaml"
    p.write_text(text.replace("MODELS", str(DATA / "models")))
    return str(p)


_BASE = """\
name: t
bodies:
  shaft: {model: MODELS/shaft.yaml}
joints:
  spin: {type: revolute, axis: x, parent: world, child: shaft}
solver: {t_end: 1 s, output_step: 0.1 s}
"""


def test_section_next_to_model_replaces_the_models_section(tmp_path):
    path = _write(tmp_path, _BASE.replace(
        "{model: MODELS/shaft.yaml}",
        "{model: MODELS/shaft.yaml, geometry: {section: {annulus: "
        "{outer_diameter: 20 mm, inner_diameter: 10 mm}}}}"))
    section = load_scenario(path).bodies["shaft"].geometry.section
    assert (section.kind, section.outer_diameter, section.inner_diameter) == ("annulus", 0.02, 0.01)


@pytest.mark.parametrize("body, expected", [
    ("{kind: rigid, mass: 1 kg, inertia: [[1, 0.5, 0], [0, 1, 0], [0, 0, 1]]}",
     "bodies.hub.inertia: expected a symmetric inertia matrix"),
    ("{kind: rigid, mass: 1 kg, inertia: [1, 1, 3]}",
     "bodies.hub.inertia: expected principal moments satisfying the triangle inequality"),
    ("{kind: rigid, mass: 1 kg, inertia: [1, -1, 1]}",
     "bodies.hub.inertia: expected a positive semidefinite inertia matrix"),
    ("{kind: rigid, mass: 0 kg, inertia: [1, 1, 1]}",
     "bodies.hub.mass: expected a positive mass (e.g. '1.5 kg'), got '0 kg'"),
    ("{kind: rigid, mass: 1 kg}", "bodies.hub: missing required key 'inertia'"),
    ("{kind: rigid, mass: 1 kg, inertia: [1, 1, 1], material: {density: 1}}",
     "bodies.hub: a rigid body takes either geometry and material, or mass"),
    ("{kind: flexible, geometry: {length: 1 m, section: {annulus: {outer_diameter: 1 cm, "
     "inner_diameter: 2 cm}}}, material: {youngs_modulus: 1 GPa, density: 1000 kg/m^3}, "
     "shapes: {beam_modes: {boundary: free-free, bending: 1}}}",
     "inner_diameter: expected an inner diameter smaller than the outer diameter ('1 cm'), "
     "got '2 cm'"),
])
def test_bad_rigid_and_section_inputs(tmp_path, body, expected):
    text = _BASE.replace("joints:\n", f"  hub: {body}\njoints:\n")
    text = text.replace("solver:", "  tip: {type: fixed, parent: spin, child: hub}\nsolver:")
    problems = _problems(_write(tmp_path, text))
    assert any(expected in p for p in problems), problems


def test_driver_units_follow_the_joint_type(tmp_path):
    text = _BASE.replace("joints:\n", "joints:\n  slide: {type: prismatic, axis: y, parent: world}\n")
    text += ("drivers:\n  slide: {harmonic: {amplitude: 2 mm, frequency: 50 Hz, phase: 90 deg}}\n"
             "  spin: {spin_up: {final_speed: 5 Hz, duration: 2 s}, initial: 1 turn}\n")
    sc = load_scenario(_write(tmp_path, text))
    assert sc.drivers["slide"].params == {"amplitude": 0.002, "frequency": 50.0,
                                          "phase": pytest.approx(math.pi / 2, rel=1e-15),
                                          "offset": 0.0}
    spin = sc.drivers["spin"].params
    assert spin["final_speed"] == pytest.approx(10 * math.pi, rel=1e-15)   # 5 Hz = 5 rev/s
    assert spin["initial"] == pytest.approx(2 * math.pi, rel=1e-15)
    bad = text.replace("amplitude: 2 mm", "amplitude: 2 deg")
    assert "drivers.slide.harmonic.amplitude: expected a length (e.g. '20 mm'), got '2 deg'" \
        in _one(_write(tmp_path, bad))
