"""The rigid skeleton as a Pinocchio model (the only module that imports pinocchio).

Each scenario joint becomes a Pinocchio joint (fixed joints become frames on their parent) and a frame
of the same name; a body's reference frame is the frame of the joint whose ``child`` it is.

Body points (markers) are Pinocchio frames too. On a rigid body (or the world) a marker is a frame fixed
at the point. On a flexible body the point moves by S(P) q_f and its material turns by Ψ(P) q_f: the
marker hangs on two *virtual joints* placed at the undeformed point, a 3-D translation (its coordinates
S(P) q_f in body axes) and a Z-Y-X rotation (angles (Ψ_z, Ψ_y, Ψ_x) q_f; to first order the rotation
I + (Ψ q_f)~). Both are linear in q_f with constant coefficients and have q̇ = v, so their velocities
are T_m q̇_f with a constant T_m and their accelerations T_m q̈_f: Pinocchio's recursions then give the
marker's placement, velocity, Jacobian and drift acceleration, and whatever hangs below the marker (a
joint on the tip of a beam) moves and turns with the material there.

``Skeleton`` is built once (joints, then markers) and holds the Pinocchio model and its data (the
workspace of the kinematics).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from ..registry import Registry
from ..description.spec import JointSpec, JointType

LOCAL = pin.ReferenceFrame.LOCAL
WORLD_ALIGNED = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED

JOINT_MODELS: Registry = Registry("joint type")
"""JointType -> (spec -> Pinocchio joint model or None for a fixed joint)."""

_AXIS_JOINTS = {
    (JointType.REVOLUTE, 0): pin.JointModelRX, (JointType.REVOLUTE, 1): pin.JointModelRY,
    (JointType.REVOLUTE, 2): pin.JointModelRZ, (JointType.PRISMATIC, 0): pin.JointModelPX,
    (JointType.PRISMATIC, 1): pin.JointModelPY, (JointType.PRISMATIC, 2): pin.JointModelPZ,
}


def _axis_joint(spec: JointSpec):
    axis = np.asarray(spec.axis, float)
    for k in range(3):
        if abs(axis[k] - 1.0) < 1e-15 and np.count_nonzero(axis) == 1:
            return _AXIS_JOINTS[(spec.type, k)]()
    if spec.type is JointType.REVOLUTE:
        return pin.JointModelRevoluteUnaligned(axis)
    return pin.JointModelPrismaticUnaligned(axis)


JOINT_MODELS.register(JointType.REVOLUTE)(_axis_joint)
JOINT_MODELS.register(JointType.PRISMATIC)(_axis_joint)
JOINT_MODELS.register(JointType.FREE)(lambda spec: pin.JointModelFreeFlyer())
JOINT_MODELS.register(JointType.FIXED)(lambda spec: None)


@dataclass
class JointIndex:
    """Where a scenario joint lives in Pinocchio's q and v (nq = nv = 0 for fixed joints)."""
    name: str
    type: JointType
    idx_q: int
    nq: int
    idx_v: int
    nv: int
    frame_id: int


@dataclass
class MarkerIndex:
    """A marker frame; on a flexible body also its virtual joints' q/v entries (6 of each: the
    translation x, y, z then the Z-Y-X angles)."""
    frame_id: int
    idx_q: int = -1
    idx_v: int = -1

    @property
    def virtual(self) -> bool:
        return self.idx_v >= 0


def _se3(rotation, translation):
    return pin.SE3(np.asarray(rotation, float), np.asarray(translation, float))


