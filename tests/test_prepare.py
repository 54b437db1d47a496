"""One prepare step for every verb (``flexmb.model.prepare.prepare``): the model is built, bound to its initial state
(constraints' equations, force elements' default free lengths) and frozen. ``flexmb modes`` used to build its
own model and never bind the elements: a ``spring_damper`` without ``free_length`` crashed it (TypeError,
exit 1)."""
from __future__ import annotations

import dataclasses
import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import flexmb
from flexmb.analysis.modes import modes

ROOT = Path(__file__).resolve().parents[1]

# A stiff, nearly massless shaft (E = 2.11e16 Pa, density 1 kg/m^3: 9.8e-4 kg) carrying a 10 kg disk at its
# middle, on springs only: a rigid body on springs. Along y two spring_dampers WITHOUT free_length (their
# default free length, the initial distance 0.2 m, leaves them unloaded), along z two bushings (z only); a
# constant force and a body torque as well (no stiffness).
MASS_ON_SPRINGS = """\
name: mass_on_springs
bodies:
  rotor:
    kind: flexible
    material: {youngs_modulus: 2.11e16 Pa, shear_modulus: 8.12e15 Pa, density: 1 kg/m^3}
    shapes:
      beam_fe:
        theory: timoshenko
        segments: [{length: 0.5 m, section: {circle: {diameter: 0.05 m}}, elements: 4}]
        disks: [{at: 0.25 m, mass: 10 kg, polar_inertia: 0.05 kg*m^2, diametral_inertia: 0.03 kg*m^2}]
        reduction: {method: craig_bampton, interfaces: [0 m, 0.5 m], modes: 2}
joints:
  spin: {type: revolute, axis: x, parent: world, child: rotor}
drivers:
  spin: {speed: 0 rpm}
forces:
  left_y:  {type: spring_damper, body1: rotor, at1: [0, 0, 0], body2: world, at2: [0, 0.2 m, 0], stiffness: 1e5 N/m}
  right_y: {type: spring_damper, body1: world, at1: [0.5 m, -0.2 m, 0], body2: rotor, at2: [0.5 m, 0, 0],
            stiffness: 1e5 N/m, damping: 0 N*s/m}
  left_z:  {type: bushing, body1: rotor, at1: [0, 0, 0], body2: world, at2: [0, 0, 0], stiffness: [0, 0, 4e5 N/m]}
  right_z: {type: bushing, body1: rotor, at1: [0.5 m, 0, 0], body2: world, at2: [0.5 m, 0, 0],
            stiffness: [0, 0, 4e5 N/m]}
  weight:  {type: force, body: rotor, at: [0.25 m, 0, 0], force: [0, 0, -98.1 N]}
  twist:   {type: torque, body: rotor, at: [0.25 m, 0, 0], torque: [0, 1 N*m, 0]}
modes: {speeds: "0", frame: inertial}
solver: {t_end: 0.01 s, output_step: 1e-3 s}
"""


def _closed_form():
    """Rigid-body frequencies (rad/s) of the disk and shaft on the springs: translation sqrt(2k/m) and tilt
    sqrt(2k a^2 / J) per direction (a = 0.25 m: springs at the ends, the centre of mass in the middle), m the disk
    and the shaft, J the disk's diametral inertia plus the shaft's about its middle (rho A L^3/12 + rho I L)."""
    rho, d, L = 1.0, 0.05, 0.5
    A, I = np.pi * d ** 2 / 4, np.pi * d ** 4 / 64
    m = 10.0 + rho * A * L
    J = 0.03 + rho * A * L ** 3 / 12 + rho * I * L
    out = []
    for k in (1e5, 4e5):
        out += [np.sqrt(2 * k / m), np.sqrt(2 * k * 0.25 ** 2 / J)]
    return np.sort(out)


def _write(tmp_path, text=MASS_ON_SPRINGS, name="springs.yaml"):
    p = tmp_path / name
    p.write_text(text)
    return p


