"""Scenario loader: YAML file (+ model includes, + ``--set`` overrides) -> validated ``Scenario``.

Stages, each handing plain Python objects to the next:

1. read the scenario file into a tree of dicts/lists/scalars plus a side table of source
   marks (``yamlsrc``);
2. deep-merge each ``bodies.<name>.model`` file under the body's own keys (scenario wins;
   ``geometry.section`` is replaced whole, as it picks one of circle | annulus);
   the model path is relative to the file that holds the ``model:`` key (to the current
   directory for a ``--set bodies.<name>.model=...``); a model file may not itself contain
   ``model:`` (one level only);
3. apply the overrides by dotted key path (values parsed as YAML);
4. validate everything, converting quantities to SI with ``flexmb.description.units``, collecting every
   problem; raise one ``ScenarioError`` listing them (``file:line:col: key.path: ...``),
   or return the frozen ``Scenario``.
"""
from __future__ import annotations

import dataclasses
import os
import re
from collections.abc import Mapping

import yaml

from ..errors import ScenarioError
from ..files.inputs import YAML_LIMIT, InputFileError, read_bytes
from ..description.units import show_text, show_value
from ..description.spec import Scenario
from .validate import TOP_KEYS, Validator
from .yamlsrc import Mark, YamlSourceError, parse_text

__all__ = ["load_scenario"]

Path = tuple


def load_scenario(path, overrides=None) -> Scenario:
    """Load, merge and validate a scenario file.

    Parameters
    ----------
    path : str or os.PathLike
        The scenario YAML file; messages name it as given.
    overrides : dict or list of str, optional
        ``{dotted.key.path: yaml_text}`` or ``["KEY=VALUE", ...]`` (the CLI's ``--set``).
        Values are parsed as YAML (``[y]`` is a list, ``10000 rpm`` a string); non-string
        values in a dict are used as they are. A path may reach into a body's model keys
        (the model is merged first) and may create keys that did not exist. Coordinate
        names keep their dot: ``initial.shaft.q_f.y.1=1 mm``.

    Returns
    -------
    Scenario
        Everything in SI units (m, s, rad, rad/s, Hz, Pa, kg/m^3, kg, kg m^2).

    Raises
    ------
    ScenarioError
        One line per problem, every problem found:
        ``FILE:LINE:COL: key.path: expected ..., got ...`` (``--set KEY: ...`` for
        override values). Also for unreadable files and YAML syntax errors.
    """
    source = os.fspath(path)
    ctx = _Context(source)
    ovs = _parse_overrides(overrides, ctx)
    try:
        text = _read_yaml(source, "a scenario file", ctx)
    except InputFileError as e:
        raise ScenarioError([f"{show_text(source)}: cannot read scenario file: {e}"] + ctx.lines()) from None
    try:
        tree, marks = parse_text(text, file=source)
    except YamlSourceError as e:
        raise ScenarioError([_one_line(x) for x in e.problems] + ctx.lines()) from None
    if not isinstance(tree, dict):
        got = "an empty file" if tree is None else show_value(tree)
        raise ScenarioError([f"{source}:1:1: expected a mapping of scenario keys "
                             f"({', '.join(TOP_KEYS)}), got {got}"] + ctx.lines())
    tree = _plain_copy(tree)
    ctx.marks = marks

    early = [o for o in ovs if _is_model_override(o[1])]
    for key, segs, value, vmarks in early:
        _apply_override(tree, marks, key, segs, value, vmarks, ctx)
    broken = _include_models(tree, ctx)
    for key, segs, value, vmarks in ovs:
        if not _is_model_override(segs):
            _apply_override(tree, marks, key, segs, value, vmarks, ctx)

    scenario = Validator(ctx, broken).scenario(tree)
    if ctx.problems:
        raise ScenarioError(ctx.lines())
    check_complete(tree, scenario, source)
    resolved = yaml.dump(tree, Dumper=getattr(yaml, "CSafeDumper", yaml.SafeDumper), sort_keys=False,
                         allow_unicode=True)
    return _replace(scenario, source=source, resolved_yaml=resolved, inputs=ctx.input_files(),
                    warnings=tuple(_one_line(w) for w in ctx.warnings))


# --------------------------------------------------------------------------- nothing dropped

