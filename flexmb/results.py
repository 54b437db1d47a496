"""Results of a time simulation: typed containers, HDF5 file and summary.

Layout of ``results.h5`` (see the README):
``/time`` (n,), ``/bodies/<body>/{q_f, q_f_dot}`` (n, n_f) with attribute ``names``,
``/bodies/<body>/position`` (n, 3), ``/bodies/<body>/rotation`` (n, 3, 3),
``/joints/<joint>/{q, v}`` (n, nq) and (n, nv) in Pinocchio's conventions;
root attributes ``scenario`` (resolved YAML text), ``flexmb_version``, ``name``, ``status``,
``message``, ``steps``, ``rhs_evaluations``, ``wall_time_s``, ``t_end``.
Each ``/joints/<joint>`` group may carry an attribute ``type`` ('revolute' | 'prismatic' |
'free' | 'fixed'), read back into ``Results.extra['joint_types']``.

``Results.save`` writes to a temporary file in the target directory and renames it into place,
so a file under the final name is always complete.
"""
from __future__ import annotations

import math
import os
import tempfile
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np


def _rows(a, n: int) -> np.ndarray:
    """``a`` as a float array (n, width): (n,) becomes (n, 1), an empty array (n, 0)."""
    a = np.asarray(a, dtype=float)
    if a.ndim == 2:
        return a
    if a.size == 0:
        return a.reshape(n, 0)
    return a.reshape(n, -1)


def default_file_mode() -> int:
    """0666 less the process umask: the mode ``open()`` would give a new file."""
    mask = os.umask(0)
    os.umask(mask)
    return 0o666 & ~mask


@dataclass
class BodyResult:
    names: tuple[str, ...]          # elastic coordinate names, e.g. ('axial.1', 'y.1', 'z.1')
    q_f: np.ndarray                 # (n, n_f) m
    q_f_dot: np.ndarray             # (n, n_f) m/s, body frame
    position: np.ndarray            # (n, 3) m, reference frame origin in world
    rotation: np.ndarray            # (n, 3, 3) reference frame orientation A (body -> world)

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

    def summary(self) -> dict:
        """The content of ``summary.json`` (SI units: s, m).

        ``t_end`` is the requested end time, ``time_reached`` the last output time, and
        ``max_abs`` = {body: {coordinate name: max |q_f| over time (m)}}.
        """
        wall = float(self.wall_time_s)
        return {
            "name": self.name,
            "t_end": float(self.t_end),
            "time_reached": self.time_reached,
            "steps": int(self.steps),
            "rhs_evaluations": int(self.rhs_evaluations),
            "wall_time_s": wall if math.isfinite(wall) else None,
            "status": self.status,
            "message": self.message,
            "max_abs": self.max_abs(),
        }

    # ------------------------------------------------------------------ HDF5 file
    def save(self, path) -> Path:
        """Write ``results.h5`` at ``path`` (layout in the module docstring) atomically.

        The file is written under a temporary name in the same directory (created if missing)
        and renamed into place only once complete; on any error the temporary file is removed
        and an existing file at ``path`` is left as it was. Returns the path written.
        """
        import h5py

        from . import __version__

        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp_name = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
        os.close(fd)
        tmp = Path(tmp_name)
        try:
            os.chmod(tmp, default_file_mode())    # mkstemp makes 0600; a results file is a normal file
            with h5py.File(tmp, "w") as f:
                self._write_h5(f, h5py, __version__)
            with open(tmp, "rb") as fh:      # the data reaches the disk before the rename
                os.fsync(fh.fileno())
            os.replace(tmp, path)
        except BaseException:
            tmp.unlink(missing_ok=True)
            raise
        return path

    def _write_h5(self, f, h5py, version: str) -> None:
        str_dt = h5py.string_dtype()
        f.attrs["scenario"] = self.scenario_yaml
        f.attrs["flexmb_version"] = version
        f.attrs["name"] = self.name
        f.attrs["status"] = self.status
        f.attrs["message"] = self.message
        f.attrs["steps"] = int(self.steps)
        f.attrs["rhs_evaluations"] = int(self.rhs_evaluations)
        f.attrs["wall_time_s"] = float(self.wall_time_s)
        f.attrs["t_end"] = float(self.t_end)
        time = np.asarray(self.time, dtype=float)
        n = time.shape[0]
        f.create_dataset("time", data=time)
        bodies = f.create_group("bodies", track_order=True)   # keep the given order
        for body_name, b in self.bodies.items():
            g = bodies.create_group(body_name)
            names = np.array(list(b.names), dtype=str_dt)
            n_f = len(b.names)
            for key in ("q_f", "q_f_dot"):
                data = np.asarray(getattr(b, key), dtype=float).reshape(n, n_f)
                d = g.create_dataset(key, data=data)
                d.attrs.create("names", names, dtype=str_dt)
            g.create_dataset("position", data=np.asarray(b.position, dtype=float).reshape(n, 3))
            g.create_dataset("rotation", data=np.asarray(b.rotation, dtype=float).reshape(n, 3, 3))
        joints = f.create_group("joints", track_order=True)
        joint_types = self.extra.get("joint_types", {}) or {}
        for joint_name, jr in self.joints.items():
            g = joints.create_group(joint_name)
            g.create_dataset("q", data=_rows(jr.q, n))
            g.create_dataset("v", data=_rows(jr.v, n))
            if joint_name in joint_types:
                g.attrs["type"] = str(joint_types[joint_name])

    @classmethod
    def load(cls, path) -> "Results":
        """Read a ``results.h5`` (or ``results.partial.h5``) written by :meth:`save`."""
        import h5py

        def text(value, default=""):
            if value is None:
                return default
            return value.decode() if isinstance(value, bytes) else str(value)

        with h5py.File(path, "r") as f:
            a = f.attrs
            time = f["time"][()]
            bodies: dict[str, BodyResult] = {}
            for body_name, g in f.get("bodies", {}).items():
                names = tuple(text(x) for x in g["q_f"].attrs.get("names", []))
                bodies[body_name] = BodyResult(
                    names=names, q_f=g["q_f"][()], q_f_dot=g["q_f_dot"][()],
                    position=g["position"][()], rotation=g["rotation"][()])
            joints: dict[str, JointResult] = {}
            joint_types: dict[str, str] = {}
            for joint_name, g in f.get("joints", {}).items():
                joints[joint_name] = JointResult(q=g["q"][()], v=g["v"][()])
                if "type" in g.attrs:
                    joint_types[joint_name] = text(g.attrs["type"])
            extra = {"joint_types": joint_types} if joint_types else {}
            extra["flexmb_version"] = text(a.get("flexmb_version"))
            return cls(
                name=text(a.get("name")), time=time, bodies=bodies, joints=joints,
                scenario_yaml=text(a.get("scenario")), status=text(a.get("status"), "complete"),
                message=text(a.get("message")), steps=int(a.get("steps", 0)),
                rhs_evaluations=int(a.get("rhs_evaluations", 0)),
                wall_time_s=float(a.get("wall_time_s", 0.0)), t_end=float(a.get("t_end", 0.0)),
                extra=extra)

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
