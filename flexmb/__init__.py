"""flexmb: a general flexible-multibody dynamics engine (floating frame of reference).

Python API::

    import flexmb
    sc = flexmb.load("scenarios/shaft_base.yaml", overrides={"drivers.spin.speed": "10000 rpm"})
    res = flexmb.simulate(sc)
    res["shaft"].q_f, res["shaft"].names, res.time
"""
from __future__ import annotations

from ._version import __version__  # noqa: F401

from .errors import FlexmbError, ModelError, ScenarioError, SimulationFailed, SolverError  # noqa: F401


def _submodules() -> frozenset:
    """The names of flexmb's own modules and packages (``linear``, ``sweeps``, ``shapes``, ...)."""
    import pkgutil
    return frozenset(m.name for m in pkgutil.iter_modules(__path__) if not m.name.startswith("_"))


def __getattr__(name):
    """``flexmb.Results`` and every submodule (``flexmb.analysis.modes.unbalance_response``, ``flexmb.analysis.sweep``, ...),
    imported when first asked for: ``flexmb --help`` and ``check`` import none of them, and a documented call
    such as ``flexmb.analysis.modes.unbalance_response(sc, speeds)`` works after a plain ``import flexmb``."""
    if name == "Results":
        from .results.data import Results
        return Results
    if name in _submodules():
        import importlib
        return importlib.import_module(f".{name}", __name__)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def load(path, overrides=None):
    """Load and validate a scenario file; ``overrides`` maps dotted key paths to YAML text."""
    from .scenario import load_scenario
    return load_scenario(path, overrides)


def simulate(scenario, *, progress=None):
    """Integrate a scenario in time; returns ``Results`` (raises ``SimulationFailed``)."""
    from .run.engine import simulate as _simulate
    return _simulate(scenario, progress=progress)


def sweep(scenario, vary, *, client=None, **kw):
    """Run ``scenario`` for every combination of the ``vary`` values ({dotted key: SPEC or list}) on a local
    process pool, or on the Dask cluster of ``client`` (a ``distributed.Client``); returns the xarray Dataset
    (``max_abs``, ``status``, ``message``, one dimension per key) also written to ``<out>/sweep.h5``. Keywords:
    ``out``, ``workers``, ``scheduler``, ``zip``, ``keep``, ``retries``, ``overrides`` (as for ``load``: a dict
    ``{dotted.key: value}`` or a list of ``"KEY=VALUE"``) (see ``flexmb.analysis.sweep.sweep``). Run again with the
    same arguments, it resumes: only cases that finished, with every file they read unchanged, are read back.
    Ctrl-C, SIGTERM or SIGHUP raise ``flexmb.analysis.sweep.SweepInterrupted`` (a ``KeyboardInterrupt``)."""
    from .analysis.sweep import sweep as _sweep
    return _sweep(scenario, vary, client=client, **kw)


def modes(scenario, speeds=None, frame=None, *, joint=None):
    """Whirl frequencies and growth rates about steady spin; returns ``flexmb.modes.Campbell``
    (``.speeds``, ``.frequencies``, ``.growth_rates``, ``.whirl``, ``.critical_speeds``)."""
    from .analysis.modes import modes as _modes
    return _modes(scenario, speeds, frame, joint=joint)
