"""Regenerate the README's figures: python docs/make_figures.py (writes docs/*.png).

- docs/campbell_seed.png, docs/stability_single_plane.png: `flexmb modes` plots of two shipped scenarios.
- docs/rotary_inertia.png: whirl speeds of the seed shaft with the paper's linear S_t and with the
  classical gyroscopic Rayleigh beam (eq. 5), relative to the consistent multibody model.
- docs/slider_crank.png: the slider crank's rod midpoint deflection against the Test Set's reference.
- docs/sommerfeld.png: the torque-driven rotor's speed and whirl, passing and caught (200 s each).
- docs/arm_link_energy.png: the energy plot of arm_link_fall (what `flexmb run` writes as plots/energy.png).
- docs/kane_spinup.png: Kane's spin-up beam's tip deflection with geometric stiffening, without it, and the
  independent modal model of tests/test_stiffening.py.
- docs/fan_rotating_blade.png: the fan plot of scenarios/rotating_blade.yaml (`flexmb modes --out`).
- docs/stepped_rotor_bode.png: the unbalance response of scenarios/stepped_rotor.yaml (`flexmb modes --unbalance`).
- docs/critical_speed_map.png: critical speeds of scenarios/rotor_two_disks.yaml against both bearings'
  stiffness (`flexmb modes --vary`).
The animation screenshots (docs/*_animation.png: shaft_base at #t=0.25, slider_crank at #t=0.047,
arm_link_fall at #t=0.45, stepped_rotor at #t=0.15, 1000 x 700) are taken from the runs' animation.html with headless
Chromium (see tests/test_viz_browser.py for the flags).
"""
import sys
from pathlib import Path

import numpy as np

import flexmb
from flexmb.analysis.modes import modes
from flexmb.viz.campbell import plot_campbell, plot_relative_difference, plot_stability

HERE = Path(__file__).resolve().parent
SC = HERE.parent / "scenarios"
sys.path.insert(0, str(HERE.parent / "tests"))


def _fig(h=4.0):
    from matplotlib.figure import Figure
    return Figure(figsize=(9, h), dpi=150)


def slider_crank():
    from test_scenario_claims import SIMEON_T01, SIMEON_TRAJECTORY
    res = flexmb.simulate(flexmb.load(SC / "slider_crank.yaml"))
    fig = _fig()
    ax = fig.add_subplot(1, 1, 1)
    ax.plot(res.time, res["rod"].q_f[:, 0] * 1e3, lw=1, label="flexmb: y.1 (rod midpoint deflection)")
    ts = [t for t, _ in SIMEON_TRAJECTORY] + [0.1]
    qs = [q for _, q in SIMEON_TRAJECTORY] + [SIMEON_T01["q1"]]
    ax.plot(ts, np.array(qs) * 1e3, "ko", ms=5, label="Test Set model (t = 0.1 s: published reference)")
    ax.set_xlabel("time t (s)")
    ax.set_ylabel("q1 (mm)")
    ax.set_title("Simeon's flexible slider crank, crank at 150 rad/s (scenarios/slider_crank.yaml)", fontsize=10)
    ax.grid(True, alpha=0.4)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(HERE / "slider_crank.png")


def sommerfeld():
    fig = _fig(5.5)
    a1, a2 = fig.add_subplot(2, 1, 1), fig.add_subplot(2, 1, 2)
    for name, label in (("rotor_sommerfeld_pass", "motor 0.32 N m (passes)"),
                        ("rotor_sommerfeld_stall", "motor 0.08 N m (caught)")):
        res = flexmb.simulate(flexmb.load(SC / f"{name}.yaml"))
        a1.plot(res.time, res.joints["spin"].v[:, 0], lw=1, label=label)
        r = np.hypot(res.joints["shift_y"].q[:, 0], res.joints["shift_z"].q[:, 0])
        a2.plot(res.time, r * 1e3, lw=0.8, label=label)
    a1.axhline(np.sqrt(160.0), color="k", lw=0.8, ls="--", label="critical speed 12.65 rad/s")
    a1.set_ylabel("spin (rad/s)")
    a2.set_ylabel("whirl radius (mm)")
    a2.set_xlabel("time t (s)")
    a1.set_title("Sommerfeld effect: unbalanced rotor on two bearings run up by a motor", fontsize=10)
    for a in (a1, a2):
        a.grid(True, alpha=0.4)
        a.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(HERE / "sommerfeld.png")


