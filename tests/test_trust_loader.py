"""The scenario loader cannot drop, mis-read or choke on input (issue "Trust: nothing silently dropped,
nothing escapes, nothing hangs", the loader's items).

Each test writes its own small scenario into ``tmp_path``. Inputs that made the old loader read for ever
or grow without bound (``/dev/zero``, a FIFO, a billion-laughs file) are loaded in a child process with a
time and memory limit, so that a regression fails the test instead of hanging the suite.
"""
from __future__ import annotations

import math
import os
import re
import subprocess
import sys
import textwrap

import numpy as np
import pytest

from flexmb.errors import ScenarioError
from flexmb.scenario import load_scenario

ROTOR = """\
name: t
bodies:
  rotor: {kind: rigid, mass: 1 kg, inertia: [0.01, 0.02, 0.02]}
joints:
  spin: {type: revolute, axis: x, parent: world, child: rotor}
solver: {t_end: 0.5 s, output_step: 0.05 s}
"""


def write(tmp_path, text, name="s.yaml"):
    path = tmp_path / name
    path.write_text(textwrap.dedent(text))
    return str(path)


def problems(path, overrides=None) -> list[str]:
    with pytest.raises(ScenarioError) as info:
        load_scenario(path, overrides)
    lines = info.value.problems
    for line in lines:
        assert "\n" not in line and line.isprintable(), line
    return lines


def one(path, overrides=None) -> str:
    lines = problems(path, overrides)
    assert len(lines) == 1, lines
    return lines[0]


def child_load(path, *, timeout=30.0, memory=1 << 30):
    """Load ``path`` in a child process limited to ``timeout`` s and ``memory`` bytes of address space;
    returns (exit code, stderr). 2: a ScenarioError (its lines on stderr); 0: loaded."""
    code = textwrap.dedent(f"""
        import resource, sys
        resource.setrlimit(resource.RLIMIT_AS, ({memory}, {memory}))
        from flexmb.errors import ScenarioError
        from flexmb.scenario import load_scenario
        try:
            load_scenario({str(path)!r})
        except ScenarioError as e:
            print(e, file=sys.stderr)
            sys.exit(2)
    """)
    try:
        r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=timeout)
    except subprocess.TimeoutExpired:
        pytest.fail(f"loading {path} did not finish within {timeout} s")
    return r.returncode, r.stderr


# --------------------------------------------------------------------------- 1: nothing dropped

def test_torque_on_a_body_is_kept(tmp_path):
    path = write(tmp_path, ROTOR + "forces:\n  push: {type: torque, body: rotor, torque: [0.2 N*m, 0, 0], "
                                   "axes: world}\n")
    sc = load_scenario(path)
    assert list(sc.forces) == ["push"]
    np.testing.assert_array_equal(sc.forces["push"].params["torque"](0.0), [0.2, 0.0, 0.0])


def test_torque_on_a_body_spins_it_up_as_T_over_I(tmp_path):
    """An undriven revolute joint about x under a body torque of 0.2 N m, I_xx = 0.01 kg m^2: angular
    acceleration T/I = 20 rad/s^2, so v(t) = 20 t and q(t) = 10 t^2 (closed form). The integrator's rtol is
    1e-8 on a polynomial solution: 1e-7 relative bounds it with margin."""
    from flexmb.run.engine import simulate
    path = write(tmp_path, ROTOR + "forces:\n  push: {type: torque, body: rotor, torque: [0.2 N*m, 0, 0]}\n")
    res = simulate(load_scenario(path))
    t = res.time
    np.testing.assert_allclose(res.joints["spin"].v[:, 0], 20.0 * t, rtol=1e-7, atol=1e-9)
    np.testing.assert_allclose(res.joints["spin"].q[:, 0], 10.0 * t ** 2, rtol=1e-7, atol=1e-9)


