"""Reference kinematics: Pinocchio skeleton and closed-form drivers."""
