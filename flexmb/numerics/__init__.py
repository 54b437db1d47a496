"""Numerical building blocks below the model: rotations (SO(3) maps), quadrature rules over beam sections and
volumes, and finite-element meshes (generators and readers for solid bodies)."""
from __future__ import annotations

from .._lazy import submodule_getattr  # noqa: E402

__getattr__ = submodule_getattr(__name__, __path__)