def test_torque_on_a_free_body_spins_it_about_a_principal_axis(tmp_path):
    """A free rigid body with principal moments (0.02, 0.03, 0.04) kg m^2 at rest, under a constant world
    torque T along z (its largest principal axis, so it stays a pure spin): ω = T t / I_zz (closed form,
    Euler's equations with ω parallel to a principal axis). Tolerance as above."""
    from flexmb.run.engine import simulate
    path = write(tmp_path, """\
        name: t
        bodies:
          box: {kind: rigid, mass: 2 kg, inertia: [0.02, 0.03, 0.04]}
        joints:
          float: {type: free, parent: world, child: box}
        forces:
          turn: {type: torque, body: box, torque: [0, 0, 0.4 N*m]}
        solver: {t_end: 0.5 s, output_step: 0.05 s}
        """)
    res = simulate(load_scenario(path))
    w = res.joints["float"].v[:, 3:]               # angular velocity, body axes (z stays z: pure spin)
    np.testing.assert_allclose(w[:, 2], 0.4 / 0.04 * res.time, rtol=1e-7, atol=1e-9)
    np.testing.assert_allclose(w[:, :2], 0.0, atol=1e-9)


def test_joint_unit_without_a_joint_is_reported(tmp_path, monkeypatch):
    """A key in a joint-relative unit on an element that names no joint is an error, not a silent drop
    (a torque has a body meaning, N m; a field without one needs its joint)."""
    from flexmb.elements.torque import Torque
    from flexmb.description.schema import Field, FieldKind
    fields = dict(Torque.FIELDS)
    fields["torque"] = Field(FieldKind.SIGNAL, "joint_force_or_torque", required=True, size=0)
    monkeypatch.setattr(Torque, "FIELDS", fields)
    path = write(tmp_path, ROTOR + "forces:\n  push: {type: torque, body: rotor, torque: [0.2 N*m, 0, 0]}\n")
    msg = one(path)
    assert re.match(r".*s\.yaml:8:\d+: forces\.push\.torque: in the units of a joint's coordinate; expected "
                    r"'joint'", msg), msg


def test_a_validator_that_drops_an_entry_is_a_bug_not_a_silent_run(tmp_path, monkeypatch):
    """The loader's invariant: an entry that vanishes without a problem raises ``LoaderBug``."""
    from flexmb.scenario.check_elements import ElementChecks
    from flexmb.scenario.load import LoaderBug
    path = write(tmp_path, ROTOR + "forces:\n  push: {type: torque, body: rotor, torque: [0.2 N*m, 0, 0]}\n"
                                   "outputs: {points: {tip: {body: rotor}}}\n")
    load_scenario(path)
    monkeypatch.setattr(ElementChecks, "forces", lambda self, raw: {})
    with pytest.raises(LoaderBug, match=r"forces\.push given in .*s\.yaml but dropped"):
        load_scenario(path)
    monkeypatch.undo()
    monkeypatch.setattr(ElementChecks, "output_points", lambda self, p, raw: {})
    with pytest.raises(LoaderBug, match=r"outputs\.points\.tip"):
        load_scenario(path)


def test_the_cli_calls_a_dropped_entry_an_internal_error(tmp_path):
    """Through the CLI a ``LoaderBug`` is exit 1 ('internal error'), never exit 0."""
    path = write(tmp_path, ROTOR + "forces:\n  push: {type: torque, body: rotor, torque: [0.2 N*m, 0, 0]}\n")
    code = ("import sys; from flexmb.scenario.check_elements import ElementChecks;"
            "ElementChecks.forces = lambda self, raw: {};"
            "from flexmb.cli import main; sys.exit(main(['check', sys.argv[1]]))")
    r = subprocess.run([sys.executable, "-c", code, path], capture_output=True, text=True, timeout=60)
    assert r.returncode == 1, (r.returncode, r.stdout, r.stderr)
    assert "dropped by the validator" in r.stderr


# --------------------------------------------------------------------------- 3: names

