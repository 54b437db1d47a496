"""``flexmb modes``: linearise about steady spin, print whirl frequencies and growth rates, write a
Campbell diagram and a stability plot."""
from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from ..files.storage import atomic_write

TWO_PI = 2.0 * np.pi


def add_parser(verbs, key_value=str) -> None:
    """Add the verb; ``key_value`` validates KEY=VALUE options (the CLI's own checker)."""
    p = verbs.add_parser(
        "modes", help="whirl frequencies, growth rates and Campbell diagrams about steady spin",
        description="Linearise the scenario about steady spin at each speed (drivers frozen at that speed, "
                    "base motion off) and print whirl frequencies (rad/s) and growth rates (1/s).")
    p.add_argument("scenario", metavar="SCENARIO", help="scenario YAML file")
    p.add_argument("--speeds", metavar="SPEC", default=None,
                   help="a list ('0, 2250, 10000 rpm') or a range start:stop:count ('0:25000:51 rpm'); "
                        "default: the scenario's modes.speeds")
    p.add_argument("--frame", choices=("body", "inertial"), default=None,
                   help="body (rotating) frame, or inertial frame with forward/backward whirl (axisymmetric "
                        "rotors); default: the scenario's modes.frame or body")
    p.add_argument("--joint", default=None, help="the revolute joint whose speed is swept (default: the only "
                                                   "driven spinning joint)")
    p.add_argument("--json", action="store_true", help="print one JSON object on stdout instead of the table")
    p.add_argument("--out", metavar="DIR", default=None,
                   help="write campbell.png (fan.png for a body spun about a transverse axis), stability.png "
                        "and modes.json into DIR")
    p.add_argument("--set", dest="overrides", metavar="KEY=VALUE", action="append", default=[], type=key_value,
                   help="override a scenario key by its dotted path (repeatable)")
    p.add_argument("--compare", metavar="KEY=VALUE[;KEY=VALUE]", action="append", default=[],
                   help="add a variant of the scenario (overrides separated by ';') to the plots, "
                        "e.g. 'bodies.shaft.formulation=classical' (repeatable)")
    p.add_argument("--vary", metavar="KEY=SPEC", default=None,
                   help="repeat the analysis for each value of one more key (e.g. a bearing stiffness or a "
                        "diameter: '0.01:0.04:7 m'): the critical-speed map (table, --json, --out "
                        "critical_speed_map.png and modes_sweep.h5)")
    p.add_argument("--unbalance", action="store_true",
                   help="also the unbalance response at the scenario's outputs.points: amplitude and phase against "
                        "speed (table, --json 'unbalance_response', --out bode.png)")
    p.add_argument("--debug", action="store_true", help="show the traceback of an unexpected error")


