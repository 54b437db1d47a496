"""Geometric stiffening (``beam_modes.geometric_stiffening``) against published numbers and independent
models: rotating cantilever frequencies (Wright et al. 1982 / Hodges & Rutkowski 1981 tables, Southwell
coefficients), Kane, Ryan & Banerjee's spin-up beam (1987) against a modal model written here, Greenhill's
self-weight buckling, and the invariants of the shortening field against direct integrals.

Which terms are kept (the choice the engine makes, see flexmb/bodies/ffr.py): the kinetic energy to second
order in the elastic coordinates with the second-order field ū2 = −½∫₀ˣ(v′² + w′²)dξ e_x, so the flexible
equations carry the linearised geometric stiffness Γ(a0) q of whatever reference acceleration field a0 acts
(spin, hub offset, gravity, base motion) and the reference equations its reactions (the hub feels the
stiffening, energy is conserved exactly). The tests of that choice: energy and momentum conservation of a
free stiffened body; the prescribed linear form equal to the flexible rows of the full equations
(tests/test_ffr_identities.py, random second-order fields); the driven and the torque-driven hub agreeing.
"""
from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np
import pytest
import yaml
from scipy.integrate import quad, solve_ivp
from scipy.optimize import brentq

import flexmb
from flexmb import cli

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(Path(__file__).resolve().parent))

# Hodges & Rutkowski (AIAA J. 19, 1981) / Wright, Smith, Thresher & Wang (J. Appl. Mech. 49, 1982): first and
# second flapwise frequencies of a uniform cantilever rotating about its root (no hub radius), both
# frequency and speed in units of sqrt(EI / (rho A L^4)), at nondimensional speeds 0 ... 12.
WRIGHT_FLAP = {
    0: (3.5160, 22.0345), 1: (3.6816, 22.1810), 2: (4.1373, 22.6149), 3: (4.7973, 23.3203),
    4: (5.5850, 24.2733), 5: (6.4495, 25.4461), 6: (7.3604, 26.8091), 7: (8.2996, 28.3341),
    8: (9.2568, 29.9954), 9: (10.2257, 31.7705), 10: (11.2023, 33.6404), 11: (12.1843, 35.5890),
    12: (13.1702, 37.6031)}
SOUTHWELL = (1.1933, 6.4782)        # d(omega^2)/d(Omega^2) at Omega -> 0, modes 1 and 2 (same units)
GREENHILL = 7.837347                # q_cr L^3 / EI of a standing column clamped at its base: (1.5 j)^2,
                                    # j = 1.866350859 the first zero of the Bessel function J_{-1/3}

UNIT_BLADE = """\
name: unit_blade
bodies:
  blade:
    kind: flexible
    geometry: {length: 1 m, section: {general: {area: 1e-4 m^2, second_moment: 1e-8 m^4}}}
    material: {youngs_modulus: 1e8 Pa, density: 1e4 kg/m^3}
    shapes: {beam_modes: {boundary: clamped-free, bending: 12, geometric_stiffening: true}}
joints:
  hub: {type: revolute, axis: z, parent: world, child: blade}
drivers:
  hub: {speed: 1 rad/s}
solver: {t_end: 1 s, output_step: 0.01 s}
"""
"""rho A = EI = L = 1: frequencies and speeds in rad/s are the tables' nondimensional numbers; spin about z,
so z bending is out of the plane of rotation (flapwise) and y bending in it (chordwise)."""


@pytest.fixture(scope="module")
def unit_blade(tmp_path_factory):
    p = tmp_path_factory.mktemp("blade") / "unit_blade.yaml"
    p.write_text(UNIT_BLADE)
    return flexmb.load(str(p))


def _family(camp, i, plane):
    return np.array([f for f, pl in zip(camp.frequencies[i], camp.planes[i]) if pl == plane])


