"""Results: HDF5 round trip, atomic save, summary values."""
from __future__ import annotations

import json

import h5py
import numpy as np
import pytest

import flexmb
from flexmb.results.data import BodyResult, JointResult, Results

N = 201
T_END = 0.02
A_Y1, A_Z2 = 0.25e-3, 3.0e-5          # amplitudes (m) of the synthetic coordinates


def make_results(n: int = N) -> Results:
    """Two bodies (a flexible shaft with five coordinates, a rigid hub without any), a free
    joint (q width 7, v width 6) and a revolute joint; seeded noise in the other columns."""
    rng = np.random.default_rng(7)
    t = np.linspace(0.0, T_END, n)
    names = ("axial.1", "y.1", "y.2", "z.1", "z.2")
    q = 1e-6 * rng.standard_normal((n, 5))
    q[:, 1] = A_Y1 * np.cos(2 * np.pi * 50 * t)          # |y.1| peaks at t = 0: exactly A_Y1
    q[:, 4] = -A_Z2 * np.sin(2 * np.pi * 25 * t)          # peaks at t = 0.01 (a sample): A_Z2
    q[:, 0] = 0.0
    rot = np.tile(np.eye(3), (n, 1, 1))
    shaft = BodyResult(names, q, rng.standard_normal((n, 5)), rng.standard_normal((n, 3)), rot)
    hub = BodyResult((), np.zeros((n, 0)), np.zeros((n, 0)), np.zeros((n, 3)), rot.copy())
    fq = rng.standard_normal((n, 7))
    fq[:, 3:] /= np.linalg.norm(fq[:, 3:], axis=1, keepdims=True)
    joints = {"float": JointResult(fq, rng.standard_normal((n, 6))),
              "spin": JointResult((235.6 * t)[:, None], np.full((n, 1), 235.6))}
    return Results(name="synthetic", time=t, bodies={"shaft": shaft, "hub": hub}, joints=joints,
                   scenario_yaml="name: synthetic\ndescription: two bodies, a free joint\n",
                   status="complete", message="", steps=123, rhs_evaluations=4567,
                   wall_time_s=1.5, t_end=T_END,
                   extra={"joint_types": {"float": "free", "spin": "revolute"}})


def assert_same(a: Results, b: Results) -> None:
    for key in ("name", "scenario_yaml", "status", "message", "steps", "rhs_evaluations",
                "wall_time_s", "t_end"):
        assert getattr(a, key) == getattr(b, key), key
    np.testing.assert_array_equal(a.time, b.time)
    assert list(a.bodies) == list(b.bodies)
    for name, body in a.bodies.items():
        other = b.bodies[name]
        assert other.names == body.names
        for key in ("q_f", "q_f_dot", "position", "rotation"):
            np.testing.assert_array_equal(getattr(other, key), getattr(body, key))
            assert getattr(other, key).shape == getattr(body, key).shape
    assert list(a.joints) == list(b.joints)
    for name, joint in a.joints.items():
        np.testing.assert_array_equal(b.joints[name].q, joint.q)
        np.testing.assert_array_equal(b.joints[name].v, joint.v)
        assert b.joints[name].q.shape == joint.q.shape


def test_round_trip(tmp_path):
    res = make_results()
    path = res.save(tmp_path / "sub" / "results.h5")     # the directory is created
    back = Results.load(path)
    assert_same(res, back)
    assert back["shaft"].names == ("axial.1", "y.1", "y.2", "z.1", "z.2")
    assert isinstance(back["shaft"].names[0], str)
    assert back.joints["float"].q.shape == (N, 7)
    assert back["hub"].q_f.shape == (N, 0)
    assert back.extra["joint_types"] == {"float": "free", "spin": "revolute"}
    assert back.extra["flexmb_version"] == flexmb.__version__
    assert back.description == "two bodies, a free joint"