@pytest.mark.parametrize("group, text", [
    ("forces", "forces:\n  '{n}': {{type: torque, body: rotor, torque: [0.2 N*m, 0, 0]}}\n"),
    ("constraints", "constraints:\n  '{n}': {{type: spherical, body1: rotor, body2: world}}\n"),
    ("outputs.points", "outputs: {{points: {{'{n}': {{body: rotor}}}}}}\n"),
    ("bodies", None),
    ("joints", None),
])
@pytest.mark.parametrize("name", ["/escaped", "a/b", "..", "time.x", "a b", "", "x\ty"])
def test_every_name_follows_the_one_pattern(tmp_path, group, text, name):
    if group == "bodies":
        src = ROTOR.replace("rotor:", f"'{name}':", 1).replace("child: rotor", f"child: '{name}'")
    elif group == "joints":
        src = ROTOR.replace("spin:", f"'{name}':")
    else:
        src = ROTOR + text.format(n=name)
    lines = problems(write(tmp_path, src))
    want = {"bodies": "body", "joints": "joint", "forces": "force element", "constraints": "constraint",
            "outputs.points": "point"}[group]
    assert any(f"expected a {want} name of letters, digits, '_' or '-', starting with a letter or '_'" in x
               for x in lines), lines


def test_the_shipped_names_pass_and_the_pattern_is_one():
    from flexmb.scenario import check
    assert check.valid_name("left_bearing-2") and not check.valid_name("a.b")
    import flexmb.scenario.validate as v
    assert not hasattr(v, "_NAME")             # the body/joint pattern lives in check.NAME only


# --------------------------------------------------------------------------- 4: bounded, printable excerpts

def test_a_model_file_that_is_not_yaml_is_quoted_short(tmp_path):
    other = tmp_path / "passwd"
    other.write_text("".join(f"user{i}:x:{i}:{i}::/home/user{i}:/bin/bash\n" for i in range(40)))
    path = write(tmp_path, ROTOR.replace("rotor: {kind: rigid, mass: 1 kg, inertia: [0.01, 0.02, 0.02]}",
                                         "rotor: {model: passwd}"))
    msg = one(path)
    assert "expected a mapping of body keys" in msg
    assert len(msg) < 400 and "user39" not in msg and f"({len(other.read_text().rstrip())} characters)" in msg


def test_show_value_is_bounded_and_printable():
    from flexmb.description.units import SHOW_LIMIT, show_text, show_value
    assert show_value("a\nb\x00c\u200b") == "'a\\nb\\x00c\\u200b'"
    long = show_value("x" * 5000)
    assert long == "'" + "x" * SHOW_LIMIT + "...' (5000 characters)"
    assert len(show_value(list(range(10 ** 6)))) < SHOW_LIMIT + 10
    assert show_value([1, "2 m", {"a": None}]) == "'[1, 2 m, {a: null}]'"
    assert show_text("k\ney" * 100).endswith("... (400 characters)")


def test_keys_with_control_characters_stay_on_one_line(tmp_path):
    path = write(tmp_path, ROTOR.replace("solver: {", 'solver: {"t_end\\nx\\u0007": 1, '))
    msg = one(path)
    assert "unknown key 't_end\\nx\\x07'" in msg


# --------------------------------------------------------------------------- 5: tags

@pytest.mark.parametrize("tagged, tag", [
    ("!!python/object/apply:os.system ['true']", "!!python/object/apply:os.system"),
    ("!!python/name:os.system", "!!python/name:os.system"),
    ("!!binary aGVsbG8=", "!!binary"),
    ("!!set {a: null}", "!!set"),
    ("!mytag x", "!mytag"),
])
def test_unknown_tags_are_refused_with_their_place(tmp_path, tagged, tag):
    path = write(tmp_path, ROTOR.replace("name: t", f"name: t\ndescription: {tagged}"))
    msg = one(path)
    assert msg.startswith(f"{path}:2:14: unsupported YAML tag '{tag}'"), msg


def test_standard_tags_stay_accepted(tmp_path):
    path = write(tmp_path, ROTOR.replace("name: t", "name: !!str t\ndescription: !!str 12")
                 .replace("output_step: 0.05 s", "output_step: !!float 0.05"))
    sc = load_scenario(path)
    assert sc.description == "12" and sc.solver.output_step == 0.05


# --------------------------------------------------------------------------- 6: sizes

def test_billion_laughs_is_refused_before_it_grows(tmp_path):
    lines = ["lol0: &a0 [x, x, x, x, x, x, x, x, x]"]
    lines += [f"lol{i}: &a{i} [{', '.join([f'*a{i - 1}'] * 9)}]" for i in range(1, 9)]
    path = write(tmp_path, ROTOR + "\n".join(lines) + "\n")
    code, err = child_load(path, timeout=30, memory=1 << 30)
    assert code == 2, err
    assert re.search(r"s\.yaml:\d+:\d+: expected at most 200000 YAML values", err), err


