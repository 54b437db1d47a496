"""Every documented key changes the built model: nothing the loader accepts is silently ignored.

For every registered force element, constraint, driver, joint type and shape set, and each of its keys,
a valid value (``CHANGES`` below) is put into a small scenario and the model is built
(``flexmb.run.engine.prepare``); something observable must then differ from the scenario without that change:
the generalized accelerations and multipliers at a fixed non-trivial state, the mass matrix, the
consistent initial state, each element's wrenches, energy and powers at that state, each driver's motion
and the body points the model uses. The lists iterate over the registries and the declared keys, so a
new key (or type) without a test value here fails ``test_every_key_has_a_test_value``.
"""
from __future__ import annotations

import copy

import numpy as np
import pytest
import yaml

from flexmb.constraints import CONSTRAINTS
from flexmb.drivers import DRIVERS
from flexmb.elements import FORCES
from flexmb.kinematics.pinmodel import JOINT_MODELS
from flexmb.scenario import load_scenario
from flexmb.scenario.check_bodies import BEAM_FE_KEYS, BEAM_MODES_KEYS, FE_SOLID_KEYS
from flexmb.scenario.check_elements import CONSTRAINT_KEYS
from flexmb.scenario.validate import JOINT_KEYS
from flexmb.shapes import SHAPES

T_OBS = 0.37          # s: the time of the observation (inside every driver's ramp)
SAME_RTOL = 1e-9      # two observations closer than this (relative to their size) count as the same model:
                      # the same scenario built twice agrees to round-off (checked below), a changed key by O(1)

RIGID = {
    "a": {"kind": "rigid", "mass": "1 kg", "com": [0.1, 0.05, 0.0], "inertia": [0.01, 0.02, 0.03]},
    "b": {"kind": "rigid", "mass": "2 kg", "com": [0.2, 0.0, 0.05], "inertia": [0.02, 0.03, 0.04]},
    "c": {"kind": "rigid", "mass": "3 kg", "com": [0.0, 0.1, 0.0], "inertia": [0.03, 0.04, 0.05]},
}


def world(**extra) -> dict:
    """Three rigid bodies: a on revolute z from the world, b on revolute y at a point of a, c on a
    prismatic joint from the world; gravity on (so positions matter)."""
    sc = {"name": "p", "bodies": copy.deepcopy(RIGID),
          "joints": {"ja": {"type": "revolute", "axis": "z", "parent": "world", "child": "a"},
                     "jb": {"type": "revolute", "axis": "y", "parent": "a", "at": [0.5, 0, 0], "child": "b"},
                     "jc": {"type": "prismatic", "axis": "x", "parent": "world", "child": "c",
                            "origin": {"position": [0, 1, 0]}}},
          "gravity": [0, 0, -9.81], "solver": {"t_end": 0.5, "output_step": 0.05}}
    sc.update(extra)
    return sc


def observe(tree: dict, tmp_path) -> list:
    from flexmb.model.dynamics import accelerations, integrate_positions, kinematics, make_data, marker_kin
    from flexmb.run.engine import prepare
    path = tmp_path / f"s{len(list(tmp_path.iterdir()))}.yaml"
    path.write_text(yaml.safe_dump(tree, sort_keys=False))
    sc = load_scenario(str(path))
    model, y0, _ = prepare(sc)
    data = make_data(model)
    du = 1e-2 * np.sin(np.arange(model.nu) + 1.0)
    y = integrate_positions(model, y0, du)
    y[model.n_pos:] += 0.1 * np.cos(np.arange(model.nu) + 0.5)
    ud, lam = accelerations(model, data, T_OBS, y)
    obs = [np.asarray(y0), np.asarray(ud), np.asarray(lam), data.M.copy()]
    kinematics(model, data, T_OBS, y)
    for e in model.elements:
        X = [marker_kin(model, data, m, jacobian=False).state() for m in e.markers]
        W = e.obj.wrenches(T_OBS, X)
        obs += [np.concatenate([np.r_[F, Tq] for F, Tq in W]) if W else np.zeros(0),
                np.array([e.obj.potential(X), *e.obj.powers(T_OBS, X, 0.3, 0.7), e.obj.joint_force(T_OBS, 0.3, 0.7)])]
    for mk in model.markers:
        obs += [np.array([mk.body]), np.asarray(mk.point, float)]
    for d, _, _ in model.drivers:
        obs.append(np.array(d.evaluate(T_OBS)))
    return obs


