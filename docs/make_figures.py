"""Regenerate the README's figures: python docs/make_figures.py (writes docs/*.png).

- docs/campbell_seed.png, docs/stability_single_plane.png: `flexmb modes` plots of two shipped scenarios.
- docs/rotary_inertia.png: whirl speeds of the seed shaft with the paper's linear S_t and with the
  classical gyroscopic Rayleigh beam (eq. 5), relative to the consistent multibody model.
"""
from pathlib import Path

import flexmb
from flexmb.linear import modes
from flexmb.viz.campbell import plot_campbell, plot_relative_difference, plot_stability

HERE = Path(__file__).resolve().parent
SC = HERE.parent / "scenarios"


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


if __name__ == "__main__":
    main()