def test_deep_nesting_is_refused(tmp_path):
    path = write(tmp_path, ROTOR + "description: " + "[" * 5000 + "]" * 5000 + "\n")
    code, err = child_load(path)
    assert code == 2 and "nested at most 64 levels" in err, err


def test_large_file_is_refused_by_its_size(tmp_path):
    from flexmb.files.inputs import YAML_LIMIT
    path = tmp_path / "big.yaml"
    path.write_text(ROTOR + "# " + "x" * YAML_LIMIT + "\n")
    msg = one(str(path))
    assert msg == (f"{path}: cannot read scenario file: expected a scenario file of at most 4 MiB, "
                   f"got {(path.stat().st_size / 2 ** 20):.1f} MiB")


def test_a_huge_integer_is_one_line(tmp_path):
    path = write(tmp_path, ROTOR.replace("mass: 1 kg", "mass: " + "9" * 5000))
    assert "expected a number of at most 4300 digits or a string" in one(path)


# --------------------------------------------------------------------------- 7: regular files only

@pytest.mark.skipif(not os.path.exists("/dev/zero"), reason="needs /dev/zero")
def test_dev_zero_as_the_scenario(tmp_path):
    code, err = child_load("/dev/zero", timeout=30)
    assert code == 2 and err.strip() == ("/dev/zero: cannot read scenario file: expected a scenario file "
                                         "(a regular file), got a character device"), err


@pytest.mark.skipif(not os.path.exists("/dev/zero"), reason="needs /dev/zero")
def test_dev_zero_as_a_model_file(tmp_path):
    path = write(tmp_path, ROTOR.replace("rotor: {kind: rigid, mass: 1 kg, inertia: [0.01, 0.02, 0.02]}",
                                         "rotor: {model: /dev/zero}"))
    code, err = child_load(path, timeout=30)
    assert code == 2 and "bodies.rotor.model: cannot read model file '/dev/zero' (/dev/zero): expected a model " \
                         "file (a regular file), got a character device" in err, err


def solid(mesh: str) -> str:
    return f"""\
        name: s
        bodies:
          block:
            kind: flexible
            material: {{youngs_modulus: 2.07e11 Pa, density: 7700 kg/m^3, poisson_ratio: 0.3}}
            shapes:
              fe_solid:
                mesh: {{file: {mesh}}}
                supports: [{{at: [0, 0, 0], radius: 1 mm}}]
                reduction: {{method: free_interface, modes: 2}}
        joints:
          root: {{type: fixed, parent: world, child: block}}
        solver: {{t_end: 0.1 s, output_step: 0.01 s}}
        """


@pytest.mark.skipif(not os.path.exists("/dev/zero"), reason="needs /dev/zero")
def test_dev_zero_as_a_mesh_file(tmp_path):
    (tmp_path / "zero.msh").symlink_to("/dev/zero")
    path = write(tmp_path, solid("zero.msh"))
    code, err = child_load(path, timeout=30)
    assert code == 2 and "expected a readable mesh file, got 'zero.msh' (expected a mesh file (a regular " \
                         "file), got a character device" in err, err


@pytest.mark.skipif(not hasattr(os, "mkfifo"), reason="needs FIFOs")
@pytest.mark.parametrize("where", ["scenario", "model", "mesh"])
def test_a_fifo_is_refused_at_once(tmp_path, where):
    fifo = tmp_path / "pipe.yaml"
    os.mkfifo(fifo)
    if where == "scenario":
        path = str(fifo)
    elif where == "model":
        path = write(tmp_path, ROTOR.replace("rotor: {kind: rigid, mass: 1 kg, inertia: [0.01, 0.02, 0.02]}",
                                             "rotor: {model: pipe.yaml}"))
    else:
        path = write(tmp_path, solid("pipe.yaml"))
    code, err = child_load(path, timeout=30)
    assert code == 2 and "got a FIFO (named pipe)" in err, err


