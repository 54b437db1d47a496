"""Primitive checks of raw YAML values for the scenario validator.

Each check reports a problem through the context (``report(path, msg, key=...)``) and
returns None on failure, so that validation goes on and collects every problem.
"""
from __future__ import annotations

import difflib
import re

import numpy as np

from ..description.units import Kind, expected, show_text, show_value, to_si

NAME = re.compile(r"[A-Za-z_][A-Za-z0-9_\-]*\Z")
"""The one pattern of every name a scenario gives (bodies, joints, force elements, constraints, recorded
points): it becomes an HDF5 group (``/forces/<name>``), a file name (``plots/<name>_...png``) and a
``--set`` key segment, so no '/', '.', '..', space or control character, and not empty."""

NAME_RULE = "letters, digits, '_' or '-', starting with a letter or '_'"

SCENARIO_NAME = re.compile(r"[A-Za-z0-9_][A-Za-z0-9_.\-]*\Z")
"""A scenario's ``name``: the output folder's name (a '.' allowed inside, never first: no '..')."""


def valid_name(name) -> bool:
    """Whether ``name`` is a valid name of a body, joint, force element, constraint or point (``NAME``)."""
    return isinstance(name, str) and NAME.match(name) is not None


MAX_COUNT = 100_000
"""Largest count a scenario may give (modes, elements, cells along one direction): a billion elements
would be allocated at load time (the nodes of a beam's elements) before any memory estimate could refuse it."""

ABSENT = object()
"""Marks a key that is not in its mapping (distinct from an explicit ``null``)."""

_AXES = {"x": (1.0, 0.0, 0.0), "y": (0.0, 1.0, 0.0), "z": (0.0, 0.0, 1.0)}
_AXES.update({"-" + k: tuple(-c for c in v) for k, v in list(_AXES.items())})
_AXES.update({"+" + k: v for k, v in list(_AXES.items()) if not k.startswith("-")})
_AXIS_NAMES = "x, y, z, -x, -y, -z"


def suggest(word, valid) -> str | None:
    if not isinstance(word, str):
        return None
    close = difflib.get_close_matches(word, [str(v) for v in valid], n=1, cutoff=0.6)
    return close[0] if close else None


def unknown_message(what: str, word, valid, label: str = "valid") -> str:
    """``unknown key 'spped'; did you mean 'speed'? valid keys: speed, ...``"""
    valid = [str(v) for v in valid]
    close = suggest(word, valid)
    hint = f"; did you mean '{close}'? " if close else "; "
    shown = f"'{show_text(word)}'" if isinstance(word, str) else show_value(word)
    return f"unknown {what} {shown}{hint}{label}: {', '.join(valid) or '(none)'}"


