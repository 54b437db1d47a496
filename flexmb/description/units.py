"""Physical quantities at the input boundary: raw YAML values -> SI floats.

This is the only module of flexmb that uses ``pint``. Everything past the scenario loader
sees SI floats and numpy arrays.

pint takes about half a second to import and build its registry, longer than the rest of ``flexmb check``.
The units scenarios use most (SI with its prefixes, rpm, degrees, inches, pounds, ...) are therefore read by
a small table of their own (``_UNITS``: each unit's SI factor, its exponents of length, mass, time and angle,
and whether it is a hertz); products, quotients and integer powers of them (``N*s/m``, ``kg m^2``, ``1/s``)
are combined here, and pint is imported only for anything else. Every entry and the combination rule are
tested against pint itself (tests/test_scenario.py: the same SI value to 4e-16, the same refusals).

A raw value is a number (already SI: bare numbers are SI) or a string such as
``"2250 rpm"``, ``"0.005 in"``, ``"12 1/s"``, ``"2.07e11 Pa"`` or ``"1e-9"`` (PyYAML reads
``1e-9`` as a string, so number-only strings are accepted too).

Angles and the pint trap
------------------------
pint treats the radian as dimensionless, so it happily converts ``1000 Hz`` to
``1000 rad/s``. flexmb reads hertz as *cycles* per second instead:

* an angular speed given in a unit containing hertz is multiplied by 2 pi
  (``1000 Hz`` -> 6283.18... rad/s); ``1/s`` alone means rad/s;
* a frequency given in an angular unit (rad/s, deg/s, rpm, ...) is divided by 2 pi
  (``60 rpm`` -> 1 Hz, ``2 pi rad/s`` -> 1 Hz); ``1/s`` alone means Hz.
"""
from __future__ import annotations

import math
import re
from collections.abc import Sequence
from dataclasses import dataclass
from enum import StrEnum
from functools import lru_cache

import numpy as np

__all__ = ["Kind", "ureg", "to_si", "vector_to_si", "expected", "show_value", "show_text", "PLAUSIBLE"]


@lru_cache(maxsize=1)
def registry():
    """The one pint registry of flexmb (built on first use): pint's default registry, its parsed definitions
    cached in the user's cache folder (pint's ``cache_folder=':auto:'``: 0.03 s instead of 0.2 s to build);
    without a writable cache, uncached."""
    import pint
    try:
        return pint.UnitRegistry(cache_folder=":auto:")
    except Exception:             # no cache folder (read-only home, missing cache backend)
        return pint.UnitRegistry()


def __getattr__(name):            # ``flexmb.description.units.ureg``: the registry, imported when first asked for
    if name == "ureg":
        return registry()
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")

TWO_PI = 2.0 * math.pi


class Kind(StrEnum):
    """The physical kinds a scenario value may have (SI unit in the comment)."""
    LENGTH = "length"                  # m
    TIME = "time"                      # s
    ANGLE = "angle"                    # rad (bare number = rad; deg, turn, ... allowed)
    ANGULAR_SPEED = "angular_speed"    # rad/s (rpm, rad/s, deg/s, 1/s, Hz = cycles/s)
    FREQUENCY = "frequency"            # Hz (rad/s and rpm are converted by 1/(2 pi))
    RATE = "rate"                      # 1/s (e.g. the tau of an exponential ramp)
    VELOCITY = "velocity"              # m/s
    ACCELERATION = "acceleration"      # m/s^2
    PRESSURE = "pressure"              # Pa
    DENSITY = "density"                # kg/m^3
    MASS = "mass"                      # kg
    INERTIA = "inertia"                # kg m^2
    FORCE = "force"                    # N
    TORQUE = "torque"                  # N m
    STIFFNESS = "stiffness"            # N/m
    DAMPING = "damping"                # N s/m
    ROTATIONAL_STIFFNESS = "rotational_stiffness"   # N m/rad
    ROTATIONAL_DAMPING = "rotational_damping"       # N m s/rad
    AREA = "area"                      # m^2
    SECOND_MOMENT = "second_moment"    # m^4
    DIMENSIONLESS = "dimensionless"    # 1


