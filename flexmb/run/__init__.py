"""The time run: ``engine.simulate`` (prepare, estimate, integrate, measure), ``budget`` (the pre-run cost
estimate), ``measure`` and ``collect`` (the outputs of the samples), ``describe`` (drawings and warnings) and
``output`` (the run's files: results.h5, summary.json, plots, the animation page)."""
from __future__ import annotations

from .._lazy import submodule_getattr  # noqa: E402

__getattr__ = submodule_getattr(__name__, __path__)
