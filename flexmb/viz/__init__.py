"""Figures and pages made from ``flexmb.Results`` (leaf layer; matplotlib and meshcat imported
lazily): ``plot_results`` (PNG time histories), ``write_animation`` (``animation.html``, a
self-contained meshcat page), ``flexmb.viz.live`` (``flexmb view``: a local meshcat server)."""
from __future__ import annotations

from .animation import write_animation
from .plots import plot_results

__all__ = ["plot_results", "write_animation"]

from .._lazy import submodule_getattr  # noqa: E402

__getattr__ = submodule_getattr(__name__, __path__)