def test_a_directory_is_refused(tmp_path):
    (tmp_path / "models").mkdir()
    path = write(tmp_path, ROTOR.replace("rotor: {kind: rigid, mass: 1 kg, inertia: [0.01, 0.02, 0.02]}",
                                         "rotor: {model: models}"))
    assert "(a regular file), got a directory" in one(path)
    assert "got a directory" in one(str(tmp_path / "models"))


def test_mesh_reader_refuses_a_device_itself():
    """``flexmb.numerics.meshes.read_mesh`` (reached without the loader, e.g. from a built ``SolidMesh``) checks
    the file too: meshio is never handed a device."""
    from flexmb.errors import ModelError
    from flexmb.numerics.meshes import read_mesh
    with pytest.raises(ModelError, match=r"cannot read the mesh file /dev/zero: expected a mesh file \(a regular "
                                         r"file\), got a character device"):
        read_mesh("/dev/zero")


def test_inputs_still_record_every_file(tmp_path):
    (tmp_path / "m.yaml").write_text("kind: rigid\nmass: 1 kg\ninertia: [0.01, 0.02, 0.02]\n")
    path = write(tmp_path, ROTOR.replace("rotor: {kind: rigid, mass: 1 kg, inertia: [0.01, 0.02, 0.02]}",
                                         "rotor: {model: m.yaml}"))
    import hashlib
    sc = load_scenario(path)
    got = dict(sc.inputs)
    assert got[os.path.abspath(path)] == hashlib.sha256(open(path, "rb").read()).hexdigest()
    assert got[str(tmp_path / "m.yaml")] == hashlib.sha256((tmp_path / "m.yaml").read_bytes()).hexdigest()


# --------------------------------------------------------------------------- 2: stiffness and damping signs

BUSH = "forces:\n  k: {{type: bushing, body1: rotor, body2: world, {keys}}}\n"


@pytest.mark.parametrize("keys, key, what", [
    ("stiffness: [800 N/m, -800 N/m, 800 N/m]", "stiffness", "a stiffness matrix whose symmetric part"),
    ("stiffness: '-800 N/m'", "stiffness", "a stiffness matrix whose symmetric part"),
    ("stiffness: [[800, 900, 0], [900, 800, 0], [0, 0, 1]]", "stiffness", "a stiffness matrix"),
    ("stiffness: 1, damping: [1, -0.1, 1]", "damping", "a damping coefficient matrix"),
    ("stiffness: 1, rotational_stiffness: [[1, 2, 0], [2, 1, 0], [0, 0, 1]]", "rotational_stiffness",
     "a rotational stiffness matrix"),
    ("stiffness: 1, rotational_damping: -0.5", "rotational_damping", "a rotational damping coefficient matrix"),
])
def test_negative_bushing_coefficients_are_refused(tmp_path, keys, key, what):
    msg = one(write(tmp_path, ROTOR + BUSH.format(keys=keys)))
    assert f"forces.k.{key}: expected {what}" in msg and "allow_negative: true" in msg, msg


def test_negative_spring_and_speed_table_are_refused(tmp_path):
    src = ROTOR + ("forces:\n  s: {type: spring_damper, body1: rotor, body2: world, at2: [1, 0, 0], stiffness: -5}\n"
                   "  d: {type: spring_damper, body1: rotor, body2: world, at2: [1, 0, 0], stiffness: 5, "
                   "damping: -1}\n"
                   "  t: {type: bushing, body1: rotor, body2: world, stiffness: [1, 1000, 1000],\n"
                   "      table: {speeds: [0, 100], kyz: [0, 2000], kzy: [0, 2000]}}\n"
                   "  c: {type: bushing, body1: rotor, body2: world, stiffness: [1, 1000, 1000],\n"
                   "      table: {speeds: [0, 100], cyy: [1, -1]}}\n")
    lines = problems(write(tmp_path, src))
    assert len(lines) == 4, lines
    assert "forces.s.stiffness: expected a nonnegative stiffness (e.g. '800 N/m'), got '-5'" in lines[0]
    assert "forces.d.damping: expected a nonnegative damping coefficient" in lines[1]
    assert "forces.t.table: expected stiffness coefficients whose symmetric part is positive semidefinite at " \
           "every speed, got eigenvalues [-1.e+03  1.e+00  3.e+03] at 100 rad/s" in lines[2]
    assert "forces.c.table: expected damping coefficients" in lines[3] and "at 100 rad/s" in lines[3]


