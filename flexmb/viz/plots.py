"""Time-history plots of a run, in the style of the seed paper's Figures 3-5.

``plot_results(results, run_dir)`` writes, into ``run_dir/plots/``:

- ``<body>_bending.png``: one row per mode number ("fundamental (y.1 / z.1)", "second
  harmonic (y.2 / z.2)", "mode 3 (y.3 / z.3)", ...), columns in-plane (y) and out-of-plane (z),
  elastic coordinates in mm against time in s;
- ``<body>_axial.png``: the axial coordinates, only if they are not all zero (in mm, or µm or nm
  for a coordinate whose largest value is below 0.1 mm or 0.1 µm);
- ``<body>_other.png``: coordinates that are neither axial nor bending (torsion, ...), if any;
- ``joints.png``: the rates ``v`` of every joint that has one (revolute: rad/s with an rpm axis;
  prismatic: m/s; free: linear m/s and angular rad/s in body axes);
- ``points.png``: the elastic displacement of every recorded body point (``outputs.points``), if any;
- ``energy.png``: the energy balance (kinetic, strain, gravity, springs, work, dissipated) and its
  error, if the run has one.

The coordinates are grouped by what the results say of them (kind and direction, from the body's shape
set), not by their names.

matplotlib is imported inside the functions, and figures are drawn with the Agg canvas directly
(no ``pyplot``), so this neither needs a display nor changes a user's backend. Texts from the run (name,
description, names) are drawn as they are (``text.parse_math`` off: a ``$`` in a description is a dollar sign,
never mathtext that could fail to parse); a file is named after a body only if the name is a plain name
(``flexmb.files.storage.plain_name``), and each figure is written with ``flexmb.files.storage.atomic_write``.
"""
from __future__ import annotations

import textwrap
from pathlib import Path

import numpy as np

from ..files.storage import atomic_write, plain_name

DPI = 150
_WIDTH_IN = 11.0
_LINE = dict(linewidth=0.8, rasterized=True)
_DIRECTION_TITLE = {"y": "in-plane (y)", "z": "out-of-plane (z)"}


def plot_results(results, out_dir) -> list[Path]:
    """Write the PNG figures of ``results`` into ``out_dir/plots/`` and return their paths.

    Parameters
    ----------
    results : flexmb.Results
    out_dir : path-like
        The run directory; the figures go to its ``plots`` subdirectory (created if missing).

    Returns
    -------
    list of Path
        The files written, in order: per body bending, axial, other; then ``joints.png``.
        Bodies without elastic coordinates and runs without samples produce no figure.
    """
    import matplotlib

    for name in results.bodies:                  # a body's name becomes a file name: it must stay in plots/
        plain_name(name, "plots: body name")
    plots_dir = Path(out_dir) / "plots"
    plots_dir.mkdir(parents=True, exist_ok=True)
    with matplotlib.rc_context({"text.parse_math": False}):
        return _plot_all(results, plots_dir)


def _plot_all(results, plots_dir: Path) -> list[Path]:
    time = np.asarray(results.time, dtype=float)
    if time.size == 0:
        return []
    title = _figure_title(results)
    written: list[Path] = []
    for body_name, body in results.bodies.items():
        q_f = np.asarray(body.q_f, dtype=float)
        bending, axial, other = _split_coordinates(body)
        if bending:
            written.append(_bending_figure(time, q_f, bending, body_name, title,
                                           plots_dir / f"{body_name}_bending.png", body.names))
        if axial and np.any(np.nan_to_num(q_f[:, [j for _, j in axial]]) != 0.0):
            written.append(_rows_figure(time, q_f, axial, f"{body_name}: axial coordinates",
                                        title, plots_dir / f"{body_name}_axial.png"))
        if other:
            written.append(_rows_figure(time, q_f, other, f"{body_name}: other coordinates",
                                        title, plots_dir / f"{body_name}_other.png"))
    joints = {name: j for name, j in results.joints.items()
              if np.asarray(j.v).ndim == 2 and np.asarray(j.v).shape[1] > 0}
    if joints:
        types = {n: j.type for n, j in results.joints.items() if j.type} or results.extra.get("joint_types", {})
        written.append(_joints_figure(time, joints, types,
                                      set(results.extra.get("driven_joints", ()) or ()),
                                      title, plots_dir / "joints.png"))
    if results.points:
        written.append(_points_figure(time, results.points, title, plots_dir / "points.png"))
    if results.energy is not None:
        written.append(_energy_figure(time, results.energy, title, plots_dir / "energy.png",
                                      results.extra.get("energy_quadrature_error")))
    return written


