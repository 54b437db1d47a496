"""Rotors from finite-element shafts on bearings (force elements) in ``flexmb modes``, against the worked
examples of Friswell, Penny, Garvey & Lees, *Dynamics of Rotating Machines* (Cambridge UP, 2010), §5.9, as
ROSS (the open rotordynamics code, petrobras/ross) reproduces and asserts them in its tests and documentation:
the two-disk rotor of models/friswell_rotor.yaml (scenarios/rotor_two_disks.yaml) on isotropic, anisotropic,
cross-coupled and damped bearings, and the overhung rotor. Also the non-rotating formulation against the
rotating-frame one, speed-dependent bearing tables and their bad inputs."""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import flexmb
from flexmb.analysis.modes import Linearizer, modes

from builders import check_fails_in_one_line

ROOT = Path(__file__).resolve().parents[1]
SCEN = ROOT / "scenarios" / "rotor_two_disks.yaml"
RPM = 2 * np.pi / 60


def _bearings(k=None, c=None):
    out = {}
    for side in ("left", "right"):
        if k is not None:
            out[f"forces.{side}.stiffness"] = k
        if c is not None:
            out[f"forces.{side}.damping"] = c
    return out


def _lateral(camp, i, n=6):
    """The first n frequencies at speed index i (rad/s)."""
    f = camp.frequencies[i]
    return f[~np.isnan(f)][:n]


def test_example_5_9_1_isotropic_bearings():
    """5.9.1 (1 MN/m, undamped): 86.66, 274.31, 716.78 rad/s at rest (each a pair) and 85.39 / 87.80, 251.78 /
    294.71, 600.18 / 827.08 at 4000 rpm, backward before forward — as published to two decimals (asserted to
    half the last digit, 0.005 rad/s; ROSS's test_examples.py asserts these values). Against ROSS's own 8-digit
    printout of the same model (docs/examples/example_05_09_01.rst: 86.65811435, 274.31285391, 716.78631221;
    85.389467, 87.7958637, ..., 827.07536193) to 5e-9: the 6-element Timoshenko model with Cowper's shear
    coefficient is the same model. 716.786 rounds to 716.79, one unit above the printed 716.78 (the book's
    truncation): 0.007 is allowed on that one."""
    camp = modes(flexmb.load(SCEN), np.array([0.0, 4000 * RPM]), "inertial")
    rest, run = _lateral(camp, 0), _lateral(camp, 1)
    assert np.abs(rest - [86.66, 86.66, 274.31, 274.31, 716.78, 716.78]).max() <= 0.007
    assert np.abs(run - [85.39, 87.80, 251.78, 294.71, 600.18, 827.08]).max() <= 0.005
    assert list(camp.whirl[1, :6]) == ["backward", "forward"] * 3
    ross_rest = np.array([86.65811435, 274.31285391, 716.78631221])
    ross_run = np.array([85.389467, 87.7958637, 251.78460413, 294.71333087, 600.17936195, 827.07536193])
    assert np.allclose(rest[::2], ross_rest, rtol=5e-9, atol=0)
    assert np.allclose(run, ross_run, rtol=5e-9, atol=0)


def test_example_5_9_2_anisotropic_bearings_in_the_non_rotating_frame():
    """5.9.2 (1 MN/m horizontally, 0.8 MN/m vertically): the rotating-frame equations are periodic, so the body
    frame is refused (one line pointing at the inertial frame) and the non-rotating formulation gives 82.65,
    86.66, 254.52, 274.31, 679.49, 716.79 rad/s at rest and 82.33 B, 86.86 F, 239.64 B, 287.25 F, 583.49 B,
    806.89 F at 4000 rpm (ROSS's test_examples.py, two decimals; its 6-element printout 82.65303734 ... 806.8872843
    to 5e-9)."""
    sc = flexmb.load(SCEN, overrides=_bearings(k="[0 N/m, 1e6 N/m, 0.8e6 N/m]"))
    with pytest.raises(flexmb.ModelError, match="periodic in time; use frame: inertial"):
        modes(sc, np.array([0.0, 4000 * RPM]), "body")
    camp = modes(sc, np.array([0.0, 4000 * RPM]), "inertial")
    rest, run = _lateral(camp, 0), _lateral(camp, 1)
    assert np.abs(rest - [82.65, 86.66, 254.52, 274.31, 679.49, 716.79]).max() <= 0.005
    assert np.abs(run - [82.33, 86.86, 239.64, 287.25, 583.49, 806.89]).max() <= 0.005
    assert list(camp.whirl[1, :6]) == ["backward", "forward"] * 3
    ross = [82.32547398, 86.86369902, 239.64228361, 287.24958074, 583.48782916, 806.8872843]
    assert np.allclose(run, ross, rtol=5e-9, atol=0)


