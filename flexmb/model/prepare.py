"""The one step from a scenario to the model every verb uses: built, bound to its initial state, frozen.

``prepare(scenario)`` builds the model (``flexmb.model.build.build_model``), takes the constraints' equations from
the initial configuration, makes the initial state consistent with them (``flexmb.model.initial``), gives the
force elements their initial point states (a ``spring_damper``'s default free length: the distance of its
points at the consistent start) and freezes the result (``flexmb.model.build.freeze``). ``flexmb run``, ``check
--build`` (both through ``flexmb.run.engine.preflight``), ``modes`` and the unbalance response
(``flexmb.analysis.modes.Linearizer``) and sweeps (``simulate`` and ``modes`` per case) all start here, so a model
is the same whichever verb reads it. A model from ``build_model`` alone is unbound: using one of its
elements or constraints raises ``flexmb.errors.ModelNotPrepared`` (a flexmb bug, not bad input).
"""
from __future__ import annotations

import numpy as np

from .dynamics import kinematics, make_data, marker_kin
from .initial import Consistency, make_consistent, raw_initial_state
from .build import Model, bind_constraints, build_model, freeze
from ..description.spec import Scenario


def prepare(scenario: Scenario) -> tuple[Model, np.ndarray, Consistency]:
    """(model, consistent initial state y0 (n_state,), ``Consistency``) of a scenario: the model built, its
    constraints bound to the initial configuration, the initial state made consistent, its force elements
    bound to that state, and the model frozen (``Model.bound``)."""
    model = build_model(scenario)
    data = make_data(model)
    y = raw_initial_state(model)
    if model.constraints:
        kinematics(model, data, 0.0, y)
        states = {k: marker_kin(model, data, k, jacobian=False) for c in model.constraints for k in (c.m1, c.m2)}
        model = bind_constraints(model, states)
        data = make_data(model)
    y, rep = make_consistent(model, data, y)
    if model.elements:
        kinematics(model, data, 0.0, y)
        for e in model.elements:
            e.obj.bind([marker_kin(model, data, m, jacobian=False).state() for m in e.markers])
    return freeze(model), y, rep
