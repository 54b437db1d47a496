"""A rotor off axisymmetry by less than UNBALANCE_LIMIT (1 %, relative) is taken as its axisymmetric part plus
the unbalance (README, "The non-rotating formulation"), whatever its reduction; beyond, it is refused in one line
naming the departure. One criterion (``Linearizer.departure``): before, the matrices were averaged only above
1e-9 while the check after tested twice the departure against the same 1e-9, so departures between 0.5e-9 and
1e-9 were neither averaged nor accepted (``rotor_two_disks.yaml`` with 0.03 mm on disk 1; a 20 kg overhung disk
with 0.01 mm under ``reduction: {method: modes}``), and smaller ones were taken without a word."""
from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import flexmb
from flexmb.analysis.modes import Linearizer, modes

ROOT = Path(__file__).resolve().parents[1]
RPM = 2 * np.pi / 60
TWO_DISKS = ROOT / "scenarios" / "rotor_two_disks.yaml"
DISKS = ("[{{at: 0.5 m, mass: 32.58972765 kg, polar_inertia: 0.32956362 kg*m^2, diametral_inertia: 0.17808928 kg*m^2,"
         " offset: [{} mm, 0]}}, {{at: 1.0 m, mass: 51.52526111 kg, polar_inertia: 0.80508220 kg*m^2, "
         "diametral_inertia: 0.42358058 kg*m^2}}]")

OVERHUNG = """\
name: overhung
bodies:
  rotor:
    kind: flexible
    material: {youngs_modulus: 211e9 Pa, shear_modulus: 81.2e9 Pa, density: 7810 kg/m^3}
    shapes:
      beam_fe:
        theory: timoshenko
        segments: [{length: 1.0 m, section: {circle: {diameter: 0.05 m}}, elements: 8}]
        disks: [{at: 1.0 m, mass: 20 kg, polar_inertia: 0.2 kg*m^2, diametral_inertia: 0.11 kg*m^2, offset: [0, 0]}]
        reduction: {method: modes, modes: 4}
joints:
  spin: {type: revolute, axis: x, parent: world, child: rotor}
drivers:
  spin: {speed: 4000 rpm}
forces:
  left:  {type: bushing, body1: rotor, at1: [0, 0, 0], body2: world, at2: [0, 0, 0], stiffness: [0 N/m, 1e7 N/m, 1e7 N/m]}
  right: {type: bushing, body1: rotor, at1: [0.625 m, 0, 0], body2: world, at2: [0.625 m, 0, 0],
          stiffness: [0 N/m, 1e7 N/m, 1e7 N/m]}
outputs: {points: {disk: {body: rotor, at: [1.0 m, 0, 0]}}}
modes: {speeds: "0:6000:7 rpm", frame: inertial}
solver: {t_end: 0.1 s, output_step: 1e-4 s}
"""
OVERHUNG_DISK = "[{{at: 1.0 m, mass: 20 kg, polar_inertia: 0.2 kg*m^2, diametral_inertia: 0.11 kg*m^2, offset: [{} mm, 0]}}]"
REDUCTIONS = {"modes": "{method: modes, modes: 4}",
              "craig_bampton": "{method: craig_bampton, interfaces: [0 m, 0.625 m], modes: 4}"}
NOTE = re.compile(r"the rotor is not quite axisymmetric \(its (\w+) matrix departs by ([0-9.e+-]+), relative")
REFUSED = re.compile(r"not invariant under a 90 degree turn about the spin axis: it departs by ([0-9.e+-]+) "
                     r"\(relative\), more than the 0.01 taken as an unbalance")


def _reported(camp) -> float:
    """The departure the Campbell reports (``axisymmetry_departure``, and in one note to two digits), or fail."""
    hits = [NOTE.search(n) for n in camp.notes]
    hits = [h for h in hits if h]
    assert len(hits) == 1, camp.notes
    d = camp.axisymmetry_departure
    assert float(hits[0].group(2)) == pytest.approx(d, rel=0.05)       # printed to two significant digits
    return d


def test_two_disk_rotor_offsets_across_the_old_gap_are_all_taken_with_the_departure_reported():
    """The shipped two-disk rotor with 0.001 ... 0.5 mm on disk 1 (0.03 mm was refused, below 0.03 mm nothing was
    said): every one is taken, its note gives the departure, which grows as offset^2 (the disk's m e^2 terms: the
    same d/e^2 to 1 %, round-off being 1e-16 against d >= 8e-13), and the critical speeds are the balanced rotor's
    (each within 1e-6 relative: the averaged matrices differ from the balanced ones by the departure, < 3e-7)."""
    speeds = np.linspace(0.0, 4500 * RPM, 10)
    balanced = modes(flexmb.load(TWO_DISKS), speeds, "inertial")
    assert not any(NOTE.search(n) for n in balanced.notes)          # exactly axisymmetric: nothing to report
    ratios = []
    for e in (0.001, 0.003, 0.01, 0.015, 0.02, 0.025, 0.03, 0.035, 0.04, 0.05, 0.1, 0.2, 0.5):
        sc = flexmb.load(TWO_DISKS, overrides={"bodies.rotor.shapes.beam_fe.disks": DISKS.format(e)})
        camp = modes(sc, speeds, "inertial")
        ratios.append(_reported(camp) / e ** 2)
        np.testing.assert_allclose(camp.critical_speeds, balanced.critical_speeds, rtol=1e-6)
    assert max(ratios) <= 1.01 * min(ratios)