def test_cross_coupled_bearing_with_a_psd_symmetric_part_stays_valid(tmp_path):
    """k_yz = −k_zy (circulatory) with a PSD diagonal, and a table whose cross terms stay below the
    diagonal: valid, no warning."""
    sc = load_scenario(write(tmp_path, ROTOR + BUSH.format(
        keys="stiffness: [[1e6, 0, 0], [0, 1e6, 5e6], [0, -5e6, 1e6]], damping: [[0, 0, 0], [0, 10, 3], "
             "[0, 3, 10]], table: {speeds: [0, 100], kyz: [0, 5e5], kzy: [0, 5e5]}")))
    assert list(sc.forces) == ["k"] and sc.warnings == ()


def test_allow_negative_accepts_with_a_warning(tmp_path):
    sc = load_scenario(write(tmp_path, ROTOR + BUSH.format(
        keys="stiffness: [800 N/m, -800 N/m, 800 N/m], allow_negative: true")))
    assert sc.forces["k"].params["stiffness"][1, 1] == -800.0
    assert len(sc.warnings) == 1 and re.match(r".*s\.yaml:8:\d+: forces\.k\.stiffness: '\[800 N/m, -800 N/m, "
                                              r"800 N/m\]' \(eigenvalues of its symmetric part \[-800\.  800\.  800\.\]\): not "
                                              r"positive semidefinite, accepted by allow_negative: true",
                                              sc.warnings[0]), sc.warnings
    assert "expected true or false" in one(write(tmp_path, ROTOR + BUSH.format(
        keys="stiffness: 1, allow_negative: yes please")))
    assert "unknown key 'allow_negative'" in one(write(tmp_path, ROTOR + "forces:\n  push: {type: torque, "
                                                 "body: rotor, torque: [0.2, 0, 0], allow_negative: true}\n"))


def test_the_loader_warnings_reach_the_results(tmp_path):
    from flexmb.run.engine import simulate
    path = write(tmp_path, ROTOR.replace("t_end: 0.5 s", "t_end: 0.1 s") + BUSH.format(
        keys="stiffness: [1 N/m, -1 N/m, 1 N/m], allow_negative: true"))
    res = simulate(load_scenario(path))
    assert any("accepted by allow_negative" in w for w in res.warnings), res.warnings


def test_flexmb_check_prints_the_loader_warnings(tmp_path, capsys):
    """``flexmb check`` (plain and --build) says what the loader accepted with a warning, as ``run`` does."""
    from flexmb import cli
    path = write(tmp_path, ROTOR.replace("t_end: 0.5 s", "t_end: 0.1 s") + BUSH.format(
        keys="stiffness: [1 N/m, -1 N/m, 1 N/m], allow_negative: true"))
    for extra in ([], ["--build"]):
        assert cli.main(["check", str(path), *extra]) == 0
        err = capsys.readouterr().err.splitlines()
        assert len(err) == 1 and err[0].startswith("flexmb: warning: ") and "accepted by allow_negative" in err[0], err


# --------------------------------------------------------------------------- 8: magnitudes and singular inertia

@pytest.mark.parametrize("override, key, shown", [
    ("bodies.rotor.mass=1e300", "bodies.rotor.mass", "'1e300' (= 1e+300 kg)"),
    ("bodies.rotor.com=[1 parsec, 0, 0]", "bodies.rotor.com.0", "'1 parsec' (= 3.086e+16 m)"),
    ("solver.t_end=1e9 s", "solver.t_end", "'1e9 s' (= 1e+09 s)"),
])
def test_magnitudes_outside_the_stated_range(tmp_path, override, key, shown):
    from flexmb.description.units import PLAUSIBLE, Kind
    msg = one(write(tmp_path, ROTOR), [override])
    kind = {"mass": Kind.MASS, "com": Kind.LENGTH, "t_end": Kind.TIME}[key.split(".")[2 if "bodies" in key else 1]]
    lo, hi = PLAUSIBLE[kind]
    assert msg.startswith(f"--set {override.split('=')[0]}: ") or msg.startswith("--set ")
    assert f"of magnitude {lo:.0e}" in msg and f"to {hi:.0e}" in msg and f"got {shown}" in msg, msg


