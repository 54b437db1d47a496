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

Second-order displacements (``rotary_inertia: consistent``: ū = ū0 + S q + ū2, ū2 = ½ 𝒮(q, q), and
later geometric stiffening) enter through the invariants Γ[f] = ∫ρ F_f·𝒮 dV of 15 unit fields F_f
(e_i; e_k × ū0; e_i ū0_j) and the kinetic energy kept to second order in (q, q̇),

    T = T_lin + ∫ρ V0·(ω̃ ū2 + ū̇2) dV,     V0 = v̄ + ω̄ × ū0,

which is a proper quadratic form ½ wᵀ M̄* w with
    S_t* = S_t + ΔS_t (ΔS_t,i = ½ qᵀΓ[i]q),   Σ* = Σ + X + Xᵀ (X_ij = ½ qᵀΓ[6+3i+j]q),
    m_Rf* = S̄ + [Γ[i]q]ᵀ_i,                    I_θf* = I_θf + [Γ[3+k]q]ᵀ_k,      m_ff unchanged.
Its Boltzmann-Hamel equations (quasi-velocities v̄, ω̄) add to Q̄_v
    R: −(ω̃² ΔS_t + 2 ω̄ × g1 + h1),      g1_i = qᵀΓ[i]q̇,   h1_i = q̇ᵀΓ[i]q̇,
    θ: −(ΔS_t × (ω̄ × v̄) + ω̄ × (ΔI ω̄) + ΔİΔ ω̄ + ω̄ × g2 + h2),   g2, h2 likewise with Γ[3+k],
    f: −Γ(ω̄ × v̄, 0, ω̃²) q,
so that the flexible rows read m_ff q̈ + … + Γ(a0) q (a0 the reference acceleration field), which is the
prescribed linear form's term: one Lagrangian serves prescribed and free reference motion, and energy is
conserved exactly. Gravity adds Γ(g, 0, 0) q to the flexible rows through S_t*.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..numerics.rotations import cross, skew  # noqa: F401  (re-exported for the tests)
from ..shapes.base import gamma_fields  # noqa: F401  (the fields of Γ; re-exported)

# Levi-Civita pairs: (ω̃)_ij = -eps_ijk ω_k ; skew(e_k) as 3x3 matrices
SKEW_BASIS = np.array([skew(e) for e in np.eye(3)])       # SKEW_BASIS[k] = ẽ_k
_I3 = np.eye(3)
_SYM_PAIRS = ((0, 0), (1, 1), (2, 2), (0, 1), (0, 2), (1, 2))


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
        Sbar = (rw @ S.reshape(len(rw), 3 * n_f)).reshape(3, n_f)
        Sw = (S * rw[:, None, None]).reshape(len(rw), 3 * n_f)
        h0 = (Sw.T @ u0).reshape(3, n_f, 3).transpose(0, 2, 1)          # h0[i, j, a] = ∫ρ S_ia ū_j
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
    """Lowest non-zero natural frequency (rad/s) of the non-rotating body's elastic coordinates (rigid motions
    a shape set may carry, such as a shaft's on bearings, have none)."""
    import scipy.linalg
    lam = scipy.linalg.eigh(inv.k_ff, inv.m_ff, eigvals_only=True)
    lam = lam[lam > 1e-10 * max(float(lam.max()), 0.0)]
    return float(np.sqrt(lam[0])) if lam.size else 0.0


def damping_coefficients(damping, inv: FFRInvariants) -> tuple[float, float]:
    """(β, γ): external mass-proportional β = 2 ζ_e ω_1 (1/s) and internal stiffness-proportional
    γ = 2 ζ_i / ω_1 (s), with ω_1 the first natural frequency of the non-rotating body."""
    if damping is None or (damping.external_ratio == 0 and damping.internal_ratio == 0):
        return 0.0, 0.0
    w1 = first_frequency(inv)
    if not w1 > 0.0:
        from ..errors import ModelError
        raise ModelError("damping: the ratios are given at the first elastic frequency, and this body's "
                         "coordinates have none (rigid motions only)")
    return 2.0 * damping.external_ratio * w1, 2.0 * damping.internal_ratio / w1


