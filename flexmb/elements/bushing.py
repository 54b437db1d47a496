"""``bushing``: a linear elastic-viscous connection of two body points (a bearing, a mount).

Translation: the deflection Δ of point 1 from point 2 and its rate,
  axes: world  -> Δ = p1 − p2,            Δ̇ = v1 − v2;
  axes: body2  -> Δ = A2ᵀ (p1 − p2),      Δ̇ = A2ᵀ (v1 − v2 − ω2 × (p1 − p2))   (point 2's axes),
give F = −K Δ − C Δ̇ (3 x 3 K and C, full or diagonal: cross-coupled bearing coefficients allowed).
Point 1 receives A F (A = I or A2), point 2 −A F and, in body2 axes, the torque (A F) × (p1 − p2) that
the turning of its axes implies (so that the pair conserves angular momentum).
Rotation (optional ``rotational_stiffness`` / ``rotational_damping``, for small relative rotations only:
mounts, couplings, not a bearing that lets a rotor spin): φ = log(A2ᵀ A1) (zero when the two points'
axes coincide), φ̇ = J_log ω_rel with ω_rel = A1ᵀ (ω1 − ω2); the torque −K_r φ − C_r φ̇ acts through
A1 J_logᵀ on body 1 and its opposite on body 2.
Stored energy: ½ Δᵀ K_s Δ (+ ½ φᵀ K_rs φ), K_s the symmetric part of K; the skew part (circulatory,
cross-coupled stiffness) does work −Δ̇ᵀ K_a Δ; dissipation Δ̇ᵀ C_s Δ̇ (+ φ̇ᵀ C_rs φ̇).

Speed-dependent coefficients (a bearing whose oil film stiffens with speed): ``table: {speeds: [...], kyy:
[...], kyz: [...], cyy: [...], ...}`` gives entries of K and C against the relative spin rate of the two points
about point 1's x axis, Ω = (ω1 − ω2)·(A1 e_x), linearly interpolated (held at the end values outside the
table); entries not in the table are ``stiffness``/``damping``'s (or zero). With a table the stiffness stores
no energy: its power −Δ̇ᵀ K(Ω) Δ is counted as work.
"""
from __future__ import annotations

import numpy as np

from ..description import schema as S
from ..numerics.rotations import cross, jlog3, log3
from ..description.units import Kind
from .base import ZERO3, FORCES, ForceElement


def _sym_skew(K):
    Ks = 0.5 * (K + K.T)
    return Ks, K - Ks


