"""Validated scenario description: frozen dataclasses holding SI floats and numpy arrays only.

This is what the loader (``flexmb.scenario.load``) produces from YAML and what the
engine consumes. Units never appear past this point: lengths in m, angles in rad,
angular speeds in rad/s, frequencies in Hz, times in s, moduli in Pa, densities in kg/m^3.
"""
from __future__ import annotations

import math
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


SOLVER_METHODS = ("auto", "dop853", "generalized_alpha", "exact")
"""The time integrators (``solver.method``), see ``flexmb.solve``; ``auto`` (the default) runs ``exact`` on a
linear time-invariant problem and ``dop853`` on everything else."""
FRAMES = ("body", "inertial")
"""The frames of ``flexmb modes`` (``modes.frame``, ``--frame``)."""


class BodyKind(StrEnum):
    FLEXIBLE = "flexible"      # an FFR body with elastic coordinates (or the classical beam)
    RIGID = "rigid"            # no elastic coordinates


class JointType(StrEnum):
    REVOLUTE = "revolute"
    PRISMATIC = "prismatic"
    FIXED = "fixed"
    FREE = "free"

    @property
    def scalar(self) -> bool:
        """One coordinate (revolute, prismatic): it may be driven or carry a motor or torque."""
        return self in (JointType.REVOLUTE, JointType.PRISMATIC)


class SectionKind(StrEnum):
    CIRCLE = "circle"
    ANNULUS = "annulus"
    RECTANGLE = "rectangle"
    GENERAL = "general"


@dataclass(frozen=True)
class Section:
    """Cross-section of a beam-like body: a circle, an annulus, a rectangle ``width`` (along the
    body's y axis) by ``height`` (along z), or a ``general`` section given by its area and second moments
    (I_y = ∫z² dA resists bending in z, I_z = ∫y² dA bending in y) and optionally its torsion constant
    (``polar_moment``; 0 = not given: I_y + I_z, exact for round sections)."""
    kind: str
    outer_diameter: float = 0.0     # (m) circle, annulus
    inner_diameter: float = 0.0     # (m), 0 for a full circle
    offset: tuple[float, float] = (0.0, 0.0)   # (m) centroid (y, z) off the body's x axis
    width: float = 0.0              # (m) rectangle, along y
    height: float = 0.0             # (m) rectangle, along z
    area: float = 0.0               # (m^2) general
    second_moment_y: float = 0.0    # (m^4) general, ∫ z² dA
    second_moment_z: float = 0.0    # (m^4) general, ∫ y² dA
    polar_moment: float = 0.0       # (m^4) general: torsion constant, 0 = I_y + I_z

    @property
    def round(self) -> bool:
        return self.kind in (SectionKind.CIRCLE, SectionKind.ANNULUS)

    @property
    def half_extent(self) -> tuple[float, float]:
        """Largest |y|, |z| of the section about its centroid (m)."""
        if self.round:
            r = 0.5 * float(self.outer_diameter)
            return r, r
        if self.kind == SectionKind.GENERAL:
            w, h = self.box
            return 0.5 * w, 0.5 * h
        return 0.5 * float(self.width), 0.5 * float(self.height)

    @property
    def box(self) -> tuple[float, float]:
        """(width, height) (m) of the rectangle drawn for the section: the rectangle's own for a rectangle;
        for a general section the rectangle with its radii of gyration, w = √(12 I_z / A), h = √(12 I_y / A)
        (its area is in general not A: only the stiffness proportions are shown)."""
        if self.kind == SectionKind.GENERAL:
            a = float(self.area)
            return math.sqrt(12.0 * self.second_moment_z / a), math.sqrt(12.0 * self.second_moment_y / a)
        if self.round:
            d = float(self.outer_diameter)
            return d, d
        return float(self.width), float(self.height)

    def contains(self, dy, dz, rtol: float = 1e-9):
        """Whether points (dy, dz) from the centroid lie within the outline (a bore counts as inside:
        its plane moves with the section)."""
        hy, hz = self.half_extent
        tol = rtol * max(hy, hz)
        if self.round:
            return np.hypot(dy, dz) <= hy + tol
        return (np.abs(dy) <= hy + tol) & (np.abs(dz) <= hz + tol)