def test_file_layout_matches_the_contract(tmp_path):
    res = make_results()
    res.save(tmp_path / "results.h5")
    with h5py.File(tmp_path / "results.h5", "r") as f:
        assert f["time"].shape == (N,)
        for key, shape in (("q_f", (N, 5)), ("q_f_dot", (N, 5)), ("position", (N, 3)),
                           ("rotation", (N, 3, 3))):
            assert f[f"bodies/shaft/{key}"].shape == shape
        assert [str(x) for x in f["bodies/shaft/q_f"].attrs["names"]] == list(res["shaft"].names)
        assert [str(x) for x in f["bodies/shaft/q_f_dot"].attrs["names"]] == list(res["shaft"].names)
        assert f["joints/float/q"].shape == (N, 7) and f["joints/float/v"].shape == (N, 6)
        attrs = dict(f.attrs)
        assert attrs["flexmb_version"] == flexmb.__version__
        assert attrs["scenario"] == res.scenario_yaml
        assert attrs["name"] == "synthetic" and attrs["status"] == "complete"
        assert attrs["steps"] == 123 and attrs["rhs_evaluations"] == 4567
        assert attrs["wall_time_s"] == 1.5 and attrs["t_end"] == T_END


def test_save_is_atomic(tmp_path, monkeypatch):
    path = tmp_path / "results.h5"
    make_results().save(path)
    before = path.read_bytes()
    calls = {"n": 0}
    original = h5py.Group.create_dataset

    def failing(self, *args, **kwargs):
        calls["n"] += 1
        if calls["n"] == 4:                              # midway through the bodies
            raise OSError("disk full (simulated)")
        return original(self, *args, **kwargs)

    monkeypatch.setattr(h5py.Group, "create_dataset", failing)
    other = make_results(n=11)
    with pytest.raises(OSError, match="disk full"):
        other.save(path)
    assert calls["n"] == 4
    assert path.read_bytes() == before                   # the earlier file is intact
    assert sorted(p.name for p in tmp_path.iterdir()) == ["results.h5"]   # no temporary left
    monkeypatch.undo()
    assert_same(make_results(), Results.load(path))


def test_summary_values():
    res = make_results()
    s = res.summary()
    assert s["name"] == "synthetic"
    assert s["t_end"] == T_END and s["time_reached"] == pytest.approx(T_END)
    assert s["steps"] == 123 and s["wall_time_s"] == 1.5 and s["status"] == "complete"
    assert set(s["max_abs"]) == {"shaft", "hub"}
    assert s["max_abs"]["hub"] == {}
    shaft = s["max_abs"]["shaft"]
    assert list(shaft) == ["axial.1", "y.1", "y.2", "z.1", "z.2"]
    assert shaft["axial.1"] == 0.0
    # Both peaks fall on samples (t = 0 and t = 0.01 s of a 1e-4 s grid): equal to rounding.
    assert shaft["y.1"] == pytest.approx(A_Y1, rel=1e-12)
    assert shaft["z.2"] == pytest.approx(A_Z2, rel=1e-12)
    expected = np.abs(res["shaft"].q_f[:, 2]).max()
    assert shaft["y.2"] == expected
    json.dumps(s, allow_nan=False)                       # valid JSON as written


def test_summary_of_a_failed_run_ignores_non_finite_samples():
    res = make_results()
    res.status, res.message = "failed", "state became non-finite"
    res["shaft"].q_f[-3:, :] = np.nan
    res["shaft"].q_f[-1, 1] = np.inf
    res.t_end = 1.0                                      # requested, not reached
    s = res.summary()
    assert s["t_end"] == 1.0 and s["time_reached"] == pytest.approx(T_END)
    assert s["max_abs"]["shaft"]["y.1"] == pytest.approx(A_Y1, rel=1e-12)
    json.dumps(s, allow_nan=False)
    empty = Results(name="e", time=np.zeros(0), bodies={"b": BodyResult(
        ("y.1",), np.zeros((0, 1)), np.zeros((0, 1)), np.zeros((0, 3)), np.zeros((0, 3, 3)))},
        joints={})
    assert empty.summary()["max_abs"] == {"b": {"y.1": None}}
    assert empty.summary()["time_reached"] == 0.0
