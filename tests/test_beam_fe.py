"""The ``beam_fe`` shape set (flexmb/shapes/beam_fe.py): its element fields against the published element
matrices, its invariants against closed forms, the reduction (rigid motions, mirrored planes, Craig-Bampton)
against the full finite-element model, the seed shaft as finite elements against the analytic-mode model in
a time run, and its bad inputs."""
from __future__ import annotations

import math
import re

import numpy as np
import pytest

import flexmb
from flexmb import cli
from flexmb.bodies import build_body
from flexmb.description.spec import BeamFE, BeamSegment, BeamTheory, BodyKind, BodySpec, Material, NodeSupport, Reduction, RigidDisk, Section
from flexmb.shapes import beam_elements as fe_beam
from flexmb.shapes.beam_fe import BeamFEShapeSet, shear_coefficient

from builders import check_fails_in_one_line

E, G, RHO = 2.11e11, 8.12e10, 7810.0
STEEL = Material(E, RHO, G)
ROOT = __import__("pathlib").Path(__file__).resolve().parents[1]


def _set(segments, **kw):
    spec = BeamFE(kw.pop("theory", BeamTheory.TIMOSHENKO), tuple(segments), **kw)
    return BeamFEShapeSet(spec, spec.geometry(), kw.pop("material", STEEL))


def _poly_derivative(f, xi):
    """d/dξ of the cubic-polynomial columns of f (ξ) (n, 4), exactly (fit on 4 points)."""
    t = np.linspace(0, 1, 4)
    F = f(t)
    out = []
    for k in range(F.shape[1]):
        c = np.polyfit(t, F[:, k], 3)
        out.append(np.polyval(np.polyder(c), xi))
    return np.stack(out, axis=1)


@pytest.mark.parametrize("phi", [0.0, 0.37, 4.0])
def test_interpolation_gives_the_published_element_matrices(phi):
    """∫ρA N_wᵀN_w and ∫ρI N_θᵀN_θ of the element's shape functions equal Friswell et al. (2010) §5.4's
    translational and rotary mass matrices, and ∫EI N_θ'ᵀN_θ' + κGA (N_w' − N_θ)ᵀ(N_w' − N_θ) its stiffness
    (κGA from Φ = 12EI/(κGAh²)), to round-off (1e-13 relative): the interpolation is the one those matrices
    come from."""
    h, rhoA, rhoI, EI = 0.25, 15.3, 2.4e-3, 6.4e4
    t, w = np.polynomial.legendre.leggauss(6)
    xi, wx = 0.5 * (t + 1), 0.5 * w * h
    Nw, Nt = fe_beam.interpolation(xi, h, phi)
    Mt = rhoA * (Nw * wx[:, None]).T @ Nw
    Mr = rhoI * (Nt * wx[:, None]).T @ Nt
    ref_t, ref_r = fe_beam.mass_translational(rhoA, h, phi), fe_beam.mass_rotary(rhoI, h, phi)
    assert np.abs(Mt - ref_t).max() <= 1e-13 * np.abs(ref_t).max()
    assert np.abs(Mr - ref_r).max() <= 1e-13 * np.abs(ref_r).max()
    dNw = _poly_derivative(lambda x: fe_beam.interpolation(x, h, phi)[0], xi) / h
    dNt = _poly_derivative(lambda x: fe_beam.interpolation(x, h, phi)[1], xi) / h
    K = EI * (dNt * wx[:, None]).T @ dNt
    if phi:
        kGA = 12 * EI / (phi * h * h)
        g = dNw - Nt
        K += kGA * (g * wx[:, None]).T @ g
    ref = fe_beam.stiffness(EI, 1.0, h, phi)
    assert np.abs(K - ref).max() <= 1e-11 * np.abs(ref).max()


