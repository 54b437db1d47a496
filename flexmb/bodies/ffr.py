"""Floating-frame-of-reference (FFR) body: inertia invariants and the partitioned equations.

Glossary (seed paper, eqs. 6-12; Shabana, *Dynamics of Multibody Systems*, ch. 5):
a material point is at r = R + A ū with ū = ū0 + S q_f, S a 3 x n_f shape matrix defined over
the volume. We use the body-frame quasi-velocities of Pinocchio's LOCAL convention,

    w = [v̄, ω̄, q̇_f],   v̄ = Aᵀ Ṙ,   ω̄ = Ḡ θ̇ (body axes)     (eq. 10),

so that the velocity of a point in body axes is  v̄_P = L w,  L = [I, -ũ, S].  Then

    T = ½ wᵀ M̄(q_f) w,            M̄ = ∫ ρ Lᵀ L dV
      = [[ m I,     -S̃_t,    S̄    ],
         [ S̃_t,     I_θθ,    I_θf ],          S_t = ∫ρ ū dV,  S̄ = ∫ρ S dV,
         [ S̄ᵀ,      I_θfᵀ,   m_ff ]]          I_θθ = ∫ρ ũᵀ ũ dV,  I_θf = ∫ρ ũ S dV,  m_ff = ∫ρ Sᵀ S dV

and the equations of motion (virtual work with the body-frame acceleration
ā_P = L ẇ + ω̃ v̄ + ω̃² ū + 2 ω̃ S q̇_f) are

    M̄ ẇ = Q̄_v + Q̄_e − [0; 0; k_ff q_f],     Q̄_v = −∫ ρ Lᵀ (ω̃ v̄ + ω̃² ū + 2 ω̃ S q̇_f) dV     (eq. 11)

with partitions
    (Q̄_v)_R = −(m ω̃ v̄ + ω̃² S_t + 2 ω̃ S̄ q̇_f)
    (Q̄_v)_θ = −(S̃_t ω̃ v̄ + ω̃ I_θθ ω̄ + 2 ∫ρ ũ ω̃ S q̇_f dV)
    (Q̄_v)_f = −(S̄ᵀ ω̃ v̄ + ∫ρ Sᵀ ω̃² ū dV + 2 ∫ρ Sᵀ ω̃ S dV q̇_f).

Note on signs: with ũᵀ = −ũ the paper's (12) Ī_θf = ∫ρ ũᵀ S is −I_θf here; the physics is the same.
The ω̃ v̄ terms appear because v̄ is measured in the moving frame (Ṙ-based forms absorb them in R̈).

All inertia enters through invariants computed *once* by quadrature (no quadrature in the time loop):

    m, c0 = ∫ρ ū0, J0 = ∫ρ ū0 ū0ᵀ, S̄, h0[i,j] = ∫ρ S_iᵀ ū0_j, H[i,j] = ∫ρ S_iᵀ S_j

(S_i is the i-th row of S). With N[i,j] = ∫ρ S_iᵀ ū_j = h0[i,j] + H[i,j] q_f every block above is
small dense algebra.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

# Levi-Civita pairs: (ω̃)_ij = -eps_ijk ω_k ; skew(e_k) as 3x3 matrices
_E = np.zeros((3, 3, 3))
for _k in range(3):
    _e = np.zeros(3)
    _e[_k] = 1.0
    _E[_k] = np.array([[0.0, -_e[2], _e[1]], [_e[2], 0.0, -_e[0]], [-_e[1], _e[0], 0.0]])
SKEW_BASIS = _E            # SKEW_BASIS[k] = ẽ_k
_I3 = np.eye(3)
_SYM_PAIRS = ((0, 0), (1, 1), (2, 2), (0, 1), (0, 2), (1, 2))


def cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """a × b for 3-vectors (np.cross costs ~10 us on 3-vectors; this ~1 us)."""
    a0, a1, a2 = a.tolist()
    b0, b1, b2 = b.tolist()
    return np.array([a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0])


def skew(a: np.ndarray) -> np.ndarray:
    """ã with ã b = a × b."""
    return np.array([[0.0, -a[2], a[1]], [a[2], 0.0, -a[0]], [-a[1], a[0], 0.0]])


def gamma_fields(u0: np.ndarray) -> np.ndarray:
    """The 15 unit fields of the zeroth-order reference acceleration a0(ū0) = a + ᾱ × ū0 + ω̃² ū0,
    per coefficient: e_i (for a_i), ẽ_k ū0 (for ᾱ_k), e_i ū0_j (for W_ij = (ω̃²)_ij, i-major);
    shape (15, n_p, 3)."""
    n = len(u0)
    F = np.zeros((15, n, 3))
    for i in range(3):
        F[i, :, i] = 1.0
        F[3 + i] = np.cross(np.eye(3)[i], u0)
        for j in range(3):
            F[6 + 3 * i + j, :, i] = u0[:, j]
    return F


@dataclass(frozen=True)
class FFRInvariants:
    """Volume integrals of the body (SI units). Shapes: n_f elastic coordinates.

    mass (kg); c0 (3,) kg m; J0 (3, 3) kg m^2; Sbar (3, n_f) kg; h0 (3, 3, n_f) kg m;
    H (3, 3, n_f, n_f) kg; m_ff (n_f, n_f) kg; k_ff (n_f, n_f) N/m.
    Gamma (15, n_f, n_f) or None: work of the reference acceleration field on second-order
    displacements ū2 = ½ qᵀ𝒮q, Γ[f] = ∫ρ F_f·𝒮 dV for the fields F of ``GAMMA_FIELDS``.
    """
    mass: float
    c0: np.ndarray
    J0: np.ndarray
    Sbar: np.ndarray
    h0: np.ndarray
    H: np.ndarray
    m_ff: np.ndarray
    k_ff: np.ndarray
    Gamma: np.ndarray | None = None

    @property
    def n_f(self) -> int:
        return self.Sbar.shape[1]

    @classmethod
    def from_quadrature(cls, points: np.ndarray, weights: np.ndarray, density: float | np.ndarray,
                        S: np.ndarray, k_ff: np.ndarray, second_order=None) -> "FFRInvariants":
        """Invariants from a volume rule.

        points (n_p, 3) body coordinates ū0 (m); weights (n_p,) volume weights (m^3);
        density scalar or (n_p,) (kg/m^3); S (n_p, 3, n_f) shape matrices; k_ff (n_f, n_f);
        second_order: None, or a callable ``(points, mass_weights, fields) -> Γ`` (a shape set's
        ``second_order_work``) for shape sets with second-order displacements.
        """
        rw = np.asarray(weights, float) * density                      # (n_p,) kg
        u0 = np.asarray(points, float)
        S = np.asarray(S, float)
        n_f = S.shape[2]
        mass = float(rw.sum())
        c0 = rw @ u0
        J0 = (u0 * rw[:, None]).T @ u0
        Sbar = np.einsum("p,pia->ia", rw, S)
        h0 = np.einsum("pia,pj->ija", S * rw[:, None, None], u0)
        Sw = (S * rw[:, None, None]).reshape(len(rw), 3 * n_f)
        H = (Sw.T @ S.reshape(len(rw), 3 * n_f)).reshape(3, n_f, 3, n_f).transpose(0, 2, 1, 3)
        H = 0.5 * (H + H.transpose(1, 0, 3, 2))                       # exact symmetry H[i,j] = H[j,i]^T
        m_ff = H[0, 0] + H[1, 1] + H[2, 2]
        Gamma = None if second_order is None else second_order(u0, rw, gamma_fields(u0))
        return cls(mass, c0, J0, Sbar, h0, np.ascontiguousarray(H), m_ff, np.asarray(k_ff, float), Gamma)

    @classmethod
    def rigid(cls, mass: float, com: np.ndarray, inertia_com: np.ndarray) -> "FFRInvariants":
        """Invariants of a rigid body (n_f = 0) from mass, centre of mass and inertia about it."""
        com = np.asarray(com, float)
        I_c = np.asarray(inertia_com, float)
        # ∫ρ ū ūᵀ about the origin: Σ_c = ½ tr(I_c) 1 - I_c, then parallel axis.
        J0 = 0.5 * np.trace(I_c) * np.eye(3) - I_c + mass * np.outer(com, com)
        z = np.zeros
        return cls(float(mass), mass * com, J0, z((3, 0)), z((3, 3, 0)), z((3, 3, 0, 0)), z((0, 0)), z((0, 0)))


def first_frequency(inv: FFRInvariants) -> float:
    """Lowest natural frequency (rad/s) of the non-rotating body's elastic coordinates."""
    import scipy.linalg
    return float(np.sqrt(max(scipy.linalg.eigh(inv.k_ff, inv.m_ff, eigvals_only=True)[0], 0.0)))


