"""sta.Replanner (sta_core::Replanner, docs/theory.md §12.2): a re-plan from the design's own
state is the rest of the design (checked against Protocol.sample), and a re-plan from a
disturbed state reaches the target at rest (checked by an RK4 of the cart written here)."""

import numpy as np
import pytest

import sta


def own_state(p, t):
    s = p.sample(t)
    # the linear design's rates: a central difference of its angles
    h = 1e-6
    w = (p.sample(t + h)["angles"] - p.sample(t - h)["angles"]) / (2 * h)
    return np.concatenate([[s["x"], s["v"], s["a"]], s["angles"], w])


@pytest.mark.parametrize("l", [10.0, [1.0, 0.8]])
def test_a_replan_from_the_designs_own_state_is_the_rest_of_the_design(l):
    p = sta.design(l=l, d=2, tf=6)
    r = sta.Replanner(p)
    assert r.tf == 6 and r.target == 2
    plan = r.replan(2.0, own_state(p, 2.0))
    assert plan.start_time == 2.0 and plan.remaining == pytest.approx(4.0)
    for t in np.linspace(2.0, 6.0, 9):
        assert plan.acceleration(t) == pytest.approx(p.sample(t)["a"], abs=1e-6)
        assert plan.state(t)[0] == pytest.approx(p.sample(t)["x"], abs=1e-6)


def test_a_retargeted_replan_arrives_at_the_new_target_at_rest():
    p = sta.design(l=5, system="hanging", d=2, tf=6)
    r = sta.Replanner(p).with_target(3.0)
    assert r.target == 3.0
    state = own_state(p, 1.0)
    plan = r.replan(1.0, state)
    end = plan.state(6.0)
    assert end[0] == pytest.approx(3.0, abs=1e-9) and abs(end[1]) < 1e-9
    # an RK4 of x'' = a(t) from the measured state reaches the same end
    t, x = np.linspace(1.0, 6.0, 2001), np.array(state[:2])
    for k in range(len(t) - 1):
        h, a0, a1 = t[k + 1] - t[k], plan.acceleration(t[k]), plan.acceleration(t[k + 1])
        am = plan.acceleration(t[k] + h / 2)
        x = x + h * np.array([x[1] + h / 6 * (a0 + 2 * am), (a0 + 4 * am + a1) / 6])
    assert x[0] == pytest.approx(3.0, abs=1e-8) and abs(x[1]) < 1e-8


def test_the_replanner_refuses_what_it_cannot_replan():
    with pytest.raises(ValueError, match="plain linear design"):
        sta.Replanner(sta.design(l=10, d=2, tf=6, a_max=2))
    with pytest.raises(ValueError, match="state has 2 values"):
        sta.Replanner(sta.design(l=10, d=2, tf=6)).replan(1.0, [0.0, 0.0])
    with pytest.raises(ValueError):
        sta.Replanner(sta.design(l=10, d=2, tf=6)).replan(6.0, np.zeros(5))
