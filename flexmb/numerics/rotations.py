"""Rotations in one place: skew matrices, cheap 3-vector cross products, unit quaternions
(Pinocchio's order x, y, z, w) and the SO(3) exponential and logarithm with the Jacobian of the
logarithm. Pure numpy; every other module takes its rotation algebra from here.

Conventions: a rotation matrix A maps body components to world components (r = R + A ū); a
quaternion q = (x, y, z, w) with w the scalar part represents A(q) = (w² − v·v) I + 2 v vᵀ + 2 w ṽ.
For a rotation A with body-axis angular velocity ω̄ (Ȧ = A ω̃̄), the quaternion rate is
q̇ = ½ q ⊗ (ω̄, 0):  v̇ = ½ (w ω̄ + v × ω̄),  ẇ = −½ v·ω̄.
log3 / exp3 are the rotation vector maps (Rodrigues); ``jlog3(A)`` is the matrix J with
d(log3 A)/dt = J ω̄ for Ȧ = A ω̃̄ (the inverse of the right Jacobian of SO(3)).
"""
from __future__ import annotations

import math

import numpy as np

I3 = np.eye(3)


def cross(a, b) -> np.ndarray:
    """a × b for 3-vectors (np.cross costs ~10 µs on 3-vectors; this ~1 µs)."""
    a0, a1, a2 = a[0], a[1], a[2]
    b0, b1, b2 = b[0], b[1], b[2]
    return np.array([a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0])


def skew(a) -> np.ndarray:
    """ã (3, 3) with ã b = a × b."""
    return np.array([[0.0, -a[2], a[1]], [a[2], 0.0, -a[0]], [-a[1], a[0], 0.0]])


def unskew(S) -> np.ndarray:
    """The vector a of the skew-symmetric part of S: ½ (S − Sᵀ) = ã."""
    return 0.5 * np.array([S[2, 1] - S[1, 2], S[0, 2] - S[2, 0], S[1, 0] - S[0, 1]])


def quat_to_matrix(q) -> np.ndarray:
    """Rotation matrix (3, 3) of a unit quaternion (x, y, z, w)."""
    x, y, z, w = (float(v) for v in q)
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
        [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
        [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
    ])


def matrix_to_quat(A) -> np.ndarray:
    """Unit quaternion (x, y, z, w), w >= 0, of a rotation matrix (Shepperd's method: the largest
    of the four squared components is taken first, so no digit is lost)."""
    A = np.asarray(A, float)
    tr = A[0, 0] + A[1, 1] + A[2, 2]
    if tr > 0:
        s = 2.0 * math.sqrt(tr + 1.0)
        q = np.array([(A[2, 1] - A[1, 2]) / s, (A[0, 2] - A[2, 0]) / s, (A[1, 0] - A[0, 1]) / s, 0.25 * s])
    else:
        i = int(np.argmax(np.diag(A)))
        j, k = (i + 1) % 3, (i + 2) % 3
        s = 2.0 * math.sqrt(max(1.0 + A[i, i] - A[j, j] - A[k, k], 0.0))
        q = np.zeros(4)
        q[i] = 0.25 * s
        q[j] = (A[j, i] + A[i, j]) / s
        q[k] = (A[k, i] + A[i, k]) / s
        q[3] = (A[k, j] - A[j, k]) / s
    q /= np.linalg.norm(q)
    return -q if q[3] < 0 else q


def matrices_to_quats(As) -> np.ndarray:
    """(n, 4) unit quaternions (x, y, z, w) of rotation matrices (n, 3, 3), sign-continuous from one
    to the next (q and −q are the same rotation; an animation must not flip between them)."""
    As = np.asarray(As, float).reshape(-1, 3, 3)
    out = np.array([matrix_to_quat(A) for A in As]).reshape(-1, 4)
    for k in range(1, len(out)):
        if out[k] @ out[k - 1] < 0:
            out[k] = -out[k]
    return out


