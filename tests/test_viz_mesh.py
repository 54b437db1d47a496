"""Deformed-body geometry of the animation: vertices r = R + A (ū0 + S q_f) against closed forms,
the tube mesh, the morph-target data of the page, and the reduction to dominant shapes."""
from __future__ import annotations

import math

import numpy as np
import pytest

import flexmb
from flexmb.viz import mesh as vm
from flexmb.viz import scene as vs

from builders import SEED_L, seed_scenario, shaft_body

SPIN = 2250 * 2 * math.pi / 60          # (rad/s)
BASE_X, BASE_F = 2e-3, 150.0            # (m), (Hz): large enough to matter against deflections


@pytest.fixture(scope="module")
def run():
    """Seed shaft with the paper's S_t (rotary_inertia: linear) spinning on a shaken base."""
    body = shaft_body(axial=1, bending=2, rotary="linear")
    sc = seed_scenario(spin=("speed", {"speed": SPIN}),
                       base=("harmonic", {"amplitude": BASE_X, "frequency": BASE_F}),
                       body=body, q0={"y.1": 0.25e-3, "z.1": 0.1e-3, "y.2": 0.05e-3},
                       t_end=0.01, output_step=1e-4)
    return sc, flexmb.simulate(sc), body


def closed_form_S(points: np.ndarray, names) -> np.ndarray:
    """Pinned-pinned shapes, columns in ``names`` order: axial.1 -> [sin(pi x/l), 0, 0];
    y.n -> [-y phi_n', phi_n, 0]; z.n -> [-z phi_n', 0, phi_n], phi_n = sin(n pi x / l)
    (the seed paper's S_t, eq. 34)."""
    x, y, z = points.T
    S = np.zeros((len(points), 3, len(names)))
    for j, name in enumerate(names):
        kind, n = name.split(".")
        k = int(n) * math.pi / SEED_L
        if kind == "axial":
            S[:, 0, j] = np.sin(k * x)
        else:
            row, coord = (1, y) if kind == "y" else (2, z)
            S[:, row, j] = np.sin(k * x)
            S[:, 0, j] = -coord * k * np.cos(k * x)
    return S


def test_vertices_equal_R_plus_A_times_u0_plus_S_q(run):
    sc, res, body = run
    mesh = vm.drawing_mesh(res["shaft"].drawing)          # the surface the results carry
    k = 73
    t = float(res.time[k])
    got = vm.deformed_vertices(res, "shaft", time=t)
    # the drivers' closed forms: base R = (0, X sin(2 pi f t), 0), spin A = Rx(Omega t)
    R = np.array([0.0, BASE_X * math.sin(2 * math.pi * BASE_F * t), 0.0])
    th = SPIN * t
    A = np.array([[1, 0, 0], [0, math.cos(th), -math.sin(th)], [0, math.sin(th), math.cos(th)]])
    q = res["shaft"].q_f[k]
    S = closed_form_S(mesh.vertices, res["shaft"].names)
    want = R + (mesh.vertices + S @ q) @ A.T
    # every part is exercised: a translation of ~mm, a rotation of ~1 rad, deflections of 0.1 mm
    # with sections tilting (the -y phi' terms move points along x by ~1e-6 m)
    assert abs(R[1]) > 1e-3 and 0.5 < th % math.pi < 2.5 and np.abs(S @ q).max() > 5e-5
    assert np.abs(S[:, 0, 1:] @ q[1:]).max() > 1e-7
    # the 1e-12 m tolerance: both sides are the same float operations up to the order of sums
    # and Pinocchio's products of rotations (a few ulps of 1 m)
    np.testing.assert_allclose(got, want, rtol=0, atol=1e-12)
    # the scale multiplies the elastic part only
    got10 = vm.deformed_vertices(res, "shaft", index=k, scale=10.0)
    np.testing.assert_allclose(got10, R + (mesh.vertices + 10 * S @ q) @ A.T, rtol=0, atol=1e-12)
    with pytest.raises(ValueError, match="not an output time"):
        vm.deformed_vertices(res, "shaft", time=t + 3e-5)


def test_page_data_reproduces_the_vertices(run):
    """What the page's viewer computes (node transform of the keyframe, base vertices + morph
    targets x influences) equals deformed_vertices with the scene's exaggeration."""
    sc, res, body = run
    res.scenario_yaml = ""                            # the scene needs nothing but the results' data
    scene = vs.build_scene(res, slow_motion=50.0)
    plan = scene.bodies[0]
    # axial.1 is not excited here (below 1e-9 of the bending coordinates): not drawn
    assert not plan.reduced and plan.coordinates == ("y.1", "y.2", "z.1", "z.2")
    # the base moves 2 mm; exaggerated with the deflections (x5) it stays below 5 % of the
    # 1 m scene, so the page exaggerates it too: shown R = R(0) + 5 (R(t) - R(0))
    assert scene.scale == 5.0 and scene.translation_scale == 5.0
    clip = next(a["clip"] for a in scene.animation["animations"]
                if a["path"] == f"{vs.ROOT}/bodies/shaft")
    track = {t["name"]: np.frombuffer(t["values"].data, np.float32) for t in clip["tracks"]}
    pos = track[".position"].reshape(-1, 3).astype(float)
    quat = track[".quaternion"].reshape(-1, 4).astype(float)
    from scipy.spatial.transform import Rotation
    stride = scene.stride
    b = res["shaft"]
    for f in (0, 7, scene.n_frames - 1):
        k = min(f * stride, len(res.time) - 1)
        shown_R = b.position[0] + 5.0 * (b.position[k] - b.position[0])
        np.testing.assert_allclose(pos[f], shown_R, atol=1e-7)              # float32 of ~1e-2 m
        np.testing.assert_allclose(Rotation.from_quat(quat[f]).as_matrix(), b.rotation[k],
                                   atol=1e-6)                               # float32 quaternion
        local = plan.mesh.vertices + np.tensordot(plan.weights[f], plan.targets, axes=1)
        page = b.position[k] + local @ b.rotation[k].T      # with the true R, to compare below
        want = vm.deformed_vertices(res, "shaft", index=k, scale=scene.scale)
        # float32 morph targets and influences: ~1e-7 relative of the exaggerated deflection
        np.testing.assert_allclose(page, want, rtol=0,
                                   atol=1e-6 * scene.scale * plan.max_deflection + 1e-12)
    assert np.abs(plan.weights).max() == pytest.approx(1.0)


