"""Scenario objects built in Python (independent of the YAML loader) for the physics tests."""
from __future__ import annotations

import numpy as np

from flexmb.description.spec import BeamModes, BodyInitial, BodyKind, BodySpec, Boundary, DriverSpec, FreeJointInitial, Geometry, JointSpec, JointType, Material, RotaryInertia, Scenario, Section, SolverSpec

# The seed paper's shaft (section 8.2): d = 0.020 m, l = 1 m, E = 2.07e11 Pa, rho = 7700 kg/m^3.
SEED_D, SEED_L, SEED_E, SEED_RHO = 0.020, 1.0, 2.07e11, 7700.0
SEED_A = np.pi * SEED_D**2 / 4
SEED_I = np.pi * SEED_D**4 / 64
SEED_M = SEED_RHO * SEED_A * SEED_L


def shaft_body(*, axial=1, bending=2, directions=("y", "z"), rotary="none", boundary="pinned-pinned",
               name="shaft", d=SEED_D, inner=0.0, length=SEED_L):
    section = Section("annulus" if inner else "circle", d, inner)
    return BodySpec(name=name, kind=BodyKind.FLEXIBLE, geometry=Geometry(length, section),
                    material=Material(SEED_E, SEED_RHO),
                    shapes=BeamModes(Boundary(boundary), axial, bending, tuple(directions),
                                     RotaryInertia(rotary)))


def seed_scenario(*, spin=None, base=None, body=None, q0=None, t_end=0.05, output_step=1e-4,
                  rtol=1e-10, atol=None, gravity=None):
    """world -> prismatic y 'base' -> revolute x 'spin' -> shaft. spin/base: DriverSpec params."""
    body = body or shaft_body()
    joints = {"base": JointSpec("base", JointType.PRISMATIC, "world", None, np.array([0.0, 1.0, 0.0])),
              "spin": JointSpec("spin", JointType.REVOLUTE, "base", body.name, np.array([1.0, 0.0, 0.0]))}
    drivers = {}
    if spin is not None:
        kind, params = spin
        drivers["spin"] = DriverSpec("spin", kind, params)
    kind, params = base if base is not None else ("speed", {"speed": 0.0})
    drivers["base"] = DriverSpec("base", kind, params)
    ini = {body.name: BodyInitial(q_f=dict(q0 or {}))}
    return Scenario(name="test", description="", bodies={body.name: body}, joints=joints,
                    drivers=drivers, initial_bodies=ini, initial_joints={},
                    solver=SolverSpec(t_end, output_step, rtol, atol), gravity=gravity)


def free_scenario(body, *, position=(0, 0, 0), rotation=None, v_lin=(0, 0, 0), omega=(0, 0, 0), q0=None,
                  q0_dot=None, t_end=0.05, output_step=1e-3, rtol=1e-10, atol=None, gravity=None):
    joints = {"float": JointSpec("float", JointType.FREE, "world", body.name)}
    ini = {"float": FreeJointInitial(np.array(position, float),
                                     np.eye(3) if rotation is None else np.asarray(rotation, float),
                                     np.array(v_lin, float), np.array(omega, float))}
    return Scenario(name="free", description="", bodies={body.name: body}, joints=joints, drivers={},
                    initial_bodies={body.name: BodyInitial(q_f=dict(q0 or {}), q_f_dot=dict(q0_dot or {}))},
                    initial_joints=ini, solver=SolverSpec(t_end, output_step, rtol, atol), gravity=gravity)


class Sim:
    """A scenario's model, consistent initial state and problem, for tests that call the right-hand
    side directly: ``rhs(t, y)``, ``n_f``, ``flex`` (the first flexible body), ``initial_state()``,
    ``energy(t, y)``, ``momentum(t, y)``."""

    def __init__(self, scenario):
        from flexmb.model.dynamics import make_data
        from flexmb.run.engine import prepare
        from flexmb.model.system import make_problem
        self.model, self.y0, self.consistency = prepare(scenario)
        self.problem = make_problem(self.model, self.y0)
        self.rhs = self.problem.rhs
        self.n_f = self.model.n_f
        self.data = make_data(self.model)
        flex = [b for b in self.model.bodies if b.n_f]
        self.flex = flex[0] if flex else None

    def initial_state(self):
        return self.y0.copy()

    def energy(self, t, y):
        from flexmb.run.measure import total_energy
        return total_energy(self.model, self.data, t, y)

    def momentum(self, t, y):
        from flexmb.run.measure import momentum
        return momentum(self.model, self.data, t, y)


def check_fails_in_one_line(capsys, path, key_path: str, message: str) -> str:
    """``flexmb check path`` exits 2 with one line ``path:line:col: <key_path>: ...`` containing ``message``
    (no traceback); returns the line. ``key_path`` is matched literally."""
    import re

    from flexmb import cli
    code = cli.main(["check", str(path)])
    err = capsys.readouterr().err.strip()
    assert code == 2, err
    lines = err.splitlines()
    assert len(lines) == 1, err
    assert re.search(rf"{re.escape(str(path))}:\d+:\d+: {re.escape(key_path)}", lines[0]), lines[0]
    assert message in lines[0] and "Traceback" not in err
    return lines[0]
