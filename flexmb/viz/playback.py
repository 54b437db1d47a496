"""How an animation plays: the limits the viewer (``flexmb.viz.scene``) draws by and the pre-run cost estimate
(``flexmb.run.budget``) counts with, kept below both so that neither imports the other.

- ``MAX_MORPH_TARGETS``: three.js r129 (meshcat 0.3.2) blends at most 8 morph targets, so a body with more
  moving coordinates is drawn with its 8 dominant shapes;
- ``KEYFRAMES_PER_SECOND`` (of played time) and ``MAX_FRAMES`` (per page);
- ``SCREEN_FREQUENCY`` (Hz): the fastest motion is slowed down to at most this on screen;
- ``nice_ceil``: the slow-motion factors are 1, 2 or 5 times a power of ten.
"""
from __future__ import annotations

import math

MAX_MORPH_TARGETS = 8
KEYFRAMES_PER_SECOND = 30.0
MAX_FRAMES = 6000
SCREEN_FREQUENCY = 2.0                             # (Hz) fastest motion on screen


def nice_ceil(x: float) -> float:
    """Smallest 1, 2 or 5 times a power of ten that is >= x (x > 0)."""
    e = math.floor(math.log10(x))
    for m in (1, 2, 5, 10):
        v = m * 10.0 ** e
        if v >= x * (1 - 1e-12):
            return float(v)
    return float(10.0 ** (e + 1))
