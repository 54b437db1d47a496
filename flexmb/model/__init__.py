"""The model and its equations: ``build`` (a Scenario -> the frozen description of bodies, joints, markers,
elements, constraints, drivers), ``prepare`` (built, bound to its consistent initial state, frozen), ``dynamics``
(the equations of motion evaluated into a workspace), ``initial`` (consistent initial states), ``system`` (the
first-order problem a solver integrates) and ``problem`` (what a solver is handed)."""
from __future__ import annotations

from .._lazy import submodule_getattr  # noqa: E402

__getattr__ = submodule_getattr(__name__, __path__)
