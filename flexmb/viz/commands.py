"""Meshcat commands of a scene: three.js objects (meshes with vertex colours and morph targets), node
transforms and animation clips in meshcat's msgpack wire format, and the placement of element anchors.
Shared by the scene (``scene``) and its markers (``markers``)."""
from __future__ import annotations

import uuid

import numpy as np

from ..numerics.rotations import matrices_to_quats
from ..results.surface import SurfaceMesh

ROOT = "/meshcat/flexmb"
POINT_COLOUR = (0.15, 0.45, 0.85)
SPRING_COLOUR = (0.2, 0.6, 0.3)
CONSTRAINT_COLOUR = (0.8, 0.15, 0.6)
FORCE_COLOUR = (0.85, 0.1, 0.1)
ANIMATION_STORE = "/meshcat/~flexmb-animation"   # server-side key created last (see live.py)
MARKER_COLOUR = (0.55, 0.57, 0.62)
AXIS_COLOUR = (0.12, 0.12, 0.15)
LOOP_REPEAT = 2201                                 # THREE.LoopRepeat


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


def node_track(path, play_times, positions, rotations, scales=None) -> dict:
    out = {"path": path, "position": np.asarray(positions, float),
           "quaternion": matrices_to_quats(rotations), "times": play_times}
    if scales is not None:
        out["scale"] = np.asarray(scales, float)
    return out


def animation_command(tracks: list[dict]) -> dict:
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
            if "scale" in t:
                clips[t["path"]].append({"name": ".scale", "type": "vector3", "times": times,
                                         "values": _typed(t["scale"], np.float32)})
        else:
            clips.setdefault(t["path"], []).append(
                {"name": t["name"], "type": t["type"], "times": times,
                 "values": _typed(t["values"], np.float32)})
    animations = [{"path": path, "clip": {"fps": 1, "name": "default", "tracks": tr}}
                  for path, tr in clips.items()]
    return {"type": "set_animation", "path": ANIMATION_STORE, "animations": animations,
            "options": {"play": True, "loopMode": LOOP_REPEAT, "repetitions": float("inf"),
                        "clampWhenFinished": False}}


def rotation_taking(axis_from: int, v) -> np.ndarray:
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


def anchor_positions(results, anchor, idx, scale: float) -> np.ndarray:
    """World positions (n_frames, 3) of an anchor point with the elastic part exaggerated."""
    if anchor.body == "world" or anchor.body not in results.bodies:
        return np.tile(np.asarray(anchor.at, float), (len(idx), 1))
    b = results[anchor.body]
    local = np.asarray(anchor.at, float)[None, :]
    if b.q_f.shape[1] and anchor.shapes.size:
        local = local + scale * (np.nan_to_num(b.q_f[idx]) @ np.asarray(anchor.shapes).T)
    return b.position[idx] + np.einsum("nij,nj->ni", b.rotation[idx], local)