def test_element_mass_from_the_field_is_the_consistent_element_mass_in_both_planes():
    """The shape set's mass matrix, integrated from the 3-D section field over a hollow Timoshenko element,
    is per bending plane the published translational + rotary matrix (plane z through (w, −θy)), per axial
    and torsion pair ρAh/6 [[2, 1], [1, 2]] and ρI_p h/6 [[2, 1], [1, 2]], and uncouples the families (1e-14)."""
    sec = Section("annulus", 0.08, 0.03)
    s = _set([BeamSegment(0.4, sec, 2)], modes=2)
    i, h, _, props, py, pz = s.elements[0]
    sel = s._elem == 0
    me = np.einsum("p,pia,pib->ab", RHO * s._wts[sel], s._P[sel], s._P[sel])
    ref = fe_beam.mass_translational(RHO * props.area, h, py) + fe_beam.mass_rotary(RHO * props.second_moment_z, h, py)
    T = np.diag([1.0, -1.0, 1.0, -1.0])
    scale = np.abs(ref).max()
    assert np.abs(me[np.ix_([1, 5, 7, 11], [1, 5, 7, 11])] - ref).max() <= 1e-14 * scale
    assert np.abs(me[np.ix_([2, 4, 8, 10], [2, 4, 8, 10])] - T @ ref @ T).max() <= 1e-14 * scale
    bar = np.array([[2.0, 1.0], [1.0, 2.0]]) * h / 6
    assert np.allclose(me[np.ix_([0, 6], [0, 6])], RHO * props.area * bar, rtol=1e-14, atol=0)
    assert np.allclose(me[np.ix_([3, 9], [3, 9])], RHO * props.polar_moment * bar, rtol=1e-14, atol=0)
    fam = [[0, 6], [3, 9], [1, 5, 7, 11], [2, 4, 8, 10]]
    for a in range(4):
        for b in range(4):
            if a != b:
                assert np.abs(me[np.ix_(fam[a], fam[b])]).max() <= 1e-14 * scale


def test_shear_coefficients_are_cowpers():
    """Cowper (1966): solid circle 6(1+ν)/(7+6ν) (0.88636 at ν = 0.3, the value ROSS's default reproduces for
    Friswell's examples), thin tube → 2(1+ν)/(4+3ν), rectangle 10(1+ν)/(12+11ν)."""
    nu = 0.3
    assert shear_coefficient(Section("circle", 0.05), nu) == pytest.approx(6 * 1.3 / 8.8, rel=1e-15)
    assert shear_coefficient(Section("circle", 0.05), nu) == pytest.approx(0.88636, abs=5e-6)
    thin = shear_coefficient(Section("annulus", 1.0, 0.999999), nu)
    assert thin == pytest.approx(2 * 1.3 / 4.9, rel=1e-5)
    assert shear_coefficient(Section("rectangle", width=0.02, height=0.01), nu) == pytest.approx(13 / 15.3, rel=1e-15)


def test_invariants_of_a_stepped_shaft_with_disks_are_the_closed_forms():
    """Mass, centre of mass and inertia of a stepped hollow shaft with an unbalanced disk (the FFR invariants
    m, c0, J0 from the mass rule) equal the closed forms of the cylinders plus the disk (1e-13 relative), and
    S̄ = ∫ρS dV equals the nodal masses' lumping of the translations (Σ (M Φ) over translation DOFs)."""
    segs = [BeamSegment(0.3, Section("circle", 0.05), 3), BeamSegment(0.6, Section("annulus", 0.08, 0.03), 4)]
    disk = RigidDisk(0.45, 12.0, 0.09, 0.06, (1e-3, -2e-3))
    s = _set(segs, modes=3, axial=1, torsion=1, disks=(disk,))
    spec = BodySpec("rotor", BodyKind.FLEXIBLE, s.geometry, STEEL, s.spec)
    inv = build_body(spec)[0].inv
    A1, A2 = math.pi * 0.05 ** 2 / 4, math.pi * (0.08 ** 2 - 0.03 ** 2) / 4
    m1, m2 = RHO * A1 * 0.3, RHO * A2 * 0.6
    mass = m1 + m2 + 12.0
    assert inv.mass == pytest.approx(mass, rel=1e-13)
    c = np.array([m1 * 0.15 + m2 * 0.6 + 12 * 0.45, 12 * 1e-3, 12 * -2e-3])
    assert np.allclose(inv.c0, c, rtol=1e-13, atol=1e-15)
    # ∫ρ x² dm and ∫ρ y² dm
    xx = RHO * A1 * 0.3 ** 3 / 3 + RHO * A2 * (0.9 ** 3 - 0.3 ** 3) / 3 + 12 * 0.45 ** 2 + (0.06 - 0.045) * 1.0
    yy = RHO * 0.3 * math.pi * 0.05 ** 4 / 64 + RHO * 0.6 * math.pi * (0.08 ** 4 - 0.03 ** 4) / 64 + 0.045 + 12 * 1e-6
    assert inv.J0[0, 0] == pytest.approx(xx, rel=1e-13)
    assert inv.J0[1, 1] == pytest.approx(yy, rel=1e-13)
    assert inv.J0[1, 2] == pytest.approx(12 * 1e-3 * -2e-3, rel=1e-12)


