"""Shape functions of flexible bodies. ``SHAPES`` maps the key under a body's ``shapes:`` to its shape
set class; a new family (finite-element beams, reduced solids) is one file registering itself."""
from __future__ import annotations

from ..registry import Registry
from .base import Coordinate, CoordinateKind, ShapeSet  # noqa: F401

SHAPES: Registry = Registry("shape set")

from .beam_modes import AxialMode, BeamShapeSet, BendingMode, SectionProperties, axial_mode, beta_length, bending_mode, section_properties

from . import beam_fe, fe_solid as solid  # noqa: E402, F401  (register beam_fe, fe_solid)


def shape_set(spec) -> ShapeSet:
    """The shape set of a flexible ``BodySpec`` (its ``shapes`` description, geometry, material)."""
    return SHAPES[spec.shapes.type_name](spec.shapes, spec.geometry, spec.material)


__all__ = ["SHAPES", "AxialMode", "BeamShapeSet", "BendingMode", "Coordinate", "CoordinateKind",
           "SectionProperties", "ShapeSet", "axial_mode", "beta_length", "bending_mode",
           "section_properties", "shape_set"]

from .._lazy import submodule_getattr  # noqa: E402

__getattr__ = submodule_getattr(__name__, __path__)
