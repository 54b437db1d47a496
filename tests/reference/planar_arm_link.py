r"""Independent reference model: a planar flexible arm with a rigid link pinned at its tip.

Written for the test suite only. It does not use flexmb's FFR invariants, its system or dynamics
code, or Pinocchio. The only flexmb code it calls is the analytic clamped-free beam modes
(``flexmb.shapes.beam_modes.bending_mode`` / ``axial_mode``), which are treated as given data. Everything
else (quadrature, kinematics, mass matrix, velocity terms, stiffness, integration) is written here
with numpy/scipy, by d'Alembert's principle over a cloud of mass particles.

System (SI units)
-----------------
World axes x, y, z. Gravity ``g = (0, 0, -g0)``. Every rotation is about +y:

    Ry(a) = [[cos a, 0, sin a], [0, 1, 0], [-sin a, 0, cos a]],
    Ry'(a)  = dRy/da   = Ry(a) Ey,     Ey = [[0, 0, 1], [0, 0, 0], [-1, 0, 0]],
    Ry''(a) = d2Ry/da2 = Ry(a) Ey Ey,  Ey Ey = -diag(1, 0, 1).

Generalized coordinates ``x = (theta1, theta2, q)``, ``q = (axial.1..axial.Na, z.1..z.Nb)``.

Arm (flexible; clamped-free modes; "rotary inertia none": sections translate, they do not tilt).
A material point ``u0 = (X, Y, Z)`` (``0 <= X <= L``, ``Y^2 + Z^2 <= r^2``) is displaced by
``S(X) q`` where column axial.k of ``S`` is ``(psi_k(X), 0, 0)`` and column z.k is
``(0, 0, phi_k(X))``. With ``w = u0 + S(X) q``, its world position, Jacobian and the
velocity-product part of its acceleration are

    r      = Ry(t1) w,
    dr/dx  = [ Ry'(t1) w,  0,  Ry(t1) S ],
    Jdot xd = t1d^2 Ry''(t1) w + 2 t1d Ry'(t1) S qd.

Link (rigid). Its frame origin is the arm tip ``p_tip = Ry(t1) w_P``, ``w_P = P + S(L) q``,
``P = (L, 0, 0)``; its orientation is ``Ry(alpha)``, ``alpha = t1 + psi(q) + t2``, with the tip
section's small rotation ``psi(q) = c . q``, ``c_{z.k} = -phi_k'(L)``, ``c_{axial.k} = 0``.
A link point ``rho = (s, y, z)`` (``0 <= s <= L2``) is at

    r      = Ry(t1) w_P + Ry(alpha) rho,
    dr/dx  = [ Ry'(t1) w_P + Ry'(alpha) rho,  Ry'(alpha) rho,  Ry(t1) S(L) + Ry'(alpha) rho c^T ],
    Jdot xd = t1d^2 Ry''(t1) w_P + 2 t1d Ry'(t1) S(L) qd + alphad^2 Ry''(alpha) rho,
    alphad = t1d + t2d + c . qd.

(For both bodies ``a = J xdd + Jdot xd`` follows by differentiating ``v = J xd`` once more in time;
the formulas above are written out analytically, nothing is finite-differenced.)

Equations of motion (d'Alembert). For every coordinate k,

    sum_i m_i (a_i - g) . dr_i/dx_k + dV_s/dx_k = 0,

i.e. ``M(x) xdd = F(x, xd)`` with

    M = sum_i m_i J_i^T J_i,
    F = sum_i m_i J_i^T (g - Jdot_i xd) - [0, 0, K q],

``V_s = 1/2 q^T K q`` and ``K`` block-diagonal: axial block ``E A int psi_a' psi_b' dX``, bending
block ``E I int phi_a'' phi_b'' dX`` (``A = pi d^2/4``, ``I = pi d^4/64``), integrated here with a
fine Gauss-Legendre rule. Energy: ``T = 1/2 sum_i m_i |J_i xd|^2``, ``V_g = -sum_i m_i g . r_i``,
``H = T + V_s + V_g`` is conserved (no damping, both joints free).

Particles
---------
Tensor Gauss rules with mass weights ``rho dV``: Gauss-Legendre along the axis (``n_axis`` points
for the arm, by default ``16 + ceil(k_max L)`` = 24 for the default modes, ``k_max`` the largest
mode wavenumber; the modes are not polynomials, so "integrates the mode products exactly" means
to round-off, which the tests check against a 96-point rule), times a polar rule over the
circular section: Gauss-Legendre in the radius applied to ``f r dr`` (3 points) and
``n_theta = 6`` equally spaced angles. That section rule integrates every polynomial in (Y, Z) of
total degree <= 5 exactly (degree >= 4 was required; only degree <= 2 matters for the inertia,
since displacements do not depend on Y, Z). The link uses the same section rule and a 4-point
Gauss rule along ``s`` (its integrands are at most quadratic in ``s``).

Evaluation
----------
``PlanarArmLinkModel.kinematics`` / ``mass_and_force_world`` evaluate the formulas above literally
(3-D world-frame J_i and Jdot_i xd of every particle). ``mass_and_force`` (used by the integrator)
evaluates the same particle sums about 4x faster, per particle in the arm frame and on the (x, z)
components only (with ``B_i = Ry(t1)^T J_i``: ``J_i^T J_i = B_i^T B_i`` and
``J_i^T v = B_i^T Ry(t1)^T v`` since ``Ry`` is orthogonal, and the y rows of all J_i, Jdot_i xd
and g vanish); the tests check that both agree to round-off. No loop over particles anywhere.

Integration
-----------
``simulate_reference`` integrates ``y = (x, xd)``, ``yd = (xd, M^-1 F)`` from rest with
``scipy.integrate.solve_ivp`` (DOP853 by default, ``t_eval = t_out``). For a very stiff arm (e.g.
E = 1e16, elastic frequencies up to ~1e6 rad/s) an explicit method needs ~1e6 steps; pass
``method="Radau"`` and release from ``PlanarArmLinkModel.quasi_static_q`` (elastic accelerations
zero at t = 0) so that the fast modes are hardly excited.

The link may alternatively be taken as one rigid body (``link="rigid"``): mass ``m2``, centre of
mass ``rho_c = (L2/2, 0, 0)``, moment of inertia about it for rotation about y
``I2 = m2 (L2^2/12 + d2^2/16)``; its contribution is ``m2 Jc^T Jc + I2 w^T w`` to ``M`` with
``w = dalpha/dxd = (1, 1, c)``, and ``m2 Jc^T (g - Jcdot xd)`` to ``F`` (the gyroscopic term
``omega x I omega`` vanishes for planar rotation about a principal axis). Both options agree to
round-off; the tests check it.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.integrate import solve_ivp

from flexmb.shapes.beam_modes import axial_mode, bending_mode

__all__ = ["ArmLinkParams", "PlanarArmLinkModel", "section_rule", "energy", "simulate_reference"]


@dataclass(frozen=True)
class ArmLinkParams:
    """Physical parameters (SI). Arm: length L (m), diameter d (m), density rho (kg/m^3), Young's
    modulus E (Pa), number of axial and z-bending clamped-free modes. Link: length L2, diameter d2,
    density rho2. Gravity magnitude g (m/s^2), acting along -z."""
    L: float = 1.0
    d: float = 0.012
    rho: float = 7700.0
    E: float = 2.07e11
    n_axial: int = 1
    n_bend: int = 3
    L2: float = 0.5
    d2: float = 0.012
    rho2: float = 7700.0
    g: float = 9.81

    @property
    def n(self) -> int:
        return self.n_axial + self.n_bend

    @property
    def A(self) -> float:
        return math.pi * self.d ** 2 / 4.0

    @property
    def I(self) -> float:  # noqa: E743 - second moment of area
        return math.pi * self.d ** 4 / 64.0

    @property
    def m1(self) -> float:
        return self.rho * self.A * self.L

    @property
    def m2(self) -> float:
        return self.rho2 * math.pi * self.d2 ** 2 / 4.0 * self.L2


def Ry(a: float) -> np.ndarray:
    """Rotation by ``a`` about +y (turns +x towards -z for a > 0)."""
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


def dRy(a: float) -> np.ndarray:
    """dRy/da = Ry(a) Ey."""
    c, s = math.cos(a), math.sin(a)
    return np.array([[-s, 0.0, c], [0.0, 0.0, 0.0], [-c, 0.0, -s]])


def ddRy(a: float) -> np.ndarray:
    """d2Ry/da2 = -Ry(a) diag(1, 0, 1)."""
    c, s = math.cos(a), math.sin(a)
    return np.array([[-c, 0.0, -s], [0.0, 0.0, 0.0], [s, 0.0, -c]])


def gauss_interval(n: int, a: float, b: float) -> tuple[np.ndarray, np.ndarray]:
    """n-point Gauss-Legendre nodes and weights on [a, b]."""
    t, w = np.polynomial.legendre.leggauss(n)
    return 0.5 * (b - a) * t + 0.5 * (a + b), 0.5 * (b - a) * w


def section_rule(radius: float, n_r: int = 3, n_theta: int = 6) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Polar Gauss rule over the disk of ``radius``: points (Y, Z) and area weights.

    Radius: Gauss-Legendre in r on [0, radius] applied to ``f r`` (exact for ``int r^k r dr``,
    ``k + 1 <= 2 n_r - 1``). Angle: ``n_theta`` equally spaced angles with weight
    ``2 pi / n_theta`` (exact for trigonometric polynomials of degree < n_theta). A monomial
    ``Y^a Z^b`` is ``r^(a+b) cos^a sin^b``: for even ``a + b <= 2 n_r - 2`` both factors are exact,
    and for odd ``a + b < n_theta`` the angle rule returns the exact value 0. With the defaults
    (3, 6) every polynomial of total degree <= 5 is integrated exactly.
    """
    r, wr = gauss_interval(n_r, 0.0, radius)
    th = 2.0 * np.pi * (np.arange(n_theta) + 0.5) / n_theta
    R, TH = np.meshgrid(r, th, indexing="ij")
    W = (wr * r)[:, None] * np.full(n_theta, 2.0 * np.pi / n_theta)[None, :]
    return (R * np.cos(TH)).ravel(), (R * np.sin(TH)).ravel(), W.ravel()


