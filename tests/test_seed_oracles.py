"""The general FFR engine with the seed shaft's prescribed motion against the paper's reduced
equations (oracles that live only here), and against closed-form solutions.

Paper: "Application of multibody methodology to rotating shaft problems" (J. Sound Vib., 1997).
Reduced equations (section 5-7, errata applied, see the README's notes on the paper):

    m_ff q̈ − 2ω S̃ q̇ + (k_ff − ω² Ŝ − α S̃) q = −S̄ᵀ Aᵀ R̈                          (29), (39), (43), (47)

with, for pinned-pinned sine modes sin(kπx/ℓ) (axial and bending), m = ρAℓ, m_e = m/2:
m_ff = m_e I, Ŝ = m_e on bending coordinates, S̃[y.k, z.k] = m_e = −S̃[z.k, y.k],
k_ff = EA (kπ)²/(2ℓ) (axial; eq. 37 misprints ℓ²), EI (kπ/ℓ)⁴ ℓ/2 (bending),
S̄[y.k] = ρA·2ℓ/(kπ) for odd k, 0 for even k.

The matrices are read off the engine's own right-hand side (the code used in time simulation:
drivers -> Pinocchio kinematics -> FFR body), which is linear in (q_f, q̇_f), column by column.
"""
import numpy as np
import pytest

from builders import (SEED_A, SEED_E, SEED_I, SEED_L, SEED_M, SEED_RHO, Sim, seed_scenario, shaft_body)
from flexmb.run.engine import simulate

RPM = 2 * np.pi / 60


def linear_form(system, t):
    """(f0, C, K): m_ff q̈ = f0 − C q̇ − K q at time t, from system.rhs (prescribed motion)."""
    n = system.n_f
    m_ff = system.flex.dyn.inv.m_ff
    y0 = np.zeros(2 * n)
    f0 = m_ff @ system.rhs(t, y0)[n:]
    K = np.empty((n, n))
    C = np.empty((n, n))
    for j in range(n):
        y = y0.copy()
        y[j] = 1.0
        K[:, j] = f0 - m_ff @ system.rhs(t, y)[n:]
        y = y0.copy()
        y[n + j] = 1.0
        C[:, j] = f0 - m_ff @ system.rhs(t, y)[n:]
    return f0, C, K, m_ff


def paper_matrices(n_axial, n_bend, omega, alpha, *, rotary=False):
    """Reduced matrices of eqs. (37), (39)/(43) for n modes per direction (and S_t of eq. 34)."""
    m_e = SEED_M / 2
    n = n_axial + 2 * n_bend
    m_ff = m_e * np.eye(n)
    k = np.zeros(n)
    S_hat = np.zeros((n, n))
    S_til = np.zeros((n, n))
    for a in range(n_axial):
        k[a] = SEED_E * SEED_A * ((a + 1) * np.pi) ** 2 / (2 * SEED_L)
    for b in range(n_bend):
        iy, iz = n_axial + b, n_axial + n_bend + b
        kb = (b + 1) * np.pi / SEED_L
        k[iy] = k[iz] = SEED_E * SEED_I * kb**4 * SEED_L / 2
        S_hat[iy, iy] = S_hat[iz, iz] = m_e
        S_til[iy, iz], S_til[iz, iy] = m_e, -m_e
        if rotary:   # M_r = ρ I ∫ φ'² dx (the paper's S_t adds rotary-inertia mass)
            m_ff[iy, iy] += SEED_RHO * SEED_I * kb**2 * SEED_L / 2
            m_ff[iz, iz] += SEED_RHO * SEED_I * kb**2 * SEED_L / 2
    C = -2 * omega * S_til
    K = np.diag(k) - omega**2 * S_hat - alpha * S_til
    return m_ff, C, K


def _close(a, b, scale):
    # Quadrature is exact to round-off for these modes; sums of O(100) terms: 1e-11 relative.
    np.testing.assert_allclose(a, b, rtol=0, atol=1e-11 * scale)


@pytest.mark.parametrize("n_axial,n_bend", [(1, 1), (2, 3)])
def test_reduced_matrices_eq37_39(n_axial, n_bend):
    omega = 2250 * RPM
    sc = seed_scenario(spin=("speed", {"speed": omega}), body=shaft_body(axial=n_axial, bending=n_bend))
    f0, C, K, m_ff = linear_form(Sim(sc), 0.013)
    m_ref, C_ref, K_ref = paper_matrices(n_axial, n_bend, omega, 0.0)
    _close(m_ff, m_ref, SEED_M)
    _close(C, C_ref, abs(C_ref).max())
    _close(K, K_ref, abs(K_ref).max())
    _close(f0, 0.0, 1.0)   # homogeneous (eq. 29): a symmetric section gives no S_ω0 forcing


