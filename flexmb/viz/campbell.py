"""Campbell diagram and stability plot of ``flexmb.modes`` results (matplotlib, imported lazily)."""
from __future__ import annotations

from pathlib import Path

import numpy as np

TWO_PI = 2.0 * np.pi
_COLORS = ("tab:blue", "tab:red", "tab:green", "tab:purple", "tab:brown", "tab:olive")
_MARK = {"forward": "^", "backward": "v", "": "o"}


def _save(fig, path) -> Path:
    """``fig`` as the PNG ``path``, written all or nothing (``flexmb.files.storage.atomic_write``)."""
    from ..files.storage import atomic_write
    return atomic_write(Path(path), lambda f: fig.savefig(f, format="png"))


def _figure(size):
    from matplotlib.figure import Figure
    fig = Figure(figsize=size, dpi=150)
    return fig, fig.add_subplot(1, 1, 1)


def _finish(fig, ax, path, *, ylabel: str, title: str, legend_loc: str, zero_line: bool = True) -> Path:
    """Common axis labels, grid, legend and saving of the speed-axis plots."""
    if zero_line:
        ax.axhline(0.0, color="k", linewidth=0.8)
    ax.set_xlabel("speed (rpm)")
    ax.set_ylabel(ylabel)
    ax.set_title(title, fontsize=10)
    ax.grid(True, alpha=0.4)
    ax.legend(fontsize=7, loc=legend_loc, markerscale=2)
    fig.tight_layout()
    return _save(fig, path)


_PLANE_MARK = {"out-of-plane": "^", "in-plane": "s", "": "o"}


def _families(ax, c, rpm, col, labels, marks, named: str, other: str) -> None:
    """Scatter the frequencies (Hz) of one ``Campbell`` by label family (the keys of ``marks``, in order;
    '' last, faded), named ``named.format(label)`` or ``other``."""
    for lab in marks:
        sel = labels == lab
        if not sel.any():
            continue
        x = np.broadcast_to(rpm[:, None], c.frequencies.shape)[sel]
        name = (c.label + " " if c.label else "") + (named.format(lab) if lab else other)
        ax.plot(x, c.frequencies[sel] / TWO_PI, linestyle="none", marker=marks[lab], markersize=2.5, color=col,
                alpha=0.9 if lab else 0.4, label=name)
PER_REV = 4
"""Excitation lines drawn on a fan plot: 1P ... PER_REV P (once to PER_REV times per revolution)."""


def plot_fan(camps, path, *, title: str = "") -> Path:
    """Fan plot of bodies spun about a transverse axis: frequency (Hz) against speed (rpm) by mode family
    (out-of-plane / in-plane bending, other), with the 1P ... 4P per-revolution excitation lines; where a
    branch crosses a line, the speed resonates with that harmonic of the rotation."""
    fig, ax = _figure((9, 5.6))
    smax = max(float(np.max(c.speeds)) for c in camps) * 60 / TWO_PI
    top = 0.0
    for j, c in enumerate(camps):
        col = _COLORS[j % len(_COLORS)]
        rpm = c.speeds * 60 / TWO_PI
        _families(ax, c, rpm, col, c.planes, _PLANE_MARK, "{} bending", "other (axial, torsion)")
        f = c.frequencies[:, :min(3, c.frequencies.shape[1])]
        if np.isfinite(f).any():
            top = max(top, float(np.nanmax(f)) / TWO_PI)
        if j == 0:
            for k in range(1, PER_REV + 1):        # resonances: a branch crossing the k-per-rev line
                for b in range(c.frequencies.shape[1]):
                    d = c.frequencies[:, b] - k * c.speeds
                    for i in np.flatnonzero((d[:-1] * d[1:] < 0) & np.isfinite(d[:-1] * d[1:])):
                        w = c.speeds[i] + (c.speeds[i + 1] - c.speeds[i]) * d[i] / (d[i] - d[i + 1])
                        ax.plot([w * 60 / TWO_PI], [k * w / TWO_PI], marker="o", markersize=7,
                                markerfacecolor="none", color="k", zorder=5)
    top = 1.1 * max(top, 1.25 * PER_REV * smax / 60)
    for k in range(1, PER_REV + 1):
        ax.plot([0, smax], [0, k * smax / 60], color="0.45", linestyle="--", linewidth=0.9)
        r = min(smax, top * 60 / k)
        ax.annotate(f"{k}P", (r, r * k / 60), textcoords="offset points", xytext=(-14, 2), fontsize=8, color="0.3")
    ax.set_xlim(0, smax)
    ax.set_ylim(0, top)
    sec = ax.secondary_yaxis("right", functions=(lambda h: h * TWO_PI, lambda w: w / TWO_PI))
    sec.set_ylabel("frequency (rad/s)")
    return _finish(fig, ax, path, ylabel="frequency (Hz)", legend_loc="upper left", zero_line=False,
                   title=(title + "\n" if title else "") + f"fan plot, {camps[0].frame} frame; dashed: once to {PER_REV} times "
                   "per revolution; circles: resonances (a branch crossing a line)")


