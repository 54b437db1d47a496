"""The animated scene of a run, as an ordered list of meshcat commands (no server needed).

``build_scene(results)`` turns a ``Results`` (with its resolved scenario) into a ``Scene``: the
meshcat commands that draw every body, the joint markers and the supports, and one animation,
in the order a viewer must receive them (objects first, the animation last, so that the
animation binds to the objects it drives). ``flexmb.viz.animation`` writes them into a
self-contained page, ``flexmb.viz.live`` sends them to a meshcat server.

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
(rounded down to 1, 2 or 5 times a power of ten). Reference-frame translations are shown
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
"""
from __future__ import annotations

import math
import uuid
from dataclasses import dataclass, field

import numpy as np

from .mesh import (SurfaceMesh, body_mesh, body_shapes, box_mesh, cone_mesh, merged, transformed,
                   tube_mesh, vertex_shapes)

MAX_MORPH_TARGETS = 8
TARGET_DEFLECTION = 0.07
SMALL_TRANSLATION = 0.05
KEYFRAMES_PER_SECOND = 30.0
MAX_FRAMES = 6000
NEGLIGIBLE = 1e-9          # a coordinate below this fraction of its body's largest is not drawn
ROOT = "/meshcat/flexmb"
ANIMATION_STORE = "/meshcat/~flexmb-animation"   # server-side key created last (see live.py)
MARKER_COLOUR = (0.55, 0.57, 0.62)
AXIS_COLOUR = (0.12, 0.12, 0.15)
SCREEN_FREQUENCY = 2.0                             # (Hz) fastest motion on screen
LOOP_REPEAT = 2201                                 # THREE.LoopRepeat


# ---------------------------------------------------------------------------- small helpers
def nice_ceil(x: float) -> float:
    """Smallest 1, 2 or 5 times a power of ten that is >= x (x > 0)."""
    e = math.floor(math.log10(x))
    for m in (1, 2, 5, 10):
        v = m * 10.0 ** e
        if v >= x * (1 - 1e-12):
            return float(v)
    return float(10.0 ** (e + 1))


def nice_floor(x: float) -> float:
    """Largest 1, 2 or 5 times a power of ten that is <= x (x > 0)."""
    e = math.floor(math.log10(x))
    for m in (5, 2, 1):
        v = m * 10.0 ** e
        if v <= x * (1 + 1e-12):
            return float(v)
    return float(10.0 ** (e - 1) * 5)


def _uuid(*parts) -> str:
    """Deterministic ids: the same run gives the same page."""
    return str(uuid.uuid5(uuid.NAMESPACE_URL, "flexmb:" + "/".join(map(str, parts))))


def _typed(a, dtype) -> dict:
    """A flat typed array for the meshcat msgpack codec (Float32Array 0x17, Uint32Array 0x16)."""
    import umsgpack
    a = np.ascontiguousarray(np.asarray(a).ravel(), dtype=dtype)
    code = {np.dtype(np.float32): 0x17, np.dtype(np.uint32): 0x16}[a.dtype]
    return umsgpack.Ext(code, a.tobytes())


def _attribute(a, item_size: int) -> dict:
    return {"itemSize": item_size, "type": "Float32Array", "array": _typed(a, np.float32),
            "normalized": False}


def matrix_list(position, rotation) -> list[float]:
    """4x4 homogeneous transform, column-major, as Python floats (what meshcat expects)."""
    T = np.eye(4)
    T[:3, :3] = rotation
    T[:3, 3] = position
    return [float(v) for v in T.T.ravel()]


def quaternions_xyzw(rotations: np.ndarray) -> np.ndarray:
    """(n, 4) unit quaternions [x, y, z, w] of rotation matrices (n, 3, 3), sign-continuous."""
    from scipy.spatial.transform import Rotation
    q = Rotation.from_matrix(np.asarray(rotations, float)).as_quat()     # scalar last
    for k in range(1, len(q)):
        if np.dot(q[k], q[k - 1]) < 0:
            q[k] = -q[k]
    return q