def test_rotating_cantilever_matches_the_published_tables(unit_blade):
    """Flapwise modes 1 and 2 at nondimensional speeds 0-12 against the tables, to 2e-4 relative: the
    tables give 5 digits (rounding up to 1.4e-5 relative) and 12 clamped-free modes as Ritz basis
    converge to about 2e-5 at speed 12 (measured: largest difference 1.3e-5). The chordwise modes obey
    omega_in^2 = omega_flap^2 - Omega^2 exactly (the same stiffening, minus the centrifugal softening
    of in-plane motion), here to round-off."""
    speeds = np.array(sorted(WRIGHT_FLAP), float)
    camp = flexmb.modes(unit_blade, speeds=speeds)
    assert camp.transverse and camp.critical_speeds == []
    for i, lam in enumerate(speeds):
        flap = _family(camp, i, "out-of-plane")
        chord = _family(camp, i, "in-plane")
        np.testing.assert_allclose(flap[:2], WRIGHT_FLAP[int(lam)], rtol=2e-4)
        np.testing.assert_allclose(chord[:4] ** 2, flap[:4] ** 2 - lam ** 2, rtol=1e-10, atol=1e-9)
        assert set(camp.kinds[i][~np.isnan(camp.frequencies[i])]) == {"lateral"}


def _textbook_cantilever_mode(n):
    """phi(xi) = cosh - cos - s (sinh - sin) of a unit clamped-free beam and its slope (independent of
    flexmb's bounded basis; fine for the two low modes here)."""
    bl = brentq(lambda b: 1.0 + math.cos(b) * math.cosh(b), (2 * n - 1) * math.pi / 2 - 0.5,
                (2 * n - 1) * math.pi / 2 + 0.5)
    s = (math.cosh(bl) + math.cos(bl)) / (math.sinh(bl) + math.sin(bl))

    def phi(x):
        return math.cosh(bl * x) - math.cos(bl * x) - s * (math.sinh(bl * x) - math.sin(bl * x))

    def dphi(x):
        return bl * (math.sinh(bl * x) + math.sin(bl * x) - s * (math.cosh(bl * x) - math.cos(bl * x)))
    return phi, dphi


def test_southwell_coefficients(unit_blade):
    """d(omega^2)/d(Omega^2) at Omega -> 0 for the first two flapwise modes: the published 1.1933 and
    6.4782, and the Rayleigh quotient of the non-rotating mode, int (1 - x^2)/2 phi'^2 / int phi^2, computed
    here by adaptive quadrature of the textbook mode (independent of the engine's modes and rules). At
    Omega = 1e-3 the slope differs from its limit by O(Omega^2) = 1e-6; tolerance 1e-4 (the published
    digits)."""
    eps = 1e-3
    camp = flexmb.modes(unit_blade, speeds=[0.0, eps])
    f0, f1 = _family(camp, 0, "out-of-plane")[:2], _family(camp, 1, "out-of-plane")[:2]
    slope = (f1 ** 2 - f0 ** 2) / eps ** 2
    np.testing.assert_allclose(slope, SOUTHWELL, rtol=1e-4)
    for k in (1, 2):
        phi, dphi = _textbook_cantilever_mode(k)
        num = quad(lambda x: 0.5 * (1 - x * x) * dphi(x) ** 2, 0, 1, epsabs=0, epsrel=1e-13, limit=200)[0]
        den = quad(lambda x: phi(x) ** 2, 0, 1, epsabs=0, epsrel=1e-13, limit=200)[0]
        assert slope[k - 1] == pytest.approx(num / den, rel=1e-5)


def test_hub_offset_adds_its_share_of_stiffening(tmp_path):
    """A blade clamped at a hub radius r = 0.3 L (a fixed joint offset from the spin axis): the root's
    centripetal acceleration loads the whole blade, so the Southwell slope of flapwise mode k becomes
    K_k + (r/L) ∫(1 − x)φ′² / ∫φ² (Rayleigh quotient of the textbook mode, adaptive quadrature here);
    1e-5 relative at Omega = 1e-3."""
    text = UNIT_BLADE.replace("hub: {type: revolute, axis: z, parent: world, child: blade}",
                              "hub: {type: revolute, axis: z, parent: world}\n"
                              "  root: {type: fixed, parent: hub, child: blade, origin: {position: [0.3 m, 0, 0]}}")
    p = tmp_path / "offset.yaml"
    p.write_text(text)
    eps = 1e-3
    camp = flexmb.modes(flexmb.load(str(p)), speeds=[0.0, eps])
    f0, f1 = _family(camp, 0, "out-of-plane")[:2], _family(camp, 1, "out-of-plane")[:2]
    slope = (f1 ** 2 - f0 ** 2) / eps ** 2
    for k in (1, 2):
        phi, dphi = _textbook_cantilever_mode(k)
        den = quad(lambda x: phi(x) ** 2, 0, 1, epsabs=0, epsrel=1e-13, limit=200)[0]
        k0 = quad(lambda x: 0.5 * (1 - x * x) * dphi(x) ** 2, 0, 1, epsabs=0, epsrel=1e-13, limit=200)[0] / den
        k1 = quad(lambda x: (1 - x) * dphi(x) ** 2, 0, 1, epsabs=0, epsrel=1e-13, limit=200)[0] / den
        assert slope[k - 1] == pytest.approx(k0 + 0.3 * k1, rel=1e-5)