def damping_coefficients(damping, inv: FFRInvariants) -> tuple[float, float]:
    """(β, γ): external mass-proportional β = 2 ζ_e ω_1 (1/s) and internal stiffness-proportional
    γ = 2 ζ_i / ω_1 (s), with ω_1 the first natural frequency of the non-rotating body."""
    if damping is None or (damping.external_ratio == 0 and damping.internal_ratio == 0):
        return 0.0, 0.0
    w1 = first_frequency(inv)
    return 2.0 * damping.external_ratio * w1, 2.0 * damping.internal_ratio / w1


class LinearFormBody:
    """A body whose elastic equation under prescribed reference motion is the linear form

        m_ff q̈ = (c · Z) [1, q_f, q̇_f],

    c (16,) = [1, a_eff (3), ᾱ (3), W_xx, W_yy, W_zz, W_xy, W_xz, W_yz, 2ω̄ (3)] from the frame motion
    (``coefficients``). Subclasses set ``n_f``, ``m_ff`` and pass the tensor Z (16, n_f, 1 + 2 n_f)
    to ``_finish_linear_form``.
    """
    n_f: int
    m_ff: np.ndarray

    def _finish_linear_form(self, Z: np.ndarray) -> None:
        n = self.n_f
        self.Z3 = Z
        self.Z = Z.reshape(16, -1)                                    # m_ff q̈ form
        if n:
            Minv = np.linalg.inv(self.m_ff)
            self.Zm = np.einsum("ab,kbc->kac", Minv, Z).reshape(16, -1)   # q̈ form
        else:
            self.Zm = self.Z

    def linear_matrices(self, c: np.ndarray):
        """(f0, C, K) with m_ff q̈ = f0 − C q̇ − K q for the coefficients c."""
        n = self.n_f
        A = (c @ self.Z).reshape(n, 1 + 2 * n)
        return A[:, 0], -A[:, 1 + n:], -A[:, 1:1 + n]

    @staticmethod
    def coefficients(v: np.ndarray, w: np.ndarray, dv: np.ndarray, dw: np.ndarray,
                     g_body: np.ndarray | None = None) -> np.ndarray:
        """Coefficient vector c (16,) of the linear form from the frame motion in body axes.

        v, w: frame velocity (m/s) and angular velocity (rad/s); dv, dw: their time derivatives
        (Pinocchio's LOCAL spatial acceleration); g_body: gravity in body axes (m/s^2) or None.
        """
        # plain float arithmetic: numpy calls on 3-vectors cost ~1-5 us each, this is the time loop
        vx, vy, vz = v.tolist()
        wx, wy, wz = w.tolist()
        ax, ay, az = dv.tolist()
        ax += wy * vz - wz * vy
        ay += wz * vx - wx * vz
        az += wx * vy - wy * vx
        if g_body is not None:
            gx, gy, gz = g_body.tolist()
            ax, ay, az = ax - gx, ay - gy, az - gz
        ex, ey, ez = dw.tolist()
        c = np.array([1.0, ax, ay, az, ex, ey, ez,
                      -(wy * wy + wz * wz), -(wx * wx + wz * wz), -(wx * wx + wy * wy),
                      wx * wy, wx * wz, wy * wz, 2.0 * wx, 2.0 * wy, 2.0 * wz])
        return c

    def qdd_prescribed(self, c: np.ndarray, q: np.ndarray, qd: np.ndarray) -> np.ndarray:
        """q̈_f (n_f,) for a prescribed reference motion with coefficients ``c`` (see ``coefficients``)."""
        n = self.n_f
        A = (c @ self.Zm).reshape(n, 1 + 2 * n)
        return A[:, 0] + A[:, 1:1 + n] @ q + A[:, 1 + n:] @ qd

    def generalized_force_prescribed(self, c, q, qd):
        """m_ff q̈_f, i.e. the right-hand side of the flexible equation (n_f,)."""
        n = self.n_f
        A = (c @ self.Z).reshape(n, 1 + 2 * n)
        return A[:, 0] + A[:, 1:1 + n] @ q + A[:, 1 + n:] @ qd