def test_example_5_9_4_cross_coupled_bearings():
    """5.9.4 with symmetric cross-coupling (k_yz = k_zy = 0.5 MN/m beside the direct 1 MN/m): at rest 11.66,
    14.80, 33.97, 49.19, 97.97, 126.61 Hz (the values ROSS's test_examples.py asserts; principal stiffnesses
    1.5 and 0.5 MN/m), to half the last digit."""
    k = "[[0, 0, 0], [0, 1e6 N/m, 0.5e6 N/m], [0, 0.5e6 N/m, 1e6 N/m]]"
    camp = modes(flexmb.load(SCEN, overrides=_bearings(k=k)), np.array([0.0]), "inertial")
    hz = _lateral(camp, 0) / (2 * np.pi)
    assert np.abs(hz - [11.66, 14.80, 33.97, 49.19, 97.97, 126.61]).max() <= 0.005


def test_example_5_9_5_damped_bearings():
    """5.9.5 (3 kN s/m in both directions): eigenvalues s = −4.423835 ± 87.257936i, −78.240826 ± 292.422766i,
    −566.540378 ± 648.581404i (pairs) at rest; at 4000 rpm −4.083081 + 85.965810i, −4.741740 + 88.414706i,
    −74.101769 + 263.786351i, −78.810422 + 318.235036i, −402.590859 + 655.012043i, −667.237536 + 663.899669i
    (ROSS's example_31 table, six decimals): to 5e-6 rad/s (6e-9 relative, as close as 5.9.1's frequencies)."""
    sc = flexmb.load(SCEN, overrides=_bearings(c="[0, 3e3 N*s/m, 3e3 N*s/m]"))
    camp = modes(sc, np.array([0.0, 4000 * RPM]), "inertial")
    s0 = camp.growth_rates[0, :6] + 1j * camp.frequencies[0, :6]
    s1 = camp.growth_rates[1, :6] + 1j * camp.frequencies[1, :6]
    ref0 = np.repeat([-4.423835 + 87.257936j, -78.240826 + 292.422766j, -566.540378 + 648.581404j], 2)
    ref1 = np.array([-4.083081 + 85.965810j, -4.741740 + 88.414706j, -74.101769 + 263.786351j,
                     -78.810422 + 318.235036j, -402.590859 + 655.012043j, -667.237536 + 663.899669j])
    assert np.abs(s0 - ref0).max() <= 5e-6
    assert np.abs(s1 - ref1).max() <= 5e-6


def test_example_5_9_9_overhung_rotor():
    """5.9.9: one disk (350 mm) overhung at 1.5 m, bearings of 10 MN/m at 0 and 1.0 m: 90.14, 630.73, 830.43
    rad/s at rest; 76.19, 103.91, 565.99, 634.23, 647.75, 1174.2 at 4000 rpm (ROSS's test_examples.py, two
    decimals, the last one), to half the last digit."""
    disk = ("[{at: 1.5 m, mass: 51.52526111 kg, polar_inertia: 0.80508220 kg*m^2, "
            "diametral_inertia: 0.42358058 kg*m^2}]")
    ov = {"bodies.rotor.shapes.beam_fe.disks": disk, "forces.right.at1": "[1.0 m, 0, 0]",
          "forces.right.at2": "[1.0 m, 0, 0]", **_bearings(k="[0 N/m, 1e7 N/m, 1e7 N/m]")}
    camp = modes(flexmb.load(SCEN, overrides=ov), np.array([0.0, 4000 * RPM]), "inertial")
    rest, run = _lateral(camp, 0), _lateral(camp, 1)
    assert np.abs(rest - [90.14, 90.14, 630.73, 630.73, 830.43, 830.43]).max() <= 0.005
    assert np.abs(run[:5] - [76.19, 103.91, 565.99, 634.23, 647.75]).max() <= 0.005
    assert abs(run[5] - 1174.2) <= 0.05