def arm_energy():
    import shutil
    import tempfile
    from flexmb.viz.plots import plot_results
    res = flexmb.simulate(flexmb.load(SC / "arm_link_fall.yaml"))
    with tempfile.TemporaryDirectory() as d:
        for p in plot_results(res, d):
            if p.name == "energy.png":
                shutil.copy(p, HERE / "arm_link_energy.png")


def kane():
    from test_stiffening import kane_modal_model
    on = flexmb.simulate(flexmb.load(SC / "kane_spinup.yaml"))
    off = flexmb.simulate(flexmb.load(SC / "kane_spinup_linear.yaml"), progress=None)
    fig = _fig(4.2)
    ax = fig.add_subplot(1, 1, 1)
    ax.plot(on.time, on.points["tip"].displacement[:, 1], lw=1.6, label="flexmb, geometric_stiffening: true")
    ref = kane_modal_model(on.time[::25])
    ax.plot(on.time[::25], ref, "k.", ms=4, label="independent modal model with the centrifugal stiffness (tests)")
    keep = np.abs(off.points["tip"].displacement[:, 1]) < 3.0
    ax.plot(off.time[keep], off.points["tip"].displacement[keep, 1], "r--", lw=1.2,
            label="flexmb, geometric_stiffening: false (diverges: -72 m at 10 s)")
    ax.set_ylim(-3, 0.5)
    ax.set_xlabel("time t (s)")
    ax.set_ylabel("tip deflection in the hub frame (m)")
    ax.set_title("Kane's spin-up beam: 10 m, hub to 6 rad/s in 15 s (scenarios/kane_spinup*.yaml)", fontsize=10)
    ax.grid(True, alpha=0.4)
    ax.legend(fontsize=8, loc="lower right")
    fig.tight_layout()
    fig.savefig(HERE / "kane_spinup.png")


def rotors():
    from flexmb.analysis.modes import unbalance_response
    from flexmb.analysis.sweep import modes_sweep, plot_critical_speed_map
    from flexmb.viz.campbell import plot_bode
    sr = flexmb.load(SC / "stepped_rotor.yaml")
    plot_bode(unbalance_response(sr, np.linspace(0, 15000, 301) * np.pi / 30), HERE / "stepped_rotor_bode.png",
              title=f"{sr.name}: {sr.description}")
    ds, _ = modes_sweep(str(SC / "rotor_two_disks.yaml"), "forces.left.stiffness,forces.right.stiffness",
                        "1e5, 3e5, 1e6, 3e6, 1e7, 3e7, 1e8, 1e9 N/m", speeds=np.linspace(0, 12000, 61) * np.pi / 30,
                        frame="inertial")
    plot_critical_speed_map(ds, HERE / "critical_speed_map.png",
                            title="rotor_two_disks (Friswell et al. 2010, 5.9.1): both bearings varied")


def main():
    seed = flexmb.load(SC / "campbell_seed.yaml")
    plot_campbell([modes(seed)], HERE / "campbell_seed.png", title=f"{seed.name}: {seed.description}")
    sp = flexmb.load(SC / "campbell_single_plane.yaml")
    plot_stability([modes(sp)], HERE / "stability_single_plane.png", title=f"{sp.name}: {sp.description}")
    ref = modes(flexmb.load(SC / "campbell_rotary_consistent.yaml"), label="consistent")
    lin = modes(flexmb.load(SC / "campbell_rotary_linear.yaml"), label="linear S_t (paper)")
    cla = modes(flexmb.load(SC / "campbell_classical.yaml"), label="classical eq. 5")
    plot_relative_difference([lin, cla], ref, HERE / "rotary_inertia.png", n_branches=2,
                             title="seed shaft, mode 1: the linear S_t drops the centrifugal stiffening rho I w^2 psi^2")
    blade = flexmb.load(SC / "rotating_blade.yaml")
    plot_campbell([modes(blade)], HERE / "fan_rotating_blade.png", title=f"{blade.name}: {blade.description}")
    rotors()
    kane()
    slider_crank()
    sommerfeld()
    arm_energy()


if __name__ == "__main__":
    main()