def test_accelerating_shaft_eq43_at_frozen_times():
    """ramp_exp driver ω = V(1 − e^(−τt)), α = Vτ e^(−τt) (eqs. 45-46): matrices of eq. (43)."""
    V, tau = 10000 * RPM, 12.0
    sc = seed_scenario(spin=("ramp_exp", {"final_speed": V, "tau": tau}),
                       body=shaft_body(axial=1, bending=2))
    system = Sim(sc)
    for t in (0.0, 0.03, 0.2):
        omega, alpha = V * (1 - np.exp(-tau * t)), V * tau * np.exp(-tau * t)
        f0, C, K, m_ff = linear_form(system, t)
        m_ref, C_ref, K_ref = paper_matrices(1, 2, omega, alpha)
        _close(C, C_ref, max(abs(C_ref).max(), 1.0))
        _close(K, K_ref, abs(K_ref).max())


def test_characteristic_polynomial_eq44():
    """At frozen times the eigenvalues of the engine's first-order system for (y.1, z.1) are the
    roots of m_e² s⁴ + (2 m_e K_e + 4 m_e² ω²) s² + 4 m_e² ω α s + K_e² + m_e² α² = 0 (eq. 44)."""
    V, tau = 10000 * RPM, 12.0
    sc = seed_scenario(spin=("ramp_exp", {"final_speed": V, "tau": tau}),
                       body=shaft_body(axial=0, bending=1))
    system = Sim(sc)
    m_e = SEED_M / 2
    xi = SEED_E * SEED_I * np.pi**4 / (2 * SEED_L**3)
    for t in (0.01, 0.05, 0.3):
        omega, alpha = V * (1 - np.exp(-tau * t)), V * tau * np.exp(-tau * t)
        f0, C, K, m_ff = linear_form(system, t)
        Minv = np.linalg.inv(m_ff)
        A = np.block([[np.zeros((2, 2)), np.eye(2)], [-Minv @ K, -Minv @ C]])
        ours = np.sort_complex(np.linalg.eigvals(A))
        Ke = xi - omega**2 * m_e
        poly = [m_e**2, 0.0, 2 * m_e * Ke + 4 * m_e**2 * omega**2, 4 * m_e**2 * omega * alpha,
                Ke**2 + m_e**2 * alpha**2]
        ref = np.sort_complex(np.roots(poly))
        # np.roots via a companion matrix: relative accuracy ~1e-12 of the largest root
        np.testing.assert_allclose(ours, ref, rtol=0, atol=1e-9 * abs(ref).max())


def test_rotary_inertia_linear_St_eq34_36():
    """S_t (eq. 34): m_ff gains ρI∫φ'²; S̃_t = S̃, Ŝ_t = Ŝ; the right side of (35) vanishes for a
    circular section (Ī_0t = Ŝ_0t = 0)."""
    omega, alpha = 10000 * RPM, 300.0
    sc = seed_scenario(spin=("speed", {"speed": omega}), body=shaft_body(axial=1, bending=3, rotary="linear"))
    f0, C, K, m_ff = linear_form(Sim(sc), 0.0)
    m_ref, C_ref, K_ref = paper_matrices(1, 3, omega, 0.0, rotary=True)
    _close(m_ff, m_ref, SEED_M)
    _close(C, C_ref, abs(C_ref).max())
    _close(K, K_ref, abs(K_ref).max())
    _close(f0, 0.0, 1.0)
    del alpha


def test_base_excitation_forcing_eq47():
    """R = V_b sin(ω_b t) ŷ: forcing −S̄ᵀ Aᵀ R̈ with A the spin rotation about x (eq. 47; the printed
    (49) has the opposite sign, see the errata)."""
    omega, Vb, fb = 2250 * RPM, 1.27e-5, 1000.0
    wb = 2 * np.pi * fb
    sc = seed_scenario(spin=("speed", {"speed": omega}),
                       base=("harmonic", {"amplitude": Vb, "frequency": fb}),
                       body=shaft_body(axial=1, bending=3))
    system = Sim(sc)
    names = system.flex.names
    for t in (1.3e-4, 2.77e-3, 0.0311):
        f0, *_ = linear_form(system, t)
        theta = omega * t
        Rdd = -Vb * wb**2 * np.sin(wb * t)
        ATRdd = Rdd * np.array([0.0, np.cos(theta), -np.sin(theta)])
        ref = np.zeros(len(names))
        for i, nm in enumerate(names):
            d, k = nm.split(".")
            k = int(k)
            Sbar_k = SEED_RHO * SEED_A * SEED_L * (1 - np.cos(k * np.pi)) / (k * np.pi)   # ∫ρ sin(kπx/ℓ) dV
            if d == "y":
                ref[i] = -Sbar_k * ATRdd[1]
            elif d == "z":
                ref[i] = -Sbar_k * ATRdd[2]
        _close(f0, ref, abs(ref).max())


