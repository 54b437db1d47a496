"""Results of a time simulation: typed containers, HDF5 file and summary.

Layout of ``results.h5`` (README, "Command line, results, Python API"):

- ``/time`` (n,) s;
- ``/bodies/<body>/{q_f, q_f_dot}`` (n, n_f) with attribute ``names``, ``position`` (n, 3), ``rotation``
  (n, 3, 3) (the reference frame in the world); attributes ``kind``, ``length``, ``coordinate_kinds``,
  ``coordinate_directions``; group ``drawing`` (``vertices`` (n_v, 3), ``faces``, ``normals``, ``colors``,
  ``shapes`` (n_v, 3, n_f): the body's own shape functions at its surface; attribute ``supports``);
- ``/joints/<joint>/{q, v}`` (n, nq), (n, nv) in Pinocchio's conventions, ``position`` (n, 3) and
  ``rotation`` (n, 3, 3) of the joint frame, ``driver_force`` (n,) for a driven joint: the generalized
  force (N m, or N for a prismatic joint) its driver applies to keep the prescribed motion (inverse
  dynamics of the whole system); attributes ``type``, ``axis``, ``parent``, ``child``;
- ``/points/<name>/{position, displacement}`` (n, 3): world position and elastic displacement S(P) q_f
  (body axes) of the recorded body points; attributes ``body``, ``at``;
- ``/forces/<name>/{force, torque}`` (n, 3), world axes, on body 1 (or the body; for a joint element
  the joint force along its axis), ``point1``/``point2`` (n, 3) where it acts, ``joint_force`` (n,);
  attributes ``type``, ``bodies``, ``joint``;
- ``/constraints/<name>/{force, torque}`` (n, 3): the reaction on body 1 (world axes, at point 1),
  ``point1``, ``point2`` (n, 3); attributes ``type``, ``bodies``;
- ``/energy/{kinetic, strain, gravity, springs, work, dissipated, balance_error}`` (n,) J;
- root attributes ``scenario`` (resolved YAML text), ``flexmb_version``, ``name``, ``description``,
  ``status``, ``message``, ``steps``, ``rhs_evaluations``, ``wall_time_s``, ``t_end``, and JSON texts
  ``warnings``, ``initial_consistency``, ``constraint_drift``, ``energy_note``,
  ``energy_quadrature_error``, ``method``, ``driven_joints``.

Everything a viewer draws is in the file: no scenario needs to be re-read. ``Results.save`` builds the file in
memory (HDF5's core driver), seals it (``SEAL_BYTES``: a user block with the SHA-256 and length of the rest) and
writes it with ``flexmb.files.storage.atomic_write`` (a temporary file in the target directory renamed into place), so
a file under the final name is always complete, and a full disk is an ``OSError`` of Python's own I/O.
``Results.load`` checks the seal before HDF5 reads anything and raises ``flexmb.files.storage.ResultsError`` (one line
naming the file) for a file it cannot trust; every name that becomes a group must be a plain name.
Measured (400 000 samples, 160 MB, this machine under load): save 0.33 s before the seal, 0.8-1.1 s with it
(the in-memory image, its copy, the SHA-256 0.1 s); load 0.08 s before, 0.2-0.4 s (reading and hashing the file).
"""
from __future__ import annotations

import json
import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..files.storage import ResultsError, atomic_write, default_file_mode, plain_name  # noqa: F401 (re-exported)

ENERGY_KEYS = ("kinetic", "strain", "gravity", "springs", "work", "dissipated", "balance_error")
SEAL_BYTES = 512
SEAL_MAGIC = "flexmb-results "
"""``results.h5`` starts with a 512-byte HDF5 user block, the seal: ``flexmb-results sha256=<hex> bytes=<n>``, the
SHA-256 and length of everything after it, written once the file is complete. ``Results.load`` checks it before
HDF5 reads anything: a damaged file is refused whole, never parsed (HDF5 can loop forever on a damaged global
heap, or read a damaged group as absent), and no flipped bit reads as a wrong number or name."""
# ``Results.extra`` entries the file keeps (JSON texts in root attributes)
_EXTRA_KEYS = ("initial_consistency", "constraint_drift", "energy_note", "energy_quadrature_error", "method", "exact_frame",
               "driven_joints", "work_estimate", "bodies_built")