def test_a_parsec_in_the_file_names_its_place(tmp_path):
    path = write(tmp_path, ROTOR.replace("mass: 1 kg", "mass: 1 kg, com: [1 parsec, 0, 0]"))
    msg = one(path)
    assert re.match(rf"{re.escape(path)}:3:\d+: bodies\.rotor\.com\.0: expected a length", msg), msg


def test_time_range_is_documented_and_bounds_t_end(tmp_path):
    from flexmb.description.units import PLAUSIBLE, Kind
    assert PLAUSIBLE[Kind.TIME][1] == 1e7
    msg = one(write(tmp_path, ROTOR.replace("t_end: 0.5 s", "t_end: 1e9 s")))
    assert re.match(r".*s\.yaml:6:\d+: solver\.t_end: expected a time", msg), msg


def test_output_step_longer_than_t_end_names_its_place(tmp_path):
    msg = one(write(tmp_path, ROTOR.replace("output_step: 0.05 s", "output_step: 1 s")))
    assert re.match(r".*s\.yaml:6:\d+: solver\.output_step: expected a time step no longer than t_end", msg), msg


@pytest.mark.parametrize("inertia, com, axis, ok", [
    ("[0, 0.02, 0.02]", "[0, 0, 0]", "x", False),
    ("[0, 0, 0]", "[0, 0, 0]", "x", False),
    ("[0, 0.02, 0.02]", "[0, 0.1, 0]", "x", True),       # the offset com gives m r^2 = 0.01 kg m^2
    ("[0, 0.02, 0.02]", "[0, 0, 0]", "y", True),
    ("[0.01, 0.01, 0]", "[0, 0, 0]", "[0, 0, 1]", False),
])
def test_zero_inertia_about_a_free_revolute_axis(tmp_path, inertia, com, axis, ok):
    src = ROTOR.replace("inertia: [0.01, 0.02, 0.02]", f"inertia: {inertia}, com: {com}").replace(
        "axis: x", f"axis: {axis}")
    path = write(tmp_path, src)
    if ok:
        load_scenario(path)
        return
    msg = one(path)
    assert re.match(rf"{re.escape(path)}:3:\d+: bodies\.rotor\.inertia: expected a moment of inertia about the "
                    r"axis \[.*\] of joint 'spin' \(revolute, undriven", msg), msg
    # driven, the rotation is prescribed: valid
    load_scenario(path, ["drivers.spin.speed=10 rad/s"])


def test_zero_inertia_on_a_free_joint(tmp_path):
    src = ROTOR.replace("inertia: [0.01, 0.02, 0.02]", "inertia: [0, 0.02, 0.02]").replace(
        "{type: revolute, axis: x, parent: world, child: rotor}", "{type: free, parent: world, child: rotor}")
    msg = one(write(tmp_path, src))
    assert re.match(r".*s\.yaml:3:\d+: bodies\.rotor\.inertia: expected principal moments all greater than 0 for a "
                    r"body on the free joint 'spin' \(every rotation is free\), got \[0\.   0\.02 0\.02\]", msg), msg


# --------------------------------------------------------------------------- 9: force tables' 'times'

FORCE_TABLE = "forces:\n  push: {{type: force, body: rotor, force: {{table: {{{keys}, values: [[0, 0, 0], [4 N, 0, 0]]}}}}}}\n"


def test_force_tables_take_the_documented_times(tmp_path):
    a = load_scenario(write(tmp_path, ROTOR + FORCE_TABLE.format(keys="times: [0, 1 s]"), "a.yaml"))
    b = load_scenario(write(tmp_path, ROTOR + FORCE_TABLE.format(keys="time: [0, 1 s]"), "b.yaml"))
    for sc in (a, b):
        np.testing.assert_allclose(sc.forces["push"].params["force"](0.5), [2.0, 0.0, 0.0])
    both = one(write(tmp_path, ROTOR + FORCE_TABLE.format(keys="times: [0, 1 s], time: [0, 1 s]")))
    assert "forces.push.force.table: expected 'times' (the sample times; 'time' is an alias), got both" in both
    bad = one(write(tmp_path, ROTOR + FORCE_TABLE.format(keys="times: [1 s, 0]")))
    assert "forces.push.force.table.times: expected strictly increasing times" in bad


