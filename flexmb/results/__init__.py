"""What a run gives: the result objects and the results file (``data``: ``Results`` and its parts, results.h5),
and the surface meshes bodies are drawn with (``surface``).

``from flexmb.results import Results`` (and the other result classes) works as before the layout of 0.7."""
from __future__ import annotations

from .data import ENERGY_KEYS, Anchor, BodyResult, ConstraintResult, Drawing, ForceResult, JointResult, PointResult, Results

from .._lazy import submodule_getattr  # noqa: E402

__getattr__ = submodule_getattr(__name__, __path__)