def test_shortening_invariants_equal_direct_integrals():
    """Γ of the shortening field against integrals computed here: for e_x (axial load) Γ = −∫ρA (L − x)
    φ′φ′ᵀ dx, for the centrifugal field x e_x Γ = −∫ρA (L² − x²)/2 φ′φ′ᵀ dx (the centrifugal stiffness of
    the issue), by adaptive quadrature of the engine's mode slopes; 1e-10 relative."""
    from flexmb.shapes import shape_set
    sc = flexmb.load(str(REPO / "scenarios" / "kane_spinup.yaml"))
    spec = sc.bodies["beam"]
    sh = shape_set(spec)
    pts, wts = sh.volume_rule()
    rw = wts * spec.material.density
    from flexmb.bodies.ffr import gamma_fields
    G = sh.second_order_work(pts, rw, gamma_fields(pts))
    rhoA, L = spec.material.density * 4e-4, 10.0
    modes = sh.bending_modes
    n = len(modes)
    for f, weight in ((0, lambda x: L - x), (6, lambda x: 0.5 * (L * L - x * x))):
        ref = np.array([[quad(lambda x: -rhoA * weight(x) * modes[a].dphi(x) * modes[b].dphi(x), 0, L,
                              epsabs=0, epsrel=1e-12, limit=200)[0] for b in range(n)] for a in range(n)])
        np.testing.assert_allclose(G[f], ref, rtol=1e-10, atol=1e-10 * np.abs(ref).max())
    # the other fields see no shortening: the section is symmetric (x-components y, z of ẽ_k ū0 and ū0)
    for f in (1, 2, 4, 5, 7, 8):
        assert np.abs(G[f]).max() <= 1e-12 * np.abs(G[0]).max()


# ----------------------------------------------------------------------------------- Kane's spin-up beam
def kane_modal_model(t_eval, n=5, ws=6.0, Ts=15.0, rtol=1e-11):
    """Tip deflection (rotating frame) of Kane's beam from modal equations written here: textbook
    clamped-free modes, M q̈ + [K + Ω²(K_G − M)] q = −θ̈ ∫ρA x φ dx, K_G = ∫ρA (L² − x²)/2 φ′φ′ᵀ dx (the
    centrifugal stiffness), rigid hub, no rotary inertia; integrated by scipy's DOP853 (rtol 1e-11 unless
    given)."""
    L, EI, rhoA = 10.0, 7e10 * 2e-7, 3000 * 4e-4
    modes = [_textbook_cantilever_mode(k) for k in range(1, n + 1)]
    x, w = np.polynomial.legendre.leggauss(200)
    x, w = 0.5 * L * (x + 1), 0.5 * L * w
    h = 1e-5
    Phi = np.array([[p(xi / L) for xi in x] for p, _ in modes])                 # (n, n_x)
    dPhi = np.array([[d(xi / L) / L for xi in x] for _, d in modes])
    ddPhi = np.array([[(d((xi + h) / L) - d((xi - h) / L)) / (2 * h * L) for xi in x] for _, d in modes])
    M = rhoA * (Phi * w) @ Phi.T
    K = EI * (ddPhi * w) @ ddPhi.T
    KG = rhoA * (dPhi * (w * 0.5 * (L * L - x * x))) @ dPhi.T
    b = rhoA * (Phi * (w * x)).sum(1)
    tip = np.array([p(1.0) for p, _ in modes])
    Minv = np.linalg.inv(M)

    def speed(t):
        if t >= Ts:
            return ws, 0.0
        return ws * (t / Ts - math.sin(2 * math.pi * t / Ts) / (2 * math.pi)), ws / Ts * (1 - math.cos(2 * math.pi * t / Ts))

    def rhs(t, y):
        q, qd = y[:n], y[n:]
        W, a = speed(t)
        return np.concatenate([qd, Minv @ (-(K + W * W * (KG - M)) @ q - a * b)])

    sol = solve_ivp(rhs, (0, t_eval[-1]), np.zeros(2 * n), method="DOP853", t_eval=t_eval, rtol=rtol,
                    atol=1e-2 * rtol)
    return sol.y[:n].T @ tip


