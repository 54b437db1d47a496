"""Scenario description (``spec``: frozen dataclasses, SI only) and its YAML loader."""
from __future__ import annotations

from .load import load_scenario
from .spec import Scenario, coordinate_names

__all__ = ["load_scenario", "Scenario", "coordinate_names"]

from .._lazy import submodule_getattr  # noqa: E402

__getattr__ = submodule_getattr(__name__, __path__)
