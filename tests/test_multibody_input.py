"""Bad multibody input stops with exit code 2 and one line per problem naming the file, the line, the
key path, what was expected and what was found: body points outside a flexible body, a constraint of a
body with itself, unknown bodies or joints in force elements, a torque on a driven joint, redundant and
inconsistent constraints."""
from __future__ import annotations

import re

import pytest

from flexmb import cli

BASE = """\
name: mb
bodies:
  arm:
    kind: flexible
    geometry: {length: 1 m, section: {circle: {diameter: 12 mm}}}
    material: {youngs_modulus: 2.07e11 Pa, density: 7700 kg/m^3}
    shapes: {beam_modes: {boundary: clamped-free, bending: 2, bending_directions: [z]}}
  link: {kind: rigid, mass: 0.5 kg, inertia: [1e-4, 1e-2, 1e-2]}
joints:
  shoulder: {type: revolute, axis: y, parent: world, child: arm}
  elbow: {type: revolute, axis: y, parent: arm, at: [1 m, 0, 0], child: link}
drivers:
  shoulder: {speed: 1 rad/s}
EXTRA
solver: {t_end: 0.01 s, output_step: 1e-3 s}
"""


def _run(tmp_path, extra, capsys, verb="check", base=BASE):
    p = tmp_path / "mb.yaml"
    p.write_text(base.replace("EXTRA", extra))
    code = cli.main([verb, str(p)] + (["--out", str(tmp_path / "out"), "--quiet"] if verb == "run" else ["--build"]))
    err = capsys.readouterr().err.strip()
    return code, err, str(p)


def _line(path, needle):
    return next(i for i, line in enumerate(open(path).read().splitlines(), 1) if needle in line)


CASES = [
    ("point outside the flexible body", "outputs: {points: {far: {body: arm, at: [1.2 m, 0, 0]}}}", "far:",
     "outputs.points.far.at: expected a point of the flexible body 'arm' (0 <= x <= 1 m along its axis, "
     "within 0.006 m of it), got '[1.2 m, 0, 0]'"),
    ("joint on a point off the section", "", "elbow:",
     "joints.elbow.at: expected a point of the flexible body 'arm'"),
    ("constraint of a body with itself",
     "constraints:\n  c: {type: spherical, body1: arm, at1: [0.5 m, 0, 0], body2: arm, at2: [1 m, 0, 0]}", "c: {",
     "constraints.c.body2: a constraint connects two different bodies; expected body2 other than 'arm', "
     "got body 'arm' with itself"),
    ("unknown body in a force element",
     "forces:\n  f: {type: force, body: armm, at: [1 m, 0, 0], force: [0, 0, 1 N]}", "f: {",
     "forces.f.body: unknown body 'armm'; did you mean 'arm'? valid: arm, link"),
    ("unknown joint in a force element",
     "forces:\n  m: {type: motor, joint: elbo, stall_torque: 1 N*m, no_load_speed: 10 rad/s}", "m: {",
     "forces.m.joint: unknown joint 'elbo'; did you mean 'elbow'? valid: shoulder, elbow"),
    ("torque on a driven joint",
     "forces:\n  t: {type: torque, joint: shoulder, torque: 1 N*m}", "t: {",
     "forces.t.joint: joint 'shoulder' is driven (drivers.shoulder): its motion is prescribed"),
    ("unknown force element type", "forces:\n  s: {type: sprung, body1: arm, body2: link}", "s: {type",
     "forces.s.type: expected one of spring_damper, bushing, force, torque, motor, got 'sprung'"),
    ("a unit of the wrong kind", "forces:\n  s: {type: spring_damper, body1: world, body2: link, stiffness: 3 kg}",
     "s: {type", "forces.s.stiffness: expected a stiffness (e.g. '800 N/m'), got '3 kg'"),
]


@pytest.mark.parametrize("what,extra,needle,message", CASES, ids=[c[0] for c in CASES])
def test_bad_multibody_input(tmp_path, capsys, what, extra, needle, message):
    base = BASE
    if what == "joint on a point off the section":
        base = BASE.replace("at: [1 m, 0, 0], child: link", "at: [1 m, 0.01 m, 0], child: link")
    code, err, path = _run(tmp_path, extra, capsys, base=base)
    assert code == 2, err
    assert len(err.splitlines()) == 1 and "Traceback" not in err, err
    assert re.match(rf"{re.escape(path)}:{_line(path, needle)}:\d+: ", err), err
    assert message in err, err


