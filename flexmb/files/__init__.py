"""Files flexmb reads and writes, as the base of every layer: ``inputs`` (regular files only, of a stated size
at most, never blocking) and ``storage`` (every file written all or nothing; the write probe; file errors as one
line)."""
from __future__ import annotations

from .._lazy import submodule_getattr  # noqa: E402

__getattr__ = submodule_getattr(__name__, __path__)