class LinearFormBody:
    """A body whose elastic equation under prescribed reference motion is the linear form

        m_ff q̈ = (c · Z) [1, q_f, q̇_f],

    c (16,) = [1, a_eff (3), ᾱ (3), W_xx, W_yy, W_zz, W_xy, W_xz, W_yz, 2ω̄ (3)] from the frame motion
    (``coefficients``). Subclasses set ``n_f``, ``m_ff`` and pass the tensor Z (16, n_f, 1 + 2 n_f)
    to ``_finish_linear_form``. ``free_motion``: the body also has its whole mass matrix and Q̄_v
    (``evaluate``), so its reference motion may be unknown; else ``free_motion_reason`` says why not.
    """
    n_f: int
    m_ff: np.ndarray
    free_motion: bool = True
    free_motion_reason: str = ""

    def _finish_linear_form(self, Z: np.ndarray) -> None:
        n = self.n_f
        self.Z = Z.reshape(16, -1)                                    # m_ff q̈ form
        if n:
            Minv = np.linalg.inv(self.m_ff)
            self.Zm = np.einsum("ab,kbc->kac", Minv, Z).reshape(16, -1)   # q̈ form
        else:
            Minv = np.zeros((0, 0))
            self.Zm = self.Z
        self.m_ff_inv = Minv

    def check_frame_motion(self, c: np.ndarray) -> None:
        """Raise ``ModelError`` if the body's model does not hold for the frame motion c (any motion
        here; the classical beam narrows it)."""

    def form_blocks(self, c: np.ndarray, *, solved: bool) -> np.ndarray:
        """(c · Z) as (n_f, 1 + 2 n_f) = [f0 | K' | C']: m_ff q̈ = f0 + K' q + C' q̇, or q̈ itself if
        ``solved`` (Z pre-multiplied by m_ff⁻¹); the frame motion is checked first."""
        self.check_frame_motion(c)
        n = self.n_f
        return (c @ (self.Zm if solved else self.Z)).reshape(n, 1 + 2 * n)

    def linear_matrices(self, c: np.ndarray):
        """(f0, C, K) with m_ff q̈ = f0 − C q̇ − K q for the coefficients c."""
        n = self.n_f
        A = self.form_blocks(c, solved=False)
        return A[:, 0], -A[:, 1 + n:], -A[:, 1:1 + n]

    @staticmethod
    def coefficients(v: np.ndarray, w: np.ndarray, dv: np.ndarray, dw: np.ndarray,
                     g_body: np.ndarray | None = None) -> np.ndarray:
        """Coefficient vector c (16,) of the linear form from the frame motion in body axes.

        v, w: frame velocity (m/s) and angular velocity (rad/s); dv, dw: their time derivatives
        (Pinocchio's LOCAL spatial acceleration); g_body: gravity in body axes (m/s^2) or None.
        """
        return LinearFormBody.motion_coefficients(np.concatenate([v, w]), np.concatenate([dv, dw]), g_body)

    @staticmethod
    def motion_coefficients(V: np.ndarray, Ad: np.ndarray, g_body: np.ndarray | None = None) -> np.ndarray:
        """``coefficients`` from the 6-vectors V = [v, ω] and Ad = [v̇, ω̇] as Pinocchio gives them."""
        # plain float arithmetic: numpy calls on 3-vectors cost ~1-5 us each, this is the time loop
        vx, vy, vz, wx, wy, wz = V.tolist()
        ax, ay, az, ex, ey, ez = Ad.tolist()
        ax += wy * vz - wz * vy
        ay += wz * vx - wx * vz
        az += wx * vy - wy * vx
        if g_body is not None:
            gx, gy, gz = g_body.tolist()
            ax, ay, az = ax - gx, ay - gy, az - gz
        return np.array([1.0, ax, ay, az, ex, ey, ez,
                         -(wy * wy + wz * wz), -(wx * wx + wz * wz), -(wx * wx + wy * wy),
                         wx * wy, wx * wz, wy * wz, 2.0 * wx, 2.0 * wy, 2.0 * wz])

    @staticmethod
    def coefficients_batch(V: np.ndarray, Ad: np.ndarray, g_body: np.ndarray | None = None) -> np.ndarray:
        """``coefficients`` of many frame motions: V, Ad (n, 6) = [v, ω], [v̇, ω̇] (body axes), g_body (n, 3) or
        None -> c (n, 16)."""
        vx, vy, vz, wx, wy, wz = np.asarray(V, float).T
        ax, ay, az, ex, ey, ez = np.asarray(Ad, float).T
        ax, ay, az = ax + (wy * vz - wz * vy), ay + (wz * vx - wx * vz), az + (wx * vy - wy * vx)
        if g_body is not None:
            gx, gy, gz = np.asarray(g_body, float).T
            ax, ay, az = ax - gx, ay - gy, az - gz
        return np.stack([np.ones_like(vx), ax, ay, az, ex, ey, ez, -(wy * wy + wz * wz), -(wx * wx + wz * wz),
                         -(wx * wx + wy * wy), wx * wy, wx * wz, wy * wz, 2.0 * wx, 2.0 * wy, 2.0 * wz], axis=1)

    def qdd_prescribed(self, c: np.ndarray, q: np.ndarray, qd: np.ndarray) -> np.ndarray:
        """q̈_f (n_f,) for a prescribed reference motion with coefficients ``c`` (see ``coefficients``)."""
        return self._apply(self.form_blocks(c, solved=True), q, qd)

    def generalized_force_prescribed(self, c, q, qd):
        """m_ff q̈_f, i.e. the right-hand side of the flexible equation (n_f,)."""
        return self._apply(self.form_blocks(c, solved=False), q, qd)

    def _apply(self, A, q, qd):
        n = self.n_f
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
        self.G = (SKEW_BASIS.reshape(3, 9) @ H.reshape(9, -1)).reshape(3, n, n)
        self.g0 = (SKEW_BASIS.reshape(3, 9) @ h0.reshape(9, -1)).reshape(3, n)
        self._build_linear_form()
        self._build_fast()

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
    def _build_fast(self) -> None:
        """Flattened invariants for ``evaluate``: every q-dependent block from a few matrix products."""
        inv, n = self.inv, self.n_f
        self._h0f = inv.h0.reshape(9, n)                                   # N = h0 + H q, (9, n)
        self._Hf = inv.H.reshape(9 * n, n)                                 # (H q)[ij, a] rows
        self._h0Tf = inv.h0.transpose(1, 0, 2).reshape(9, n)               # h0[j, i] (Σ's ū0_i (Sq)_j)
        eps = -SKEW_BASIS                                                  # Levi-Civita eps_kij = −(ẽ_k)_ij
        E = np.zeros((3, 9))                                               # I_θf[k] = eps_kij N[j, i]
        for k in range(3):
            for i in range(3):
                for j in range(3):
                    E[k, 3 * j + i] = eps[k, i, j]
        self._E = E
        self._Gf = self.G.reshape(3, n * n)
        M0 = np.zeros((6 + n, 6 + n))
        M0[:3, :3] = inv.mass * _I3
        M0[:3, 6:] = inv.Sbar
        M0[6:, :3] = inv.Sbar.T
        M0[6:, 6:] = inv.m_ff
        self._M0 = M0
        self._J0 = [float(x) for x in inv.J0.ravel()]
        # one product gives S_t, J0 + h0ᵀq (the part of Σ linear in q) and SN = [S̄; N(q)] (12 x n):
        # big @ [1, q] with rows [c0 | S̄], [J0 | h0ᵀ], [S̄ | 0], [h0 | H]
        big = np.zeros((3 + 9 + 12 * n, 1 + n))
        big[:3, 0], big[:3, 1:] = inv.c0, inv.Sbar
        big[3:12, 0], big[3:12, 1:] = inv.J0.ravel(), self._h0Tf
        big[12:12 + 3 * n, 0] = inv.Sbar.ravel()
        big[12 + 3 * n:, 0] = self._h0f.ravel()
        big[12 + 3 * n:, 1:] = self._Hf
        self._big = big
        self._q1 = np.zeros(1 + n)
        self._q1[0] = 1.0
        self._Q2 = np.zeros((n, 2))                          # [q, q̇] as columns (a reused buffer)
        KDi = np.zeros((n, 2 * n))                           # [k, D] interleaved: KDi @ Q2.ravel() = k q + D q̇
        KDi[:, 0::2], KDi[:, 1::2] = inv.k_ff, self.D
        self._KDi = KDi
        self._second = inv.Gamma is not None and n > 0
        if self._second:
            Gm = inv.Gamma
            self._Ge = Gm[0:3].reshape(3 * n, n)          # rows Γ[i]·q stacked: (Γ[i] q)_a
            # one product gives every Γ[f] q, rows ordered [e (3), W (9), α (3)] so that the first 12 meet
            # the [a_eff, ω̃²] coefficients of the flexible rows; and Γ q̇ of the e and α fields
            self._Gall = np.concatenate([Gm[0:3], Gm[6:15], Gm[3:6]]).reshape(15 * n, n)
            self._Gea = np.concatenate([Gm[0:3], Gm[3:6]]).reshape(6 * n, n)

    @property
    def has_second_order(self) -> bool:
        """True if the invariants carry a second-order field (Γ) and there are elastic coordinates."""
        return self._second

    def first_moment(self, q):
        """S_t = ∫ρ ū dV (3,) kg m (first order in q; see ``moment`` for the second-order part)."""
        return self.inv.c0 + self.inv.Sbar @ q

    def evaluate(self, q, w, g_body=None, *, forces=True):
        """(M̄*(q_f) (6+n, 6+n), Q (6+n,)) for w = [v̄, ω̄, q̇_f] (body axes).

        Q = Q̄_v + gravity (g_body: gravity in body axes, or None) and, if ``forces``, the elastic and
        damping forces: −k q − D q̇ on the flexible rows and the external damping's force density
        −βρ(S q̇ + ω̄ × S q) on all rows. Second-order invariants Γ (if any) are included (module docs).
        """
        inv, n = self.inv, self.n_f
        qd = w[6:]
        if n:
            q1 = self._q1
            q1[1:] = q
            z = self._big @ q1
            SN = z[12:].reshape(12, n)                     # [S̄; N] with N[i, j] = ∫ρ S_iᵀ ū_j
            Nf = SN[3:]
            Q2 = self._Q2
            Q2[:, 0] = q
            Q2[:, 1] = qd
            R2 = SN @ Q2                                   # [S̄ q, S̄ q̇; N q, N q̇]
            St = z[:3].tolist()
            Sg = (z[3:12] + R2[3:, 0]).tolist()            # Σ = J0 + h0ᵀq + N q
            Itf = Itf_lin = self._E @ Nf
        else:
            St = inv.c0.tolist()
            Sg = self._J0
        s00, s01, s02, s10, s11, s12, s20, s21, s22 = Sg
        second = self._second
        if second:
            Gq = (self._Gall @ q).reshape(15, n)          # rows (Γ[f] q)ᵀ: e (0:3), W (3:12), α (12:15)
            Geq, Gaq = Gq[0:3], Gq[12:15]
            RG = Gq @ Q2                                   # [qᵀΓq, qᵀΓq̇] per field
            dS = (0.5 * RG[0:3, 0]).tolist()
            X = (0.5 * RG[3:12, 0]).tolist()
            s00 += 2 * X[0]
            s11 += 2 * X[4]
            s22 += 2 * X[8]
            s01 += X[1] + X[3]
            s10 = s01
            s02 += X[2] + X[6]
            s20 = s02
            s12 += X[5] + X[7]
            s21 = s12
            St = [St[k] + dS[k] for k in range(3)]
        tr = s00 + s11 + s22
        cx, cy, cz = St
        M = self._M0.copy()
        m = inv.mass
        I00, I11, I22 = tr - s00, tr - s11, tr - s22
        M[:6, :6] = np.array([m, 0.0, 0.0, 0.0, cz, -cy,                       # [[m I, −S̃_t], [S̃_t, I_θθ]]
                              0.0, m, 0.0, -cz, 0.0, cx,
                              0.0, 0.0, m, cy, -cx, 0.0,
                              0.0, -cz, cy, I00, -s01, -s02,
                              cz, 0.0, -cx, -s10, I11, -s12,
                              -cy, cx, 0.0, -s20, -s21, I22]).reshape(6, 6)
        if n:
            if second:
                M[:3, 6:] += Geq
                M[6:, :3] += Geq.T
                Itf = Itf + Gaq
            M[3:6, 6:] = Itf
            M[6:, 3:6] = Itf.T
        vx, vy, vz, ox, oy, oz = w[:6].tolist()
        # ω × v, ω × (ω × S_t), ω × (I ω)
        wvx, wvy, wvz = oy * vz - oz * vy, oz * vx - ox * vz, ox * vy - oy * vx
        wcx, wcy, wcz = oy * cz - oz * cy, oz * cx - ox * cz, ox * cy - oy * cx
        Iox = I00 * ox - s01 * oy - s02 * oz
        Ioy = -s10 * ox + I11 * oy - s12 * oz
        Ioz = -s20 * ox - s21 * oy + I22 * oz
        QR = [-(m * wvx + oy * wcz - oz * wcy), -(m * wvy + oz * wcx - ox * wcz), -(m * wvz + ox * wcy - oy * wcx)]
        QT = [-(cy * wvz - cz * wvy + oy * Ioz - oz * Ioy), -(cz * wvx - cx * wvz + oz * Iox - ox * Ioz),
              -(cx * wvy - cy * wvx + ox * Ioy - oy * Iox)]
        if g_body is not None:
            gx, gy, gz = g_body.tolist()
            QR[0] += m * gx
            QR[1] += m * gy
            QR[2] += m * gz
            QT[0] += cy * gz - cz * gy
            QT[1] += cz * gx - cx * gz
            QT[2] += cx * gy - cy * gx
        else:
            gx = gy = gz = 0.0
        if n:
            Sq = R2[:3, 1].tolist()                                        # S̄ q̇ (+ g1 below)
            P = R2[3:, 1].tolist()                                        # P_ij = ∫ρ ḟ_i ū_j
            if second:
                g1 = RG[0:3, 1].tolist()
                Sq = [Sq[k] + g1[k] for k in range(3)]
            sx, sy, sz = Sq
            QR[0] -= 2 * (oy * sz - oz * sy)
            QR[1] -= 2 * (oz * sx - ox * sz)
            QR[2] -= 2 * (ox * sy - oy * sx)
            trP = P[0] + P[4] + P[8]
            QT[0] -= 2 * (ox * trP - (P[0] * ox + P[1] * oy + P[2] * oz))
            QT[1] -= 2 * (oy * trP - (P[3] * ox + P[4] * oy + P[5] * oz))
            QT[2] -= 2 * (oz * trP - (P[6] * ox + P[7] * oy + P[8] * oz))
            aW = np.array([wvx - gx, wvy - gy, wvz - gz,                     # a_eff, then ω̃² row-major
                           -(oy * oy + oz * oz), ox * oy, ox * oz, ox * oy, -(ox * ox + oz * oz), oy * oz,
                           ox * oz, oy * oz, -(ox * ox + oy * oy)])
            a_eff, Wf = aW[:3], aW[3:]
            Gw = (w[3:6] @ self._Gf).reshape(n, n)
            Qf = -(aW @ SN + Gw @ (2.0 * qd))
            if second:
                self._second_order_terms(qd, w, Gq, RG, aW, QR, QT, Qf)
            if forces:
                Qf -= self._KDi @ Q2.ravel()
                if self.beta:
                    self._external_damping(q, qd, w, R2, Itf_lin, Gw, QR, QT, Qf)
            return M, np.concatenate((QR + QT, Qf))
        return M, np.array(QR + QT)

    def evaluate_batch(self, Q, W, G=None, *, forces=True):
        """``evaluate`` at many states at once: Q (n, n_f), W (n, 6 + n_f) = [v̄, ω̄, q̇_f] and G (n, 3) gravity in
        body axes (or None) -> (M̄* (n, 6 + n_f, 6 + n_f), Q (n, 6 + n_f)). The same terms as ``evaluate``, each
        scalar of it a column here (tests/test_ffr_identities.py compares the two at random states); for the
        outputs at a run's samples (``flexmb.run.measure``), not for the time loop."""
        inv, nf, m = self.inv, self.n_f, self.inv.mass
        W = np.asarray(W, float)
        N = len(W)
        Q = np.asarray(Q, float).reshape(N, nf)
        qd = W[:, 6:]
        mv = lambda A, x: np.matmul(A, x[:, :, None])[:, :, 0]   # noqa: E731  (per-sample matrix-vector products)
        if nf:
            Z = Q @ self._big[:, 1:].T + self._big[:, 0]     # big @ [1, q] per sample
            SN = Z[:, 12:].reshape(N, 12, nf)
            R0, R1 = mv(SN, Q), mv(SN, qd)                   # [S̄ q; N q], [S̄ q̇; N q̇]
            St = Z[:, :3]
            Sg = Z[:, 3:12] + R0[:, 3:]
            Itf = Itf_lin = np.matmul(self._E, SN[:, 3:])
        else:
            St = np.broadcast_to(inv.c0, (N, 3))
            Sg = np.broadcast_to(np.asarray(self._J0), (N, 9))
        s00, s01, s02, s10, s11, s12, s20, s21, s22 = Sg.T
        second = self._second
        if second:
            Gq = (Q @ self._Gall.T).reshape(N, 15, nf)
            Geq, Gaq = Gq[:, 0:3], Gq[:, 12:15]
            RG0, RG1 = mv(Gq, Q), mv(Gq, qd)
            X = 0.5 * RG0[:, 3:12].T
            s00, s11, s22 = s00 + 2 * X[0], s11 + 2 * X[4], s22 + 2 * X[8]
            s01 = s10 = s01 + X[1] + X[3]
            s02 = s20 = s02 + X[2] + X[6]
            s12 = s21 = s12 + X[5] + X[7]
            St = St + 0.5 * RG0[:, 0:3]
        tr = s00 + s11 + s22
        cx, cy, cz = St.T
        I00, I11, I22 = tr - s00, tr - s11, tr - s22
        M = np.repeat(self._M0[None], N, axis=0)
        for (i, j), x in {(0, 4): cz, (0, 5): -cy, (1, 3): -cz, (1, 5): cx, (2, 3): cy, (2, 4): -cx,
                          (3, 1): -cz, (3, 2): cy, (3, 3): I00, (3, 4): -s01, (3, 5): -s02,
                          (4, 0): cz, (4, 2): -cx, (4, 3): -s10, (4, 4): I11, (4, 5): -s12,
                          (5, 0): -cy, (5, 1): cx, (5, 3): -s20, (5, 4): -s21, (5, 5): I22}.items():
            M[:, i, j] = x
        if nf:
            if second:
                M[:, :3, 6:] += Geq
                M[:, 6:, :3] += Geq.transpose(0, 2, 1)
                Itf = Itf + Gaq
            M[:, 3:6, 6:] = Itf
            M[:, 6:, 3:6] = Itf.transpose(0, 2, 1)
        vx, vy, vz, ox, oy, oz = W[:, :6].T
        wvx, wvy, wvz = oy * vz - oz * vy, oz * vx - ox * vz, ox * vy - oy * vx
        wcx, wcy, wcz = oy * cz - oz * cy, oz * cx - ox * cz, ox * cy - oy * cx
        Iox = I00 * ox - s01 * oy - s02 * oz
        Ioy = -s10 * ox + I11 * oy - s12 * oz
        Ioz = -s20 * ox - s21 * oy + I22 * oz
        QR = [-(m * wvx + oy * wcz - oz * wcy), -(m * wvy + oz * wcx - ox * wcz), -(m * wvz + ox * wcy - oy * wcx)]
        QT = [-(cy * wvz - cz * wvy + oy * Ioz - oz * Ioy), -(cz * wvx - cx * wvz + oz * Iox - ox * Ioz),
              -(cx * wvy - cy * wvx + ox * Ioy - oy * Iox)]
        if G is not None:
            gx, gy, gz = np.asarray(G, float).T
            QR = [QR[0] + m * gx, QR[1] + m * gy, QR[2] + m * gz]
            QT = [QT[0] + (cy * gz - cz * gy), QT[1] + (cz * gx - cx * gz), QT[2] + (cx * gy - cy * gx)]
        else:
            gx = gy = gz = 0.0
        if not nf:
            return M, np.stack(QR + QT, axis=1)
        sx, sy, sz = (R1[:, :3] + RG1[:, 0:3]).T if second else R1[:, :3].T
        P = R1[:, 3:].T
        QR = [QR[0] - 2 * (oy * sz - oz * sy), QR[1] - 2 * (oz * sx - ox * sz), QR[2] - 2 * (ox * sy - oy * sx)]
        trP = P[0] + P[4] + P[8]
        QT = [QT[0] - 2 * (ox * trP - (P[0] * ox + P[1] * oy + P[2] * oz)),
              QT[1] - 2 * (oy * trP - (P[3] * ox + P[4] * oy + P[5] * oz)),
              QT[2] - 2 * (oz * trP - (P[6] * ox + P[7] * oy + P[8] * oz))]
        aW = np.stack([wvx - gx, wvy - gy, wvz - gz, -(oy * oy + oz * oz), ox * oy, ox * oz, ox * oy,
                       -(ox * ox + oz * oz), oy * oz, ox * oz, oy * oz, -(ox * ox + oy * oy)], axis=1)
        Gw = (W[:, 3:6] @ self._Gf).reshape(N, nf, nf)
        Qf = -(np.matmul(aW[:, None, :], SN)[:, 0] + mv(Gw, 2.0 * qd))
        if second:                                   # ``_second_order_terms``, per sample
            h = mv((qd @ self._Gea.T).reshape(N, 6, nf), qd).T
            x00, x01, x02, x10, x11, x12, x20, x21, x22 = RG1[:, 3:12].T
            d00, d11, d22 = 2 * x00, 2 * x11, 2 * x22
            d01, d02, d12 = x01 + x10, x02 + x20, x12 + x21
            dtr = d00 + d11 + d22
            t0 = (dtr - d00) * ox - d01 * oy - d02 * oz
            t1 = -d01 * ox + (dtr - d11) * oy - d12 * oz
            t2 = -d02 * ox - d12 * oy + (dtr - d22) * oz
            hx, hy, hz = RG1[:, 12:15].T
            QT = [QT[0] - (t0 + (oy * hz - oz * hy) + h[3]), QT[1] - (t1 + (oz * hx - ox * hz) + h[4]),
                  QT[2] - (t2 + (ox * hy - oy * hx) + h[5])]
            QR = [QR[0] - h[0], QR[1] - h[1], QR[2] - h[2]]
            Qf -= np.matmul(aW[:, None, :], Gq[:, :12])[:, 0]
        if forces:
            Qf -= Q @ inv.k_ff.T + qd @ self.D.T
            if self.beta:                            # ``_external_damping``, per sample
                b, o = self.beta, W[:, 3:6]
                f = R1[:, :3] + np.cross(o, R0[:, :3])
                Pq = R0[:, 3:].reshape(N, 3, 3)
                t = mv(Itf_lin, qd) + o * np.trace(Pq, axis1=1, axis2=2)[:, None] - mv(Pq, o)
                QR = [QR[k] - b * f[:, k] for k in range(3)]
                QT = [QT[k] - b * t[:, k] for k in range(3)]
                Qf -= b * mv(Gw, Q)
        return M, np.concatenate([np.stack(QR + QT, axis=1), Qf], axis=1)

    def _second_order_terms(self, qd, w, Gq, RG, aW, QR, QT, Qf) -> None:
        """The Δ terms of Q̄_v (and gravity's Γ(g) q) of the second-order field (module docstring); Gq, RG:
        the rows Γ[f] q and [qᵀΓq, qᵀΓq̇] of ``evaluate`` (fields ordered e, W, α), aW = [a_eff, ω̃²]."""
        n = self.n_f
        ox, oy, oz = w[3:6].tolist()
        h = ((self._Gea @ qd).reshape(6, n) @ qd).tolist()      # q̇ᵀΓq̇ of the e and α fields
        # R rows: −(ω × (ω × ΔS_t) + 2 ω × g1 + h1); the first two are in QR already (S_t*, S̄q̇ + g1)
        # θ rows: −(ΔS_t × (ω × v) + ω × (ΔI ω) + ΔİΔ ω + ω × g2 + h2); ω × (ΔI ω) and ΔS_t × (ω × v)
        # are in QT already through Σ* and S_t*, but S_t* × g there is gravity's share: both consistent.
        x00, x01, x02, x10, x11, x12, x20, x21, x22 = RG[3:12, 1].tolist()   # Ẋ_ij = qᵀΓ[6+3i+j] q̇
        s00, s11, s22 = 2 * x00, 2 * x11, 2 * x22                          # ΔΣ̇ = Ẋ + Ẋᵀ
        s01, s02, s12 = x01 + x10, x02 + x20, x12 + x21
        tr = s00 + s11 + s22                                               # ΔI = tr(ΔΣ̇) 1 − ΔΣ̇
        t0 = (tr - s00) * ox - s01 * oy - s02 * oz
        t1 = -s01 * ox + (tr - s11) * oy - s12 * oz
        t2 = -s02 * ox - s12 * oy + (tr - s22) * oz
        gx, gy, gz = RG[12:15, 1].tolist()                                # g2 = qᵀΓ_α q̇
        QT[0] -= t0 + (oy * gz - oz * gy) + h[3]
        QT[1] -= t1 + (oz * gx - ox * gz) + h[4]
        QT[2] -= t2 + (ox * gy - oy * gx) + h[5]
        QR[0] -= h[0]
        QR[1] -= h[1]
        QR[2] -= h[2]
        # f rows: −Γ(ω × v − g, 0, ω̃²) q = −(Geqᵀ a_eff + Gwqᵀ W)
        Qf -= aW @ Gq[:12]

    def _external_damping(self, q, qd, w, R2, Itf, Gw, QR, QT, Qf) -> None:
        """Generalized force of the external damping density −βρ(S q̇ + ω̄ × S q) (all rows); R2 =
        [S̄ q, S̄ q̇; N q, N q̇] from ``evaluate``."""
        b = self.beta
        om = w[3:6]
        f = R2[:3, 1] + cross(om, R2[:3, 0])
        Pq = R2[3:, 0].reshape(3, 3)                            # ∫ρ (S q)_i ū_j
        t = Itf @ qd + om * np.trace(Pq) - Pq @ om              # ∫ρ ū × (S q̇ + ω × S q)
        for k in range(3):
            QR[k] -= b * f[k]
            QT[k] -= b * t[k]
        Qf -= b * (Gw @ q)                                      # the D q̇ part holds β m_ff q̇

    def mass_matrix_and_qv(self, q: np.ndarray, w: np.ndarray | None):
        """(M̄(q_f), Q̄_v(q_f, w)) (no gravity, elastic or damping forces); Q̄_v is None if w is."""
        ww = np.zeros(6 + self.n_f) if w is None else w
        M, Q = self.evaluate(q, ww, None, forces=False)
        return M, (None if w is None else Q)

    def mass_matrix(self, q: np.ndarray) -> np.ndarray:
        """M̄(q_f), (6 + n_f, 6 + n_f), for w = [v̄, ω̄, q̇_f]."""
        return self.mass_matrix_and_qv(q, None)[0]

    def quadratic_velocity(self, q: np.ndarray, w: np.ndarray) -> np.ndarray:
        """Q̄_v (6 + n_f,) for the state q_f and body velocities w = [v̄, ω̄, q̇_f]."""
        return self.mass_matrix_and_qv(q, w)[1]

    def gravity_force(self, q: np.ndarray, g_body: np.ndarray) -> np.ndarray:
        """Q̄_e of gravity (6 + n_f,): g_body is gravity in body axes (m/s^2)."""
        w = np.zeros(6 + self.n_f)
        return self.evaluate(q, w, g_body, forces=False)[1] - self.evaluate(q, w, None, forces=False)[1]

    def elastic_force(self, q, qd, omega=None):
        """−k_ff q_f − D q̇_f (− β Σ_k ω̄_k G_k q_f with external damping and ω̄ given) (n_f,)."""
        f = -(self.inv.k_ff @ q) - self.D @ qd
        if self.beta and omega is not None:
            f -= self.beta * (np.tensordot(omega, self.G, 1) @ q)
        return f

    # ------------------------------------------------------------------ energy
    def kinetic_energy(self, q, w):
        return 0.5 * w @ self.mass_matrix(q) @ w

    def strain_energy(self, q):
        return 0.5 * q @ self.inv.k_ff @ q if self.n_f else 0.0

    def moment(self, q):
        """S_t* = ∫ρ ū dV (3,) with the second-order part (gravity's potential is −g·(m R + A S_t*))."""
        St = self.first_moment(q)
        if self._second:
            St = St + 0.5 * (self._Ge @ q).reshape(3, -1) @ q
        return St

    def damping_power(self, q, w):
        """Power (W) of the material and external damping forces on the motion w (<= 0 for internal
        damping; external damping acts on the inertial deflection rate only)."""
        return float(self.damping_power_batch(np.asarray(q, float)[None], np.asarray(w, float)[None])[0])

    def damping_power_batch(self, Q, W, chunk: int = 1024) -> np.ndarray:
        """``damping_power`` of many states (Q (n, n_f), W (n, 6 + n_f)) -> (n,): w·(Q_all − Q_conservative)
        + q̇ᵀ k q, the generalized forces from ``evaluate_batch`` with and without the forces (chunks of
        ``chunk`` states bound its memory)."""
        W = np.asarray(W, float)
        out = np.zeros(len(W))
        if not self.n_f or (self.beta == 0 and self.gamma == 0):
            return out
        Q = np.asarray(Q, float).reshape(len(W), self.n_f)
        for lo in range(0, len(W), chunk):
            s = slice(lo, lo + chunk)
            _, Qa = self.evaluate_batch(Q[s], W[s], None, forces=True)
            _, Qc = self.evaluate_batch(Q[s], W[s], None, forces=False)
            out[s] = (W[s] * (Qa - Qc)).sum(axis=1) + ((W[s, 6:] @ self.inv.k_ff) * Q[s]).sum(axis=1)
        return out

    def momentum_body(self, q, w):
        """Linear momentum ∫ρ v̄_P (3,) and angular momentum about the frame origin ∫ρ ū × v̄_P (3,),
        both in body axes."""
        Mw = self.mass_matrix(q) @ w
        return Mw[:3], Mw[3:6]


