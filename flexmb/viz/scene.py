"""The animated scene of a run, as an ordered list of meshcat commands (no server needed).

``build_scene(results)`` turns a ``Results`` into a ``Scene``: the meshcat commands that draw every
body, the supports, the joint markers, the recorded points, the force elements and the constraints, and
one animation, in the order a viewer must receive them (objects first, the animation last, so that the
animation binds to the objects it drives). Everything comes from the results (the bodies' surfaces and
shapes, the frames' placements, the elements' anchor points): no scenario is re-read.
``flexmb.viz.animation`` writes them into a self-contained page, ``flexmb.viz.live`` sends them to a
meshcat server.

Deformation is never re-sent per frame. Each flexible body's mesh carries *relative morph
targets* (three.js r129, bundled with meshcat 0.3.2, blends at most ``MAX_MORPH_TARGETS`` = 8
without morph normals): target j is the vertex displacement ``scale * c_j * S(ū0)[:, :, j]`` and
its influence is ``q_f,j(t) / c_j`` with ``c_j = max_t |q_f,j|`` (so influences stay in [-1, 1]).
Coordinates that never move (below ``NEGLIGIBLE`` = 1e-9 of the body's largest) are dropped. When more coordinates move than the viewer can blend, the
vertex displacement history ``D (n_frames, 3 n_v) = Q S^T`` is reduced to its ``MAX_MORPH_TARGETS``
dominant shapes (proper orthogonal decomposition: the SVD of D, computed through a QR of the
shape matrix), and the error of that reconstruction is reported (RMS over frames and vertices
relative to the RMS displacement, and the largest vertex error relative to the largest
displacement). Rigid motion (R, A) is a node transform per frame.

Exaggeration (``scale``): the elastic displacement is multiplied by ``scale``, by default chosen so
that the largest deflection of any body is about ``TARGET_DEFLECTION`` = 7 % of its length
(rounded down to 1, 2 or 5 times a power of ten). When a body hangs on a point of a flexible body (a
joint there) or is tied to one by a constraint, and that point moves elastically, the default is 1:
the attached body's frame carries the true displacement, and an exaggerated parent would tear the two
apart on screen. Points, springs and constraint markers on flexible bodies are drawn where the
exaggerated material is (R + A (ū0 + s S q_f)), so they stay on the drawn body. Reference-frame translations are shown
``R(0) + scale (R(t) - R(0))`` when that stays below ``SMALL_TRANSLATION`` = 5 % of the scene size
(a base shaken by micrometres), otherwise at true scale (a body that drifts or swings); rotations
are never exaggerated.

Playback (``slow_motion``): playing at real time is useless for a shaft at 25000 rpm. The factor is
chosen so that the fastest relevant motion plays at most ``SCREEN_FREQUENCY`` = 2 cycles per
second on screen: the
fastest spin rate of a joint (rev/s), and for each body the dominant frequency (largest FFT peak)
of each morph influence that moves by at least 10 % of the largest; rounded up to 1, 2 or 5 times a
power of ten. Keyframes: ``KEYFRAMES_PER_SECOND`` = 30 per second of playback, never finer than the
output samples, at most ``MAX_FRAMES`` = 6000 (the browser interpolates between them).

Camera: it looks at the centre of the box that holds every body at every keyframe, from a distance
that shows the whole box, so that a swinging arm or a drifting body stays in view.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from .playback import KEYFRAMES_PER_SECOND, MAX_FRAMES, MAX_MORPH_TARGETS, SCREEN_FREQUENCY, nice_ceil  # noqa: F401
from ..results.surface import SurfaceMesh
from .commands import ROOT, animation_command, anchor_positions, matrix_list, mesh_object, node_track
from .markers import element_markers, frame_markers
from .mesh import drawing_mesh

TARGET_DEFLECTION = 0.07
SMALL_TRANSLATION = 0.05
NEGLIGIBLE = 1e-9          # a coordinate below this fraction of its body's largest is not drawn


# ---------------------------------------------------------------------------- small helpers
def nice_floor(x: float) -> float:
    """Largest 1, 2 or 5 times a power of ten that is <= x (x > 0)."""
    e = math.floor(math.log10(x))
    for m in (5, 2, 1):
        v = m * 10.0 ** e
        if v <= x * (1 + 1e-12):
            return float(v)
    return float(10.0 ** (e - 1) * 5)


# ---------------------------------------------------------------------------- the scene
@dataclass
class BodyPlan:
    """What is drawn of one body."""
    name: str
    mesh: SurfaceMesh
    coordinates: tuple[str, ...]       # the elastic coordinates that move (dropped: never move)
    targets: np.ndarray                # (k, n_v, 3) morph displacements (m, exaggerated)
    weights: np.ndarray                # (n_frames, k) influences
    reduced: bool                      # True: POD shapes, False: the body's own shapes
    rms_error: float = 0.0             # relative RMS reconstruction error (0 when exact)
    max_error: float = 0.0             # largest vertex error / largest vertex displacement
    max_deflection: float = 0.0        # (m) largest elastic vertex displacement, true scale
    length: float = 0.0                # (m)


@dataclass
class Scene:
    """Ordered meshcat commands and the facts the page states."""
    name: str
    description: str
    commands: list[dict]
    animation: dict                    # the set_animation command (last)
    times: np.ndarray                  # (n_frames,) simulated time of each keyframe (s)
    slow_motion: float                 # playback seconds per simulated second
    scale: float                       # elastic exaggeration
    translation_scale: float           # 1 or scale (see module docstring)
    fastest: tuple[float, str]         # (Hz, what) behind the slow-motion factor
    bodies: list[BodyPlan]
    stride: int                        # keyframe every `stride` output samples
    status: str = "complete"
    t_end: float = 0.0
    notes: list[str] = field(default_factory=list)

    @property
    def n_frames(self) -> int:
        return int(len(self.times))

    @property
    def duration(self) -> float:
        """Playback length (s)."""
        return float((self.times[-1] - self.times[0]) * self.slow_motion) if len(self.times) else 0.0


def _frame_indices(time: np.ndarray, slow: float) -> tuple[np.ndarray, int]:
    n = len(time)
    if n < 2:
        return np.arange(n), 1
    dt = float(np.median(np.diff(time)))
    want = 1.0 / (KEYFRAMES_PER_SECOND * slow)          # simulated seconds between keyframes
    stride = max(1, int(math.floor(want / dt + 1e-9)), int(math.ceil(n / MAX_FRAMES)))
    idx = np.arange(0, n, stride)
    if idx[-1] != n - 1:
        idx = np.append(idx, n - 1)
    return idx, stride


def _dominant_frequency(signal: np.ndarray, dt: float) -> float:
    """Frequency (Hz) of the largest FFT peak of ``signal`` (mean removed)."""
    s = np.asarray(signal, float)
    if s.size < 4 or dt <= 0:
        return 0.0
    s = s - s.mean()
    spec = np.abs(np.fft.rfft(s * np.hanning(s.size)))
    spec[0] = 0.0
    k = int(np.argmax(spec))
    return float(k / (s.size * dt))


def fastest_motion(results, raw, dt: float) -> tuple[float, str]:
    """(frequency (Hz), what) of the fastest relevant motion: joint spin rates and the dominant
    frequency of each elastic coordinate that moves by at least 10 % of its body's largest."""
    fastest = (0.0, "nothing moves")
    for name, jr in results.joints.items():
        v = np.nan_to_num(np.asarray(jr.v, float))
        if jr.type == "revolute" and v.size:
            f = float(np.max(np.abs(v))) / (2 * math.pi)
            what = f"spin of joint '{name}', {f * 60:.4g} rpm"
        elif jr.type == "free" and v.ndim == 2 and v.shape[1] == 6:
            f = float(np.max(np.linalg.norm(v[:, 3:], axis=1))) / (2 * math.pi)
            what = f"rotation of joint '{name}'"
        else:
            continue
        if f > fastest[0]:
            fastest = (f, what)
    for r in raw:
        q, moving = r["q"], r["moving"]
        if not moving:
            continue
        amp = np.abs(q[:, moving]).max(axis=0)
        for j, a in zip(moving, amp):
            if a >= 0.1 * amp.max():
                f = _dominant_frequency(q[:, j], dt)
                if f > fastest[0]:
                    fastest = (f, f"elastic motion of '{r['name']}' ({results[r['name']].names[j]})")
    return fastest