@dataclass(frozen=True)
class Geometry:
    """A beam-like body along its x axis from 0 to ``length``: one ``section`` throughout, or ``steps``
    ((x0, x1, section), ...) covering [0, length] in order (a stepped shaft; ``section`` is then the
    first step's)."""
    length: float                   # (m), the body's x axis runs from 0 to length
    section: Section
    steps: tuple = ()

    @property
    def pieces(self) -> tuple:
        """((x0, x1, section), ...) along the body: the steps, or the one section over the length."""
        return self.steps or ((0.0, float(self.length), self.section),)

    def contains(self, points, rtol: float = 1e-9) -> np.ndarray:
        """Whether points (n, 3) (body coordinates) lie within 0 <= x <= length and within the outline of
        the section at their x (a bore counts as inside; at a step either side's), to rtol of the length and
        section size."""
        p = np.atleast_2d(np.asarray(points, float))
        tol = rtol * float(self.length)
        inside = np.zeros(len(p), bool)
        for x0, x1, sec in self.pieces:
            oy, oz = sec.offset
            inside |= ((p[:, 0] >= x0 - tol) & (p[:, 0] <= x1 + tol)
                       & sec.contains(p[:, 1] - oy, p[:, 2] - oz, rtol))
        return inside


@dataclass(frozen=True)
class Material:
    youngs_modulus: float           # (Pa)
    density: float                  # (kg/m^3)
    shear_modulus: float = 0.0      # (Pa), 0 = not given (beam_fe's Timoshenko shear and torsion need it)


@dataclass(frozen=True)
class BeamModes:
    """Analytic Euler-Bernoulli beam modes (coordinates axial.1.., y.1.., z.1..)."""
    boundary: Boundary
    axial: int                      # number of axial modes
    bending: int                    # number of bending modes per transverse direction
    bending_directions: tuple[str, ...] = ("y", "z")
    rotary_inertia: RotaryInertia = RotaryInertia.NONE
    geometric_stiffening: bool = False   # second-order axial shortening of the bent beam
    type_name = "beam_modes"        # the key under ``shapes:`` (class attribute, not a field)

    def names(self) -> tuple[str, ...]:
        """Elastic coordinate names in their fixed order (see ``coordinate_names``)."""
        return coordinate_names(self)


class BeamTheory(StrEnum):
    TIMOSHENKO = "timoshenko"              # shear deformation and rotary inertia
    EULER_BERNOULLI = "euler_bernoulli"    # sections stay normal to the axis (rotary inertia kept)


class Reduction(StrEnum):
    MODES = "modes"                        # free-interface modes (the supports held)
    CRAIG_BAMPTON = "craig_bampton"        # fixed-interface modes plus interface constraint modes


FE_DIRECTIONS = ("x", "y", "z", "rx", "ry", "rz")
"""Nodal degrees of freedom of a beam finite element: displacements and small rotations, body axes."""


@dataclass(frozen=True)
class BeamSegment:
    """One piece of a stepped shaft: ``length`` (m), its ``section`` and the number of equal ``elements``."""
    length: float
    section: Section
    elements: int


@dataclass(frozen=True)
class RigidDisk:
    """A rigid disk on a beam_fe shaft at ``at`` (m along x), turning with the section there: ``mass`` (kg),
    ``polar_inertia`` about the shaft axis and ``diametral_inertia`` about a diameter (kg m^2, about its own
    centre of mass), its centre of mass ``offset`` (y, z) (m) off the axis (an unbalance)."""
    at: float
    mass: float
    polar_inertia: float
    diametral_inertia: float
    offset: tuple[float, float] = (0.0, 0.0)


@dataclass(frozen=True)
class NodeSupport:
    """Degrees of freedom (of ``FE_DIRECTIONS``) held at the node at ``at`` (m along x)."""
    at: float
    directions: tuple[str, ...]