def quat_rate(q, omega_body) -> np.ndarray:
    """q̇ (4,) of the quaternion (x, y, z, w) for the body-axis angular velocity ω̄ (3,)."""
    x, y, z, w = q[0], q[1], q[2], q[3]
    ox, oy, oz = omega_body[0], omega_body[1], omega_body[2]
    return np.array([0.5 * (w * ox + y * oz - z * oy),
                     0.5 * (w * oy + z * ox - x * oz),
                     0.5 * (w * oz + x * oy - y * ox),
                     -0.5 * (x * ox + y * oy + z * oz)])


def quat_multiply(p, q) -> np.ndarray:
    """Hamilton product p ⊗ q of quaternions (x, y, z, w)."""
    pv, pw = np.asarray(p[:3], float), float(p[3])
    qv, qw = np.asarray(q[:3], float), float(q[3])
    v = pw * qv + qw * pv + np.cross(pv, qv)
    return np.array([v[0], v[1], v[2], pw * qw - pv @ qv])


def exp3(phi) -> np.ndarray:
    """Rotation matrix of the rotation vector phi (3,) (Rodrigues' formula)."""
    phi = np.asarray(phi, float)
    th = math.sqrt(float(phi @ phi))
    K = skew(phi)
    if th < 1e-8:
        return I3 + K + 0.5 * (K @ K)
    return I3 + (math.sin(th) / th) * K + ((1.0 - math.cos(th)) / th ** 2) * (K @ K)


def exp_quat(phi) -> np.ndarray:
    """Unit quaternion (x, y, z, w) of the rotation vector phi (3,)."""
    phi = np.asarray(phi, float)
    th = math.sqrt(float(phi @ phi))
    s = 0.5 - th * th / 48.0 if th < 1e-6 else math.sin(0.5 * th) / th
    return np.array([s * phi[0], s * phi[1], s * phi[2], math.cos(0.5 * th)])


def log3(A) -> np.ndarray:
    """Rotation vector phi (3,), |phi| <= pi, of a rotation matrix."""
    A = np.asarray(A, float)
    c = max(-1.0, min(1.0, 0.5 * (A[0, 0] + A[1, 1] + A[2, 2] - 1.0)))
    th = math.acos(c)
    v = unskew(A)
    if th < 1e-6:
        return v * (1.0 + th * th / 6.0)
    if math.pi - th > 1e-6:
        return v * (th / math.sin(th))
    # near pi: the axis from the symmetric part
    B = 0.5 * (A + A.T) - c * I3
    i = int(np.argmax(np.diag(B)))
    axis = B[i] / math.sqrt(max(B[i, i], 1e-300))
    axis = axis / np.linalg.norm(axis)
    if axis @ v < 0:
        axis = -axis
    return th * axis


def jlog3(A, phi=None) -> np.ndarray:
    """J (3, 3) with d(log3 A)/dt = J ω̄ when Ȧ = A ω̃̄ (body-axis angular velocity):
    J = I + ½ φ̃ + (1/θ² − (1 + cos θ)/(2 θ sin θ)) φ̃², φ = log3 A (pass it if known), θ = |φ|."""
    if phi is None:
        phi = log3(A)
    th = math.sqrt(float(phi @ phi))
    K = skew(phi)
    if th < 1e-4:
        coef = 1.0 / 12.0 + th * th / 720.0
    else:
        coef = 1.0 / th ** 2 - (1.0 + math.cos(th)) / (2.0 * th * math.sin(th))
    return I3 + 0.5 * K + coef * (K @ K)


def orthonormal_triad(a) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(a, b, c): a unit vector along ``a`` and two unit vectors completing a right-handed
    orthonormal triad (a × b = c), chosen deterministically."""
    a = np.asarray(a, float)
    a = a / np.linalg.norm(a)
    helper = np.zeros(3)
    helper[(int(np.argmax(np.abs(a))) + 2) % 3] = 1.0       # x -> (x, y, z), y -> (y, z, x), z -> (z, x, y)
    b = np.cross(helper, a)
    b /= np.linalg.norm(b)
    c = np.cross(a, b)
    return a, b, c