def test_free_shaft_keeps_its_rigid_motions_exactly_and_mirrors_its_planes():
    """A shaft without supports (on bearings modelled as force elements): the first two coordinates per plane
    are its rigid translation and tilt (k_ff zero to round-off, K Φ = 0), the next ones its free-free modes
    ((βL)² = 22.373, 61.673 times √(EI/ρAL⁴) for a uniform Euler-Bernoulli shaft; the sections' rotary
    inertia lowers them by 0.05 % and 0.14 % at d/L = 0.02); the z plane's nodal vectors are the y plane's mapped (exactly)."""
    d, L = 0.02, 1.0
    s = _set([BeamSegment(L, Section("circle", d), 40)], theory=BeamTheory.EULER_BERNOULLI, modes=4)
    k = s.stiffness()
    assert np.abs(k[:2, :2]).max() <= 1e-9 * np.abs(k).max()
    assert np.abs(s.K @ s.basis[:, :2]).max() <= 1e-6 * np.abs(s.K).max() * 1e-6
    A, I = math.pi * d * d / 4, math.pi * d ** 4 / 64
    unit = math.sqrt(E * I / (RHO * A * L ** 4))
    ratio = s.frequencies[2:4] / (unit * np.array([4.730041, 7.853205]) ** 2) - 1
    assert np.all((ratio < 0) & (ratio > -2e-3)), ratio            # -0.05 %, -0.14 %: rotary inertia
    y, z = s.basis[:, :4], s.basis[:, 4:]
    assert np.array_equal(z[2::6], y[1::6]) and np.array_equal(z[4::6], -y[5::6])


def test_craig_bampton_converges_and_reproduces_interface_statics():
    """A stepped cantilever with interfaces at the step and the tip: Craig-Bampton frequencies approach the full
    model's from above as fixed-interface modes are added (the first four: the error falls monotonically,
    1.8e-6 ... 7.6e-4 with 8 modes, 3e-8 ... 2.2e-5 with 16), and the static response to forces and moments at the interfaces is the full model's to
    round-off (1e-10), everywhere along the shaft (the constraint modes span it)."""
    segs = [BeamSegment(0.5, Section("circle", 0.06), 10), BeamSegment(0.5, Section("circle", 0.04), 10)]
    sup = (NodeSupport(0.0, ("x", "y", "z", "rx", "ry", "rz")),)
    full = _set(segs, modes=20, supports=sup)
    errs = []
    for n in (1, 2, 4, 8, 16):
        cb = _set(segs, modes=n, supports=sup, method=Reduction.CRAIG_BAMPTON, interfaces=(0.5, 1.0))
        w = cb.frequencies[:4]
        errs.append(w / full.frequencies[:4] - 1)
    errs = np.array(errs)
    assert np.all(errs >= -1e-12)
    assert np.all(np.diff(errs, axis=0) <= 1e-12)
    assert errs[-2].max() < 1e-3 and errs[-1].max() < 5e-5, errs
    # statics: y force and z moment at the step, z force at the tip
    f = np.zeros(full.n_dof)
    node = {0.5: 10, 1.0: 20}
    f[6 * node[0.5] + 1] = 100.0
    f[6 * node[0.5] + 4] = 30.0
    f[6 * node[1.0] + 2] = -50.0
    held = sorted(full._held_dofs())
    keep = np.setdiff1d(np.arange(full.n_dof), held)
    u = np.zeros(full.n_dof)
    u[keep] = np.linalg.solve(full.K[np.ix_(keep, keep)], f[keep])
    q = np.linalg.solve(cb.stiffness(), cb.basis.T @ f)
    assert np.abs(cb.basis @ q - u).max() <= 1e-10 * np.abs(u).max()


def _fe_seed(elements, t_end=0.1):
    sc = flexmb.load(ROOT / "scenarios" / "shaft_base_fe.yaml", overrides={
        "bodies.shaft.shapes.beam_fe.segments": [{"length": "1 m", "section": {"circle": {"diameter": "0.020 m"}},
                                                  "elements": elements}],
        "solver.t_end": f"{t_end} s"})
    return flexmb.simulate(sc)