def _reduce(Q: np.ndarray, Phi: np.ndarray, k_max: int):
    """Morph targets of the displacement history D = Q Phi^T (Q (n_t, m), Phi (3 n_v, m)).

    Returns (targets (k, 3 n_v), weights (n_t, k), reduced, rms_error, max_error)."""
    m = Q.shape[1]
    if m <= k_max:
        c = np.abs(Q).max(axis=0)
        return (Phi * c).T, Q / c, False, 0.0, 0.0
    U, Rq = np.linalg.qr(Phi)                        # Phi = U Rq
    W, sig, Vt = np.linalg.svd(Q @ Rq.T, full_matrices=False)
    k = k_max
    modes = (U @ Vt[:k].T)                           # (3 n_v, k) orthonormal shapes
    coef = W[:, :k] * sig[:k]                        # (n_t, k)
    c = np.abs(coef).max(axis=0)
    c[c == 0] = 1.0
    total = float(np.sum(sig ** 2))
    rms = math.sqrt(float(np.sum(sig[k:] ** 2)) / total) if total > 0 else 0.0
    D = Q @ Phi.T
    E = D - coef @ modes.T
    n_v = Phi.shape[0] // 3
    peak = float(np.sqrt((D.reshape(len(Q), n_v, 3) ** 2).sum(-1)).max())
    worst = float(np.sqrt((E.reshape(len(Q), n_v, 3) ** 2).sum(-1)).max())
    return (modes * c).T, coef / c, True, rms, (worst / peak if peak > 0 else 0.0)