@pytest.fixture(scope="module")
def kane_run():
    return flexmb.simulate(flexmb.load(str(REPO / "scenarios" / "kane_spinup.yaml")))


def test_kane_spinup_matches_the_independent_modal_model(kane_run):
    """The scenario's tip deflection (hub frame) equals the modal model above to 1e-6 of its peak: the two
    are the same equations written independently (the engine's through the FFR invariants and Pinocchio's
    frame motion), so the difference is the integrators' (scenario rtol 1e-6, measured 4.9e-10 m)."""
    r = kane_run
    y = r.points["tip"].displacement[:, 1]
    ref = kane_modal_model(r.time)
    assert np.abs(y - ref).max() <= 1e-6 * np.abs(ref).max()


def test_kane_spinup_peak_and_bounds(kane_run):
    """Peak tip deflection -0.574 m at 6.76 s. The published curves (Kane, Ryan & Banerjee 1987, the
    6 rad/s case, read as 'about half a metre' in the issue) are not in our reach as numbers; an independent
    large-deformation beam simulation of the benchmark (WenQuest MBD verification manual, public) gives
    -0.5752 m (10 elements) and -0.5724 m (20 elements). Asserted: within 1 % of -0.5724 m, the peak while the
    hub accelerates, and the beam back within 5 mm of straight after the spin-up."""
    r = kane_run
    y = r.points["tip"].displacement[:, 1]
    k = int(np.argmin(y))
    assert y[k] == pytest.approx(-0.5724, rel=0.01)
    assert 5.0 < r.time[k] < 9.0
    assert np.abs(y[r.time >= 15.0]).max() < 5e-3
    assert r.warnings == []
    assert r.wall_time_s < 30.0            # sanity only; the timing is measured in benchmarks/


def test_kane_spinup_diverges_without_stiffening():
    """The linear model: the in-plane bending's centrifugal softening stays, its stiffening is lost; above
    3.80 rad/s (t = 8.5 s) nothing holds the beam: the tip passes 50 m by 10 s (the issue saw -72 m) and the
    run says its results left the small-deflection range, pointing at geometric_stiffening."""
    r = flexmb.simulate(flexmb.load(str(REPO / "scenarios" / "kane_spinup_linear.yaml"),
                                    overrides={"solver.t_end": "12 s"}))
    y = r.points["tip"].displacement[:, 1]
    assert abs(y[np.searchsorted(r.time, 10.0)]) > 50.0
    assert len(r.warnings) == 1 and "geometric_stiffening: true" in r.warnings[0]


# ----------------------------------------------------------------------------------- hanging, standing
def _lowest(sc):
    """σ² − ω² of the lowest mode at rest (−ω² while it oscillates, σ² once it diverges): smooth through
    the buckling load."""
    camp = flexmb.modes(sc)
    f, g = camp.frequencies[0], camp.growth_rates[0]
    return float(np.nanmax(g) ** 2 - np.nanmin(f) ** 2) if np.nanmin(f) < 1e-9 else -float(np.nanmin(f)) ** 2


def test_standing_rod_buckles_at_greenhills_load():
    """The standing rod's lowest frequency at rest goes to zero (and then a growth rate appears) at the
    gravity where q L³/EI = 7.837347 (Greenhill); found by root finding on the gravity magnitude through
    ``flexmb.modes``. Tolerance 1e-4 relative: 5 clamped-free modes give a Ritz estimate from above,
    7.83764 (3.7e-5 high)."""
    path = str(REPO / "scenarios" / "standing_rod.yaml")
    base = flexmb.load(path)
    spec = base.bodies["rod"]
    E, rho, L = spec.material.youngs_modulus, spec.material.density, spec.geometry.length
    d = spec.geometry.section.outer_diameter
    EI_over_rhoA = E * (d * d / 16.0) / rho

    def lowest(gmag):
        return _lowest(flexmb.load(path, overrides={"gravity": f"[0, 0, {-gmag}]"}))
    g_cr = brentq(lowest, 9.81, 40.0, xtol=1e-10, rtol=1e-12)
    assert g_cr * L ** 3 / EI_over_rhoA == pytest.approx(GREENHILL, rel=1e-4)
    w0 = math.sqrt(-lowest(1e-12))
    assert w0 == pytest.approx(1.8751040687119611 ** 2 * math.sqrt(EI_over_rhoA) / L ** 2, rel=1e-9)
    assert math.sqrt(-lowest(0.99 * g_cr)) < 0.15 * w0          # ω₁ ∝ √(1 − g/g_cr) near buckling
    assert lowest(1.01 * g_cr) > 0                               # beyond it: a real, growing root