def test_fe_seed_shaft_reproduces_the_analytic_mode_model_to_the_discretisation_error():
    """The seed shaft on its shaken base (scenarios/shaft_base_fe.yaml vs shaft_base.yaml with the same
    turning sections, rotary_inertia: consistent): the difference of the modal histories over 0.1 s falls as h⁴
    (the cubic elements' frequency error; fitted rate 3.9-4.1 from 10 -> 20 -> 40 elements), 4.3e-5 relative on
    y.2 with 40 elements. Pinned-pinned sine modes are exact modes of both models, so the coordinates mean the
    same thing."""
    ref = flexmb.simulate(flexmb.load(ROOT / "scenarios" / "shaft_base.yaml", overrides={
        "bodies.shaft.shapes.beam_modes.rotary_inertia": "consistent", "solver.t_end": "0.1 s"}))
    qa = np.asarray(ref.bodies["shaft"].q_f)
    errs = []
    for n in (10, 20, 40):
        qb = np.asarray(_fe_seed(n).bodies["shaft"].q_f)
        errs.append(np.abs(qb - qa)[:, 1:].max(0) / np.abs(qa)[:, 1:].max(0))
    errs = np.array(errs)
    rates = np.log2(errs[:-1] / errs[1:])
    assert np.all((rates > 3.9) & (rates < 4.1)), rates
    assert errs[-1].max() < 5e-5, errs


BASE = """\
name: fe
bodies:
  rotor:
    kind: flexible
    material: MATERIAL
    shapes:
      beam_fe:
        theory: THEORY
        segments: SEGMENTS
        disks: DISKS
        reduction: REDUCTION
joints:
  spin: {type: revolute, axis: x, parent: world, child: rotor}
drivers:
  spin: {speed: 1000 rpm}
solver: {t_end: 0.01 s, output_step: 1e-3 s}
"""
OK = {"MATERIAL": "{youngs_modulus: 211e9 Pa, shear_modulus: 81.2e9 Pa, density: 7810 kg/m^3}",
      "THEORY": "timoshenko",
      "SEGMENTS": "[{length: 0.5 m, section: {circle: {diameter: 0.05 m}}, elements: 4}]",
      "DISKS": "[{at: 0.25 m, mass: 10 kg, polar_inertia: 0.05 kg*m^2, diametral_inertia: 0.03 kg*m^2}]",
      "REDUCTION": "{method: craig_bampton, interfaces: [0 m, 0.5 m], modes: 2}"}


@pytest.mark.parametrize("key,value,path,message", [
    ("SEGMENTS", "[{length: 0 m, section: {circle: {diameter: 0.05 m}}, elements: 4}]", "segments.0.length",
     "expected a positive length"),
    ("DISKS", "[{at: 0.7 m, mass: 10 kg, polar_inertia: 0.05 kg*m^2, diametral_inertia: 0.03 kg*m^2}]",
     "disks.0.at", "expected a position on the shaft (0 to 0.5 m)"),
    ("REDUCTION", "{method: craig_bampton, interfaces: [0 m, 0.3 m], modes: 2}", "reduction.interfaces.1",
     "expected an interface at a node of the elements (nearest: 0.25 and 0.375 m)"),
    ("DISKS", "[{at: 0.25 m, mass: 10 kg, polar_inertia: 0.05 kg*m^2, diametral_inertia: 0.02 kg*m^2}]",
     "disks.0.diametral_inertia", "expected at least half the polar inertia"),
    ("MATERIAL", "{youngs_modulus: 211e9 Pa, poisson_ratio: 0.6, density: 7810 kg/m^3}", "material.poisson_ratio",
     "expected a Poisson ratio in (-1, 0.5)"),
    ("SEGMENTS", "[{length: 0.5 m, section: {general: {area: 2e-3 m^2, second_moment: 3e-7 m^4}}, elements: 4}]",
     "shapes.beam_fe.shear_coefficient", "a general section has no shear coefficient of its own"),
    ("REDUCTION", "{method: craig_bampton, modes: 2}", "reduction.interfaces",
     "expected a list of node positions along x"),
    ("THEORY", "bernoulli", "theory", "euler_bernoulli"),
], ids=["zero-length", "disk-outside", "interface-not-a-node", "thin-disk-limit", "poisson", "general-no-kappa",
        "cb-without-interfaces", "theory"])
