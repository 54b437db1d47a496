"""Body points (markers): position, frame, velocity, Jacobian and drift acceleration against closed
forms for beam shapes and against finite differences of r_P(q); joints on flexible body points move
and turn with the material there."""
from __future__ import annotations

import math

import numpy as np
import pytest

import flexmb
from flexmb.model.dynamics import kinematics, make_data, marker_kin
from flexmb.run.engine import prepare
from flexmb.numerics.rotations import exp3

L = 1.0
P = np.array([0.3, 0.004, -0.002])          # a point off the axis, inside the 20 mm section
TIP = np.array([L, 0.0, 0.0])

SCENARIO = """
name: markers
bodies:
  beam:
    kind: flexible
    geometry: {length: 1 m, section: {circle: {diameter: 20 mm}}}
    material: {youngs_modulus: 2.07e11 Pa, density: 7700 kg/m^3}
    shapes: {beam_modes: {boundary: pinned-pinned, axial: 1, bending: 2, rotary_inertia: linear}}
  link: {kind: rigid, mass: 0.5 kg, com: [0.1 m, 0, 0], inertia: [1e-4, 2e-3, 2e-3]}
joints:
  hinge: {type: revolute, axis: [0.3, 1, 0.2], parent: world, child: beam}
  wrist: {type: revolute, axis: z, parent: beam, at: [0.3 m, 4 mm, -2 mm], child: link,
          origin: {position: [0, 0, 0.01 m]}}
outputs: {points: {p: {body: beam, at: [0.3 m, 4 mm, -2 mm]}, tip: {body: beam, at: [1 m, 0, 0]}}}
solver: {t_end: 0.01 s, output_step: 1e-3 s}
"""


@pytest.fixture(scope="module")
def model(tmp_path_factory):
    path = tmp_path_factory.mktemp("m") / "markers.yaml"
    path.write_text(SCENARIO)
    m, y0, _ = prepare(flexmb.load(str(path)))
    return m


def closed_form(names, point):
    """S (3, n) and Ψ (3, n) of pinned-pinned modes with the seed paper's S_t at a point:
    axial.1 [sin kx, 0, 0]; y.n [-y φ', φ, 0], Ψ (0, 0, φ'); z.n [-z φ', 0, φ], Ψ (0, -φ', 0)."""
    x, y, z = point
    S = np.zeros((3, len(names)))
    Psi = np.zeros((3, len(names)))
    for j, name in enumerate(names):
        kind, n = name.split(".")
        k = int(n) * math.pi / L
        phi, dphi = math.sin(k * x), k * math.cos(k * x)
        if kind == "axial":
            S[0, j] = phi
        elif kind == "y":
            S[:, j] = [-y * dphi, phi, 0.0]
            Psi[2, j] = dphi
        else:
            S[:, j] = [-z * dphi, 0.0, phi]
            Psi[1, j] = -dphi
    return S, Psi


def zyx(psi):
    """The virtual joints' rotation Rz(ψz) Ry(ψy) Rx(ψx)."""
    return exp3([0, 0, psi[2]]) @ exp3([0, psi[1], 0]) @ exp3([psi[0], 0, 0])


def state(m, rng):
    y = np.zeros(m.n_state)
    y[:m.n_pos] = rng.normal(size=m.n_pos) * np.r_[0.7, 0.4, np.full(m.n_f, 2e-3)]
    y[m.n_pos:] = rng.normal(size=m.nu) * np.r_[3.0, 20.0, np.full(m.n_f, 0.5)]
    return y