@dataclass(frozen=True)
class _KindInfo:
    label: str          # words used in messages
    example: str        # a value the user could have written
    dimension: str      # pint dimensionality ('' = dimensionless)
    si_unit: str        # unit the magnitude is returned in


_KINDS: dict[Kind, _KindInfo] = {
    Kind.LENGTH: _KindInfo("length", "20 mm", "[length]", "m"),
    Kind.TIME: _KindInfo("time", "0.5 s", "[time]", "s"),
    Kind.ANGLE: _KindInfo("angle", "90 deg", "", "rad"),
    Kind.ANGULAR_SPEED: _KindInfo("angular speed", "2250 rpm", "1/[time]", "rad/s"),
    Kind.FREQUENCY: _KindInfo("frequency", "1000 Hz", "1/[time]", "Hz"),
    Kind.RATE: _KindInfo("rate", "12 1/s", "1/[time]", "1/s"),
    Kind.VELOCITY: _KindInfo("velocity", "0.5 m/s", "[length]/[time]", "m/s"),
    Kind.ACCELERATION: _KindInfo("acceleration", "9.81 m/s^2", "[length]/[time]**2", "m/s^2"),
    Kind.PRESSURE: _KindInfo("pressure", "2.07e11 Pa", "[mass]/[length]/[time]**2", "Pa"),
    Kind.DENSITY: _KindInfo("density", "7700 kg/m^3", "[mass]/[length]**3", "kg/m^3"),
    Kind.MASS: _KindInfo("mass", "1.5 kg", "[mass]", "kg"),
    Kind.INERTIA: _KindInfo("moment of inertia", "0.02 kg m^2", "[mass]*[length]**2", "kg*m^2"),
    Kind.FORCE: _KindInfo("force", "10 N", "[mass]*[length]/[time]**2", "N"),
    Kind.TORQUE: _KindInfo("torque", "0.2 N*m", "[mass]*[length]**2/[time]**2", "N*m"),
    Kind.STIFFNESS: _KindInfo("stiffness", "800 N/m", "[mass]/[time]**2", "N/m"),
    Kind.DAMPING: _KindInfo("damping coefficient", "2 N*s/m", "[mass]/[time]", "N*s/m"),
    Kind.ROTATIONAL_STIFFNESS: _KindInfo("rotational stiffness", "50 N*m/rad",
                                         "[mass]*[length]**2/[time]**2", "N*m"),
    Kind.ROTATIONAL_DAMPING: _KindInfo("rotational damping coefficient", "0.1 N*m*s/rad",
                                       "[mass]*[length]**2/[time]", "N*m*s"),
    Kind.AREA: _KindInfo("area", "4e-4 m^2", "[length]**2", "m^2"),
    Kind.SECOND_MOMENT: _KindInfo("second moment of area", "2e-7 m^4", "[length]**4", "m^4"),
    Kind.DIMENSIONLESS: _KindInfo("dimensionless number", "1e-9", "", ""),
}

PLAUSIBLE: dict[Kind, tuple[float, float]] = {
    Kind.LENGTH: (1e-30, 1e6), Kind.TIME: (1e-30, 1e7), Kind.ANGLE: (0.0, 1e6),
    Kind.ANGULAR_SPEED: (1e-30, 1e7), Kind.FREQUENCY: (1e-30, 1e9), Kind.RATE: (1e-30, 1e9),
    Kind.VELOCITY: (1e-30, 1e6), Kind.ACCELERATION: (1e-30, 1e9), Kind.PRESSURE: (1e-30, 1e20),
    Kind.DENSITY: (1e-30, 1e9), Kind.MASS: (1e-30, 1e12), Kind.INERTIA: (1e-60, 1e24), Kind.FORCE: (1e-30, 1e15),
    Kind.TORQUE: (1e-30, 1e15), Kind.STIFFNESS: (1e-30, 1e18), Kind.DAMPING: (1e-30, 1e15),
    Kind.ROTATIONAL_STIFFNESS: (1e-30, 1e18), Kind.ROTATIONAL_DAMPING: (1e-30, 1e15),
    Kind.AREA: (1e-60, 1e12), Kind.SECOND_MOMENT: (1e-120, 1e24), Kind.DIMENSIONLESS: (0.0, 1e12),
}
"""The range of |value| (SI) accepted for each kind (0 always is). The upper ends are far beyond any machine,
with room for the rigid limits tests and users take (a modulus of 1e5 times steel's, 2e16 Pa, for a shaft that
must not bend): 1000 km, 116 days, 1e7 rad/s (1e8 rpm), 1e12 kg, 1e20 Pa, 1e18 N/m. Past them the model's
float64 algebra (lengths to the 4th and 5th power in the beam integrals, mass matrices mixing m L^2 with m,
the integrator's step against t_end) overflows or loses every digit: a length of 1e300 m or 1 parsec made a
singular system instead of a message, and t_end 1e9 s a memory estimate without its place. The lower ends only
keep powers of a value away from underflow; a tiny value that is representable but cannot be resolved (a
length of 1e-30 m) is refused by the work estimate with its reason."""