def test_hanging_rod_is_stiffened_and_standing_rod_softened():
    """At 9.81 m/s² (the scenarios): hanging 2.67 rad/s, no gravity 1.98 rad/s, standing 0.83 rad/s (82 % of
    the buckling load); the hanging one rises monotonically with gravity, the standing one falls."""
    f = {}
    for k in ("hanging", "standing"):
        for gmag in (0.0, 5.0, 9.81):
            sc = flexmb.load(str(REPO / "scenarios" / f"{k}_rod.yaml"), overrides={"gravity": f"[0, 0, {-gmag}]"})
            f[k, gmag] = math.sqrt(-_lowest(sc))
    assert f["hanging", 0.0] == pytest.approx(f["standing", 0.0], rel=1e-12)
    assert f["hanging", 0.0] < f["hanging", 5.0] < f["hanging", 9.81]
    assert f["standing", 0.0] > f["standing", 5.0] > f["standing", 9.81]
    assert (f["hanging", 9.81], f["standing", 9.81]) == (pytest.approx(2.67, abs=0.01), pytest.approx(0.83, abs=0.01))


def test_standing_rod_runs_at_the_softened_frequency_and_conserves_energy():
    """The time simulation of the standing rod swings at the frequency ``flexmb modes`` gives (zero
    crossings of the tip over 20 s: 0.1324 Hz vs 0.1324 Hz from 0.8317 rad/s; the 50 mm start excites
    the first mode only to within the mode mix, tolerance 1 %), with energy (gravity's potential through
    the second-order moment included) conserved to 1e-9 of the potential energy."""
    sc = flexmb.load(str(REPO / "scenarios" / "standing_rod.yaml"))
    r = flexmb.simulate(sc)
    y = r.points["tip"].displacement[:, 1]
    z = r.time[np.flatnonzero(np.diff(np.sign(y)) != 0)]
    f_run = 1.0 / (2.0 * np.mean(np.diff(z)))
    f_modes = math.sqrt(-_lowest(sc)) / (2 * math.pi)
    assert f_run == pytest.approx(f_modes, rel=0.01)
    e = r.energy
    assert np.abs(e["balance_error"]).max() < 1e-9 * np.abs(e["gravity"]).max()


# ----------------------------------------------------------------------------------- free reference motion
@pytest.mark.parametrize("rotary", ["none", "consistent"])
def test_free_stiffened_beam_conserves_energy_and_momentum(rotary):
    """A free-floating stiffened beam tumbling about a transverse axis (the stiffening acts; no gravity, no
    damping; also with the consistent rotary inertia's field added): energy, linear and angular momentum are conserved - the second-order kinetic energy is a
    proper Lagrangian and the reference equations carry the stiffening's reactions (the choice of terms
    kept); tolerances 1e-9 relative (rtol 1e-11)."""
    from builders import Sim, free_scenario
    from flexmb.description.spec import BeamModes, BodyKind, BodySpec, Boundary, Geometry, Material, RotaryInertia, Section
    body = BodySpec(name="beam", kind=BodyKind.FLEXIBLE,
                    geometry=Geometry(2.0, Section("general", area=4e-4, second_moment_y=2e-7, second_moment_z=2e-7)),
                    material=Material(7e10, 3000.0),
                    shapes=BeamModes(Boundary.FREE_FREE, 0, 2, ("y", "z"), RotaryInertia(rotary), True))
    sc = free_scenario(body, v_lin=(0.2, 0.0, 0.1), omega=(0.3, 0.5, 12.0), q0={"y.1": 0.02, "z.2": 0.005},
                       t_end=0.2, output_step=0.01, rtol=1e-11)
    s = Sim(sc)
    r = flexmb.simulate(sc)
    E = r.energy["kinetic"] + r.energy["strain"]
    assert np.abs(E - E[0]).max() <= 1e-9 * abs(E[0])
    P, H = zip(*(s.momentum(t, y) for t, y in zip(r.time, _states(r, s))))
    P, H = np.array(P), np.array(H)
    assert np.abs(P - P[0]).max() <= 1e-9 * np.linalg.norm(P[0])
    assert np.abs(H - H[0]).max() <= 1e-9 * np.linalg.norm(H[0])
    assert s.flex.dyn.inv.Gamma is not None and np.abs(s.flex.dyn.inv.Gamma[6]).max() > 0


