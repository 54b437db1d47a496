"""What each shipped scenario's header says to expect, checked on the shipped file itself (so that a
header cannot drift from what the engine does). Quantities the header states as numbers are compared
with tolerances that match how the header states them ("about", rounded digits); the physics behind
them is tested against closed forms elsewhere. Long runs (a 200 s run-up, the 10-revolution slider
crank) are marked slow: they run in CI and can be skipped locally with -m "not slow"."""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

import flexmb

REPO = Path(__file__).resolve().parents[1]
RPM = 2 * math.pi / 60


def run(name, **over):
    return flexmb.simulate(flexmb.load(str(REPO / "scenarios" / f"{name}.yaml"), overrides=over or None))


def modes(name, speeds, frame="body"):
    return flexmb.modes(flexmb.load(str(REPO / "scenarios" / f"{name}.yaml")), speeds=speeds, frame=frame)


# ------------------------------------------------------------------------------ seed shaft, in time
@pytest.mark.parametrize("name,rpm,y1,y2,whirl", [
    ("shaft_const_2250", 2250, 0.250, 0.250, (20.2, 491.5, 787.8, 1259.1)),
    ("shaft_const_10000", 10000, 1.023, 0.256, (791.3, 1303.1, 23.7, 2070.7)),
    ("shaft_const_25000", 25000, 2.558, 0.639, (2362.1, 2873.9, 1594.5, 3641.5)),
])
def test_constant_speed_amplitudes_and_whirl(name, rpm, y1, y2, whirl):
    """Shaft-frame amplitude q0 max(1, w/w_n) per mode (mm, 3 digits as printed), z follows, axial.1
    stays zero; the shaft-frame whirl frequencies |w_n,k - w| and w_n,k + w (rad/s, 0.1 as printed)."""
    m = run(name, **({"solver.t_end": "0.2 s"} if rpm == 2250 else {})).max_abs()["shaft"]
    if rpm != 2250:
        assert m["y.1"] * 1e3 == pytest.approx(y1, abs=1e-3) and m["y.2"] * 1e3 == pytest.approx(y2, abs=1e-3)
        assert m["z.1"] == pytest.approx(m["y.1"], rel=1e-3)
    else:
        assert m["y.1"] * 1e3 == pytest.approx(y1, abs=1e-3) and m["y.2"] * 1e3 == pytest.approx(y2, abs=1e-3)
    assert m["axial.1"] < 1e-12
    f = modes(name, [rpm * RPM]).frequencies[0]
    for w in whirl:
        assert np.min(np.abs(f - w)) < 0.06, (w, f)


def test_ramp_keeps_the_initial_deflection():
    """Spun up from rest: the start is a plain vibration, the amplitude stays about 0.25 mm."""
    m = run("shaft_ramp_10000").max_abs()["shaft"]
    assert m["y.1"] * 1e3 == pytest.approx(0.25, abs=5e-3) and m["y.2"] * 1e3 == pytest.approx(0.25, abs=5e-3)


def test_single_plane_diverges_as_cosh():
    res = run("shaft_single_plane")
    assert res["shaft"].coordinate("y.1")[-1] / 0.25e-3 == pytest.approx(4543, rel=2e-3)
    g = modes("shaft_single_plane", [3000 * RPM]).growth_rates[0]
    assert np.nanmax(g) == pytest.approx(182.3, abs=0.05)


def test_internal_damping_onset_and_growth():
    """Unstable above 3054 rpm; at 4000 rpm the forward whirl grows at about 2.0 1/s, visibly in time."""
    g = lambda rpm: np.nanmax(modes("shaft_internal_damping", [rpm * RPM]).growth_rates[0])   # noqa: E731
    assert g(3000) < 0 < g(3110)
    rate = g(4000)
    assert rate == pytest.approx(2.0, abs=0.05)
    res = run("shaft_internal_damping", **{"solver.t_end": "1 s"})
    y = np.abs(res["shaft"].coordinate("y.1"))
    grown = y[-250:].max() / y[:250].max()       # the envelopes 0.95 s apart
    assert grown == pytest.approx(math.exp(rate * 0.95), rel=0.15)


