"""Linearisation about steady spin: M, C (gyroscopic/Coriolis + damping), K(ω) → eigenvalues,
whirl frequencies, growth rates, Campbell diagrams, critical speeds.

The matrices come from the same body code as the time simulation: every body's prescribed-motion
linear form m_ff q̈ = (c·Z)[1, q_f, q̇_f] evaluated at the steady frame motion (Pinocchio kinematics
with the drivers frozen), so at each speed only the 16 coefficients c change and the precomputed
invariants are reused (no re-integration over the volume).

Steady state: the chosen spin joint turns at the given speed; other rate drivers (speed, ramp_exp,
spin_up) at their final speed for revolute joints and at rest for prismatic joints; harmonic drivers
frozen at their offset (base motion off). Gravity is kept where it is steady in a body's frame (at rest, or
along the frame's spin axis: a hanging or standing beam, a vertical rotor) and left out otherwise, with a
note (``Campbell.notes``). A scenario without a spinning joint gives the frequencies at rest (speed 0).

Spin about the body's own x axis (rotors): y/z bending pairs whirl forward or backward. Spin about a
transverse axis (blades, the spin-up beam): no whirl; each mode is labelled in-plane or out-of-plane bending
(its bending direction in or across the plane of rotation) and the plot is a fan plot with per-rev lines.
Every mode also gets a kind (lateral, axial, torsional) from where its kinetic energy lies.

Frames. Body frame: eigenvalues s of the first-order system, frequencies Im s ≥ 0. Inertial frame
(axisymmetric rotors only): a body-frame mode ζ = q_y + i q_z ∝ e^{iσΩt} (σ = +1 forward, −1 backward
relative to the spin, from its eigenvector) is e^{i(σΩ + ω)t} in the non-rotating frame, so its
frequency there is |σΩ + ω|, forward if σΩ + ω > 0; growth rates are frame-independent.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .bodies.ffr import LinearFormBody
from .drivers.base import TWO_PI
from .dynamics import make_data
from .errors import ModelError
from .prepare import prepare
from .scenario.spec import FRAMES, JointType, Scenario



@dataclass
class LinearModel:
    """M q̈ + C q̇ + K q = f0 about steady spin (n, n) each; names of the coordinates."""
    speed: float
    M: np.ndarray
    C: np.ndarray
    K: np.ndarray
    f0: np.ndarray
    names: tuple[str, ...]

    def state_matrix(self) -> np.ndarray:
        n = len(self.M)
        Minv = np.linalg.inv(self.M)
        return np.block([[np.zeros((n, n)), np.eye(n)], [-Minv @ self.K, -Minv @ self.C]])


@dataclass
class Campbell:
    """Whirl frequencies and growth rates against speed.

    speeds (n_s,) rad/s; frequencies, growth_rates (n_s, m) rad/s and 1/s, NaN-padded where a speed
    has fewer eigenvalues with Im s ≥ 0 (real pairs count twice); whirl (n_s, m): 'forward',
    'backward' or '' (no bending content / not classified); critical_speeds: rad/s where the 1x line
    crosses a forward-whirl branch (inertial frame).
    """
    frame: str
    speeds: np.ndarray
    frequencies: np.ndarray
    growth_rates: np.ndarray
    whirl: np.ndarray
    critical_speeds: list = field(default_factory=list)
    joint: str = ""
    label: str = ""
    kinds: np.ndarray | None = None       # (n_s, m) 'lateral' | 'axial' | 'torsional'
    planes: np.ndarray | None = None      # (n_s, m) 'in-plane' | 'out-of-plane' | '' (transverse spin)
    transverse: bool = False              # the spin axis is across a body's x axis: a fan plot
    notes: list = field(default_factory=list)
    axisymmetry_departure: float | None = None   # the rotor's (``Linearizer.departure``), None if not a rotor

    def to_json(self) -> dict:
        cols = {"frequencies_rad_s": self.frequencies, "growth_rates_1_s": self.growth_rates,
                "whirl": self.whirl, "kinds": self.kinds, "planes": self.planes if self.transverse else None}
        out = {"frame": self.frame, "speeds_rad_s": [float(s) for s in self.speeds]}
        ok = ~np.isnan(self.frequencies)
        for key, X in cols.items():
            if X is None:
                continue
            conv = float if X.dtype.kind == "f" else str
            out[key] = [[conv(x) for x in row[k]] for row, k in zip(X, ok)]
        out.update({"critical_speeds_rad_s": [float(c) for c in self.critical_speeds], "joint": self.joint,
                    "notes": list(self.notes), "axisymmetry_departure": self.axisymmetry_departure})
        return out


class Linearizer:
    """Steady-spin linearisation of a scenario (model part: the System and the frozen drivers)."""

    def __init__(self, scenario: Scenario, *, joint: str | None = None):
        self.model = model = prepare(scenario)[0]  # the model every verb uses: bound (free lengths) and frozen
        self.data = make_data(model)
        free = [n for n, j in model.joints.items() if j.free]
        if free or not model.fast_prescribed:
            raise ModelError("modes needs a prescribed reference motion: every joint between the world and "
                             "the bodies driven, no joint on a flexible body and no constraint; undriven "
                             "joints: " + (", ".join(free) or "none"))
        self.elements = [e for e in model.elements if e.markers]
        self._element_cache = {}
        self._solved = {}
        self._batch, self._batch_index = None, {}      # ``prefetch``'s eigenvalues of many speeds
        self.flex = [b for b in model.bodies if b.n_f]
        if not self.flex:
            raise ModelError("modes needs at least one flexible body")
        drivers = {d.joint: d for d, _, _ in model.drivers}
        spinning = [n for n, d in drivers.items()
                    if d.is_rate and scenario.joints[n].type is JointType.REVOLUTE]
        if joint is None:
            if len(spinning) > 1:
                raise ModelError("modes: expected one driven revolute joint with a speed driver to sweep, "
                                 f"found {spinning}; name one with --joint")
            joint = spinning[0] if spinning else None
        elif joint not in scenario.joints or scenario.joints[joint].type is not JointType.REVOLUTE:
            raise ModelError(f"modes: --joint {joint!r} is not a revolute joint of the scenario; "
                             f"revolute joints: {[n for n, j in scenario.joints.items() if j.type is JointType.REVOLUTE]}")
        self.joint = joint
        skel = model.skeleton
        self._q = skel.neutral()
        self._v = np.zeros(skel.nv)
        self._iv = skel.joints[joint].idx_v if joint is not None else None
        self._iq = skel.joints[joint].idx_q if joint is not None else None
        for drv, iq, iv in model.drivers:
            q0, v0 = drv.steady()
            if drv.is_rate:
                if scenario.joints[drv.joint].type is JointType.REVOLUTE:
                    self._v[iv] = v0
            else:
                self._q[iq] = q0
        self.names = tuple(n for b in self.flex for n in b.names)
        self.n = model.n_f
        self.spinning = self._spinning_bodies()
        pairs = [(b.qf.start + i, b.qf.start + j) for b in self.spinning for i, j in b.shapes.pairs()]
        self._pairs = np.array(pairs, int).reshape(-1, 2)
        self._Jg = np.zeros((self.n, self.n))
        self._Jg[self._pairs[:, 1], self._pairs[:, 0]], self._Jg[self._pairs[:, 0], self._pairs[:, 1]] = 1.0, -1.0
        self.notes: set[str] = set()
        self._axes = self._spin_axes()
        self.transverse = any(np.linalg.norm(np.cross(a, [1.0, 0.0, 0.0])) > 1e-9 for a in self._axes if a is not None)
        self._clabels = self._coordinate_labels()
        self._poly = None
        self._average = False
        self._average = self._balanced()
        self._anisotropic = self._element_time_invariance()
        self._poly = self._polynomial()
        self._split = self._complex_split()
        self._state_poly = self._state_polynomials() if self._split is not None else None
        self._gyro = self._gyroscopic_block() if self._state_poly is not None else None

    def _spin_axes(self) -> list:
        """Per flexible body, the unit axis (body axes) its frame turns about per unit speed of the swept
        joint (None: no swept joint, or the joint does not turn the body)."""
        if self._iv is None:
            return [None] * len(self.flex)
        skel, pd = self.model.skeleton, self.data.pin
        v = np.zeros(skel.nv)
        v[self._iv] = 1.0
        skel.kinematics(pd, self._q, v, np.zeros(skel.nv))
        out = []
        for b in self.flex:
            w = skel.frame_motion(pd, b.frame)[0][3:]
            n = np.linalg.norm(w)
            out.append(w / n if n > 1e-12 else None)
        return out

    def coefficients(self, speed: float) -> list[np.ndarray]:
        """The linear-form coefficients c (16,) of each flexible body at steady spin ``speed`` (gravity
        where it is steady in the body's frame)."""
        if self._iv is None and speed != 0.0:
            raise ModelError("modes: the scenario has no driven spinning joint, so only speed 0 (the body at "
                             f"rest) can be analysed; got a speed of {speed:g} rad/s")
        skel, pd, g = self.model.skeleton, self.data.pin, self.model.gravity
        v = self._v.copy()
        if self._iv is not None:
            v[self._iv] = speed
        skel.kinematics(pd, self._q, v, np.zeros(skel.nv))
        out = []
        for b in self.flex:
            V, Ad = skel.frame_motion(pd, b.frame)
            gb = None
            if g is not None and np.any(g):
                A = skel.frame_rotation(pd, b.frame)
                w_world = A @ V[3:]
                if np.linalg.norm(np.cross(w_world, g)) <= 1e-9 * np.linalg.norm(g) * max(np.linalg.norm(w_world), 1.0):
                    gb = A.T @ g
                else:
                    self.notes.add(f"gravity left out for body {b.name!r}: it turns relative to the body's "
                                   "frame at this spin (not steady)")
            out.append(LinearFormBody.motion_coefficients(V, Ad, gb))
        return out

    def _assemble(self, coeffs) -> tuple[np.ndarray, ...]:
        n = self.n
        M, C, K, f0 = (np.zeros((n, n)), np.zeros((n, n)), np.zeros((n, n)), np.zeros(n))
        for b, c in zip(self.flex, coeffs):
            fb, Cb, Kb = b.dyn.linear_matrices(c)
            M[b.qf, b.qf], C[b.qf, b.qf], K[b.qf, b.qf], f0[b.qf] = b.dyn.m_ff, Cb, Kb, fb
        if self._average:
            M, C, K = (self._turn_average(X) for X in (M, C, K))
        return M, C, K, f0

    UNBALANCE_LIMIT = 1e-2
    """Largest relative departure of a spinning rotor's matrices from axisymmetry that is taken as its
    unbalance (and averaged out of the matrices, the forcing kept); beyond it the rotor is not axisymmetric."""

    AXISYMMETRY_ROUNDOFF = 1e-13
    """A departure at or below this (relative) is the round-off of assembling an axisymmetric rotor's matrices
    (at most 2e-16 on the shipped rotors): the matrices are used as they are. Above it, up to
    ``UNBALANCE_LIMIT``, they are averaged over the turn and the departure is reported in ``notes``."""

    def _turn_average(self, X: np.ndarray) -> np.ndarray:
        """The axisymmetric part of X: its average over the four quarter turns about the spin axis (each y/z
        pair turned, the other coordinates left)."""
        R = np.eye(self.n) + self._spin_generator() + self._spin_generator() @ self._spin_generator()
        out, Rk = X.copy(), np.eye(self.n)
        for _ in range(3):
            Rk = R @ Rk
            out += Rk @ X @ Rk.T
        return 0.25 * out

    def departure(self, X: np.ndarray) -> float:
        """The relative departure of X from axisymmetry about the spin axis: max |X − (its turn average)| /
        max |X| (0 for X = 0). The one measure behind averaging (``_balanced``) and refusing (``_axisymmetry``)."""
        scale = float(np.abs(X).max(initial=0.0))
        return float(np.abs(X - self._turn_average(X)).max()) / scale if scale > 0 else 0.0

    def _balanced(self) -> bool:
        """Whether to average the bodies' matrices over the turn, by their departure from axisymmetry
        (``departure`` of M, C and K at rest and at 100 rad/s, the largest; kept as ``axisymmetry_departure`` and
        the matrix it is in as ``_departure_in``): a rotor spinning about its x axis whose y/z pairs are
        axisymmetric but for a departure up to ``UNBALANCE_LIMIT`` has an unbalance, which classical rotordynamics
        keeps as forcing only. Averaged (and said so in ``notes``, with the departure) above
        ``AXISYMMETRY_ROUNDOFF``; beyond ``UNBALANCE_LIMIT`` the rotor is not axisymmetric (``_axisymmetry`` says
        so, naming the departure)."""
        self.axisymmetry_departure, self._departure_in = None, ""
        pairs = self._yz_pairs()
        if self._iv is None or self.transverse or not len(pairs) or set(self._bending()) - {int(i) for i in pairs.ravel()}:
            return False
        worst, where = 0.0, "mass"
        for w in (0.0, 100.0):
            M, C, K, _ = self._assemble(self.coefficients(w))
            for name, X in (("mass", M), ("damping", C), ("stiffness", K)):
                d = self.departure(X)
                if d > worst:
                    worst, where = d, name
        self.axisymmetry_departure, self._departure_in = worst, where
        if self.AXISYMMETRY_ROUNDOFF < worst <= self.UNBALANCE_LIMIT:
            self.notes.add(f"the rotor is not quite axisymmetric (its {where} matrix departs by {worst:.2g}, relative: "
                           "an unbalance): its modes are those of the balanced rotor, the unbalance is kept as forcing")
            return True
        return False

    # ------------------------------------------------------------------ force elements
    @property
    def speed_dependent_elements(self) -> bool:
        """Whether an element's linearisation changes with the state beyond the spin's own kinematics (a
        bearing table against speed, rotational or body-axes bushings)."""
        return any(not e.obj.linear_in_state for e in self.elements)

    def element_matrices(self, speed: float, angle: float = 0.0) -> tuple[np.ndarray, ...]:
        """(f0, C, K) of the force elements at steady spin ``speed``, the swept joint turned by ``angle``
        (``flexmb.dynamics.element_matrices`` about q_f = 0, q̇_f = 0; the elements' preload does not stiffen)."""
        n = self.n
        if not self.elements:
            return np.zeros(n), np.zeros((n, n)), np.zeros((n, n))
        from .dynamics import element_matrices
        skel, pd = self.model.skeleton, self.data.pin
        q, v = self._q.copy(), self._v.copy()
        if self._iv is not None:
            v[self._iv] = speed
            q[self._iq] += angle
        skel.kinematics(pd, q, v, np.zeros(skel.nv))
        skel.jacobians(pd)
        f0, C, K = element_matrices(self.model, self.data, 0.0, self._element_cache)
        cols = slice(self.model.nv_u, self.model.nu)
        return f0[cols], C[cols, cols], K[cols, cols]

    def _element_time_invariance(self) -> str:
        """'' if the force elements look the same to the spinning body frame at every angle of the spin (an
        axisymmetric bearing), else a description of what turns with it."""
        if not self.elements or self._iv is None:
            return ""
        w = 100.0
        _, C0, K0 = self.element_matrices(w, 0.0)
        _, C1, K1 = self.element_matrices(w, 0.5 * np.pi)
        for name, a, b in (("stiffness", K0, K1), ("damping", C0, C1)):
            if np.abs(a - b).max(initial=0.0) > 1e-9 * max(np.abs(a).max(initial=0.0), 1e-300):
                return (f"the force elements' {name} is not axisymmetric about the spin axis (anisotropic or "
                        "off-axis bearings): in the rotating body frame the equations are periodic in time")
        return ""

    def _polynomial(self):
        """(C, K, f0) as quadratics in the speed, [(X0, X1, X2)], or None. At steady spin the frame motion is
        linear in the speed and the coefficients c quadratic (ω ω products, ω × v, Pinocchio's velocity-product
        accelerations), and the matrices are linear in c: three evaluations (speeds 0 and ±1) give them
        exactly. Not with gravity (whether it is steady depends on the speed)."""
        g = self.model.gravity
        if self._iv is None or (g is not None and np.any(g)) or self.speed_dependent_elements:
            return None
        c0, cp, cm = (self.coefficients(w) for w in (0.0, 1.0, -1.0))
        # fit the coefficients (not the matrices: k_ff rides on c[0] = 1 only, so the speed terms carry no
        # cancellation against it), then map each through the linear form
        c1 = [0.5 * (a - b) for a, b in zip(cp, cm)]
        c2 = [0.5 * (a + b) - z for a, b, z in zip(cp, cm, c0)]
        X = [list(self._assemble(c)) for c in (c0, c1, c2)]
        # the elements: constant plus linear in the speed (the frame's ω̃ turning the points' deflection)
        e0, ep = self.element_matrices(0.0), self.element_matrices(1.0)
        for k, j in ((1, 1), (2, 2), (3, 0)):        # (C, K, f0) in X; (f0, C, K) from element_matrices
            X[0][k] = X[0][k] + e0[j]
            X[1][k] = X[1][k] + (ep[j] - e0[j])
        self._M = X[0][0]
        return [(X[0][k], X[1][k], X[2][k]) for k in (1, 2, 3)]

    def linear_model(self, speed: float) -> LinearModel:
        poly = self._poly
        if poly is not None:
            C, K, f0 = (x0 + speed * (x1 + speed * x2) for x0, x1, x2 in poly)
            return LinearModel(speed, self._M, C, K, f0, self.names)
        M, C, K, f0 = self._assemble(self.coefficients(speed))
        fe, Ce, Ke = self.element_matrices(speed)
        return LinearModel(speed, M, C + Ce, K + Ke, f0 + fe, self.names)

    # ------------------------------------------------------------------ whirl direction
    def _yz_pairs(self):
        """Index pairs (y, z coordinates of the same bending mode), per flexible body (from its shapes)."""
        return self._pairs

    def _bending(self):
        """Global indices of the bending coordinates."""
        from .shapes import CoordinateKind
        return {b.qf.start + i for b in self.spinning for i, c in enumerate(b.shapes.coordinates)
                if c.kind is CoordinateKind.BENDING}

    def _spinning_bodies(self) -> list:
        """The flexible bodies the swept joint turns (their frame's angular velocity at unit joint speed is not
        zero); the others (a housing, a bracket) already sit in the non-rotating frame: their coordinates are
        left alone by the turn to it. All flexible bodies when no joint is swept."""
        if self._iv is None:
            return list(self.flex)
        skel, pd = self.model.skeleton, self.data.pin
        v = np.zeros(skel.nv)
        v[self._iv] = 1.0
        skel.kinematics(pd, self._q.copy(), v, np.zeros(skel.nv))
        return [b for b in self.flex if np.linalg.norm(skel.frame_motion(pd, b.frame)[0][3:]) > 1e-9]

    def _axisymmetry(self, *, elements: bool = True) -> str:
        """'' if the linearised rotor is axisymmetric about its spin axis: every bending coordinate paired (y, z),
        the bodies' M, C and K within ``UNBALANCE_LIMIT`` of commuting with the 90° turn (X_zz = X_yy, X_zy = −X_yz,
        no coupling of the pairs with the unpaired coordinates, which the turn leaves alone; ``_balanced`` averages
        a smaller departure away) and, with ``elements``, the force elements axisymmetric too (``anisotropic``
        empty); else what fails, in one line."""
        pairs = self._yz_pairs()
        paired = {int(i) for i in pairs.ravel()}
        for i in sorted(self._bending() - paired):
            return ("the inertial frame needs an axisymmetric rotor: bending in both y and z "
                    f"(coordinate {self.names[i]!r} has no partner)")
        if not len(pairs):
            return ""                          # nothing bends: the turn leaves every coordinate alone
        d = self.axisymmetry_departure
        if d is None or d > self.UNBALANCE_LIMIT:
            found = (" from it" if d is None else f" by {d:.2g} (relative), more than the {self.UNBALANCE_LIMIT:g} "
                     "taken as an unbalance")
            return (f"the inertial frame needs an axisymmetric rotor; the {self._departure_in or 'mass'} matrix is not "
                    f"invariant under a 90 degree turn about the spin axis: it departs{found}")
        if elements and self.anisotropic:
            return self.anisotropic
        return ""

    def check_axisymmetric(self) -> None:
        """The inertial frame needs spin about the bodies' x axis and a rotor whose M, C, K commute with a
        90° turn about it (``_axisymmetry``, the bodies alone); force elements that are not axisymmetric
        (anisotropic bearings) must look the same from the non-rotating frame at every angle of the spin
        (``_fixed_frame_invariance``)."""
        if self._iv is None or self.transverse:
            raise ModelError("the inertial frame needs a rotor spinning about its own x axis (found "
                             + ("no spinning joint" if self._iv is None else
                                f"joint {self.joint!r} turning a body about a transverse axis") + ")")
        problem = self._axisymmetry(elements=not self.anisotropic)
        if not problem and self.anisotropic:
            problem = self._fixed_frame_invariance()
        if problem:
            raise ModelError(problem)

    def rotor_model(self, speed: float) -> LinearModel:
        """The bodies' part of ``linear_model`` (no force elements)."""
        M, C, K, f0 = self._assemble(self.coefficients(speed))
        return LinearModel(speed, M, C, K, f0, self.names)

    @property
    def anisotropic(self) -> str:
        """'' unless the force elements turn with the body frame (``_element_time_invariance``): then the
        body-frame equations are periodic and only the non-rotating formulation is time-invariant."""
        return self._anisotropic

    def _spin_generator(self) -> np.ndarray:
        """𝒥 (n, n): ξ = exp(Ω t 𝒥) q takes body-frame coordinates to non-rotating ones (each y/z pair turned
        forward by the spin angle; axial and torsion coordinates unchanged)."""
        return self._Jg

    def _to_fixed(self, M, C, K, speed):
        """(M, C_ξ, K_ξ) of ξ = exp(Ω t 𝒥) q: M q̈ + C q̇ + K q = f with q = exp(−Ωt𝒥) ξ becomes
        M ξ̈ + (C − 2Ω M𝒥) ξ̇ + (K − Ω C𝒥 + Ω² M𝒥²) ξ = exp(Ωt𝒥) f, time-invariant where M, C, K commute with
        the turn (the axisymmetric rotor) or are constant as seen from the non-rotating frame (the elements)."""
        Jg = self._spin_generator()
        return M, C - 2.0 * speed * M @ Jg, K - speed * C @ Jg + speed * speed * M @ Jg @ Jg

    def synchronous_matrices(self, speeds) -> tuple[np.ndarray, np.ndarray]:
        """(Z (n_s, n, n) complex, f0 (n_s, n)): the non-rotating frame's K_ξ − Ω²M + iΩC_ξ and the body-frame
        constant force at each speed Ω. Where the matrices are polynomials in the speed (``_polynomial``), Z is
        too (degree 3: Z = Σ Ω^k Z_k) and all speeds are formed at once; else speed by speed."""
        speeds = np.asarray(speeds, float)
        if self._poly is None:
            Z = np.empty((len(speeds), self.n, self.n), complex)
            f = np.empty((len(speeds), self.n))
            for i, w in enumerate(speeds):
                lm = self.fixed_frame_model(float(w))
                Z[i], f[i] = lm.K - w * w * lm.M + 1j * w * lm.C, lm.f0
            return Z, f
        (C0, C1, C2), (K0, K1, K2), (f0, f1, f2) = self._poly
        M, J = self._M, self._spin_generator()
        MJ = M @ J
        Zk = [K0.astype(complex), K1 - C0 @ J + 1j * C0, K2 - C1 @ J + MJ @ J - M + 1j * (C1 - 2.0 * MJ),
              -C2 @ J + 1j * C2]
        w = speeds[:, None, None]
        Z = Zk[0][None] + w * (Zk[1][None] + w * (Zk[2][None] + w * Zk[3][None]))
        v = speeds[:, None]
        return Z, f0[None] + v * (f1[None] + v * f2[None])

    def fixed_frame_model(self, speed: float) -> LinearModel:
        """The linear model in the non-rotating frame (coordinates ξ, the y/z pairs turned with the spin), at
        the moment the body frame and the non-rotating frame coincide."""
        lm = self.linear_model(speed)
        M, C, K = self._to_fixed(lm.M, lm.C, lm.K, speed)
        return LinearModel(speed, M, C, K, lm.f0, self.names)

    def _fixed_frame_invariance(self) -> str:
        """'' if the force elements' part of the non-rotating-frame model is the same at spin angles 0 and 90°."""
        w = 100.0
        Jg = self._spin_generator()
        out = []
        for angle in (0.0, 0.5 * np.pi):
            _, C, K = self.element_matrices(w, angle)
            R = np.eye(self.n) + np.sin(angle) * Jg + (1.0 - np.cos(angle)) * Jg @ Jg    # exp(angle 𝒥)
            out.append((R @ C @ R.T, R @ (K - w * C @ Jg) @ R.T))
        for name, a, b in (("damping", out[0][0], out[1][0]), ("stiffness", out[0][1], out[1][1])):
            if np.abs(a - b).max(initial=0.0) > 1e-9 * max(np.abs(a).max(initial=0.0), 1e-300):
                return (f"the force elements' {name} changes with the spin angle in the non-rotating frame too (a "
                        "bearing off the spin axis, or on a body that turns): no time-invariant frame")
        return ""

    def _coordinate_labels(self):
        """Per global coordinate: its kind ('lateral', 'axial', 'torsional') and, for bending under a
        transverse spin, its plane ('in-plane': the bending direction lies in the plane of rotation,
        'out-of-plane': along the spin axis)."""
        from .shapes import CoordinateKind
        kind_of = {CoordinateKind.BENDING: "lateral", CoordinateKind.AXIAL: "axial",
                   CoordinateKind.TORSION: "torsional"}
        kinds, planes = [], []
        for b, axis in zip(self.flex, self._axes):
            for c in b.shapes.coordinates:
                kinds.append(kind_of[c.kind])
                plane = ""
                if c.kind is CoordinateKind.BENDING and axis is not None and self.transverse:
                    d = np.eye(3)["xyz".index(c.direction)]
                    plane = "out-of-plane" if abs(d @ axis) > np.sqrt(0.5) else "in-plane"
                planes.append(plane)
        return np.array(kinds, object), np.array(planes, object)

    def labels(self, Q: np.ndarray, M: np.ndarray):
        """Kind and plane of each mode (columns of Q, coordinates' part) from where its kinetic-energy
        weight |Q_i| (M Q)_i lies: the label with the largest share."""
        share = np.abs(np.conj(Q) * (M @ Q))                      # (n, 2n)
        out = []
        for names in self._clabels:
            keys = sorted(set(names))
            sums = np.array([share[names == k].sum(0) for k in keys])
            out.append(np.array(keys, object)[np.argmax(sums, axis=0)])
        return out

    # ------------------------------------------------------------------ axisymmetric: complex whirl coordinate
    def _complex_split(self):
        """Index arrays (y, z, other) if the rotor spins about its x axis and is axisymmetric at rest and at
        a test speed (``_axisymmetry``), else None. Then ζ = q_y + i q_z obeys M_c ζ̈ + C_c ζ̇ + K_c ζ = 0 with
        X_c = X_yy − i X_yz."""
        pairs = self._yz_pairs()
        if self._iv is None or self.transverse or not len(pairs) or self._axisymmetry():
            return None
        iy, iz = pairs[:, 0], pairs[:, 1]
        other = np.array(sorted(set(range(self.n)) - {int(i) for i in pairs.ravel()}), int)
        self._ix = (np.ix_(iy, iy), np.ix_(iy, iz), np.ix_(other, other))
        return iy, iz, other

    def _whirl_block(self, X):
        """X_c = X_yy − i X_yz: the matrix of the complex whirl coordinate ζ = q_y + i q_z (``_complex_split``)."""
        ixyy, ixyz, _ = self._ix
        return X[ixyy] - 1j * X[ixyz]

    def _other_block(self, X):
        """X of the unpaired coordinates (axial, torsion)."""
        return X[self._ix[2]]

    def prefetch(self, speeds) -> None:
        """Solve the complex whirl eigenproblems of all ``speeds`` in one batched call (axisymmetric rotors with
        the speed polynomial), filling the per-speed cache that ``eigen`` reads."""
        split, blocks = self._split, self._state_poly
        if blocks is None:
            return
        w = np.asarray(speeds, float)
        todo = [x for x in dict.fromkeys(map(float, w)) if ("complex", x) not in self._solved]
        if not todo:
            return
        v = np.array(todo)[:, None, None]
        ev = [np.linalg.eigvals(A0[None] + v * (A1[None] + v * A2[None])) if A0.size
              else np.zeros((len(todo), 0), complex) for A0, A1, A2 in blocks[1:]]
        gyro = self._gyroscopic_eigvals(np.array(todo)) if self._gyro is not None else None
        A0, A1, A2 = blocks[0]
        ev.insert(0, gyro if gyro is not None else np.linalg.eigvals(A0[None] + v * (A1[None] + v * A2[None])))
        self._batch = (np.array(todo), ev[0], ev[1])
        self._batch_index = {x: k for k, x in enumerate(todo)}      # ``eigen`` reads a speed's row on demand

    def eigen_batch(self, speeds: np.ndarray):
        """``eigen``'s (s, σ, bending) of every speed at once, (n_speeds, 2 n) each (bending (1, 2 n)), from
        ``prefetch``'s batch (an axisymmetric rotor in its complex whirl coordinate), or None where the batch does
        not hold them all. The same operations as ``_complex_result``, per row."""
        if self._batch is None:
            return None
        _, sc, sa = self._batch
        try:
            idx = np.array([self._batch_index[x] for x in map(float, speeds)], int)
        except KeyError:
            return None
        sc, sa = sc[idx], sa[idx]
        big = np.maximum(1.0, np.abs(sc).max(axis=1, initial=0.0))[:, None]
        sig = np.sign(np.where(np.abs(sc.imag) > 1e-12 * big, sc.imag, 0.0))
        s = np.concatenate([sc, np.conj(sc), sa], axis=1)
        sigma = np.concatenate([sig, sig, np.zeros(sa.shape)], axis=1)
        bending = np.concatenate([np.ones(2 * sc.shape[1], bool), np.zeros(sa.shape[1], bool)])[None]
        return s, sigma, bending

    def rows(self, speeds: np.ndarray, frame: str):
        """``_row`` of every speed at once (``eigen_batch``), or None: (F, G, whirl, kinds, planes), each
        (n_speeds, m), padded with NaN / ''. The same operations as ``_row``, per row."""
        batch = self.eigen_batch(speeds)
        if batch is None:
            return None
        s, sigma, bending = batch
        n_c, n_a = int(bending.sum()) // 2, s.shape[1] - int(bending.sum())
        w = np.asarray(speeds, float)[:, None]
        keep = s.imag >= -1e-9 * np.maximum(1.0, np.abs(s).max(axis=1, initial=0.0))[:, None]
        f = np.abs(s.imag)
        direction = sigma
        if frame == "inertial":                                      # rows at a speed: the inertial whirl
            turning = w != 0.0
            direction = np.where(turning, np.where(bending, np.sign(sigma * f + w), 0.0), sigma)
            f = np.where(turning & bending, np.abs(sigma * f + w), f)
        f = np.where(keep, f, np.inf)                                # dropped modes sort last, then are cut
        real = np.where(keep, s.real, np.inf)
        order = np.lexsort((real, f), axis=-1)
        take = np.take_along_axis
        n_keep = keep.sum(axis=1)
        m = int(n_keep.max(initial=0))
        valid = np.arange(m)[None] < n_keep[:, None]
        F = np.where(valid, take(f, order, 1)[:, :m], np.nan)
        G = np.where(valid, take(real, order, 1)[:, :m], np.nan)
        d = take(direction, order, 1)[:, :m]
        whirl = np.where(valid & (d > 0), "forward", np.where(valid & (d < 0), "backward", "")).astype(object)
        kinds = np.array(["lateral"] * (2 * n_c) + ["axial"] * n_a, object)
        if n_a:
            k_other = set(self._clabels[0][self._split[2]])
            kinds[2 * n_c:] = "torsional" if k_other == {"torsional"} else "axial"
        K = np.where(valid, kinds[order][:, :m], "").astype(object)
        return F, G, whirl, K, np.full(F.shape, "", dtype=object)

    def _state_polynomials(self):
        """[(A0, A1, A2)] for the complex whirl block and the other coordinates' block: the first-order state
        matrix [[0, I], [−M⁻¹K, −M⁻¹C]] = A0 + Ω A1 + Ω² A2 where C and K are quadratics in the speed
        (``_polynomial``). None without the polynomial (gravity, speed tables)."""
        if self._poly is None:
            return None
        out = []
        for pick in (self._whirl_block, self._other_block):
            M = pick(self._M)
            n = len(M)
            (C0, C1, C2), (K0, K1, K2) = [[pick(X) for X in part] for part in self._poly[:2]]
            mats = []
            for k, (Ck, Kk) in enumerate(((C0, K0), (C1, K1), (C2, K2))):
                A = np.zeros((2 * n, 2 * n), dtype=np.result_type(M, Ck, Kk))
                if k == 0:
                    A[:n, n:] = np.eye(n)
                if n:
                    A[n:] = -np.linalg.solve(M, np.concatenate([Kk, Ck], axis=1))
                mats.append(A)
            out.append(tuple(mats))
        return out

    def _gyroscopic_block(self):
        """(M, C (3,), K (3,)) of the complex whirl block as quadratics in the speed if it is undamped and
        gyroscopic — M and the K_k Hermitian, the C_k skew-Hermitian (to 1e-12 of their size) — else None; then
        ``_gyroscopic_eigvals`` solves it as a Hermitian-definite eigenproblem."""
        if self._poly is None or self._split is None:
            return None
        pick = self._whirl_block
        M = pick(self._M)
        (C0, C1, C2), (K0, K1, K2) = [[pick(X) for X in part] for part in self._poly[:2]]
        if not len(M):
            return None
        scale = max(float(np.abs(X).max(initial=0.0)) for X in (M, K0, K1, K2, C0, C1, C2)) or 1.0

        def off(X, sign):
            return float(np.abs(X - sign * X.conj().T).max(initial=0.0))

        if max(off(M, 1), *(off(K, 1) for K in (K0, K1, K2)), *(off(C, -1) for C in (C0, C1, C2))) > 1e-12 * scale:
            return None
        return M, (C0, C1, C2), (K0, K1, K2)

    def _gyroscopic_eigvals(self, speeds: np.ndarray):
        """Body-frame eigenvalues s (n_speeds, 2 n) of the undamped gyroscopic whirl block at ``speeds``, or None
        where that form does not apply. In the non-rotating frame ξ = e^{iΩt} ζ the block reads
        M ξ̈ + C_ξ ξ̇ + K_ξ ξ = 0, C_ξ = C − 2iΩM (skew-Hermitian), K_ξ = K − iΩC − Ω²M (Hermitian, positive definite
        for a rotor held by its bearings); with ξ ∝ e^{iωt} and u = ωv, (K_ξ + iωC_ξ − ω²M) v = 0 is the Hermitian
        pencil diag(K_ξ, M) x = ω [[−iC_ξ, M], [M, 0]] x, whose eigenvalues μ = 1/ω are those of the Hermitian
        L⁻¹ B L⁻ᴴ (L the Cholesky factor of the definite diag(K_ξ, M)): ``eigvalsh`` in place of ``eigvals`` of the
        non-Hermitian state matrix. Back in the body frame s = i(ω − Ω). None (the general path then) if K_ξ is not
        positive definite at some speed (a rotor free to translate)."""
        M, (C0, C1, C2), (K0, K1, K2) = self._gyro
        v = np.asarray(speeds, float)[:, None, None]
        C = C0[None] + v * (C1[None] + v * C2[None])
        K = K0[None] + v * (K1[None] + v * K2[None])
        Ce = C - 2j * v * M[None]
        Ke = K - 1j * v * C - v * v * M[None]
        Ke = 0.5 * (Ke + Ke.conj().transpose(0, 2, 1))
        try:
            LK = np.linalg.cholesky(Ke)
            LM = np.linalg.cholesky(0.5 * (M + M.conj().T))
        except np.linalg.LinAlgError:
            return None
        n = len(M)
        Li = np.linalg.inv(LK)                                         # (n_s, n, n)
        H = 1j * Ce
        T11 = -Li @ H @ Li.conj().transpose(0, 2, 1)
        T12 = Li @ LM[None]
        B = np.zeros((len(v), 2 * n, 2 * n), complex)
        B[:, :n, :n] = 0.5 * (T11 + T11.conj().transpose(0, 2, 1))
        B[:, :n, n:] = T12
        B[:, n:, :n] = T12.conj().transpose(0, 2, 1)
        mu = np.linalg.eigvalsh(B)
        if not np.all(np.abs(mu) > 0):
            return None
        return 1j * (1.0 / mu - v[:, :, 0])

    @staticmethod
    def _first_order_eigvals(M, C, K):
        """Eigenvalues of [[0, I], [−M⁻¹K, −M⁻¹C]] (size 2n)."""
        n = len(M)
        if not n:
            return np.zeros(0, complex)
        A = np.zeros((2 * n, 2 * n), dtype=np.result_type(M, C, K))
        A[:n, n:] = np.eye(n)
        A[n:] = -np.linalg.solve(M, np.concatenate([K, C], axis=1))
        return np.linalg.eigvals(A)

    def _eigen_complex(self, speed, split, labels):
        """``eigen`` of an axisymmetric rotor from its complex whirl coordinate (half the size, no
        eigenvectors): an eigenvalue s of the complex system is a whirl ζ ∝ e^{st}, forward if Im s > 0; the
        real system's eigenvalues are s and s̄ (the copy with Im < 0 is what ``_row`` drops)."""
        iy, iz, other = split
        blocks = self._state_poly
        if blocks is not None:             # the state matrices as quadratics in the speed: adds, then eigvals
            g = self._gyroscopic_eigvals(np.array([float(speed)])) if self._gyro is not None else None
            sc, sa = (np.linalg.eigvals(A0 + speed * (A1 + speed * A2)) if A0.size else np.zeros(0, complex)
                      for A0, A1, A2 in (blocks[:1] if g is None else [(np.zeros((0, 0)),) * 3]) + blocks[1:])
            if g is not None:
                sc = g[0]
            return self._complex_result(sc, sa, other, labels)
        else:
            lm = self.linear_model(speed)
            comp = [lm.M, lm.C, lm.K]
            sc = self._first_order_eigvals(*map(self._whirl_block, comp))
            sa = self._first_order_eigvals(*map(self._other_block, comp)) if len(other) else np.zeros(0, complex)
        return self._complex_result(sc, sa, other, labels)

    def _complex_result(self, sc, sa, other, labels):
        """``eigen``'s tuple from the complex block's eigenvalues sc and the other coordinates' sa."""
        sig = np.sign(np.where(np.abs(sc.imag) > 1e-12 * max(1.0, float(np.abs(sc).max(initial=0.0))), sc.imag, 0.0))
        s = np.concatenate([sc, np.conj(sc), sa])
        sigma = np.concatenate([sig, sig, np.zeros(len(sa))])
        bending = np.concatenate([np.ones(2 * len(sc), bool), np.zeros(len(sa), bool)])
        if not labels:
            return s, sigma, bending
        kinds = np.array(["lateral"] * (2 * len(sc)) + ["axial"] * len(sa), object)
        if len(sa):                       # the other coordinates' kind (axial, or torsional where all are)
            k_other = set(self._clabels[0][other])
            kinds[2 * len(sc):] = "torsional" if k_other == {"torsional"} else "axial"
        return s, sigma, bending, kinds, np.full(len(s), "", dtype=object)

    def eigen_fixed(self, speed: float, *, labels: bool = False):
        """``eigen`` of the non-rotating-frame model (anisotropic bearings): eigenvalues, the whirl sense of
        each mode in that frame from its eigenvector (+1 with the spin), bending or not, and its labels."""
        return self._eigen_vectors(("fixed", float(speed)), self.fixed_frame_model, speed, labels)

    def _eigen_vectors(self, key, model, speed, labels):
        """Eigenvalues with eigenvectors of ``model(speed)``'s first-order system, cached under ``key``, with the
        whirl sense from the eigenvectors (and the labels if asked)."""
        hit = self._solved.get(key)
        if hit is None:
            lm = model(speed)
            s, X = np.linalg.eig(lm.state_matrix())
            hit = self._remember(key, (s, X, lm.M, *self._whirl_sense(s, X[:self.n])))
        s, X, M, sigma, bending = hit
        if labels:
            return (s, sigma, bending, *self.labels(X[:self.n], M))
        return s, sigma, bending

    SOLVED_KEPT = 2048
    """Eigen-solutions kept per Linearizer (by speed): the Campbell rows and the critical-speed search share them."""

    def _remember(self, key, value):
        if len(self._solved) >= self.SOLVED_KEPT:
            self._solved.pop(next(iter(self._solved)))
        self._solved[key] = value
        return value

    def _whirl_sense(self, s, Q):
        """(σ, bending) of modes with eigenvectors Q (coordinates' part): σ = +1 where ζ = q_y + i q_z turns
        forward (with the spin), −1 backward, 0 for modes without bending content."""
        pairs = self._yz_pairs() if not self.transverse else np.zeros((0, 2), int)
        sigma = np.zeros(len(s))
        if not len(pairs):
            return sigma, np.zeros(len(s), bool)
        Y, Zc = Q[pairs[:, 0]], Q[pairs[:, 1]]
        bend = (np.abs(Y) ** 2 + np.abs(Zc) ** 2).sum(0)
        tot = (np.abs(Q) ** 2).sum(0)
        # ζ = q_y + i q_z ∝ e^{+iΩt} (forward) gives Im(conj(Y) Z) < 0 for s = +iΩ
        w = np.imag(np.conj(Y) * Zc).sum(0) / np.maximum(bend, 1e-300)
        sgn = np.sign(s.imag)
        sigma = np.where(bend > 0.5 * tot, -np.sign(w) * np.where(sgn == 0, 1.0, sgn), 0.0)
        sigma = np.where(np.abs(w) < 1e-6, 0.0, sigma)
        return sigma, bend > 0.5 * tot

    def eigen(self, speed: float, *, labels: bool = False, structured: bool = True):
        """Eigenvalues s (2n,), the whirl sense σ (+1 forward, −1 backward, 0 none) in the body frame,
        and whether each mode is mostly bending (2n,) bool; with ``labels`` also the modes' kinds and
        planes (``labels``). An axisymmetric rotor (``_complex_split``) is solved in its complex whirl
        coordinate unless ``structured`` is False (the general path, eigenvectors for the whirl sense)."""
        split = self._split if structured else None
        if split is not None:                   # labels are cheap here: solved once with them, for both uses
            key = ("complex", float(speed))
            hit = self._solved.get(key)
            if hit is None:
                k = self._batch_index.get(float(speed))
                hit = self._remember(key, self._eigen_complex(speed, split, True) if k is None else
                                     self._complex_result(self._batch[1][k], self._batch[2][k], split[2], True))
            return hit if labels else hit[:3]
        return self._eigen_vectors(("general", float(speed)), self.linear_model, speed, labels)


def modes(scenario: Scenario, speeds=None, frame: str | None = None, *, joint: str | None = None,
          label: str = "") -> Campbell:
    """Campbell data of a scenario: frequencies (rad/s) and growth rates (1/s) at each speed.

    speeds: rad/s array, or a spec string ('0:25000:51 rpm', '0, 2250 rpm'); default: the
    scenario's ``modes.speeds``. frame: 'body' or 'inertial' (default: the scenario's ``modes.frame``,
    else 'body').
    """
    from .units import speeds_to_si
    if frame is None:
        frame = scenario.modes.frame if scenario.modes else "body"
    if frame not in FRAMES:
        raise ModelError(f"frame: expected one of {', '.join(FRAMES)}, got {frame!r}")
    joint = joint or (scenario.modes.joint if scenario.modes else None)
    lin = Linearizer(scenario, joint=joint)
    if speeds is None and (scenario.modes is None or scenario.modes.speeds is None):
        if lin._iv is not None:
            raise ModelError("modes: no speeds given (use --speeds or the scenario's modes.speeds)")
        speeds = np.zeros(1)                            # nothing spins: the frequencies at rest
    elif speeds is None:
        speeds = np.asarray(scenario.modes.speeds, float)
    elif isinstance(speeds, (str, list, tuple)) and not (isinstance(speeds, (list, tuple))
                                                          and all(isinstance(x, (int, float)) for x in speeds)):
        speeds = speeds_to_si(speeds)
    speeds = np.atleast_1d(np.asarray(speeds, float))
    if frame == "inertial":
        lin.check_axisymmetric()
    elif lin.anisotropic:
        raise ModelError(f"modes: {lin.anisotropic}; use frame: inertial (--frame inertial), the non-rotating "
                         "formulation, where they are time-invariant")
    if lin._iv is None and np.any(speeds != 0.0):
        raise ModelError("modes: the scenario has no driven spinning joint, so only speed 0 (the body at rest) "
                         f"can be analysed; got speeds up to {float(np.abs(speeds).max()):g} rad/s")
    eps = 1e-9 * max(float(np.abs(speeds).max()), 1.0)
    lin.prefetch(np.concatenate([speeds, [eps]]))
    batch = None if frame == "inertial" and lin.anisotropic else lin.rows(np.concatenate([speeds, [eps]]), frame)
    if batch is not None:                       # every speed at once (axisymmetric rotor, complex whirl block)
        m = int((~np.isnan(batch[0][:-1])).sum(axis=1).max(initial=0))
        F, G, Wh, kinds, planes = (X[:-1, :m] for X in batch)
        if lin._iv is not None and not lin.transverse:
            Wh[speeds == 0.0] = batch[2][-1, :m]  # y/z pairs are degenerate at rest: whirl senses from a tiny speed
        return _campbell(lin, frame, speeds, F, G, Wh, kinds, planes, label)
    rows = []
    for w in speeds:
        row = _row(lin, float(w), frame)
        if w == 0.0 and lin._iv is not None and not lin.transverse:
            # y/z pairs are degenerate at rest: whirl senses from a tiny speed
            notes = set(lin.notes)
            row = row[:2] + (_row(lin, eps, frame)[2],) + row[3:]
            lin.notes = notes
        rows.append(row)
    m = max(len(r[0]) for r in rows)
    cols = [np.full((len(speeds), m), np.nan), np.full((len(speeds), m), np.nan)]
    cols += [np.full((len(speeds), m), "", dtype=object) for _ in range(3)]
    for i, row in enumerate(rows):
        for X, r in zip(cols, row):
            X[i, :len(r)] = r
    return _campbell(lin, frame, speeds, *cols, label)


def _campbell(lin, frame, speeds, F, G, Wh, kinds, planes, label) -> Campbell:
    camp = Campbell(frame, speeds, F, G, Wh, joint=lin.joint or "", label=label, kinds=kinds, planes=planes,
                    transverse=lin.transverse, notes=sorted(lin.notes),
                    axisymmetry_departure=lin.axisymmetry_departure)
    camp.critical_speeds = critical_speeds(lin, speeds) if lin._yz_pairs().size and not lin.transverse else []
    return camp


def _row(lin: Linearizer, w: float, frame: str):
    """Frequencies, growth rates, whirl labels, kinds and planes at speed w, sorted by frequency then
    growth."""
    fixed = frame == "inertial" and bool(lin.anisotropic)
    s, sigma, bending, kinds, planes = (lin.eigen_fixed if fixed else lin.eigen)(w, labels=True)
    keep = s.imag >= -1e-9 * max(1.0, np.abs(s).max())
    s, sigma, bending, kinds, planes = s[keep], sigma[keep], bending[keep], kinds[keep], planes[keep]
    f = np.abs(s.imag)
    direction = sigma
    if frame == "inertial" and w != 0.0 and not fixed:
        direction = np.where(bending, np.sign(sigma * f + w), 0.0)
        f = np.where(bending, np.abs(sigma * f + w), f)
    order = np.lexsort((s.real, f))
    labels = np.where(direction[order] > 0, "forward", np.where(direction[order] < 0, "backward", ""))
    return f[order], s.real[order], labels, kinds[order], planes[order]


def critical_speeds(lin: Linearizer, speeds: np.ndarray) -> list[float]:
    """Speeds (rad/s) where the 1x line crosses a forward-whirl branch in the inertial frame,
    by sign changes of (k-th forward frequency − speed) on the grid refined by bisection."""
    try:
        lin.check_axisymmetric()
    except ModelError:
        return []

    fixed = bool(lin.anisotropic)

    def forward(w):
        if fixed:                  # every bending branch; the backward ones are dropped at the crossing
            s, sigma, bending = lin.eigen_fixed(float(w))
            keep = (s.imag >= 0) & bending
            return np.sort(np.abs(s.imag[keep]))
        s, sigma, bending = lin.eigen(float(w))
        keep = (s.imag >= 0) & bending
        f = np.abs(sigma[keep] * np.abs(s.imag[keep]) + w)
        fw = np.sign(sigma[keep] * np.abs(s.imag[keep]) + w) > 0
        return np.sort(f[fw])

    out = []
    if len(speeds) < 2:
        return out
    speeds = np.where(speeds == 0.0, 1e-9 * max(float(np.abs(speeds).max()), 1.0), speeds)
    batch = None if fixed else lin.eigen_batch(speeds)
    if batch is None:
        grid = [forward(w) - w for w in speeds]
    else:                                  # ``forward`` of every grid speed at once
        s, sigma, bending = batch
        a, w = np.abs(s.imag), speeds[:, None]
        f = np.where((s.imag >= 0) & bending & (np.sign(sigma * a + w) > 0), np.abs(sigma * a + w), np.inf)
        f.sort(axis=1)
        count = np.isfinite(f).sum(axis=1)
        grid = [f[i, :count[i]] - speeds[i] for i in range(len(speeds))]
    k_max = min(len(g) for g in grid)
    for k in range(k_max):
        for i in range(len(speeds) - 1):
            a, b = grid[i][k], grid[i + 1][k]
            if a == 0:
                out.append(float(speeds[i]))
            elif a * b < 0:
                lo, hi = float(speeds[i]), float(speeds[i + 1])
                out.append(_root(lambda w: _branch(forward(w), k) - w, lo, hi, a))
    if fixed:                      # anisotropic bearings: a split pair gives two critical speeds, unless backward
        kept = []
        for c in out:
            s, sigma, bending = lin.eigen_fixed(c)
            i = int(np.argmin(np.where((s.imag >= 0) & bending, np.abs(np.abs(s.imag) - c), np.inf)))
            if sigma[i] >= 0:
                kept.append(c)
        out = kept
    return sorted(set(round(c, 9) for c in out))


def _branch(f, k):
    """The k-th value of f, or NaN where there are fewer."""
    return f[k] if len(f) > k else np.nan


def _root(g, lo, hi, g_lo):
    """A root of g in [lo, hi] (g(lo) = g_lo and g(hi) of opposite signs) to 1e-10 relative: Brent's method
    (a few evaluations), bisection if g turns NaN inside (a branch that ends)."""
    from scipy.optimize import brentq
    try:
        return float(brentq(lambda w: float(g(w)) if np.isfinite(g(w)) else _nan(), lo, hi,
                            xtol=1e-10 * max(hi, 1.0), rtol=1e-12))
    except (ValueError, FloatingPointError):
        pass
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        gm = g(mid)
        if not np.isfinite(gm):
            break
        if gm * g_lo > 0:
            lo, g_lo = mid, gm
        else:
            hi = mid
        if hi - lo < 1e-10 * max(hi, 1.0):
            break
    return 0.5 * (lo + hi)


def _nan():
    raise FloatingPointError("branch ends")


def rpm(w):
    return np.asarray(w) * 60.0 / TWO_PI


# ---------------------------------------------------------------------------------------- unbalance response
@dataclass
class UnbalanceResponse:
    """Steady response to what turns with the rotor (the disks' unbalance, any load fixed in the body frame),
    which the non-rotating frame sees at the spin frequency: at each speed Ω and body point P the displacement
    in the world is u_P(t) = Re(U_P e^{iΩt}), U_P (3,) complex (m); amplitude |U_P| and phase arg U_P per world
    axis (the phase of a component that lags the spin's reference angle is negative)."""
    speeds: np.ndarray                      # (n_s,) rad/s
    points: dict                            # name -> (n_s, 3) complex, world axes
    joint: str = ""
    notes: list = field(default_factory=list)

    def to_json(self) -> dict:
        return {"speeds_rad_s": [float(w) for w in self.speeds], "joint": self.joint, "notes": list(self.notes),
                "points": {k: {"amplitude_m": np.abs(U).tolist(), "phase_rad": np.angle(U).tolist()}
                           for k, U in self.points.items()}}


def unbalance_response(scenario: Scenario, speeds=None, points=None, *, joint: str | None = None) -> UnbalanceResponse:
    """The unbalance response (``UnbalanceResponse``) of a scenario at its ``outputs.points`` (or ``points``:
    name -> (body, at)) over ``speeds`` (rad/s or a spec string; default the scenario's ``modes.speeds``).

    In the non-rotating formulation (``Linearizer.fixed_frame_model``), a force f constant in the body frame
    (the linear form's constant term: the centrifugal force of the unbalance, Ω² times the disks' offset
    masses) reads exp(Ωt𝒥) f: on each y/z pair F_y = f_y + i f_z, F_z = f_z − i f_y at e^{iΩt}; then
    (K_ξ − Ω² M + iΩ C_ξ) Ξ = F and U_P = A S_P Ξ (S_P at P, A the body frame's axes when the frames coincide;
    exact for points on the spin axis). Loads along the axis or in torsion are static, not synchronous: left out.
    Valid wherever the inertial frame is (``check_axisymmetric``), anisotropic bearings included."""
    from .units import speeds_to_si
    joint = joint or (scenario.modes.joint if scenario.modes else None)
    lin = Linearizer(scenario, joint=joint)
    lin.check_axisymmetric()
    if speeds is None:
        if scenario.modes is None or scenario.modes.speeds is None:
            raise ModelError("unbalance response: no speeds given (use --speeds or the scenario's modes.speeds)")
        speeds = np.asarray(scenario.modes.speeds, float)
    elif isinstance(speeds, str):
        speeds = speeds_to_si(speeds)
    speeds = np.atleast_1d(np.asarray(speeds, float))
    if points is None:
        points = {k: (p.body, p.at) for k, p in scenario.outputs.points.items()}
    if not points:
        raise ModelError("unbalance response: no body points to report (give outputs.points, e.g. "
                         "{disk: {body: rotor, at: [0.5 m, 0, 0]}})")
    skel, pd = lin.model.skeleton, lin.data.pin
    skel.kinematics(pd, lin._q, np.zeros(skel.nv), np.zeros(skel.nv))
    bodies = {b.name: b for b in lin.flex}
    maps = {}
    for name, (body, at) in points.items():
        b = bodies.get(body)
        if b is None:
            raise ModelError(f"unbalance response: point {name!r} is on {body!r}, which is not a flexible body "
                             f"(flexible bodies: {', '.join(bodies)})")
        A = skel.frame_rotation(pd, b.frame)
        P = np.zeros((3, lin.n))
        P[:, b.qf] = A @ b.shapes.evaluate(np.asarray(at, float)[None, :])[0]
        maps[name] = P
    pairs = lin._yz_pairs()
    iy, iz = pairs[:, 0], pairs[:, 1]
    Z, f = lin.synchronous_matrices(speeds)
    F = np.zeros((len(speeds), lin.n), complex)
    F[:, iy] = f[:, iy] + 1j * f[:, iz]
    F[:, iz] = f[:, iz] - 1j * f[:, iy]
    Xi = np.linalg.solve(Z, F[..., None])[..., 0]                    # all speeds at once
    out = {k: Xi @ P.T for k, P in maps.items()}
    return UnbalanceResponse(speeds, out, lin.joint or "", sorted(lin.notes))