def run(args, load_scenario) -> int:
    """Run the verb; errors propagate to the CLI's exit-code mapping."""
    from ..errors import ModelError, ScenarioError
    from ..analysis.modes import modes
    from ..description.units import speeds_to_si
    sc = load_scenario(args.scenario, list(args.overrides))
    if args.speeds is not None:
        try:
            args.speeds = speeds_to_si(args.speeds)
        except ValueError as e:
            raise ScenarioError(f"--speeds: {e}") from None
    frame = args.frame or (sc.modes.frame if sc.modes else "body")
    if args.vary:
        return _run_vary(args, sc, frame)
    try:
        camp = modes(sc, args.speeds, frame, joint=args.joint, label="this scenario" if args.compare else "")
        camps = [camp]
        for spec in args.compare:
            ov = list(args.overrides) + [s.strip() for s in spec.split(";") if s.strip()]
            variant = load_scenario(args.scenario, ov)
            camps.append(modes(variant, camp.speeds, frame, joint=args.joint, label=spec))
    except ModelError as e:
        raise ModelError(f"{args.scenario}: {e}") from None
    resp = None
    if args.unbalance:
        from ..analysis.modes import unbalance_response
        try:
            resp = unbalance_response(sc, camp.speeds, joint=args.joint)
        except ModelError as e:
            raise ModelError(f"{args.scenario}: {e}") from None
    data = camp.to_json()
    if resp is not None:
        data["unbalance_response"] = resp.to_json()
    if args.compare:
        data["compare"] = [dict(c.to_json(), label=c.label) for c in camps[1:]]
    if args.out:
        from ..viz.campbell import plot_campbell, plot_stability
        out = Path(args.out)
        out.mkdir(parents=True, exist_ok=True)
        title = f"{sc.name}: {sc.description}" if sc.description else sc.name
        name = "fan.png" if camp.transverse else "campbell.png"     # plot_campbell draws a fan plot then
        files = [plot_campbell(camps, out / name, title=title),
                 plot_stability(camps, out / "stability.png", title=title)]
        if resp is not None:
            from ..viz.campbell import plot_bode
            files.append(plot_bode(resp, out / "bode.png", title=title))
        atomic_write(out / "modes.json", lambda f: f.write(json.dumps(data, indent=1) + "\n"), mode="w")
        files.append(out / "modes.json")
    if args.json:
        print(json.dumps(data))
        return 0
    print(format_table(camp, sc.name))
    if resp is not None:
        print(format_unbalance(resp))
    if args.out:
        print("files written:")
        for f in files:
            print(f"  {f}")
    return 0


def format_unbalance(resp) -> str:
    """Per point: the largest lateral amplitude over the speeds and where."""
    lines = ["unbalance response (non-rotating frame), largest lateral amplitude per point:"]
    for name, U in resp.points.items():
        r = np.hypot(np.abs(U[:, 1]), np.abs(U[:, 2])) / np.sqrt(2.0)
        i = int(np.argmax(r))
        lines.append(f"  {name}: {np.abs(U[i, 1]) * 1e6:.4g} um (y), {np.abs(U[i, 2]) * 1e6:.4g} um (z) at "
                     f"{resp.speeds[i] * 60 / TWO_PI:.1f} rpm")
    lines += [f"note: {n}" for n in resp.notes]
    return "\n".join(lines)


def format_table(camp, name: str, max_modes: int = 8) -> str:
    if not camp.joint:
        what = "frequencies (rad/s) and growth rates (1/s) at rest (no spinning joint)"
    elif camp.transverse:
        what = (f"{camp.frame}-frame frequencies (rad/s) and growth rates (1/s), speed swept on joint "
                f"'{camp.joint}' (spin across the body: a fan plot)")
    else:
        what = (f"{camp.frame}-frame whirl frequencies (rad/s) and growth rates (1/s), speed swept on joint "
                f"'{camp.joint}'")
    lines = [f"{name}: {what}"]
    tags = camp.planes if camp.transverse else camp.whirl
    short = {"forward": "F", "backward": "B", "in-plane": "I", "out-of-plane": "O"}
    m = min(camp.frequencies.shape[1], max_modes)
    head = f"{'speed (rpm)':>12} " + " ".join(f"{'f' + str(k + 1):>10} {'g' + str(k + 1):>9}" for k in range(m))
    lines.append(head)
    for w, f, g, wh in zip(camp.speeds, camp.frequencies, camp.growth_rates, tags):
        cells = []
        for k in range(m):
            if np.isnan(f[k]):
                cells.append(f"{'':>10} {'':>9}")
            else:
                tag = short.get(wh[k], " ")
                cells.append(f"{f[k]:>9.2f}{tag} {g[k]:>9.3g}")
        lines.append(f"{w * 60 / TWO_PI:>12.1f} " + " ".join(cells))
    if camp.frequencies.shape[1] > m:
        lines.append(f"({camp.frequencies.shape[1] - m} more per speed; --json or --out for all)")
    if camp.transverse:
        lines.append("I/O: in-plane / out-of-plane bending (bending direction in / across the plane of rotation)")
    elif camp.joint:
        lines.append("F/B: forward/backward whirl relative to the spin"
                     + (" (inertial frame)" if camp.frame == "inertial" else " (shaft frame)"))
    lines += [f"note: {n}" for n in camp.notes]
    lines += format_critical(camp)
    unstable = np.nanmax(camp.growth_rates, axis=1) > 1e-9 * max(1.0, float(np.nanmax(camp.frequencies)))
    if unstable.any():
        lines.append("unstable at: " + ", ".join(f"{w * 60 / TWO_PI:.0f}" for w in camp.speeds[unstable]) + " rpm")
    return "\n".join(lines)