class LoaderBug(AssertionError):
    """An entry of the scenario file vanished from the ``Scenario`` without a problem reported: a bug in
    flexmb's validator (not bad input), so the CLI's 'internal error' (exit 1), never a silent run."""


def _names(x) -> list:
    return list(x) if isinstance(x, dict) else []


def check_complete(tree: dict, sc: Scenario | None, source: str = "the scenario") -> None:
    """The loader's invariant, checked after a validation that reported no problem: every body, joint,
    driver, constraint, force element, recorded point and initial state named in the (merged) tree, and
    every top-level section given, is in the ``Scenario``. Raises ``LoaderBug`` naming what is missing."""
    if sc is None:
        raise LoaderBug("flexmb bug: the scenario validator returned nothing and reported no problem")
    lost = []

    def same(group, given, kept):
        lost.extend(f"{group}.{n}" for n in given if n not in kept)

    same("bodies", _names(tree.get("bodies")), sc.bodies)
    same("joints", _names(tree.get("joints")), sc.joints)
    same("drivers", _names(tree.get("drivers")), sc.drivers)
    same("constraints", _names(tree.get("constraints")), sc.constraints)
    same("forces", _names(tree.get("forces")), sc.forces)
    outputs = tree.get("outputs")
    same("outputs.points", _names(outputs.get("points")) if isinstance(outputs, dict) else [],
         sc.outputs.points if sc.outputs is not None else {})
    same("initial", _names(tree.get("initial")), {**sc.initial_bodies, **sc.initial_joints})
    for key, kept in (("solver", sc.solver), ("outputs", sc.outputs), ("gravity", sc.gravity),
                      ("modes", sc.modes)):
        if tree.get(key) is not None and kept is None:
            lost.append(key)
    if lost:
        raise LoaderBug(f"flexmb bug: {', '.join(lost)} given in {show_text(source)} but dropped by the "
                        f"validator without a problem reported")


# --------------------------------------------------------------------------- helpers

def _one_line(text: str) -> str:
    return text if text.isprintable() else show_text(text, limit=max(len(text), 1) * 8)


def _read_yaml(path: str, what: str, ctx) -> str:
    """The text of a scenario or model file (a regular file of at most ``YAML_LIMIT`` bytes, UTF-8),
    recorded in ``ctx.inputs``; ``InputFileError`` (one line) otherwise."""
    data = read_bytes(path, what, YAML_LIMIT)
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as e:
        raise InputFileError(f"expected {what} in UTF-8 text, got the byte 0x{data[e.start]:02x} at offset "
                             f"{e.start}") from None
    ctx.read(path, data)
    return text


def _replace(sc: Scenario, **kw) -> Scenario:
    return dataclasses.replace(sc, **kw)


def _plain_copy(x):
    """Copy a YAML tree, un-sharing aliased sub-trees (so edits to one place stay there)."""
    if isinstance(x, dict):
        return {k: _plain_copy(v) for k, v in x.items()}
    if isinstance(x, list):
        return [_plain_copy(v) for v in x]
    return x


def _dotted(path: Path) -> str:
    return ".".join(str(p) for p in path)


def _is_model_override(segs) -> bool:
    return len(segs) == 3 and segs[0] == "bodies" and segs[2] == "model"


