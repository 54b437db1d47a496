"""Submodules reached as attributes: ``flexmb.analysis.modes.unbalance_response`` after a plain ``import flexmb``,
without importing a subpackage's modules until one is asked for (``flexmb --help`` and ``check`` stay light)."""
from __future__ import annotations

import importlib
import pkgutil


def submodule_getattr(package: str, path):
    """A module-level ``__getattr__`` for ``package`` (its ``__name__``, ``__path__``) that imports the submodule
    asked for, and raises AttributeError for any other name."""
    def __getattr__(name: str):
        if not name.startswith("_") and name in {m.name for m in pkgutil.iter_modules(path)}:
            return importlib.import_module(f".{name}", package)
        raise AttributeError(f"module {package!r} has no attribute {name!r}")
    return __getattr__
