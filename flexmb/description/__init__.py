"""What a scenario is, in SI units: the frozen dataclasses of the description (``spec``), the keys the extension
points declare (``schema``), the units and their conversion (``units``), and the time signals of loads
(``signals``). Everything below the loader (``flexmb.scenario``) and above nothing but ``errors``: every layer may
use it; units never pass below it as text."""
from __future__ import annotations

from .._lazy import submodule_getattr  # noqa: E402

__getattr__ = submodule_getattr(__name__, __path__)