class PlanarArmLinkModel:
    """Particle model of the arm + link, built once; evaluates M(x), F(x, xd) and the energy.

    Parameters
    ----------
    params : ArmLinkParams
    n_axis : int, optional
        Gauss-Legendre points along the arm axis. Default ``16 + ceil(k_max L)`` with ``k_max``
        the largest mode wavenumber (24 for the default 3 bending modes), which integrates the
        mode products to round-off (checked against 96 points in the tests).
    n_link_axis : int
        Gauss-Legendre points along the link axis (default 4; 2 would already be exact).
    n_r, n_theta : int
        Polar section rule (defaults 3 and 6, exact for degree-4 polynomials in Y, Z).
    link : {"particles", "rigid"}
        Link as particles, or as one rigid body with its exact inertia (then the link "particle"
        arrays of ``positions`` / ``kinematics`` hold its centre of mass only, with mass m2, and
        ``I_yy`` is added to M and T separately).
    n_stiffness : int
        Gauss-Legendre points for the stiffness integrals (default 200).
    """

    def __init__(self, params: ArmLinkParams = ArmLinkParams(), *, n_axis: int | None = None,
                 n_link_axis: int = 4, n_r: int = 3, n_theta: int = 6, link: str = "particles",
                 n_stiffness: int = 200):
        if link not in ("particles", "rigid"):
            raise ValueError(f"link: expected 'particles' or 'rigid', got {link!r}")
        p = self.params = params
        self.link = link
        na, nb = int(p.n_axial), int(p.n_bend)
        self.n = n = na + nb
        self.nx = nx = 2 + n
        self.axial = [axial_mode("clamped-free", k, p.L) for k in range(1, na + 1)]
        self.bend = [bending_mode("clamped-free", k, p.L) for k in range(1, nb + 1)]
        self.names = ("theta1", "theta2") + tuple(f"axial.{k}" for k in range(1, na + 1)) \
            + tuple(f"z.{k}" for k in range(1, nb + 1))

        # ---- arm particles: tensor rule (axis) x (section)
        if n_axis is None:
            k_max = max([m.k for m in self.axial] + [m.beta for m in self.bend], default=0.0)
            n_axis = 16 + int(math.ceil(k_max * p.L))
        self.n_axis = int(n_axis)
        X1, wX = gauss_interval(n_axis, 0.0, p.L)
        Ys, Zs, wA = section_rule(p.d / 2.0, n_r, n_theta)
        X = np.repeat(X1, Ys.size)
        self.arm_u0 = np.stack([X, np.tile(Ys, X1.size), np.tile(Zs, X1.size)], axis=1)   # (Na, 3)
        self.arm_m = p.rho * np.outer(wX, wA).ravel()                                       # (Na,)
        self.arm_S = self.shape(X)                                                          # (Na, 3, n)

        # ---- tip data
        self.P = np.array([p.L, 0.0, 0.0])
        self.S_L = self.shape(np.array([p.L]))[0]                                           # (3, n)
        self.c = np.zeros(n)
        self.c[na:] = [-m.dphi(p.L) for m in self.bend]

        # ---- link: particles or rigid body
        r2 = p.d2 / 2.0
        if link == "particles":
            s1, ws = gauss_interval(n_link_axis, 0.0, p.L2)
            Y2, Z2, wA2 = section_rule(r2, n_r, n_theta)
            self.link_rho = np.stack([np.repeat(s1, Y2.size), np.tile(Y2, s1.size),
                                      np.tile(Z2, s1.size)], axis=1)                        # (Nl, 3)
            self.link_m = p.rho2 * np.outer(ws, wA2).ravel()
        else:
            self.link_rho = np.array([[p.L2 / 2.0, 0.0, 0.0]])
            self.link_m = np.array([p.m2])
        self.link_Iyy = p.m2 * (p.L2 ** 2 / 12.0 + p.d2 ** 2 / 16.0) if link == "rigid" else 0.0

        # ---- stiffness
        xs, wxs = gauss_interval(n_stiffness, 0.0, p.L)
        K = np.zeros((n, n))
        if na:
            G = np.stack([m.dpsi(xs) for m in self.axial], axis=1)
            K[:na, :na] = p.E * p.A * (G * wxs[:, None]).T @ G
        if nb:
            G = np.stack([m.ddphi(xs) for m in self.bend], axis=1)
            K[na:, na:] = p.E * p.I * (G * wxs[:, None]).T @ G
        self.K = 0.5 * (K + K.T)
        self.gvec = np.array([0.0, 0.0, -p.g])

    # ------------------------------------------------------------------ shape functions
    def shape(self, X: np.ndarray) -> np.ndarray:
        """S(X) (len(X), 3, n): axial.k -> (psi_k, 0, 0), z.k -> (0, 0, phi_k)."""
        X = np.asarray(X, dtype=float)
        S = np.zeros((X.size, 3, self.n))
        na = len(self.axial)
        for k, m in enumerate(self.axial):
            S[:, 0, k] = m.psi(X)
        for k, m in enumerate(self.bend):
            S[:, 2, na + k] = m.phi(X)
        return S

    # ------------------------------------------------------------------ kinematics
    @staticmethod
    def _split(x):
        x = np.asarray(x, dtype=float)
        return x[0], x[1], x[2:]

    def positions(self, x) -> tuple[np.ndarray, np.ndarray]:
        """World positions of the arm particles (Na, 3) and of the link particles (Nl, 3)."""
        t1, t2, q = self._split(x)
        R1 = Ry(t1)
        w = self.arm_u0 + self.arm_S @ q
        wP = self.P + self.S_L @ q
        alpha = t1 + self.c @ q + t2
        return w @ R1.T, R1 @ wP + self.link_rho @ Ry(alpha).T

    def tip(self, x) -> np.ndarray:
        """World position of the arm tip point P = (L, 0, 0)."""
        t1, _, q = self._split(x)
        return Ry(t1) @ (self.P + self.S_L @ q)

    def kinematics(self, x, xd=None):
        """Particle Jacobians and (if ``xd`` is given) the velocity-product accelerations.

        Returns ``(J_arm (Na, 3, nx), J_link (Nl, 3, nx), b_arm (Na, 3), b_link (Nl, 3))`` with
        ``a_i = J_i xdd + b_i``; the b's are None when ``xd`` is None.
        """
        t1, t2, q = self._split(x)
        n, nx = self.n, self.nx
        R1, D1 = Ry(t1), dRy(t1)
        alpha = t1 + self.c @ q + t2
        D2 = dRy(alpha)

        # arm: J = [D1 w, 0, R1 S]
        w = self.arm_u0 + self.arm_S @ q                                   # (Na, 3)
        Ja = np.empty((w.shape[0], 3, nx))
        Ja[:, :, 0] = w @ D1.T
        Ja[:, :, 1] = 0.0
        Ja[:, :, 2:] = np.einsum("ij,pjk->pik", R1, self.arm_S)

        # link: J = [D1 wP + D2 rho, D2 rho, R1 S_L + (D2 rho) c^T]
        wP = self.P + self.S_L @ q
        D2rho = self.link_rho @ D2.T                                        # (Nl, 3)
        Jl = np.empty((D2rho.shape[0], 3, nx))
        Jl[:, :, 0] = D1 @ wP + D2rho
        Jl[:, :, 1] = D2rho
        Jl[:, :, 2:] = (R1 @ self.S_L)[None, :, :] + D2rho[:, :, None] * self.c[None, None, :]
        if xd is None:
            return Ja, Jl, None, None

        t1d, t2d, qd = self._split(xd)
        DD1 = ddRy(t1)
        ad = t1d + t2d + self.c @ qd
        Sqd = self.arm_S @ qd                                               # (Na, 3)
        ba = t1d ** 2 * (w @ DD1.T) + 2.0 * t1d * (Sqd @ D1.T)
        bl = (t1d ** 2 * (DD1 @ wP) + 2.0 * t1d * (D1 @ (self.S_L @ qd)))[None, :] \
            + ad ** 2 * (self.link_rho @ ddRy(alpha).T)
        return Ja, Jl, ba, bl

    # ------------------------------------------------------------------ dynamics
    def _rot_jac(self) -> np.ndarray:
        """d alpha / d xd = (1, 1, c) (rigid-link option)."""
        return np.concatenate([[1.0, 1.0], self.c])

    def mass_matrix(self, x) -> np.ndarray:
        """M(x) = sum_i m_i J_i^T J_i (+ I2 w w^T for the rigid-body link), from world-frame J."""
        Ja, Jl, _, _ = self.kinematics(x)
        nx = self.nx
        Ba = (Ja * np.sqrt(self.arm_m)[:, None, None]).reshape(-1, nx)
        Bl = (Jl * np.sqrt(self.link_m)[:, None, None]).reshape(-1, nx)
        M = Ba.T @ Ba + Bl.T @ Bl
        if self.link_Iyy:
            wv = self._rot_jac()
            M += self.link_Iyy * np.outer(wv, wv)
        return 0.5 * (M + M.T)

    def mass_and_force_world(self, x, xd) -> tuple[np.ndarray, np.ndarray]:
        """M(x) and F(x, xd) = sum_i m_i J_i^T (g - Jdot_i xd) - [0, 0, K q], literally from the
        world-frame 3-D particle Jacobians of ``kinematics`` (slow path, used to check the fast
        one)."""
        Ja, Jl, ba, bl = self.kinematics(x, xd)
        nx = self.nx
        ma, ml = self.arm_m, self.link_m
        Ja2 = Ja.reshape(-1, nx)
        Jl2 = Jl.reshape(-1, nx)
        mJa = (Ja * ma[:, None, None]).reshape(-1, nx)
        mJl = (Jl * ml[:, None, None]).reshape(-1, nx)
        M = mJa.T @ Ja2 + mJl.T @ Jl2
        F = mJa.T @ (self.gvec - ba).ravel() + mJl.T @ (self.gvec - bl).ravel()
        if self.link_Iyy:
            wv = self._rot_jac()
            M += self.link_Iyy * np.outer(wv, wv)
        F[2:] -= self.K @ np.asarray(x, float)[2:]
        return 0.5 * (M + M.T), F

    def _fast_setup(self):
        """Constant parts of the arm-frame planar particle Jacobians (see ``mass_and_force``)."""
        nx, n = self.nx, self.n
        xz = [0, 2]
        self._au = np.ascontiguousarray(self.arm_u0[:, xz])                   # (Na, 2) (X, Z)
        aS = np.ascontiguousarray(self.arm_S[:, xz, :])                        # (Na, 2, n)
        self._aS = aS.reshape(2 * aS.shape[0], n)
        self._Ba = np.zeros((aS.shape[0], 2, nx))
        self._Ba[:, :, 2:] = aS
        self._lr = np.ascontiguousarray(self.link_rho[:, xz])                  # (Nl, 2)
        self._SL = np.ascontiguousarray(self.S_L[xz, :])                       # (2, n)
        self._P2 = np.array([self.params.L, 0.0])
        self._Bl = np.zeros((self._lr.shape[0], 2, nx))

    def mass_and_force(self, x, xd) -> tuple[np.ndarray, np.ndarray]:
        """M(x) and F(x, xd) = sum_i m_i J_i^T (g - Jdot_i xd) - [0, 0, K q] (fast path).

        Same sums as ``mass_and_force_world``, evaluated per particle in the arm frame and on the
        (x, z) components only: with ``B_i = Ry(t1)^T J_i`` and ``Ry`` orthogonal,
        ``J_i^T J_i = B_i^T B_i`` and ``J_i^T (g - b_i) = B_i^T (Ry(t1)^T g - Ry(t1)^T b_i)``; the y
        row of every ``J_i`` and ``b_i`` is identically zero (Ry leaves y fixed, no mode moves y).
        In the (x, z) plane ``Ey (x, z) = (z, -x)``, so with ``w``, ``w_P``, ``rho`` as in the module
        docstring and ``beta = psi + t2`` (link angle relative to the arm frame):

            arm  B = [Ey w, 0, S],   Ry^T b = -t1d^2 w + 2 t1d Ey S qd,
            link B = [Ey w_P + Ry'(beta) rho, Ry'(beta) rho, S(L) + Ry'(beta) rho c^T],
                 Ry^T b = -t1d^2 w_P + 2 t1d Ey S(L) qd + alphad^2 Ry''(beta) rho.
        """
        if not hasattr(self, "_Ba"):
            self._fast_setup()
        x = np.asarray(x, float)
        xd = np.asarray(xd, float)
        t1, t2, q = x[0], x[1], x[2:]
        t1d, t2d, qd = xd[0], xd[1], xd[2:]
        nx = self.nx
        c1, s1 = math.cos(t1), math.sin(t1)
        g0 = self.params.g
        gl = np.array([s1 * g0, -c1 * g0])                   # Ry(t1)^T g, (x, z) components

        # arm
        Na = self._au.shape[0]
        w = self._au + (self._aS @ q).reshape(Na, 2)
        Sqd = (self._aS @ qd).reshape(Na, 2)
        Ba = self._Ba
        Ba[:, 0, 0] = w[:, 1]
        Ba[:, 1, 0] = -w[:, 0]
        ra = np.empty((Na, 2))                                # g_local - b
        ra[:, 0] = gl[0] + t1d * t1d * w[:, 0] - 2.0 * t1d * Sqd[:, 1]
        ra[:, 1] = gl[1] + t1d * t1d * w[:, 1] + 2.0 * t1d * Sqd[:, 0]
        B2 = Ba.reshape(-1, nx)
        mB = (Ba * self.arm_m[:, None, None]).reshape(-1, nx)
        M = mB.T @ B2
        F = mB.T @ ra.ravel()

        # link
        beta = self.c @ q + t2
        ad = t1d + t2d + self.c @ qd
        cb, sb = math.cos(beta), math.sin(beta)
        lr = self._lr
        Dr = np.empty_like(lr)                                # Ry'(beta) rho
        Dr[:, 0] = -sb * lr[:, 0] + cb * lr[:, 1]
        Dr[:, 1] = -cb * lr[:, 0] - sb * lr[:, 1]
        wP = self._P2 + self._SL @ q
        SLqd = self._SL @ qd
        Bl = self._Bl
        Bl[:, 0, 0] = wP[1] + Dr[:, 0]
        Bl[:, 1, 0] = -wP[0] + Dr[:, 1]
        Bl[:, :, 1] = Dr
        Bl[:, :, 2:] = self._SL[None, :, :] + Dr[:, :, None] * self.c[None, None, :]
        rl = np.empty_like(lr)
        # Ry''(beta) rho = (-cb rx - sb rz, sb rx - cb rz)
        rl[:, 0] = gl[0] + t1d * t1d * wP[0] - 2.0 * t1d * SLqd[1] \
            - ad * ad * (-cb * lr[:, 0] - sb * lr[:, 1])
        rl[:, 1] = gl[1] + t1d * t1d * wP[1] + 2.0 * t1d * SLqd[0] \
            - ad * ad * (sb * lr[:, 0] - cb * lr[:, 1])
        B2 = Bl.reshape(-1, nx)
        mB = (Bl * self.link_m[:, None, None]).reshape(-1, nx)
        M += mB.T @ B2
        F += mB.T @ rl.ravel()
        if self.link_Iyy:
            wv = self._rot_jac()
            M += self.link_Iyy * np.outer(wv, wv)
        F[2:] -= self.K @ q
        return 0.5 * (M + M.T), F

    def quasi_static_q(self, theta1: float = 0.0, theta2: float = 0.0, iterations: int = 8) -> np.ndarray:
        """Elastic coordinates q0 for which a release from rest at (theta1, theta2, q0) starts with
        ``qdd = 0``: the rows of ``M xdd = F`` with ``xdd = (t1dd, t2dd, 0)`` and ``xd = 0`` read
        ``M[:, :2] (t1dd, t2dd) + [0, 0, K q0] = G(x)`` (G the gravity generalized force). Solved
        by fixed-point iteration on the weak q-dependence of M and G. Releasing from q0 instead of
        q = 0 avoids exciting the elastic modes at the amplitude of their static deflection
        (useful for very stiff arms, whose fast oscillation would otherwise have to be resolved)."""
        n = self.n
        q = np.zeros(n)
        for _ in range(iterations):
            x = np.concatenate([[theta1, theta2], q])
            M, F = self.mass_and_force(x, np.zeros(self.nx))
            G = F.copy()
            G[2:] += self.K @ q                                   # gravity part only
            A = np.zeros((self.nx, self.nx))
            A[:, :2] = M[:, :2]
            A[2:, 2:] = self.K
            sol = np.linalg.solve(A, G)
            q_new = sol[2:]
            if np.allclose(q_new, q, rtol=1e-15, atol=0.0):
                q = q_new
                break
            q = q_new
        return q

    def accelerations(self, x, xd) -> np.ndarray:
        M, F = self.mass_and_force(x, xd)
        return np.linalg.solve(M, F)

    def rhs(self, t, y) -> np.ndarray:
        nx = self.nx
        return np.concatenate([y[nx:], self.accelerations(y[:nx], y[nx:])])

    # ------------------------------------------------------------------ energy
    def kinetic_energy(self, x, xd) -> float:
        """T = 1/2 sum_i m_i |J_i xd|^2 (+ 1/2 I2 alphad^2 for the rigid-body link)."""
        xd = np.asarray(xd, float)
        Ja, Jl, _, _ = self.kinematics(x)
        va, vl = Ja @ xd, Jl @ xd
        T = 0.5 * (self.arm_m @ np.sum(va * va, axis=1) + self.link_m @ np.sum(vl * vl, axis=1))
        if self.link_Iyy:
            T += 0.5 * self.link_Iyy * (self._rot_jac() @ xd) ** 2
        return float(T)

    def gravity_energy(self, x) -> float:
        """V_g = -sum_i m_i g . r_i."""
        ra, rl = self.positions(x)
        return float(-(self.arm_m @ (ra @ self.gvec) + self.link_m @ (rl @ self.gvec)))

    def strain_energy(self, x) -> float:
        q = np.asarray(x, float)[2:]
        return float(0.5 * q @ self.K @ q)

    def energy(self, x, xd) -> float:
        return self.kinetic_energy(x, xd) + self.strain_energy(x) + self.gravity_energy(x)


