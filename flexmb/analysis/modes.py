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

from ..bodies.ffr import LinearFormBody
from ..drivers.base import TWO_PI
from ..model.dynamics import make_data
from ..errors import ModelError
from ..model.prepare import prepare
from ..description.spec import FRAMES, JointType, Scenario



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
    crosses a whirl branch the unbalance can excite (inertial frame; ``find_critical_speeds``), ``critical``
    the same as ``CriticalSpeed``s (damping ratio, log decrement, whirl ellipse, too damped to matter or not).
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
    critical: list = field(default_factory=list)  # ``CriticalSpeed`` of each of critical_speeds: damping, whirl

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
                    "notes": list(self.notes), "axisymmetry_departure": self.axisymmetry_departure,
                    "critical_speeds": [c.to_json() for c in self.critical]})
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
        (``flexmb.model.dynamics.element_matrices`` about q_f = 0, q̇_f = 0; the elements' preload does not stiffen)."""
        n = self.n
        if not self.elements:
            return np.zeros(n), np.zeros((n, n)), np.zeros((n, n))
        from ..model.dynamics import element_matrices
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
        from ..shapes import CoordinateKind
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
        from ..shapes import CoordinateKind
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


def _speeds(spec) -> np.ndarray:
    """Speeds (rad/s, 1-D) from what ``modes`` and ``unbalance_response`` take: numbers (rad/s, an array or a list),
    or a spec string ('0:25000:51 rpm', '0, 2250 rpm') or a list of quantities ([0, '2250 rpm']); bad specs are
    ``ModelError`` in one line."""
    from ..description.units import speeds_to_si
    if isinstance(spec, (str, list, tuple)) and not (isinstance(spec, (list, tuple))
                                                      and all(isinstance(x, (int, float)) for x in spec)):
        try:
            spec = speeds_to_si(list(spec) if isinstance(spec, tuple) else spec)
        except ValueError as exc:
            raise ModelError(f"speeds: {exc}") from None
    return np.atleast_1d(np.asarray(spec, float))


def modes(scenario: Scenario, speeds=None, frame: str | None = None, *, joint: str | None = None,
          label: str = "") -> Campbell:
    """Campbell data of a scenario: frequencies (rad/s) and growth rates (1/s) at each speed.

    speeds: rad/s array, or a spec string ('0:25000:51 rpm', '0, 2250 rpm'); default: the
    scenario's ``modes.speeds``. frame: 'body' or 'inertial' (default: the scenario's ``modes.frame``,
    else 'body').
    """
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
    speeds = _speeds(speeds)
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
    if lin._yz_pairs().size and not lin.transverse:
        camp.critical, notes = find_critical_speeds(lin, speeds)
        camp.critical_speeds = [c.speed for c in camp.critical]
        camp.notes = camp.notes + notes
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


# ---------------------------------------------------------------------------------------- critical speeds
EXCITABLE_FORWARD_PART = 0.01
"""A 1x crossing is a critical speed when the unbalance can excite the mode: the forward circular part of its
whirl, R_f / (R_f + R_b), at least this. The unbalance is a forward circular force (it turns with the rotor), which
a mode takes through its forward part: a backward whirl of an axisymmetric rotor has none (0 to round-off) and is
never excited; on anisotropic supports every whirl is an ellipse with both parts, a nearly linear one about half
and half, and 1 % of forward part already gives a visible peak in a lightly damped unbalance response."""

NEARLY_LINEAR = 0.1
"""A whirl whose ellipse has a minor/major axis ratio below this is nearly linear (a line rather than a turn:
its direction, forward or backward, is then a small difference of two nearly equal parts)."""

TOO_DAMPED = 0.2
"""Damping ratio above which a critical speed is too damped to matter: API 684's amplification factor
AF ≈ 1/(2ζ) below 2.5 (API 617/684 call such a mode critically damped and ask no separation margin from it);
the response passes such a speed with at most 2.5 times the static deflection of its unbalance."""

MAC_MATCH = 0.8
"""Smallest modal assurance criterion |aᴴb|² with which a mode at one speed continues a branch at the next (the
modes' unit state vectors [x; λx/|λ|]); below it the speed step is halved (``MAX_HALVING`` times at most)."""

MAX_HALVING = 6

NEAR_STEPS = 2.0
"""A grid step is followed mode by mode (eigenvectors, MAC) where the count of modes above the 1x line changes or a
mode is within this many steps of the line at either end: a branch crossing the line within the step is that close
at its ends, Im λ − Ω changing at most twice as fast as the speed (a backward whirl falls no faster than the speed
rises, dω/dΩ ≥ −1; a forward one climbs at most J_p/J_d ≤ 2 times as fast)."""


@dataclass(frozen=True)
class CriticalSpeed:
    """A critical speed: where the 1x line crosses a whirl branch the unbalance can excite (inertial frame),
    with the mode's eigenvalue λ = growth_rate + i·speed there.

    speed (rad/s); growth_rate Re λ (1/s); damping_ratio ζ = −Re λ / |λ|; log_decrement δ = −2π Re λ / Im λ;
    direction 'forward' or 'backward' (the sense of the whirl ellipse: R_f > R_b or not, the forward and backward
    circular radii of the whirl, summed in quadrature over the mode's y/z pairs); ellipticity the ellipse's
    minor/major axis ratio |R_f − R_b| / (R_f + R_b) (1 circular, 0 a line); forward_part R_f / (R_f + R_b);
    nearly_linear ellipticity < ``NEARLY_LINEAR``; too_damped ζ > ``TOO_DAMPED`` (amplification factor below 2.5)."""
    speed: float
    growth_rate: float
    damping_ratio: float
    log_decrement: float
    direction: str
    ellipticity: float
    forward_part: float

    @property
    def amplification_factor(self) -> float:
        """API 684's AF ≈ 1/(2ζ) (inf for an undamped or unstable mode)."""
        return 1.0 / (2.0 * self.damping_ratio) if self.damping_ratio > 0 else float("inf")

    @property
    def nearly_linear(self) -> bool:
        return self.ellipticity < NEARLY_LINEAR

    @property
    def too_damped(self) -> bool:
        return self.damping_ratio > TOO_DAMPED

    @property
    def label(self) -> str:
        """'forward', 'backward', 'forward, nearly linear', ... and ', too damped to matter'."""
        return (self.direction + (", nearly linear" if self.nearly_linear else "")
                + (", too damped to matter" if self.too_damped else ""))

    def to_json(self) -> dict:
        af = self.amplification_factor
        return {"speed_rad_s": self.speed, "speed_rpm": self.speed * 60.0 / TWO_PI, "growth_rate_1_s": self.growth_rate,
                "damping_ratio": self.damping_ratio, "log_decrement": self.log_decrement,
                "amplification_factor": af if np.isfinite(af) else None, "direction": self.direction,
                "ellipticity": self.ellipticity, "forward_part": self.forward_part,
                "nearly_linear": self.nearly_linear, "too_damped": self.too_damped}


class _Modes:
    """The whirling modes at one speed (inertial frame): eigenvalues lam (m,) and, formed for the modes asked, their
    eigenvectors' coordinate part x (``vectors(idx) -> (n, len(idx))``), the unit state vectors [x; λx/|λ|] the MAC
    compares (``states``) and the forward and backward whirl radii (``radii``): in a complex whirl coordinate (``pairs``
    None: x per pair is ζ = q_y + i q_z, a circular whirl, R_f = |x| where Im λ > 0, R_b = |x| where Im λ < 0) or from
    the y/z pairs (iy, iz) of real coordinates (per pair R_f = |Y + iZ| / 2, R_b = |Y − iZ| / 2 for y = Re(Y e^{iωt}),
    z = Re(Z e^{iωt}), summed in quadrature over the pairs: R_f > R_b exactly where ``_whirl_sense`` says forward,
    R_f² − R_b² = −Σ Im(conj(Y) Z))."""

    def __init__(self, speed: float, lam: np.ndarray, vectors, pairs=None):
        self.speed, self.lam = float(speed), lam
        self.g = lam.imag - self.speed               # Im λ − Ω: zero on the 1x line
        self._vectors, self._pairs, self._x = vectors, pairs, {}

    def near(self, h: float) -> np.ndarray:
        """Indices of the modes within h (rad/s) of the 1x line."""
        return np.flatnonzero(np.abs(self.g) <= h)

    def x(self, idx) -> np.ndarray:
        todo = [int(k) for k in idx if int(k) not in self._x]
        if todo:
            for k, col in zip(todo, self._vectors(np.array(todo, int)).T):
                self._x[k] = col
        return np.stack([self._x[int(k)] for k in idx], axis=1)

    def states(self, idx) -> np.ndarray:
        """[x; (λ/|λ|) x] per mode, of unit length (the velocity's phase tells a mode with eigenvalue λ from one with
        the same shape and another λ, e.g. ±iω of a whirl pair at rest)."""
        x, lam = self.x(idx), self.lam[np.asarray(idx, int)]
        a = np.abs(lam)
        ph = np.where(a > 0, lam / np.where(a > 0, a, 1.0), 0.0)
        V = np.concatenate([x, x * ph[None, :]], axis=0)
        n = np.linalg.norm(V, axis=0)
        return V / np.where(n > 0, n, 1.0)

    def radii(self, k: int) -> tuple[float, float]:
        """(R_f, R_b) of mode k."""
        x = self.x([k])[:, 0]
        if self._pairs is None:
            r = float(np.linalg.norm(x))
            return (r, 0.0) if self.lam[k].imag > 0 else (0.0, r)
        iy, iz = self._pairs
        return 0.5 * float(np.linalg.norm(x[iy] + 1j * x[iz])), 0.5 * float(np.linalg.norm(x[iy] - 1j * x[iz]))


def _mac(A: np.ndarray, B: np.ndarray) -> np.ndarray:
    """|aᴴb|² of the unit columns of A and B."""
    return np.abs(A.conj().T @ B) ** 2


def _inverse_iteration(A: np.ndarray, lams: np.ndarray) -> np.ndarray:
    """Eigenvectors (columns) of A for its eigenvalues lams: two steps of inverse iteration each, shifted 1e-10 (relative)
    off the eigenvalue (LU of A − σI once per eigenvalue; the error of the vector is the shift over the gap to the next
    eigenvalue)."""
    import scipy.linalg
    n = len(A)
    rng = np.random.default_rng(20260)
    b = rng.standard_normal(n) + 1j * rng.standard_normal(n)
    out = np.empty((n, len(lams)), complex)
    eye = np.eye(n)
    for k, lam in enumerate(lams):
        sigma = lam + 1e-10 * (abs(lam) + 1.0) * (1.0 + 1.0j)
        lu = scipy.linalg.lu_factor(A - sigma * eye, check_finite=False)
        y = b
        for _ in range(2):
            y = scipy.linalg.lu_solve(lu, y, check_finite=False)
            y = y / np.linalg.norm(y)
        out[:, k] = y
    return out


def _complex_state(lin, w: float) -> np.ndarray:
    """The first-order state matrix of the complex whirl block (``_complex_split``) at speed w (body frame)."""
    blocks = lin._state_poly
    if blocks is not None:
        A0, A1, A2 = blocks[0]
        return A0 + w * (A1 + w * A2)
    lm = lin.linear_model(float(w))
    M, C, K = (lin._whirl_block(Y) for Y in (lm.M, lm.C, lm.K))
    n = len(M)
    A = np.zeros((2 * n, 2 * n), complex)
    A[:n, n:] = np.eye(n)
    A[n:] = -np.linalg.solve(M, np.concatenate([K, C], axis=1))
    return A


def _modes_complex(lin, w: float) -> _Modes:
    """``_Modes`` of an axisymmetric rotor from its complex whirl block: ζ = q_y + i q_z ∝ e^{st}, in the non-rotating
    frame λ = s + iΩ, a circular whirl, forward where Im λ > 0. The eigenvalues from ``prefetch``'s batch where it holds
    the speed, else eigvals; eigenvectors only for the modes asked (inverse iteration)."""
    w = float(w)
    k = lin._batch_index.get(w) if lin._batch is not None else None
    A = None
    if k is not None:
        sc = lin._batch[1][k]
    else:
        A = _complex_state(lin, w)
        sc = np.linalg.eigvals(A)
    state = {"A": A}

    def vectors(idx):
        if state["A"] is None:
            state["A"] = _complex_state(lin, w)
        return _inverse_iteration(state["A"], sc[idx])[:len(sc) // 2]

    return _Modes(w, sc + 1j * w, vectors)


def _modes_fixed(lin, w: float) -> _Modes:
    """``_Modes`` of the non-rotating-frame model (anisotropic bearings): the oscillating bending modes (Im λ > 0, one of
    each conjugate pair; real eigenvalues do not whirl) with the eigenvectors of ``eigen_fixed`` (cached)."""
    w = float(w)
    lin.eigen_fixed(w)
    s, X, _, _, bending = lin._solved[("fixed", w)]
    keep = (s.imag > 0) & bending
    x = X[:lin.n, keep]
    pairs = lin._yz_pairs()
    return _Modes(w, s[keep], lambda idx: x[:, idx], (pairs[:, 0], pairs[:, 1]))


def _grid_summary(lin, grid: np.ndarray, at) -> tuple[np.ndarray, np.ndarray]:
    """Per grid speed: the number of modes above the 1x line and the smallest |Im λ − Ω| (rad/s), from ``prefetch``'s
    batch at once where it holds every speed (an axisymmetric rotor), else speed by speed (``at``)."""
    batch = lin._batch
    if not lin.anisotropic and batch is not None and all(float(w) in lin._batch_index for w in grid):
        G = batch[1][[lin._batch_index[float(w)] for w in grid]].imag    # Im λ − Ω = Im s (body frame)
        return (G > 0).sum(axis=1), np.abs(G).min(axis=1, initial=np.inf)
    above, nearest = np.empty(len(grid), int), np.empty(len(grid))
    for k, w in enumerate(grid):
        g = at(w).g
        above[k], nearest[k] = int((g > 0).sum()), np.abs(g).min(initial=np.inf)
    return above, nearest


def _critical(m: _Modes, k: int) -> CriticalSpeed:
    lam = m.lam[k]
    rf, rb = m.radii(k)
    tot = rf + rb if rf + rb > 0 else 1.0
    return CriticalSpeed(speed=m.speed, growth_rate=float(lam.real),
                         damping_ratio=float(-lam.real / abs(lam)) if abs(lam) > 0 else 0.0,
                         log_decrement=float(-TWO_PI * lam.real / lam.imag),
                         direction="forward" if rf >= rb else "backward", ellipticity=abs(rf - rb) / tot,
                         forward_part=rf / tot)


def find_critical_speeds(lin: Linearizer, speeds: np.ndarray) -> tuple[list[CriticalSpeed], list[str]]:
    """The critical speeds (``CriticalSpeed``, by speed) within the speed range of ``speeds`` and notes on what was
    left out. Along the grid of the (positive) speeds each whirl branch is followed by eigenvector continuity: over a
    step the modes near the 1x line at one end (within ``NEAR_STEPS`` steps) are assigned to those at the other by the
    largest MAC (``MAC_MATCH`` at least, the step halved up to ``MAX_HALVING`` times where it is not reached), never by
    their sorted order, which shifts wherever a real (overdamped) pair turns complex. Only steps where the count of
    modes above the line changes or a mode is that near it are followed. Where a branch's Im λ − Ω changes sign the
    crossing is refined on that branch (false position, the mode followed by MAC; bisection on the count above the
    line where shapes cannot be followed) to 1e-10 of the speed and checked against the eigenvalues there
    (|Im λ − Ω| ≤ 1e-8 Ω); it is a critical speed if the unbalance can excite the mode (``EXCITABLE_FORWARD_PART``).
    Each gets its damping ratio, log decrement and whirl ellipse; ``too_damped`` ones (ζ > ``TOO_DAMPED``) are listed
    and flagged."""
    notes: list[str] = []
    try:
        lin.check_axisymmetric()
    except ModelError as exc:
        return [], [f"critical speeds not searched: {exc}"]
    make = _modes_fixed if lin.anisotropic else _modes_complex
    grid = np.unique(np.asarray(speeds, float))
    if np.any(grid < 0):
        notes.append("critical speeds searched over the positive speeds only")
    grid = grid[grid >= 0]
    if len(grid) < 2:
        return [], notes
    cache: dict[float, _Modes] = {}

    def at(w: float) -> _Modes:
        w = float(w)
        if w not in cache:
            cache[w] = make(lin, w)
        return cache[w]

    candidates = []

    def interval(a: _Modes, b: _Modes, depth: int):
        from scipy.optimize import linear_sum_assignment
        h = NEAR_STEPS * (b.speed - a.speed)
        ia, ib = a.near(h), b.near(h)
        changed = int((a.g > 0).sum()) != int((b.g > 0).sum())
        if not len(ia) or not len(ib):
            if changed:                # a branch steeper than NEAR_STEPS allows: found by its count
                candidates.append(_bisect_count(at, a, b))
            return
        mac = _mac(a.states(ia), b.states(ib))
        rows, cols = linear_sum_assignment(-mac)
        poor = any(mac[r, c] < MAC_MATCH for r, c in zip(rows, cols))
        if poor and depth < MAX_HALVING:
            mid = at(0.5 * (a.speed + b.speed))
            interval(a, mid, depth + 1)
            interval(mid, b, depth + 1)
            return
        unfollowed, crossed = False, 0
        for r, c in zip(rows, cols):
            i, j = int(ia[r]), int(ib[c])
            ga, gb = a.g[i], b.g[j]
            if ga == 0.0 and a.lam.imag[i] > 0:
                candidates.append((a, i))
            elif ga * gb < 0:
                crossed += 1
                if mac[r, c] < MAC_MATCH:
                    unfollowed = True
                else:
                    candidates.append(_refine(at, a, i, b, j))
        if unfollowed or (changed and not crossed):     # shapes too fast to follow (near a pair turning complex)
            candidates.append(_bisect_count(at, a, b))

    # the steps followed mode by mode: where the count of modes above the 1x line changes (each crossing changes it
    # by one; real pairs turning complex do so at Im λ = 0, below the line) or a mode is within NEAR_STEPS steps of
    # the line at either end (a crossing within the step, or two opposite ones)
    above, nearest = _grid_summary(lin, grid, at)
    h = NEAR_STEPS * np.diff(grid)
    for k in np.flatnonzero((above[:-1] != above[1:]) | (nearest[:-1] <= h) | (nearest[1:] <= h)):
        interval(at(grid[k]), at(grid[k + 1]), 0)
    found, weak, lost = [], [], []
    for cand in candidates:
        if cand[0] is None:
            lost.append(cand[2])
            continue
        m, k = cand[:2]
        if abs(m.g[k]) > 1e-8 * max(m.speed, 1.0) or m.lam.imag[k] <= 0:
            lost.append(m.speed)
            continue
        c = _critical(m, k)
        if c.forward_part < EXCITABLE_FORWARD_PART:
            weak.append(c.speed)
            continue
        if not any(abs(c.speed - d.speed) <= 1e-9 * max(c.speed, 1.0) and abs(c.growth_rate - d.growth_rate)
                   <= 1e-9 * max(abs(c.growth_rate), c.speed) for d in found):
            found.append(c)
    if weak:
        notes.append(f"{len(weak)} crossing(s) of the 1x line by a backward whirl the unbalance cannot excite (forward "
                     f"part below {EXCITABLE_FORWARD_PART:g}) not listed as critical: at "
                     + ", ".join(f"{w:.2f}" for w in sorted(weak)) + " rad/s")
    if lost:
        notes.append("a whirl branch crossing the 1x line could not be followed through its speed step (its mode "
                     "changes too fast; refine the speed grid) near " + ", ".join(f"{w:.2f}" for w in sorted(lost))
                     + " rad/s")
    return sorted(found, key=lambda c: c.speed), notes


def _refine(at, a: _Modes, i: int, b: _Modes, j: int):
    """(modes at the crossing, index of the mode there) of the branch through mode i at speed a and mode j at b
    (Im λ − Ω of opposite signs): false position with the Illinois correction, the mode at each new speed the one near
    the line with the largest MAC to the bracket's ends; (None, None, speed) if it cannot be followed."""
    lo, hi, klo, khi = a, b, i, j
    glo, ghi = float(a.g[i]), float(b.g[j])          # the values false position uses (halved by Illinois)
    side = 0
    for _ in range(200):
        if hi.speed - lo.speed <= 1e-10 * max(hi.speed, 1.0):
            break
        w = hi.speed - ghi * (hi.speed - lo.speed) / (ghi - glo)
        if not lo.speed < w < hi.speed:
            w = 0.5 * (lo.speed + hi.speed)
        m = at(w)
        idx = m.near(NEAR_STEPS * (hi.speed - lo.speed))
        if not len(idx):
            if not len(m.lam):
                return None, None, w
            idx = np.array([int(np.argmin(np.abs(m.g)))])
        V = m.states(idx)
        mac_lo, mac_hi = _mac(lo.states([klo]), V)[0], _mac(hi.states([khi]), V)[0]
        best = int(np.argmax(mac_lo + mac_hi))
        if max(mac_lo[best], mac_hi[best]) < MAC_MATCH:
            return None, None, w
        k = int(idx[best])
        g = float(m.g[k])
        if g == 0.0:
            return m, k
        if (g < 0) == (float(lo.g[klo]) < 0):
            lo, klo, glo = m, k, g
            if side == -1:
                ghi *= 0.5
            side = -1
        else:
            hi, khi, ghi = m, k, g
            if side == 1:
                glo *= 0.5
            side = 1
    return (lo, klo) if abs(lo.g[klo]) <= abs(hi.g[khi]) else (hi, khi)


def _bisect_count(at, a: _Modes, b: _Modes):
    """(modes, index) of a crossing in [a, b] found without following shapes: bisection on the number of modes above
    the 1x line, which a crossing changes by one, to 1e-10 of the speed, the crossing mode there the one nearest the
    line; (None, None, speed) if the number is the same at both ends (the crossings there cancel in the count)."""
    def above(m):
        return int((m.g > 0).sum())

    lo, hi = a, b
    n_lo = above(lo)
    if n_lo == above(hi):
        return None, None, 0.5 * (a.speed + b.speed)
    while hi.speed - lo.speed > 1e-10 * max(hi.speed, 1.0):
        mid = at(0.5 * (lo.speed + hi.speed))
        if above(mid) == n_lo:
            lo = mid
        else:
            hi = mid
    m = lo if np.min(np.abs(lo.g), initial=np.inf) <= np.min(np.abs(hi.g), initial=np.inf) else hi
    return (m, int(np.argmin(np.abs(m.g)))) if len(m.lam) else (None, None, m.speed)


def critical_speeds(lin: Linearizer, speeds: np.ndarray) -> list[float]:
    """The speeds (rad/s) of ``find_critical_speeds``."""
    return [c.speed for c in find_critical_speeds(lin, speeds)[0]]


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
    name -> (body, at)) over ``speeds`` (rad/s, or a spec as ``modes`` takes it: '0:4500:46 rpm', '0, 2250 rpm',
    [0, '2250 rpm']; default the scenario's ``modes.speeds``).

    In the non-rotating formulation (``Linearizer.fixed_frame_model``), a force f constant in the body frame
    (the linear form's constant term: the centrifugal force of the unbalance, Ω² times the disks' offset
    masses) reads exp(Ωt𝒥) f: on each y/z pair F_y = f_y + i f_z, F_z = f_z − i f_y at e^{iΩt}; then
    (K_ξ − Ω² M + iΩ C_ξ) Ξ = F and U_P = A S_P Ξ (S_P at P, A the body frame's axes when the frames coincide;
    exact for points on the spin axis). Loads along the axis or in torsion are static, not synchronous: left out.
    Valid wherever the inertial frame is (``check_axisymmetric``), anisotropic bearings included."""
    joint = joint or (scenario.modes.joint if scenario.modes else None)
    lin = Linearizer(scenario, joint=joint)
    lin.check_axisymmetric()
    if speeds is None:
        if scenario.modes is None or scenario.modes.speeds is None:
            raise ModelError("unbalance response: no speeds given (use --speeds or the scenario's modes.speeds)")
        speeds = np.asarray(scenario.modes.speeds, float)
    speeds = _speeds(speeds)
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
