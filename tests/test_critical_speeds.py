"""Critical speeds that tell the truth: every 1x crossing of a whirl branch the unbalance can excite, found by
following each branch by eigenvector continuity (MAC), each with its damping ratio, log decrement and whirl
ellipse, and none where no eigenvalue is on the 1x line.

Before, the k-th forward frequency in sorted order was followed: where a real (overdamped) pair turned complex
the count of eigenvalues with Im >= 0 jumped, the sorted index shifted and the root finder converged on the jump
(spurious critical speeds, ROSS's compressor_example: 397.98, 415.96, 483.87 rad/s); and on anisotropic bearings a
crossing whose whirl came out backward was dropped although the unbalance excites it (a Bode peak not listed)."""
from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import flexmb
from flexmb.analysis.modes import Linearizer, modes, unbalance_response

ROOT = Path(__file__).resolve().parents[1]
RPM = 2 * np.pi / 60
TWO_DISKS = ROOT / "scenarios" / "rotor_two_disks.yaml"

# The two-disk rotor on strongly damped (1e5 N s/m, overdamped bearing modes: 2 sqrt(k m) ~ 1.3e4 N s/m),
# cross-coupled (k_yz = -k_zy = 0.5 MN/m) anisotropic (1 and 0.6 MN/m) bearings: the non-rotating formulation,
# and real eigenvalue pairs that turn complex across 0-6000 rpm (the count of eigenvalues with Im > 0 changes).
OVERDAMPED = {f"forces.{side}.{key}": value for side in ("left", "right") for key, value in (
    ("stiffness", "[[0, 0, 0], [0, 1e6 N/m, 5e5 N/m], [0, -5e5 N/m, 0.6e6 N/m]]"),
    ("damping", "[[0, 0, 0], [0, 1e5 N*s/m, 0], [0, 0, 1e5 N*s/m]]"))}


def _oscillating(lin, w):
    """Eigenvalues of the non-rotating-frame model at speed w with Im > 0 (independent of the tracking: numpy's
    eigvals of the state matrix)."""
    s = np.linalg.eigvals(lin.fixed_frame_model(float(w)).state_matrix())
    return s[s.imag > 0]


def test_overdamped_cross_coupled_rotor_reports_only_true_crossings():
    """Every critical speed Omega has an eigenvalue with |Im(lambda) - Omega| <= 1e-7 Omega there (the crossing is
    refined to 1e-10 of the speed; 1e-7 leaves room for the slope of the branch), and every 1x crossing is found:
    the number of modes above the 1x line, counted on a 4x finer grid without any branch following, changes by as
    many crossings (up or down) as are listed plus those noted as not excitable. The feature that broke the sorted
    index is there: the count of oscillating eigenvalues changes over the range. On d1e82f9 the list held speeds
    (10.95, 25.56 rad/s) 6 and 21 rad/s away from every eigenvalue."""
    sc = flexmb.load(TWO_DISKS, overrides=OVERDAMPED)
    speeds = np.linspace(0.0, 6000 * RPM, 61)
    camp = modes(sc, speeds, "inertial")
    lin = Linearizer(sc)
    assert lin.anisotropic
    counts = {len(_oscillating(lin, w)) for w in speeds}
    assert len(counts) > 1                           # real pairs turn complex across the speed range
    assert camp.critical_speeds
    for c in camp.critical_speeds:
        s = _oscillating(lin, c)
        assert np.min(np.abs(s.imag - c)) <= 1e-7 * c, c
    fine = np.linspace(0.0, 6000 * RPM, 241)
    above = []
    for w in fine:
        s = lin.eigen_fixed(float(w))                # (s, sigma, bending): bending modes only, as the search
        above.append(int(((s[0].imag > w) & (s[0].imag > 0) & s[2]).sum()))
    changes = int(np.abs(np.diff(above)).sum())
    noted = sum(int(n.split(" crossing")[0]) for n in camp.notes if "the unbalance cannot excite" in n)
    assert changes == len(camp.critical_speeds) + noted
    assert not any("could not be followed" in n for n in camp.notes)