def _as_model(params_or_model) -> PlanarArmLinkModel:
    if isinstance(params_or_model, PlanarArmLinkModel):
        return params_or_model
    return PlanarArmLinkModel(params_or_model)


def energy(params_or_model, x, xd) -> float:
    """Total energy T + V_s + V_g (J) at state (x, xd). Building a model from params is costly;
    pass a PlanarArmLinkModel when calling repeatedly."""
    return _as_model(params_or_model).energy(x, xd)


def simulate_reference(params, t_out, theta1_0: float = 0.0, theta2_0: float = 0.0, q0=None,
                       rtol: float = 1e-11, atol: float = 1e-13, *, method: str = "DOP853",
                       model: PlanarArmLinkModel | None = None) -> dict:
    """Integrate the reference model from rest (xd = 0) and sample it at ``t_out`` (s).

    ``params`` is an ArmLinkParams (or a prebuilt PlanarArmLinkModel). ``method`` defaults to
    DOP853; pass a stiff method (e.g. "Radau") for very stiff arms (E >> steel), for which an
    explicit method is bound by stability to steps of ~1/omega_max. Returns a dict with arrays
    "t" (n_t,), "theta1", "theta2" (n_t,), "q" (n_t, n), "qd" (n_t, n), "theta1d", "theta2d",
    "tip" (n_t, 3) world position of the arm tip point, "energy" (n_t,), and "nfev".
    """
    m = model if model is not None else _as_model(params)
    t_out = np.asarray(t_out, dtype=float)
    nx, n = m.nx, m.n
    x0 = np.zeros(nx)
    x0[0], x0[1] = theta1_0, theta2_0
    if q0 is not None:
        x0[2:] = np.asarray(q0, float).reshape(n)
    y0 = np.concatenate([x0, np.zeros(nx)])
    sol = solve_ivp(m.rhs, (float(t_out[0]), float(t_out[-1])), y0, method=method,
                    t_eval=t_out, rtol=rtol, atol=atol)
    if not sol.success:
        raise RuntimeError(f"simulate_reference: integration failed: {sol.message}")
    Y = sol.y.T
    X, XD = Y[:, :nx], Y[:, nx:]
    return {
        "t": sol.t,
        "theta1": X[:, 0].copy(),
        "theta2": X[:, 1].copy(),
        "q": X[:, 2:].copy(),
        "theta1d": XD[:, 0].copy(),
        "theta2d": XD[:, 1].copy(),
        "qd": XD[:, 2:].copy(),
        "tip": np.array([m.tip(x) for x in X]),
        "energy": np.array([m.energy(x, xd) for x, xd in zip(X, XD)]),
        "nfev": sol.nfev,
    }