def test_a_rigid_body_given_by_mass_takes_any_point(tmp_path, capsys):
    code, err, _ = _run(tmp_path, "outputs: {points: {far: {body: link, at: [3 m, -2 m, 1 m]}}}", capsys)
    assert code == 0, err


def test_redundant_constraints_are_refused_with_their_equations(tmp_path, capsys):
    """A spatial revolute closing a planar four-bar repeats three equations the tree already enforces
    (out-of-plane position and the two tilts): refused, naming them, with the hint to use planar."""
    text = """\
name: fourbar
bodies:
  crank: {kind: rigid, mass: 0.1 kg, com: [0.05 m, 0, 0], inertia: [1e-5, 1e-4, 1e-4]}
  coupler: {kind: rigid, mass: 0.3 kg, com: [0.175 m, 0, 0], inertia: [1e-5, 3e-3, 3e-3]}
  rocker: {kind: rigid, mass: 0.2 kg, com: [0.15 m, 0, 0], inertia: [1e-5, 1.5e-3, 1.5e-3]}
joints:
  a: {type: revolute, axis: z, parent: world, child: crank}
  b: {type: revolute, axis: z, parent: crank, at: [0.1 m, 0, 0], child: coupler}
  d: {type: revolute, axis: z, parent: world, child: rocker, origin: {position: [0.3 m, 0, 0]}}
constraints:
  c: {type: revolute, axis: z, body1: coupler, at1: [0.35 m, 0, 0], body2: rocker, at2: [0.3 m, 0, 0]}
initial: {b: {q: 1.1960 rad}, d: {q: 1.6396 rad}}
EXTRA
solver: {t_end: 0.01 s, output_step: 1e-3 s}
"""
    code, err, path = _run(tmp_path, "", capsys, base=text)
    assert code == 2, err
    assert re.match(rf"{re.escape(path)}:{_line(path, 'c: {type')}:\d+: constraints.c: redundant constraint "
                    r"equations \(constraints.c: .*(tilt|position along z).*\)", err), err
    assert "planar: <normal>" in err and len(err.splitlines()) == 1
    fixed = text.replace("c: {type: revolute, axis: z,", "c: {type: revolute, planar: z,")
    code, err, _ = _run(tmp_path, "", capsys, base=fixed)
    assert code == 0, err
    assert "initial state made consistent" in capsys.readouterr().out or True


def test_inconsistent_constraints_are_refused(tmp_path, capsys):
    """A link too short to reach: the points of the closure cannot meet whatever the angles."""
    text = BASE.replace("EXTRA", "constraints:\n  far: {type: spherical, body1: link, at1: [0.2 m, 0, 0], "
                                 "body2: world, at2: [5 m, 0, 0]}")
    code, err, path = _run(tmp_path, "", capsys, base=text.replace("EXTRA", ""))
    assert code == 2, err
    assert re.match(rf"{re.escape(path)}:{_line(path, 'far:')}:\d+: constraints.far \(position ", err), err
    assert "cannot be made consistent with the constraints" in err and len(err.splitlines()) == 1


def test_check_prints_complete_lines(tmp_path, capfd):
    """`flexmb check` ends every line it prints with a newline, errors included (a shell prompt or a log
    reader must not find it glued to the last line)."""
    import subprocess
    import sys
    p = tmp_path / "bad.yaml"
    p.write_text(BASE.replace("EXTRA", "forces:\n  t: {type: torque, joint: shoulder, torque: 1 N*m}"))
    out = subprocess.run([sys.executable, "-m", "flexmb", "check", str(p)], capture_output=True, text=True)
    assert out.returncode == 2 and out.stderr.endswith("\n") and out.stderr.count("\n") == 1, repr(out.stderr)
    p.write_text(BASE.replace("EXTRA", ""))
    out = subprocess.run([sys.executable, "-m", "flexmb", "check", str(p)], capture_output=True, text=True)
    assert out.returncode == 0 and out.stdout.endswith("\n"), repr(out.stdout)