def test_each_critical_speed_has_its_damping_from_the_eigenvalue_there():
    """The damping ratio and log decrement of each critical speed are those of the eigenvalue on the 1x line there
    (zeta = -Re/|lambda|, delta = -2 pi Re/Im, to 1e-6); too damped to matter exactly where zeta > 0.2 (API 684's
    amplification factor 1/(2 zeta) < 2.5), and the overdamped rotor has such speeds (flagged) and others."""
    from flexmb.analysis.modes import TOO_DAMPED
    sc = flexmb.load(TWO_DISKS, overrides=OVERDAMPED)
    camp = modes(sc, np.linspace(0.0, 6000 * RPM, 61), "inertial")
    lin = Linearizer(sc)
    assert len(camp.critical) == len(camp.critical_speeds)
    for c in camp.critical:
        s = _oscillating(lin, c.speed)
        lam = s[np.argmin(np.abs(s.imag - c.speed))]
        assert c.damping_ratio == pytest.approx(-lam.real / abs(lam), rel=1e-6, abs=1e-12)
        assert c.log_decrement == pytest.approx(-2 * np.pi * lam.real / lam.imag, rel=1e-6, abs=1e-12)
        assert c.too_damped == (c.damping_ratio > TOO_DAMPED) and c.amplification_factor == pytest.approx(
            1 / (2 * c.damping_ratio))
        assert 0 <= c.forward_part <= 1 and 0 <= c.ellipticity <= 1 and c.direction in ("forward", "backward")
    assert {c.too_damped for c in camp.critical} == {True, False}
    assert TOO_DAMPED == 0.2


JEFFCOTT = """\
name: orthotropic_jeffcott
bodies:
  rotor:
    kind: flexible
    material: {youngs_modulus: 2.11e16 Pa, shear_modulus: 8.12e15 Pa, density: 1 kg/m^3}
    shapes:
      beam_fe:
        theory: timoshenko
        segments: [{length: 0.5 m, section: {circle: {diameter: 0.05 m}}, elements: 4}]
        disks: [{at: 0.25 m, mass: 10 kg, polar_inertia: 0.05 kg*m^2, diametral_inertia: 0.03 kg*m^2,
                 offset: [0.1 mm, 0]}]
        reduction: {method: craig_bampton, interfaces: [0 m, 0.5 m], modes: 2}
joints:
  spin: {type: revolute, axis: x, parent: world, child: rotor}
drivers:
  spin: {speed: 1000 rpm}
forces:
  left:  {type: bushing, body1: rotor, at1: [0, 0, 0], body2: world, at2: [0, 0, 0],
          stiffness: [0, 1e5 N/m, 2e5 N/m], damping: [0, 20 N*s/m, 20 N*s/m]}
  right: {type: bushing, body1: rotor, at1: [0.5 m, 0, 0], body2: world, at2: [0.5 m, 0, 0],
          stiffness: [0, 1e5 N/m, 2e5 N/m], damping: [0, 20 N*s/m, 20 N*s/m]}
outputs: {points: {disk: {body: rotor, at: [0.25 m, 0, 0]}}}
modes: {speeds: "0:3000:301 rpm", frame: inertial}
solver: {t_end: 0.1 s, output_step: 1e-4 s}
"""


def test_orthotropic_jeffcott_lists_both_crossings_and_every_bode_peak(tmp_path):
    """A disk in the middle of a stiff light shaft on orthotropic bearings (k_y = 2 x 1e5, k_z = 2 x 2e5 N/m, c =
    2 x 20 N s/m): the translations are single-degree-of-freedom oscillators, untouched by the gyroscopic tilt
    (the disk sits at the middle), lambda = -zeta w_n + i w_n sqrt(1 - zeta^2) with w_n = sqrt(2k/m), zeta =
    2c / (2 sqrt(2 k m)). Both 1x crossings w_n sqrt(1 - zeta^2) are critical speeds (to 1e-6 relative: the shaft's
    flexibility k/k_shaft ~ 1e-7), with that zeta (1e-6) and a linear whirl (ellipse axes ratio below 1e-6, half
    forward); and every peak of the unbalance response at the disk (y and z) lies within one grid step (10 rpm)
    of a listed critical speed. On d1e82f9 one of the two (its linear whirl labelled backward) was left out."""
    p = tmp_path / "jeffcott.yaml"
    p.write_text(JEFFCOTT)
    sc = flexmb.load(p)
    camp = modes(sc)
    m = 10.0 + np.pi * 0.05 ** 2 / 4 * 0.5
    expect = []
    for k in (1e5, 2e5):
        wn = np.sqrt(2 * k / m)
        zeta = 2 * 20.0 / (2 * np.sqrt(2 * k * m))
        expect.append((wn * np.sqrt(1 - zeta ** 2), zeta))
    for w, zeta in expect:
        assert np.min(np.abs(np.array(camp.critical_speeds) - w)) <= 1e-6 * w, (w, camp.critical_speeds)
    for w, zeta in expect:
        c = min(camp.critical, key=lambda c: abs(c.speed - w))
        assert c.damping_ratio == pytest.approx(zeta, rel=1e-6)
        assert c.nearly_linear and c.ellipticity <= 1e-6 and c.forward_part == pytest.approx(0.5, abs=1e-6)
        assert not c.too_damped
    resp = unbalance_response(sc, camp.speeds)
    step = camp.speeds[1] - camp.speeds[0]
    peaks = []
    for axis in (1, 2):
        a = np.abs(resp.points["disk"][:, axis])
        peaks += list(camp.speeds[1:-1][(a[1:-1] > a[:-2]) & (a[1:-1] > a[2:])])
    assert len(peaks) >= 2
    for w in peaks:
        assert np.min(np.abs(np.array(camp.critical_speeds) - w)) <= step, (w, camp.critical_speeds)


