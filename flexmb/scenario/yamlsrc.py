"""YAML with source marks: plain Python trees plus a side table key path -> where it was written.

PyYAML's ``compose`` gives nodes with marks; this module turns them into plain dicts, lists
and scalars (PyYAML's safe types) and records, for every key path (a tuple of mapping keys
and list indices), the file, line and column (1-based) of the value and of its key.
Mapping keys are kept as the text the user wrote (``y.1``, ``1`` and ``on`` stay strings).

Before any node or Python object is built, the text's events are scanned once (``scan``) and refused,
one line each with ``file:line:col``, if they hold

- a tag other than YAML's standard safe ones (``SAFE_TAGS``: ``!!str``, ``!!int``, ``!!float``,
  ``!!bool``, ``!!null``, ``!!seq``, ``!!map``, ``!!timestamp`` and the non-specific ``!``):
  ``!!python/object/apply:...``, ``!!binary``, ``!!set`` or a local ``!tag`` would otherwise be
  constructed as something else or silently read as a plain value;
- more than ``MAX_NODES`` nodes once every alias is expanded (a "billion laughs" file of nested aliases
  is refused after a few thousand events, before it can grow), or nesting deeper than ``MAX_DEPTH``.
"""
from __future__ import annotations

from dataclasses import dataclass

import gc

import yaml
from yaml.constructor import ConstructorError, SafeConstructor
from yaml.nodes import MappingNode, ScalarNode, SequenceNode

Path = tuple  # of str (mapping keys) and int (list indices)


@dataclass(frozen=True)
class Mark:
    """Where a value was written. ``line``/``col`` are 1-based; ``key_line``/``key_col``
    locate the mapping key (None for list items and document roots). ``override`` is the
    dotted key of the ``--set`` option the value came from (then file/line/col are unused)."""
    file: str
    line: int
    col: int
    key_line: int | None = None
    key_col: int | None = None
    override: str | None = None

    def where(self, *, key: bool = False) -> str:
        """``file:line:col`` (of the key if ``key`` and known), or ``--set KEY``."""
        if self.override is not None:
            return f"--set {self.override}"
        if key and self.key_line is not None:
            return f"{self.file}:{self.key_line}:{self.key_col}"
        return f"{self.file}:{self.line}:{self.col}"


class YamlSourceError(Exception):
    """The text could not be read or parsed; ``problems`` holds formatted lines."""

    def __init__(self, problems: list[str]):
        self.problems = problems
        super().__init__("\n".join(problems))


def _yaml_error_line(file: str, err: yaml.YAMLError, text: str = "") -> str:
    if isinstance(err, yaml.reader.ReaderError):        # a character YAML does not allow (NUL, other controls)
        pos = int(err.position)
        line = text.count("\n", 0, pos) + 1
        col = pos - (text.rfind("\n", 0, pos) + 1) + 1
        ch = err.character
        shown = f"#x{ch:04x}" if isinstance(ch, int) else repr(ch)
        return f"{file}:{line}:{col}: invalid YAML: the character {shown} is not allowed in YAML text"
    mark = getattr(err, "problem_mark", None) or getattr(err, "context_mark", None)
    problem = getattr(err, "problem", None) or str(err)
    context = getattr(err, "context", None)
    cmark = getattr(err, "context_mark", None)
    if context and cmark is not None and mark is not None and cmark.line != mark.line:
        context += f" started at line {cmark.line + 1}, column {cmark.column + 1}"
    text = f"invalid YAML: {problem}" + (f" ({context})" if context else "")
    if mark is None:
        return f"{file}: {text}"
    return f"{file}:{mark.line + 1}:{mark.column + 1}: {text}"


