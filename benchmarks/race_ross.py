"""flexmb against ROSS on the same rotor, side by side in one process: a Campbell diagram of 200 speeds and an
unbalance response of 200 speeds, wall times of both codes, their ratio and the largest relative differences.

Run:  python benchmarks/race_ross.py [--quick] [--json benchmarks/results/race_ross.json]
ROSS (``pip install ross-rotordynamics``; with ROSS 2.x also ``plotly<6``) is for this benchmark only, never a
dependency of flexmb; without it the script times flexmb alone and says so.

Case: Friswell et al. (2010) example 5.9.1 (scenarios/rotor_two_disks.yaml): 1.5 m steel shaft of 50 mm in six
Timoshenko elements (Cowper's shear coefficient in both codes), disks at 0.5 m and 1.0 m, bearings of 1 MN/m at
both ends (translation only, no damping); also the anisotropic variant (1 MN/m along flexmb's y = ROSS's x,
0.8 MN/m along flexmb's z = ROSS's y). Speeds 0-4000 rpm, 200 of them. Unbalance 0.1 mm on the first disk
(m e = 3.259e-3 kg m, phase 0: flexmb's body y = ROSS's x), response at that disk.
flexmb: ``modes(sc, speeds, "inertial")`` (frequencies, growth rates, whirl senses and the critical speeds by
bisection; its timed call also builds the FE model) and ``unbalance_response``. ROSS: ``run_campbell`` (ARPACK
eigenpairs at each speed, modes tracked by MAC; 6 dof per node, so its torsional mode at 650.41 rad/s is among
the first lateral ones: dropped by its whirl value NaN, hence 8 frequencies asked for 6 lateral) and
``run_unbalance_response`` (the full transfer matrix at each speed). ROSS caches run_modal and its frequency
response (lru_cache, per Rotor): each timed job builds its own Rotor from the elements (about 48 ms here), as each
flexmb job loads its scenario and builds its FE model (about 30 ms); the '(model build)' row times that part alone.
Times: time.perf_counter, best of 3 rounds after a warm-up call (--quick: 1), the jobs interleaved in each round
(the machine is shared and its speed wanders: the fastest round is the least disturbed), with one BLAS thread
(--threads; the matrices are at most 84 x 84, and two OpenBLAS threads on a loaded 2-core machine slowed ROSS 2-5
times and flexmb up to 2 times). flexmb's unbalance response models the eccentric disk itself (its matrices averaged
over the turn), ROSS adds m e Omega^2 as a force on the balanced rotor: their difference grows with e (1e-5 at
e = 0.1 mm, largest where the disk's response is small; 1e-7 at e = 1 um), apart from that the same.
"""
from __future__ import annotations

import argparse
import contextlib
import os
import sys
import time
import warnings

import numpy as np

sys.path.insert(0, os.path.dirname(__file__))
from timing import write_json  # noqa: E402

import flexmb  # noqa: E402
from flexmb.analysis.modes import Linearizer, modes, unbalance_response  # noqa: E402

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
SCEN = os.path.join(ROOT, "scenarios", "rotor_two_disks.yaml")
RPM = np.pi / 30
E, G, RHO, D, L_EL = 211e9, 81.2e9, 7810.0, 0.05, 0.25
DISKS = [(0.5, 2, 32.58972765, 0.32956362, 0.17808928, 0.28), (1.0, 4, 51.52526111, 0.80508220, 0.42358058, 0.35)]
ECC = 1e-4                    # m, the first disk's unbalance offset
N_LAT = 6                     # lateral frequencies compared


def flexmb_scenario(kyy, kzz, unbalance=False):
    stiff = f"[0 N/m, {kyy:g} N/m, {kzz:g} N/m]"
    ov = {"forces.left.stiffness": stiff, "forces.right.stiffness": stiff}
    if unbalance:
        disks = [f"{{at: {x} m, mass: {m} kg, polar_inertia: {ip} kg*m^2, diametral_inertia: {id_} kg*m^2"
                 + (f", offset: [{ECC * 1e3} mm, 0]}}" if k == 0 else "}")
                 for k, (x, _, m, ip, id_, _) in enumerate(DISKS)]
        ov["bodies.rotor.shapes.beam_fe.disks"] = "[" + ", ".join(disks) + "]"
    return flexmb.load(SCEN, overrides=ov)


def ross_rotor(rs, kxx, kyy):
    steel = rs.Material(name="friswell_steel", rho=RHO, E=E, G_s=G)
    shaft = [rs.ShaftElement(L=L_EL, idl=0.0, odl=D, material=steel, shear_effects=True, rotary_inertia=True,
                             gyroscopic=True) for _ in range(6)]
    disks = [rs.DiskElement.from_geometry(n=n, material=steel, width=0.07, i_d=D, o_d=od)
             for _, n, _, _, _, od in DISKS]
    brgs = [rs.BearingElement(n=n, kxx=kxx, kyy=kyy, cxx=0.0) for n in (0, 6)]
    return rs.Rotor(shaft, disks, brgs)