def test_stepped_rotor_lists_the_bode_peak_of_its_lower_split_mode():
    """The shipped stepped rotor on anisotropic bearings: its unbalance response peaks in z at about 2674 rpm (the
    lower mode of the first split pair, a nearly linear whirl whose sense comes out backward), which the list left
    out; now each peak of the disks' response (y and z, over 500-10000 rpm) is within 1 % of a listed critical speed
    (the peaks of a damped multi-mode response sit near, not on, the crossings)."""
    sc = flexmb.load(ROOT / "scenarios" / "stepped_rotor.yaml")
    camp = modes(sc, np.linspace(0, 10000, 201) * RPM, "inertial")
    speeds = np.linspace(500, 10000, 1901) * RPM
    resp = unbalance_response(sc, speeds)
    crit = np.array(camp.critical_speeds)
    for name in ("disk1", "disk2"):
        for axis in (1, 2):
            a = np.abs(resp.points[name][:, axis])
            big = (a[1:-1] > a[:-2]) & (a[1:-1] > a[2:]) & (a[1:-1] > 0.05 * a.max())
            for w in speeds[1:-1][big]:
                assert np.min(np.abs(crit - w)) <= 0.01 * w, (name, axis, w / RPM, crit / RPM)
    lows = [c for c in camp.critical if abs(c.speed / RPM - 2675) < 5]
    assert len(lows) == 1 and lows[0].nearly_linear and lows[0].forward_part > 0.3


def test_cli_prints_and_writes_the_damping_of_each_critical_speed(tmp_path):
    """The table gives each critical speed with its damping ratio, log decrement, amplification factor and whirl
    (too damped ones said so); --json keeps critical_speeds_rad_s and adds critical_speeds with those fields."""
    p = tmp_path / "jeffcott.yaml"
    p.write_text(JEFFCOTT.replace("20 N*s/m", "1500 N*s/m"))  # translations: zeta 1.06 (no whirl), 0.75 (too damped)
    out = subprocess.run([sys.executable, "-m", "flexmb", "modes", str(p)], capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    assert "damping ratio" in out.stdout and "log dec." in out.stdout
    rows = [ln for ln in out.stdout.splitlines() if ln.strip()[:1].isdigit() and ("forward" in ln or "backward" in ln)]
    assert rows and any(ln.endswith(", too damped to matter") for ln in rows)
    js = subprocess.run([sys.executable, "-m", "flexmb", "modes", str(p), "--json"], capture_output=True, text=True)
    data = json.loads(js.stdout)
    crit = data["critical_speeds"]
    assert [c["speed_rad_s"] for c in crit] == data["critical_speeds_rad_s"] and crit
    for c in crit:
        assert set(c) >= {"speed_rad_s", "speed_rpm", "damping_ratio", "log_decrement", "amplification_factor",
                          "direction", "ellipticity", "forward_part", "nearly_linear", "too_damped"}
        assert c["too_damped"] == (c["damping_ratio"] > 0.2)
    assert any(c["too_damped"] for c in crit)
