"""Shape functions of flexible bodies: analytic beam modes and the shape set built from them."""
from __future__ import annotations

from .beam import (  # noqa: F401
    AxialMode,
    BeamShapeSet,
    BendingMode,
    SectionProperties,
    axial_mode,
    beta_length,
    bending_mode,
    section_properties,
)

__all__ = ["AxialMode", "BeamShapeSet", "BendingMode", "SectionProperties", "axial_mode",
           "beta_length", "bending_mode", "section_properties"]