class Checker:
    """Primitive checks; ``ctx.report(path, msg, key=False)`` records a problem."""

    def __init__(self, ctx, broken: set = frozenset()):
        self.ctx = ctx
        self.broken = broken

    # ---- primitive checks (each reports and returns None on failure)

    def err(self, path, msg, *, key=False):
        self.ctx.report(path, msg, key=key)

    def warn(self, path, msg):
        """Record a warning (the scenario loads; ``Scenario.warnings`` carries it to the run)."""
        self.ctx.warn(path, msg)

    def mapping(self, path, value, allowed, required=(), *, none_ok=False, unknown=None):
        """Check a mapping's keys; returns the dict (or None if not a mapping)."""
        if value is None and none_ok:
            return {}
        if not isinstance(value, dict):
            keys = ", ".join(allowed)
            self.err(path, f"expected a mapping (keys: {keys}), got {show_value(value)}")
            return None
        for k in value:
            if k not in allowed:
                if unknown is not None:
                    unknown(path + (k,), k)
                else:
                    self.err(path + (k,), unknown_message("key", k, allowed, "valid keys"), key=True)
        for k in required:
            if k not in value:
                self.missing(path, k)
        return value

    def listed(self, path, value, what):
        """A list (an absent key: the empty tuple) of items described by ``what``; None (reported) if not a list."""
        if value is ABSENT:
            return ()
        if not isinstance(value, list):
            self.err(path, f"expected a list of {what}, got {show_value(value)}")
            return None
        return value

    def exactly_one(self, path, given, options) -> bool:
        """Whether exactly one of ``options`` was given (``given``: the keys present among them); else reported."""
        given = [k for k in given if k in options]       # an unknown key is reported by ``mapping``
        if len(given) == 1:
            return True
        self.err(path, f"expected exactly one of {', '.join(options)}, got {' and '.join(given) if given else 'none'}")
        return False

    def missing(self, path, key):
        self.err(path, f"missing required key '{key}'", key=True)

    def names_mapping(self, path, value, what, *, none_ok=False, non_empty=False):
        if value is None and none_ok:
            return {}
        if not isinstance(value, dict) or (non_empty and not value):
            self.err(path, f"expected a mapping of {what} names, got {show_value(value)}")
            return None
        return value

    def check_name(self, path, name, what: str) -> bool:
        """Whether the name ``name`` (a key at ``path``) of a ``what`` follows ``NAME``; else reported."""
        if valid_name(name):
            return True
        self.err(path, f"expected a {what} name of {NAME_RULE}, got {show_value(name)}", key=True)
        return False

    def qty(self, path, value, kind, *, check=None, default=ABSENT):
        if value is ABSENT:
            return None if default is ABSENT else default
        try:
            x = to_si(value, kind)
        except ValueError as e:
            self.err(path, str(e))
            return None
        bad = ((check == "positive" and not x > 0) or (check == "nonnegative" and not x >= 0))
        if bad:
            self.err(path, f"expected {expected(kind, check)}, got {show_value(value)}")
            return None
        return x

    def vector(self, path, value, kind, *, default=ABSENT, n=3):
        if value is ABSENT:
            return None if default is ABSENT else default
        if not isinstance(value, list) or len(value) != n:
            self.err(path, f"expected a list of {n} values, each {expected(kind)}, "
                           f"got {show_value(value)}")
            return None
        out = [self.qty(path + (i,), v, kind) for i, v in enumerate(value)]
        return None if any(v is None for v in out) else np.array(out, dtype=float)

    def direction(self, path, value):
        """Axis name (x, -y, ...) or a non-zero 3-vector -> unit vector (3,)."""
        if isinstance(value, str) and value.strip() in _AXES:
            return np.array(_AXES[value.strip()]) + 0.0
        if isinstance(value, list):
            v = self.vector(path, value, Kind.DIMENSIONLESS)
            if v is None:
                return None
            norm = float(np.linalg.norm(v))
            if not norm > 0:
                self.err(path, f"expected a non-zero direction vector, got {show_value(value)}")
                return None
            return v / norm + 0.0
        self.err(path, f"expected one of {_AXIS_NAMES} or a 3-vector (e.g. [0, 1, 1]), "
                       f"got {show_value(value)}")
        return None

    def choice(self, path, value, options, *, default=ABSENT):
        if value is ABSENT:
            return None if default is ABSENT else default
        opts = [str(o) for o in options]
        if isinstance(value, str) and value in opts:
            return value
        close = suggest(value, opts)
        self.err(path, f"expected one of {', '.join(opts)}, got {show_value(value)}"
                       + (f" (did you mean '{close}'?)" if close else ""))
        return None

    def integer(self, path, value, *, minimum=0, default=ABSENT):
        """A count (modes, elements, cells): an integer from ``minimum`` to ``MAX_COUNT``."""
        if value is ABSENT:
            return default
        if isinstance(value, bool) or not isinstance(value, int) or value < minimum:
            self.err(path, f"expected an integer >= {minimum}, got {show_value(value)}")
            return None
        if value > MAX_COUNT:
            self.err(path, f"expected an integer >= {minimum} and at most {MAX_COUNT}, got {show_value(value)}")
            return None
        return value

    def boolean(self, path, value, *, default=ABSENT):
        if value is ABSENT:
            return default
        if not isinstance(value, bool):
            self.err(path, f"expected true or false, got {show_value(value)}")
            return None
        return value

    def string(self, path, value, *, default=ABSENT, pattern=None, what="a string"):
        if value is ABSENT:
            return default
        if not isinstance(value, str) or (pattern is not None and not pattern.match(value)):
            self.err(path, f"expected {what}, got {show_value(value)}")
            return None
        return value

    def matrix3(self, p, value, kind):
        """One quantity (isotropic), 3 (diagonal) or 3 lists of 3 -> (3, 3) array."""
        if isinstance(value, list) and len(value) == 3 and all(isinstance(r, list) for r in value):
            rows = [self.vector(p + (i,), r, kind) for i, r in enumerate(value)]
            return None if any(r is None for r in rows) else np.array(rows)
        if isinstance(value, list):
            d = self.vector(p, value, kind)
            return None if d is None else np.diag(d)
        x = self.qty(p, value, kind)
        if x is None:
            return None
        return x * np.eye(3)
