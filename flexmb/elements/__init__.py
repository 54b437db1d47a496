"""Force elements: springs, bushings (bearings), applied forces and torques, joint motors.

``FORCES`` maps the ``type`` written in a scenario (``forces.<name>: {type: ..., ...}``) to the class;
each element is one file here plus its import below. An element acts on body points (markers) through
their Jacobians (generalized force Jᵀ [F; τ]) or on a joint's coordinate, and reports its stored energy
and the power it feeds in (work) or takes out (dissipation) for the energy balance.
"""
from __future__ import annotations

from .base import FORCES, ForceElement, MarkerState  # noqa: F401
# registration, in the order the valid types are listed in messages
from . import spring_damper  # noqa: F401, E402, I001
from . import bushing  # noqa: F401, E402
from . import force  # noqa: F401, E402
from . import torque  # noqa: F401, E402
from . import motor  # noqa: F401, E402

__all__ = ["FORCES", "ForceElement", "MarkerState"]

from .._lazy import submodule_getattr  # noqa: E402

__getattr__ = submodule_getattr(__name__, __path__)