_NUMBER = re.compile(r"\s*([+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?)\s*(.*?)\s*\Z", re.S)


# --------------------------------------------------------------------------- the common units without pint
_PI = math.pi


def _table() -> dict:
    """name -> (SI factor, exponents (length, mass, time, angle), is a hertz); the radian counts 1 (as in pint,
    which treats it as dimensionless but keeps it in the unit)."""
    L, M, T, A, F = (1, 0, 0, 0), (0, 1, 0, 0), (0, 0, 1, 0), (0, 0, 0, 1), (1, 1, -2, 0)
    P, HZ = (-1, 1, -2, 0), (0, 0, -1, 0)
    t: dict = {}

    def put(names, factor, dims, hertz=False):
        for n in names.split():
            t[n] = (factor, dims, hertz)

    put("m meter metre", 1.0, L)
    put("mm millimeter", 1e-3, L), put("cm centimeter", 1e-2, L), put("km kilometer", 1e3, L)
    put("um \u00b5m \u03bcm micrometer", 1e-6, L), put("nm", 1e-9, L)
    put("in inch", 0.0254, L), put("ft foot", 12 * 0.0254, L)
    put("s second", 1.0, T), put("ms millisecond", 1e-3, T), put("us \u00b5s \u03bcs", 1e-6, T)
    put("min minute", 60.0, T), put("h hr hour", 3600.0, T)
    put("kg kilogram", 1.0, M), put("g gram", 1e-3, M), put("mg", 1e-6, M), put("t tonne", 1e3, M)
    put("lb pound", 0.45359237, M)
    put("rad radian", 1.0, A), put("mrad", 1e-3, A), put("deg degree", _PI / 180, A)
    put("turn revolution cycle", 2 * _PI, A)
    put("rpm", 2 * _PI / 60, (0, 0, -1, 1)), put("rps", 2 * _PI, (0, 0, -1, 1))
    put("Hz hertz", 1.0, HZ, True), put("kHz", 1e3, HZ, True), put("MHz", 1e6, HZ, True)
    put("N newton", 1.0, F), put("mN", 1e-3, F), put("kN", 1e3, F), put("MN", 1e6, F)
    put("Pa pascal", 1.0, P), put("kPa", 1e3, P), put("MPa", 1e6, P), put("GPa", 1e9, P), put("bar", 1e5, P)
    put("J joule", 1.0, (2, 1, -2, 0)), put("W watt", 1.0, (2, 1, -3, 0))
    return t


_UNITS = _table()
_FACTOR = re.compile(r"\s*([A-Za-z\u00b5\u03bc]+|1(?=\s*/))(?:\s*(?:\^|\*\*)\s*([+-]?\d+))?")
_OP = re.compile(r"\s*(\*(?!\*)|/)|\s+(?=[A-Za-z\u00b5\u03bc])")


@lru_cache(maxsize=256)
def _fast_unit(text: str):
    """(SI factor, (length, mass, time, angle) exponents, hertz) of a product/quotient of table units with
    integer powers, e.g. ``'N*m*s/rad'``, ``'kg m^2'``, ``'1/s'``; None for anything else (pint reads it).
    Each operator applies to the factor after it (pint's left-to-right reading: ``a/b*c`` = a c / b)."""
    factor, dims, hertz, pos, sign = 1.0, [0, 0, 0, 0], False, 0, 1
    while True:
        m = _FACTOR.match(text, pos)
        if m is None:
            return None
        name, power = m.group(1), int(m.group(2) or 1)
        if name != "1":
            if name not in _UNITS:
                return None
            f, d, hz = _UNITS[name]
            factor *= f ** (sign * power)
            for i in range(4):
                dims[i] += sign * power * d[i]
            hertz = hertz or hz
        pos = m.end()
        if text[pos:].strip() == "":
            return factor, tuple(dims), hertz
        op = _OP.match(text, pos)
        if op is None:
            return None
        sign = -1 if op.group(1) == "/" else 1
        pos = op.end()