# ---------------------------------------------------------------------------- helpers
def _figure_title(results) -> str:
    text = results.name or "flexmb run"
    desc = results.description
    if desc:
        text = f"{text}: {desc}"
    return "\n".join(textwrap.wrap(text, width=100)) or text


def _split_coordinates(body):
    """Group a body's coordinates by kind: bending {mode: {direction: column}}, axial [(name, column)],
    other [(name, column)]; the mode number is the order of the coordinate within its direction."""
    bending: dict[int, dict[str, int]] = {}
    axial: list[tuple[str, int]] = []
    other: list[tuple[str, int]] = []
    kinds, dirs = body.coordinate_kinds, body.coordinate_directions
    count: dict[str, int] = {}
    for j, name in enumerate(body.names):
        kind = kinds[j] if j < len(kinds) else ""
        d = dirs[j] if j < len(dirs) else ""
        if kind == "axial":
            axial.append((name, j))
        elif kind == "bending" and d in ("y", "z"):
            count[d] = count.get(d, 0) + 1
            bending.setdefault(count[d], {})[d] = j
        else:
            other.append((name, j))
    return dict(sorted(bending.items())), axial, other


def _mode_title(mode: int, cells: dict[str, int], directions: list[str], names) -> str:
    label = {1: "fundamental", 2: "second harmonic"}.get(mode, f"mode {mode}")
    coords = " / ".join(names[cells[d]] for d in directions if d in cells)
    return f"{label} ({coords})"


class _Layout:
    """Fixed layout in inches (no layout engine: constrained layout costs seconds on
    multi-row figures). Rows stack top to bottom, each an optional bold row title, optional
    column titles, then one axes per column."""

    LEFT, RIGHT, COL_GAP = 0.95, 0.3, 1.05      # (in)
    TITLE_LINE, ROW_TITLE, COL_TITLE = 0.22, 0.32, 0.27
    AXES, TICKS, XLABEL, BOTTOM = 1.7, 0.32, 0.25, 0.1

    def __init__(self, title: str, rows: list[tuple[str | None, list[str | None]]], *,
                 n_cols: int, right: float | None = None):
        """``rows``: per row (row title or None, per column a column title or None)."""
        self.n_cols = n_cols
        self.right = self.RIGHT if right is None else right
        self.title = title
        self.rows = rows
        self.top = 0.15 + self.TITLE_LINE * (title.count("\n") + 1) + 0.1
        self.height = self.top + self.BOTTOM + self.XLABEL + sum(
            self._header(r) + self.AXES + self.TICKS for r in rows)

    def _header(self, row) -> float:
        row_title, col_titles = row
        return (self.ROW_TITLE if row_title else 0.0) + \
            (self.COL_TITLE if any(col_titles) else 0.0)

    def build(self):
        """Return the figure and its axes, a list (rows) of lists (columns)."""
        from matplotlib.backends.backend_agg import FigureCanvasAgg
        from matplotlib.figure import Figure

        W, H = _WIDTH_IN, self.height
        fig = Figure(figsize=(W, H))
        FigureCanvasAgg(fig)
        fig.text(0.5, 1 - 0.12 / H, self.title, ha="center", va="top", fontsize=11)
        ax_w = (W - self.LEFT - self.right - self.COL_GAP * (self.n_cols - 1)) / self.n_cols
        y = H - self.top                              # inches from the bottom, moving down
        grid = []
        for row_title, col_titles in self.rows:
            if row_title:
                fig.text(0.5, (y - 0.05) / H, row_title, ha="center", va="top",
                         fontsize=10, fontweight="bold")
                y -= self.ROW_TITLE
            if any(col_titles):
                y -= self.COL_TITLE
            y -= self.AXES
            axes = []
            for c in range(self.n_cols):
                x = self.LEFT + c * (ax_w + self.COL_GAP)
                ax = fig.add_axes((x / W, y / H, ax_w / W, self.AXES / H))
                if col_titles[c]:
                    ax.set_title(col_titles[c], fontsize=10)
                axes.append(ax)
            grid.append(axes)
            y -= self.TICKS
        first = grid[0][0]
        for axes in grid:
            for ax in axes:
                if ax is not first:
                    ax.sharex(first)
        return fig, grid