@pytest.mark.slow
def test_unbalance_run_up_peaks_then_self_centres():
    res = run("shaft_unbalance_runup")
    y = res["shaft"].coordinate("y.1")
    k = int(np.argmax(np.abs(y)))
    assert 0.55 < res.time[k] < 0.7                          # the critical speed, about 0.6 s
    assert y[-2500:].mean() * 1e3 == pytest.approx(-0.013, abs=0.002)


# ------------------------------------------------------------------------------ seed shaft, modes
def test_campbell_critical_speeds_and_rotary_inertia():
    camp = modes("campbell_seed", np.linspace(0, 25000 * RPM, 26), frame="inertial")
    crit = np.array(camp.critical_speeds) / RPM
    np.testing.assert_allclose(crit, [2443, 9773, 21990], atol=0.6)
    assert np.nanmax(camp.growth_rates) < 1e-6
    lin = modes("campbell_rotary_linear", [25000 * RPM], "inertial").frequencies[0]
    con = modes("campbell_rotary_consistent", [25000 * RPM], "inertial").frequencies[0]
    cla = modes("campbell_classical", [25000 * RPM], "inertial").frequencies[0]
    np.testing.assert_allclose(con, cla, rtol=1e-9)            # 'identical'
    ok = ~np.isnan(lin)
    assert (con[0] - lin[0]) / con[0] == pytest.approx(0.013, abs=0.002)   # 'about 1.3 % low' on mode 1
    assert np.all(lin[ok] <= con[ok] * (1 + 1e-12))


def test_free_tube_frequency_and_invariants():
    res = run("free_tube")
    assert res.energy_summary()["balance_error_relative"] < 1e-11
    from flexmb.run.engine import prepare
    from flexmb.bodies.ffr import first_frequency
    model, _, _ = prepare(flexmb.load(str(REPO / "scenarios" / "free_tube.yaml")))
    assert first_frequency(model.body("tube").dyn.inv) == pytest.approx(1.86e3, rel=0.01)


def test_base_excitation_does_not_force_the_even_modes():
    """y.2 (S̄ = 0) moves the same with and without the 1000 Hz base."""
    on = run("shaft_base", **{"solver.t_end": "0.05 s"})
    off = run("shaft_base", **{"solver.t_end": "0.05 s", "drivers.base": "{speed: 0 m/s}"})
    np.testing.assert_allclose(on["shaft"].coordinate("y.2"), off["shaft"].coordinate("y.2"), atol=1e-12)
    assert np.abs(on["shaft"].coordinate("y.1") - off["shaft"].coordinate("y.1")).max() > 1e-6


# ------------------------------------------------------------------------------ multibody
def test_arm_link_fall_claims():
    res = run("arm_link_fall", **{"solver.t_end": "0.5 s"})
    k25, k50 = np.searchsorted(res.time, [0.25, 0.5])
    assert res.joints["shoulder"].q[k50, 0] == pytest.approx(1.2, abs=0.05)
    assert res.joints["elbow"].q[k25, 0] == pytest.approx(-0.6, abs=0.05)
    assert np.abs(res.points["tip"].displacement[:k50 + 1, 2]).max() == pytest.approx(2e-3, rel=0.15)
    assert res.energy_summary()["balance_error_relative"] < 1e-11


SIMEON_T01 = {"phi2": -0.3311734988256260, "x3": 0.1697373328427860, "q1": 1.893192899613509e-4,
              "q2": 2.375751249879174e-5}
"""The Test Set's reference at t = 0.1 s (MEBDFI, tolerance 1e-14; Mazzia, Magherini et al., Test Set for
IVP Solvers, Univ. Bari, 2006: problem 'crank', solution components 2, 3, 4, 5)."""

SIMEON_TRAJECTORY = [(0.01, 8.319205e-4), (0.03, -5.000324e-4), (0.05, 1.273943e-3), (0.08, -1.463241e-3)]
"""Midpoint deflection q1 (m) of the Test Set model at other times, from a re-implementation of the Test Set's
equations (its code, crank.f RESMBS) that reproduces the reference above to 1e-11: not published numbers."""