def test_shear_coefficient_of_an_euler_bernoulli_beam_is_refused(tmp_path):
    """A key the model would ignore is an error (found by tests/test_loader_properties.py)."""
    path = write(tmp_path, """\
        name: s
        bodies:
          shaft:
            kind: flexible
            material: {youngs_modulus: 2.07e11 Pa, density: 7700 kg/m^3, poisson_ratio: 0.3}
            shapes:
              beam_fe:
                theory: euler_bernoulli
                shear_coefficient: 0.8
                segments: [{length: 1 m, section: {circle: {diameter: 0.02 m}}, elements: 4}]
                supports: [{at: 0 m}]
                reduction: {method: modes, modes: 2}
        joints:
          root: {type: fixed, parent: world, child: shaft}
        solver: {t_end: 0.1 s, output_step: 0.01 s}
        """)
    assert re.match(r".*s\.yaml:9:\d+: bodies\.shaft\.shapes\.beam_fe\.shear_coefficient: only for theory: "
                    r"timoshenko", one(path))


# --------------------------------------------------------------------------- found by the fuzz test

def test_a_nul_character_is_one_line_with_its_place(tmp_path):
    path = tmp_path / "s.yaml"
    path.write_text(ROTOR.replace("name: t", "name: t\x00x"))
    assert one(str(path)) == (f"{path}:1:8: invalid YAML: the character #x0000 is not allowed in YAML text")


@pytest.mark.parametrize("where, text", [
    ("mesh", "mesh: {cube: {size: [1, 1, 1]}}"),
])
def test_an_unknown_alternative_is_reported_not_a_key_error(tmp_path, where, text):
    """``exactly_one`` counts only the alternatives (an unknown key beside none of them was counted as the
    one given, and the code then looked up an alternative that was not there: KeyError)."""
    path = write(tmp_path, solid("x.msh").replace("mesh: {file: x.msh}", text))
    lines = problems(path)
    assert any("unknown key 'cube'" in x for x in lines) and any("expected exactly one of box, cylinder, file, "
                                                                 "got none" in x for x in lines), lines


@pytest.mark.parametrize("keys", ["{speeds: [0, 1]}", "{tabel: {times: [0, 1], values: [1, 2]}}"])
def test_an_unknown_signal_or_shape_alternative(tmp_path, keys):
    src = ROTOR + f"forces:\n  push: {{type: torque, joint: spin, torque: {keys}}}\n"
    lines = problems(write(tmp_path, src))
    assert any("expected exactly one of harmonic, table, got none" in x for x in lines), lines
    body = ROTOR.replace("rotor: {kind: rigid, mass: 1 kg, inertia: [0.01, 0.02, 0.02]}",
                         "rotor: {kind: flexible, geometry: {length: 1 m, section: {circle: {diameter: 2 cm}}}, "
                         "material: {youngs_modulus: 2e11 Pa, density: 7800 kg/m^3}, shapes: {beam_mode: {}}}")
    lines = problems(write(tmp_path, body, "b.yaml"))
    assert any("expected exactly one of beam_modes, beam_fe, fe_solid, got none" in x for x in lines), lines


def test_counts_are_bounded_before_anything_is_allocated(tmp_path):
    """A beam of a billion elements would allocate its nodes while it is validated."""
    path = write(tmp_path, """\
        name: s
        bodies:
          shaft:
            kind: flexible
            material: {youngs_modulus: 2.07e11 Pa, density: 7700 kg/m^3, poisson_ratio: 0.3}
            shapes:
              beam_fe:
                segments: [{length: 1 m, section: {circle: {diameter: 0.02 m}}, elements: 1000000000}]
                supports: [{at: 0 m}]
                reduction: {method: modes, modes: 2}
        joints:
          root: {type: fixed, parent: world, child: shaft}
        solver: {t_end: 0.1 s, output_step: 0.01 s}
        """)
    code, err = child_load(path, timeout=30, memory=2 << 30)
    assert code == 2 and "segments.0.elements: expected an integer >= 1 and at most 100000, got '1000000000'" \
        in err, err
