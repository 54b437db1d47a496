"""Markers of the animated scene, from what the results carry: supports of beam ends (cones under
pinned ends, plates at clamped ends, a bed joining two pinned ends), joint markers (spin axes, sliders,
free-joint triads, fixed-joint cubes), recorded points (blue spheres), springs (coils stretched between
their points), bushings (a thick link from point 1 to a block, the housing, at point 2), applied forces
and torques (arrows) and constraints (a magenta sphere at point 1 and a small cube at point 2).

Markers of frames are static meshes attached to the node of the frame they move with; markers of
elements are nodes of their own whose transform (and, for springs, x scale) follows the anchor points,
placed where the exaggerated material is (see ``commands.anchor_positions``).
"""
from __future__ import annotations

import numpy as np

from ..results.surface import box_mesh, coil_mesh, cone_mesh, merged, sphere_mesh, transformed, tube_mesh
from .commands import AXIS_COLOUR, CONSTRAINT_COLOUR, FORCE_COLOUR, MARKER_COLOUR, POINT_COLOUR, ROOT, SPRING_COLOUR, anchor_positions, mesh_object, node_track, rotation_taking


def _align_z(Rm: np.ndarray, up_in_frame: np.ndarray) -> np.ndarray:
    """A rotation about the local x axis of ``Rm`` that turns its local z towards ``up_in_frame``."""
    u = Rm.T @ (up_in_frame / np.linalg.norm(up_in_frame))
    ang = np.arctan2(-u[1], u[2])
    c, s = np.cos(ang), np.sin(ang)
    return np.array([[1.0, 0, 0], [0, c, -s], [0, s, c]])


def _carrier(results, body: str):
    for name, jr in results.joints.items():
        if jr.child == body:
            return name, jr
    return None, None


def frame_markers(results, raw, frames, size, lower) -> list[dict]:
    """Supports and joint markers, each attached to the node of the frame it moves with."""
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
    for r in raw:
        name = r["name"]
        b = results[name]
        supports = b.drawing.supports
        if not supports:
            continue
        joint, jr = _carrier(results, name)
        if jr is None or jr.anchor is not None:
            continue          # a body hanging on another body's point (a connecting rod) has no bearings
        # bearings do not turn with a spinning body: pinned ends sit on the frame the joint turns on
        pinned_frame = jr.parent if jr.type == "revolute" and (jr.parent == "world" or jr.parent in frames) \
            else joint
        verts = r["mesh"].vertices
        r_o = float(np.hypot(verts[:, 1], verts[:, 2]).max())
        R0, Ab = np.asarray(b.position[0]), np.asarray(b.rotation[0])
        parts = {}
        bases = []
        for point, kind in supports:
            frame = pinned_frame if kind == "pinned" else joint
            down = dir_to_frame(frame, np.array([0.0, 0.0, -1.0]))
            ex = dir_to_frame(frame, Ab[:, 0])
            pt = to_frame(frame, (R0 + Ab @ np.asarray(point, float))[None])[0]
            if kind == "pinned":
                cone = cone_mesh(h, 0.4 * h, colour=MARKER_COLOUR)
                parts.setdefault(frame, []).append(transformed(cone, rotation_taking(2, -down), pt + r_o * down))
                bases.append((frame, pt + (r_o + h) * down, ex, down))
            else:
                plate = box_mesh((0.012 * size, 0.12 * size, 0.12 * size), colour=MARKER_COLOUR)
                off = -0.006 * size if float(point[0]) == 0.0 else 0.006 * size
                parts.setdefault(frame, []).append(transformed(plate, rotation_taking(0, ex), pt + off * ex))
        if len(bases) == 2 and bases[0][0] == bases[1][0]:
            frame, a, ex, down = bases[0]
            bpt = bases[1][1]
            mid = 0.5 * (a + bpt)
            span = float(np.linalg.norm(bpt - a)) + 0.1 * size
            bed = box_mesh((span, 0.1 * size, 0.01 * size), colour=MARKER_COLOUR)
            Rb = rotation_taking(0, ex)
            Rb = Rb @ _align_z(Rb, -down)
            parts[frame].append(transformed(bed, Rb, mid + 0.005 * size * down))
        for frame, ps in parts.items():
            cmds.append(mesh_object(f"{node(frame)}/supports-{name}", merged(ps), shininess=10))
    # joint markers
    world0 = {r["name"]: np.asarray(results[r["name"]].position[0], float)
              + r["mesh"].vertices @ np.asarray(results[r["name"]].rotation[0]).T for r in raw}
    for name, jr in results.joints.items():
        if name not in frames:
            continue
        parts = []
        if jr.type == "revolute":
            axis = np.asarray(jr.axis, float)
            if jr.child in world0:
                s = to_frame(name, world0[jr.child]) @ axis
                a, b = s.min() - 0.08 * (s.max() - s.min()), s.max() + 0.08 * (s.max() - s.min())
                if b - a < 0.1 * size:
                    a, b = -0.08 * size, 0.08 * size
            else:
                a, b = -0.15 * size, 0.15 * size
            line = tube_mesh(max(b - a, 1e-6), 0.004 * size, n_along=1, n_around=12,
                             stripe=False, colour=AXIS_COLOUR)
            parts.append(transformed(line, rotation_taking(0, axis), a * axis))
        elif jr.type == "prismatic":
            axis = np.asarray(jr.axis, float)
            drop = to_frame(name, np.array([[p0[name][0], p0[name][1], lower[2] - 0.12 * size]]))[0]
            Rm = rotation_taking(0, axis)
            bar = tube_mesh(0.16 * size, 0.008 * size, n_along=1, n_around=12, stripe=False,
                            colour=MARKER_COLOUR)
            parts.append(transformed(bar, Rm, drop - 0.08 * size * axis))
            for sgn in (-1.0, 1.0):
                tip = cone_mesh(0.04 * size, 0.02 * size, colour=MARKER_COLOUR)
                parts.append(transformed(tip, rotation_taking(2, sgn * axis),
                                         drop + sgn * 0.12 * size * axis))
        elif jr.type == "free":
            for k, colour in enumerate(((0.85, 0.2, 0.2), (0.2, 0.7, 0.2), (0.2, 0.3, 0.9))):
                e = np.eye(3)[k]
                arm = tube_mesh(0.1 * size, 0.004 * size, n_along=1, n_around=8, stripe=False,
                                colour=colour)
                parts.append(transformed(arm, rotation_taking(0, e), np.zeros(3)))
        else:   # fixed
            parts.append(box_mesh((0.02 * size,) * 3, colour=MARKER_COLOUR))
        if parts:
            cmds.append(mesh_object(f"{ROOT}/joints/{name}/marker", merged(parts), shininess=10))
    return cmds