class _Context:
    """Marks side table plus the collected problems (sorted by file and position)."""

    def __init__(self, source: str):
        self.source = source
        self.marks: dict[Path, Mark] = {}
        self.problems: list[tuple[tuple, str]] = []
        self._files: dict[str, int] = {source: 0}
        self.inputs: dict[str, str] = {}
        self.warnings: list[str] = []

    def read(self, path: str, content) -> None:
        """Record a file the scenario read (``content``: its text or bytes), by its SHA-256."""
        import hashlib
        data = content.encode("utf-8") if isinstance(content, str) else content
        self.inputs[os.path.abspath(path)] = hashlib.sha256(data).hexdigest()

    def input_files(self) -> tuple:
        """((absolute path, sha256), ...) of every file read, sorted by path."""
        return tuple(sorted(self.inputs.items()))

    def _rank(self, file: str | None, line: int, col: int) -> tuple:
        if file is None:
            return (10**9, 0, 0, len(self.problems))
        r = self._files.setdefault(file, len(self._files))
        return (r, line, col, len(self.problems))

    def mark_of(self, path: Path) -> tuple[Mark, Path]:
        p = tuple(path)
        while p and p not in self.marks:
            p = p[:-1]
        return self.marks.get(p, Mark(self.source, 1, 1)), p

    def report(self, path: Path, msg: str, *, key: bool = False) -> None:
        """Record a problem about the value at ``path`` (at its key's position if ``key``)."""
        path = tuple(path)
        mark, found = self.mark_of(path)
        use_key = key and found == path and mark.key_line is not None
        loc = mark.where(key=use_key)
        dotted = _dotted(path)
        if mark.override is not None and dotted == mark.override or not dotted:
            text = f"{loc}: {msg}"
        else:
            text = f"{loc}: {dotted}: {msg}"
        if mark.override is not None:
            rank = self._rank(None, 0, 0)
        elif use_key:
            rank = self._rank(mark.file, mark.key_line, mark.key_col)
        else:
            rank = self._rank(mark.file, mark.line, mark.col)
        self.problems.append((rank, text))

    def warn(self, path: Path, msg: str) -> None:
        """Record a warning about the value at ``path`` (``file:line:col: key.path: msg``)."""
        n = len(self.problems)
        self.report(path, msg)
        self.warnings.append(self.problems.pop(n)[1])

    def raw(self, text: str, file: str | None = None, line: int = 0, col: int = 0) -> None:
        """Record an already formatted problem line."""
        self.problems.append((self._rank(file, line, col), text))

    def lines(self) -> list[str]:
        """The problems in file order, each one printable line (a safety net: a message that quotes a
        name or path with a newline or control character in it keeps to its line)."""
        return [_one_line(t) for _, t in sorted(self.problems, key=lambda p: p[0])]


# --------------------------------------------------------------------------- overrides

def _parse_overrides(overrides, ctx: _Context) -> list:
    """-> list of (key, segments, value, marks relative to the value)."""
    if overrides is None:
        return []
    if isinstance(overrides, Mapping):
        items = [(str(k), v) for k, v in overrides.items()]
    else:
        if isinstance(overrides, str):
            overrides = [overrides]
        items = []
        for item in overrides:
            if not isinstance(item, str) or "=" not in item:
                ctx.raw(f"--set {show_value(item)}: expected KEY=VALUE "
                        f"(e.g. drivers.spin.speed='10000 rpm')")
                continue
            k, v = item.split("=", 1)
            items.append((k, v))
    out = []
    for key, value in items:
        key = key.strip()
        segs = key.split(".")
        if not key or any(not s for s in segs):
            ctx.raw(f"--set {show_value(key)}: expected a dotted key path "
                    f"(e.g. drivers.spin.speed)")
            continue
        if isinstance(value, str):
            try:
                tree, vmarks = parse_text(value, file="--set", override=key)
            except YamlSourceError as e:
                for line in e.problems:
                    ctx.raw(line)
                continue
        else:
            tree, vmarks = _plain_copy(value), {(): Mark("--set", 1, 1, override=key)}
        out.append((key, segs, tree, vmarks))
    return out


def _install(marks: dict, path: Path, vmarks: dict) -> None:
    n = len(path)
    for p in [p for p in marks if p[:n] == path]:
        del marks[p]
    for rel, m in vmarks.items():
        marks[path + rel] = m


def _apply_override(tree: dict, marks: dict, key: str, segs: list, value, vmarks: dict,
                    ctx: _Context) -> None:
    """Set ``value`` at the dotted ``key`` (segments ``segs``). At each mapping the longest
    run of segments that is an existing key is taken (so ``y.1`` stays one key); a new key
    takes one segment, joined with following all-digit segments (``y`` + ``1`` -> ``y.1``)."""
    omark = Mark("--set", 1, 1, override=key)
    node, path, i = tree, (), 0
    while True:
        if isinstance(node, dict):
            j = next((j for j in range(len(segs), i, -1) if ".".join(segs[i:j]) in node), None)
            if j is None:
                rest, k = [], i
                while k < len(segs):
                    e = k + 1
                    while e < len(segs) and segs[e].isdigit():
                        e += 1
                    rest.append(".".join(segs[k:e]))
                    k = e
                for s in rest[:-1]:
                    node[s] = {}
                    path += (s,)
                    marks[path] = omark
                    node = node[s]
                node[rest[-1]] = value
                _install(marks, path + (rest[-1],), vmarks)
                return
            k = ".".join(segs[i:j])
            if j == len(segs):
                node[k] = value
                _install(marks, path + (k,), vmarks)
                return
            if node[k] is None:
                node[k] = {}
            node, path, i = node[k], path + (k,), j
        elif isinstance(node, list):
            s = segs[i]
            if not s.isdigit() or int(s) >= len(node):
                ctx.raw(f"--set {key}: {_dotted(path)} is a list of {len(node)} items; "
                        f"expected an index 0..{len(node) - 1}, got '{s}'")
                return
            idx = int(s)
            if i + 1 == len(segs):
                node[idx] = value
                _install(marks, path + (idx,), vmarks)
                return
            if node[idx] is None:
                node[idx] = {}
            node, path, i = node[idx], path + (idx,), i + 1
        else:
            ctx.raw(f"--set {key}: cannot set a key inside {_dotted(path)}: "
                    f"expected a mapping there, got {show_value(node)}")
            return


