"""Validated scenario description: frozen dataclasses holding SI floats and numpy arrays only.

This is what the loader (``flexmb.scenario.load``) produces from YAML and what the
engine consumes. Units never appear past this point: lengths in m, angles in rad,
angular speeds in rad/s, frequencies in Hz, times in s, moduli in Pa, densities in kg/m^3.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from enum import StrEnum

import numpy as np


class Boundary(StrEnum):
    PINNED_PINNED = "pinned-pinned"
    CLAMPED_FREE = "clamped-free"
    CLAMPED_CLAMPED = "clamped-clamped"
    FREE_FREE = "free-free"


class RotaryInertia(StrEnum):
    NONE = "none"
    LINEAR = "linear"          # the seed paper's S_t (eq. 34): sections tilt, first order
    CONSISTENT = "consistent"  # S_t plus the second-order inward motion of tilted sections


class Formulation(StrEnum):
    MULTIBODY = "multibody"    # the FFR body (eqs. 6-12)
    CLASSICAL = "classical"    # the classical gyroscopic beam of eq. 5, in the body frame


class JointType(StrEnum):
    REVOLUTE = "revolute"
    PRISMATIC = "prismatic"
    FIXED = "fixed"
    FREE = "free"


class DriverKind(StrEnum):
    SPEED = "speed"          # constant rate: q = initial + speed * t
    RAMP_EXP = "ramp_exp"    # rate = final_speed * (1 - exp(-tau t))        (seed eqs. 45-46)
    HARMONIC = "harmonic"    # q = offset + amplitude * sin(2 pi frequency t + phase)
    SPIN_UP = "spin_up"      # smooth start: rate = final_speed * (t/T - sin(2 pi t/T)/(2 pi)), t < T


@dataclass(frozen=True)
class Section:
    """Cross-section of a beam-like body. ``kind`` is 'circle' or 'annulus'."""
    kind: str
    outer_diameter: float           # (m)
    inner_diameter: float = 0.0     # (m), 0 for a full circle
    offset: tuple[float, float] = (0.0, 0.0)   # (m) centroid (y, z) off the body's x axis


@dataclass(frozen=True)
class Geometry:
    length: float                   # (m), the body's x axis runs from 0 to length
    section: Section


@dataclass(frozen=True)
class Material:
    youngs_modulus: float           # (Pa)
    density: float                  # (kg/m^3)


@dataclass(frozen=True)
class BeamModes:
    """Analytic Euler-Bernoulli beam modes (coordinates axial.1.., y.1.., z.1..)."""
    boundary: Boundary
    axial: int                      # number of axial modes
    bending: int                    # number of bending modes per transverse direction
    bending_directions: tuple[str, ...] = ("y", "z")
    rotary_inertia: RotaryInertia = RotaryInertia.NONE


@dataclass(frozen=True)
class RigidInertia:
    """Explicit rigid-body inertia: mass (kg), centre of mass (m, body axes), and the
    inertia tensor about the centre of mass in body axes (kg m^2), shape (3, 3)."""
    mass: float
    com: np.ndarray
    inertia: np.ndarray


@dataclass(frozen=True)
class PointMass:
    """A concentrated mass (kg) carried by a flexible body at a body point (m): an unbalance or a disk
    treated as a point."""
    mass: float
    position: np.ndarray            # (3,)


@dataclass(frozen=True)
class Damping:
    """Viscous damping of the elastic coordinates, as ratios at the first elastic mode (ω_1).

    external: stationary (non-rotating) damping proportional to mass, acting on the inertial velocity
    of the deflection: force density −β ρ (S q̇ + ω̃ S q) in body axes, β = 2 ζ_e ω_1.
    internal: rotating (material, Kelvin-Voigt) damping proportional to stiffness, acting on the
    strain rate: −γ k_ff q̇, γ = 2 ζ_i / ω_1.
    """
    external_ratio: float = 0.0
    internal_ratio: float = 0.0


@dataclass(frozen=True)
class BodySpec:
    name: str
    kind: str                       # 'flexible' | 'rigid'
    geometry: Geometry | None = None
    material: Material | None = None
    shapes: BeamModes | None = None          # flexible bodies only
    inertia: RigidInertia | None = None      # rigid bodies given by mass/com/inertia instead of geometry
    formulation: Formulation = Formulation.MULTIBODY
    damping: Damping | None = None
    point_masses: tuple[PointMass, ...] = ()


@dataclass(frozen=True)
class JointSpec:
    name: str
    type: JointType
    parent: str                     # 'world' or the name of another joint
    child: str | None = None        # the body whose reference frame is this joint's frame
    axis: np.ndarray | None = None  # unit vector (3,) for revolute/prismatic
    origin_position: np.ndarray = field(default_factory=lambda: np.zeros(3))   # (m) in parent frame
    origin_rotation: np.ndarray = field(default_factory=lambda: np.eye(3))     # (3, 3) parent->joint


@dataclass(frozen=True)
class DriverSpec:
    """Prescribed motion of one joint (revolute: rad, rad/s; prismatic: m, m/s).

    ``params`` keys by kind (SI floats):
    speed: speed, initial; ramp_exp: final_speed, tau, initial;
    harmonic: amplitude, frequency (Hz), phase (rad), offset; spin_up: final_speed, duration, initial.
    """
    joint: str
    kind: DriverKind
    params: dict[str, float]


@dataclass(frozen=True)
class FreeJointInitial:
    """Initial state of a free (free-flyer) joint; velocities in body axes (Pinocchio LOCAL)."""
    position: np.ndarray            # (3,) m
    rotation: np.ndarray            # (3, 3)
    linear_velocity: np.ndarray     # (3,) m/s
    angular_velocity: np.ndarray    # (3,) rad/s


@dataclass(frozen=True)
class ScalarJointInitial:
    """Initial state of an undriven revolute/prismatic joint."""
    q: float = 0.0
    v: float = 0.0


@dataclass(frozen=True)
class BodyInitial:
    """Initial elastic state by coordinate name (m; m/s for rates, in the body frame)."""
    q_f: dict[str, float] = field(default_factory=dict)
    q_f_dot: dict[str, float] = field(default_factory=dict)


@dataclass(frozen=True)
class SolverSpec:
    t_end: float                    # (s)
    output_step: float              # (s)
    rtol: float = 1e-8
    atol: float | None = None       # None: the integrator chooses from the state scales
    method: str = "dop853"          # or "generalized_alpha"
    step: float | None = None       # (s) fixed step of generalized_alpha (default: output_step)
    rho_inf: float = 0.9            # spectral radius at infinity of generalized_alpha, 0..1


@dataclass(frozen=True)
class OutputsSpec:
    plots: bool = True
    animation: bool = True


@dataclass(frozen=True)
class ModesSpec:
    """Defaults of ``flexmb modes`` for a scenario: speeds (rad/s), frame and spin joint."""
    speeds: tuple[float, ...] | None = None
    frame: str = "body"
    joint: str | None = None


@dataclass(frozen=True)
class Scenario:
    name: str
    description: str
    bodies: dict[str, BodySpec]
    joints: dict[str, JointSpec]     # in the order given; parents before children
    drivers: dict[str, DriverSpec]   # by joint name
    initial_bodies: dict[str, BodyInitial]
    initial_joints: dict[str, FreeJointInitial | ScalarJointInitial]
    solver: SolverSpec
    outputs: OutputsSpec = OutputsSpec()
    gravity: np.ndarray | None = None   # (3,) m/s^2 in world axes, None = no gravity
    source: str = ""                 # path of the scenario file
    resolved_yaml: str = ""          # the merged scenario (models included, overrides applied) as YAML text
    modes: ModesSpec | None = None


def coordinate_names(modes: BeamModes) -> tuple[str, ...]:
    """Elastic coordinate names in their fixed order: axial.1..N, then y.1..N, z.1..N
    for each bending direction given (always y before z)."""
    names = [f"axial.{i}" for i in range(1, modes.axial + 1)]
    for d in ("y", "z"):
        if d in modes.bending_directions:
            names += [f"{d}.{i}" for i in range(1, modes.bending + 1)]
    return tuple(names)
