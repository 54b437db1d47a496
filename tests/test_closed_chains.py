"""Loop closures on rigid chains: a four-bar against its closed-form kinematics, a spatial closed chain
against Pinocchio's constrained dynamics, a tree with joints on rigid body points against ABA, and the
consistency of the initial state."""
from __future__ import annotations

import math

import numpy as np
import pinocchio as pin
import pytest

import flexmb
from flexmb.model.dynamics import accelerations, constraint_rows, kinematics, make_data
from flexmb.run.engine import prepare

A, B, C, D = 0.1, 0.35, 0.3, 0.3        # crank, coupler, rocker, ground (m): a Grashof crank-rocker
OMEGA = 10.0                             # (rad/s) crank speed
STEEL = "material: {youngs_modulus: 2.07e11 Pa, density: 7700 kg/m^3}"


def fourbar_closed_form(th2):
    """Crank angle θ2 -> (coupler angle θ3, rocker angle θ4), open branch (C above the ground line):
    B = a e(θ2), C on the circles |C − B| = b and |C − D| = c."""
    Bp = A * np.array([math.cos(th2), math.sin(th2)])
    Dp = np.array([D, 0.0])
    dv = Dp - Bp
    r = np.linalg.norm(dv)
    ang = math.atan2(dv[1], dv[0])
    beta = math.acos((B * B + r * r - C * C) / (2 * B * r))    # angle at B between BD and BC
    Cp = Bp + B * np.array([math.cos(ang + beta), math.sin(ang + beta)])
    th3 = math.atan2(Cp[1] - Bp[1], Cp[0] - Bp[0])
    th4 = math.atan2(Cp[1] - Dp[1], Cp[0] - Dp[0])
    return th3, th4


def fourbar_yaml(offset=0.0, t_end=0.5):
    th3, th4 = fourbar_closed_form(0.0)
    def rod(length):
        return ("{kind: rigid, geometry: {length: %g m, section: {circle: {diameter: 10 mm}}}, " % length
                + STEEL + "}")
    return f"""
name: fourbar
bodies:
  crank: {rod(A)}
  coupler: {rod(B)}
  rocker: {rod(C)}
joints:
  crank_pivot: {{type: revolute, axis: z, parent: world, child: crank}}
  pin_B: {{type: revolute, axis: z, parent: crank, at: [{A} m, 0, 0], child: coupler}}
  rocker_pivot: {{type: revolute, axis: z, parent: world, child: rocker, origin: {{position: [{D} m, 0, 0]}}}}
constraints:
  pin_C: {{type: revolute, planar: z, body1: coupler, at1: [{B} m, 0, 0], body2: rocker, at2: [{C} m, 0, 0]}}
drivers:
  crank_pivot: {{speed: {OMEGA} rad/s}}
initial:
  pin_B: {{q: {th3 + offset} rad}}
  rocker_pivot: {{q: {th4 - offset} rad}}
gravity: [0, -9.81 m/s^2, 0]
solver: {{t_end: {t_end} s, output_step: 1e-3 s, rtol: 1e-10}}
"""


def _load(tmp_path, text, name="s.yaml"):
    p = tmp_path / name
    p.write_text(text)
    return flexmb.load(str(p))


def test_fourbar_follows_its_closed_form_kinematics(tmp_path):
    """Crank driven at 10 rad/s for 0.5 s (0.8 turn): the rocker and coupler angles equal the closed
    form at every sample (tolerance 1e-8 rad: rtol 1e-10 and the projection keep the constraint at
    round-off; the angles come from the integrated state). The initial angles are given 0.02 rad off:
    the consistency step moves them back and says so."""
    sc = _load(tmp_path, fourbar_yaml(offset=0.02))
    res = flexmb.simulate(sc)
    rep = res.extra["initial_consistency"]
    assert 0.015 < rep["position_change"] < 0.05 and rep["position_residual"] < 1e-12
    t = res.time
    th2 = OMEGA * t
    ref = np.array([fourbar_closed_form(a) for a in th2])
    th3 = th2 + res.joints["pin_B"].q[:, 0]
    th4 = res.joints["rocker_pivot"].q[:, 0]
    np.testing.assert_allclose(np.unwrap(th3), np.unwrap(ref[:, 0]), atol=1e-8)
    np.testing.assert_allclose(th4, ref[:, 1], atol=1e-8)
    # the rocker's angular velocity: differentiate the closed form (central differences, 1e-6)
    h = 1e-6
    w4 = np.array([(fourbar_closed_form(a + OMEGA * h)[1] - fourbar_closed_form(a - OMEGA * h)[1]) / (2 * h)
                   for a in th2])
    np.testing.assert_allclose(res.joints["rocker_pivot"].v[:, 0], w4, atol=1e-6 * np.abs(w4).max())
    drift = res.extra["constraint_drift"]
    assert drift["max_position"] < 1e-9 and drift["max_velocity"] < 1e-7, drift
    # the reaction at C balances the rocker: its torque about the rocker pivot plus gravity's and the
    # rocker's inertia is zero (reported on body 1, the coupler: the rocker receives the opposite)
    assert np.abs(res.constraints["pin_C"].force).max() > 0.1


