"""The built-in loop closures: spherical, revolute, prismatic and fixed, each optionally ``planar``
(only the equations of motion in the plane normal to ``planar`` are imposed: for a mechanism that moves
in a plane, where the out-of-plane equations would repeat what the tree already enforces).

Equations (point 1's axes; a = axis, (a, b, c) an orthonormal triad; n = the plane's normal):
- spherical: the points coincide (3 fixed directions: x, y, z); planar: 2 directions of point 1 in
  the plane;
- revolute: the points coincide and a stays aligned (b·a2 = c·a2 = 0): 5; planar (n = a): 2;
- prismatic: point 2 stays on the line through point 1 along a (b·d = c·d = 0) and the axes keep
  their relative orientation (3 angles): 5; planar: the in-plane normal n × a (1) and the angle about
  n (1);
- fixed: coincide and keep the relative orientation: 6; planar: 2 in-plane directions and the angle
  about n: 3.
"""
from __future__ import annotations

import numpy as np

from ..numerics.rotations import orthonormal_triad
from .base import ANGLE, CONSTRAINTS, DIR1, FIXED, Closure, Equation

_WORLD = np.eye(3)
_XYZ = "xyz"


def _name(v) -> str:
    for k in range(3):
        if abs(abs(v[k]) - 1.0) < 1e-12:
            return ("-" if v[k] < 0 else "") + _XYZ[k]
    return "[" + ", ".join(f"{x:.3g}" for x in v) + "]"


def _coincide():
    return [Equation(FIXED, _WORLD[k], label=f"position {_XYZ[k]}") for k in range(3)]


def _in_plane(n):
    _, b, c = orthonormal_triad(n)
    return [Equation(DIR1, b, label=f"position along {_name(b)}"),
            Equation(DIR1, c, label=f"position along {_name(c)}")]


def _angle(u, v_axis, to2, label):
    return Equation(ANGLE, u, to2(v_axis), label=label)


def _orientation(to2):
    """Three angles that vanish when the two points keep their initial relative orientation."""
    x, y, z = _WORLD
    return [_angle(y, z, to2, "rotation about x"), _angle(z, x, to2, "rotation about y"),
            _angle(x, y, to2, "rotation about z")]


@CONSTRAINTS.register("spherical")
class Spherical(Closure):
    def build(self, to2):
        return _in_plane(self.planar) if self.planar is not None else _coincide()


@CONSTRAINTS.register("revolute")
class Revolute(Closure):
    NEEDS_AXIS = True

    @classmethod
    def check(cls, axis, planar):
        if planar is not None and axis is not None and abs(abs(axis @ planar) - 1.0) > 1e-9:
            return "a planar revolute turns about the plane's normal: expected axis parallel to planar"
        return None

    def build(self, to2):
        a, b, c = orthonormal_triad(self.axis)
        if self.planar is not None:
            return _in_plane(a)
        return _coincide() + [_angle(b, a, to2, f"tilt about {_name(c)}"),
                              _angle(c, a, to2, f"tilt about {_name(b)}")]


@CONSTRAINTS.register("prismatic")
class Prismatic(Closure):
    NEEDS_AXIS = True

    @classmethod
    def check(cls, axis, planar):
        if planar is not None and axis is not None and abs(axis @ planar) > 1e-9:
            return "a planar prismatic joint slides in the plane: expected axis perpendicular to planar"
        return None

    def build(self, to2):
        a, b, c = orthonormal_triad(self.axis)
        if self.planar is not None:
            n = self.planar / np.linalg.norm(self.planar)
            m = np.cross(n, a)
            return [Equation(DIR1, m, label=f"position along {_name(m)}"),
                    _angle(a, m, to2, f"rotation about {_name(n)}")]
        return [Equation(DIR1, b, label=f"position along {_name(b)}"),
                Equation(DIR1, c, label=f"position along {_name(c)}")] + _orientation(to2)


@CONSTRAINTS.register("fixed")
class Fixed(Closure):
    def build(self, to2):
        if self.planar is not None:
            n, b, c = orthonormal_triad(self.planar)
            return _in_plane(n) + [_angle(b, c, to2, f"rotation about {_name(n)}")]
        return _coincide() + _orientation(to2)