def mesh_object(path: str, mesh: SurfaceMesh, *, morph: np.ndarray | None = None,
                shininess: float = 40.0) -> dict:
    """A ``set_object`` command: a three.js Mesh (JSON format 4) with vertex colours and, if
    ``morph`` (k, n_v, 3) is given, relative morph targets."""
    data = {"attributes": {"position": _attribute(mesh.vertices, 3),
                           "normal": _attribute(mesh.normals, 3),
                           "color": _attribute(mesh.colors, 3)},
            "index": {"type": "Uint32Array", "array": _typed(mesh.faces, np.uint32)}}
    if morph is not None and len(morph):
        data["morphAttributes"] = {"position": [_attribute(d, 3) for d in morph]}
        data["morphTargetsRelative"] = True
    geom = {"uuid": _uuid(path, "geometry"), "type": "BufferGeometry", "data": data}
    mat = {"uuid": _uuid(path, "material"), "type": "MeshPhongMaterial", "color": 0xFFFFFF,
           "vertexColors": True, "shininess": shininess, "side": 2,
           "morphTargets": morph is not None and len(morph) > 0}
    obj = {"uuid": _uuid(path, "object"), "type": "Mesh", "geometry": geom["uuid"],
           "material": mat["uuid"], "matrix": matrix_list(np.zeros(3), np.eye(3)),
           "frustumCulled": False}
    return {"type": "set_object", "path": path,
            "object": {"metadata": {"version": 4.5, "type": "Object"}, "geometries": [geom],
                       "materials": [mat], "object": obj}}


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
    camera: dict = field(default_factory=dict)

    @property
    def n_frames(self) -> int:
        return int(len(self.times))

    @property
    def duration(self) -> float:
        """Playback length (s)."""
        return float((self.times[-1] - self.times[0]) * self.slow_motion) if len(self.times) else 0.0


def scenario_of(results):
    """The scenario stored in a results file (its resolved YAML text)."""
    if not results.scenario_yaml:
        raise ValueError("the results hold no scenario text (attribute 'scenario'); cannot draw "
                         "the bodies")
    from ..scenario.load import load_scenario_text
    return load_scenario_text(results.scenario_yaml, source=f"{results.name or 'results'} "
                                                            f"(scenario stored in the results)")


def joint_frames(scenario, results, indices=None) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """World placement of every joint frame at the output samples ``indices`` (default: all):
    {joint: (p (n, 3), A (n, 3, 3))}, by forward kinematics of the stored joint coordinates."""
    from ..kinematics.pinmodel import Skeleton
    body_joint = {js.child: name for name, js in scenario.joints.items() if js.child}
    skel = Skeleton(scenario.joints, body_joint)
    fids = {name: skel.model.getFrameId(name) for name in scenario.joints}
    indices = np.arange(len(results.time)) if indices is None else np.asarray(indices)
    n = len(indices)
    out = {name: (np.empty((n, 3)), np.empty((n, 3, 3))) for name in fids}
    q = skel.neutral()
    zero = np.zeros(skel.nv)
    for i, k in enumerate(indices):
        for name, ji in skel.joints.items():
            if ji.nq:
                q[ji.idx_q:ji.idx_q + ji.nq] = results.joints[name].q[k]
        skel.kinematics(q, zero, zero)
        for name, fid in fids.items():
            out[name][0][i], out[name][1][i] = skel.frame_placement(fid)
    return out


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