def _finite(a: np.ndarray) -> np.ndarray:
    return np.where(np.isfinite(a), a, np.nan)


def _plot(ax, t: np.ndarray, y: np.ndarray, **kwargs) -> None:
    """``ax.plot`` of a long history, reduced to what the pixels can show.

    When there are 4 or more samples per pixel column, each column keeps its lowest and highest
    sample, in time order (min-max decimation): at this resolution the drawn curve covers the
    same pixels, and a dense history draws several times faster.
    """
    fig = ax.get_figure()
    n_px = max(int(ax.get_position().width * fig.get_figwidth() * DPI), 1)
    y = _finite(y)
    n = len(t)
    k = n // n_px
    if k >= 4 and np.all(np.isfinite(y)):
        body = y[: k * n_px].reshape(n_px, k)
        start = np.arange(n_px) * k
        idx = np.concatenate([[0], start + body.argmin(axis=1), start + body.argmax(axis=1),
                              np.arange(k * n_px, n)])
        idx = np.unique(idx)
        t, y = t[idx], y[idx]
    ax.plot(t, y, **_LINE, **kwargs)


def _style(ax, *, ylabel: str, last_row: bool) -> None:
    ax.set_ylabel(ylabel)
    ax.grid(True, linewidth=0.5, alpha=0.6)
    ax.set_axisbelow(False)                       # grid lines stay visible over dense curves
    ax.margins(x=0)
    if last_row:
        ax.set_xlabel("time t (s)")


def _save(fig, path: Path) -> Path:
    # zlib level 1: a third larger than the default 6, and four times faster to encode
    return atomic_write(path, lambda f: fig.savefig(f, format="png", dpi=DPI, pil_kwargs={"compress_level": 1}))


def _bending_figure(time, q_f, bending, body_name, title, path, names) -> Path:
    directions = [d for d in ("y", "z") if any(d in cells for cells in bending.values())]
    rows = [(_mode_title(mode, cells, directions, names),
             [_DIRECTION_TITLE[d] if r == 0 else None for d in directions])
            for r, (mode, cells) in enumerate(bending.items())]
    fig, grid = _Layout(f"{title}\n{body_name}: bending coordinates", rows,
                        n_cols=len(directions)).build()
    n_rows = len(bending)
    for r, (mode, cells) in enumerate(bending.items()):
        for c, d in enumerate(directions):
            ax = grid[r][c]
            if d not in cells:
                ax.set_axis_off()
                continue
            _plot(ax, time, q_f[:, cells[d]] * 1e3, color="C0" if d == "y" else "C1")
            _style(ax, ylabel=f"q_{names[cells[d]]} (mm)", last_row=r == n_rows - 1)
    return _save(fig, path)


def _rows_figure(time, q_f, coords, heading, title, path) -> Path:
    n_rows = len(coords)
    fig, grid = _Layout(f"{title}\n{heading}", [(None, [name]) for name, _ in coords],
                        n_cols=1).build()
    for r, (name, j) in enumerate(coords):
        ax = grid[r][0]
        q = q_f[:, j]
        peak = np.nanmax(np.abs(_finite(q))) if np.any(np.isfinite(q)) else 0.0
        scale, unit = _length_unit(peak)
        _plot(ax, time, q * scale, color="C2")
        _style(ax, ylabel=f"q_{name} ({unit})", last_row=r == n_rows - 1)
    return _save(fig, path)


def _length_unit(peak: float) -> tuple[float, str]:
    """(factor from m, unit) for a history whose largest |value| is ``peak`` (m): mm down to
    0.1 mm, then µm down to 0.1 µm, then nm (axial coordinates are often this small)."""
    if peak == 0 or peak >= 1e-4:
        return 1e3, "mm"
    if peak >= 1e-7:
        return 1e6, "µm"
    return 1e9, "nm"


def _joint_panels(name: str, jtype: str | None, v: np.ndarray):
    """Panels of one joint: [(title, ylabel, [(label, column)], rpm_axis)]."""
    nv = v.shape[1]
    kind = f"{jtype}" if jtype else "joint"
    if jtype == "revolute" and nv == 1:
        return [(f"{name} ({kind})", "v (rad/s)", [(None, 0)], True)]
    if jtype == "prismatic" and nv == 1:
        return [(f"{name} ({kind})", "v (m/s)", [(None, 0)], False)]
    if jtype == "free" and nv == 6:
        return [(f"{name} ({kind}): linear velocity, body axes", "v (m/s)",
                 [(f"v_{a}", k) for k, a in enumerate("xyz")], False),
                (f"{name} ({kind}): angular velocity, body axes", "ω (rad/s)",
                 [(f"ω_{a}", 3 + k) for k, a in enumerate("xyz")], False)]
    cols = [(f"v[{k}]" if nv > 1 else None, k) for k in range(nv)]
    return [(f"{name} ({kind})", "v (SI units)", cols, False)]