def format_critical(camp) -> list[str]:
    """The critical speeds (``Campbell.critical``), one line each: speed, the mode's damping ratio, log decrement
    and amplification factor there, the whirl's direction and shape, and whether it is too damped to matter."""
    from ..analysis.modes import NEARLY_LINEAR, TOO_DAMPED
    crit = getattr(camp, "critical", None) or []
    if not crit:
        return []
    lines = ["critical speeds (the 1x line crosses a whirl branch the unbalance excites, inertial frame):",
             f"  {'rpm':>10} {'rad/s':>10} {'damping ratio':>14} {'log dec.':>9} {'AF':>7}  whirl"]
    for c in crit:
        af = c.amplification_factor
        af = f"{af:7.3g}" if np.isfinite(af) else f"{'inf':>7}"
        lines.append(f"  {c.speed * 60 / TWO_PI:>10.1f} {c.speed:>10.2f} {c.damping_ratio:>14.3g} {c.log_decrement:>9.3g} "
                     f"{af}  {c.label}")
    lines.append(f"  AF: amplification factor 1/(2 damping ratio); too damped to matter: damping ratio > {TOO_DAMPED:g} "
                 f"(AF < 2.5, API 684); nearly linear: whirl ellipse axes ratio < {NEARLY_LINEAR:g}")
    return lines


def _run_vary(args, sc, frame) -> int:
    """``--vary``: the analysis for every value of one more key; the critical-speed map."""
    from ..errors import ModelError, ScenarioError
    from ..analysis.sweep import modes_sweep, parse_vary, plot_critical_speed_map, write_dataset
    try:
        axis = parse_vary(args.vary)
    except ValueError as exc:
        raise ScenarioError([f"--vary {args.vary}: {exc}"]) from None
    try:
        ds, camps = modes_sweep(args.scenario, axis.key, list(axis.items), speeds=args.speeds, frame=frame,
                                joint=args.joint, overrides=args.overrides)
    except ModelError as exc:
        raise ModelError(f"{args.scenario}: {exc}") from None
    crit = [[float(c) for c in cp.critical_speeds] for cp in camps]
    if args.out:
        out = Path(args.out)
        out.mkdir(parents=True, exist_ok=True)
        write_dataset(ds, out / "modes_sweep.h5")
        title = f"{sc.name}: {sc.description}" if sc.description else sc.name
        plot_critical_speed_map(ds, out / "critical_speed_map.png", title=title)
    if args.json:
        print(json.dumps({"frame": frame, "key": axis.key, "values_si": [v if isinstance(v, str) else float(v)
                                                                           for v in axis.values],
                          "unit": axis.unit, "speeds_rad_s": [float(s) for s in camps[0].speeds],
                          "critical_speeds_rad_s": crit,
                          "frequencies_rad_s": [cp.to_json()["frequencies_rad_s"] for cp in camps]}))
        return 0
    print(f"{sc.name}: critical speeds (1x line crossing a forward whirl branch, {frame} frame) against {axis.key}")
    for item, c in zip(axis.items, crit):
        print(f"  {item:>16}: " + (", ".join(f"{w * 60 / TWO_PI:.1f} rpm" for w in c) or "none in the speed range"))
    if args.out:
        print("files written:")
        print(f"  {Path(args.out) / 'critical_speed_map.png'}")
        print(f"  {Path(args.out) / 'modes_sweep.h5'}   (xarray.open_dataset(path, engine='h5netcdf'))")
    return 0
