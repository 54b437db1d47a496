"""Bodies: the equations of one body from its description.

``BODY_KINDS`` maps a ``BodyKind`` to the function that builds (equations, shape set) from a
``BodySpec``: flexible bodies get the FFR body on their shape set (or the classical gyroscopic beam for
``formulation: classical``), rigid bodies a ``RigidBody`` from geometry and material or from mass,
centre of mass and inertia. A new kind of body is one builder registered here.
"""
from __future__ import annotations

import numpy as np

from ..errors import ModelError
from ..registry import Registry
from ..description.spec import BodyKind, BodySpec, Formulation
from .ffr import FFRBody, FFRInvariants, RigidBody

BODY_KINDS: Registry = Registry("body kind")


@BODY_KINDS.register(BodyKind.RIGID)
def _rigid(spec: BodySpec):
    if spec.inertia is not None:
        ri = spec.inertia
        return RigidBody(FFRInvariants.rigid(ri.mass, ri.com, ri.inertia)), None
    if spec.geometry is None or spec.material is None:
        raise ModelError(f"{spec.source}: bodies.{spec.name}: needs geometry and material, or mass and inertia")
    from ..numerics.quadrature import volume_rule
    pts, wts = volume_rule(spec.geometry, max_wavenumber=0.0)
    inv = FFRInvariants.from_quadrature(pts, wts, spec.material.density, np.zeros((len(wts), 3, 0)),
                                        np.zeros((0, 0)))
    return RigidBody(inv), None


@BODY_KINDS.register(BodyKind.FLEXIBLE)
def _flexible(spec: BodySpec):
    from ..shapes import shape_set
    shapes = shape_set(spec)
    if spec.formulation is Formulation.CLASSICAL:
        from .classical import ClassicalBeam
        if spec.point_masses:
            raise ModelError(f"{spec.source}: bodies.{spec.name}: point_masses are not part of the "
                             "classical formulation")
        return ClassicalBeam(shapes, damping=spec.damping), shapes
    pts, mw, S = shapes.mass_rule(spec.material.density)
    if spec.point_masses:
        at = np.array([pm.position for pm in spec.point_masses], float)
        pts = np.vstack([pts, at])
        mw = np.concatenate([mw, [pm.mass for pm in spec.point_masses]])
        S = np.concatenate([S, shapes.evaluate(at)])
    inv = FFRInvariants.from_quadrature(pts, mw, 1.0, S, shapes.stiffness(),
                                        shapes.second_order_work if shapes.has_second_order else None)
    return FFRBody(inv, damping=spec.damping), shapes


def build_body(spec: BodySpec):
    """(equations, shape set or None) of a body description."""
    return BODY_KINDS[spec.kind](spec)


__all__ = ["BODY_KINDS", "FFRBody", "FFRInvariants", "RigidBody", "build_body"]

from .._lazy import submodule_getattr  # noqa: E402

__getattr__ = submodule_getattr(__name__, __path__)