@pytest.mark.parametrize("reduction", sorted(REDUCTIONS))
def test_overhung_disk_taken_below_one_percent_refused_above_for_both_reductions(tmp_path, reduction):
    """A 20 kg overhung disk, reduced by modes and by Craig-Bampton: offsets 0.001 mm ... 25 mm are taken with the
    departure reported (it stays below 1 %), 60 and 100 mm are refused in one line naming the departure (above
    1 %); the refusal and the acceptance are one criterion: d <= 0.01 exactly when taken."""
    p = tmp_path / "overhung.yaml"
    p.write_text(OVERHUNG)
    seen = {"taken": 0, "refused": 0}
    for e in (0.001, 0.01, 0.03, 0.1, 0.5, 5.0, 20.0, 25.0, 60.0, 100.0):
        ov = {"bodies.rotor.shapes.beam_fe.reduction": REDUCTIONS[reduction],
              "bodies.rotor.shapes.beam_fe.disks": OVERHUNG_DISK.format(e)}
        sc = flexmb.load(p, overrides=ov)
        lin = Linearizer(sc)
        d = lin.axisymmetry_departure
        try:
            camp = modes(sc, np.linspace(0.0, 6000 * RPM, 4), "inertial")
        except flexmb.ModelError as exc:
            m = REFUSED.search(str(exc))
            assert m and "\n" not in str(exc), str(exc)
            assert float(m.group(1)) == pytest.approx(d, rel=0.05) and d > 0.01
            seen["refused"] += 1
            continue
        assert d <= 0.01 and _reported(camp) == d
        seen["taken"] += 1
    assert seen == {"taken": 8, "refused": 2}
    ov = ["--set", "bodies.rotor.shapes.beam_fe.reduction=" + REDUCTIONS[reduction],
          "--set", "bodies.rotor.shapes.beam_fe.disks=" + OVERHUNG_DISK.format(100.0)]
    r = subprocess.run([sys.executable, "-m", "flexmb", "modes", str(p), *ov], capture_output=True, text=True)
    assert r.returncode == 2 and len(r.stderr.strip().splitlines()) == 1 and REFUSED.search(r.stderr), r.stderr


def test_unbalance_response_of_the_slightly_unbalanced_modes_reduced_rotor(tmp_path):
    """The README's claim made true for reduction: modes: the 0.01 mm overhung disk (refused before) gives an
    unbalance response proportional to the offset (0.01 and 0.02 mm: twice, to 1e-6 relative - the averaged
    matrices change by the departure, 3e-9) and its modes are the balanced rotor's (frequencies to 1e-7)."""
    p = tmp_path / "overhung.yaml"
    p.write_text(OVERHUNG)
    from flexmb.analysis.modes import unbalance_response
    speeds = np.linspace(500, 6000, 12) * RPM
    U = []
    for e in (0.01, 0.02):
        sc = flexmb.load(p, overrides={"bodies.rotor.shapes.beam_fe.disks": OVERHUNG_DISK.format(e)})
        U.append(unbalance_response(sc, speeds).points["disk"])
    np.testing.assert_allclose(np.abs(U[1]), 2 * np.abs(U[0]), rtol=1e-6)
    a = modes(flexmb.load(p), speeds, "inertial")
    b = modes(flexmb.load(p, overrides={"bodies.rotor.shapes.beam_fe.disks": OVERHUNG_DISK.format(0.01)}), speeds,
              "inertial")
    np.testing.assert_allclose(b.frequencies, a.frequencies, rtol=1e-7)


def test_shipped_two_disk_rotor_with_0_03_mm_runs_from_the_cli():
    """The issue's case: rotor_two_disks.yaml with offset [0.03 mm, 0] on disk 1 was exit 2 ("not invariant under a
    90 degree turn") while 0.015 and 0.05 mm worked; now exit 0, the departure in the notes and the JSON."""
    import json
    r = subprocess.run([sys.executable, "-m", "flexmb", "modes", str(TWO_DISKS), "--json", "--speeds", "0:4500:10 rpm",
                        "--set", "bodies.rotor.shapes.beam_fe.disks=" + DISKS.format(0.03)], capture_output=True,
                       text=True)
    assert r.returncode == 0, r.stderr
    data = json.loads(r.stdout)
    assert any(NOTE.search(n) for n in data["notes"]) and 0 < data["axisymmetry_departure"] < 1e-8