def same(a: list, b: list) -> bool:
    if len(a) != len(b):
        return False
    for x, y in zip(a, b):
        if x.shape != y.shape:
            return False
        scale = max(float(np.max(np.abs(x), initial=0.0)), float(np.max(np.abs(y), initial=0.0)), 1e-300)
        if np.max(np.abs(x - y), initial=0.0) > SAME_RTOL * scale:
            return False
    return True


# --------------------------------------------------------------------------- the cases
# Each case: (base tree, {key: change}), a change being a function tree -> tree (or a value set at the key).

def _force(entry):
    return world(forces={"e": entry})


def _set(path, value, *, drop=()):
    def change(tree):
        tree = copy.deepcopy(tree)
        node = tree
        for k in path[:-1]:
            node = node[k]
        node[path[-1]] = value
        for d in drop:
            node.pop(d, None)
        return tree
    return change


E = ("forces", "e")
FORCE_CASES = {
    "spring_damper": (_force({"type": "spring_damper", "body1": "a", "at1": [0.3, 0, 0], "body2": "world",
                              "at2": [0.3, 0.2, 0.1], "stiffness": 100}), {
        "body1": _set(E + ("body1",), "b"), "at1": _set(E + ("at1",), [0.2, 0.1, 0]),
        "body2": _set(E + ("body2",), "c"), "at2": _set(E + ("at2",), [0.5, 0.5, 0]),
        "stiffness": _set(E + ("stiffness",), 200), "damping": _set(E + ("damping",), 3),
        "free_length": _set(E + ("free_length",), 0.05),
        "allow_negative": "sign"}),
    "bushing": (_force({"type": "bushing", "body1": "a", "at1": [0.3, 0, 0], "body2": "b", "at2": [0.1, 0, 0],
                        "stiffness": [100, 200, 300]}), {
        "body1": _set(E + ("body1",), "c"), "at1": _set(E + ("at1",), [0.2, 0.1, 0]),
        "body2": _set(E + ("body2",), "world"), "at2": _set(E + ("at2",), [0.1, 0.1, 0]),
        "stiffness": _set(E + ("stiffness",), [150, 200, 300]), "damping": _set(E + ("damping",), [1, 2, 3]),
        "table": _set(E + ("table",), {"speeds": [0, 100], "kyy": [1000, 2000]}),
        "axes": _set(E + ("axes",), "body2"),
        "rotational_stiffness": _set(E + ("rotational_stiffness",), 5),
        "rotational_damping": _set(E + ("rotational_damping",), 0.5),
        "allow_negative": "sign"}),
    "force": (_force({"type": "force", "body": "a", "at": [0.3, 0, 0], "force": [1, 0, 0]}), {
        "body": _set(E + ("body",), "b"), "at": _set(E + ("at",), [0.1, 0.1, 0]),
        "force": _set(E + ("force",), [0, 2, 0]), "axes": _set(E + ("axes",), "body")}),
    "torque": (_force({"type": "torque", "body": "a", "torque": [0.3, 0, 0.5]}), {
        "body": _set(E + ("body",), "b"), "at": _set(E + ("at",), [0.1, 0, 0]),
        "joint": lambda t: _set(E + ("torque",), 0.3)(_set(E + ("joint",), "jb", drop=("body",))(t)),
        "torque": _set(E + ("torque",), [0, 0, 0.7]), "axes": _set(E + ("axes",), "body")}),
    "motor": (_force({"type": "motor", "joint": "ja", "stall_torque": 0.5, "no_load_speed": "100 rad/s"}), {
        "joint": _set(E + ("joint",), "jb"), "stall_torque": _set(E + ("stall_torque",), 0.7),
        "no_load_speed": _set(E + ("no_load_speed",), "50 rad/s")}),
}