class Skeleton:
    """Pinocchio model + data of the joint tree with its markers (build, then ``finish``)."""

    def __init__(self):
        self.model = pin.Model()
        self.joints: dict[str, JointIndex] = {}
        self.frame_of: dict[str, int] = {"world": 0}

    # ------------------------------------------------------------------ building
    def add_joint(self, spec: JointSpec, parent_frame: int) -> JointIndex:
        """Add a scenario joint on the frame ``parent_frame`` (world, a joint frame or a marker)."""
        model = self.model
        pf = model.frames[parent_frame]
        placement = pf.placement * _se3(spec.origin_rotation, spec.origin_position)
        jm = JOINT_MODELS[spec.type](spec)
        if jm is None:
            fid = model.addFrame(pin.Frame(spec.name, pf.parentJoint, parent_frame, placement,
                                           pin.FrameType.FIXED_JOINT))
            ji = JointIndex(spec.name, spec.type, 0, 0, 0, 0, fid)
        else:
            jid = model.addJoint(pf.parentJoint, jm, placement, spec.name)
            fid = model.addJointFrame(jid, parent_frame)
            j = model.joints[jid]
            ji = JointIndex(spec.name, spec.type, j.idx_q, j.nq, j.idx_v, j.nv, fid)
        self.joints[spec.name] = ji
        self.frame_of[spec.name] = fid
        return ji

    def add_marker(self, name: str, parent_frame: int, point, *, flexible: bool) -> MarkerIndex:
        """A marker at ``point`` (m, in the axes of ``parent_frame``); ``flexible``: on virtual joints."""
        model = self.model
        pf = model.frames[parent_frame]
        placement = pf.placement * _se3(np.eye(3), point)
        if not flexible:
            fid = model.addFrame(pin.Frame(name, pf.parentJoint, parent_frame, placement,
                                           pin.FrameType.OP_FRAME))
            return MarkerIndex(fid)
        j1 = model.addJoint(pf.parentJoint, pin.JointModelTranslation(), placement, name + ".translation")
        j2 = model.addJoint(j1, pin.JointModelSphericalZYX(), pin.SE3.Identity(), name + ".rotation")
        fid = model.addFrame(pin.Frame(name, j2, parent_frame, pin.SE3.Identity(), pin.FrameType.OP_FRAME))
        jt = model.joints[j1]
        return MarkerIndex(fid, jt.idx_q, jt.idx_v)

    def finish(self) -> None:
        self.nq, self.nv = self.model.nq, self.model.nv

    def make_data(self):
        """A fresh Pinocchio workspace for this model."""
        return self.model.createData()

    # ------------------------------------------------------------------ evaluation (model, data, ...)
    def neutral(self) -> np.ndarray:
        return pin.neutral(self.model)

    def kinematics(self, data, q: np.ndarray, v: np.ndarray, a: np.ndarray) -> None:
        """Forward kinematics to second order; afterwards the ``frame_*`` functions read frames."""
        pin.forwardKinematics(self.model, data, q, v, a)

    def jacobians(self, data) -> None:
        """Joint Jacobians at the configuration of the last ``kinematics`` call."""
        pin.computeJointJacobians(self.model, data)

    def frame_motion(self, data, fid: int) -> tuple[np.ndarray, np.ndarray]:
        """(V, Adot) LOCAL velocity [v̄, ω̄] (6,) and spatial acceleration [v̄̇, ω̄̇] (6,) of a frame."""
        V = pin.getFrameVelocity(self.model, data, fid, LOCAL).vector
        A = pin.getFrameAcceleration(self.model, data, fid, LOCAL).vector
        return V, A

    def frame_world_motion(self, data, fid: int) -> tuple[np.ndarray, np.ndarray]:
        """(V, Acl): velocity [ṗ, ω] (6,) and classical acceleration [p̈, ω̇] (6,) of the frame origin,
        world axes."""
        V = pin.getFrameVelocity(self.model, data, fid, WORLD_ALIGNED).vector
        A = pin.getFrameClassicalAcceleration(self.model, data, fid, WORLD_ALIGNED).vector
        return V, A

    def frame_rotation(self, data, fid: int) -> np.ndarray:
        """A (3, 3) frame -> world after ``kinematics`` (a new array: the bindings copy)."""
        return pin.updateFramePlacement(self.model, data, fid).rotation

    def frame_placement(self, data, fid: int) -> tuple[np.ndarray, np.ndarray]:
        """(position (3,), A (3, 3)) of a frame in the world (new arrays: the bindings copy, so they
        keep their values through later ``kinematics`` calls; tests/test_kinematics.py checks it)."""
        M = pin.updateFramePlacement(self.model, data, fid)
        return M.translation, M.rotation

    def frame_jacobian(self, data, fid: int) -> np.ndarray:
        """LOCAL frame Jacobian (6, nv) after ``jacobians`` (eigenpy gives a 6 x 1 matrix as (6,))."""
        return pin.getFrameJacobian(self.model, data, fid, LOCAL).reshape(6, self.nv)

    def frame_jacobian_world(self, data, fid: int) -> np.ndarray:
        """World-aligned frame Jacobian (6, nv): [ṗ; ω] = J v, after ``jacobians``."""
        return pin.getFrameJacobian(self.model, data, fid, WORLD_ALIGNED).reshape(6, self.nv)

    def path(self, fid: int) -> list[int]:
        """Pinocchio joint ids from the root to the joint carrying frame ``fid``."""
        return list(self.model.supports[self.model.frames[fid].parentJoint])