# --------------------------------------------------------------------------- model includes

def _include_models(tree: dict, ctx: _Context) -> set:
    """Merge each body's model file under the body's keys; returns the names of bodies
    whose model could not be loaded (not validated further)."""
    broken: set = set()
    bodies = tree.get("bodies")
    if not isinstance(bodies, dict):
        return broken
    marks = ctx.marks
    for name, body in bodies.items():
        if not isinstance(body, dict) or "model" not in body:
            continue
        p = ("bodies", name, "model")
        rel = body.pop("model")
        if not isinstance(rel, str) or not rel.strip():
            ctx.report(p, f"expected the path of a model file (e.g. '../models/shaft.yaml'), "
                          f"got {show_value(rel)}")
            broken.add(name)
            continue
        mark = marks[p]
        base = "" if mark.override is not None else os.path.dirname(mark.file)
        file_path = os.path.join(base, rel)
        display = os.path.normpath(file_path)
        try:
            text = _read_yaml(file_path, "a model file", ctx)
        except InputFileError as e:
            ctx.report(p, f"cannot read model file {show_value(rel)} ({show_text(display)}): {e}")
            broken.add(name)
            continue
        try:
            mtree, mmarks = parse_text(text, file=display)
        except YamlSourceError as e:
            for line in e.problems:
                ctx.raw(line, display, *_line_col(line))
            broken.add(name)
            continue
        if not isinstance(mtree, dict):
            got = "an empty file" if mtree is None else show_value(mtree)
            ctx.raw(f"{display}:1:1: expected a mapping of body keys "
                    f"(kind, geometry, material, shapes, ...), got {got}", display, 1, 1)
            broken.add(name)
            continue
        if "model" in mtree:
            m = mmarks[("model",)]
            ctx.raw(f"{display}:{m.key_line}:{m.key_col}: bodies.{name}.model: a model file "
                    f"cannot include "
                    f"another model (only one level of 'model:' is supported)",
                    display, m.key_line, m.key_col)
            broken.add(name)
            continue
        bodies[name] = _merge(_plain_copy(mtree), body, mmarks, marks, ("bodies", name), ())
    return broken


def _line_col(line: str) -> tuple[int, int]:
    m = re.match(r".*?:(\d+):(\d+): ", line)
    return (int(m.group(1)), int(m.group(2))) if m else (0, 0)


_WHOLE = {("geometry", "section")}
"""Body keys that pick one alternative (circle | annulus | rectangle): replaced, never merged."""


def _merge(base: dict, over: dict, bmarks: dict, marks: dict, root: Path, rel: Path) -> dict:
    """Deep-merge ``over`` (scenario) onto ``base`` (model); sub-trees kept from the model
    get the model's marks (re-rooted under ``root``)."""
    out = {}
    for k, v in base.items():
        if k in over:
            if isinstance(v, dict) and isinstance(over[k], dict) and rel + (k,) not in _WHOLE:
                out[k] = _merge(v, over[k], bmarks, marks, root, rel + (k,))
            else:
                out[k] = over[k]
        else:
            out[k] = v
            sub = rel + (k,)
            n = len(sub)
            for p, m in bmarks.items():
                if p[:n] == sub:
                    marks[root + p] = m
    for k, v in over.items():
        if k not in base:
            out[k] = v
    return out