class RigidBody(FFRBody):
    """A rigid body (n_f = 0): constant M̄ = [[m I, −c̃], [c̃, J_o]] about its frame origin and
    Q̄_v = −[m ω̄ × v̄ + ω̄ × (ω̄ × c); c × (ω̄ × v̄) + ω̄ × (J_o ω̄)], from its invariants."""

    def __init__(self, inv: FFRInvariants):
        if inv.n_f:
            raise ValueError("RigidBody: the invariants carry elastic coordinates")
        super().__init__(inv)
        self._M = FFRBody.evaluate(self, np.zeros(0), np.zeros(6), None)[0]
        self._M.flags.writeable = False                 # returned by every evaluate: shared, read-only
        self._c = inv.c0.tolist()
        J = self._M[3:6, 3:6]
        self._Jl = [float(x) for x in J.ravel()]

    def evaluate(self, q, w, g_body=None, *, forces=True):
        vx, vy, vz, ox, oy, oz = w[:6].tolist()
        cx, cy, cz = self._c
        m = self.inv.mass
        J = self._Jl
        wvx, wvy, wvz = oy * vz - oz * vy, oz * vx - ox * vz, ox * vy - oy * vx
        wcx, wcy, wcz = oy * cz - oz * cy, oz * cx - ox * cz, ox * cy - oy * cx
        Iox = J[0] * ox + J[1] * oy + J[2] * oz
        Ioy = J[3] * ox + J[4] * oy + J[5] * oz
        Ioz = J[6] * ox + J[7] * oy + J[8] * oz
        if g_body is None:
            gx = gy = gz = 0.0
        else:
            gx, gy, gz = g_body.tolist()
        ax, ay, az = wvx - gx, wvy - gy, wvz - gz
        Q = np.array([-(m * ax + oy * wcz - oz * wcy), -(m * ay + oz * wcx - ox * wcz),
                      -(m * az + ox * wcy - oy * wcx),
                      -(cy * az - cz * ay + oy * Ioz - oz * Ioy), -(cz * ax - cx * az + oz * Iox - ox * Ioz),
                      -(cx * ay - cy * ax + ox * Ioy - oy * Iox)])
        return self._M, Q
