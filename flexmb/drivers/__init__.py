"""Drivers: prescribed joint motion q(t), v(t), a(t) in closed form (never by differencing).

``DRIVERS`` maps the name written in a scenario (``drivers.<joint>: {<name>: ...}``) to the class;
each kind is one file here. Units follow the joint: rad, rad/s, rad/s^2 for a revolute joint; m, m/s,
m/s^2 for a prismatic one.
"""
from __future__ import annotations

from .base import DRIVERS, Driver, make_driver  # noqa: F401
# registration, in the order the valid names are listed in messages
from . import speed  # noqa: F401, E402, I001
from . import ramp_exp  # noqa: F401, E402
from . import harmonic  # noqa: F401, E402
from . import spin_up  # noqa: F401, E402

__all__ = ["DRIVERS", "Driver", "make_driver"]

from .._lazy import submodule_getattr  # noqa: E402

__getattr__ = submodule_getattr(__name__, __path__)