@dataclass(frozen=True)
class BeamFE:
    """Beam finite-element shapes: 3-D two-node elements (axial, torsion, bending in y and z) along stepped
    ``segments``, rigid ``disks``, ``supports``, reduced by ``reduction`` to ``modes`` bending coordinates
    per plane (plus ``axial`` and ``torsion`` ones); Craig-Bampton adds the interface nodes' degrees of
    freedom (see ``flexmb.shapes.beam_fe``)."""
    theory: BeamTheory
    segments: tuple[BeamSegment, ...]
    method: Reduction = Reduction.MODES
    modes: int = 4                  # bending coordinates per plane (fixed-interface modes for Craig-Bampton)
    axial: int = 0                  # axial coordinates (modes), 0: axially rigid
    torsion: int = 0                # torsion coordinates (modes), 0: torsionally rigid
    interfaces: tuple[float, ...] = ()
    disks: tuple[RigidDisk, ...] = ()
    supports: tuple[NodeSupport, ...] = ()
    shear_coefficient: float = 0.0  # κ of the Timoshenko shear area κA, 0 = from the section (Cowper 1966)
    type_name = "beam_fe"
    geometric_stiffening = False    # no second-order field (yet)
    rotary_inertia = RotaryInertia.CONSISTENT   # sections and disks turn, to second order

    @property
    def length(self) -> float:
        return float(sum(s.length for s in self.segments))

    def nodes(self) -> np.ndarray:
        """Node positions (m) along x, increasing."""
        xs, x = [0.0], 0.0
        for s in self.segments:
            h = s.length / s.elements
            xs += [x + h * (k + 1) for k in range(s.elements)]
            x += s.length
        out = np.array(xs)
        out[-1] = self.length
        return out

    def geometry(self) -> Geometry:
        steps, x = [], 0.0
        for s in self.segments:
            steps.append((x, x + s.length, s.section))
            x += s.length
        return Geometry(self.length, self.segments[0].section, tuple(steps))

    def held(self, x: float) -> set:
        """Directions held at the node at x (m)."""
        tol = 1e-9 * self.length
        return {d for s in self.supports if abs(s.at - x) <= tol for d in s.directions}

    def family_counts(self) -> dict:
        """Coordinates per family ('axial', 'torsion', 'y', 'z'): the requested modes plus, for
        Craig-Bampton, the interface nodes' free degrees of freedom of that family."""
        dofs = {"axial": ("x",), "torsion": ("rx",), "y": ("y", "rz"), "z": ("z", "ry")}
        want = {"axial": self.axial, "torsion": self.torsion, "y": self.modes, "z": self.modes}
        out = {}
        for fam, n in want.items():
            if n == 0:
                out[fam] = 0
                continue
            extra = 0
            if self.method is Reduction.CRAIG_BAMPTON:
                extra = sum(1 for x in self.interfaces for d in dofs[fam] if d not in self.held(x))
            out[fam] = n + extra
        return out

    def names(self) -> tuple[str, ...]:
        c = self.family_counts()
        return tuple(f"{fam}.{k}" for fam in ("axial", "torsion", "y", "z") for k in range(1, c[fam] + 1))


SOLID_DIRECTIONS = ("x", "y", "z")
"""Nodal degrees of freedom of a solid finite element: displacements, body axes."""


@dataclass(frozen=True)
class SolidMesh:
    """The mesh of an ``fe_solid`` body: a built-in ``box`` (``size`` (L, w, h) m, ``cells`` (n_x, n_y, n_z))
    or ``cylinder`` (``size`` (L, d) m, ``cells`` (along, across)) along the body's x axis, or a mesh ``file``
    (absolute path; ``digest`` the SHA-256 of its bytes). ``bounds`` ((x, y, z) min, (x, y, z) max) m."""
    kind: str
    size: tuple[float, ...] = ()
    cells: tuple[int, ...] = ()
    file: str = ""
    digest: str = ""
    bounds: tuple = ((0.0, 0.0, 0.0), (0.0, 0.0, 0.0))
    elements: int = 0               # tetrahedra (known before the mesh is built: the memory estimate)
    vertices: int = 0

    @property
    def length(self) -> float:
        """Largest extent of the mesh (m): the length of a body along x for most meshes."""
        lo, hi = np.asarray(self.bounds[0], float), np.asarray(self.bounds[1], float)
        return float(np.max(hi - lo))


@dataclass(frozen=True)
class SolidRegion:
    """The nodes of the mesh's surface within ``radius`` (m) of the point ``at`` (m, body axes): held in
    ``directions`` (a support) or tied rigidly to the body point ``at`` (an interface)."""
    at: tuple[float, float, float]
    radius: float
    directions: tuple[str, ...] = SOLID_DIRECTIONS


@dataclass(frozen=True)
class FESolid:
    """Solid finite-element shapes: linear or quadratic tetrahedra on ``mesh``, nodes held by ``supports``,
    reduced by ``method`` to ``modes`` coordinates (Craig-Bampton adds six per ``interfaces`` point); see
    ``flexmb.shapes.fe_solid``."""
    mesh: SolidMesh
    element: str = "quadratic"
    supports: tuple[SolidRegion, ...] = ()
    method: Reduction = Reduction.MODES
    modes: int = 8
    interfaces: tuple[SolidRegion, ...] = ()
    geometric_stiffening: bool | None = None    # the prestress of the reference acceleration: None = where held
    type_name = "fe_solid"
    rotary_inertia = RotaryInertia.CONSISTENT   # the solid's own inertia, whole

    @property
    def length(self) -> float:
        return self.mesh.length

    @property
    def interface_coordinates(self) -> int:
        """Coordinates the interfaces add (Craig-Bampton): six per interface point."""
        return 6 * len(self.interfaces) if self.method is Reduction.CRAIG_BAMPTON else 0

    def names(self) -> tuple[str, ...]:
        return tuple(f"mode.{k}" for k in range(1, self.modes + self.interface_coordinates + 1))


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
    kind: BodyKind
    geometry: Geometry | None = None
    material: Material | None = None
    shapes: BeamModes | BeamFE | FESolid | None = None   # flexible bodies only
    inertia: RigidInertia | None = None      # rigid bodies given by mass/com/inertia instead of geometry
    formulation: Formulation = Formulation.MULTIBODY
    damping: Damping | None = None
    point_masses: tuple[PointMass, ...] = ()
    source: str = ""                # 'file:line:col' of the body's key (for messages)

    @property
    def length(self) -> float:
        """The body's length (m): its geometry's, or its mesh's largest extent (0: neither)."""
        if self.geometry is not None:
            return float(self.geometry.length)
        return float(getattr(self.shapes, "length", 0.0))

    @property
    def n_f(self) -> int:
        return len(self.shapes.names()) if self.kind is BodyKind.FLEXIBLE and self.shapes is not None else 0