def timed(jobs, repeats):
    """Warm-up call of each job, then ``repeats`` rounds that time every job once in turn (interleaved, so that
    both codes see the same state of a shared machine): the warm-up results and the best wall times (s)."""
    out = {name: f() for name, f in jobs.items()}
    best = dict.fromkeys(jobs, float("inf"))
    for _ in range(repeats):
        for name, f in jobs.items():
            t0 = time.perf_counter()
            f()
            best[name] = min(best[name], time.perf_counter() - t0)
    return out, best


def ross_lateral(camp):
    """ROSS's Campbell as (n_speeds, N_LAT) ascending lateral frequencies and whirl labels: its torsional and
    axial modes (whirl value NaN) dropped, each speed's modes sorted (ROSS orders them by MAC tracking)."""
    wd, wv = np.asarray(camp.wd), np.asarray(camp.whirl_values)
    F = np.full((wd.shape[0], N_LAT), np.nan)
    Wh = np.full((wd.shape[0], N_LAT), "", dtype=object)
    name = {0.0: "forward", 1.0: "backward", 0.5: "mixed"}
    for i in range(wd.shape[0]):
        keep = np.flatnonzero(~np.isnan(wv[i]))
        keep = keep[np.argsort(wd[i, keep], kind="stable")][:N_LAT]
        F[i, :len(keep)] = wd[i, keep]
        Wh[i, :len(keep)] = [name.get(float(v), "?") for v in wv[i, keep]]
    return F, Wh