def test_slider_crank_against_the_test_set():
    """The axially rigid rod here differs from the Test Set's rod (2 axial nodes, and an axial mass 15 times
    the consistent one) by its axial flexibility, which shortens the Test Set's rod by ~8e-6 m at 0.1 s:
    rod angle and slider position agree to 2e-5; the midpoint deflection, whose peak is 1.65 mm, to 1.5e-6 m
    (0.1 % of the peak; its value at 0.1 s is near a zero crossing, 11 % of the peak, so the comparison is
    absolute); the second modal amplitude to 2e-6 m."""
    res = run("slider_crank")
    k = len(res.time) - 1
    phi2 = 150.0 * res.time[k] + res.joints["crank_pin"].q[k, 0]
    phi2 = (phi2 + math.pi) % (2 * math.pi) - math.pi
    assert abs(phi2 - SIMEON_T01["phi2"]) < 2e-5
    assert abs(res.joints["slide"].q[k, 0] - SIMEON_T01["x3"]) < 2e-5
    q = res["rod"].q_f
    assert abs(q[k, 0] - SIMEON_T01["q1"]) < 1.5e-6 and abs(q[k, 1] - SIMEON_T01["q2"]) < 2e-6
    for t, q1 in SIMEON_TRAJECTORY:
        assert abs(q[np.searchsorted(res.time, t - 1e-9), 0] - q1) < 1.5e-6
    assert np.abs(q[:, 0]).max() == pytest.approx(1.6515e-3, rel=2e-3)
    # the rod's middle point recorded in the results is the first mode's amplitude (sin(pi/2) = 1)
    np.testing.assert_allclose(res.points["rod_middle"].displacement[:, 1], q[:, 0], atol=1e-15)


def test_slider_crank_equals_the_test_sets_equations():
    """The general engine (Pinocchio tree, FFR rod, planar revolute constraint, Lagrange multipliers,
    projection) against the Test Set's own reduced equations for this mechanism written out in
    tests/reference/slider_crank_testset.py (the same physics: chord frame, two pinned lateral modes, no
    axial coordinate), from the same consistent state: equal to 1e-11 of each coordinate's range over
    0.1 s (both at rtol 1e-11; measured 1e-14 relative on the angle)."""
    from reference.slider_crank_testset import simulate
    res = run("slider_crank", **{"solver.rtol": "1e-11"})
    t = res.time
    ours = np.column_stack([150.0 * t + res.joints["crank_pin"].q[:, 0], res.joints["slide"].q[:, 0],
                            res["rod"].q_f, 150.0 + res.joints["crank_pin"].v[:, 0], res.joints["slide"].v[:, 0],
                            res["rod"].q_f_dot])
    ref = simulate(t, ours[0])
    for j in range(4):
        assert np.abs(ours[:, j] - ref[:, j]).max() < 1e-11 * np.ptp(ref[:, j]), j


@pytest.mark.slow
def test_slider_crank_drift_over_ten_revolutions():
    """10 crank revolutions (0.419 s) at rtol 1e-8: the constraint drift before each projection stays below
    1e-9 m (positions) and 1e-6 m/s (velocities): the projection after every step keeps the index-1
    equations on the manifold instead of letting the drift grow; the energy balance closes (the driver's
    work is the kinetic and strain energy)."""
    res = run("slider_crank", **{"solver.t_end": f"{10 * 2 * math.pi / 150} s", "solver.rtol": "1e-8",
                                 "solver.output_step": "2e-4 s"})
    d = res.extra["constraint_drift"]
    assert d["max_position"] < 1e-9 and d["max_velocity"] < 1e-6, d
    assert d["projections"] > 1000
    e = res.energy_summary()
    assert e["balance_error_relative"] < 1e-6, e


@pytest.mark.slow
@pytest.mark.parametrize("name", ["rotor_sommerfeld_pass", "rotor_sommerfeld_stall"])
def test_sommerfeld_rotor(name):
    """Pass: through the critical speed (12.65 rad/s) at about 11 s, whirl peak about 31 mm, 25.2 rad/s by
    100 s. Stall: caught below it at 12.25 rad/s, where the whirl radius equals the steady forced response
    U W² / |k − M W² + i c W| of the Jeffcott rotor (2 %). Both close their energy balance."""
    res = run(name)
    w = res.joints["spin"].v[:, 0]
    r = np.hypot(res.joints["shift_y"].q[:, 0], res.joints["shift_z"].q[:, 0])
    t = res.time
    wn = math.sqrt(1600 / 10)
    assert wn == pytest.approx(12.65, abs=0.01)
    if name.endswith("pass"):
        t_cross = t[np.argmax(w > wn)]
        assert 9.5 < t_cross < 12.5
        assert r.max() * 1e3 == pytest.approx(31, abs=3)
        assert w[np.searchsorted(t, 100)] == pytest.approx(25.2, abs=0.1)
    else:
        assert w.max() < wn
        W = w[np.searchsorted(t, 50):]
        assert np.ptp(W) < 0.05 and W.mean() == pytest.approx(12.25, abs=0.05)
        U, M, k, c = 10 * 2e-3, 10.0, 1600.0, 2 * 2.53
        Wm = W.mean()
        A = U * Wm ** 2 / abs(k - M * Wm ** 2 + 1j * c * Wm)
        assert r[-1000:].mean() == pytest.approx(A, rel=0.02)
        assert r[-1000:].mean() * 1e3 == pytest.approx(26, abs=1)
        T_vib = U ** 2 * wn ** 3 / (2 * c)
        assert T_vib == pytest.approx(0.080, abs=0.002)
    assert res.energy_summary()["balance_error_relative"] < 1e-5


