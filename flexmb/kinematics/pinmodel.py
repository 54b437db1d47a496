"""The rigid skeleton as a Pinocchio model (the only module that imports pinocchio).

Each scenario joint becomes a Pinocchio joint (fixed joints become frames on their parent) and
creates a frame of the same name; a body's reference frame is the frame of the joint whose
``child`` it is. ``Skeleton.frame_state`` returns, for every body frame, the placement (R, A) in the
world and the LOCAL velocity [v̄, ω̄] and spatial acceleration [v̄̇, ω̄̇] that the FFR body needs.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from ..errors import ModelError
from ..scenario.spec import JointSpec, JointType

_AXIS_JOINTS = {
    (JointType.REVOLUTE, 0): pin.JointModelRX, (JointType.REVOLUTE, 1): pin.JointModelRY,
    (JointType.REVOLUTE, 2): pin.JointModelRZ, (JointType.PRISMATIC, 0): pin.JointModelPX,
    (JointType.PRISMATIC, 1): pin.JointModelPY, (JointType.PRISMATIC, 2): pin.JointModelPZ,
}


def _joint_model(spec: JointSpec):
    if spec.type is JointType.FREE:
        return pin.JointModelFreeFlyer()
    axis = np.asarray(spec.axis, float)
    for k in range(3):
        if abs(axis[k] - 1.0) < 1e-15 and np.count_nonzero(axis) == 1:
            return _AXIS_JOINTS[(spec.type, k)]()
    if spec.type is JointType.REVOLUTE:
        return pin.JointModelRevoluteUnaligned(axis)
    return pin.JointModelPrismaticUnaligned(axis)


@dataclass
class JointIndex:
    """Where a scenario joint lives in Pinocchio's q and v (nq = nv = 0 for fixed joints)."""
    name: str
    type: JointType
    idx_q: int
    nq: int
    idx_v: int
    nv: int


class Skeleton:
    """Pinocchio model + data of the scenario's joint tree."""

    def __init__(self, joints: dict[str, JointSpec], body_frames: dict[str, str]):
        """joints: scenario joints, parents before children; body_frames: body -> joint name."""
        model = pin.Model()
        pin_joint_of: dict[str, int] = {"world": 0}
        frame_of: dict[str, int] = {"world": 0}
        self.joints: dict[str, JointIndex] = {}
        for name, js in joints.items():
            if js.parent not in frame_of:
                raise ModelError(f"joint {name!r}: parent {js.parent!r} is not defined before it")
            parent_frame = model.frames[frame_of[js.parent]]
            placement = parent_frame.placement * pin.SE3(np.asarray(js.origin_rotation, float),
                                                        np.asarray(js.origin_position, float))
            parent_joint = parent_frame.parentJoint
            if js.type is JointType.FIXED:
                fid = model.addFrame(pin.Frame(name, parent_joint, frame_of[js.parent], placement,
                                               pin.FrameType.FIXED_JOINT))
                frame_of[name] = fid
                self.joints[name] = JointIndex(name, js.type, 0, 0, 0, 0)
                continue
            jid = model.addJoint(parent_joint, _joint_model(js), placement, name)
            fid = model.addJointFrame(jid, frame_of[js.parent])
            frame_of[name] = fid
            pin_joint_of[name] = jid
            jm = model.joints[jid]
            self.joints[name] = JointIndex(name, js.type, jm.idx_q, jm.nq, jm.idx_v, jm.nv)
        self.model = model
        self.data = model.createData()
        self.nq, self.nv = model.nq, model.nv
        self.body_frame_ids = {b: frame_of[j] for b, j in body_frames.items()}
        self._fids = list(self.body_frame_ids.values())

    def neutral(self) -> np.ndarray:
        return pin.neutral(self.model)

    def kinematics(self, q: np.ndarray, v: np.ndarray, a: np.ndarray) -> None:
        """Forward kinematics to second order; afterwards ``frame_*`` read the body frames."""
        pin.forwardKinematics(self.model, self.data, q, v, a)

    def frame_motion(self, fid: int) -> tuple[np.ndarray, np.ndarray]:
        """(V, Adot) LOCAL velocity [v̄, ω̄] (6,) and spatial acceleration [v̄̇, ω̄̇] (6,) of a frame
        after ``kinematics``."""
        V = pin.getFrameVelocity(self.model, self.data, fid, pin.LOCAL).vector
        A = pin.getFrameAcceleration(self.model, self.data, fid, pin.LOCAL).vector
        return V, A

    def frame_rotation(self, fid: int) -> np.ndarray:
        """A (3, 3) body -> world of a frame after ``kinematics`` (a copy)."""
        return pin.updateFramePlacement(self.model, self.data, fid).rotation.copy()

    def frame_placement(self, fid: int) -> tuple[np.ndarray, np.ndarray]:
        M = pin.updateFramePlacement(self.model, self.data, fid)
        return M.translation.copy(), M.rotation.copy()

    def frame_jacobian(self, q: np.ndarray, fid: int) -> np.ndarray:
        """LOCAL frame Jacobian (6, nv) after ``compute_jacobians(q)``."""
        return pin.getFrameJacobian(self.model, self.data, fid, pin.LOCAL)

    def compute_jacobians(self, q: np.ndarray) -> None:
        pin.computeJointJacobians(self.model, self.data, q)
