"""Force elements: each one's power identity (its wrenches' power = −dV/dt + work − dissipation, by finite
differences along an arbitrary motion), and closed-form motions of one-degree-of-freedom systems driven by
springs, dampers, bushings with cross-coupled coefficients, forces, torques and motors."""
from __future__ import annotations

import math

import numpy as np
import pytest

import flexmb
from flexmb.description import signals
from flexmb.elements import FORCES, MarkerState
from flexmb.numerics.rotations import exp3


def _motion(rng):
    """Two points moving rigidly with their axes: p(t) = p0 + v t, A(t) = exp(ω t) A0 (world ω)."""
    out = []
    for _ in range(2):
        p0, v = rng.normal(size=3) * 0.1, rng.normal(size=3)
        A0, w = exp3(rng.normal(size=3)), rng.normal(size=3)
        out.append((p0, v, A0, w))
    return out


def _states(motion, t):
    return [MarkerState(p0 + v * t, exp3(w * t) @ A0, v, w) for p0, v, A0, w in motion]


ELEMENTS = [
    ("spring_damper", {"body1": "a", "at1": np.zeros(3), "body2": "b", "at2": np.zeros(3),
                       "stiffness": 800.0, "damping": 2.0, "free_length": 0.05}),
    ("bushing", {"body1": "a", "at1": np.zeros(3), "body2": "b", "at2": np.zeros(3),
                 "stiffness": np.array([[800.0, 120.0, 0.0], [-90.0, 700.0, 5.0], [0.0, 10.0, 500.0]]),
                 "damping": np.array([[2.0, 0.3, 0.0], [0.1, 1.5, 0.0], [0.0, 0.0, 1.0]]), "axes": "world"}),
    ("bushing", {"body1": "a", "at1": np.zeros(3), "body2": "b", "at2": np.zeros(3),
                 "stiffness": np.diag([800.0, 700.0, 500.0]) + np.array([[0, 50.0, 0], [-50.0, 0, 0], [0, 0, 0]]),
                 "damping": np.diag([2.0, 1.5, 1.0]), "axes": "body2",
                 "rotational_stiffness": np.diag([30.0, 20.0, 10.0]),
                 "rotational_damping": np.diag([0.2, 0.1, 0.3])}),
    ("force", {"body": "a", "at": np.zeros(3), "axes": "body",
               "force": signals.Harmonic(np.array([1.0, -2.0, 0.5]), 3.0, 0.2, np.array([0.1, 0, 0]), 3)}),
    ("torque", {"body": "a", "at": np.zeros(3), "axes": "world",
                "torque": signals.Table(np.array([0.0, 0.5, 1.0]), np.array([[0, 0, 0], [1.0, 2, 3], [0, 1, 0]]), 3)}),
]


@pytest.mark.parametrize("kind,params", ELEMENTS, ids=[f"{k}-{i}" for i, (k, _) in enumerate(ELEMENTS)])
def test_power_identity(kind, params):
    """P(t) = Σ F·v + τ·ω of the element's wrenches equals −dV/dt + work − dissipated at random points
    of a random motion; dV/dt by central differences with h = 1e-6 s (truncation ~1e-12 of the
    rates, round-off ~1e-10 relative): tolerance 1e-7 of the largest term."""
    rng = np.random.default_rng(3)
    e = FORCES[kind]("e", params)
    motion = _motion(rng)
    e.bind(_states(motion, 0.0)[:len(e.points())])
    h = 1e-6
    for t in (0.13, 0.41, 0.77):
        X = _states(motion, t)[:len(e.points())]
        W = e.wrenches(t, X)
        P = sum(F @ x.v + T @ x.w for (F, T), x in zip(W, X))
        dV = (e.potential(_states(motion, t + h)[:len(X)]) - e.potential(_states(motion, t - h)[:len(X)])) / (2 * h)
        work, diss = e.powers(t, X)
        scale = max(abs(P), abs(dV), abs(work), abs(diss), 1e-12)
        assert abs(P - (-dV + work - diss)) < 1e-7 * scale, (P, dV, work, diss)
        if kind in ("spring_damper", "bushing"):
            assert diss >= 0
    if kind == "spring_damper":
        assert e.potential(X) > 0 and diss > 0