def test_non_rotating_formulation_equals_the_rotating_frame_one_on_an_isotropic_rotor():
    """Damped, cross-coupled (skew, axisymmetric) bearings on the two-disk rotor: the eigenvalues of the
    non-rotating-frame model (the body-frame matrices turned by the spin: C − 2ΩM𝒥, K − ΩC𝒥 + Ω²M𝒥²) equal
    the rotating-frame eigenvalues shifted by the whirl sense times the speed (s ± iΩ), at 3000 rpm, to 1e-9
    relative; the force elements' matrices from their linearisation equal J_Pᵀ K J_P of the bearing points."""
    k = "[[0, 0, 0], [0, 1e6 N/m, 2e5 N/m], [0, -2e5 N/m, 1e6 N/m]]"
    sc = flexmb.load(SCEN, overrides=_bearings(k=k, c="[0, 2e3 N*s/m, 2e3 N*s/m]"))
    lin = Linearizer(sc)
    assert not lin.anisotropic
    w = 3000 * RPM
    s_fixed = lin.eigen_fixed(w)[0]
    s_body, sigma, bending = lin.eigen(w, structured=False)
    up = s_body.imag >= 0
    assert np.all(bending) and np.all(sigma != 0)
    shifted = s_body[up] + 1j * sigma[up] * w

    def fold(s):
        return np.sort_complex(np.where(s.imag < 0, np.conj(s), s))
    a, b = fold(s_fixed), fold(np.concatenate([shifted, shifted]))
    assert np.abs(a - b).max() <= 1e-9 * np.abs(a).max()
    # bushing to the world: generalized stiffness = Σ S_Pᵀ K S_P of the two points (body axes = world at angle 0)
    _, _, Ke = lin.element_matrices(0.0)
    shapes = lin.flex[0].shapes
    Kb = np.array([[0, 0, 0], [0, 1e6, 2e5], [0, -2e5, 1e6]])
    ref = sum(S.T @ Kb @ S for S in shapes.evaluate(np.array([[0, 0, 0], [1.5, 0, 0]])))
    assert np.abs(Ke - ref).max() <= 1e-8 * np.abs(ref).max()


def test_speed_dependent_bearing_table():
    """A bearing whose stiffness grows with speed (table 1 -> 3 MN/m from 0 to 6000 rpm): the frequencies at
    3000 rpm are those of constant 2 MN/m bearings (linear interpolation, 1e-10), and at 9000 rpm (beyond the
    table) those of 3 MN/m."""
    table = "{speeds: [0 rpm, 6000 rpm], kyy: [1e6 N/m, 3e6 N/m], kzz: [1e6 N/m, 3e6 N/m]}"
    ov = {"forces.left.table": table, "forces.right.table": table}
    sc = flexmb.load(SCEN, overrides=ov)
    got = modes(sc, np.array([3000 * RPM, 9000 * RPM]), "inertial")
    for i, k in ((0, "2e6"), (1, "3e6")):
        ref = modes(flexmb.load(SCEN, overrides=_bearings(k=f"[0 N/m, {k} N/m, {k} N/m]")),
                    got.speeds[i:i + 1], "inertial")
        a, b = _lateral(got, i, 8), _lateral(ref, 0, 8)
        assert np.abs(a - b).max() <= 1e-10 * b.max()


@pytest.mark.parametrize("table,key,message", [
    ("{speeds: [3000 rpm, 1000 rpm], kyy: [1e6 N/m, 2e6 N/m]}", "table.speeds", "expected strictly increasing speeds"),
    ("{speeds: [0 rpm, 1000 rpm], kyy: [1e6 N/m]}", "table.kyy", "expected a list of 2 values (one per speed)"),
    ("{speeds: [0 rpm, 1000 rpm], kyy: [1e6 N/m, 2 N*s/m]}", "table.kyy.1", "N/m"),
    ("{speeds: [0 rpm, 1000 rpm], kqq: [1e6 N/m, 2e6 N/m]}", "table.kqq", "unknown key 'kqq'"),
], ids=["not-increasing", "length", "unit", "entry"])
def test_bad_speed_tables_exit_2_with_one_line(tmp_path, capsys, table, key, message):
    text = SCEN.read_text().replace("../models/", str(ROOT / "models") + "/")
    text = text.replace("stiffness: [0 N/m, 1e6 N/m, 1e6 N/m]}\n  right", f"stiffness: [0 N/m, 1e6 N/m, 1e6 N/m],\n          table: {table}}}\n  right")
    p = tmp_path / "rotor.yaml"
    p.write_text(text)
    check_fails_in_one_line(capsys, p, "forces.left." + key, message)