def plot_campbell(camps, path, *, title: str = "") -> Path:
    """Whirl frequency (Hz, rad/s on the right) against speed (rpm) for one or more ``Campbell``s,
    with the 1x line and the critical speeds (the 1x line crossing a branch the unbalance excites) marked, each
    with the damping ratio ζ of its mode there, those too damped to matter (``flexmb.analysis.modes.TOO_DAMPED``) in grey;
    a fan plot (``plot_fan``) for bodies spun about a transverse axis."""
    if all(c.transverse for c in camps):
        return plot_fan(camps, path, title=title)
    fig, ax = _figure((9, 5.6))
    top, hidden, damped_shown = 0.0, False, False
    smax = max(float(np.max(c.speeds)) for c in camps) * 60 / TWO_PI
    for j, c in enumerate(camps):
        col = _COLORS[j % len(_COLORS)]
        rpm = c.speeds * 60 / TWO_PI
        _families(ax, c, rpm, col, c.whirl, _MARK, "{} whirl", "other (axial / unclassified)")
        bend = c.whirl != ""
        f = c.frequencies[bend] if bend.any() else c.frequencies
        if np.isfinite(f).any():
            # the branches up to 3x the top speed (and at least the first two pairs): a finite-element rotor's
            # high modes would squash the interesting part; they stay in modes.json
            low = c.frequencies[:, :min(4, c.frequencies.shape[1])]
            near = f[f <= 3.0 * float(np.max(c.speeds))]
            top = max(top, float(np.nanmax(low)) / TWO_PI, float(near.max()) / TWO_PI if near.size else 0.0)
            hidden = hidden or bool(np.nanmax(f) / TWO_PI > 1.08 * max(top, smax / 60))
        details = list(getattr(c, "critical", None) or [])
        for k, cs in enumerate(c.critical_speeds):
            r = cs * 60 / TWO_PI
            damped = k < len(details) and details[k].too_damped
            ax.plot([r], [cs / TWO_PI], marker="o", markersize=7, markerfacecolor="none",
                    color="0.6" if damped else "k", linestyle="none", zorder=5,
                    label=None if not damped or damped_shown else "critical speed too damped to matter")
            damped_shown = damped_shown or damped
            if j == 0:
                tag = ""
                if k < len(details):
                    tag = f", ζ {details[k].damping_ratio:.2g}" + (" (too damped)" if damped else "")
                near = k > 0 and abs(cs - c.critical_speeds[k - 1]) < 0.04 * max(c.critical_speeds)
                ax.annotate(f"{r:.0f} rpm{tag}", (r, cs / TWO_PI), textcoords="offset points",
                            xytext=(-70, 6) if near and k % 2 else (6, -12), fontsize=8,
                            color="0.5" if damped else "k")
    ax.plot([0, smax], [0, smax / 60], "k--", linewidth=1, label="1x (synchronous)")
    ax.set_xlim(0, smax)
    ax.set_ylim(0, 1.08 * max(top, smax / 60))
    sec = ax.secondary_yaxis("right", functions=(lambda h: h * TWO_PI, lambda w: w / TWO_PI))
    sec.set_ylabel("whirl frequency (rad/s)")
    return _finish(fig, ax, path, ylabel="whirl frequency (Hz)", legend_loc="upper left", zero_line=False,
                   title=(title + "\n" if title else "") + f"Campbell diagram, {camps[0].frame} frame"
                   + ("; circles: critical speeds" if any(c.critical_speeds for c in camps) else "")
                   + ("; higher modes in modes.json" if hidden else ""))