def attachments_deform(results) -> bool:
    """True if a joint sits on a point of a flexible body that moves or turns elastically (the child's
    frame carries that motion at true scale), or a constraint ties to one that moves (its other body
    follows the point): beyond 1e-6 of the body's size."""
    anchors = [(jr.anchor, True) for jr in results.joints.values() if jr.anchor is not None]
    anchors += [(a, False) for cr in results.constraints.values() for a in cr.anchors]
    for a, turns in anchors:
        if a.body not in results.bodies:
            continue
        b = results[a.body]
        if not b.q_f.shape[1] or not a.shapes.size:
            continue
        q = np.nan_to_num(b.q_f)
        move = np.abs(q @ a.shapes.T).max() + (b.length * np.abs(q @ a.rotations.T).max() if turns else 0.0)
        if move > 1e-6 * max(b.length, 1e-9):
            return True
    return False


def build_scene(results, *, scale: float | None = None, slow_motion: float | None = None) -> Scene:
    """The scene of ``results`` (see the module docstring for the choices).

    Parameters
    ----------
    results : flexmb.Results
        With the bodies' drawings, as every results file of this version has.
    scale : float, optional
        Elastic exaggeration; default: automatic.
    slow_motion : float, optional
        Playback seconds per simulated second; default: automatic.
    """
    time = np.asarray(results.time, float)
    if time.size == 0:
        raise ValueError("the results hold no output sample; nothing to animate")
    missing = [n for n, b in results.bodies.items() if b.drawing is None]
    if missing:
        raise ValueError(f"the results carry no drawing of {', '.join(missing)} (written by an older flexmb?); "
                         "run the scenario again to draw it")
    dt = float(np.median(np.diff(time))) if time.size > 1 else 0.0
    notes = []

    # -- bodies: meshes and vertex shapes
    raw = []
    for name, b in results.bodies.items():
        mesh = drawing_mesh(b.drawing)
        S = np.asarray(b.drawing.shapes, float)
        q = np.nan_to_num(np.asarray(b.q_f, float))
        amp = np.abs(q).max(axis=0) if q.size else np.zeros(q.shape[1])
        moving = [j for j in range(q.shape[1]) if amp[j] > NEGLIGIBLE * amp.max()]
        raw.append(dict(name=name, mesh=mesh, S=S, q=q, moving=moving, defl=0.0,
                        length=float(b.length or mesh.size)))

    # -- the fastest relevant motion -> slow-motion factor -> keyframes
    fastest = fastest_motion(results, raw, dt)
    if slow_motion is None:
        slow_motion = nice_ceil(fastest[0] / SCREEN_FREQUENCY) if fastest[0] > SCREEN_FREQUENCY \
            else 1.0
    slow_motion = float(slow_motion)
    if not (math.isfinite(slow_motion) and slow_motion > 0):
        raise ValueError(f"slow_motion: expected a positive factor, got {slow_motion!r}")
    idx, stride = _frame_indices(time, slow_motion)
    t_frames = time[idx]
    play_times = (t_frames - t_frames[0]) * slow_motion
    for r in raw:                                   # largest elastic vertex displacement (m)
        S, q, moving = r["S"], r["q"], r["moving"]
        if moving:
            disp = np.einsum("vdf,tf->tvd", S[:, :, moving], q[idx][:, moving])
            r["defl"] = float(np.sqrt((disp ** 2).sum(-1)).max())

    lower, upper = scene_bounds(raw, results, idx)
    center = 0.5 * (lower + upper)
    size = float(max(np.max(upper - lower), 1e-3))
    reach = float(max(0.5 * np.linalg.norm(upper - lower), 0.5e-3))
    if scale is None:
        ratios = [TARGET_DEFLECTION * r["length"] / r["defl"] for r in raw if r["defl"] > 0]
        scale = nice_floor(min(ratios)) if ratios else 1.0
        if scale > 1 and attachments_deform(results):
            scale = 1.0
            notes.append("deflections at true scale: bodies hang on (or are tied to) points of flexible "
                         "bodies that move, and an exaggerated parent would tear them apart (--scale X "
                         "overrides)")
    scale = float(scale)
    if not (math.isfinite(scale) and scale > 0):
        raise ValueError(f"scale: expected a positive factor, got {scale!r}")

    # -- translations: exaggerated with the deflections when they stay small
    frames = {n: (np.nan_to_num(jr.position[idx]), np.nan_to_num(jr.rotation[idx]))
              for n, jr in results.joints.items() if jr.position is not None}
    moves = [np.abs(p - p[0]).max() for p, _ in frames.values()]
    moves += [np.abs(np.nan_to_num(results[r["name"]].position) - results[r["name"]].position[0]).max()
              for r in raw]
    max_move = float(np.nan_to_num(max(moves, default=0.0)))
    t_scale = scale if 0 < max_move * scale <= SMALL_TRANSLATION * size else 1.0

    def shown(p):
        p = np.asarray(p, float)
        return p[0] + t_scale * (p - p[0])

    # -- commands: static scene first
    cmds: list[dict] = []
    cmds += _environment(center, reach, 0.5 * (upper - lower))
    tracks: list[dict] = []
    plans: list[BodyPlan] = []
    for r in raw:
        name, mesh, S, q, moving = r["name"], r["mesh"], r["S"], r["q"], r["moving"]
        path = f"{ROOT}/bodies/{name}"
        if moving:
            Phi = S[:, :, moving].reshape(-1, len(moving)) * scale       # (3 n_v, m)
            # POD (if needed) of the keyframes' displacement history; errors measured on it
            targets, weights, reduced, rms, mx = _reduce(q[idx][:, moving], Phi, MAX_MORPH_TARGETS)
            targets = targets.reshape(len(targets), mesh.n_vertices, 3)
        else:
            targets, weights, reduced, rms, mx = np.zeros((0, mesh.n_vertices, 3)), \
                np.zeros((len(idx), 0)), False, 0.0, 0.0
        names = tuple(results[name].names[j] for j in moving)
        plans.append(BodyPlan(name, mesh, names, targets, weights, reduced, rms, mx, r["defl"], r["length"]))
        cmds.append(mesh_object(path, mesh, morph=targets))
        b = results[name]
        tracks.append(node_track(path, play_times, shown(np.nan_to_num(b.position[idx])),
                                  np.nan_to_num(b.rotation[idx])))
        for j in range(targets.shape[0]):
            tracks.append({"path": f"{path}/<object>", "name": f".morphTargetInfluences[{j}]",
                           "type": "number", "times": play_times, "values": weights[:, j]})
    cmds += frame_markers(results, raw, frames, size, lower)
    for name, (p, A) in frames.items():
        tracks.append(node_track(f"{ROOT}/joints/{name}", play_times, shown(p), A))
    ecmds, etracks = element_markers(results, idx, scale, size, shown, play_times)
    cmds += ecmds
    tracks += etracks

    animation = animation_command(tracks)
    return Scene(name=results.name, description=results.description, commands=cmds,
                 animation=animation, times=t_frames, slow_motion=slow_motion, scale=scale,
                 translation_scale=t_scale, fastest=fastest, bodies=plans, stride=stride,
                 status=results.status, t_end=float(results.t_end or time[-1]), notes=notes)