def fastest_motion(sc, results, raw, dt: float) -> tuple[float, str]:
    """(frequency (Hz), what) of the fastest relevant motion: joint spin rates and the dominant
    frequency of each elastic coordinate that moves by at least 10 % of its body's largest."""
    fastest = (0.0, "nothing moves")
    for name, js in sc.joints.items():
        v = np.asarray(results.joints[name].v, float) if name in results.joints else np.zeros((1, 0))
        if js.type == "revolute" and v.size:
            f = float(np.nanmax(np.abs(v))) / (2 * math.pi)
            what = f"spin of joint '{name}', {f * 60:.4g} rpm"
        elif js.type == "free" and v.ndim == 2 and v.shape[1] == 6:
            f = float(np.nanmax(np.linalg.norm(v[:, 3:], axis=1))) / (2 * math.pi)
            what = f"rotation of joint '{name}'"
        else:
            continue
        if f > fastest[0]:
            fastest = (f, what)
    for name, spec, mesh, S, q, moving, *_ in raw:
        if not moving:
            continue
        amp = np.abs(q[:, moving]).max(axis=0)
        for j, a in zip(moving, amp):
            if a >= 0.1 * amp.max():
                f = _dominant_frequency(q[:, j], dt)
                if f > fastest[0]:
                    fastest = (f, f"elastic motion of '{name}' ({results[name].names[j]})")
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


def build_scene(results, *, scale: float | None = None, slow_motion: float | None = None,
                scenario=None) -> Scene:
    """The scene of ``results`` (see the module docstring for the choices).

    Parameters
    ----------
    results : flexmb.Results
        With ``scenario_yaml`` (the resolved scenario), as every results file has.
    scale : float, optional
        Elastic exaggeration; default: automatic.
    slow_motion : float, optional
        Playback seconds per simulated second; default: automatic.
    scenario : flexmb.scenario.Scenario, optional
        Default: loaded from ``results.scenario_yaml``.
    """
    sc = scenario if scenario is not None else scenario_of(results)
    time = np.asarray(results.time, float)
    if time.size == 0:
        raise ValueError("the results hold no output sample; nothing to animate")
    dt = float(np.median(np.diff(time))) if time.size > 1 else 0.0
    body_joint = {js.child: name for name, js in sc.joints.items() if js.child}

    # -- bodies: meshes and vertex shapes
    raw = []
    for name, spec in sc.bodies.items():
        if name not in results.bodies:
            continue
        mesh = body_mesh(spec)
        S = vertex_shapes(mesh, body_shapes(spec))            # (n_v, 3, n_f)
        q = np.nan_to_num(np.asarray(results[name].q_f, float))
        amp = np.abs(q).max(axis=0) if q.size else np.zeros(q.shape[1])
        moving = [j for j in range(q.shape[1]) if amp[j] > NEGLIGIBLE * amp.max()]
        length = float(spec.geometry.length) if spec.geometry is not None else mesh.size
        raw.append([name, spec, mesh, S, q, moving, 0.0, length])

    # -- the fastest relevant motion -> slow-motion factor -> keyframes
    fastest = fastest_motion(sc, results, raw, dt)
    if slow_motion is None:
        slow_motion = nice_ceil(fastest[0] / SCREEN_FREQUENCY) if fastest[0] > SCREEN_FREQUENCY \
            else 1.0
    slow_motion = float(slow_motion)
    if not (math.isfinite(slow_motion) and slow_motion > 0):
        raise ValueError(f"slow_motion: expected a positive factor, got {slow_motion!r}")
    idx, stride = _frame_indices(time, slow_motion)
    t_frames = time[idx]
    play_times = (t_frames - t_frames[0]) * slow_motion
    frames = joint_frames(sc, results, idx)
    for r in raw:                                   # largest elastic vertex displacement (m)
        S, q, moving = r[3], r[4], r[5]
        if moving:
            disp = np.einsum("vdf,tf->tvd", S[:, :, moving], q[idx][:, moving])
            r[6] = float(np.sqrt((disp ** 2).sum(-1)).max())

    lower, upper = scene_bounds(raw, results, frames)
    center = 0.5 * (lower + upper)
    size = float(max(np.max(upper - lower), 1e-3))
    if scale is None:
        ratios = [TARGET_DEFLECTION * length / defl for *_, defl, length in raw if defl > 0]
        scale = nice_floor(min(ratios)) if ratios else 1.0
    scale = float(scale)
    if not (math.isfinite(scale) and scale > 0):
        raise ValueError(f"scale: expected a positive factor, got {scale!r}")

    # -- translations: exaggerated with the deflections when they stay small
    moves = [np.abs(p - p[0]).max() for p, _ in frames.values()]
    moves += [np.abs(results[r[0]].position - results[r[0]].position[0]).max() for r in raw]
    max_move = float(np.nan_to_num(max(moves, default=0.0)))
    t_scale = scale if 0 < max_move * scale <= SMALL_TRANSLATION * size else 1.0

    # -- commands: static scene first
    cmds: list[dict] = []
    cmds += _environment(center, size, lower)
    tracks: list[dict] = []

    def shown(p):
        p = np.asarray(p, float)
        return p[0] + t_scale * (p - p[0])

    plans: list[BodyPlan] = []
    for name, spec, mesh, S, q, moving, defl, length in raw:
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
        plans.append(BodyPlan(name, mesh, names, targets, weights, reduced, rms, mx, defl, length))
        cmds.append(mesh_object(path, mesh, morph=targets))
        b = results[name]
        tracks.append(_node_track(path, play_times, shown(b.position[idx]), b.rotation[idx]))
        for j in range(targets.shape[0]):
            tracks.append({"path": f"{path}/<object>", "name": f".morphTargetInfluences[{j}]",
                           "type": "number", "times": play_times, "values": weights[:, j]})
    cmds += _markers(sc, raw, results, frames, size, lower, body_joint)
    for name, (p, A) in frames.items():
        tracks.append(_node_track(f"{ROOT}/joints/{name}", play_times, shown(p), A))

    animation = _animation_command(tracks)
    return Scene(name=results.name, description=results.description, commands=cmds,
                 animation=animation, times=t_frames, slow_motion=slow_motion, scale=scale,
                 translation_scale=t_scale, fastest=fastest, bodies=plans, stride=stride,
                 status=results.status, t_end=float(results.t_end or time[-1]),
                 camera={"position": _camera_position(size), "size": size})


