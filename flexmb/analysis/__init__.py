"""Analyses of a model beyond one time run: ``modes`` (linearisation about steady spin, Campbell diagrams,
critical speeds, unbalance response) and ``sweep`` (a scenario run over a grid of values, on a local pool or Dask)."""
from __future__ import annotations

from .._lazy import submodule_getattr  # noqa: E402

__getattr__ = submodule_getattr(__name__, __path__)