def _rows(a, n: int) -> np.ndarray:
    """``a`` as a float array (n, width): (n,) becomes (n, 1), an empty array (n, 0)."""
    a = np.asarray(a, dtype=float)
    if a.ndim == 2:
        return a
    if a.size == 0:
        return a.reshape(n, 0)
    return a.reshape(n, -1)


@dataclass
class Drawing:
    """A body's surface for viewers: vertices (n_v, 3) body coordinates, faces (n_t, 3), normals,
    colors (n_v, 3), shapes (n_v, 3, n_f) its shape functions at the vertices, supports [(point (3,),
    'pinned' | 'clamped')], size (m)."""
    vertices: np.ndarray
    faces: np.ndarray
    normals: np.ndarray
    colors: np.ndarray
    shapes: np.ndarray
    supports: list = field(default_factory=list)
    size: float = 0.0


@dataclass
class Anchor:
    """Where an element, constraint or joint is attached: body name ('world' for the world), the body
    point ``at`` (3,) (body reference coordinates) and the body's shapes there, S (3, n_f) and the section
    rotation Ψ (3, n_f) (empty for rigid bodies and the world): a viewer places the point at
    R + A (at + s S q_f) with the same exaggeration s as the body."""
    body: str
    at: np.ndarray
    shapes: np.ndarray
    rotations: np.ndarray


@dataclass
class BodyResult:
    names: tuple[str, ...]          # elastic coordinate names, e.g. ('axial.1', 'y.1', 'z.1')
    q_f: np.ndarray                 # (n, n_f) m
    q_f_dot: np.ndarray             # (n, n_f) m/s, body frame
    position: np.ndarray            # (n, 3) m, reference frame origin in world
    rotation: np.ndarray            # (n, 3, 3) reference frame orientation A (body -> world)
    kind: str = "flexible"
    length: float = 0.0             # (m) size of the body (its length, or its marker's size)
    coordinate_kinds: tuple[str, ...] = ()        # per coordinate: 'axial' | 'bending' | 'torsion'
    coordinate_directions: tuple[str, ...] = ()   # per coordinate: 'x' | 'y' | 'z'
    drawing: Drawing | None = None

    def coordinate(self, name: str) -> np.ndarray:
        """History (n,) of one elastic coordinate by name."""
        try:
            return self.q_f[:, self.names.index(name)]
        except ValueError:
            raise KeyError(f"no elastic coordinate {name!r}; valid: {list(self.names)}") from None


@dataclass
class JointResult:
    q: np.ndarray                   # (n, nq)
    v: np.ndarray                   # (n, nv)
    position: np.ndarray | None = None      # (n, 3) joint frame in the world
    rotation: np.ndarray | None = None      # (n, 3, 3)
    type: str = ""
    axis: np.ndarray | None = None          # (3,) in the joint frame
    parent: str = ""                         # 'world', a joint or a body
    child: str = ""
    anchor: Anchor | None = None             # for a joint on a body point: that point
    driver_force: np.ndarray | None = None   # (n,) N m or N: what its driver applies along the joint


@dataclass
class PointResult:
    body: str
    at: np.ndarray                  # (3,) m, body reference coordinates
    position: np.ndarray            # (n, 3) m, world
    displacement: np.ndarray        # (n, 3) m, S(P) q_f in body axes


@dataclass
class ForceResult:
    type: str
    force: np.ndarray               # (n, 3) N, world axes, on body 1 (or the body)
    torque: np.ndarray              # (n, 3) N m
    point1: np.ndarray | None = None    # (n, 3) where it acts on body 1 (None for joint elements)
    point2: np.ndarray | None = None
    joint_force: np.ndarray | None = None   # (n,) on its joint's coordinate (joint elements)
    bodies: tuple[str, ...] = ()
    joint: str = ""
    anchors: tuple = ()                     # Anchor per point