@pytest.mark.slow
def test_shaft_motor_run_up():
    """The speed follows the motor's exponential (time constant 1.0 s) to 1 %, passes 2443 rpm at about
    0.96 s; the largest |y.1| (about 0.18 mm) comes just after the passage, near 2700 rpm."""
    res = run("shaft_motor_runup")
    w = res.joints["spin"].v[:, 0]
    t = res.time
    from flexmb.run.engine import prepare
    model, _, _ = prepare(flexmb.load(str(REPO / "scenarios" / "shaft_motor_runup.yaml")))
    I = model.body("shaft").dyn.mass_matrix(np.zeros(model.n_f))[3, 3]
    w0, Ts = 4000 * RPM, 0.05
    assert I * w0 / Ts == pytest.approx(1.0, abs=0.05)
    ref = w0 * (1 - np.exp(-t * Ts / (I * w0)))
    assert np.abs(w - ref).max() < 0.01 * w0
    assert t[np.argmax(w > 2443 * RPM)] == pytest.approx(0.96, abs=0.03)
    y = res["shaft"].coordinate("y.1")
    k = int(np.argmax(np.abs(y)))
    assert abs(y[k]) * 1e3 == pytest.approx(0.18, abs=0.03) and 2500 < w[k] / RPM < 2900
    assert res.energy_summary()["balance_error_relative"] < 1e-8


def test_rotating_blade_fan_plot_claims():
    """rotating_blade.yaml's header: first flapwise 3.3 Hz at rest, 11.8 Hz at 600 rpm, above 1P throughout
    and crossing 4P, 3P, 2P at 51, 71, 121 rpm (to the rpm); first chordwise 32.9 Hz at rest, 33.4 Hz at
    600 rpm. Run in time at 300 rpm from a flapwise tip deflection, the tip swings at the stiffened flapwise
    frequency of ``flexmb modes`` (zero crossings over 2 s; 1 %)."""
    sc = flexmb.load(str(REPO / "scenarios" / "rotating_blade.yaml"))
    speeds = np.linspace(0.0, 600.0, 601) * 2 * np.pi / 60
    camp = flexmb.modes(sc, speeds=speeds)
    flap = np.array([[f for f, p in zip(F, P) if p == "out-of-plane"][0] for F, P in zip(camp.frequencies, camp.planes)])
    chord = np.array([[f for f, p in zip(F, P) if p == "in-plane"][0] for F, P in zip(camp.frequencies, camp.planes)])
    hz = 1 / (2 * np.pi)
    assert (flap[0] * hz, flap[-1] * hz) == (pytest.approx(3.3, abs=0.05), pytest.approx(11.8, abs=0.05))
    assert (chord[0] * hz, chord[-1] * hz) == (pytest.approx(32.9, abs=0.05), pytest.approx(33.4, abs=0.05))
    assert np.all(flap[1:] > speeds[1:])
    for k, rpm in ((4, 51), (3, 71), (2, 121)):
        d = flap - k * speeds
        i = np.flatnonzero(d[:-1] * d[1:] < 0)
        assert len(i) == 1 and abs(speeds[i[0]] * 60 / (2 * np.pi) - rpm) <= 1.0
    r = flexmb.simulate(sc)
    z = r.points["tip"].displacement[:, 2]
    cross = r.time[np.flatnonzero(np.diff(np.sign(z)) != 0)]
    f300 = flexmb.modes(sc, speeds=[300 * 2 * np.pi / 60])
    f_flap = [f for f, p in zip(f300.frequencies[0], f300.planes[0]) if p == "out-of-plane"][0]
    assert 1 / (2 * np.mean(np.diff(cross))) == pytest.approx(f_flap * hz, rel=0.01)