# ---------------------------------------------------------------------------- environment
def scene_bounds(raw, results, idx) -> tuple[np.ndarray, np.ndarray]:
    """(lower, upper) corners (m) of the undeformed bodies at every keyframe, the joint origins and the
    recorded points: the box the camera must show."""
    lo = np.full(3, np.inf)
    hi = np.full(3, -np.inf)
    for r in raw:
        b = results[r["name"]]
        v = r["mesh"].vertices
        corners = np.array([[x, y, z] for x in (v[:, 0].min(), v[:, 0].max())
                            for y in (v[:, 1].min(), v[:, 1].max()) for z in (v[:, 2].min(), v[:, 2].max())])
        P = np.nan_to_num(b.position[idx])[:, None, :] + np.einsum(
            "nij,kj->nki", np.nan_to_num(b.rotation[idx]), corners)
        lo = np.minimum(lo, P.reshape(-1, 3).min(0))
        hi = np.maximum(hi, P.reshape(-1, 3).max(0))
    extra = [np.nan_to_num(jr.position[idx]) for jr in results.joints.values() if jr.position is not None]
    extra += [np.nan_to_num(p.position[idx]) for p in results.points.values()]
    for el in list(results.forces.values()) + list(results.constraints.values()):
        extra += [np.nan_to_num(anchor_positions(results, a, idx, 1.0)) for a in el.anchors]
    for e in extra:
        lo, hi = np.minimum(lo, e.min(0)), np.maximum(hi, e.max(0))
    if not np.all(np.isfinite(lo)):
        return -0.5 * np.ones(3), 0.5 * np.ones(3)
    return lo, hi


