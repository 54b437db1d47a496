"""Conservation laws and the rigid limit against Pinocchio's own rigid-body dynamics."""
import numpy as np
import pinocchio as pin
import pytest
from scipy.integrate import solve_ivp

from builders import SEED_E, SEED_RHO, Sim, free_scenario, shaft_body
from flexmb.run.engine import simulate
from flexmb.description.spec import BodyKind, BodySpec, Geometry, JointSpec, JointType, Material, RigidInertia, Scenario, ScalarJointInitial, Section, SolverSpec


def tube(**kw):
    return shaft_body(name="beam", boundary="free-free", d=0.05, inner=0.04, **kw)


@pytest.mark.parametrize("rotary", ["linear", "consistent"])
def test_free_floating_flexible_body_conserves_momentum_and_energy(rotary):
    """Free flyer + free-free tube, initial spin and elastic deflection, no forces: the linear and
    angular momentum (world) and the energy are constants of the motion, with the paper's S_t and with
    the consistent second-order rotary inertia (its terms in the mass matrix and Q̄_v: free reference
    motion, not only the prescribed linear form)."""
    sc = free_scenario(tube(axial=1, bending=2, rotary=rotary), position=(0.1, -0.2, 0.3),
                       rotation=pin.exp3(np.array([0.2, -0.4, 0.1])), v_lin=(0, 0.5, 0),
                       omega=(300.0, 0.0, 2.0), q0={"y.1": 2e-3, "z.2": 1e-3}, q0_dot={"axial.1": 0.01},
                       t_end=0.02, output_step=2e-4, rtol=1e-11)
    system = Sim(sc)
    res = simulate(sc)
    # rebuild states from the results file content to evaluate the invariants
    n = len(res.time)
    E = np.empty(n)
    P = np.empty((n, 3))
    H = np.empty((n, 3))
    body = res["beam"]
    jq, jv = res.joints["float"].q, res.joints["float"].v
    for k in range(n):
        y = np.concatenate([jq[k], body.q_f[k], jv[k], body.q_f_dot[k]])
        E[k] = system.energy(res.time[k], y)
        P[k], H[k] = system.momentum(res.time[k], y)
    # the elastic motion is real: the deflection changes by a large fraction of itself
    assert np.ptp(body.coordinate("y.1")) > 1e-3
    # rtol = 1e-11 per step over ~10^3 steps: invariants drift < 1e-8 relative; checked at 1e-7
    assert np.ptp(E) < 1e-7 * abs(E).max()
    assert np.ptp(P, axis=0).max() < 1e-7 * np.abs(P).max()
    assert np.ptp(H, axis=0).max() < 1e-7 * np.abs(H).max()


def _cylinder_inertia(m, ro, ri, L):
    """Closed form: hollow cylinder along x, about its centre of mass."""
    Ixx = m * (ro**2 + ri**2) / 2
    Iyy = m * (3 * (ro**2 + ri**2) + L**2) / 12
    return np.diag([Ixx, Iyy, Iyy])


def _chain():
    """world -> hinge (revolute z) -> slide (prismatic, tilted axis) -> wrist (revolute y), with a
    rigid tube on the hinge (from geometry, by quadrature) and an explicit inertia on the wrist."""
    g = Geometry(0.8, Section("annulus", 0.06, 0.03))
    mat = Material(SEED_E, SEED_RHO)
    bodies = {"arm": BodySpec("arm", BodyKind.RIGID, geometry=g, material=mat),
              "tool": BodySpec("tool", BodyKind.RIGID, inertia=RigidInertia(
                  2.5, np.array([0.1, 0.02, -0.03]), np.array([[0.03, 0.001, 0.0], [0.001, 0.05, 0.002],
                                                               [0.0, 0.002, 0.04]])))}
    Rz = pin.exp3(np.array([0.0, 0.0, 0.3]))
    joints = {
        "hinge": JointSpec("hinge", JointType.REVOLUTE, "world", "arm", np.array([0.0, 0.0, 1.0])),
        "slide": JointSpec("slide", JointType.PRISMATIC, "hinge", None, np.array([1.0, 0.0, 0.0]),
                           origin_position=np.array([0.2, 0.0, 0.05]), origin_rotation=Rz),
        "wrist": JointSpec("wrist", JointType.REVOLUTE, "slide", "tool", np.array([0.0, 1.0, 0.0]),
                           origin_position=np.array([0.0, 0.1, 0.0])),
    }
    ini = {"hinge": ScalarJointInitial(0.1, 2.0), "slide": ScalarJointInitial(0.3, -0.5),
           "wrist": ScalarJointInitial(-0.2, 3.0)}
    sc = Scenario(name="chain", description="", bodies=bodies, joints=joints, drivers={},
                  initial_bodies={}, initial_joints=ini, solver=SolverSpec(0.5, 0.01, 1e-11),
                  gravity=np.array([0.0, -3.0, -9.81]))
    # the same model in plain Pinocchio, inertias from closed forms
    m = pin.Model()
    m.gravity = pin.Motion(np.array([0.0, -3.0, -9.81]), np.zeros(3))
    j1 = m.addJoint(0, pin.JointModelRZ(), pin.SE3.Identity(), "hinge")
    ro, ri, L = 0.03, 0.015, 0.8
    marm = SEED_RHO * np.pi * (ro**2 - ri**2) * L
    m.appendBodyToJoint(j1, pin.Inertia(marm, np.array([L / 2, 0, 0]), _cylinder_inertia(marm, ro, ri, L)),
                        pin.SE3.Identity())
    j2 = m.addJoint(j1, pin.JointModelPX(), pin.SE3(Rz, np.array([0.2, 0.0, 0.05])), "slide")
    j3 = m.addJoint(j2, pin.JointModelRY(), pin.SE3(np.eye(3), np.array([0.0, 0.1, 0.0])), "wrist")
    tool = bodies["tool"].inertia
    m.appendBodyToJoint(j3, pin.Inertia(tool.mass, tool.com, tool.inertia), pin.SE3.Identity())
    return sc, m