@dataclass(frozen=True)
class JointSpec:
    """A joint of the tree. ``parent`` is 'world', another joint (its frame) or a body; on a body the
    joint sits at the body point ``at`` (body reference coordinates, m) and, on a flexible body, moves
    and turns with the material there."""
    name: str
    type: JointType
    parent: str                     # 'world', a joint name or a body name
    child: str | None = None        # the body whose reference frame is this joint's frame
    axis: np.ndarray | None = None  # unit vector (3,) for revolute/prismatic, in the joint frame
    origin_position: np.ndarray = field(default_factory=lambda: np.zeros(3))   # (m) in parent frame
    origin_rotation: np.ndarray = field(default_factory=lambda: np.eye(3))     # (3, 3) parent->joint
    at: np.ndarray | None = None    # (3,) m: the point of the parent *body* (None: not on a body)
    source: str = ""

    @property
    def on_body(self) -> bool:
        return self.at is not None


@dataclass(frozen=True)
class DriverSpec:
    """Prescribed motion of one joint (revolute: rad, rad/s; prismatic: m, m/s).

    ``kind`` names a registered driver (``flexmb.drivers.DRIVERS``); ``params`` holds its keys in SI:
    speed: speed, initial; ramp_exp: final_speed, tau, initial;
    harmonic: amplitude, frequency (Hz), phase (rad), offset; spin_up: final_speed, duration, initial.
    """
    joint: str
    kind: str
    params: dict[str, float]
    source: str = ""


@dataclass(frozen=True)
class BodyPoint:
    """A point of a body's reference (undeformed) configuration, or of the world (``body`` 'world')."""
    body: str
    at: np.ndarray                  # (3,) m, body reference coordinates (world coordinates for 'world')


@dataclass(frozen=True)
class ConstraintSpec:
    """A loop closure between two body points (one may be the world).

    ``type`` names a registered constraint (``flexmb.constraints.CONSTRAINTS``); ``axis`` (revolute,
    prismatic) and ``planar`` (the normal of the plane of motion; only the in-plane equations are
    imposed) are unit vectors in the axes of point 1 (its body's reference axes).
    """
    name: str
    type: str
    point1: BodyPoint
    point2: BodyPoint
    axis: np.ndarray | None = None
    planar: np.ndarray | None = None
    source: str = ""


@dataclass(frozen=True)
class ForceSpec:
    """A force element: ``type`` names a registered element (``flexmb.elements.FORCES``); ``params``
    its keys in SI (body points as ``BodyPoint``, signals as ``flexmb.description.signals.Signal``)."""
    name: str
    type: str
    params: dict
    source: str = ""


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
    method: str = "auto"            # auto | dop853 | generalized_alpha | exact
    step: float | None = None       # (s) fixed step of generalized_alpha (default: output_step)
    rho_inf: float = 0.9            # spectral radius at infinity of generalized_alpha, 0..1
    max_wall_time: float | None = None  # (s) refuse a run estimated to take longer (None: flexmb.run.budget.MAX_WALL_S)


@dataclass(frozen=True)
class OutputsSpec:
    plots: bool = True
    animation: bool = True
    points: dict[str, BodyPoint] = field(default_factory=dict)   # recorded body points by name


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
    constraints: dict[str, ConstraintSpec] = field(default_factory=dict)
    forces: dict[str, ForceSpec] = field(default_factory=dict)
    dask_scheduler: str | None = None   # ``dask: {scheduler: ...}``: where ``flexmb sweep`` runs its cases
    inputs: tuple = ()                  # ((path, sha256 of its bytes), ...): every file the scenario read
    warnings: tuple = ()                # one line each: what the loader accepted but the user should know


def coordinate_names(modes: BeamModes) -> tuple[str, ...]:
    """Elastic coordinate names in their fixed order: axial.1..N, then y.1..N, z.1..N
    for each bending direction given (always y before z)."""
    names = [f"axial.{i}" for i in range(1, modes.axial + 1)]
    for d in ("y", "z"):
        if d in modes.bending_directions:
            names += [f"{d}.{i}" for i in range(1, modes.bending + 1)]
    return tuple(names)