@dataclass
class ConstraintResult:
    type: str
    force: np.ndarray               # (n, 3) N, reaction on body 1 at point 1, world axes
    torque: np.ndarray              # (n, 3) N m
    point1: np.ndarray              # (n, 3)
    point2: np.ndarray              # (n, 3)
    bodies: tuple[str, str] = ("", "")
    anchors: tuple = ()                     # (Anchor of point 1, Anchor of point 2)


@dataclass
class Results:
    name: str
    time: np.ndarray                # (n,) s
    bodies: dict[str, BodyResult]
    joints: dict[str, JointResult]
    scenario_yaml: str = ""
    status: str = "complete"        # 'complete' | 'failed' | 'interrupted'
    message: str = ""
    steps: int = 0                  # accepted integrator steps
    rhs_evaluations: int = 0
    wall_time_s: float = 0.0
    t_end: float = 0.0              # requested end time (s)
    extra: dict = field(default_factory=dict)
    points: dict[str, PointResult] = field(default_factory=dict)
    forces: dict[str, ForceResult] = field(default_factory=dict)
    constraints: dict[str, ConstraintResult] = field(default_factory=dict)
    energy: dict[str, np.ndarray] | None = None     # ENERGY_KEYS -> (n,) J
    warnings: list[str] = field(default_factory=list)

    def __getitem__(self, body: str) -> BodyResult:
        try:
            return self.bodies[body]
        except KeyError:
            raise KeyError(f"no body {body!r}; valid: {list(self.bodies)}") from None

    # ------------------------------------------------------------------ derived quantities
    @property
    def time_reached(self) -> float:
        """Last output time (s); 0.0 when there is no sample."""
        return float(self.time[-1]) if len(self.time) else 0.0

    def max_abs(self) -> dict[str, dict[str, float | None]]:
        """Largest |q_f| over time (m) per body per elastic coordinate name.

        Non-finite samples (the tail of a failed run) are ignored; a coordinate without any
        finite sample gives ``None``.
        """
        out: dict[str, dict[str, float | None]] = {}
        for body_name, body in self.bodies.items():
            q = np.abs(np.asarray(body.q_f, dtype=float))
            per: dict[str, float | None] = {}
            for j, coord in enumerate(body.names):
                col = q[:, j] if q.ndim == 2 and q.shape[0] else np.empty(0)
                col = col[np.isfinite(col)]
                per[coord] = float(col.max()) if col.size else None
            out[body_name] = per
        return out

    def energy_summary(self) -> dict | None:
        """The energy terms (J) at the last sample, ``balance_error`` and its size relative to the
        largest energy exchanged (``balance_error_relative``), the largest |balance error| over the run
        (``balance_error_max``, ``balance_error_max_relative``) and the estimated share of it that is the
        quadrature of the work and dissipation over the output samples (``quadrature_error_max``, J);
        None without an energy history."""
        if self.energy is None or not len(self.time):
            return None
        E = self.energy
        last = {k: _finite(E[k][-1]) for k in ENERGY_KEYS}
        scale = max([float(np.nanmax(np.abs(E[k]))) for k in ENERGY_KEYS[:-1] if np.any(np.isfinite(E[k]))]
                    or [0.0])
        be = last["balance_error"]
        last["balance_error_relative"] = None if be is None or scale == 0 else abs(be) / scale
        b = np.asarray(E["balance_error"], float)
        b = b[np.isfinite(b)]
        last["balance_error_max"] = float(np.max(np.abs(b))) if b.size else None
        last["balance_error_max_relative"] = (None if not b.size or scale == 0
                                              else float(np.max(np.abs(b))) / scale)
        q = self.extra.get("energy_quadrature_error")
        last["quadrature_error_max"] = None if q is None or not math.isfinite(q) else float(q)
        return last

    def summary(self) -> dict:
        """The content of ``summary.json`` (SI units: s, m, J).

        ``t_end`` is the requested end time, ``time_reached`` the last output time, ``max_abs`` =
        {body: {coordinate name: max |q_f| over time (m)}}, ``energy`` the energy balance at the last
        sample, ``warnings`` what the run should not be trusted for.
        """
        wall = float(self.wall_time_s)
        out = {
            "name": self.name,
            "t_end": float(self.t_end),
            "time_reached": self.time_reached,
            "steps": int(self.steps),
            "rhs_evaluations": int(self.rhs_evaluations),
            "wall_time_s": wall if math.isfinite(wall) else None,
            "status": self.status,
            "message": self.message,
            "max_abs": self.max_abs(),
            "energy": self.energy_summary(),
            "warnings": list(self.warnings),
        }
        if self.extra.get("energy_note"):
            out["energy_note"] = self.extra["energy_note"]
        for key in ("initial_consistency", "constraint_drift", "method", "exact_frame", "work_estimate",
                    "bodies_built"):
            if key in self.extra:
                out[key] = self.extra[key]
        return out

    # ------------------------------------------------------------------ HDF5 file
    def save(self, path) -> Path:
        """Write ``results.h5`` at ``path`` (layout in the module docstring) atomically."""
        import h5py

        from .._version import __version__

        self._check_names()

        def write(fh):
            # the file is built in memory (HDF5's core driver) and written to disk by Python's own I/O: a full
            # disk is then an OSError like any other, where HDF5 writing to a full disk itself fails in its
            # buffers' flush at close and can crash the process (seen: a segmentation fault on a full tmpfs)
            import uuid
            with h5py.File(f"flexmb-results-{uuid.uuid4().hex}.h5", "w", driver="core", backing_store=False,
                           userblock_size=SEAL_BYTES) as f:
                self._write_h5(f, h5py, __version__)
                f.flush()
                image = f.id.get_file_image()
            fh.write(_seal_head(image))
            fh.write(image)
        return atomic_write(path, write, mode="wb")

    def _check_names(self) -> None:
        """Every name that becomes an HDF5 group is a plain name (``flexmb.files.storage.plain_name``), checked before
        anything is written: a name with '/' would put its data outside its group."""
        for what, names in (("body", self.bodies), ("joint", self.joints), ("point", self.points),
                            ("force element", self.forces), ("constraint", self.constraints)):
            for name in names:
                plain_name(name, f"results: {what} name")

    def _write_h5(self, f, h5py, version: str) -> None:
        str_dt = h5py.string_dtype()
        a = f.attrs
        a["scenario"] = self.scenario_yaml
        a["flexmb_version"] = version
        a["name"] = self.name
        a["description"] = self.description
        a["status"] = self.status
        a["message"] = self.message
        a["steps"] = int(self.steps)
        a["rhs_evaluations"] = int(self.rhs_evaluations)
        a["wall_time_s"] = float(self.wall_time_s)
        a["t_end"] = float(self.t_end)
        a["warnings"] = json.dumps(list(self.warnings))
        for key in _EXTRA_KEYS:
            if key in self.extra:
                a[key] = json.dumps(self.extra[key])
        time = np.asarray(self.time, dtype=float)
        n = time.shape[0]
        f.create_dataset("time", data=time)

        def strings(values):
            return np.array([str(v) for v in values], dtype=str_dt)

        bodies = f.create_group("bodies", track_order=True)   # keep the given order
        for body_name, b in self.bodies.items():
            g = bodies.create_group(plain_name(body_name, "results: body name"))
            n_f = len(b.names)
            for key in ("q_f", "q_f_dot"):
                data = np.asarray(getattr(b, key), dtype=float).reshape(n, n_f)
                d = g.create_dataset(key, data=data)
                d.attrs.create("names", strings(b.names), dtype=str_dt)
            g.create_dataset("position", data=np.asarray(b.position, dtype=float).reshape(n, 3))
            g.create_dataset("rotation", data=np.asarray(b.rotation, dtype=float).reshape(n, 3, 3))
            g.attrs["kind"] = b.kind
            g.attrs["length"] = float(b.length)
            g.attrs.create("coordinate_kinds", strings(b.coordinate_kinds), dtype=str_dt)
            g.attrs.create("coordinate_directions", strings(b.coordinate_directions), dtype=str_dt)
            if b.drawing is not None:
                dr = g.create_group("drawing")
                for key in ("vertices", "normals", "colors", "shapes"):
                    dr.create_dataset(key, data=np.asarray(getattr(b.drawing, key), float))
                dr.create_dataset("faces", data=np.asarray(b.drawing.faces, np.int64))
                dr.attrs["supports"] = json.dumps([[list(map(float, p)), k] for p, k in b.drawing.supports])
                dr.attrs["size"] = float(b.drawing.size)
        joints = f.create_group("joints", track_order=True)
        joint_types = self.extra.get("joint_types", {}) or {}
        for joint_name, jr in self.joints.items():
            g = joints.create_group(plain_name(joint_name, "results: joint name"))
            g.create_dataset("q", data=_rows(jr.q, n))
            g.create_dataset("v", data=_rows(jr.v, n))
            if jr.position is not None:
                g.create_dataset("position", data=np.asarray(jr.position, float).reshape(n, 3))
                g.create_dataset("rotation", data=np.asarray(jr.rotation, float).reshape(n, 3, 3))
            jtype = jr.type or joint_types.get(joint_name, "")
            if jtype:
                g.attrs["type"] = str(jtype)
            if jr.axis is not None:
                g.attrs["axis"] = np.asarray(jr.axis, float)
            g.attrs["parent"] = jr.parent
            g.attrs["child"] = jr.child
            _write_anchors(g, [jr.anchor] if jr.anchor is not None else [])
            if jr.driver_force is not None:
                g.create_dataset("driver_force", data=np.asarray(jr.driver_force, float).reshape(n))
        pts = f.create_group("points", track_order=True)
        for name, p in self.points.items():
            g = pts.create_group(plain_name(name, "results: point name"))
            g.create_dataset("position", data=np.asarray(p.position, float).reshape(n, 3))
            g.create_dataset("displacement", data=np.asarray(p.displacement, float).reshape(n, 3))
            g.attrs["body"] = p.body
            g.attrs["at"] = np.asarray(p.at, float)
        fg = f.create_group("forces", track_order=True)
        for name, fr in self.forces.items():
            g = fg.create_group(plain_name(name, "results: force element name"))
            g.create_dataset("force", data=np.asarray(fr.force, float).reshape(n, 3))
            g.create_dataset("torque", data=np.asarray(fr.torque, float).reshape(n, 3))
            for key in ("point1", "point2"):
                if getattr(fr, key) is not None:
                    g.create_dataset(key, data=np.asarray(getattr(fr, key), float).reshape(n, 3))
            if fr.joint_force is not None:
                g.create_dataset("joint_force", data=np.asarray(fr.joint_force, float).reshape(n))
            g.attrs["type"] = fr.type
            g.attrs.create("bodies", strings(fr.bodies), dtype=str_dt)
            g.attrs["joint"] = fr.joint
            _write_anchors(g, fr.anchors)
        cg = f.create_group("constraints", track_order=True)
        for name, cr in self.constraints.items():
            g = cg.create_group(plain_name(name, "results: constraint name"))
            for key in ("force", "torque", "point1", "point2"):
                g.create_dataset(key, data=np.asarray(getattr(cr, key), float).reshape(n, 3))
            g.attrs["type"] = cr.type
            g.attrs.create("bodies", strings(cr.bodies), dtype=str_dt)
            _write_anchors(g, cr.anchors)
        if self.energy is not None:
            eg = f.create_group("energy", track_order=True)
            for key in ENERGY_KEYS:
                eg.create_dataset(key, data=np.asarray(self.energy[key], float).reshape(n))

    @classmethod
    def load(cls, path) -> "Results":
        """Read a ``results.h5`` (or ``results.partial.h5``) written by :meth:`save`.

        Raises ``flexmb.files.storage.ResultsError`` (one line naming the file: what was expected, what was found) for
        a missing, empty, truncated, damaged (a checksum that does not match) or foreign file, or one whose
        histories do not have one row per output time."""
        path = Path(path)
        if not path.exists():
            raise ResultsError(path, "expected a flexmb results file, got no file there")
        if not path.is_file():
            raise ResultsError(path, "expected a flexmb results file, got a folder or a special file")
        size = path.stat().st_size
        if size == 0:
            raise ResultsError(path, "expected a flexmb results file (HDF5), got an empty file (0 bytes)")
        _check_seal(path, size)               # before HDF5 parses a byte of it
        import h5py
        try:
            hdf5 = h5py.is_hdf5(str(path))
        except Exception:  # noqa: BLE001 - an unreadable file is said below
            hdf5 = False
        if not hdf5:
            raise ResultsError(path, f"expected a flexmb results file (HDF5), got a file that is not HDF5 "
                                     f"({size} bytes; truncated at its start, or another format)")
        try:
            with h5py.File(path, "r") as f:
                if "time" not in f or "flexmb_version" not in f.attrs:
                    raise ResultsError(path, "expected a results file written by flexmb (a 'time' dataset and "
                                             "a 'flexmb_version' attribute), got another HDF5 file")
                res = cls._read_h5(f, h5py)
            res._check_rows()
        except ResultsError:
            raise
        except _RowMismatch as exc:
            raise ResultsError(path, f"expected one row per output time in every history, got {exc}; the file "
                                     "is damaged or not flexmb's") from None
        except Exception as exc:  # noqa: BLE001 - whatever a damaged file makes h5py raise is said in one line
            raise ResultsError(path, f"expected a complete flexmb results file ({size} bytes), got one that "
                                     f"cannot be read ({_read_problem(exc)}): truncated or damaged; run the "
                                     "scenario again") from None
        return res

    def _check_rows(self) -> None:
        """``_RowMismatch`` (a ``ValueError``) naming the first history whose shape does not fit the output
        times."""
        n = len(self.time)

        def need(where, a, *tail):
            if a is None:
                return
            shape = np.shape(a)
            if len(shape) != 1 + len(tail) or shape[0] != n or any(t is not None and s != t
                                                                    for s, t in zip(shape[1:], tail)):
                want = "(" + ", ".join([str(n)] + ["*" if t is None else str(t) for t in tail]) + ")"
                raise _RowMismatch(f"shape {shape} in '{where}' for {n} output times (expected {want})")

        if np.ndim(self.time) != 1:
            raise _RowMismatch(f"shape {np.shape(self.time)} in 'time' (expected one dimension)")
        for name, b in self.bodies.items():
            need(f"bodies/{name}/q_f", b.q_f, len(b.names))
            need(f"bodies/{name}/q_f_dot", b.q_f_dot, len(b.names))
            need(f"bodies/{name}/position", b.position, 3)
            need(f"bodies/{name}/rotation", b.rotation, 3, 3)
        for name, j in self.joints.items():
            need(f"joints/{name}/q", j.q, None)
            need(f"joints/{name}/v", j.v, None)
            need(f"joints/{name}/position", j.position, 3)
            need(f"joints/{name}/rotation", j.rotation, 3, 3)
            need(f"joints/{name}/driver_force", j.driver_force)
        for name, p in self.points.items():
            need(f"points/{name}/position", p.position, 3)
            need(f"points/{name}/displacement", p.displacement, 3)
        for group, items in (("forces", self.forces), ("constraints", self.constraints)):
            for name, e in items.items():
                for key in ("force", "torque", "point1", "point2"):
                    need(f"{group}/{name}/{key}", getattr(e, key), 3)
                need(f"{group}/{name}/joint_force", getattr(e, "joint_force", None))
        for key, e in (self.energy or {}).items():
            need(f"energy/{key}", e)

    @classmethod
    def _read_h5(cls, f, h5py) -> "Results":
        def text(value, default=""):
            if value is None:
                return default
            return value.decode() if isinstance(value, bytes) else str(value)

        def texts(values):
            return tuple(text(x) for x in (values if values is not None else []))

        def js(value, default):
            return default if value is None else json.loads(text(value))

        a = f.attrs
        time = f["time"][()]
        bodies: dict[str, BodyResult] = {}
        for body_name, g in _get(f, "bodies", {}).items():
            drawing = None
            if "drawing" in g:
                dr = g["drawing"]
                drawing = Drawing(dr["vertices"][()], dr["faces"][()], dr["normals"][()],
                                  dr["colors"][()], dr["shapes"][()],
                                  [(np.array(p, float), k) for p, k in js(_get(dr.attrs, "supports"), [])],
                                  float(_get(dr.attrs, "size", 0.0)))
            bodies[body_name] = BodyResult(
                names=texts(_get(g["q_f"].attrs, "names", [])), q_f=g["q_f"][()], q_f_dot=g["q_f_dot"][()],
                position=g["position"][()], rotation=g["rotation"][()],
                kind=text(_get(g.attrs, "kind"), "flexible"), length=float(_get(g.attrs, "length", 0.0)),
                coordinate_kinds=texts(_get(g.attrs, "coordinate_kinds")),
                coordinate_directions=texts(_get(g.attrs, "coordinate_directions")), drawing=drawing)
        joints: dict[str, JointResult] = {}
        joint_types: dict[str, str] = {}
        for joint_name, g in _get(f, "joints", {}).items():
            jt = text(_get(g.attrs, "type"))
            joints[joint_name] = JointResult(
                q=g["q"][()], v=g["v"][()],
                position=g["position"][()] if "position" in g else None,
                rotation=g["rotation"][()] if "rotation" in g else None,
                type=jt, axis=np.asarray(g.attrs["axis"], float) if "axis" in g.attrs else None,
                parent=text(_get(g.attrs, "parent")), child=text(_get(g.attrs, "child")),
                anchor=(_read_anchors(g) or [None])[0],
                driver_force=g["driver_force"][()] if "driver_force" in g else None)
            if jt:
                joint_types[joint_name] = jt
        points = {name: PointResult(text(_get(g.attrs, "body")), np.asarray(_get(g.attrs, "at"), float),
                                    g["position"][()], g["displacement"][()])
                  for name, g in _get(f, "points", {}).items()}
        forces = {}
        for name, g in _get(f, "forces", {}).items():
            forces[name] = ForceResult(
                text(_get(g.attrs, "type")), g["force"][()], g["torque"][()],
                g["point1"][()] if "point1" in g else None, g["point2"][()] if "point2" in g else None,
                g["joint_force"][()] if "joint_force" in g else None, texts(_get(g.attrs, "bodies")),
                text(_get(g.attrs, "joint")), tuple(_read_anchors(g)))
        constraints = {name: ConstraintResult(text(_get(g.attrs, "type")), g["force"][()], g["torque"][()],
                                              g["point1"][()], g["point2"][()],
                                              tuple(texts(_get(g.attrs, "bodies"))), tuple(_read_anchors(g)))
                       for name, g in _get(f, "constraints", {}).items()}
        energy = ({k: f["energy"][k][()] for k in ENERGY_KEYS} if "energy" in f else None)
        extra = {"joint_types": joint_types} if joint_types else {}
        extra["flexmb_version"] = text(_get(a, "flexmb_version"))
        if _get(a, "description") is not None:
            extra["description"] = text(_get(a, "description"))
        for key in _EXTRA_KEYS:
            if key in a:
                extra[key] = js(a[key], None)
        return cls(
            name=text(_get(a, "name")), time=time, bodies=bodies, joints=joints,
            scenario_yaml=text(_get(a, "scenario")), status=text(_get(a, "status"), "complete"),
            message=text(_get(a, "message")), steps=int(_get(a, "steps", 0)),
            rhs_evaluations=int(_get(a, "rhs_evaluations", 0)),
            wall_time_s=float(_get(a, "wall_time_s", 0.0)), t_end=float(_get(a, "t_end", 0.0)),
            extra=extra, points=points, forces=forces, constraints=constraints, energy=energy,
            warnings=list(js(_get(a, "warnings"), [])))

    @property
    def description(self) -> str:
        """The scenario's ``description`` (from ``extra`` or the resolved YAML), or ''."""
        desc = self.extra.get("description")
        if desc:
            return str(desc)
        if not self.scenario_yaml:
            return ""
        try:
            import yaml
            doc = yaml.safe_load(self.scenario_yaml)
        except Exception:  # noqa: BLE001 - a label is not worth failing for
            return ""
        return str(doc.get("description", "") or "") if isinstance(doc, dict) else ""


