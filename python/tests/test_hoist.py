"""Hoisting during the move in Python (`docs/theory.md` §11.1): the keywords of `sta.design`,
and `sta.simulate` of the Protocol on the hoisting crane, checked against an independent RK4 of
the linear model written here."""

import math

import pytest

import sta

G = 9.81


def rope(t):
    """l, l' of the degree-7 step 8 -> 3 m over 20 s (T11.8), written out."""
    u = t / 20.0
    s = 35 * u**4 - 84 * u**5 + 70 * u**6 - 20 * u**7
    ds = 140 * u**3 * (1 - u) ** 3 / 20.0
    return 8.0 - 5.0 * s, -5.0 * ds


def trolley_acceleration(t):
    """x0'' of (T11.4) by central differences of x0 = x_L + l x_L''/(g - l'')."""

    def x0(t):
        u = t / 20.0
        a1 = 126 * u**5 - 420 * u**6 + 540 * u**7 - 315 * u**8 + 70 * u**9
        a1dd = (2520 * u**3 - 12600 * u**4 + 22680 * u**5 - 17640 * u**6 + 5040 * u**7) / 400.0
        sdd = 420 * u**2 * (1 - u) ** 2 * (1 - 2 * u) / 400.0
        l = rope(t)[0]
        return 20 * a1 + l * 20 * a1dd / (G + 5.0 * sdd)

    h = 1e-3
    return (x0(t + h) - 2 * x0(t) + x0(t - h)) / (h * h)


def test_the_hoisting_design_ends_at_rest_on_the_linear_model():
    p = sta.design(l=8, system="hanging", d=20, tf=20, l_final=3)
    assert p.label == "hoist"
    r = sta.simulate(p, rtol=1e-12, atol=1e-15)
    assert abs(r["linear"]["theta_final_rad"]) < 1e-12
    assert r["fictitious_angle_deg"] > 1e-6
    # an RK4 of l θ'' + 2 l' θ' + g θ = −x0'' (T11.2) of its own ends near rest too
    n = 4000
    h = 20.0 / n
    y = [0.0, 0.0]

    def f(t, y):
        l, ld = rope(t)
        return [y[1], (-trolley_acceleration(t) - 2 * ld * y[1] - G * y[0]) / l]

    for i in range(n):
        t = i * h
        k1 = f(t, y)
        k2 = f(t + h / 2, [y[j] + h / 2 * k1[j] for j in range(2)])
        k3 = f(t + h / 2, [y[j] + h / 2 * k2[j] for j in range(2)])
        k4 = f(t + h, [y[j] + h * k3[j] for j in range(2)])
        y = [y[j] + h / 6 * (k1[j] + 2 * k2[j] + 2 * k3[j] + k4[j]) for j in range(2)]
    assert abs(y[0]) < 1e-6 and abs(y[1]) < 1e-6


def test_the_exact_hoisting_design_ends_at_rest_on_the_exact_model():
    p = sta.design(l=8, system="hanging", d=20, tf=20, l_final=3, ansatz="exact")
    r = sta.simulate(p, rtol=1e-12, atol=1e-15)
    assert abs(r["theta_final_rad"]) <= 1e-9
    assert abs(r["theta_dot_final_rad_s"]) <= 1e-9


def test_the_hoist_is_in_the_description_and_refused_without_l_final():
    p = sta.design(l=8, system="hanging", d=20, tf=20, l_final=3, hoist_end=15)
    assert p.spec["choice"]["hoist"] == {"l_final": 3.0, "end": 15.0}
    with pytest.raises(ValueError, match="l_final"):
        sta.design(l=8, system="hanging", d=20, tf=20, hoist_end=15)
    with pytest.raises(ValueError, match="slack"):
        sta.design(l=8, system="hanging", d=1, tf=1, l_final=3)


def test_a_final_length_equal_to_the_start_is_no_hoisting():
    a = sta.simulate(sta.design(l=8, system="hanging", d=20, tf=20))
    b = sta.simulate(sta.design(l=8, system="hanging", d=20, tf=20, l_final=8))
    assert a == b
    assert math.isfinite(a["fictitious_angle_deg"])


def test_tracking_a_hoisting_move_tracks_the_hoisting_crane():
    p = sta.design(l=8, system="hanging", d=20, tf=20, l_final=3)
    out = sta.track(p, plant_l=8.5)
    open_loop = out["open_loop"]["fictitious_angle_deg"]
    # the open loop is the hoisting crane's, as sta.simulate measures it (T11.17)
    alone = sta.simulate(p, plant_l=8.5)["fictitious_angle_deg"]
    assert abs(open_loop - alone) <= 1e-4 * alone
    # the TVLQR cuts the swing at tf to about a quarter and, once settled, to a few 1e-4 deg
    tracked = out["tracked"]
    assert tracked["fictitious_angle_deg"] < 0.5 * open_loop
    assert tracked["fictitious_angle_settled_deg"] < 0.01 * open_loop
    with pytest.raises(ValueError, match="l-final|l_final|hoisting"):
        sta.track(p, measure="angle", rate=50, noise_deg=0.01)