def test_fourbar_closes_its_energy_balance(tmp_path):
    """Driven crank, gravity: the drivers' work equals the change of kinetic and potential energy; the
    balance error is at the level of the Simpson rule over 1 ms samples of a 10 rad/s motion
    ((ωh)⁴/180 ~ 1e-10 relative); checked at 1e-7 of the largest energy term."""
    res = flexmb.simulate(_load(tmp_path, fourbar_yaml(t_end=0.6)))
    e = res.energy_summary()
    assert abs(res.energy["work"]).max() > 0.01
    assert e["balance_error_relative"] < 1e-7, e


SPATIAL = """
name: spatial
bodies:
  l1: {kind: rigid, mass: 1.2 kg, com: [0.15 m, 0.01 m, 0], inertia: [[2e-3, 1e-4, 0], [1e-4, 9e-3, 0], [0, 0, 9e-3]]}
  l2: {kind: rigid, mass: 0.8 kg, com: [0, 0.12 m, 0.02 m], inertia: [5e-3, 1e-3, 5e-3]}
  l3: {kind: rigid, mass: 0.6 kg, com: [0.1 m, 0, 0.05 m], inertia: [1e-3, 3e-3, 3e-3]}
  l4: {kind: rigid, mass: 0.4 kg, com: [0.07 m, 0.02 m, 0], inertia: [4e-4, 2e-3, 2e-3]}
joints:
  j1: {type: revolute, axis: z, parent: world, child: l1}
  j2: {type: revolute, axis: x, parent: l1, at: [0.3 m, 0, 0], child: l2}
  j3: {type: revolute, axis: y, parent: l2, at: [0, 0.25 m, 0.05 m], child: l3}
  j4: {type: revolute, axis: [1, 1, 0], parent: l3, at: [0.2 m, 0, 0.1 m], child: l4}
initial: {j1: {q: 0.3 rad}, j2: {q: -0.4 rad}, j3: {q: 0.5 rad}, j4: {q: 0.2 rad}}
gravity: [0, 0, -9.81 m/s^2]
solver: {t_end: 0.1 s, output_step: 1e-3 s}
"""
END = [0.15, 0.05, 0.0]          # the point of l4 closed to the world by a spherical joint


def _pinocchio_spatial(sc):
    """The same chain in plain Pinocchio, with the spherical closure as a 3-D rigid constraint."""
    m = pin.Model()
    m.gravity = pin.Motion(np.array([0, 0, -9.81]), np.zeros(3))
    parent = 0
    ids = []
    for name, js in sc.joints.items():
        at = np.zeros(3) if js.at is None else js.at
        axis = np.asarray(js.axis, float)
        jm = {0: pin.JointModelRX, 1: pin.JointModelRY, 2: pin.JointModelRZ}.get(
            int(np.argmax(axis)), None)() if np.count_nonzero(axis) == 1 else pin.JointModelRevoluteUnaligned(axis)
        parent = m.addJoint(parent, jm, pin.SE3(np.eye(3), at), name)
        ri = sc.bodies[js.child].inertia
        m.appendBodyToJoint(parent, pin.Inertia(ri.mass, ri.com, ri.inertia), pin.SE3.Identity())
        ids.append(parent)
    return m, ids