def test_modes_with_default_free_length_gives_the_closed_form(tmp_path):
    """modes (the API and the CLI, exit 0) on springs without free_length, bushings, a force and a torque: the four
    rigid-body frequencies are the closed form's. The shaft's own flexibility (48EI/L^3 = 2.5e12 N/m against the
    springs' 2e5-8e5 N/m) moves them by k/k_shaft < 1e-6, relative: the tolerance. A wrong default free length
    (an initially loaded spring) would show: the tension T0 adds T0/0.2 m of lateral (z) stiffness."""
    p = _write(tmp_path)
    camp = modes(flexmb.load(p))
    f = camp.frequencies[0]
    np.testing.assert_allclose(f[:4], _closed_form(), rtol=1e-6)
    assert f[4] > 1e3 * f[3]                    # the shaft's bending: far above (not a rigid-body frequency)
    r = subprocess.run([sys.executable, "-m", "flexmb", "modes", str(p), "--json"], capture_output=True, text=True,
                       cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    np.testing.assert_allclose(json.loads(r.stdout)["frequencies_rad_s"][0][:4], _closed_form(), rtol=1e-6)


def test_modes_of_a_spinning_rotor_on_a_spring_without_free_length(tmp_path):
    """The same springs under a spinning rotor (orthotropic supports: the non-rotating formulation): without
    gyroscopic coupling of the translations (the disk in the middle) the translation frequencies stay sqrt(2k/m)
    at every speed (1e-6, as above); the unbalance response and the Campbell rows run on the bound model."""
    p = _write(tmp_path)
    sc = flexmb.load(p, overrides={"drivers.spin.speed": "3000 rpm"})
    camp = modes(sc, np.array([0.0, 1000.0, 3000.0]) * 2 * np.pi / 60, "inertial")
    rho, d, L = 1.0, 0.05, 0.5
    m = 10.0 + rho * np.pi * d ** 2 / 4 * L
    for row in camp.frequencies:
        for k in (1e5, 4e5):
            assert np.min(np.abs(row - np.sqrt(2 * k / m))) <= 1e-6 * np.sqrt(2 * k / m)
    from flexmb.analysis.modes import unbalance_response
    resp = unbalance_response(sc, np.array([100.0, 200.0]), {"disk": ("rotor", [0.25, 0.0, 0.0])})
    assert np.all(np.isfinite(resp.points["disk"]))


@pytest.mark.parametrize("force", [
    "{type: motor, joint: spin, stall_torque: 1 N*m, no_load_speed: 100 rad/s}",
    "{type: torque, joint: spin, torque: 1 N*m}"])
def test_modes_refuses_joint_elements_in_one_line(tmp_path, force):
    """The joint elements (motor, joint torque) need an undriven joint, which modes cannot linearise: exit 2 with
    one line naming the undriven joint, not a traceback."""
    text = MASS_ON_SPRINGS.replace("drivers:\n  spin: {speed: 0 rpm}\n", "").replace(
        "forces:\n", f"forces:\n  drive: {force}\n")
    p = _write(tmp_path, text)
    r = subprocess.run([sys.executable, "-m", "flexmb", "modes", str(p)], capture_output=True, text=True,
                       cwd=tmp_path)
    assert r.returncode == 2, r.stderr
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and "undriven joints: spin" in lines[0] and "Traceback" not in r.stderr


def test_prepared_model_is_frozen(tmp_path):
    """After prepare: re-assigning a model attribute, changing its arrays or tables, binding an element or a
    constraint again, or binding the model's constraints again raise."""
    from flexmb.model.dynamics import kinematics, make_data, marker_kin
    from flexmb.errors import ModelNotPrepared
    from flexmb.model.build import bind_constraints
    from flexmb.model.prepare import prepare
    model, y0, _ = prepare(flexmb.load(_write(tmp_path)))
    assert model.bound
    with pytest.raises(dataclasses.FrozenInstanceError):
        model.n_f = 3
    with pytest.raises(dataclasses.FrozenInstanceError):
        model.bodies[0].qf = slice(0, 1)
    with pytest.raises(ValueError, match="read-only"):
        model.T[0, 0] = 1.0
    with pytest.raises(ValueError, match="read-only"):
        model.markers[0].point[0] = 1.0
    with pytest.raises(ModelNotPrepared, match="frozen"):
        model.joints["other"] = model.joints["spin"]
    data = make_data(model)
    kinematics(model, data, 0.0, y0)
    e = model.elements[0]
    X = [marker_kin(model, data, m, jacobian=False).state() for m in e.markers]
    with pytest.raises(ModelNotPrepared, match="forces.left_y .*bound a second time"):
        e.obj.bind(X)
    assert e.obj.l0 == pytest.approx(0.2, rel=1e-15)          # the initial distance, bound once
    closed, _, _ = prepare(flexmb.load(ROOT / "scenarios" / "arm_link_closed.yaml"))
    c = closed.constraints[0]
    with pytest.raises(ModelNotPrepared, match="bound a second time"):
        c.obj.bind(np.eye(3), np.eye(3))
    with pytest.raises(ModelNotPrepared, match="frozen"):
        bind_constraints(closed, {})


def test_unbound_parts_raise_a_clear_internal_error(tmp_path):
    """A model from build_model alone is unbound: a spring without free_length used there, or a constraint,
    raises ModelNotPrepared naming the element and what it lacks (not a TypeError from None arithmetic)."""
    from flexmb.model.dynamics import kinematics, make_data, marker_kin
    from flexmb.errors import ModelNotPrepared
    from flexmb.model.initial import raw_initial_state
    from flexmb.model.build import build_model
    model = build_model(flexmb.load(_write(tmp_path)))
    assert not model.bound
    data = make_data(model)
    y = np.zeros(model.n_state)
    kinematics(model, data, 0.0, y)
    e = model.elements[0]
    X = [marker_kin(model, data, m, jacobian=False).state() for m in e.markers]
    for use in (lambda: e.obj.wrenches(0.0, X), lambda: e.obj.potential(X), lambda: e.obj.linearization(0.0, X)):
        with pytest.raises(ModelNotPrepared, match="forces.left_y .*spring_damper.*used before its model was "
                                                   "prepared.*default free length"):
            use()
    closed = build_model(flexmb.load(ROOT / "scenarios" / "arm_link_closed.yaml"))
    c = closed.constraints[0]
    kin = make_data(closed)
    kinematics(closed, kin, 0.0, raw_initial_state(closed))
    s = marker_kin(closed, kin, c.m1, jacobian=False)
    with pytest.raises(ModelNotPrepared, match=f"constraints.{c.obj.name}: used before its model was prepared"):
        c.obj.evaluate(s, s)