MASS = """
name: one_dof
bodies:
  m: {kind: rigid, mass: 2 kg, inertia: [0.1, 0.1, 0.1]}
joints:
  slide: {type: prismatic, axis: x, parent: world, child: m}
FORCES
initial: {slide: {q: 0.01 m}}
solver: {t_end: 2 s, output_step: 1e-3 s, rtol: 1e-11}
"""


def _run(tmp_path, text, **over):
    p = tmp_path / "s.yaml"
    p.write_text(text)
    return flexmb.simulate(flexmb.load(str(p), overrides=over or None))


def test_spring_damper_oscillator_closed_form(tmp_path):
    """m ẍ + c ẋ + k x = 0 (spring from the world point (-0.2, 0, 0) with free length 0.2 m, so x is the
    stretch): x = x0 e^(−ζωt)(cos ω_d t + ζ/√(1−ζ²) sin ω_d t); 1e-9 of x0 (rtol 1e-11). The energy
    balance closes: stored + dissipated = initial, to the Simpson rule's error on 1 ms samples of a
    20 rad/s motion, (ωh)⁴/180 ~ 1e-9."""
    k, c, m, x0 = 800.0, 2.0, 2.0, 0.01
    text = MASS.replace("FORCES", "forces:\n  s: {type: spring_damper, body1: world, at1: [-0.2 m, 0, 0], body2: m, "
                                  f"stiffness: {k} N/m, damping: {c} N*s/m, free_length: 0.2 m}}")
    res = _run(tmp_path, text)
    w = math.sqrt(k / m)
    z = c / (2 * math.sqrt(k * m))
    wd = w * math.sqrt(1 - z * z)
    t = res.time
    ref = x0 * np.exp(-z * w * t) * (np.cos(wd * t) + z / math.sqrt(1 - z * z) * np.sin(wd * t))
    np.testing.assert_allclose(res.joints["slide"].q[:, 0], ref, atol=1e-9 * x0)
    e = res.energy_summary()
    assert res.energy["dissipated"][-1] > 0.5 * 0.5 * k * x0 ** 2       # most of it gone in 2 s
    assert e["balance_error_relative"] < 1e-8, e
    # the force reported on body 1 (the world end) pulls towards the mass when stretched
    F = res.forces["s"].force
    np.testing.assert_allclose(F[0], [k * x0, 0, 0], rtol=1e-12)


def test_cross_coupled_bushing_destabilises_like_the_closed_form(tmp_path):
    """A point mass in the y-z plane on a bushing with stiffness [[k, kc], [−kc, k]] and damping c:
    m ζ̈ + c ζ̇ + (k − i kc) ζ = 0 (ζ = y + i z), whose roots s = (−c ± √(c² − 4m(k − i kc)))/(2m) give a
    growth rate Re s > 0 when kc > c ω (the classical whirl instability of cross-coupled bearings). The
    simulated amplitude grows at the largest Re s: fitted over 2 s to 1e-6 (the motion is the sum of two
    exponentials; the other decays). The cross-coupled stiffness does the work that feeds the growth."""
    m, k, kc, c = 1.0, 400.0, 40.0, 0.5
    text = f"""
name: whirl
bodies:
  m: {{kind: rigid, mass: {m} kg, inertia: [0.1, 0.1, 0.1]}}
joints:
  sy: {{type: prismatic, axis: y, parent: world}}
  sz: {{type: prismatic, axis: z, parent: sy, child: m}}
forces:
  bearing: {{type: bushing, body1: m, body2: world, stiffness: [[0, 0, 0], [0, {k}, {kc}], [0, {-kc}, {k}]],
            damping: [0, {c}, {c}]}}
initial: {{sy: {{q: 1 mm}}}}
solver: {{t_end: 4 s, output_step: 1e-3 s, rtol: 1e-11}}
"""
    res = _run(tmp_path, text)
    zeta = res.joints["sy"].q[:, 0] + 1j * res.joints["sz"].q[:, 0]
    roots = np.roots([m, c, k - 1j * kc])
    grow = roots[np.argmax(roots.real)]
    assert grow.real > 0
    # the exact solution from the initial state (ζ0 = 1e-3, ζ̇0 = 0): a combination of the two roots
    s1, s2 = roots
    a = np.linalg.solve([[1, 1], [s1, s2]], [1e-3, 0.0])
    ref = a[0] * np.exp(s1 * res.time) + a[1] * np.exp(s2 * res.time)
    np.testing.assert_allclose(zeta, ref, atol=1e-9 * np.abs(ref).max())
    assert res.energy["work"][-1] > 0 and res.energy_summary()["balance_error_relative"] < 1e-7