def _fast_si(magnitude: float, unit_text: str, kind: "Kind"):
    """The SI value by the table (the same rules as the pint path below), or None where the table cannot
    read the unit; raises ``_Refused`` where the unit is read but not of the kind."""
    unit = _fast_unit(unit_text)
    if unit is None:
        return None
    factor, dims, hertz = unit
    want = _KIND_DIMS[kind]
    if dims[:3] != want:
        raise _Refused
    angle = dims[3] != 0
    v = magnitude * factor
    if kind is Kind.DIMENSIONLESS and angle:
        raise _Refused                                     # an angle where a plain number is meant
    if kind is Kind.ANGULAR_SPEED and not angle and hertz:
        return v * TWO_PI                                  # cycles per second
    if kind is Kind.FREQUENCY and angle:
        return v / TWO_PI
    return v


class _Refused(Exception):
    pass


def _article(words: str) -> str:
    return ("an " if words[:1].lower() in "aeiou" else "a ") + words


def expected(kind: Kind | str, qualifier: str = "") -> str:
    """Text for messages, e.g. ``expected('length', 'positive')`` ->
    ``"a positive length (e.g. '20 mm')"``."""
    info = _KINDS[Kind(kind)]
    words = f"{qualifier} {info.label}" if qualifier else info.label
    return f"{_article(words)} (e.g. '{info.example}')"


SHOW_LIMIT = 80
"""Most characters of a value that a message quotes (``show_value``, ``show_text``); longer text is cut
with its length said, so that a file that is not what it should be is never echoed whole."""


def _escape(text: str) -> str:
    """Non-printable characters (newlines, tabs, NUL, other control and format characters) as Python
    escapes, so that a quoted value stays one printable line."""
    if text.isprintable():
        return text
    out = []
    for ch in text:
        if ch.isprintable():
            out.append(ch)
        else:
            r = repr(ch)[1:-1]
            out.append(r if r.startswith("\\") else f"\\u{ord(ch):04x}")
    return "".join(out)


def label(kind: Kind | str) -> str:
    """The words for a kind in messages: ``'stiffness'``, ``'rotational damping coefficient'``."""
    return _KINDS[Kind(kind)].label


def show_text(text, limit: int = SHOW_LIMIT) -> str:
    """``text`` (any value, as ``str``) printable and at most ``limit`` characters (then
    ``'...' (N characters)``), unquoted: for names and paths inside messages."""
    text = str(text)
    n = len(text)
    short = _escape(text[:limit + 1])
    if n > limit or len(short) > limit:
        return short[:limit] + f"... ({n} characters)"
    return short


def _render(value, out: list, budget: list) -> None:
    """Append the text of ``value`` to ``out``, stopping once ``budget[0]`` characters are spent."""
    if budget[0] <= 0:
        return
    if isinstance(value, bool):
        text = "true" if value else "false"
    elif value is None:
        text = "null"
    elif isinstance(value, str):
        text = value[:budget[0] + 1]
    elif isinstance(value, float):
        text = repr(value)
    elif isinstance(value, dict):
        out.append("{")
        budget[0] -= 1
        for i, (k, v) in enumerate(value.items()):
            if budget[0] <= 0:
                return
            if i:
                out.append(", ")
                budget[0] -= 2
            _render(k, out, budget)
            out.append(": ")
            budget[0] -= 2
            _render(v, out, budget)
        out.append("}")
        budget[0] -= 1
        return
    elif isinstance(value, (list, tuple)):
        out.append("[")
        budget[0] -= 1
        for i, v in enumerate(value):
            if budget[0] <= 0:
                return
            if i:
                out.append(", ")
                budget[0] -= 2
            _render(v, out, budget)
        out.append("]")
        budget[0] -= 1
        return
    else:
        text = str(value)[:budget[0] + 1]
    out.append(text)
    budget[0] -= len(text)