C = ("constraints", "c")


def _constraint(entry):
    """b on a free joint, held to the world by the constraint (its initial state made consistent)."""
    return {"name": "p", "bodies": {"b": copy.deepcopy(RIGID["b"]), "a": copy.deepcopy(RIGID["a"])},
            "joints": {"jb": {"type": "free", "parent": "world", "child": "b"},
                       "ja": {"type": "free", "parent": "world", "child": "a",
                              "origin": {"position": [0, 0.5, 0]}}},
            "constraints": {"c": entry}, "gravity": [0, 0, -9.81], "solver": {"t_end": 0.5, "output_step": 0.05}}


CONSTRAINT_BASE = _constraint({"type": "revolute", "body1": "b", "at1": [0.3, 0, 0], "body2": "world",
                               "at2": [0.3, 0, 0], "axis": "x"})
CONSTRAINT_CHANGES = {
    "type": _set(C + ("type",), "prismatic"),
    "body1": _set(C + ("body1",), "a"), "at1": _set(C + ("at1",), [0.1, 0.1, 0]),
    "body2": _set(C + ("body2",), "a"), "at2": _set(C + ("at2",), [0.3, 0.1, 0]),
    "axis": _set(C + ("axis",), "y"), "planar": _set(C + ("planar",), "x"),
}

J = ("joints", "jb")
JOINT_CHANGES = {
    "type": _set(J + ("type",), "prismatic"),
    "parent": _set(J + ("parent",), "world", drop=("at",)),
    "at": _set(J + ("at",), [0.4, 0.1, 0]),
    "child": lambda t: _set(("joints", "jc", "child"), "b")(_set(J + ("child",), "c")(t)),
    "axis": _set(J + ("axis",), [0, 1, 1]),
    "origin": _set(J + ("origin",), {"position": [0, 0.1, 0], "rotation": {"axis": "x", "angle": "30 deg"}}),
}
JOINT_TYPE_OF = {"revolute": None, "prismatic": _set(J + ("type",), "prismatic"),
                 "fixed": _set(J + ("type",), "fixed", drop=("axis",)),
                 "free": lambda t: _set(J + ("type",), "free", drop=("axis", "at"))(_set(J + ("parent",), "world")(t))}

D = ("drivers", "ja")
DRIVER_CASES = {
    "speed": ({"speed": {"speed": "10 rad/s"}}, {"speed": {"speed": "12 rad/s"}, "initial": 0.2}),
    "ramp_exp": ({"ramp_exp": {"final_speed": "10 rad/s", "tau": 5}},
                 {"final_speed": "12 rad/s", "tau": 3, "initial": 0.2}),
    "harmonic": ({"harmonic": {"amplitude": 0.1, "frequency": "2 Hz"}},
                 {"amplitude": 0.2, "frequency": "3 Hz", "phase": "30 deg", "offset": 0.1}),
    "spin_up": ({"spin_up": {"final_speed": "10 rad/s", "duration": "1 s"}},
                {"final_speed": "12 rad/s", "duration": "2 s", "initial": 0.2}),
}


def _flexible(shapes, geometry=True) -> dict:
    """A flexible body on an undriven revolute joint about z (a blade: its spin loads it axially), with
    gravity along its axis and across it (an axial load for geometric stiffening, and a bending one)."""
    body = {"kind": "flexible", "material": {"youngs_modulus": 2.07e11, "density": 7700, "poisson_ratio": 0.3},
            "shapes": shapes}
    if geometry:
        body["geometry"] = {"length": 1.0, "section": {"circle": {"diameter": 0.02}}}
    return {"name": "p", "bodies": {"s": body},
            "joints": {"spin": {"type": "revolute", "axis": "z", "parent": "world", "child": "s"}},
            "gravity": [-9.81, 0, -9.81], "solver": {"t_end": 0.5, "output_step": 0.05}}


