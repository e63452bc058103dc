"""Moves between two states from Python (docs/theory.md §12.1): the keywords of sta.design,
the Protocol keeping them, and sta.simulate starting at the start state; the linear end is
checked against an RK4 of the linear pendulum written here."""

import math

import numpy as np
import pytest

import sta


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