def test_whirl_closed_form_eq42_time_history():
    """Constant spin, q(0) = q0 on y.1 and y.2, q̇(0) = 0 (shaft frame). Per mode k, ζ = q_y + i q_z obeys
    ζ̈ + 2iω ζ̇ + (ω_n² − ω²) ζ = 0, so ζ = q0 [(ω_n+ω) e^{i(ω_n−ω)t} + (ω_n−ω) e^{−i(ω_n+ω)t}] / (2ω_n):
    whirl at |ω_n ∓ ω| in the shaft frame (eq. 42), shaft-frame amplitude q0·max(1, ω/ω_n)."""
    q0 = 0.25e-3
    for rpm in (2250, 25000):
        omega = rpm * RPM
        sc = seed_scenario(spin=("speed", {"speed": omega}), body=shaft_body(axial=1, bending=2),
                           q0={"y.1": q0, "y.2": q0}, t_end=0.06, output_step=2e-4, rtol=1e-11)
        res = simulate(sc)
        t = res.time
        sh = res["shaft"]
        for k in (1, 2):
            wn = (k * np.pi / SEED_L) ** 2 * np.sqrt(SEED_E * SEED_I / (SEED_RHO * SEED_A))
            zeta = q0 * ((wn + omega) * np.exp(1j * (wn - omega) * t)
                         + (wn - omega) * np.exp(-1j * (wn + omega) * t)) / (2 * wn)
            # rtol = 1e-11 over ~10^3 steps: global error well below 1e-7 of the amplitude
            amp = q0 * max(1.0, omega / wn)
            np.testing.assert_allclose(sh.coordinate(f"y.{k}"), zeta.real, rtol=0, atol=1e-7 * amp)
            np.testing.assert_allclose(sh.coordinate(f"z.{k}"), zeta.imag, rtol=0, atol=1e-7 * amp)
            assert abs(np.abs(sh.coordinate(f"y.{k}")).max() - amp) < 0.02 * amp
        np.testing.assert_allclose(sh.coordinate("axial.1"), 0.0, atol=1e-15)


def test_single_plane_divergence_section_8_1():
    """Only the y direction (no Coriolis coupling): m_e q̈ + (ξ − ω² m_e) q = 0, so above ω_n
    q = q0 cosh(γt), γ = sqrt(ω² − ω_n²); below, q = q0 cos(sqrt(ω_n² − ω²) t)."""
    q0 = 0.25e-3
    wn = (np.pi / SEED_L) ** 2 * np.sqrt(SEED_E * SEED_I / (SEED_RHO * SEED_A))
    for rpm, t_end in ((3000, 0.05), (2000, 0.05)):
        omega = rpm * RPM
        sc = seed_scenario(spin=("speed", {"speed": omega}),
                           body=shaft_body(axial=0, bending=1, directions=("y",)),
                           q0={"y.1": q0}, t_end=t_end, output_step=5e-4, rtol=1e-11)
        res = simulate(sc)
        q = res["shaft"].coordinate("y.1")
        if omega > wn:
            gamma = np.sqrt(omega**2 - wn**2)
            ref = q0 * np.cosh(gamma * res.time)
        else:
            ref = q0 * np.cos(np.sqrt(wn**2 - omega**2) * res.time)
        np.testing.assert_allclose(q, ref, rtol=1e-7, atol=1e-9 * q0)


@pytest.mark.slow
def test_base_excitation_trends_section_10():
    """Section 10 claims that hold (0.5 s runs, Vb = 1.27e-5 m): 60 Hz raises the fundamental's peak
    by about 10 % at 2250 rpm and has no visible effect from 5000 rpm on; the 1000 Hz amplification
    falls as the speed rises (the paper's factors 4, 2, 1.5, 1 are not reproduced exactly)."""
    import flexmb
    from pathlib import Path
    scen = Path(__file__).resolve().parents[1] / "scenarios"

    def peak(name, rpm):
        sc = flexmb.load(scen / name, overrides={"drivers.spin.speed": f"{rpm} rpm", "solver.rtol": "1e-8"})
        return np.abs(flexmb.simulate(sc)["shaft"].coordinate("y.1")).max()

    ratio60 = {rpm: peak("shaft_base_60hz.yaml", rpm) / peak("shaft_const_2250.yaml", rpm) for rpm in (2250, 5000)}
    assert 1.05 < ratio60[2250] < 1.15, ratio60          # measured 1.107
    assert ratio60[5000] < 1.03, ratio60                  # measured 1.013
    amp = [peak("shaft_base.yaml", rpm) / peak("shaft_const_2250.yaml", rpm) for rpm in (2250, 5000, 10000, 25000)]
    assert all(a > b for a, b in zip(amp, amp[1:])), amp  # measured 2.10, 1.32, 1.08, 1.01
    assert amp[0] > 1.5 and amp[-1] < 1.05, amp