def _scan_events(events, where, problems: list) -> None:
    count = 0
    sizes: dict[str, int] = {}              # anchor -> nodes it stands for
    open_: list[tuple[str | None, int]] = []  # per open collection: (its anchor, the count before it)
    for ev in events:
        if isinstance(ev, yaml.AliasEvent):
            count += sizes.get(ev.anchor, 1)   # an alias of an open anchor is recursive (the builder says so)
        elif isinstance(ev, (yaml.ScalarEvent, yaml.SequenceStartEvent, yaml.MappingStartEvent)):
            tag = ev.tag
            if tag is not None and tag not in SAFE_TAGS and len(problems) < 20:
                problems.append(f"{where(ev)}: unsupported YAML tag '{_shown_tag(tag)}': expected a plain "
                                f"value (tags other than the standard !!str, !!int, !!float, !!bool, !!null, "
                                f"!!seq, !!map, !!timestamp are not read)")
            if isinstance(ev, yaml.ScalarEvent):
                count += 1
                if ev.anchor is not None:
                    sizes[ev.anchor] = 1
            else:
                open_.append((ev.anchor, count))
                count += 1
                if len(open_) > MAX_DEPTH:
                    raise YamlSourceError([f"{where(ev)}: expected YAML nested at most {MAX_DEPTH} levels "
                                           f"deep, got deeper"])
        elif isinstance(ev, (yaml.SequenceEndEvent, yaml.MappingEndEvent)):
            anchor, before = open_.pop()
            if anchor is not None:
                sizes[anchor] = count - before
        if count > MAX_NODES:
            raise YamlSourceError([f"{where(ev)}: expected at most {MAX_NODES} YAML values (lists, mappings "
                                   f"and scalars, each alias counted as what it repeats), got more: a file this "
                                   f"large (or aliases nested this deep) is not a scenario"])


class _Builder:
    def __init__(self, file: str, override: str | None):
        self.file = file
        self.override = override
        self.marks: dict[Path, Mark] = {}
        self.problems: list[str] = []
        self._ctor = SafeConstructor()
        self._active: set[int] = set()

    def mark(self, node, key_node=None) -> Mark:
        s = node.start_mark
        if key_node is None:
            return Mark(self.file, s.line + 1, s.column + 1, override=self.override)
        k = key_node.start_mark
        return Mark(self.file, s.line + 1, s.column + 1, k.line + 1, k.column + 1,
                    override=self.override)

    def where(self, node) -> str:
        if self.override is not None:
            return f"--set {self.override}"
        return f"{self.file}:{node.start_mark.line + 1}:{node.start_mark.column + 1}"

    def build(self, node, path: Path, key_node=None):
        self.marks[path] = self.mark(node, key_node)
        if id(node) in self._active:
            self.problems.append(f"{self.where(node)}: recursive YAML alias is not supported")
            return None
        if isinstance(node, ScalarNode):
            try:
                return self._ctor.construct_object(node, deep=True)
            except ConstructorError as e:
                self.problems.append(f"{self.where(node)}: unsupported YAML value: {e.problem}")
                return None
            except ValueError as e:            # e.g. an integer of more than 4300 digits
                from ..description.units import show_value
                self.problems.append(f"{self.where(node)}: expected a number of at most 4300 digits or a "
                                     f"string, got {show_value(node.value)} ({str(e).split(':')[0]})")
                return None
        self._active.add(id(node))
        try:
            if isinstance(node, SequenceNode):
                return [self.build(item, path + (i,)) for i, item in enumerate(node.value)]
            if isinstance(node, MappingNode):
                return self._mapping(node, path)
        finally:
            self._active.discard(id(node))
        raise TypeError(f"unexpected YAML node {node!r}")  # pragma: no cover

    def _mapping(self, node, path: Path) -> dict:
        try:
            self._ctor.flatten_mapping(node)  # resolves '<<' merge keys
        except ConstructorError as e:
            self.problems.append(f"{self.where(node)}: invalid YAML merge: {e.problem}")
        out: dict = {}
        for key_node, value_node in node.value:
            if not isinstance(key_node, ScalarNode):
                self.problems.append(f"{self.where(key_node)}: mapping keys must be plain names")
                continue
            key = key_node.value
            if key in out:
                dotted = ".".join(str(p) for p in path + (key,))
                self.problems.append(f"{self.where(key_node)}: {dotted}: duplicate key '{key}'")
            out[key] = self.build(value_node, path + (key,), key_node)
        return out