def show_value(value, limit: int = SHOW_LIMIT) -> str:
    """The value as the user wrote it, quoted, for messages: ``'2250 kg'``, ``'-0.02'``,
    ``'true'``, ``'null'``, ``'[1, 2]'``; non-printable characters escaped and at most ``limit``
    characters of it (``'root:x:0:0:...' (1432 characters)`` for a longer string)."""
    out: list = []
    _render(value, out, [limit + 1])
    text = _escape("".join(out))
    if len(text) > limit:
        full = f" ({len(value)} characters)" if isinstance(value, str) else ""
        return f"'{text[:limit]}...'{full}"
    return f"'{text}'"


_KIND_DIMS = {k: (_fast_unit(i.si_unit)[1][:3] if i.si_unit else (0, 0, 0)) for k, i in _KINDS.items()}


@lru_cache(maxsize=256)
def _unit_quantity(text: str):
    """Parse a unit expression (``'rpm'``, ``'kg/m^3'``, ``'1/s'``) to a pint Quantity of
    magnitude 1, or None if it is not a unit."""
    ureg = registry()
    try:
        q = ureg.parse_expression(text)
    except Exception:  # pint raises many kinds (UndefinedUnitError, TokenError, ...)
        return None
    if not isinstance(q, ureg.Quantity) or q.magnitude != 1:
        return None  # e.g. 'm 3' would silently mean 3 m
    return q


def _has_angle(q) -> bool:
    """True if the unit involves an angle (rad, deg, turn, rpm, ...); pint keeps the radian
    in the root units although it counts it as dimensionless."""
    _, root = registry().get_root_units(q.units)
    return "radian" in str(root)


def _has_hertz(q) -> bool:
    return "hertz" in str(q.units)


def to_si(value, kind: Kind | str) -> float:
    """Convert one raw YAML value to an SI float of the given kind.

    Parameters
    ----------
    value : int, float or str
        A bare number (SI) or a string ``"<number> [<unit>]"``.
    kind : Kind or str
        The expected physical kind; decides the SI unit and how hertz/radians are read.

    Raises
    ------
    ValueError
        With the message ``expected a <kind> (e.g. '<example>'), got '<value>'``.
    """
    kind = Kind(kind)

    def fail():
        return ValueError(f"expected {expected(kind)}, got {show_value(value)}")

    if isinstance(value, bool):
        raise fail()
    if isinstance(value, (int, float)):
        if not math.isfinite(value):
            raise fail()
        return _in_range(float(value), kind, value)
    if not isinstance(value, str):
        raise fail()
    m = _NUMBER.match(value)
    if m is None:
        raise fail()
    magnitude = float(m.group(1))
    unit_text = m.group(2)
    if not unit_text:
        if not math.isfinite(magnitude):
            raise fail()
        return _in_range(magnitude, kind, value)
    try:
        si = _fast_si(magnitude, unit_text, kind)
    except _Refused:
        raise fail() from None
    if si is None:
        si = _pint_si(magnitude, unit_text, kind, fail)
    if not math.isfinite(si):
        raise fail()
    return _in_range(si, kind, value)


def _in_range(si: float, kind: Kind, value) -> float:
    lo, hi = PLAUSIBLE[kind]
    a = abs(si)
    if a == 0.0 or lo <= a <= hi:
        return si
    unit = _KINDS[kind].si_unit
    u = f" {unit}" if unit else ""
    span = f"{lo:.0e}{u} to {hi:.0e}{u}" if lo else f"at most {hi:.0e}{u}"
    shown = show_value(value) + ("" if isinstance(value, (int, float)) else f" (= {si:.4g}{u})")
    raise ValueError(f"expected {expected(kind)} of magnitude {span} (or 0; outside it the model's float64 "
                     f"algebra overflows or loses its digits), got {shown}")