def test_bad_beam_fe_inputs_exit_2_with_one_line(tmp_path, capsys, key, value, path, message):
    text = BASE
    for k, v in {**OK, key: value}.items():
        text = text.replace(k, v)
    p = tmp_path / "fe.yaml"
    p.write_text(text)
    full = path if path.startswith(("material", "shapes")) else "shapes.beam_fe." + path
    check_fails_in_one_line(capsys, p, "bodies.rotor." + full, message)


def test_good_beam_fe_input_checks(tmp_path, capsys):
    text = BASE
    for k, v in OK.items():
        text = text.replace(k, v)
    p = tmp_path / "fe.yaml"
    p.write_text(text)
    assert cli.main(["check", "--build", str(p)]) == 0, capsys.readouterr().err


FREE = ROOT / "tests" / "data" / "free_fe.yaml"


def test_free_floating_fe_body_needs_its_rigid_motions_held(capsys):
    """A free-flying FE tube whose reduction keeps its rigid translation and tilt (no supports) repeats its free
    frame's motion: refused before the run (exit 2, one line naming the coordinates and the key to fix)."""
    code = cli.main(["check", "--build", str(FREE)])
    err = capsys.readouterr().err.strip()
    assert code == 2 and len(err.splitlines()) == 1, err
    assert re.search(r"free_fe\.yaml:\d+:\d+: bodies\.tube\.shapes\.beam_fe\.supports: expected supports holding the "
                     r"rigid motions \(y\.1, y\.2, z\.1, z\.2\)", err), err


def test_free_floating_fe_body_on_a_clamped_node_conserves_energy_and_momentum():
    """The same tube with its frame attached at node 0 (``supports: [{at: 0 m}]``: cantilever modes), tumbling
    at 300 rad/s with 2 mm in y.1 for 0.01 s: energy conserved to 1e-9 of the kinetic energy, the linear momentum
    p = A (m v̄ − S̃_t ω̄ + S̄ q̇) (from the FFR invariants and the recorded motion) to 1e-9 of its size."""
    sc = flexmb.load(FREE, overrides={"bodies.tube.shapes.beam_fe.supports": "[{at: 0 m}]"})
    res = flexmb.simulate(sc)
    e = res.energy_summary()
    assert abs(e["balance_error"]) <= 1e-9 * abs(e["kinetic"]), e
    from flexmb.run.engine import prepare
    from flexmb.numerics.rotations import skew
    model = prepare(sc)[0]
    b = model.bodies[0]
    inv = b.dyn.inv
    R = np.asarray(res.bodies["tube"].rotation)
    v_w = np.asarray(res.joints["float"].v)                 # Pinocchio's free flyer: body-frame v̄, ω̄
    q = np.asarray(res.bodies["tube"].q_f)
    qd = np.asarray(res.bodies["tube"].q_f_dot)
    # momentum from the body-frame velocities w = [v̄, ω̄, q̇]: p = A (m v̄ − S̃_t ω̄ + S̄ q̇)
    lin = []
    for k in (0, len(q) // 2, len(q) - 1):
        A = R[k]
        vb, wb = v_w[k, :3], v_w[k, 3:]
        St = inv.c0 + inv.Sbar @ q[k]
        lin.append(A @ (inv.mass * vb - skew(St) @ wb + inv.Sbar @ qd[k]))
    lin = np.array(lin)
    assert np.abs(lin - lin[0]).max() <= 1e-9 * np.abs(lin[0]).max()


def test_constant_tip_load_runs_exactly_and_settles_on_the_static_deflection():
    """A clamped Euler-Bernoulli rod (4 elements, Craig-Bampton with the tip as interface) under a constant 100 N
    tip force (a world-axes force element: part of the exact linear form), heavily damped (ζ = 0.5): propagated
    exactly, it settles after 1 s on PL³/(3EI) (the cubic elements and the tip's constraint modes give the
    static tip deflection exactly): 1e-9 relative."""
    res = flexmb.simulate(flexmb.load(ROOT / "tests" / "data" / "tip_load.yaml"))
    assert res.extra["method"] == "exact"
    E, d = 2.07e11, 0.02
    I = math.pi * d ** 4 / 64
    ref = 100.0 / (3 * E * I)
    tip = res.points["tip"].displacement[-1]
    assert tip[1] == pytest.approx(ref, rel=1e-9) and abs(tip[2]) < 1e-12 * ref
