"""Figures and pages made from ``flexmb.Results`` (leaf layer; matplotlib imported lazily)."""
from __future__ import annotations

from .animation import write_animation_placeholder
from .plots import plot_results

__all__ = ["plot_results", "write_animation_placeholder"]