def test_tube_mesh_is_closed_and_outward():
    L, ro, ri = 1.0, 0.01, 0.004
    for r_inner in (0.0, ri):
        m = vm.tube_mesh(L, ro, r_inner, n_along=64, n_around=24)
        v = m.vertices[m.faces]                                    # (n_t, 3, 3)
        cross = np.cross(v[:, 1] - v[:, 0], v[:, 2] - v[:, 0])
        # closed surface: the area vectors sum to zero; volume by the divergence theorem equals
        # the prism's: L * (n/2) sin(2 pi/n) (ro^2 - ri^2), positive when faces point outward
        np.testing.assert_allclose(cross.sum(0), 0.0, atol=1e-15)
        vol = np.einsum("ij,ij->", v[:, 0], cross) / 6.0
        n = 24
        assert vol == pytest.approx(L * n / 2 * math.sin(2 * math.pi / n) * (ro**2 - r_inner**2),
                                    rel=1e-12)
        assert m.vertices[:, 0].min() == 0.0 and m.vertices[:, 0].max() == L
        assert np.allclose(np.linalg.norm(m.normals, axis=1), 1.0)


def test_box_and_cone_are_outward():
    for m in (vm.box_mesh((1.0, 2.0, 3.0)), vm.cone_mesh(2.0, 0.5, n_around=16)):
        v = m.vertices[m.faces]
        cross = np.cross(v[:, 1] - v[:, 0], v[:, 2] - v[:, 0])
        np.testing.assert_allclose(cross.sum(0), 0.0, atol=1e-12)
        assert np.einsum("ij,ij->", v[:, 0], cross) / 6.0 > 0


def test_reduction_to_dominant_shapes():
    """More moving coordinates than three.js can blend: POD keeps the 8 dominant shapes and its
    reported RMS error is the singular-value tail; a history of rank <= 8 is kept exactly."""
    rng = np.random.default_rng(7)
    n_t, n_v, m = 200, 50, 12
    Phi = rng.standard_normal((3 * n_v, m))
    Q = rng.standard_normal((n_t, m)) * np.logspace(0, -3, m)       # decaying importance
    targets, weights, reduced, rms, mx = vs._reduce(Q, Phi, 8)
    assert reduced and targets.shape == (8, 3 * n_v) and weights.shape == (n_t, 8)
    D = Q @ Phi.T
    sig = np.linalg.svd(D, compute_uv=False)
    assert rms == pytest.approx(math.sqrt((sig[8:] ** 2).sum() / (sig ** 2).sum()), rel=1e-9)
    err = np.linalg.norm(D - weights @ targets) / np.linalg.norm(D)
    assert err == pytest.approx(rms, rel=1e-9) and 0 < rms < 1e-2 and mx >= rms
    # rank 5 spread over 12 coordinates: exact with 8 targets
    Q5 = rng.standard_normal((n_t, 5)) @ rng.standard_normal((5, m))
    t5, w5, red5, rms5, _ = vs._reduce(Q5, Phi, 8)
    assert red5 and rms5 < 1e-12
    np.testing.assert_allclose(w5 @ t5, Q5 @ Phi.T, atol=1e-10 * np.abs(Q5 @ Phi.T).max())
    assert np.abs(w5).max() == pytest.approx(1.0)


def test_automatic_factors():
    assert [vs.nice_ceil(x) for x in (0.9, 1.0, 37.5, 126.0, 417.0)] == [1, 1, 50, 200, 500]
    assert [vs.nice_floor(x) for x in (225.0, 99.0, 1.0, 0.3)] == [200, 50, 1, 0.2]


@pytest.mark.parametrize("section", [
    dict(kind="circle", outer_diameter=0.02), dict(kind="annulus", outer_diameter=0.02, inner_diameter=0.01),
    dict(kind="rectangle", width=0.02, height=0.01)])
def test_an_offset_section_is_drawn_where_its_material_is(section):
    """The drawn surface is the volume the invariants integrate over: a section offset by (y, z) from
    the body's axis is centred there (and its outline stays within the body's volume)."""
    from flexmb.description.spec import BodyKind, BodySpec, Geometry, Section
    from flexmb.results.surface import body_mesh
    off = (0.03, -0.01)
    geo = Geometry(1.0, Section(offset=off, **section))
    v = body_mesh(BodySpec("b", BodyKind.RIGID, geometry=geo)).vertices
    np.testing.assert_allclose(0.5 * (v[:, 1:].min(0) + v[:, 1:].max(0)), off, atol=1e-12)
    assert np.all(geo.contains(v, rtol=1e-6))