def test_marker_placement_equals_closed_form(model):
    """r_P = R + A (ū0_P + S(P) q_f) and the marker axes A Rz Ry Rx(Ψ(P) q_f), with S, Ψ written out for
    the beam shapes; the tolerance 1e-14 m is round-off of products of rotations."""
    m = model
    beam = m.body("beam")
    S, Psi = closed_form(beam.names, P)
    k = m.points["p"]
    np.testing.assert_allclose(m.markers[k].S, S, atol=1e-15)
    np.testing.assert_allclose(m.markers[k].Psi, Psi, atol=1e-15)
    data = make_data(m)
    rng = np.random.default_rng(4)
    for _ in range(3):
        y = state(m, rng)
        kinematics(m, data, 0.0, y)
        th, qf = y[0], y[m.nq_u + beam.qf.start:m.nq_u + beam.qf.stop]
        axis = np.array([0.3, 1.0, 0.2]) / np.linalg.norm([0.3, 1.0, 0.2])
        A = exp3(axis * th)
        mk = marker_kin(m, data, k)
        np.testing.assert_allclose(mk.p, A @ (P + S @ qf), atol=1e-14)
        np.testing.assert_allclose(mk.A, A @ zyx(Psi @ qf), atol=1e-14)
        # the link hangs on the marker: its frame is the marker's, offset by the origin, turned by
        # the wrist angle about the marker's z axis
        link = m.body("link")
        p_l, A_l = m.skeleton.frame_placement(data.pin, link.frame)
        wrist = m.joints["wrist"]
        phi = y[wrist.yq.start]
        np.testing.assert_allclose(p_l, mk.p + mk.A @ [0, 0, 0.01], atol=1e-14)
        np.testing.assert_allclose(A_l, mk.A @ exp3([0, 0, phi]), atol=1e-14)


def _positions(m, data, y, k):
    kinematics(m, data, 0.0, y, jacobians=False)
    mk = marker_kin(m, data, k, jacobian=False)
    return mk.p, mk.A


def test_marker_jacobian_velocity_and_drift_by_finite_differences(model):
    """Along the trajectory q(t) = q0 + t v0 + ½ t² a0 (revolute joints and elastic coordinates: q̇ = v),
    central differences of the marker position and axes give its velocity J u (and angular velocity)
    and its acceleration J u̇ + drift. h = 1e-5 s: truncation O(h² |d³r/dt³|) ~ 1e-8 of the values,
    round-off ~1e-16/h² ~ 1e-6 of unit-size positions for the second difference; tolerances 1e-7
    (velocities) and 1e-4 (accelerations) relative to their size."""
    m = model
    data = make_data(m)
    rng = np.random.default_rng(11)
    n = m.n_pos
    for k in (m.points["p"], m.points["tip"]):
        y0 = state(m, rng)
        a0 = rng.normal(size=m.nu) * np.r_[5.0, 50.0, np.full(m.n_f, 10.0)]

        def at(t):
            y = y0.copy()
            y[:n] = y0[:n] + t * y0[n:] + 0.5 * t * t * a0
            y[n:] = y0[n:] + t * a0
            return y

        kinematics(m, data, 0.0, y0)
        mk = marker_kin(m, data, k)
        h = 1e-5
        (pp, Ap), (p0, A0), (pm, Am) = (_positions(m, data, at(s), k) for s in (h, 0.0, -h))
        v_fd = (pp - pm) / (2 * h)
        W = (Ap - Am) / (2 * h) @ A0.T                       # Ȧ Aᵀ = ω̃ (world)
        w_fd = np.array([W[2, 1], W[0, 2], W[1, 0]])
        u = y0[n:]
        np.testing.assert_allclose(mk.v, v_fd, atol=1e-7 * np.abs(v_fd).max())
        np.testing.assert_allclose(mk.J[:3] @ u, v_fd, atol=1e-7 * np.abs(v_fd).max())
        np.testing.assert_allclose(mk.w, w_fd, atol=1e-7 * np.abs(w_fd).max())
        np.testing.assert_allclose(mk.J[3:] @ u, w_fd, atol=1e-7 * np.abs(w_fd).max())
        acc_fd = (pp - 2 * p0 + pm) / h ** 2
        np.testing.assert_allclose(mk.J[:3] @ a0 + mk.a, acc_fd, atol=1e-4 * np.abs(acc_fd).max())


def test_points_record_position_and_elastic_displacement(tmp_path):
    path = tmp_path / "m.yaml"
    path.write_text(SCENARIO.replace("hinge: {type: revolute", "hinge: {type: revolute")
                    + "initial: {beam: {q_f: {y.1: 1 mm, z.2: 0.5 mm}}, hinge: {v: 2 rad/s}}\n")
    res = flexmb.simulate(flexmb.load(str(path)))
    b = res["beam"]
    S, _ = closed_form(b.names, P)
    assert np.abs(res.points["p"].displacement).max() > 5e-4        # the point really moves
    for k in (0, 5, 10):
        want_d = S @ b.q_f[k]
        np.testing.assert_allclose(res.points["p"].displacement[k], want_d, atol=1e-15)
        np.testing.assert_allclose(res.points["p"].position[k],
                                   b.position[k] + b.rotation[k] @ (P + want_d), atol=1e-14)