def _node_track(path, play_times, positions, rotations) -> dict:
    return {"path": path, "position": np.asarray(positions, float),
            "quaternion": quaternions_xyzw(rotations), "times": play_times}


def _animation_command(tracks: list[dict]) -> dict:
    """One set_animation command; clips grouped by target path, times in playback seconds."""
    clips: dict[str, list] = {}
    for t in tracks:
        times = _typed(t["times"], np.float32)
        if "position" in t:
            clips.setdefault(t["path"], []).extend([
                {"name": ".position", "type": "vector3", "times": times,
                 "values": _typed(t["position"], np.float32)},
                {"name": ".quaternion", "type": "quaternion", "times": times,
                 "values": _typed(t["quaternion"], np.float32)}])
        else:
            clips.setdefault(t["path"], []).append(
                {"name": t["name"], "type": t["type"], "times": times,
                 "values": _typed(t["values"], np.float32)})
    animations = [{"path": path, "clip": {"fps": 1, "name": "default", "tracks": tr}}
                  for path, tr in clips.items()]
    return {"type": "set_animation", "path": ANIMATION_STORE, "animations": animations,
            "options": {"play": True, "loopMode": LOOP_REPEAT, "repetitions": float("inf"),
                        "clampWhenFinished": False}}


# ---------------------------------------------------------------------------- environment
def _rotation_taking(axis_from: int, v) -> np.ndarray:
    """A rotation matrix whose column ``axis_from`` is the unit vector along ``v``."""
    v = np.asarray(v, float)
    v = v / np.linalg.norm(v)
    helper = np.array([0.0, 0.0, 1.0]) if abs(v[2]) < 0.9 else np.array([1.0, 0.0, 0.0])
    a = np.cross(helper, v)
    a /= np.linalg.norm(a)
    b = np.cross(v, a)
    cols = [None, None, None]
    cols[axis_from] = v
    cols[(axis_from + 1) % 3] = a
    cols[(axis_from + 2) % 3] = b
    return np.stack(cols, axis=1)