def _pint_si(magnitude: float, unit_text: str, kind: Kind, fail) -> float:
    """The SI value of ``magnitude unit_text`` by pint (any unit pint knows); ``fail()`` is the error."""
    import pint
    info = _KINDS[kind]
    unit = _unit_quantity(unit_text)
    if unit is None:
        raise fail()
    q = magnitude * unit
    try:
        if info.dimension == "":
            if not q.dimensionless:
                raise fail()
            if kind is Kind.ANGLE:
                si = q.to("rad").magnitude
            else:
                if _has_angle(q):
                    raise fail()  # an angle where a plain number is meant
                si = q.to("dimensionless").magnitude
        else:
            if not q.check(info.dimension):
                raise fail()
            if kind is Kind.ANGULAR_SPEED:
                if _has_angle(q):
                    si = q.to("rad/s").magnitude
                elif _has_hertz(q):
                    si = q.to("Hz").magnitude * TWO_PI  # cycles per second
                else:
                    si = q.to("1/s").magnitude          # plain 1/s = rad/s
            elif kind is Kind.FREQUENCY:
                if _has_angle(q):
                    si = q.to("rad/s").magnitude / TWO_PI
                else:
                    si = q.to("Hz").magnitude
            else:
                si = q.to(info.si_unit).magnitude
    except pint.PintError:
        raise fail() from None
    return float(si)


def vector_to_si(value, kind: Kind | str, n: int = 3) -> np.ndarray:
    """Convert a list of ``n`` raw values (each a number or quantity string) to an SI
    array of shape ``(n,)``.

    Raises
    ------
    ValueError
        If ``value`` is not a list of ``n`` items, or an item is not of the kind (the
        message then starts with ``item <i>:``).
    """
    kind = Kind(kind)
    if isinstance(value, (str, bytes)) or not isinstance(value, Sequence) or len(value) != n:
        raise ValueError(f"expected a list of {n} values, each {expected(kind)}, "
                         f"got {show_value(value)}")
    out = np.empty(n)
    for i, item in enumerate(value):
        try:
            out[i] = to_si(item, kind)
        except ValueError as e:
            raise ValueError(f"item {i}: {e}") from None
    return out


def speeds_to_si(value) -> np.ndarray:
    """Angular speeds (rad/s) from a speed list or range.

    ``"0:25000:51 rpm"`` is a range start:stop:count (both ends included, the unit applying to
    both); ``"0, 2250, 10000 rpm"`` a list whose trailing unit applies to bare numbers; a YAML list
    of quantities (``[0, 2250 rpm, 250 rad/s]``) or a single quantity also work.

    Raises
    ------
    ValueError
        ``expected a speed list ('0, 2250, 10000 rpm') or range ('0:25000:51 rpm'), got '...'``.
    """
    def fail(detail=""):
        return ValueError("expected a speed list (e.g. '0, 2250, 10000 rpm') or range "
                          f"(e.g. '0:25000:51 rpm'){detail}, got {show_value(value)}")

    if isinstance(value, (list, tuple)):
        if not value:
            raise fail()
        try:
            return np.array([to_si(v, Kind.ANGULAR_SPEED) for v in value])
        except ValueError as e:
            raise fail(f" ({e})") from None
    if isinstance(value, bool) or not isinstance(value, (str, int, float)):
        raise fail()
    if isinstance(value, (int, float)):
        return np.array([to_si(value, Kind.ANGULAR_SPEED)])
    text = value.strip()
    m = re.match(r"^(.*?)\s*([A-Za-z/][A-Za-z0-9_/^*. ]*)?$", text)
    body, unit = (m.group(1), m.group(2)) if m else (text, None)
    unit = (unit or "").strip()

    def one(num: str) -> float:
        num = num.strip()
        if not num:
            raise fail()
        return to_si(f"{num} {unit}" if unit and _NUMBER.match(num) and not _NUMBER.match(num).group(2)
                     else num, Kind.ANGULAR_SPEED)

    try:
        if ":" in body:
            parts = body.split(":")
            if len(parts) != 3:
                raise fail()
            a, b = one(parts[0]), one(parts[1])
            n = int(parts[2].strip())
            if n < 1 or (n == 1 and a != b):
                raise fail(" (count >= 2 for a range)")
            return np.linspace(a, b, n)
        return np.array([one(x) for x in body.split(",") if x.strip()] or [one(body)])
    except ValueError as e:
        if str(e).startswith("expected a speed list"):
            raise
        raise fail(f" ({e})") from None
