"""Declarative keys of the extension points: what a driver, force element or constraint accepts.

Each registered class lists its keys as ``FIELDS = {"stiffness": Field(...), ...}``; the scenario
validator (``flexmb.scenario.check_elements``) checks a YAML mapping against them, converts units
with ``flexmb.description.units`` and reports every problem with its file, line and key path. The class then
receives plain SI values (floats, numpy arrays, names) and never sees YAML.
"""
from __future__ import annotations

from dataclasses import dataclass
from enum import StrEnum

import numpy as np

from .units import Kind

SIGNED_KINDS = frozenset({Kind.STIFFNESS, Kind.DAMPING, Kind.ROTATIONAL_STIFFNESS, Kind.ROTATIONAL_DAMPING})
"""Kinds of coefficient that store or dissipate energy: a negative one (or a matrix whose symmetric part is
not positive semidefinite) feeds energy in and destabilises the system. The validator refuses it unless the
element says ``allow_negative: true`` (then it warns)."""

PSD_TOLERANCE = 1e-12
"""Relative tolerance of ``indefinite``: eigenvalues of the symmetric part down to −1e-12 times the largest
|eigenvalue| count as zero (round-off of a matrix written as a rotated diagonal one)."""


def indefinite(M) -> np.ndarray | None:
    """The eigenvalues of the symmetric part of the 3 x 3 (or scalar) ``M`` if it is not positive
    semidefinite, else None. A skew (circulatory, cross-coupled) part does not count."""
    A = np.atleast_2d(np.asarray(M, float))
    ev = np.linalg.eigvalsh(0.5 * (A + A.T))
    scale = float(np.max(np.abs(ev))) if ev.size else 0.0
    return ev if ev.size and ev[0] < -PSD_TOLERANCE * scale else None


class FieldKind(StrEnum):
    QUANTITY = "quantity"      # one number with a unit of ``unit``
    VECTOR = "vector"          # a list of 3 quantities
    MATRIX = "matrix"          # 3 x 3: one quantity (isotropic), 3 (diagonal) or 3 lists of 3
    DIRECTION = "direction"    # x, y, z, -x, ... or a non-zero 3-vector -> unit vector
    CHOICE = "choice"          # one of ``choices``
    BODY = "body"              # a body name (or 'world' if ``world``)
    POINT = "point"            # a body point, on the body named by the sibling key ``of``
    JOINT = "joint"            # a joint name
    SIGNAL = "signal"          # a constant, {harmonic: ...} or {table: ...}; scalar or 3-vector
    SPEED_TABLE = "speed_table"  # {speeds: [...], kyy: [...], cyz: [...], ...}: 3 x 3 coefficients against speed


@dataclass(frozen=True)
class Field:
    """One key of an extension's mapping.

    kind : what the value is (``FieldKind``); unit : the ``Kind`` of quantities;
    required : the key must be given; default : the value when absent (SI), None for 'no value';
    check : 'positive' or 'nonnegative' for quantities; choices : for CHOICE;
    world : a BODY key may name 'world'; of : for POINT, the sibling BODY key the point is on;
    size : 1 or 3 for SIGNAL; doc : one line for messages and docs;
    body_unit : for a joint-relative ``unit`` ('joint_force_or_torque', ...), the ``Kind`` it has when the
    element acts on a body instead of a joint (a ``torque`` on a body: N m); None: the key needs the joint.
    """
    kind: FieldKind
    unit: Kind | None = None
    required: bool = False
    default: object = None
    check: str | None = None
    choices: tuple[str, ...] = ()
    world: bool = False
    of: str | None = None
    size: int = 1
    doc: str = ""
    body_unit: Kind | None = None


def quantity(unit: Kind, *, required=False, default=None, check=None, doc="") -> Field:
    return Field(FieldKind.QUANTITY, unit, required, default, check, doc=doc)


def vector(unit: Kind, *, required=False, default=None, doc="") -> Field:
    return Field(FieldKind.VECTOR, unit, required, default, doc=doc)


def matrix(unit: Kind, *, required=False, default=None, doc="") -> Field:
    return Field(FieldKind.MATRIX, unit, required, default, doc=doc)


def direction(*, required=False, default=None, doc="") -> Field:
    return Field(FieldKind.DIRECTION, None, required, default, doc=doc)


def choice(choices, *, default=None, doc="") -> Field:
    return Field(FieldKind.CHOICE, None, default is None, default, choices=tuple(choices), doc=doc)


def body(*, world=False, required=True, doc="") -> Field:
    return Field(FieldKind.BODY, None, required, world=world, doc=doc)


def point(of: str, *, doc="") -> Field:
    return Field(FieldKind.POINT, None, False, None, of=of, doc=doc)


def joint(*, required=True, doc="") -> Field:
    return Field(FieldKind.JOINT, None, required, doc=doc)


def signal(unit: Kind, size: int, *, required=True, doc="") -> Field:
    return Field(FieldKind.SIGNAL, unit, required, size=size, doc=doc)


def speed_table(*, doc="") -> Field:
    return Field(FieldKind.SPEED_TABLE, None, False, None, doc=doc)