def _world_vertices0(raw, results) -> dict[str, np.ndarray]:
    out = {}
    for name, spec, mesh, *_ in raw:
        b = results[name]
        out[name] = np.asarray(b.position[0], float) + mesh.vertices @ np.asarray(b.rotation[0]).T
    return out


def scene_bounds(raw, results, frames) -> tuple[np.ndarray, np.ndarray]:
    """(lower, upper) corners (m) of the undeformed bodies and joint origins at t = 0."""
    pts = list(_world_vertices0(raw, results).values()) + [p[:1] for p, _ in frames.values()]
    if not pts:
        return -0.5 * np.ones(3), 0.5 * np.ones(3)
    allp = np.concatenate(pts)
    return allp.min(0), allp.max(0)


def _camera_position(size: float) -> list[float]:
    """Camera position in meshcat's 'rotated' camera frame (world (a, b, c) -> (a, c, -b)),
    looking at the origin (where the scene centre is put) from the front-left, above."""
    d = np.array([0.30, -1.0, 0.62])
    w = d / np.linalg.norm(d) * 0.68 * size
    return [float(w[0]), float(w[2]), float(-w[1])]


def _environment(center, size, lower) -> list[dict]:
    """Root offset (scene centre at the origin, where the orbit controls look), meshcat's grid
    and axes hidden (the supports and markers give the reference), camera placed."""
    return [
        {"type": "set_transform", "path": ROOT, "matrix": matrix_list(-center, np.eye(3))},
        {"type": "set_property", "path": "/Axes", "property": "visible", "value": False},
        {"type": "set_property", "path": "/Grid", "property": "visible", "value": False},
        {"type": "set_property", "path": "/Cameras/default/rotated/<object>",
         "property": "position", "value": _camera_position(size)},
    ]


