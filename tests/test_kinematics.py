"""Drivers (closed-form q, v, a) and the Pinocchio skeleton (frames of revolute, prismatic, fixed and
free joints with origins)."""
import numpy as np
import pinocchio as pin
import pytest
from scipy.integrate import quad

from flexmb.drivers import make_driver
from flexmb.kinematics.pinmodel import Skeleton
from flexmb.description.spec import DriverSpec, JointSpec, JointType

DRIVERS = [
    ("speed", {"speed": 235.6, "initial": 0.3}),
    ("ramp_exp", {"final_speed": 1047.2, "tau": 12.0}),
    ("harmonic", {"amplitude": 1.27e-5, "frequency": 1000.0, "phase": 0.4, "offset": 1e-3}),
    ("spin_up", {"final_speed": 500.0, "duration": 0.2, "initial": -0.1}),
]


@pytest.mark.parametrize("kind,params", DRIVERS, ids=[d[0] for d in DRIVERS])
def test_driver_is_consistent(kind, params):
    """v = dq/dt and a = dv/dt by central differences with h = 1e-7 s (truncation (ωh)²/6 < 1e-7 even
    at 1000 Hz, round-off < 1e-8 of the scale; checked at 1e-6 and 1e-5), and q(t) − q(0) = ∫ v dt
    by adaptive quadrature."""
    drv = make_driver(DriverSpec("j", kind, params))
    h = 1e-7
    for t in (0.0013, 0.05, 0.1999, 0.2001, 0.37):
        q, v, a = drv.evaluate(t)
        qp, vp, _ = drv.evaluate(t + h)
        qm, vm, _ = drv.evaluate(t - h)
        vscale = max(abs(v), 1e-3 * np.abs([drv.evaluate(s)[1] for s in np.linspace(0, 0.4, 9)]).max())
        assert abs((qp - qm) / (2 * h) - v) < 1e-6 * vscale
        ascale = max(np.abs([drv.evaluate(s)[2] for s in np.linspace(0, 0.4, 41)]).max(), 1e-12)
        assert abs((vp - vm) / (2 * h) - a) < 1e-5 * ascale
        integral, _ = quad(lambda s: drv.evaluate(s)[1], 0.0, t, limit=400, epsabs=1e-14, epsrel=1e-12)
        assert abs(drv.evaluate(t)[0] - drv.evaluate(0.0)[0] - integral) < 1e-9 * max(abs(integral), 1e-6)


def test_ramp_exp_and_spin_up_profiles():
    drv = make_driver(DriverSpec("j", "ramp_exp", {"final_speed": 100.0, "tau": 12.0}))
    assert drv.evaluate(0.0) == (0.0, 0.0, 1200.0)          # ω(0) = 0, α(0) = Vs τ (eq. 46)
    assert abs(drv.evaluate(1.0)[1] - 100.0 * (1 - np.exp(-12.0))) < 1e-12
    su = make_driver(DriverSpec("j", "spin_up", {"final_speed": 50.0, "duration": 0.5}))
    assert su.evaluate(0.0)[1:] == (0.0, 0.0) and su.evaluate(0.7)[1:] == (50.0, 0.0)
    assert abs(su.evaluate(0.5 - 1e-9)[1] - 50.0) < 1e-6 and abs(su.evaluate(0.25)[2] - 200.0) < 1e-9


def test_skeleton_frames_with_origins_and_fixed_joint():
    """world -> slide (prismatic y, offset) -> mount (fixed, rotated) -> spin (revolute about a tilted
    axis) -> body: the body frame placement and LOCAL velocity equal hand-composed transforms."""
    Rm = pin.exp3(np.array([0.0, 0.0, np.pi / 2]))
    ax = np.array([1.0, 1.0, 0.0]) / np.sqrt(2)
    joints = {
        "slide": JointSpec("slide", JointType.PRISMATIC, "world", None, np.array([0.0, 1.0, 0.0]),
                           origin_position=np.array([0.0, 0.0, 0.5])),
        "mount": JointSpec("mount", JointType.FIXED, "slide", None, origin_position=np.array([1.0, 0.0, 0.0]),
                           origin_rotation=Rm),
        "spin": JointSpec("spin", JointType.REVOLUTE, "mount", "body", ax),
    }
    sk = Skeleton()
    for name, js in joints.items():
        sk.add_joint(js, sk.frame_of[js.parent])
    sk.finish()
    d = sk.make_data()
    assert (sk.nq, sk.nv) == (2, 2) and sk.joints["mount"].nv == 0
    s, th, sd, thd = 0.3, 0.7, 2.0, 50.0
    sk.kinematics(d, np.array([s, th]), np.array([sd, thd]), np.zeros(2))
    fid = sk.frame_of["spin"]
    R, A = sk.frame_placement(d, fid)
    A_ref = Rm @ pin.exp3(th * ax)
    np.testing.assert_allclose(A, A_ref, atol=1e-14)
    np.testing.assert_allclose(R, [0.0, s, 0.5] + np.array([1.0, 0.0, 0.0]), atol=1e-14)
    V, _ = sk.frame_motion(d, fid)
    np.testing.assert_allclose(V[:3], A_ref.T @ np.array([0.0, sd, 0.0]), atol=1e-13)   # v̄ = AᵀṘ
    np.testing.assert_allclose(V[3:], thd * ax, atol=1e-13)                               # ω̄ in body axes
    # the placement arrays are the caller's: a later kinematics call leaves them as they were (the
    # engine keeps them across calls without copying)
    R0, A0 = R.copy(), A.copy()
    sk.kinematics(d, np.array([s + 0.2, th + 0.5]), np.zeros(2), np.zeros(2))
    R2, A2 = sk.frame_placement(d, fid)
    assert np.abs(R2 - R0).max() > 0.1 and np.abs(A2 - A0).max() > 0.1
    np.testing.assert_array_equal(R, R0)
    np.testing.assert_array_equal(A, A0)
    np.testing.assert_array_equal(sk.frame_rotation(d, fid), A2)