CAMERA_DIRECTION = np.array([0.30, -1.0, 0.62]) / np.linalg.norm([0.30, -1.0, 0.62])
"""From the scene centre towards the camera: front-left, above (world axes)."""


def _camera_position(reach: float, half: np.ndarray | None = None) -> list[float]:
    """Camera position in meshcat's 'rotated' camera frame (world (a, b, c) -> (a, c, -b)),
    looking at the origin (where the scene centre is put) along ``CAMERA_DIRECTION``, at 1.4 times
    ``reach`` (the half diagonal of the scene's box) or farther if a corner of the box (half-sizes
    ``half``) would leave 90 % of the view: meshcat's camera sees 75 degrees vertically (tan 37.5° =
    0.77; horizontally taken as 1.3 times that, a landscape window), and a corner nearer the camera
    looks bigger, which matters for tall or deep scenes (a standing rod seen from above)."""
    d = CAMERA_DIRECTION
    dist = 1.4 * reach
    if half is not None:
        view = -d
        right = np.cross(view, [0.0, 0.0, 1.0])
        right /= np.linalg.norm(right)
        up = np.cross(right, view)
        tv = 0.9 * math.tan(math.radians(37.5))
        corners = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)]) * half
        need = corners @ d + np.maximum(np.abs(corners @ up) / tv, np.abs(corners @ right) / (1.3 * tv))
        dist = max(dist, float(need.max()))
    w = d * dist
    return [float(w[0]), float(w[2]), float(-w[1])]


def _environment(center, reach, half=None) -> list[dict]:
    """Root offset (scene centre at the origin, where the orbit controls look), meshcat's grid
    and axes hidden (the supports and markers give the reference), camera placed."""
    return [
        {"type": "set_transform", "path": ROOT, "matrix": matrix_list(-center, np.eye(3))},
        {"type": "set_property", "path": "/Axes", "property": "visible", "value": False},
        {"type": "set_property", "path": "/Grid", "property": "visible", "value": False},
        {"type": "set_property", "path": "/Cameras/default/rotated/<object>",
         "property": "position", "value": _camera_position(reach, half)},
    ]