@pytest.mark.parametrize("name,hz", [("hanging_rod", 0.425), ("standing_rod", 0.132)])
def test_hanging_and_standing_rod_frequencies(name, hz):
    """The rods' headers: first frequency 0.425 Hz hanging, 0.132 Hz standing (0.315 Hz without gravity),
    from the tip's zero crossings over the 20 s run (0.005 Hz: the crossings are sampled every 0.01 s)."""
    r = flexmb.simulate(flexmb.load(str(REPO / "scenarios" / f"{name}.yaml")))
    y = r.points["tip"].displacement[:, 1]
    cross = r.time[np.flatnonzero(np.diff(np.sign(y)) != 0)]
    assert 1 / (2 * np.mean(np.diff(cross))) == pytest.approx(hz, abs=0.005)


# ------------------------------------------------------------------------------ finite-element rotors
def test_fe_seed_shaft_follows_the_analytic_one():
    """shaft_base_fe.yaml's header: over 0.5 s the 20-element shaft's y.1 and y.2 differ from the analytic-mode
    model (rotary_inertia: consistent) by about 5e-5 and 3e-3 of their amplitude (stated to one digit)."""
    fe = np.asarray(run("shaft_base_fe").bodies["shaft"].q_f)
    ref = np.asarray(run("shaft_base", **{"bodies.shaft.shapes.beam_modes.rotary_inertia": "consistent"})
                     .bodies["shaft"].q_f)
    rel = np.abs(fe - ref).max(0) / np.abs(ref).max(0)
    assert 4e-5 <= rel[1] <= 6e-5 and 2.5e-3 <= rel[2] <= 3.5e-3, rel


def test_stepped_rotor_claims():
    """stepped_rotor.yaml's header: first pair 280.1 / 295.4 rad/s at rest, critical speeds 2675 (nearly linear, in
    z), 2821, 7870 and 9160 rpm, the unbalance response on the disks peaking at 2821 rpm at about 4.9 mm; in time,
    the disks' whirl about 0.09 mm at 6000 rpm (exact propagation in the non-rotating frame)."""
    from flexmb.analysis.modes import unbalance_response
    sc = flexmb.load(str(REPO / "scenarios" / "stepped_rotor.yaml"))
    camp = flexmb.modes(sc, frame="inertial")
    assert camp.frequencies[0, :2] == pytest.approx([280.1, 295.4], abs=0.05)
    assert np.array(camp.critical_speeds) / RPM == pytest.approx([2675, 2821, 7870, 9160], abs=0.5)
    r = unbalance_response(sc, np.linspace(2000, 3500, 1501) * RPM)
    amp = np.abs(r.points["disk1"][:, 1])
    assert r.speeds[np.argmax(amp)] / RPM == pytest.approx(2821, abs=1) and 4.85e-3 <= amp.max() <= 4.95e-3
    res = run("stepped_rotor")
    assert res.extra["method"] == "exact" and res.extra["exact_frame"]["frame"] == "non-rotating"
    p = res.points["disk1"].position[np.asarray(res.time) > 0.1]
    assert 0.085e-3 <= np.ptp(p[:, 1]) / 2 <= 0.095e-3


def test_stepped_rotor_on_a_shaken_base_claims():
    """stepped_rotor_base.yaml's header: relative to the housing the disks move up to about 0.8 mm in y over
    0.1-0.2 s, 16 times the housing's 0.05 mm (exact propagation in the non-rotating frame)."""
    res = run("stepped_rotor_base")
    assert res.extra["exact_frame"]["frame"] == "non-rotating"
    t = np.asarray(res.time)
    sel = t > 0.1
    rel = res.points["disk1"].position[sel, 1] - np.asarray(res.bodies["housing"].position)[sel, 1]
    housing = np.ptp(np.asarray(res.bodies["housing"].position)[sel, 1]) / 2
    assert housing == pytest.approx(5e-5, rel=1e-6)
    assert 0.75e-3 <= np.ptp(rel) / 2 <= 0.85e-3
    assert 15 <= np.ptp(rel) / 2 / housing <= 17