S = ("bodies", "s", "shapes")
SHAPE_CASES = {
    "beam_modes": (_flexible({"beam_modes": {"boundary": "pinned-pinned", "axial": 1, "bending": 2}}), {
        "boundary": _set(S + ("beam_modes", "boundary"), "clamped-free"),
        "axial": _set(S + ("beam_modes", "axial"), 2), "bending": _set(S + ("beam_modes", "bending"), 3),
        "bending_directions": _set(S + ("beam_modes", "bending_directions"), ["y"]),
        "rotary_inertia": _set(S + ("beam_modes", "rotary_inertia"), "consistent"),
        "geometric_stiffening": _set(S + ("beam_modes", "geometric_stiffening"), True)}),
    "beam_fe": (_flexible({"beam_fe": {
        "segments": [{"length": 1.0, "section": {"circle": {"diameter": 0.02}}, "elements": 6}],
        "supports": [{"at": 0.0, "directions": ["x", "y", "z"]}, {"at": 1.0, "directions": ["y", "z"]}],
        "reduction": {"method": "modes", "modes": 2, "axial": 1}}}, geometry=False), {
        "theory": _set(S + ("beam_fe", "theory"), "euler_bernoulli"),
        "segments": _set(S + ("beam_fe", "segments"),
                         [{"length": 1.0, "section": {"circle": {"diameter": 0.03}}, "elements": 6}]),
        "disks": _set(S + ("beam_fe", "disks"), [{"at": 0.5, "mass": 1.0, "polar_inertia": 0.01,
                                                  "diametral_inertia": 0.006}]),
        "reduction": _set(S + ("beam_fe", "reduction"), {"method": "modes", "modes": 3, "axial": 1}),
        "supports": _set(S + ("beam_fe", "supports"), [{"at": 0.0, "directions": ["x", "y", "z"]},
                                                       {"at": 1.0, "directions": ["z"]}]),
        "shear_coefficient": _set(S + ("beam_fe", "shear_coefficient"), 0.5)}),
    "fe_solid": (_flexible({"fe_solid": {
        "mesh": {"box": {"size": [0.3, 0.04, 0.02], "cells": [3, 1, 1]}}, "element": "linear",
        "supports": [{"at": [0, 0, 0], "radius": 0.03}],
        "reduction": {"method": "modes", "modes": 2}}}, geometry=False), {
        "mesh": _set(S + ("fe_solid", "mesh"), {"box": {"size": [0.4, 0.04, 0.02], "cells": [3, 1, 1]}}),
        "element": _set(S + ("fe_solid", "element"), "quadratic"),
        "supports": _set(S + ("fe_solid", "supports"), [{"at": [0, 0, 0], "radius": 0.03, "directions": ["y"]}]),
        "reduction": _set(S + ("fe_solid", "reduction"), {"method": "modes", "modes": 3}),
        "geometric_stiffening": _set(S + ("fe_solid", "geometric_stiffening"), False)}),   # default: on where held
}
SHAPE_KEYS = {"beam_modes": BEAM_MODES_KEYS, "beam_fe": BEAM_FE_KEYS, "fe_solid": FE_SOLID_KEYS}


def _driver_world(driver: dict) -> dict:
    return world(drivers={"ja": driver})


def _driver_changes(kind):
    base, values = DRIVER_CASES[kind]
    out = {}
    for key, v in values.items():
        if key == "initial":
            out[key] = _set(D + ("initial",), v)
        elif kind == "speed" and isinstance(v, dict):
            out[key] = _set(D, v)
        else:
            out[key] = _set(D + (kind, key), v)
    return _driver_world(base), out