def _write_anchors(g, anchors) -> None:
    if not anchors:
        return
    ag = g.create_group("anchors", track_order=True)
    for i, a in enumerate(anchors):
        h = ag.create_group(str(i))
        h.attrs["body"] = a.body
        h.attrs["at"] = np.asarray(a.at, float)
        h.create_dataset("shapes", data=np.asarray(a.shapes, float).reshape(3, -1))
        h.create_dataset("rotations", data=np.asarray(a.rotations, float).reshape(3, -1))


def _read_anchors(g) -> list:
    if "anchors" not in g:
        return []
    out = []
    for key in sorted(g["anchors"], key=int):
        h = g["anchors"][key]
        body = h.attrs["body"]
        out.append(Anchor(body.decode() if isinstance(body, bytes) else str(body), np.asarray(h.attrs["at"], float),
                          h["shapes"][()], h["rotations"][()]))
    return out


def _file_digest(path, start: int) -> tuple[str, int]:
    """(SHA-256 hex, length) of the bytes of ``path`` from ``start`` on."""
    import hashlib
    h, n = hashlib.sha256(), 0
    with open(path, "rb") as f:
        f.seek(start)
        for block in iter(lambda: f.read(1 << 20), b""):
            h.update(block)
            n += len(block)
    return h.hexdigest(), n


