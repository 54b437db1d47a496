"""The classical gyroscopic beam (seed paper eq. 5), discretised on the same shape functions.

Eq. (5): ρA ü₂ + EI u₂'''' − ρI ü₂'' − 2ρIΩ u̇₃'' = F',  ρA ü₃ + EI u₃'''' − ρI ü₃'' + 2ρIΩ u̇₂'' = 0,
a Rayleigh beam with the gyroscopic moment of a section spinning at Ω about the beam axis x, written
for displacements u₂, u₃ in the *non-rotating* frame (Newton-Euler with constant Ω; the Euler-Bernoulli
limit drops the ρI terms). Galerkin on the modes φ_k (y and z alike), with M_φ = ρA∫φφ, M_r = ρI∫φ'φ',
K = EI∫φ''φ'' and ζ = Y + iZ the complex amplitudes in the non-rotating frame:

    (M_φ + M_r) ζ̈ − 2iΩ M_r ζ̇ + K ζ = F,      whirl speeds w: (M_φ + M_r) w² − 2Ω M_r w − K = 0.

flexmb reports elastic coordinates in the body (rotating) frame, so the model is used in the body frame,
ζ_inertial = e^{iθ} ζ_body with θ̇ = Ω, θ̈ = α:

    m_R ζ̈ + 2iΩ M_φ ζ̇ + [K − Ω² (M_φ − M_r) + iα m_R] ζ = F_body,    m_R = M_φ + M_r

(the α term comes from the frame change only; eq. 5 itself assumes a constant Ω). Multiplication by i
is the real matrix J(X) = [[0, −X], [X, 0]] on the (y, z) blocks. Axial modes are a plain bar.
Translational accelerations of the frame enter as the d'Alembert load −S̄ᵀ Aᵀ(R̈ − g) (a load F' in
eq. 5). The model requires the body frame to rotate about its own x axis only.

Damping (same definitions as the FFR body): external β acts on the inertial deflection rate,
−β(m_R ζ̇ + iΩ M_φ ζ) in the body frame; internal γ on the strain rate, −γ K ζ̇.
"""
from __future__ import annotations

import numpy as np

from ..errors import ModelError
from ..numerics.quadrature import line_rule
from ..description.spec import RotaryInertia
from .ffr import FFRInvariants, LinearFormBody, damping_coefficients


class ClassicalBeam(LinearFormBody):
    """Classical gyroscopic Rayleigh (or Euler-Bernoulli) beam on a ``BeamShapeSet``'s modes.

    Only a prescribed reference motion suits it (eq. 5 holds for a section spinning at a given Ω about
    the beam axis): ``free_motion`` is False and the engine refuses it on an undriven joint."""

    formulation = "classical"
    free_motion = False
    free_motion_reason = ("the classical formulation (eq. 5) holds for a prescribed spin about the "
                          "body's own axis")

    def __init__(self, shapes, *, damping=None):
        modes = shapes.modes
        if modes.bending and set(shapes.directions) != {"y", "z"}:
            raise ModelError("the classical formulation couples y and z bending: it needs "
                             "bending_directions [y, z]")
        geo, mat = shapes.geometry, shapes.material
        props = shapes.section_properties()
        if not geo.section.round:
            raise ModelError("the classical formulation (eq. 5) is for an axisymmetric shaft: expected a circle "
                             f"or annulus section, got a {geo.section.kind}")
        rhoA, rhoI = mat.density * props.area, mat.density * props.second_moment
        rayleigh = shapes.rotary_inertia is not RotaryInertia.NONE
        x, w = line_rule(geo.length, shapes.max_wavenumber)
        n = shapes.n_f
        self.n_f = n
        na, nb = len(shapes.axial_modes), len(shapes.bending_modes)
        K = shapes.stiffness()
        Mt = np.zeros((n, n))            # translational mass (ρA)
        Mr = np.zeros((n, n))            # rotary inertia (ρI)
        Sbar = np.zeros((3, n))
        if na:
            psi = np.stack([m.psi(x) for m in shapes.axial_modes], axis=1)
            Mt[:na, :na] = rhoA * (psi * w[:, None]).T @ psi
            Sbar[0, :na] = rhoA * w @ psi
        if nb:
            phi = np.stack([m.phi(x) for m in shapes.bending_modes], axis=1)
            dphi = np.stack([m.dphi(x) for m in shapes.bending_modes], axis=1)
            Mp = rhoA * (phi * w[:, None]).T @ phi
            Mq = rhoI * (dphi * w[:, None]).T @ dphi if rayleigh else np.zeros((nb, nb))
            y, z = slice(na, na + nb), slice(na + nb, na + 2 * nb)
            for s in (y, z):
                Mt[s, s], Mr[s, s] = Mp, Mq
            Sbar[1, y] = Sbar[2, z] = rhoA * w @ phi
        self.m_ff = Mt + Mr
        self.k_ff = K
        self.M_phi, self.M_r = Mt, Mr
        # invariants of the same body for the damping definitions (first frequency of k_ff, m_ff)
        inv = FFRInvariants(rhoA * geo.length, np.zeros(3), np.zeros((3, 3)), Sbar, np.zeros((3, 3, n)),
                            np.zeros((3, 3, n, n)), self.m_ff, K)
        self.inv = inv
        self.beta, self.gamma = damping_coefficients(damping, inv) if n else (0.0, 0.0)
        self.D = self.gamma * K + self.beta * self.m_ff

        def J(X):
            out = np.zeros((n, n))
            if nb:
                y, z = slice(na, na + nb), slice(na + nb, na + 2 * nb)
                out[y, z] = -X[y, y]
                out[z, y] = X[z, z]
            return out

        Z = np.zeros((16, n, 1 + 2 * n))
        Q, V = slice(1, 1 + n), slice(1 + n, 1 + 2 * n)
        Z[0, :, Q] = -K
        Z[0, :, V] = -self.D
        for i in range(3):
            Z[1 + i, :, 0] = -Sbar[i]
        Z[4, :, Q] = -J(self.m_ff)                     # iα m_R ζ (frame change)
        Z[13, :, V] = -J(Mt)                           # 2iΩ M_φ ζ̇   (c[13] = 2Ω)
        Z[13, :, Q] = -0.5 * self.beta * J(Mt)         # external damping, β iΩ M_φ ζ
        soft = np.zeros((n, n))
        if nb:
            soft[na:, na:] = (Mt - Mr)[na:, na:]
        Z[8, :, Q] = Z[9, :, Q] = -0.5 * soft          # −Ω²(M_φ − M_r) ζ  (c[8] = c[9] = −Ω²)
        self._finish_linear_form(Z)

    def check_frame_motion(self, c: np.ndarray) -> None:
        """The classical model holds for rotation about the body x axis only."""
        if abs(c[14]) + abs(c[15]) + abs(c[5]) + abs(c[6]) > 1e-9 * (abs(c[13]) + abs(c[4]) + 1.0):
            raise ModelError("the classical formulation needs the body frame to rotate about its x axis "
                             f"only; got angular velocity ({c[13] / 2:.6g}, {c[14] / 2:.6g}, {c[15] / 2:.6g}) rad/s")

