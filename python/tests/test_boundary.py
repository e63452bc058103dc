"""Moves between two states from Python (docs/theory.md §12.1): the keywords of sta.design,
the Protocol keeping them, and sta.simulate starting at the start state; the linear end is
checked against an RK4 of the linear pendulum written here. sta.sweep and sta.track take the
same keywords: their figures are the command line's for the same move, the sweep's those of
sta.simulate at each duration, and a tracked swinging start ends near rest."""

import json
import math

import numpy as np
import pytest

import sta
from cli_binary import run


def swinging(**extra):
    return sta.design(l=5, system="hanging", d=10, tf=8, start_theta_deg=[5],
                      start_omega_deg_s=[-3], **extra)


def test_the_linear_design_ends_at_rest_from_a_swinging_start():
    r = sta.simulate(swinging(), rtol=1e-12, atol=1e-15, trace_points=20001)
    e = r["linear"]["end_state_error"]
    assert max(e["theta_rad"] + e["theta_dot_rad_s"]) < 1e-12
    tr = r["trace"]
    t, a = np.asarray(tr["t"]), np.asarray(tr["a"])
    assert tr["theta"][0][0] == pytest.approx(math.radians(5), abs=1e-15)
    # an RK4 of l θ'' = −g θ − a over pairs of samples, from the start state
    s = np.array([math.radians(5), math.radians(-3)])
    f = lambda acc, s: np.array([s[1], (-9.81 * s[0] - acc) / 5.0])
    for k in range(0, len(t) - 2, 2):
        h = t[k + 2] - t[k]
        k1 = f(a[k], s)
        k2 = f(a[k + 1], s + h / 2 * k1)
        k3 = f(a[k + 1], s + h / 2 * k2)
        k4 = f(a[k + 2], s + h * k3)
        s = s + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    assert abs(s[0]) < 1e-10 and abs(s[1]) < 1e-10


def test_the_shooting_design_ends_at_rest_on_the_exact_model():
    r = sta.simulate(swinging(ansatz="exact-shooting"), rtol=1e-12, atol=1e-15)
    e = r["end_state_error"]
    assert max(e["theta_rad"] + e["theta_dot_rad_s"]) < 1e-9


def test_an_arrival_at_cruising_speed():
    p = sta.design(l=5, system="hanging", d=10, tf=8, end_v=0.5)
    r = sta.simulate(p, rtol=1e-12, atol=1e-15)
    assert r["cart_final_velocity_m_s"] == pytest.approx(0.5, abs=1e-9)
    assert max(r["linear"]["end_state_error"]["theta_rad"]) < 1e-12


def test_bad_start_states_raise_value_errors_naming_the_keyword():
    with pytest.raises(ValueError, match="start_theta_deg"):
        sta.design(l=5, d=1, tf=8, start_theta_deg=[1, 2])
    with pytest.raises(ValueError, match="start_v"):
        sta.design(l=5, d=1, tf=8, start_v=float("nan"))


SWING = dict(l=5, system="hanging", d=10)
START = dict(start_theta_deg=[5], start_omega_deg_s=[-3])
START_OPTIONS = ["--l", "5", "--system", "hanging", "--d", "10", "--start-theta-deg", "5",
                 "--start-omega-deg-s=-3"]


def test_the_sweep_from_a_swinging_start_is_the_command_lines_and_simulates_each_point():
    r = sta.sweep(**SWING, tf_min=6, tf_max=9, points=4, **START)
    cli = json.loads(run("sweep", *START_OPTIONS, "--tf-min", "6", "--tf-max", "9",
                         "--points", "4", "--format", "json").stdout)
    assert r["points"] == cli["points"]
    for p in r["points"]:
        one = sta.simulate(**SWING, tf=p["tf_s"], **START)
        assert p["status"] == "ok"
        assert p["fictitious_angle_deg"] == pytest.approx(one["fictitious_angle_deg"],
                                                          rel=1e-9, abs=1e-12)
        assert p["theta_final_rad"] == pytest.approx(one["theta_final_rad"], abs=1e-14)
    # the start state is not ignored: from rest the same durations leave other swings
    rest = sta.sweep(**SWING, tf_min=6, tf_max=9, points=4)
    assert [p["theta_final_rad"] for p in rest["points"]] != [
        p["theta_final_rad"] for p in r["points"]]


def test_the_optimal_tf_search_takes_the_start_state():
    r = sta.optimal_tf(**SWING, tf_min=6, tf_max=12, scan_points=7, xtol=1e-3, **START)
    cli = json.loads(run("optimal-tf", *START_OPTIONS, "--tf-min", "6", "--tf-max", "12",
                         "--scan-points", "7", "--xtol", "0.001", "--format", "json").stdout)
    assert r["tf_opt_s"] == cli["tf_opt_s"]
    assert r["fictitious_angle_deg"] == cli["fictitious_angle_deg"]


def test_tracking_a_swinging_start_is_the_command_lines_and_ends_near_rest():
    r = sta.track(**SWING, tf=8, **START)
    cli = json.loads(run("track", *START_OPTIONS, "--tf", "8", "--format", "json").stdout)
    for controller in ("open_loop", "tracked", "lqr_only"):
        assert r[controller] == cli[controller]
    # a Protocol designed between the two states is tracked from its start too
    given = sta.track(swinging())
    assert given["tracked"] == r["tracked"] and given["open_loop"] == r["open_loop"]
    # the design cancels the start swing: open loop and tracked end near rest at d, where the
    # rest-to-rest design from the same swinging start leaves about the start's swing
    for controller in ("open_loop", "tracked"):
        assert not r[controller]["fell"]
        assert r[controller]["fictitious_angle_deg"] < 0.1
        assert abs(r[controller]["cart_final_error_m"]) < 1e-3
    assert r["tracked"]["fictitious_angle_settled_deg"] < 0.01
    unplanned = sta.track(**SWING, tf=8, theta0_deg=5)
    assert unplanned["open_loop"]["fictitious_angle_deg"] > 4.0


def test_tracking_refuses_an_arrival_velocity_and_two_start_angles():
    with pytest.raises(ValueError, match="end_v"):
        sta.track(**SWING, tf=8, end_v=0.5)
    with pytest.raises(ValueError, match="theta0_deg"):
        sta.track(**SWING, tf=8, theta0_deg=2, **START)