def test_rigid_chain_accelerations_match_pinocchio_aba():
    """At random states, the engine's accelerations equal pin.aba for the same inertias (closed-form
    cylinder inertia vs the engine's quadrature: exact for polynomials, so round-off)."""
    sc, m = _chain()
    system = Sim(sc)
    d = m.createData()
    rng = np.random.default_rng(9)
    for _ in range(5):
        q = rng.normal(size=3)
        v = rng.normal(size=3) * 3
        y = np.concatenate([q, v])
        a_ours = system.rhs(0.0, y)[3:]
        a_pin = pin.aba(m, d, q, v, np.zeros(3))
        np.testing.assert_allclose(a_ours, a_pin, rtol=1e-10, atol=1e-10 * np.abs(a_pin).max())


def test_rigid_chain_trajectory_matches_pinocchio():
    sc, m = _chain()
    d = m.createData()
    res = simulate(sc)
    y0 = np.array([0.1, 0.3, -0.2, 2.0, -0.5, 3.0])
    ref = solve_ivp(lambda t, y: np.concatenate([y[3:], pin.aba(m, d, y[:3], y[3:], np.zeros(3))]),
                    (0, 0.5), y0, method="DOP853", rtol=1e-11, atol=1e-12, t_eval=res.time)
    ours = np.hstack([np.hstack([res.joints[j].q for j in ("hinge", "slide", "wrist")]),
                      np.hstack([res.joints[j].v for j in ("hinge", "slide", "wrist")])])
    # two independent integrations at rtol 1e-11 over 0.5 s of a smooth motion: agree to ~1e-8
    np.testing.assert_allclose(ours, ref.y.T, rtol=0, atol=1e-7)


@pytest.mark.parametrize("omega", [(0.0, 0.0, 0.0), (5.0, -3.0, 40.0)])
def test_free_rigid_body_from_flexible_geometry_matches_pinocchio(omega):
    """Free flyer with a rigid body built from the shaft geometry (elastic coordinates removed):
    accelerations equal pin.aba, including gravity and gyroscopic terms."""
    body = BodySpec("beam", BodyKind.RIGID, geometry=Geometry(1.0, Section("circle", 0.02)),
                    material=Material(SEED_E, SEED_RHO))
    sc = free_scenario(body, omega=omega, gravity=np.array([0.0, 0.0, -9.81]))
    system = Sim(sc)
    m = pin.Model()
    m.gravity = pin.Motion(np.array([0.0, 0.0, -9.81]), np.zeros(3))
    j = m.addJoint(0, pin.JointModelFreeFlyer(), pin.SE3.Identity(), "float")
    mass = SEED_RHO * np.pi * 0.01**2
    m.appendBodyToJoint(j, pin.Inertia(mass, np.array([0.5, 0, 0]), _cylinder_inertia(mass, 0.01, 0.0, 1.0)),
                        pin.SE3.Identity())
    d = m.createData()
    rng = np.random.default_rng(3)
    for _ in range(3):
        q = pin.randomConfiguration(m, -np.ones(7), np.ones(7))
        v = rng.normal(size=6) * [1, 1, 1, 5, 5, 50]
        a_pin = pin.aba(m, d, q, v, np.zeros(6))
        a_ours = system.rhs(0.0, np.concatenate([q, v]))[7:]
        np.testing.assert_allclose(a_ours, a_pin, rtol=1e-9, atol=1e-9 * np.abs(a_pin).max())