@FORCES.register("bushing")
class Bushing(ForceElement):
    FIELDS = {"body1": S.body(world=True), "at1": S.point("body1"),
              "body2": S.body(world=True), "at2": S.point("body2"),
              "stiffness": S.matrix(Kind.STIFFNESS),
              "damping": S.matrix(Kind.DAMPING),
              "table": S.speed_table(),
              "axes": S.choice(("world", "body2"), default="world"),
              "rotational_stiffness": S.matrix(Kind.ROTATIONAL_STIFFNESS),
              "rotational_damping": S.matrix(Kind.ROTATIONAL_DAMPING)}
    POINTS = (("body1", "at1"), ("body2", "at2"))

    @classmethod
    def check(cls, values):
        if values.get("stiffness") is None and values.get("table") is None:
            return [("", "expected stiffness (3 values or a 3 x 3 matrix) or a speed table, got neither")]
        table = values.get("table")
        if table is None or values.get("allow_negative"):
            return []
        # the coefficients at each tabulated speed (entries not in the table: stiffness/damping's); between
        # two speeds they are convex combinations of these, so PSD here is PSD at every speed
        out = []
        for letter, key, base in (("k", "stiffness", values.get("stiffness")), ("c", "damping", values.get("damping"))):
            mask = np.array([[f"{letter}{a}{b}" in table["given"] for b in "xyz"] for a in "xyz"])
            if not mask.any():
                continue
            B = np.zeros((3, 3)) if base is None else np.asarray(base, float)
            for i, w in enumerate(table["speeds"]):
                ev = S.indefinite(np.where(mask, table["K" if letter == "k" else "C"][i], B))
                if ev is not None:
                    out.append(("table", f"expected {key} coefficients whose symmetric part is positive "
                                         f"semidefinite at every speed, got eigenvalues {np.array2string(ev, precision=4)} "
                                         f"at {w:.6g} rad/s (allow_negative: true for a deliberately destabilising "
                                         f"element)"))
                    break
        return out

    def __init__(self, name, params, source=""):
        super().__init__(name, params, source)
        p = self.params
        z = np.zeros((3, 3))
        self.K = z if p.get("stiffness") is None else np.asarray(p["stiffness"], float)
        self.C = z if p.get("damping") is None else np.asarray(p["damping"], float)
        self.table = p.get("table")
        if self.table is not None:
            given = self.table["given"]
            self._mask_k = np.array([[f"k{a}{b}" in given for b in "xyz"] for a in "xyz"])
            self._mask_c = np.array([[f"c{a}{b}" in given for b in "xyz"] for a in "xyz"])
        self.Kr = None if p.get("rotational_stiffness") is None else np.asarray(p["rotational_stiffness"], float)
        self.Cr = None if p.get("rotational_damping") is None else np.asarray(p["rotational_damping"], float)
        self.body_axes = p.get("axes", "world") == "body2"
        self.Ks, self.Ka = _sym_skew(self.K)
        self.Cs = 0.5 * (self.C + self.C.T)
        self.rotational = self.Kr is not None or self.Cr is not None
        self.linear_in_state = self.table is None and not self.body_axes_of(p) and not self.rotational
        if self.rotational:
            self.Kr = z if self.Kr is None else self.Kr
            self.Cr = z if self.Cr is None else self.Cr
            self.Krs, self.Kra = _sym_skew(self.Kr)
            self.Crs = 0.5 * (self.Cr + self.Cr.T)

    @staticmethod
    def body_axes_of(p) -> bool:
        return p.get("axes", "world") == "body2"

    def spin_rate(self, X) -> float:
        """Ω (rad/s): the relative spin of the two points about point 1's x axis."""
        return float((X[0].w - X[1].w) @ X[0].A[:, 0])

    def coefficients(self, X) -> tuple[np.ndarray, np.ndarray]:
        """(K, C) (3 x 3) in the bushing's axes at the points' state (the table at their relative spin rate)."""
        if self.table is None:
            return self.K, self.C
        sp = self.table["speeds"]
        w = min(max(self.spin_rate(X), sp[0]), sp[-1])
        i = int(np.clip(np.searchsorted(sp, w) - 1, 0, len(sp) - 2))
        f = (w - sp[i]) / (sp[i + 1] - sp[i])
        Kt = (1 - f) * self.table["K"][i] + f * self.table["K"][i + 1]
        Ct = (1 - f) * self.table["C"][i] + f * self.table["C"][i + 1]
        return np.where(self._mask_k, Kt, self.K), np.where(self._mask_c, Ct, self.C)

    def _deflection(self, X):
        d = X[0].p - X[1].p
        dv = X[0].v - X[1].v
        if self.body_axes:
            A2 = X[1].A
            return d, A2.T @ d, A2.T @ (dv - cross(X[1].w, d)), A2
        return d, d, dv, None

    def _rotation(self, X):
        R = X[1].A.T @ X[0].A
        phi = log3(R)
        J = jlog3(R, phi)
        return phi, J @ (X[0].A.T @ (X[0].w - X[1].w)), J

    def wrenches(self, t, X):
        d, D, Dd, A2 = self._deflection(X)
        K, C = self.coefficients(X)
        F = -(K @ D) - C @ Dd
        if A2 is not None:
            Fw = A2 @ F
            out = [[Fw, ZERO3], [-Fw, cross(Fw, d)]]
        else:
            out = [[F, ZERO3], [-F, ZERO3]]
        if self.rotational:
            phi, phid, J = self._rotation(X)
            tau = X[0].A @ (J.T @ (-(self.Kr @ phi) - self.Cr @ phid))
            out[0][1] = out[0][1] + tau
            out[1][1] = out[1][1] - tau
        return [tuple(w) for w in out]

    def potential(self, X):
        _, D, _, _ = self._deflection(X)
        V = 0.0 if self.table is not None else 0.5 * D @ self.Ks @ D
        if self.rotational:
            phi = log3(X[1].A.T @ X[0].A)
            V += 0.5 * phi @ self.Krs @ phi
        return float(V)

    def powers(self, t, X, q=0.0, v=0.0):
        _, D, Dd, _ = self._deflection(X)
        if self.table is not None:
            K, C = self.coefficients(X)
            work = -(Dd @ K @ D)
            diss = Dd @ (0.5 * (C + C.T)) @ Dd
        else:
            work = -(Dd @ self.Ka @ D)
            diss = Dd @ self.Cs @ Dd
        if self.rotational:
            phi, phid, _ = self._rotation(X)
            work -= phid @ self.Kra @ phi
            diss += phid @ self.Crs @ phid
        return float(work), float(diss)