JEFFCOTT = ROOT / "tests" / "data" / "jeffcott.yaml"


def test_unbalance_response_of_a_jeffcott_rotor_is_the_closed_form():
    """A 10 kg disk with a 0.1 mm unbalance at the middle of a light (1 kg/m³), very stiff shaft on two damped
    bearings (2 x 1e5 N/m, 2 x 100 N s/m): the disk's response is the Jeffcott rotor's
    U = m e Ω² / (k − M Ω² + i c Ω) (M the disk and shaft), forward and circular (U_z = −i U_y), from 95 to
    2860 rpm through the critical speed (1350 rpm), to 2e-6. With E = 2.11e16 Pa the shaft's own flexibility
    is 1e-8 of the bearings' (its remainder near the resonance, amplified by k/(cΩ) ≈ 7, is 7e-7); with
    E = 2.11e14 Pa it is 100 times more (5.8e-5), which is how the remainder is known to be that."""
    from flexmb.analysis.modes import unbalance_response
    sc = flexmb.load(JEFFCOTT, overrides={"bodies.rotor.material.youngs_modulus": "2.11e16 Pa",
                                          "bodies.rotor.material.shear_modulus": "8.12e15 Pa"})
    W = np.linspace(10, 300, 30)
    r = unbalance_response(sc, W)
    U = r.points["disk"]
    M = 10 + 1.0 * np.pi * 0.05 ** 2 / 4 * 0.5
    X = 10 * 1e-4 * W ** 2 / (2e5 - M * W ** 2 + 200j * W)
    assert np.abs(U[:, 1] / X - 1).max() <= 2e-6
    assert np.abs(U[:, 2] / (-1j * X) - 1).max() <= 2e-6
    assert np.abs(U[:, 0]).max() <= 1e-12 * np.abs(X).max()
    assert any("unbalance" in n for n in r.notes)


def _steady_error(overrides, speed=1000 * RPM, after=0.3):
    """Largest difference between the FFR time simulation's disk motion after ``after`` s and the unbalance
    response Re(U e^{iΩt}), relative to |U|."""
    from flexmb.analysis.modes import unbalance_response
    sc = flexmb.load(JEFFCOTT, overrides=overrides)
    U = unbalance_response(sc, [speed]).points["disk"][0]
    res = flexmb.simulate(sc)
    t = np.asarray(res.time)
    sel = t > after
    d = res.points["disk"].position[sel] - np.array([0.25, 0.0, 0.0])
    pred = np.real(U[None, :] * np.exp(1j * speed * t[sel])[:, None])
    return np.abs(d - pred).max() / np.abs(U).max(), res


def test_ffr_time_simulation_settles_on_the_non_rotating_unbalance_response():
    """The FFR formulation (body frame spinning at 1000 rpm, bearings as force elements to the world) run in time
    from rest (steel shaft, 2 x 1e5 N/m and 2 x 1000 N s/m bearings: exact propagation, time-invariant in the
    body frame) settles, after 0.3 s (the transient decays as e^{-ζωt}, ζω ≈ 56 1/s), on the steady whirl the
    non-rotating formulation predicts: the disk's world motion equals Re(U e^{iΩt}) to 1e-7 of |U|."""
    ov = {"bodies.rotor.material.youngs_modulus": "2.11e11 Pa", "bodies.rotor.material.shear_modulus": "8.12e10 Pa",
          "bodies.rotor.material.density": "7810 kg/m^3",
          "bodies.rotor.shapes.beam_fe.reduction": "{method: craig_bampton, interfaces: [0 m, 0.5 m], modes: 1}",
          **_bearings(c="[0, 1000 N*s/m, 1000 N*s/m]"), "solver.t_end": "0.5 s", "solver.output_step": "2e-4 s"}
    err, res = _steady_error(ov)
    assert res.extra["method"].startswith("exact"), res.extra["method"]
    assert err <= 1e-7, err