def _states(r, s):
    """Rebuild state vectors from the results (free flyer: q = [x, quat], v body; then q_f, q̇_f)."""
    q = r.joints["float"].q
    v = r.joints["float"].v
    b = r.bodies["beam"]
    return np.hstack([q, b.q_f, v, b.q_f_dot])


def _torque_driven(prescribed_yaml: dict, res, every: int) -> dict:
    d = {k: v for k, v in prescribed_yaml.items() if k != "drivers"}
    t, tau = res.time[::every], res.joints["hub"].driver_force[::every]
    d["forces"] = {"hub_torque": {"type": "torque", "joint": "hub",
                                  "torque": {"table": {"time": t.tolist(), "values": tau.tolist()}}}}
    return d


HUB = {"name": "kane_hub", "description": "Kane's beam on a hub with inertia",
       "bodies": {"beam": {"model": str(REPO / "models" / "kane_beam.yaml")},
                  "disk": {"kind": "rigid", "mass": "50 kg", "inertia": ["100 kg*m^2"] * 3}},
       "joints": {"hub": {"type": "revolute", "axis": "z", "parent": "world", "child": "disk"},
                  "root": {"type": "fixed", "parent": "disk", "child": "beam"}},
       "drivers": {"hub": {"spin_up": {"final_speed": "6 rad/s", "duration": "15 s"}}},
       "outputs": {"points": {"tip": {"body": "beam", "at": ["10 m", 0, 0]}}},
       "solver": {"t_end": "8 s", "output_step": "0.01 s", "rtol": 1e-10}}


@pytest.mark.slow
def test_driven_and_torque_driven_hub_agree(tmp_path):
    """Kane's stiffened beam on a hub with inertia (100 kg m², the beam's own is 400): driven by the
    spin-up profile, then free with the torque the driver applied (``driver_force``, inverse dynamics,
    tabulated every 0.01 s and interpolated linearly). Over the first 8 s (the peak at 6.8 s included) the
    hub angle agrees to 3e-5 rad and the tip deflection to 1e-5 m: the table's interpolation dominates - a
    linear interpolant of a convex τ(t) is biased by about τ'' h²/12 (τ'' ≤ 35 N m/s², h = 0.01 s), i.e. an
    angular acceleration error of 6e-7 rad/s² on 500 kg m², 2e-5 rad after 8 s (measured 6.7e-6 rad,
    9.1e-7 m)."""
    p = tmp_path / "driven.yaml"
    p.write_text(yaml.safe_dump(HUB))
    driven = flexmb.simulate(flexmb.load(str(p)))
    assert np.isfinite(driven.joints["hub"].driver_force).all()
    q = tmp_path / "free.yaml"
    q.write_text(yaml.safe_dump(_torque_driven(HUB, driven, 1) | {"solver": {"t_end": "8 s", "output_step": "0.01 s",
                                                                             "rtol": 1e-9}}))
    free = flexmb.simulate(flexmb.load(str(q)))
    assert np.abs(free.joints["hub"].q[:, 0] - driven.joints["hub"].q[:, 0]).max() < 3e-5
    yd, yf = driven.points["tip"].displacement[:, 1], free.points["tip"].displacement[:, 1]
    assert np.abs(yf - yd).max() < 1e-5 and yd.min() < -0.5
    assert np.abs(free.energy["balance_error"]).max() < 1e-6 * np.abs(free.energy["kinetic"]).max()


