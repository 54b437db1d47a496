"""Loop closures: constraints between two body points (one may be the world), with Lagrange
multipliers. ``CONSTRAINTS`` maps the ``type`` of ``constraints.<name>`` to its class; a new type is
one class listing its equations (``base.Equation``) in a new file plus its import below."""
from __future__ import annotations

from .base import CONSTRAINTS, Closure, Equation  # noqa: F401
from . import closures  # noqa: F401  (registration)

__all__ = ["CONSTRAINTS", "Closure", "Equation"]

from .._lazy import submodule_getattr  # noqa: E402

__getattr__ = submodule_getattr(__name__, __path__)