def _markers(sc, raw, results, frames, size, lower, body_joint) -> list[dict]:
    """Supports (cones under pinned ends, plates at clamped ends, a bed joining them), spin axes
    (thin dark tubes), sliders (a bar along the sliding direction with arrowheads) and free
    joints (small x/y/z triads), each attached to the node of the frame it moves with."""
    cmds = []
    p0 = {n: p[0] for n, (p, _) in frames.items()}
    A0 = {n: A[0] for n, (_, A) in frames.items()}

    def to_frame(frame, pts_world):
        if frame == "world":
            return np.asarray(pts_world, float)
        return (np.asarray(pts_world, float) - p0[frame]) @ A0[frame]

    def dir_to_frame(frame, d_world):
        return np.asarray(d_world, float) if frame == "world" else A0[frame].T @ d_world

    def node(frame):
        return f"{ROOT}/world" if frame == "world" else f"{ROOT}/joints/{frame}"

    h = 0.06 * size
    # supports of beam-like flexible bodies
    for name, spec, mesh, *_ in raw:
        shapes = spec.shapes
        if spec.kind != "flexible" or shapes is None or spec.geometry is None:
            continue
        joint = body_joint.get(name)
        js = sc.joints.get(joint)
        if js is None:
            continue
        frame = (js.parent if js.type == "revolute" else joint)
        boundary = str(shapes.boundary)
        ends = {"pinned-pinned": ("pinned", "pinned"), "clamped-free": ("clamped", None),
                "clamped-clamped": ("clamped", "clamped"), "free-free": (None, None)}.get(
                    boundary, (None, None))
        from ..quadrature import section_radii
        r_o = section_radii(spec.geometry.section)[1]
        L = float(spec.geometry.length)
        R0, Ab = np.asarray(results[name].position[0]), np.asarray(results[name].rotation[0])
        down = dir_to_frame(frame, np.array([0.0, 0.0, -1.0]))
        ex = dir_to_frame(frame, Ab[:, 0])
        parts, bases = [], []
        for x_end, kind in zip((0.0, L), ends):
            if kind is None:
                continue
            pt = to_frame(frame, (R0 + Ab @ np.array([x_end, 0.0, 0.0]))[None])[0]
            if kind == "pinned":
                cone = cone_mesh(h, 0.4 * h, colour=MARKER_COLOUR)
                parts.append(transformed(cone, _rotation_taking(2, -down), pt + r_o * down))
                bases.append(pt + (r_o + h) * down)
            else:
                plate = box_mesh((0.012 * size, 0.12 * size, 0.12 * size), colour=MARKER_COLOUR)
                off = -0.006 * size if x_end == 0.0 else 0.006 * size
                parts.append(transformed(plate, _rotation_taking(0, ex), pt + off * ex))
                bases.append(pt + 0.06 * size * down)
        if len(bases) == 2:
            mid = 0.5 * (bases[0] + bases[1])
            span = float(np.linalg.norm(bases[1] - bases[0])) + 0.1 * size
            bed = box_mesh((span, 0.1 * size, 0.01 * size), colour=MARKER_COLOUR)
            Rb = _rotation_taking(0, ex)
            Rb = Rb @ _align_z(Rb, -down)
            parts.append(transformed(bed, Rb, mid + 0.005 * size * down))
        if parts:
            cmds.append(mesh_object(f"{node(frame)}/supports-{name}", merged(parts), shininess=10))
    # joint markers
    for name, js in sc.joints.items():
        parts = []
        if js.type == "revolute":
            axis = np.asarray(js.axis, float)
            child = js.child if js.child in {r[0] for r in raw} else None
            if child is not None:
                w = _world_vertices0(raw, results)[child]
                s = to_frame(name, w) @ axis
                a, b = s.min() - 0.08 * (s.max() - s.min()), s.max() + 0.08 * (s.max() - s.min())
            else:
                a, b = -0.15 * size, 0.15 * size
            line = tube_mesh(max(b - a, 1e-6), 0.004 * size, n_along=1, n_around=12,
                             stripe=False, colour=AXIS_COLOUR)
            parts.append(transformed(line, _rotation_taking(0, axis), a * axis))
        elif js.type == "prismatic":
            axis = np.asarray(js.axis, float)
            drop = to_frame(name, np.array([[p0[name][0], p0[name][1],
                                             lower[2] - 0.12 * size]]))[0]
            Rm = _rotation_taking(0, axis)
            bar = tube_mesh(0.16 * size, 0.008 * size, n_along=1, n_around=12, stripe=False,
                            colour=MARKER_COLOUR)
            parts.append(transformed(bar, Rm, drop - 0.08 * size * axis))
            for sgn in (-1.0, 1.0):
                tip = cone_mesh(0.04 * size, 0.02 * size, colour=MARKER_COLOUR)
                parts.append(transformed(tip, _rotation_taking(2, sgn * axis),
                                         drop + sgn * 0.12 * size * axis))
        elif js.type == "free":
            for k, colour in enumerate(((0.85, 0.2, 0.2), (0.2, 0.7, 0.2), (0.2, 0.3, 0.9))):
                e = np.eye(3)[k]
                arm = tube_mesh(0.1 * size, 0.004 * size, n_along=1, n_around=8, stripe=False,
                                colour=colour)
                parts.append(transformed(arm, _rotation_taking(0, e), np.zeros(3)))
        else:   # fixed
            parts.append(box_mesh((0.02 * size,) * 3, colour=MARKER_COLOUR))
        if parts:
            cmds.append(mesh_object(f"{ROOT}/joints/{name}/marker", merged(parts), shininess=10))
    return cmds


def _align_z(Rm: np.ndarray, up_in_frame: np.ndarray) -> np.ndarray:
    """A rotation about the local x axis of ``Rm`` that turns its local z towards ``up_in_frame``."""
    u = Rm.T @ (up_in_frame / np.linalg.norm(up_in_frame))
    ang = math.atan2(-u[1], u[2])
    c, s = math.cos(ang), math.sin(ang)
    return np.array([[1.0, 0, 0], [0, c, -s], [0, s, c]])