def race(label, kyy, kzz, speeds, repeats, rs):
    pts = {"disk1": ("rotor", np.array([DISKS[0][0], 0.0, 0.0]))}
    node, me = DISKS[0][1], DISKS[0][2] * ECC
    # each job builds its model from the inputs (flexmb: load the YAML and build the FE model; ROSS: assemble the
    # Rotor from its elements, which also starts ROSS's lru_caches empty) and runs its 200 speeds
    jobs = {"fc": lambda: modes(flexmb_scenario(kyy, kzz), speeds, "inertial"),
            "fu": lambda: unbalance_response(flexmb_scenario(kyy, kzz, True), speeds, points=pts),
            "fb": lambda: Linearizer(flexmb_scenario(kyy, kzz))}
    if rs is not None:                          # flexmb's y, z = ROSS's x, y
        jobs["rb"] = lambda: ross_rotor(rs, kyy, kzz)
        jobs["rc"] = lambda: ross_rotor(rs, kyy, kzz).run_campbell(speeds, frequencies=N_LAT + 2)
        jobs["ru"] = lambda: ross_rotor(rs, kyy, kzz).run_unbalance_response(node, me, 0.0, speeds)
    out, t = timed(jobs, repeats)
    camp, unb = out["fc"], out["fu"]
    row = {"case": label, "speeds": len(speeds), "flexmb_campbell_s": t["fc"], "flexmb_unbalance_s": t["fu"],
           "flexmb_build_s": t["fb"], "ross_build_s": t.get("rb"),
           "critical_speeds_rpm": [round(c / RPM, 2) for c in camp.critical_speeds]}
    if rs is None:
        return row
    rcamp, runb, t_rc, t_ru, t_fc, t_fu = out["rc"], out["ru"], t["rc"], t["ru"], t["fc"], t["fu"]
    # frequencies: flexmb's first N_LAT (all its modes are lateral) against ROSS's lateral ones
    Ff, Fr = np.asarray(camp.frequencies)[:, :N_LAT], ross_lateral(rcamp)[0]
    rel_f = np.abs(Ff - Fr) / Fr
    Whf, Whr = np.asarray(camp.whirl)[1:, :N_LAT], ross_lateral(rcamp)[1][1:]
    whirl_diff = int(np.sum((Whf != Whr) & (Whr != "mixed")))
    # unbalance response at the disk: flexmb's world y, z against ROSS's x, y (both Re(U e^{i Omega t}))
    Uf = np.asarray(unb.points["disk1"])[:, 1:3]
    dof = 6 * node                              # ROSS's 6 dof per node: x, y, z, alpha, beta, theta
    Ur = np.asarray(runb.forced_resp)[dof:dof + 2, :].T
    nz = np.abs(Ur).max(axis=1) > 0
    rel_u = np.abs(Uf[nz] - Ur[nz]) / np.abs(Ur[nz]).max(axis=1, keepdims=True)
    rel_amp = np.abs(np.abs(Uf[nz]) - np.abs(Ur[nz])) / np.abs(Ur[nz]).max(axis=1, keepdims=True)
    peak = np.abs(Ur).max()
    row.update({"ross_campbell_s": t_rc, "ross_unbalance_s": t_ru, "campbell_ratio": t_rc / t_fc,
                "unbalance_ratio": t_ru / t_fu, "max_rel_freq_diff": float(rel_f.max()),
                "max_rel_freq_diff_at_rest": float(rel_f[0].max()), "whirl_label_differences": whirl_diff,
                "max_rel_unbalance_diff": float(rel_u.max()), "max_rel_amplitude_diff": float(rel_amp.max()),
                "median_rel_unbalance_diff": float(np.median(rel_u)),
                "max_unbalance_diff_over_peak": float(np.abs(Uf - Ur).max() / peak), "ross_peak_m": float(peak),
                "freq_rest_rad_s": [round(float(x), 6) for x in Ff[0]],
                "freq_top_flexmb": [round(float(x), 6) for x in Ff[-1]],
                "freq_top_ross": [round(float(x), 6) for x in Fr[-1]]})
    return row


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="1 timed repeat instead of 3")
    ap.add_argument("--speeds", type=int, default=200)
    ap.add_argument("--isotropic-only", action="store_true")
    ap.add_argument("--threads", type=int, default=1, help="BLAS threads for both codes (0: the library's default)")
    ap.add_argument("--json", default=None)
    args = ap.parse_args(argv)
    limits = contextlib.nullcontext
    if args.threads > 0:
        try:
            from threadpoolctl import threadpool_limits
            limits = lambda: threadpool_limits(args.threads)  # noqa: E731
        except ImportError:
            print("threadpoolctl not installed: BLAS threads left at the library's default")
    repeats = 1 if args.quick else 3
    speeds = np.linspace(0.0, 4000.0, args.speeds) * RPM
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            import ross as rs
        who = f"ross {rs.__version__}, "
    except Exception as exc:                   # not installed, or broken (ROSS 2.x with plotly 6+)
        rs, who = None, ""
        print(f"ROSS skipped: cannot import it ({type(exc).__name__}: {str(exc).splitlines()[0][:100]}); "
              "pip install ross-rotordynamics (ROSS 2.x also needs 'plotly<6'). Timing flexmb alone.")
    print(f"{who}numpy {np.__version__}, scipy {__import__('scipy').__version__}, python {sys.version.split()[0]}; "
          f"BLAS threads {args.threads or 'default'}; best of {repeats} interleaved round(s) after a warm-up")
    cases = [("isotropic 1e6/1e6 N/m", 1e6, 1e6)]
    if not args.isotropic_only:
        cases.append(("anisotropic 1e6/0.8e6 N/m", 1e6, 0.8e6))
    rows = []
    for label, kyy, kzz in cases:
        with warnings.catch_warnings(), limits():
            warnings.simplefilter("ignore")     # ROSS's RuntimeWarnings (log dec of undamped modes)
            r = race(label, kyy, kzz, speeds, repeats, rs)
        rows.append(r)
        print(f"\n{label}, {len(speeds)} speeds 0-4000 rpm; flexmb critical speeds {r['critical_speeds_rpm']} rpm")
        print(f"  {'':14s} {'flexmb s':>10s} {'ROSS s':>10s} {'ROSS/flexmb':>12s}")
        for key, name in (("campbell", "Campbell"), ("unbalance", "unbalance"), ("build", "(model build)")):
            tf = r[f"flexmb_{key}_s"]
            if rs is None:
                print(f"  {name:14s} {tf:10.4f} {'-':>10s} {'-':>12s}")
            else:
                tr = r[f"ross_{key}_s"]
                print(f"  {name:14s} {tf:10.4f} {tr:10.4f} {tr / tf:11.1f}x")
        if rs is not None:
            print(f"  first {N_LAT} lateral frequencies: max relative difference {r['max_rel_freq_diff']:.2e} "
                  f"over all speeds ({r['max_rel_freq_diff_at_rest']:.2e} at rest); whirl labels differing "
                  f"(speeds > 0, ROSS's 'mixed' left out): {r['whirl_label_differences']}")
            print(f"  at rest (rad/s): {' '.join(f'{x:.4f}' for x in r['freq_rest_rad_s'])}")
            print(f"  at 4000 rpm flexmb: {' '.join(f'{x:.4f}' for x in r['freq_top_flexmb'])}")
            print(f"  at 4000 rpm ROSS:   {' '.join(f'{x:.4f}' for x in r['freq_top_ross'])}")
            print(f"  unbalance response at disk 1 (complex y, z vs ROSS x, y): |U_f - U_r| / |U_r| max "
                  f"{r['max_rel_unbalance_diff']:.2e} (median {r['median_rel_unbalance_diff']:.1e}; amplitudes "
                  f"{r['max_rel_amplitude_diff']:.2e}; over the peak {r['ross_peak_m']:.3g} m: "
                  f"{r['max_unbalance_diff_over_peak']:.1e})")
    if rs is not None:
        worst = max(r["max_rel_freq_diff"] for r in rows)
        slow = min(min(r["campbell_ratio"], r["unbalance_ratio"]) for r in rows)
        print(f"\nsummary: flexmb faster by {slow:.1f}x at least (goal 10x); "
              f"largest relative frequency difference {worst:.2e} (goal 1e-4)")
    write_json(args.json, rows)


if __name__ == "__main__":
    main()