def _joints_figure(time, joints, joint_types, driven, title, path) -> Path:
    panels = []
    for name, jr in joints.items():
        v = np.asarray(jr.v, dtype=float)
        for title_, ylabel, cols, rpm in _joint_panels(name, joint_types.get(name), v):
            if name in driven:
                title_ += ", driven"
            panels.append((title_, ylabel, v, cols, rpm))
    n_rows = len(panels)
    any_rpm = any(p[4] for p in panels)
    fig, grid = _Layout(f"{title}\njoint rates", [(None, [p[0]]) for p in panels], n_cols=1,
                        right=0.95 if any_rpm else None).build()
    for r, (title_, ylabel, v, cols, rpm) in enumerate(panels):
        ax = grid[r][0]
        for k, (label, col) in enumerate(cols):
            _plot(ax, time, v[:, col], color=f"C{k}", label=label)
        if any(label for label, _ in cols):
            ax.legend(loc="upper right", fontsize=8)
        _style(ax, ylabel=ylabel, last_row=r == n_rows - 1)
        if rpm:
            sec = ax.secondary_yaxis("right", functions=(_rad_s_to_rpm, _rpm_to_rad_s))
            sec.set_ylabel("rpm")
    return _save(fig, path)


def _rad_s_to_rpm(w):
    return np.asarray(w) * (30.0 / np.pi)


def _rpm_to_rad_s(n):
    return np.asarray(n) * (np.pi / 30.0)


def _points_figure(time, points, title, path) -> Path:
    """One row per recorded point: its elastic displacement components (body axes)."""
    items = list(points.items())
    fig, grid = _Layout(f"{title}\nrecorded points: elastic displacement S(P) q_f, body axes",
                        [(None, [f"{name} (on {p.body} at {_vec(p.at)} m)"]) for name, p in items],
                        n_cols=1).build()
    for r, (name, p) in enumerate(items):
        ax = grid[r][0]
        d = np.asarray(p.displacement, float)
        peak = np.nanmax(np.abs(_finite(d))) if np.any(np.isfinite(d)) else 0.0
        scale, unit = _length_unit(peak)
        for k, a in enumerate("xyz"):
            _plot(ax, time, d[:, k] * scale, color=f"C{k}", label=a)
        ax.legend(loc="upper right", fontsize=8)
        _style(ax, ylabel=f"displacement ({unit})", last_row=r == len(items) - 1)
    return _save(fig, path)


def _vec(v) -> str:
    return "[" + ", ".join(f"{x:.3g}" for x in v) + "]"


def _energy_figure(time, energy, title, path, quadrature=None) -> Path:
    """Top: the stored energies, the work fed in and the energy dissipated (J); bottom: the balance
    error (kinetic + strain + gravity + springs) − their start − work + dissipated, with the estimated
    quadrature error of the powers over the output samples when it is a sizeable part of it."""
    b = np.abs(_finite(np.asarray(energy["balance_error"], float)))
    bmax = float(np.nanmax(b, initial=0.0))
    sub = "balance error"
    if quadrature is not None and bmax > 0 and quadrature > 0.1 * bmax:
        sub += f" (about {quadrature:.2g} J of it: quadrature over the output samples, ~ output_step^4)"
    fig, grid = _Layout(f"{title}\nenergy balance", [(None, ["energies (J)"]), (None, [sub])],
                        n_cols=1).build()
    ax = grid[0][0]
    for k, key in enumerate(("kinetic", "strain", "gravity", "springs", "work", "dissipated")):
        e = np.asarray(energy[key], float)
        if np.nanmax(np.abs(_finite(e)), initial=0.0) > 0:
            _plot(ax, time, e, color=f"C{k}", label=key)
    ax.legend(loc="upper left", fontsize=8, ncol=3)
    _style(ax, ylabel="E (J)", last_row=False)
    ax = grid[1][0]
    _plot(ax, time, np.asarray(energy["balance_error"], float), color="C3")
    _style(ax, ylabel="error (J)", last_row=True)
    return _save(fig, path)
