"""Exception hierarchy of flexmb.

The CLI maps ``ScenarioError``/``ModelError`` to exit code 2 (bad input) and
``SimulationFailed`` to exit code 3; anything else is exit code 1.
"""
from __future__ import annotations


class FlexmbError(Exception):
    """Base class of every error flexmb raises on purpose."""


class ScenarioError(FlexmbError):
    """Bad scenario input. ``problems`` holds one formatted line per problem:
    ``file:line:col: key.path: expected ..., got ...``."""

    def __init__(self, problems: list[str] | str):
        if isinstance(problems, str):
            problems = [problems]
        self.problems = list(problems)
        super().__init__("\n".join(self.problems))


class ModelError(FlexmbError):
    """A model that is well-formed YAML but physically or structurally invalid."""


class SolverError(FlexmbError):
    """The numerical solution failed."""


class SimulationFailed(SolverError):
    """The state became non-finite (or the integrator gave up).

    ``partial`` holds the ``Results`` computed up to ``t_fail`` (seconds)."""

    def __init__(self, message: str, *, t_fail: float, partial=None):
        super().__init__(message)
        self.t_fail = t_fail
        self.partial = partial


class ModelBreakdown(RuntimeError):
    """The model stops being valid during a run (e.g. a mass matrix that is no longer positive
    definite); the integration ends as failed with this message."""


class ModelNotPrepared(RuntimeError):
    """A flexmb bug, not bad input: a model part used before ``flexmb.model.prepare.prepare`` bound it (a force
    element's default free length, a constraint's equations, taken from the initial configuration), or
    bound or changed after the model was frozen."""
