"""The outputs' lean path for prescribed models (``measure_prescribed``: every body's terms at all samples at
once) against the general one (``measure_general``: the full equations solved once per sample): the same
frames, joints, points, driver forces and energies, to round-off, on scenarios with gravity, damping, a
shaken base, second-order fields, a finite-element rotor and a solid."""
from pathlib import Path

import numpy as np
import pytest

import flexmb
from flexmb.run import measure as measure_module
from flexmb.run.engine import output_times, preflight
from flexmb.run.measure import lean_applies, measure, measure_batched, measure_general, measure_prescribed
from flexmb.solve.integrate import integrate

REPO = Path(__file__).resolve().parents[1]


def _compare(lean, ref):
    for key in ("bodies", "joints", "joint_qv", "points"):
        for k, (a, b) in ref[key].items():
            _close(lean[key][k][0], a, f"{key}.{k}[0]")
            _close(lean[key][k][1], b, f"{key}.{k}[1]")
    # a driver force that is zero (a steady spin) is round-off of terms the size of the largest driver force
    big = max([float(np.abs(f).max()) for f in ref["driver_force"].values()] + [1e-300])
    for k, f in ref["driver_force"].items():
        np.testing.assert_allclose(lean["driver_force"][k], f, rtol=0, atol=1e-11 * big, err_msg=k)
    for key in ("forces", "constraints"):
        for i, (a, b) in enumerate(zip(lean[key], ref[key])):
            for field, x in b.items():
                if x is not None:
                    _close(a[field], x, f"{key}[{i}].{field}")
    assert (ref["energy"] is None) == (lean["energy"] is None)
    if ref["energy"] is not None:
        scale = max(np.abs(ref["energy"][j]).max() for j in ("kinetic", "strain", "work"))
        for k, e in ref["energy"].items():
            np.testing.assert_allclose(lean["energy"][k], e, rtol=0, atol=1e-11 * scale, err_msg=k)
        assert lean["energy_quadrature_error"] == pytest.approx(ref["energy_quadrature_error"], rel=1e-6,
                                                                abs=1e-12 * scale)


def _close(a, b, what):
    a, b = np.asarray(a, float), np.asarray(b, float)
    scale = max(float(np.abs(b).max(initial=0.0)), 1e-300)
    # round-off of the same sums in another order (batched products against per-sample ones): 1e-11 of the
    # quantity's largest value over the run (the kinetic energy of a spinning body sums terms ~1e4 times the
    # elastic part, so its round-off is that much larger relative to the elastic share)
    np.testing.assert_allclose(a, b, rtol=0, atol=1e-11 * scale, err_msg=what)


@pytest.mark.parametrize("name, overrides", [
    ("shaft_base.yaml", {"solver.t_end": "0.02 s"}),                          # shaken base, exact
    ("shaft_ramp_2250.yaml", {"solver.t_end": "0.05 s"}),                     # run-up, DOP853
    ("shaft_internal_damping.yaml", {"solver.t_end": "0.02 s"}),              # material + external damping
    ("kane_spinup.yaml", {"solver.t_end": "0.5 s"}),                          # geometric stiffening (Γ)
    ("hanging_rod.yaml", {"solver.t_end": "0.05 s"}),                         # gravity
    ("shaft_base_fe.yaml", {"solver.t_end": "0.005 s"}),                      # FE rotor (second-order field)
    ("solid_cantilever.yaml", {"solver.t_end": "0.005 s"}),                   # fe_solid, gravity
])
def test_lean_outputs_equal_the_general_path(name, overrides, monkeypatch):
    sc = flexmb.load(str(REPO / "scenarios" / name), overrides=overrides)
    model, _, _, problem, method, _ = preflight(sc)
    assert lean_applies(model), name
    t = output_times(sc.solver.t_end, sc.solver.output_step)
    r = integrate(problem, t, method=method, rtol=sc.solver.rtol, atol=sc.solver.atol)
    monkeypatch.setattr(measure_module, "CHUNK", 7)              # several chunks of the bodies' terms
    lean, ref = measure_prescribed(model, r.t, r.y), measure_general(model, r.t, r.y)
    _compare(lean, ref)


@pytest.mark.parametrize("name, overrides", [
    ("shaft_motor_runup.yaml", {"solver.t_end": "0.05 s"}),                   # motor, undriven spin, damping
    ("rotor_sommerfeld_pass.yaml", {"solver.t_end": "1 s"}),                  # bushings, motor, rigid rotor
    ("slider_crank.yaml", {"solver.t_end": "0.01 s"}),                        # a constraint (KKT)
    ("arm_link_fall.yaml", {"solver.t_end": "0.05 s"}),                       # joint on a flexible body's point
    ("arm_link_closed.yaml", {"solver.t_end": "0.05 s"}),                     # free joint + constraint
    ("free_tube.yaml", {"solver.t_end": "0.01 s"}),                           # free flyer
    ("rotor_two_disks.yaml", {"solver.t_end": "0.01 s"}),                     # FE rotor on bearings (prescribed)
    ("stepped_rotor.yaml", {"solver.t_end": "0.002 s"}),                      # damped anisotropic bearings
])
def test_batched_outputs_equal_the_per_sample_path(name, overrides, monkeypatch):
    """The two-pass outputs (``measure_batched``: per sample the kinematics, elements and constraint rows; the
    bodies' terms and the solves of a chunk of samples at once; chunks of 7 here, several per run, the last one
    short) against ``measure_general`` (one full solve per sample): frames, joints, points, force elements,
    constraint reactions, driver forces and the energy balance."""
    sc = flexmb.load(str(REPO / "scenarios" / name), overrides=overrides)
    model, _, _, problem, method, _ = preflight(sc)
    assert not lean_applies(model), name
    t = output_times(sc.solver.t_end, sc.solver.output_step)
    r = integrate(problem, t, method=method, rtol=sc.solver.rtol, atol=sc.solver.atol)
    monkeypatch.setattr(measure_module, "CHUNK", 7)
    assert len(r.t) > 2 * 7, len(r.t)
    batched, ref = measure(model, r.t, r.y), measure_general(model, r.t, r.y)
    _compare(batched, ref)
    _compare(measure_batched(model, r.t, r.y, energy=False), measure_general(model, r.t, r.y, energy=False))


def test_models_with_elements_or_free_joints_keep_the_general_path():
    """A rotor on bushings (force elements) and a free-falling arm (undriven joints) are measured per sample."""
    for name in ("rotor_two_disks.yaml", "arm_link_fall.yaml"):
        model = preflight(flexmb.load(str(REPO / "scenarios" / name)))[0]
        assert not lean_applies(model), name