def _frames_along(d: np.ndarray) -> np.ndarray:
    """Rotations (n, 3, 3) whose x axis is along d (n, 3) (identity where d vanishes)."""
    out = np.tile(np.eye(3), (len(d), 1, 1))
    for k, v in enumerate(d):
        if np.linalg.norm(v) > 1e-12:
            out[k] = rotation_taking(0, v)
    return out


def element_markers(results, idx, scale, size, shown, play_times):
    """(commands, tracks) of the recorded points, force elements and constraints."""
    cmds, tracks = [], []
    r_pt = 0.012 * size
    for name, p in results.points.items():
        path = f"{ROOT}/points/{name}"
        b = results.bodies.get(p.body)
        # the displacement history is stored; place the point on the exaggerated material
        if b is not None:
            local = np.asarray(p.at, float)[None, :] + scale * np.nan_to_num(p.displacement[idx])
            pos = b.position[idx] + np.einsum("nij,nj->ni", b.rotation[idx], local)
        else:
            pos = np.nan_to_num(p.position[idx])
        cmds.append(mesh_object(path, sphere_mesh(r_pt, colour=POINT_COLOUR), shininess=30))
        tracks.append(node_track(path, play_times, shown(np.nan_to_num(pos)), np.tile(np.eye(3), (len(idx), 1, 1))))
    for name, fr in results.forces.items():
        path = f"{ROOT}/forces/{name}"
        if len(fr.anchors) == 2:
            p1 = np.nan_to_num(anchor_positions(results, fr.anchors[0], idx, scale))
            p2 = np.nan_to_num(anchor_positions(results, fr.anchors[1], idx, scale))
            p1s, p2s = shown(p1), shown(p2)
            d = p2s - p1s
            length = np.linalg.norm(d, axis=1)
            scl = np.stack([np.maximum(length, 1e-9), np.ones_like(length), np.ones_like(length)], axis=1)
            if fr.type == "spring_damper":
                mesh = coil_mesh(colour=SPRING_COLOUR, coil_radius=0.02 * size, wire_radius=0.003 * size)
            else:                     # bushing: a thick link to a block (the housing) at point 2
                mesh = tube_mesh(1.0, 0.012 * size, n_along=1, n_around=12, stripe=False, colour=SPRING_COLOUR)
                cmds.append(mesh_object(f"{path}-housing", box_mesh((0.03 * size,) * 3, colour=MARKER_COLOUR)))
                tracks.append(node_track(f"{path}-housing", play_times, p2s, np.tile(np.eye(3), (len(idx), 1, 1))))
            cmds.append(mesh_object(path, mesh, shininess=20))
            tracks.append(node_track(path, play_times, p1s, _frames_along(d), scl))
        elif len(fr.anchors) == 1:
            p1s = shown(np.nan_to_num(anchor_positions(results, fr.anchors[0], idx, scale)))
            vec = np.nan_to_num(fr.force[idx] if fr.type == "force" else fr.torque[idx])
            arrow = merged([transformed(tube_mesh(0.07 * size, 0.004 * size, n_along=1, n_around=8,
                                                  stripe=False, colour=FORCE_COLOUR), np.eye(3),
                                        [-0.1 * size, 0, 0]),
                            transformed(cone_mesh(0.03 * size, 0.012 * size, colour=FORCE_COLOUR,
                                                  tip_at_origin=False), rotation_taking(2, [1, 0, 0]),
                                        [-0.03 * size, 0, 0])])
            cmds.append(mesh_object(path, arrow, shininess=20))
            tracks.append(node_track(path, play_times, p1s, _frames_along(vec)))
    for name, cr in results.constraints.items():
        path = f"{ROOT}/constraints/{name}"
        p1 = shown(np.nan_to_num(anchor_positions(results, cr.anchors[0], idx, scale)))
        p2 = shown(np.nan_to_num(anchor_positions(results, cr.anchors[1], idx, scale)))
        cmds.append(mesh_object(f"{path}/1", sphere_mesh(1.3 * r_pt, colour=CONSTRAINT_COLOUR), shininess=30))
        cmds.append(mesh_object(f"{path}/2", box_mesh((1.6 * r_pt,) * 3, colour=CONSTRAINT_COLOUR), shininess=30))
        eye = np.tile(np.eye(3), (len(idx), 1, 1))
        tracks.append(node_track(f"{path}/1", play_times, p1, eye))
        tracks.append(node_track(f"{path}/2", play_times, p2, eye))
    return cmds, tracks