def _seal_head(image: bytes) -> bytes:
    """The ``SEAL_BYTES`` user block that seals the HDF5 file image ``image`` (what follows it on disk)."""
    import hashlib
    head = f"{SEAL_MAGIC}sha256={hashlib.sha256(image).hexdigest()} bytes={len(image)}\n".encode("ascii")
    return head.ljust(SEAL_BYTES, b"\0")


def _seal(path) -> None:
    """(Re)write the seal of the HDF5 file ``path`` (one with a ``SEAL_BYTES`` user block) for its bytes now."""
    digest, n = _file_digest(path, SEAL_BYTES)
    head = f"{SEAL_MAGIC}sha256={digest} bytes={n}\n".encode("ascii")
    with open(path, "r+b") as f:
        f.write(head.ljust(SEAL_BYTES, b"\0"))


def _check_seal(path, size: int) -> None:
    """``ResultsError`` if ``path`` carries a seal its bytes do not match (nothing to check without one: a file
    of an earlier flexmb)."""
    import re
    with open(path, "rb") as f:
        head = f.read(SEAL_BYTES)
    m = re.match(rb"flexmb-results sha256=([0-9a-f]{64}) bytes=(\d+)\n", head)
    if m is None:
        if head.startswith(SEAL_MAGIC.encode()):
            raise ResultsError(path, "expected the seal at its start intact, got a damaged one: its bytes changed "
                                     "after it was written; run the scenario again")
        return
    want = int(m.group(2))
    have = size - SEAL_BYTES
    if have != want:
        raise ResultsError(path, f"expected {want + SEAL_BYTES} bytes (its length when written), got {size}: "
                                 f"{'truncated' if have < want else 'bytes added'}; run the scenario again")
    if _file_digest(path, SEAL_BYTES)[0] != m.group(1).decode():
        raise ResultsError(path, "expected bytes matching the checksum written with them, got others: a checksum "
                                 "does not match, its bytes changed after it was written; run the scenario again")


def _get(mapping, key, default=None):
    """``mapping[key]`` if the key is there, else ``default``; unlike h5py's ``get`` (``Mapping.get``), an
    object that is there but cannot be read (a damaged header) raises instead of reading as absent."""
    return mapping[key] if key in mapping else default


class _RowMismatch(ValueError):
    """A history of a results file whose rows are not the output times'."""


def _read_problem(exc: BaseException) -> str:
    """What went wrong reading a damaged file, in a few words."""
    text = " ".join(str(exc).split())
    if "filter" in text.lower() or "checksum" in text.lower():
        return "a checksum does not match: its bytes changed after it was written"
    return f"{type(exc).__name__}: {text}" if text else type(exc).__name__


def _finite(x) -> float | None:
    x = float(x)
    return x if math.isfinite(x) else None