def plot_stability(camps, path, *, title: str = "") -> Path:
    """Growth rates Re(s) (1/s) against speed (rpm); positive means unstable."""
    fig, ax = _figure((9, 4.2))
    for j, c in enumerate(camps):
        col = _COLORS[j % len(_COLORS)]
        rpm = c.speeds * 60 / TWO_PI
        x = np.broadcast_to(rpm[:, None], c.growth_rates.shape)
        ax.plot(x.ravel(), c.growth_rates.ravel(), linestyle="none", marker=".", markersize=2, color=col, alpha=0.5)
        gmax = np.nanmax(c.growth_rates, axis=1)
        ax.plot(rpm, gmax, color=col, linewidth=1.2, label=(c.label + ": " if c.label else "") + "largest growth rate")
        unstable = gmax > 1e-9 * max(1.0, float(np.nanmax(np.abs(c.frequencies))))
        if unstable.any():
            ax.fill_between(rpm, 0, 1, where=unstable, color=col, alpha=0.08, transform=ax.get_xaxis_transform(),
                            label=(c.label + ": " if c.label else "") + "unstable")
    return _finish(fig, ax, path, ylabel="growth rate Re(s) (1/s)", legend_loc="upper left",
                   title=(title + "\n" if title else "") + "stability: growth rates of all modes (> 0 unstable)")


def plot_relative_difference(camps, reference, path, *, title: str = "", n_branches: int = 4) -> Path:
    """Relative difference (%) of the whirl frequencies of each ``Campbell`` from a reference one
    (same speeds; branches matched by their order in frequency), for the lowest ``n_branches``."""
    fig, ax = _figure((9, 4.2))
    rpm = reference.speeds * 60 / TWO_PI
    styles = ("-", "--", "-.", ":")
    for j, c in enumerate(camps):
        col = _COLORS[j % len(_COLORS)]
        for b in range(min(n_branches, c.frequencies.shape[1], reference.frequencies.shape[1])):
            rel = 100.0 * (c.frequencies[:, b] / reference.frequencies[:, b] - 1.0)
            wh = next((w for w in reference.whirl[:, b] if w), "")
            ax.plot(rpm, rel, styles[b % len(styles)], color=col, linewidth=1.2,
                    label=f"{c.label}: branch {b + 1}" + (f" ({wh} at top speed)" if wh else ""))
    return _finish(fig, ax, path, ylabel=f"difference from '{reference.label}' (%)", legend_loc="lower left",
                   title=(title + "\n" if title else "") + f"whirl frequencies relative to {reference.label}, "
                   f"{reference.frame} frame")


def plot_bode(resp, path, *, title: str = "") -> Path:
    """Unbalance response (``flexmb.analysis.modes.UnbalanceResponse``) against speed: amplitude (µm, log scale) and
    phase (deg) of each point's lateral displacement in the world, y solid and z dashed."""
    from matplotlib.figure import Figure
    fig = Figure(figsize=(9, 6.5), dpi=150)
    amp, ph = fig.add_subplot(2, 1, 1), fig.add_subplot(2, 1, 2, sharex=None)
    rpm = np.asarray(resp.speeds) * 60.0 / TWO_PI
    for k, (name, U) in enumerate(resp.points.items()):
        col = _COLORS[k % len(_COLORS)]
        for axis, style in ((1, "-"), (2, "--")):
            a = np.abs(U[:, axis]) * 1e6
            amp.plot(rpm, np.where(a > 0, a, np.nan), style, color=col, label=f"{name} {'xyz'[axis]}")
            phase = np.full(len(rpm), np.nan)
            on = np.abs(U[:, axis]) > 0                    # no phase where nothing moves (at rest)
            phase[on] = np.degrees(np.unwrap(np.angle(U[on, axis])))
            ph.plot(rpm, phase, style, color=col, label=f"{name} {'xyz'[axis]}")
    amp.set_yscale("log")
    amp.set_ylabel("amplitude (µm)")
    ph.set_ylabel("phase (deg)")
    ph.set_xlabel("speed (rpm)")
    amp.set_title((title + "\n" if title else "") + "unbalance response (non-rotating frame): u = Re(U e^{iΩt})",
                  fontsize=10)
    for ax in (amp, ph):
        ax.grid(True, alpha=0.4, which="both")
        ax.legend(fontsize=7)
    fig.tight_layout()
    return _save(fig, path)