def _cases():
    for t in FORCES:
        base, ch = FORCE_CASES.get(t, (None, {}))
        for k, f in ch.items():
            yield pytest.param(base, f, id=f"force-{t}-{k}")
    for k, f in CONSTRAINT_CHANGES.items():
        yield pytest.param(CONSTRAINT_BASE, f, id=f"constraint-{k}")
    for t in CONSTRAINTS:
        entry = dict(CONSTRAINT_BASE["constraints"]["c"], type=t)
        if not CONSTRAINTS[t].NEEDS_AXIS:
            entry.pop("axis")
        if t != "revolute":
            yield pytest.param(CONSTRAINT_BASE, lambda tr, e=entry: {**tr, "constraints": {"c": e}},
                               id=f"constraint-type-{t}")
    for k, f in JOINT_CHANGES.items():
        yield pytest.param(world(), f, id=f"joint-{k}")
    for t in JOINT_MODELS:
        if JOINT_TYPE_OF.get(str(t)) is not None:
            yield pytest.param(world(), JOINT_TYPE_OF[str(t)], id=f"joint-type-{t}")
    for kind in DRIVERS:
        if kind in DRIVER_CASES:
            base, ch = _driver_changes(kind)
            for k, f in ch.items():
                yield pytest.param(base, f, id=f"driver-{kind}-{k}")
    for s in SHAPES:
        base, ch = SHAPE_CASES.get(s, (None, {}))
        for k, f in ch.items():
            yield pytest.param(base, f, id=f"shapes-{s}-{k}")


def test_every_key_has_a_test_value():
    """A registered type or a declared key without a test value here is a test failure."""
    missing = []
    for t in FORCES:
        keys = set(FORCES[t].FIELDS)
        if t in ("spring_damper", "bushing"):
            keys.add("allow_negative")
        missing += [f"forces.{t}.{k}" for k in keys - set(FORCE_CASES.get(t, (None, {}))[1])]
    missing += [f"constraints.{k}" for k in set(CONSTRAINT_KEYS) - set(CONSTRAINT_CHANGES)]
    missing += [f"joints.{k}" for k in set(JOINT_KEYS) - set(JOINT_CHANGES)]
    missing += [f"joint type {t}" for t in JOINT_MODELS if str(t) not in JOINT_TYPE_OF]
    for kind in DRIVERS:
        cls = DRIVERS[kind]
        keys = set(cls.FIELDS) | ({"initial"} if cls.INITIAL else set())
        missing += [f"drivers.{kind}.{k}" for k in keys - set(DRIVER_CASES.get(kind, ({}, {}))[1])]
    for s in SHAPES:
        keys = set(SHAPE_KEYS.get(s, ("<no key list>",)))
        missing += [f"shapes.{s}.{k}" for k in keys - set(SHAPE_CASES.get(s, (None, {}))[1])]
    assert not missing, f"keys without a test value: {missing}"


def test_the_same_scenario_built_twice_is_the_same(tmp_path):
    base = FORCE_CASES["bushing"][0]
    assert same(observe(base, tmp_path), observe(copy.deepcopy(base), tmp_path))


@pytest.mark.parametrize("base, change", list(_cases()))
def test_each_key_changes_the_model(tmp_path, base, change):
    if change == "sign":
        # allow_negative changes what is accepted: a negative stiffness is refused without it, kept with it
        from flexmb.errors import ScenarioError
        neg = copy.deepcopy(base)
        k = neg["forces"]["e"]["stiffness"]
        neg["forces"]["e"]["stiffness"] = [-x for x in k] if isinstance(k, list) else -k
        with pytest.raises(ScenarioError, match="allow_negative: true"):
            observe(neg, tmp_path)
        neg["forces"]["e"]["allow_negative"] = True
        assert not same(observe(neg, tmp_path), observe(base, tmp_path))
        return
    changed = change(copy.deepcopy(base))
    assert changed != base
    assert not same(observe(base, tmp_path), observe(changed, tmp_path))
