"""`flexmb modes` through the real CLI: the JSON contract, plots, defaults from the scenario, errors."""
import json
from pathlib import Path

import numpy as np
import pytest

from flexmb import cli

REPO = Path(__file__).resolve().parents[1]
SEED = str(REPO / "scenarios" / "shaft_const_2250.yaml")


def test_json_contract_and_closed_form(capsys):
    """Body frame at 2250 rpm: the first mode's whirl roots are 20.245 and 491.484 rad/s (= ω_n ∓ ω,
    READING-NOTES derived values); one JSON object with the contract's keys."""
    assert cli.main(["modes", SEED, "--speeds", "0, 2250 rpm", "--json", "--set",
                     "bodies.shaft.shapes.beam_modes.axial=0"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["frame"] == "body"
    assert set(data) >= {"frame", "speeds_rad_s", "frequencies_rad_s", "growth_rates_1_s"}
    np.testing.assert_allclose(data["speeds_rad_s"], [0.0, 2250 * np.pi / 30])
    for f, g in zip(data["frequencies_rad_s"], data["growth_rates_1_s"]):
        assert len(f) == len(g) == 4 and f == sorted(f) and min(f) >= 0
    np.testing.assert_allclose(data["frequencies_rad_s"][1][:2], [20.245, 491.484], atol=5e-4)


def test_out_writes_plots_and_uses_scenario_defaults(tmp_path, capsys):
    out = tmp_path / "m"
    scen = str(REPO / "scenarios" / "campbell_seed.yaml")          # modes: 0:25000:201 rpm, inertial
    assert cli.main(["modes", scen, "--out", str(out), "--set", "modes.speeds=0:25000:21 rpm"]) == 0
    text = capsys.readouterr().out
    assert "inertial-frame" in text
    crit = text.split("critical speeds")[1].splitlines()          # the table of critical speeds: rpm, rad/s, ...
    assert [ln.split()[:2] for ln in crit if ln.strip()[:1].isdigit()][:2] == [["2443.3", "255.86"],
                                                                                ["9773.3", "1023.46"]]
    for name in ("campbell.png", "stability.png"):
        assert (out / name).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    data = json.loads((out / "modes.json").read_text())
    assert len(data["speeds_rad_s"]) == 21 and data["frame"] == "inertial"
    np.testing.assert_allclose(data["critical_speeds_rad_s"][:2], [255.864, 1023.457], atol=1e-3)


def test_compare_variants_in_one_plot(tmp_path, capsys):
    out = tmp_path / "c"
    scen = str(REPO / "scenarios" / "campbell_rotary_linear.yaml")
    assert cli.main(["modes", scen, "--speeds", "0:25000:5 rpm", "--out", str(out), "--compare",
                     "bodies.shaft.formulation=classical"]) == 0
    data = json.loads((out / "modes.json").read_text())
    assert data["compare"][0]["label"] == "bodies.shaft.formulation=classical"
    # the classical model stiffens relative to the paper's linear S_t at speed: first branch higher
    assert data["compare"][0]["frequencies_rad_s"][-1][1] > data["frequencies_rad_s"][-1][1]


def test_bad_inputs_exit_2_one_line(capsys):
    assert cli.main(["modes", SEED, "--speeds", "fast"]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("--speeds: expected a speed list") and "\n" not in err
    assert cli.main(["modes", str(REPO / "scenarios" / "free_tube.yaml"), "--speeds", "0 rpm"]) == 2
    err = capsys.readouterr().err.strip()
    assert "free_tube.yaml: modes needs a prescribed reference motion" in err and "\n" not in err
    assert cli.main(["modes", SEED]) == 2            # no speeds anywhere
    assert "no speeds given" in capsys.readouterr().err


def test_fan_plot_for_a_blade_spun_about_a_transverse_axis(tmp_path, capsys):
    """A body spun about an axis across it: no whirl and no critical speeds; each mode labelled in-plane or
    out-of-plane and by kind; the plot is a fan plot (fan.png) with per-rev lines; the inertial frame is
    refused (it needs spin about the body's own axis); gravity across the spin axis is left out with a note."""
    scen = str(REPO / "scenarios" / "rotating_blade.yaml")
    out = tmp_path / "fan"
    assert cli.main(["modes", scen, "--out", str(out), "--speeds", "0:600:13 rpm"]) == 0
    text = capsys.readouterr().out
    assert "fan plot" in text and "I/O: in-plane / out-of-plane bending" in text
    assert (out / "fan.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and not (out / "campbell.png").exists()
    data = json.loads((out / "modes.json").read_text())
    assert data["critical_speeds_rad_s"] == [] and set(data["whirl"][3]) == {""}
    assert data["planes"][0][:3] == ["out-of-plane", "out-of-plane", "in-plane"]
    assert set(data["kinds"][-1]) == {"lateral"} and data["notes"] == []
    assert cli.main(["modes", scen, "--frame", "inertial", "--speeds", "0, 100 rpm"]) == 2
    assert "needs a rotor spinning about its own x axis" in capsys.readouterr().err
    assert cli.main(["modes", scen, "--json", "--speeds", "0, 100 rpm", "--set", "gravity=[0, -9.81, 0]"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["notes"] == ["gravity left out for body 'blade': it turns relative to the body's frame at this "
                             "spin (not steady)"]


def test_modes_at_rest_without_a_spinning_joint(capsys):
    """A scenario with nothing spinning (a standing rod) gives its frequencies at rest, gravity included;
    a speed other than 0 is refused."""
    scen = str(REPO / "scenarios" / "standing_rod.yaml")
    assert cli.main(["modes", scen, "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["speeds_rad_s"] == [0.0] and data["joint"] == ""
    assert data["frequencies_rad_s"][0][0] == pytest.approx(0.8317, abs=1e-4)
    assert cli.main(["modes", scen, "--speeds", "100 rpm"]) == 2
    assert "no driven spinning joint" in capsys.readouterr().err