@pytest.mark.slow
def test_ffr_time_simulation_on_anisotropic_bearings_settles_on_the_non_rotating_response():
    """As above on anisotropic bearings (1e5 N/m in y, 2e5 in z: periodic in the body frame; DOP853 at rtol
    1e-10 integrates the FFR equations there, about 10 s): the elliptical steady whirl equals the non-rotating
    formulation's Re(U e^{iΩt}) to 1e-7 of |U| (4.8e-8 measured: the transient's remainder e^{-56·0.3})."""
    ov = {"bodies.rotor.material.youngs_modulus": "2.11e11 Pa", "bodies.rotor.material.shear_modulus": "8.12e10 Pa",
          "bodies.rotor.material.density": "7810 kg/m^3",
          "bodies.rotor.shapes.beam_fe.reduction": "{method: craig_bampton, interfaces: [0 m, 0.5 m], modes: 1}",
          **_bearings(k="[0, 1e5 N/m, 2e5 N/m]", c="[0, 1000 N*s/m, 1000 N*s/m]"),
          "solver.t_end": "0.5 s", "solver.rtol": "1e-10", "solver.output_step": "2e-4 s", "solver.method": "dop853"}
    err, res = _steady_error(ov)
    assert err <= 1e-7, err


def test_exact_propagation_in_the_non_rotating_frame_equals_the_ffr_time_integration():
    """The stepped rotor on anisotropic bearings at 6000 rpm with its unbalance (scenarios/stepped_rotor.yaml):
    ``auto`` propagates it exactly in the non-rotating frame (constant there, the unbalance a harmonic forcing at
    the spin; the rotor's own departure from axisymmetry, 8.5e-9 of its matrix, averaged), and that equals
    DOP853 on the rotating-frame FFR equations at rtol 1e-11 to 1e-8 of the largest coordinate over 0.02 s
    (3.8e-9 measured: the averaged departure and DOP853's error)."""
    ov = {"solver.t_end": "0.02 s"}
    a = flexmb.simulate(flexmb.load(ROOT / "scenarios" / "stepped_rotor.yaml", overrides=ov))
    b = flexmb.simulate(flexmb.load(ROOT / "scenarios" / "stepped_rotor.yaml",
                                    overrides={**ov, "solver.method": "dop853", "solver.rtol": "1e-11"}))
    assert a.extra["method"] == "exact" and a.extra["exact_frame"]["frame"] == "non-rotating"
    assert 1e-12 < a.extra["exact_frame"]["averaged_departure"] < 1e-7
    qa, qb = np.asarray(a.bodies["rotor"].q_f), np.asarray(b.bodies["rotor"].q_f)
    assert np.abs(qa - qb).max() <= 1e-8 * np.abs(qb).max()


def test_auto_keeps_a_run_up_on_anisotropic_bearings_off_exact_propagation():
    """A ramp in speed is time-varying in every frame: ``auto`` runs DOP853."""
    ov = {"solver.t_end": "0.002 s", "drivers.spin": "{ramp_exp: {final_speed: 6000 rpm, tau: 12 1/s}}"}
    res = flexmb.simulate(flexmb.load(ROOT / "scenarios" / "stepped_rotor.yaml", overrides=ov))
    assert res.extra["method"] == "dop853"


def test_fe_rotor_drawn_by_segment_with_its_disks():
    """The stepped rotor's surface: one tube per segment (its radius) and a disk per disk (radius and thickness
    of the solid disk of its inertia); the disks' vertices move rigidly with their section: S(P) = S(c) −
    [P − c]× Ψ(c) (c the disk's centre on the axis), to round-off."""
    from flexmb.model.build import build_model
    from flexmb.shapes.beam_fe import disk_size
    from flexmb.results.surface import body_mesh
    from flexmb.numerics.rotations import skew
    model = build_model(flexmb.load(ROOT / "scenarios" / "stepped_rotor.yaml"))
    b = model.bodies[0]
    mesh = body_mesh(b.spec)
    r = np.hypot(mesh.vertices[:, 1], mesh.vertices[:, 2])
    assert r.max() == pytest.approx(max(disk_size(d)[0] + np.hypot(*d.offset) for d in b.shapes.spec.disks), rel=1e-9)
    on_tube = r < 0.0401
    assert np.any(np.isclose(r[on_tube & (mesh.vertices[:, 0] < 0.1)], 0.02))        # journal, d = 40 mm
    assert np.any(np.isclose(r[on_tube & (mesh.vertices[:, 0] > 0.35) & (mesh.vertices[:, 0] < 0.85)], 0.04))
    S = b.shapes.evaluate(mesh.vertices)
    for d in b.shapes.spec.disks:
        rd, h = disk_size(d)
        sel = (np.abs(mesh.vertices[:, 0] - d.at) <= 0.5 * h + 1e-12) & (r > 0.0401)
        assert sel.sum() > 20
        c = np.array([d.at, *d.offset])
        Sc, Pc = b.shapes.evaluate(c[None])[0], b.shapes.rotations(c[None])[0]
        ref = np.array([Sc - skew(p - c) @ Pc for p in mesh.vertices[sel]])
        assert np.abs(S[sel] - ref).max() <= 1e-12 * np.abs(ref).max()