_FAST_LOADER = getattr(yaml, "CSafeLoader", yaml.SafeLoader)

MAX_NODES = 200_000
"""Most YAML nodes (scalars, lists, mappings) in one file, every alias counted as the nodes it stands for
(building one takes about 12 us and 0.8 kB with its source mark: the limit keeps a file under about 3 s and
200 MB; a force table of 50 000 samples of 3 values is 200 000 nodes)."""

MAX_DEPTH = 64
"""Deepest nesting of lists and mappings in one file (the shipped scenarios nest 8 deep)."""

_STD = "tag:yaml.org,2002:"
SAFE_TAGS = frozenset({"!", *(_STD + t for t in ("str", "int", "float", "bool", "null", "seq", "map",
                                                  "timestamp"))})
"""The explicit tags accepted: YAML's standard safe scalar and collection tags and the non-specific ``!``."""


def _shown_tag(tag: str) -> str:
    from ..description.units import show_text
    return show_text("!!" + tag[len(_STD):] if tag.startswith(_STD) else tag, limit=60)


def scan(text: str, *, file: str, override: str | None = None) -> None:
    """Refuse unknown tags, more than ``MAX_NODES`` nodes (aliases expanded) or more than ``MAX_DEPTH``
    levels, from the parser's events (no nodes built). Raises ``YamlSourceError`` (one line per problem,
    at most 20); a syntax error is left to the composer, which reports it."""
    problems: list[str] = []

    def where(ev) -> str:
        if override is not None:
            return f"--set {override}"
        m = ev.start_mark
        return f"{file}:{m.line + 1}:{m.column + 1}"

    for loader in (_FAST_LOADER, yaml.SafeLoader):
        try:
            _scan_events(yaml.parse(text, Loader=loader), where, problems)
            break
        except yaml.YAMLError:       # libyaml stops at its own limits (nesting) before our checks saw enough
            problems.clear()         # events: the Python parser (not recursive) reads on; a syntax error is
            continue                 # left to the composer, which reports it with its position
    if problems:
        raise YamlSourceError(problems)


def parse_text(text: str, *, file: str, override: str | None = None):
    """Parse one YAML document.

    Returns ``(tree, marks)``: the plain Python value and a dict mapping each key path
    (relative to the document root, ``()`` for the root) to its ``Mark``.
    Raises ``YamlSourceError`` on a syntax error, with ``file:line:col`` of the problem.
    """
    scan(text, file=file, override=override)
    try:
        try:                                    # libyaml when present (the same nodes and marks, faster);
            node = yaml.compose(text, Loader=_FAST_LOADER)
        except yaml.YAMLError:                  # an error is re-read by the Python parser for its message
            node = yaml.compose(text, Loader=yaml.SafeLoader)
    except yaml.YAMLError as e:
        from ..description.units import show_value
        if override is not None:
            raise YamlSourceError([f"--set {override}: invalid YAML value "
                                   f"{show_value(text)}: {getattr(e, 'problem', None) or e}"]) from None
        raise YamlSourceError([_yaml_error_line(file, e, text)]) from None
    if node is None:
        return None, {(): Mark(file, 1, 1, override=override)}
    b = _Builder(file, override)
    enabled = gc.isenabled()
    gc.disable()                 # the builder makes only acyclic objects; collections would make it quadratic
    try:
        tree = b.build(node, ())
    finally:
        if enabled:
            gc.enable()
    if b.problems:
        raise YamlSourceError(b.problems)
    return tree, b.marks