class FFRBody(LinearFormBody):
    """The FFR equations of one body, assembled from its invariants (model part, immutable).

    damping: ``Damping`` ratios (external, stationary, mass-proportional β; internal, rotating,
    stiffness-proportional γ), see ``damping_coefficients``.
    """

    def __init__(self, inv: FFRInvariants, damping=None):
        self.inv = inv
        n = inv.n_f
        self.n_f = n
        self.m_ff = inv.m_ff
        self.beta, self.gamma = damping_coefficients(damping, inv) if n else (0.0, 0.0)
        self.D = self.gamma * inv.k_ff + self.beta * inv.m_ff
        H, h0 = inv.H, inv.h0
        # G[k] = ∫ρ Sᵀ ẽ_k S (skew, n_f x n_f) and g0[k] = ∫ρ Sᵀ ẽ_k ū0 (n_f): Coriolis and Euler terms
        self.G = np.einsum("kij,ijab->kab", SKEW_BASIS, H)
        self.g0 = np.einsum("kij,ija->ka", SKEW_BASIS, h0)
        # Levi-Civita weights for I_θf[k] = eps_kij N[j, i]
        self._eps = -SKEW_BASIS  # eps_kij = -(ẽ_k)_ij
        self._build_linear_form()

    # ------------------------------------------------------------------ prescribed reference motion
    def _build_linear_form(self) -> None:
        """Precompute Z with m_ff q̈ = (c · Z) [1, q_f, q̇_f] for prescribed reference motion.

        The flexible equation (a_eff = v̄̇ + ω̃ v̄ − Aᵀ g = Aᵀ(R̈ − g), W = ω̃²) is

        m_ff q̈ = −k q − D q̇ − S̄ᵀ a_eff − Σ_k ᾱ_k (g0_k + G_k q) − Σ_ij W_ij (h0_ij + H_ij q) − 2 Σ_k ω̄_k G_k q̇
                  − β Σ_k ω̄_k G_k q                      (external damping of the inertial deflection rate)
                  − Γ(a0) q                              (second-order shapes: Γ of the field a0(ū0))
        """
        n = self.n_f
        inv = self.inv
        Z = np.zeros((16, n, 1 + 2 * n))
        Q, V = slice(1, 1 + n), slice(1 + n, 1 + 2 * n)
        Z[0, :, Q] = -inv.k_ff
        Z[0, :, V] = -self.D
        Gam = inv.Gamma if inv.Gamma is not None else np.zeros((15, n, n))
        for i in range(3):
            Z[1 + i, :, 0] = -inv.Sbar[i]
            Z[1 + i, :, Q] = -Gam[i]
            Z[4 + i, :, 0] = -self.g0[i]
            Z[4 + i, :, Q] = -self.G[i] - Gam[3 + i]
            Z[13 + i, :, V] = -self.G[i]
            Z[13 + i, :, Q] = -0.5 * self.beta * self.G[i]
        for r, (i, j) in enumerate(_SYM_PAIRS):
            gij, gji = Gam[6 + 3 * i + j], Gam[6 + 3 * j + i]
            if i == j:
                Z[7 + r, :, 0] = -inv.h0[i, i]
                Z[7 + r, :, Q] = -inv.H[i, i] - gij
            else:
                Z[7 + r, :, 0] = -(inv.h0[i, j] + inv.h0[j, i])
                Z[7 + r, :, Q] = -(inv.H[i, j] + inv.H[j, i]) - gij - gji
        self._finish_linear_form(Z)

    # ------------------------------------------------------------------ full partitioned system
    def _N(self, q):
        """N[i, j] = ∫ρ S_iᵀ ū_j (3, 3, n_f)."""
        return self.inv.h0 + self.inv.H @ q

    def first_moment(self, q):
        """S_t = ∫ρ ū dV (3,) kg m."""
        return self.inv.c0 + self.inv.Sbar @ q

    def second_moment(self, q, N=None):
        """Σ = ∫ρ ū ūᵀ dV (3, 3) kg m^2."""
        N = self._N(q) if N is None else N
        return self.inv.J0 + self.inv.h0.transpose(1, 0, 2) @ q + N @ q

    def mass_matrix(self, q: np.ndarray) -> np.ndarray:
        """M̄(q_f), (6 + n_f, 6 + n_f), for w = [v̄, ω̄, q̇_f]."""
        return self.mass_matrix_and_qv(q, None)[0]

    def quadratic_velocity(self, q: np.ndarray, w: np.ndarray) -> np.ndarray:
        """Q̄_v (6 + n_f,) for the state q_f and body velocities w = [v̄, ω̄, q̇_f]."""
        return self.mass_matrix_and_qv(q, w)[1]

    def mass_matrix_and_qv(self, q: np.ndarray, w: np.ndarray | None):
        """(M̄(q_f), Q̄_v(q_f, w)) sharing the deformation-dependent integrals; Q̄_v is None if w is."""
        inv, n = self.inv, self.n_f
        N = self._N(q)
        St = self.first_moment(q)
        Sig = self.second_moment(q, N)
        Itt = np.trace(Sig) * _I3 - Sig
        Itf = np.einsum("kij,jia->ka", self._eps, N)
        M = np.empty((6 + n, 6 + n))
        M[:3, :3] = inv.mass * _I3
        sSt = skew(St)
        M[:3, 3:6] = -sSt
        M[3:6, :3] = sSt
        M[3:6, 3:6] = Itt
        M[:3, 6:] = inv.Sbar
        M[6:, :3] = inv.Sbar.T
        M[3:6, 6:] = Itf
        M[6:, 3:6] = Itf.T
        M[6:, 6:] = inv.m_ff
        if w is None:
            return M, None
        v, om, qd = w[:3], w[3:6], w[6:]
        wv = cross(om, v)
        Sqd = inv.Sbar @ qd
        P = N @ qd                                                   # P_ij = ∫ρ ḟ_i ū_j
        Q = np.empty(6 + n)
        Q[:3] = -(inv.mass * wv + cross(om, cross(om, St)) + 2.0 * cross(om, Sqd))
        Q[3:6] = -(cross(St, wv) + cross(om, Itt @ om) + 2.0 * (om * np.trace(P) - P @ om))
        if n:
            W = np.outer(om, om) - (om @ om) * _I3
            Gw = (om @ self.G.reshape(3, -1)).reshape(n, n)
            Q[6:] = -(inv.Sbar.T @ wv + W.ravel() @ N.reshape(9, n) + 2.0 * (Gw @ qd))
        return M, Q

    def gravity_force(self, q: np.ndarray, g_body: np.ndarray) -> np.ndarray:
        """Q̄_e of gravity (6 + n_f,): g_body is gravity in body axes (m/s^2)."""
        inv = self.inv
        St = self.first_moment(q)
        return np.concatenate([inv.mass * g_body, cross(St, g_body), inv.Sbar.T @ g_body])

    def elastic_force(self, q, qd, omega=None):
        """−k_ff q_f − D q̇_f (− β Σ_k ω̄_k G_k q_f with external damping and ω̄ given) (n_f,)."""
        f = -(self.inv.k_ff @ q) - self.D @ qd
        if self.beta and omega is not None:
            f -= self.beta * (np.tensordot(omega, self.G, 1) @ q)
        return f

    # ------------------------------------------------------------------ diagnostics
    def kinetic_energy(self, q, w):
        return 0.5 * w @ self.mass_matrix(q) @ w

    def strain_energy(self, q):
        return 0.5 * q @ self.inv.k_ff @ q

    def momentum_body(self, q, w):
        """Linear momentum ∫ρ v̄_P (3,) and angular momentum about the frame origin ∫ρ ū × v̄_P (3,),
        both in body axes."""
        Mw = self.mass_matrix(q) @ w
        return Mw[:3], Mw[3:6]