@pytest.mark.slow
def test_torque_driven_run_up_of_an_fe_rotor_closes_its_energy_balance():
    """The Jeffcott rotor of the unbalance tests (steel shaft, 1e5 N/m and 100 N s/m bearings) on an undriven spin
    joint run up from rest by a motor (stall 20 N m, no-load 3000 rpm) for 1 s, through its critical speed
    (1350 rpm): the speed is an outcome (about 2160 rpm at 1 s: the motor's exponential with I w0 / Ts = 0.79 s),
    the run is integrated (DOP853, about 18 s), and the
    energy balance (motor work = kinetic + strain + springs + dissipated) closes to 1e-6 of the work."""
    ov = {"bodies.rotor.material.youngs_modulus": "2.11e11 Pa", "bodies.rotor.material.shear_modulus": "8.12e10 Pa",
          "bodies.rotor.material.density": "7810 kg/m^3",
          "bodies.rotor.shapes.beam_fe.reduction": "{method: craig_bampton, interfaces: [0 m, 0.5 m], modes: 1}",
          "drivers": "{}", "forces.motor": "{type: motor, joint: spin, stall_torque: 20 N*m, no_load_speed: 3000 rpm}",
          "solver.t_end": "1 s", "solver.output_step": "1e-3 s", "solver.rtol": "1e-9"}
    res = flexmb.simulate(flexmb.load(JEFFCOTT, overrides=ov))
    assert res.extra["method"] == "dop853"
    w = np.asarray(res.joints["spin"].v).ravel()
    assert 2000 * RPM < w[-1] < 2300 * RPM and np.all(np.diff(w) > -1e-9)
    e = res.energy_summary()
    assert abs(e["balance_error"]) <= 1e-6 * abs(e["work"]), e


def test_fe_seed_shaft_whirls_as_the_analytic_one():
    """Campbell of the FE seed shaft (20 elements, scenarios/shaft_base_fe.yaml) against the analytic-mode model
    (rotary_inertia: consistent) at 0, 10000 and 25000 rpm, inertial frame: the bending whirl frequencies agree
    to the elements' discretisation error (2e-6 relative on the first pair, 2e-4 on the second: the h⁴ error
    of 20 cubic elements, 4e-7 and 7e-6 at rest)."""
    speeds = np.array([0.0, 10000, 25000]) * RPM
    fe = modes(flexmb.load(ROOT / "scenarios" / "shaft_base_fe.yaml"), speeds, "inertial")
    an = modes(flexmb.load(ROOT / "scenarios" / "shaft_base.yaml",
                           overrides={"bodies.shaft.shapes.beam_modes.rotary_inertia": "consistent"}), speeds,
               "inertial")
    for i in range(3):
        bend = fe.kinds[i] == "lateral"
        a, b = fe.frequencies[i][bend][:4], an.frequencies[i][an.kinds[i] == "lateral"][:4]
        rel = np.abs(a / b - 1)
        assert rel[:2].max() <= 2e-6 and rel[2:].max() <= 2e-4, (i, rel)


def test_critical_speed_map_varies_both_bearings_together():
    """``flexmb modes --vary 'forces.left.stiffness,forces.right.stiffness=...'`` sets both bearings to each value:
    at 1 MN/m the map's critical speeds are the single run's (829.9 and 2756.1 rpm for the 5.9.1 rotor), and
    they rise with the stiffness towards the pinned-shaft values."""
    from flexmb.analysis.sweep import modes_sweep
    ds, camps = modes_sweep(str(SCEN), "forces.left.stiffness,forces.right.stiffness", "1e5, 1e6, 1e8 N/m",
                            speeds=np.linspace(0, 4500, 46) * RPM, frame="inertial")
    first = [c.critical_speeds[0] / RPM for c in camps]
    assert first[1] == pytest.approx(829.9, abs=0.05) and camps[1].critical_speeds[1] / RPM == pytest.approx(2756.1, abs=0.05)
    assert first[0] < first[1] < first[2]
