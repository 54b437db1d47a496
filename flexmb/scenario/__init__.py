"""The YAML loader: a scenario file (its model files, ``--set`` overrides) read, merged and validated into the
frozen description (``flexmb.description.spec.Scenario``), every problem one line with its place."""
from __future__ import annotations

from .load import load_scenario
from ..description.spec import Scenario, coordinate_names

__all__ = ["load_scenario", "Scenario", "coordinate_names"]

from .._lazy import submodule_getattr  # noqa: E402

__getattr__ = submodule_getattr(__name__, __path__)