def test_motor_spin_up_closed_form(tmp_path):
    """A disk (I = 0.05 kg m²) on a revolute joint driven by a motor T = T_s (1 − ω/ω0) from rest:
    ω(t) = ω0 (1 − e^(−t T_s/(I ω0))) (1e-9 relative); the motor's work equals the kinetic energy."""
    I, Ts, w0 = 0.05, 0.4, 100.0
    text = f"""
name: motor
bodies:
  disk: {{kind: rigid, mass: 3 kg, inertia: [{I}, 0.03, 0.03]}}
joints:
  spin: {{type: revolute, axis: x, parent: world, child: disk}}
forces:
  motor: {{type: motor, joint: spin, stall_torque: {Ts} N*m, no_load_speed: {w0} rad/s}}
solver: {{t_end: 30 s, output_step: 0.01 s, rtol: 1e-11}}
"""
    res = _run(tmp_path, text)
    ref = w0 * (1 - np.exp(-res.time * Ts / (I * w0)))
    np.testing.assert_allclose(res.joints["spin"].v[:, 0], ref, rtol=1e-9, atol=1e-9 * w0)
    np.testing.assert_allclose(res.forces["motor"].joint_force, Ts * (1 - ref / w0), atol=1e-9 * Ts)
    np.testing.assert_allclose(res.forces["motor"].torque[:, 0], res.forces["motor"].joint_force, atol=1e-15)
    e = res.energy_summary()
    assert e["work"] == pytest.approx(e["kinetic"], rel=1e-8)


def test_force_and_torque_signals(tmp_path):
    """A tabulated force (ramp 0 -> 4 N over 1 s, then held) on a 2 kg mass: x = F t³/(6 m) then
    x(1) + v(1)(t − 1) + F(t−1)²/(2m) (1e-9); a constant joint torque on the same mass's rotation: θ = T t²/(2I)."""
    text = MASS.replace("FORCES", """forces:
  push: {type: force, body: m, force: {table: {time: [0, 1 s], values: [[0, 0, 0], [4 N, 0, 0]]}}}""")
    text = text.replace("initial: {slide: {q: 0.01 m}}", "")
    res = _run(tmp_path, text)
    t = res.time
    F, m = 4.0, 2.0
    x = np.where(t <= 1, F * t ** 3 / (6 * m), F / (6 * m) + F / (2 * m) * (t - 1) + F * (t - 1) ** 2 / (2 * m))
    np.testing.assert_allclose(res.joints["slide"].q[:, 0], x, atol=1e-8)
    assert res.energy_summary()["balance_error_relative"] < 1e-6     # the kink at t = 1 s: Simpson's error
    text = """
name: turn
bodies:
  disk: {kind: rigid, mass: 3 kg, inertia: [0.05, 0.03, 0.03]}
joints:
  spin: {type: revolute, axis: x, parent: world, child: disk}
forces:
  drive: {type: torque, joint: spin, torque: 0.2 N*m}
solver: {t_end: 1 s, output_step: 0.01 s, rtol: 1e-11}
"""
    res = _run(tmp_path, text)
    np.testing.assert_allclose(res.joints["spin"].q[:, 0], 0.2 * res.time ** 2 / (2 * 0.05), atol=1e-10)