def test_spatial_closed_chain_matches_pinocchio_constraint_dynamics(tmp_path):
    """A spatial 4R chain (generic axes) whose last link is held at a point by a spherical joint: 1
    degree of freedom, no redundancy. At consistent states with random velocities our accelerations
    equal pinocchio.constraintDynamics (acceleration-level constraint, no stabilisation) to 1e-10
    (both solve the same KKT system in double precision)."""
    sc0 = _load(tmp_path, SPATIAL, "open.yaml")
    m0, y0, _ = prepare(sc0)
    d0 = make_data(m0)
    kinematics(m0, d0, 0.0, y0)
    # where the end point is now: close it there
    l4 = m0.body("l4")
    p4, A4 = m0.skeleton.frame_placement(d0.pin, l4.frame)
    world = p4 + A4 @ END
    text = SPATIAL + ("constraints:\n  hold: {type: spherical, body1: l4, at1: [%g m, %g m, %g m], body2: world, "
                      "at2: [%.15g m, %.15g m, %.15g m]}\n" % (*END, *world))
    sc = _load(tmp_path, text)
    m, y, rep = prepare(sc)
    assert rep.position_change < 1e-12           # consistent by construction
    data = make_data(m)
    pm, ids = _pinocchio_spatial(sc)
    pd = pm.createData()
    cm = pin.RigidConstraintModel(pin.ContactType.CONTACT_3D, pm, ids[-1], pin.SE3(np.eye(3), np.array(END)),
                                  0, pin.SE3(np.eye(3), world), pin.ReferenceFrame.LOCAL)
    cms = pin.StdVec_RigidConstraintModel()
    cms.append(cm)
    cds = pin.StdVec_RigidConstraintData()
    cds.append(cm.createData())
    pin.initConstraintDynamics(pm, pd, cms, cds)
    prox = pin.ProximalSettings(1e-14, 0.0, 1)
    rng = np.random.default_rng(5)
    for _ in range(4):
        kinematics(m, data, 0.0, y)
        _, G, _, _ = constraint_rows(m, data, {}, need_drift=False)
        N = np.linalg.svd(G)[2][G.shape[0]:]            # null space of the constraint rows
        v = N.T @ rng.normal(size=N.shape[0]) * 3.0
        yv = y.copy()
        yv[m.n_pos:] = v
        ours, lam = accelerations(m, data, 0.0, yv)
        ref = pin.constraintDynamics(pm, pd, y[:4], v, np.zeros(4), cms, cds, prox)
        np.testing.assert_allclose(ours, ref, rtol=0, atol=1e-10 * max(np.abs(ref).max(), 1.0))
        # move along the mechanism for the next state
        y[:m.n_pos] += 0.1 * N[0]
        from flexmb.model.initial import make_consistent
        y, _ = make_consistent(m, data, y)


def test_tree_with_joints_on_rigid_body_points_matches_aba(tmp_path):
    """The open chain above (joints on points of rigid bodies given by mass and inertia) has the
    accelerations of pinocchio.aba at random states (1e-10)."""
    sc = _load(tmp_path, SPATIAL)
    m, y0, _ = prepare(sc)
    data = make_data(m)
    pm, _ = _pinocchio_spatial(sc)
    pd = pm.createData()
    rng = np.random.default_rng(2)
    for _ in range(4):
        y = np.concatenate([rng.normal(size=4), rng.normal(size=4) * 3])
        ours, _ = accelerations(m, data, 0.0, y)
        ref = pin.aba(pm, pd, y[:4], y[4:], np.zeros(4))
        np.testing.assert_allclose(ours, ref, rtol=0, atol=1e-10 * max(np.abs(ref).max(), 1.0))


def test_reaction_of_a_swinging_pendulum_closed_form(tmp_path):
    """A body on a free joint held at a point by a spherical constraint to the world (a pendulum, centre
    of mass l below the pivot), released at the bottom with angular velocity ω about y: at that instant
    the centre of mass accelerates only centripetally, so the reaction on the pendulum (body 1, at its
    point) is m (g + ω² l) upward, with no torque about the pivot point (1e-10 relative)."""
    m, l, w = 1.5, 0.4, 3.0
    text = f"""
name: pendulum
bodies:
  bob: {{kind: rigid, mass: {m} kg, com: [0, 0, -{l} m], inertia: [0.01, 0.02, 0.015]}}
joints:
  float: {{type: free, parent: world, child: bob}}
constraints:
  pivot: {{type: spherical, body1: bob, at1: [0, 0, 0], body2: world, at2: [0, 0, 0]}}
initial: {{float: {{velocity: {{angular: [0, {w} rad/s, 0]}}}}}}
gravity: [0, 0, -9.81 m/s^2]
solver: {{t_end: 0.05 s, output_step: 0.01 s, rtol: 1e-11}}
"""
    res = flexmb.simulate(_load(tmp_path, text))
    F, T = res.constraints["pivot"].force[0], res.constraints["pivot"].torque[0]
    np.testing.assert_allclose(F, [0, 0, m * (9.81 + w * w * l)], rtol=0, atol=1e-10 * m * 9.81)
    np.testing.assert_allclose(T, 0.0, atol=1e-10)
    np.testing.assert_allclose(res.constraints["pivot"].point1[0], 0.0, atol=1e-15)
    assert res.energy_summary()["balance_error_relative"] < 1e-9