@pytest.mark.slow
def test_massless_free_hub_reports_the_second_order_breakdown(tmp_path, capsys):
    """Kane's beam directly on a free, torque-driven hub (no hub inertia): the second-order kinetic energy
    loses positive definiteness at about 5 % deflection (t = 5.2 s; the beam's clamped first mode is then
    almost a rigid turn about the hub, so its mass left after the turn is a small difference that the
    second-order terms overwhelm). The run stops with exit 3 naming the cause and the remedy, keeping what
    was computed; with a hub of inertia (the test above) it runs."""
    d = dict(HUB)
    d = {**d, "bodies": {"beam": HUB["bodies"]["beam"]},
         "joints": {"hub": {"type": "revolute", "axis": "z", "parent": "world", "child": "beam"}}}
    p = tmp_path / "driven.yaml"
    p.write_text(yaml.safe_dump(d | {"solver": {"t_end": "6 s", "output_step": "0.01 s", "rtol": 1e-9}}))
    driven = flexmb.simulate(flexmb.load(str(p)))
    q = tmp_path / "free.yaml"
    q.write_text(yaml.safe_dump(_torque_driven(d, driven, 2) | {"solver": {"t_end": "6 s", "output_step": "0.01 s",
                                                                          "rtol": 1e-8}}))
    code = cli.main(["run", str(q), "--out", str(tmp_path / "out"), "--quiet", "--no-plots", "--no-animation"])
    err = capsys.readouterr().err
    assert code == 3
    assert "mass matrix is nearly singular" in err and "give the reference motion inertia" in err
    assert (tmp_path / "out" / "results.partial.h5").exists()


def test_base_acceleration_along_a_standing_rod_acts_like_gravity(tmp_path):
    """The standing rod on a base shaken vertically (z = A sin 2πft, A = 0.3 m, f = 0.4 Hz: up to 1.9 m/s²
    on top of gravity): the flexible equations must see the base's acceleration along the rod exactly as
    gravity, g_eff(t) = g + z̈(t). Independent model written here: M q̈ = −K q + (g + z̈) K_a q,
    K_a = ∫ρA (L − x) φ′φ′ᵀ dx, textbook modes, DOP853 at rtol 1e-11; the engine's tip deflection agrees to
    1e-6 of its range over 10 s (both integrators at tight tolerances)."""
    d = yaml.safe_load((REPO / "scenarios" / "standing_rod.yaml").read_text())
    d["bodies"]["rod"]["model"] = str(REPO / "models" / "steel_rod.yaml")
    d["joints"] = {"base": {"type": "prismatic", "axis": "z", "parent": "world"},
                   "root": {"type": "fixed", "parent": "base", "child": "rod",
                            "origin": {"rotation": {"axis": "y", "angle": "-90 deg"}}}}
    d["drivers"] = {"base": {"harmonic": {"amplitude": "0.3 m", "frequency": "0.4 Hz"}}}
    d["solver"] = {"t_end": "10 s", "output_step": "0.01 s", "rtol": 1e-10}
    p = tmp_path / "shaken.yaml"
    p.write_text(yaml.safe_dump(d))
    r = flexmb.simulate(flexmb.load(str(p)))
    y = r.points["tip"].displacement[:, 1]
    L, E, rho, dia, g = 4.8, 2.07e11, 7700.0, 0.01, 9.81
    A, I = math.pi * dia ** 2 / 4, math.pi * dia ** 4 / 64
    n = 5
    modes = [_textbook_cantilever_mode(k) for k in range(1, n + 1)]
    x, w = np.polynomial.legendre.leggauss(200)
    x, w = 0.5 * L * (x + 1), 0.5 * L * w
    h = 1e-5
    Phi = np.array([[p_(xi / L) for xi in x] for p_, _ in modes])
    dPhi = np.array([[d_(xi / L) / L for xi in x] for _, d_ in modes])
    ddPhi = np.array([[(d_((xi + h) / L) - d_((xi - h) / L)) / (2 * h * L) for xi in x] for _, d_ in modes])
    M = rho * A * (Phi * w) @ Phi.T
    K = E * I * (ddPhi * w) @ ddPhi.T
    Ka = rho * A * (dPhi * (w * (L - x))) @ dPhi.T
    Minv = np.linalg.inv(M)
    om = 2 * math.pi * 0.4

    def rhs(t, s):
        zdd = -0.3 * om * om * math.sin(om * t)
        return np.concatenate([s[n:], Minv @ ((-K + (g + zdd) * Ka) @ s[:n])])
    s0 = np.zeros(2 * n)
    s0[0] = 0.05 / modes[0][0](1.0)               # y.1 = 50 mm: the engine's modes have a tip value of 1
    sol = solve_ivp(rhs, (0, 10), s0, method="DOP853", t_eval=r.time, rtol=1e-11, atol=1e-14)
    ref = sol.y[:n].T @ np.array([p_(1.0) for p_, _ in modes])
    assert np.abs(y - ref).max() <= 1e-6 * np.abs(ref).max()
    assert np.abs(ref).max() > 0.05          # the shaking pumps it (parametric), so the test is not trivial
