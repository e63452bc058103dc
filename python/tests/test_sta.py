"""The Python package against the library's figures: the paper's Fig. 3, a chain, a limit,
the errors, and sampling without a Python loop."""

import json
import math
import pickle
import time
from pathlib import Path

import numpy as np
import pytest

import sta

FIG3 = 0.3810991898  # the paper's Fig. 3 Θ (deg), l = 10 m, d = 2 m, tf = 6 s


def test_fig3_theta_at_defaults():
    r = sta.simulate(l=10, d=2, tf=6)
    assert math.isclose(r["fictitious_angle_deg"], FIG3, rel_tol=1e-6)
    assert r["fell"] is False and r["fell_at_s"] is None
    assert r["params"]["ansatz"] == "poly7"
    assert math.isclose(r["cart_final_m"], 2.0, abs_tol=1e-12)
    assert len(r["links"]) == 1


def test_fig3_theta_at_tight_tolerance():
    r = sta.simulate(sta.Pendulum(10.0), d=2, tf=6, rtol=1e-12)
    assert math.isclose(r["fictitious_angle_deg"], FIG3, rel_tol=1e-9)
    assert r["params"]["rtol"] == 1e-12


def test_simulate_keys_are_the_cli_keys():
    r = sta.simulate(l=10, d=2, tf=6)
    for key in [
        "fictitious_angle_deg", "excitation_out_of_range", "theta_final_rad",
        "theta_dot_final_rad_s", "max_abs_theta_deg", "fell", "fell_at_s", "linear",
        "integrator", "params", "cart_final_m", "cart_final_velocity_m_s",
        "peak_velocity_m_s", "peak_acceleration_m_s2", "peak_jerk_m_s3", "cart_min_m",
        "cart_max_m", "conditions", "links", "excitation_energy_j_per_kg", "modes",
        "theta_error_estimate_deg",
    ]:
        assert key in r, key
    for key in ["l", "d", "tf", "g", "system", "plant_l", "plant_g", "method", "rtol", "atol",
                "high_accuracy", "deviation_formulation", "ansatz", "robust", "limits",
                "objective"]:
        assert key in r["params"], key
    json.dumps(r)  # plain JSON-compatible values


def test_protocol_simulated_equals_keywords():
    p = sta.design(l=10, d=2, tf=6)
    assert p.duration == 6.0 and p.label == "poly7" and p.links == 1 and not p.is_exact
    a = sta.simulate(p)["fictitious_angle_deg"]
    b = sta.simulate(l=10, d=2, tf=6)["fictitious_angle_deg"]
    assert a == b
    with pytest.raises(ValueError):
        sta.simulate(p, tf=5)


def test_hanging_double_pendulum_per_link():
    crane = sta.Chain([1.0, 1.0], system="hanging")
    p = sta.design(crane, d=2, tf=3)
    assert p.links == 2 and p.label == "poly:11"
    r = sta.simulate(p)
    assert len(r["links"]) == 2
    assert len(r["linear"]["links"]) == 2
    assert r["fell"] is False
    assert abs(r["fictitious_angle_deg"] - 0.27) < 0.01  # the simulator's documented figure
    assert r["links"][0]["theta_final_rad"] == r["theta_final_rad"]
    assert r["max_abs_theta_deg"] == max(k["max_abs_theta_deg"] for k in r["links"])
    assert r["params"]["l"] == [1.0, 1.0] and r["params"]["system"] == "hanging"
    # keywords give the same
    same = sta.simulate(l=[1, 1], system="hanging", d=2, tf=3)
    assert same["fictitious_angle_deg"] == r["fictitious_angle_deg"]
    s = p.sample(np.linspace(0, 3, 301))
    assert s["angles"].shape == (301, 2)
    assert abs(s["x"][-1] - 2.0) < 1e-12 and abs(s["x"][0]) < 1e-12


def test_exact_design_is_simulated_in_the_deviation_form():
    r = sta.simulate(l=10, d=2, tf=6, ansatz="exact", error_estimate=True)
    assert r["params"]["deviation_formulation"] is True
    assert r["fictitious_angle_deg"] < 1e-3
    assert r["theta_error_estimate_deg"] is not None
    assert sta.simulate(l=10, d=2, tf=6)["params"]["deviation_formulation"] is False


def test_exact_chain_design_ends_at_rest_at_rtol_1e_12():
    # the inverted double pendulum where the linear design leaves Θ ≈ 97°
    r = sta.simulate(l=[1, 1], d=0.2, tf=2, ansatz="exact", rtol=1e-12, atol=1e-14)
    assert r["params"]["deviation_formulation"] is False
    assert r["integrator"]["error_control"] == "final"
    for link in r["links"]:
        assert abs(link["theta_final_rad"]) <= 1e-9
        assert abs(link["theta_dot_final_rad_s"]) <= 1e-9
    assert r["fictitious_angle_deg"] < 1e-6
    assert sta.simulate(l=[1, 1], d=0.2, tf=2)["fictitious_angle_deg"] > 45


def test_mismatched_plant_changes_theta():
    nominal = sta.simulate(l=10, d=2, tf=6)["fictitious_angle_deg"]
    off = sta.simulate(l=10, d=2, tf=6, plant_l=10.5)
    assert off["params"]["plant_l"] == 10.5
    assert off["fictitious_angle_deg"] != nominal


def test_a_design_drives_a_plant_of_another_number_of_links():
    # the crane's hook and load designed, the hook alone simulated (as --plant-l does): the
    # designed cart motion drives any plant; checked against RK4 on the hanging pendulum's
    # equation l θ'' = −g sin θ − cos θ a(t), with a(t) sampled from the protocol
    p = sta.design(l=[1, 1], d=2, tf=3, system="hanging")
    r = sta.simulate(p, plant_l=1.0, rtol=1e-12, atol=1e-14)
    assert len(r["links"]) == 1 and r["params"]["plant_l"] == 1.0
    g, n = 9.81, 3000
    h = 3.0 / n
    a = p.sample(np.linspace(0.0, 3.0, 2 * n + 1))["a"]

    def f(k, y):
        return np.array([y[1], -g * np.sin(y[0]) - np.cos(y[0]) * a[k]])

    y = np.zeros(2)
    for i in range(n):
        k1 = f(2 * i, y)
        k2 = f(2 * i + 1, y + 0.5 * h * k1)
        k3 = f(2 * i + 1, y + 0.5 * h * k2)
        k4 = f(2 * i + 2, y + h * k3)
        y = y + h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4)
    assert abs(r["theta_final_rad"] - y[0]) < 1e-10 * max(1.0, abs(y[0]))
    assert abs(r["theta_dot_final_rad_s"] - y[1]) < 1e-10 * max(1.0, abs(y[1]))
    # the deviation form follows the design's two reference angles, which this plant lacks
    with pytest.raises(ValueError, match="direct form"):
        sta.simulate(p, plant_l=1.0, high_accuracy=True)


def test_a_max_is_honoured_on_the_sampled_protocol():
    # poly7 peaks at 1.50 m/s²; the least peak in bernstein:20 is 0.89 m/s²
    p = sta.design(l=10, d=2, tf=6, ansatz="bernstein:20", a_max=1.0)
    s = p.sample(np.linspace(0, p.duration, 20001))
    peak = np.abs(s["a"]).max()
    assert peak <= 1.0 * (1 + 1e-6), peak
    assert p.report["peak_acceleration_m_s2"] <= 1.0 * (1 + 1e-6)
    assert p.report["optimiser"]
    assert abs(s["x"][-1] - 2.0) < 1e-9
    # and the unconstrained poly7 move exceeds it
    free = sta.design(l=10, d=2, tf=6).sample(np.linspace(0, 6, 20001))
    assert np.abs(free["a"]).max() > 1.4


def test_sample_arrays_and_end_values():
    p = sta.design(l=10, d=2, tf=6)
    s = p.sample([0, 1, 2, 3, 6])  # lists and ints are converted
    assert set(s) == {"t", "x", "v", "a", "jerk", "angles"}
    for k in ["t", "x", "v", "a", "jerk"]:
        assert isinstance(s[k], np.ndarray) and s[k].dtype == np.float64 and s[k].shape == (5,)
    assert s["angles"].shape == (5, 1)
    assert s["x"][0] == 0.0 and abs(s["x"][-1] - 2.0) < 1e-12
    assert abs(s["v"][-1]) < 1e-12 and abs(s["angles"][-1, 0]) < 1e-12


def test_million_samples_without_a_python_loop():
    p = sta.design(l=10, d=2, tf=6)
    t = np.linspace(0.0, 6.0, 1_000_000)
    p.sample(t[:10])  # warm up
    start = time.perf_counter()
    s = p.sample(t)
    elapsed = time.perf_counter() - start
    assert s["x"].shape == (1_000_000,) and s["angles"].shape == (1_000_000, 1)
    assert isinstance(s["jerk"], np.ndarray)
    # a Python loop over 10^6 samples takes tens of seconds (one call, one dict of arrays per
    # sample); the vectorised call takes a fraction of a second (0.3 s on 2 cores) -- the
    # bound is generous for a loaded machine
    assert elapsed < 3.0, elapsed
    assert np.all(np.isfinite(s["a"]))


def test_to_json_is_the_design_report():
    p = sta.design(l=10, d=2, tf=6)
    v = json.loads(p.to_json())
    assert v["label"] == "poly7"
    assert len(v["coefficients"]) == 8
    assert v["params"]["l"] == 10.0 and v["params"]["tf"] == 6.0
    assert math.isclose(v["cart_final_m"], 2.0, abs_tol=1e-12)
    assert v == p.report


def test_report_has_the_keys_of_the_cli_json():
    # tests/fixtures/commands_json.json holds `sta design --format json` before its report was
    # shared; the CLI's JSON now has those keys and "label", "links" (tests/cli/cli_reports.rs),
    # and Python's report is the same struct
    path = Path(__file__).resolve().parents[2] / "tests" / "fixtures" / "commands_json.json"
    cases = {c["name"]: c for c in json.loads(path.read_text())["cases"]}
    for name, p in [
        ("design_fig3", sta.design(l=10, d=2, tf=6)),
        ("design_exact", sta.design(l=10, d=2, tf=6, ansatz="exact")),
    ]:
        cli = cases[name]["output"]
        assert sorted(p.report) == sorted(set(cli) | {"label", "links"}), name
        assert sorted(p.report["params"]) == sorted(cli["params"]), name
        assert p.report["exact_check"]["within"] is cli["exact_check"]["within"], name
        assert math.isclose(
            p.report["exact_check"]["fictitious_angle_deg"],
            cli["exact_check"]["fictitious_angle_deg"],
            rel_tol=1e-9,
        )


def test_pickle_round_trip():
    p = sta.design(l=10, d=2, tf=6, ansatz="bernstein:12", robust=True)
    q = pickle.loads(pickle.dumps(p))
    assert q.label == p.label == "bernstein:12 (robust)"
    t = np.linspace(0, 6, 101)
    assert np.array_equal(p.sample(t)["x"], q.sample(t)["x"])
    c = pickle.loads(pickle.dumps(sta.Chain([1, 0.5], m=[2, 1], system="hanging")))
    assert c == sta.Chain([1, 0.5], m=[2, 1], system="hanging")
    assert pickle.loads(pickle.dumps(sta.Pendulum(3.0))) == sta.Pendulum(3.0)


def test_bad_input_is_value_error():
    with pytest.raises(ValueError, match="l"):
        sta.simulate(l=-1, d=2, tf=6)
    with pytest.raises(ValueError):
        sta.Pendulum(-1)
    with pytest.raises(ValueError):
        sta.design(l=10, d=2, tf=-6)
    with pytest.raises(ValueError, match="ansatz|basis|unknown"):
        sta.design(l=10, d=2, tf=6, ansatz="spline:3")
    with pytest.raises(ValueError):
        sta.design(l=10, d=2, tf=6, objective="fastest")
    with pytest.raises(ValueError):
        sta.simulate(l=10, d=2, tf=6, rtol=-1)
    with pytest.raises(ValueError):
        sta.simulate(l=10, d=2, tf=6, method="euler")
    with pytest.raises(ValueError):
        sta.Chain([1, 1], m=[1])
    with pytest.raises(ValueError):
        sta.design(sta.Pendulum(1), l=2, d=1, tf=1)


def test_infeasible_limit_is_value_error():
    # a_max below what any move by 2 m in 6 s needs (4 d / tf² ≈ 0.22 m/s²): proven infeasible
    with pytest.raises(ValueError, match="infeasible"):
        sta.design(l=10, d=2, tf=6, ansatz="bernstein:20", a_max=0.1)


def test_impossible_exact_design_is_no_solution():
    # a hanging 10 m pendulum moved 5 m in 3 s: the continuation from the linear design
    # folds back before d = 5 m (sta-exact's stalled-continuation case)
    with pytest.raises(sta.NoSolution, match="continuation reached d =") as e:
        sta.design(l=10, d=5, tf=3, system="hanging", ansatz="exact")
    assert isinstance(e.value, RuntimeError)
    with pytest.raises(sta.NoSolution):
        sta.simulate(l=10, d=5, tf=3, system="hanging", ansatz="exact")


def test_fall_is_reported_or_raised():
    r = sta.simulate(l=1, d=5, tf=1)
    assert r["fell"] is True and r["fell_at_s"] > 0 and r["fictitious_angle_deg"] is None
    with pytest.raises(sta.Fell) as e:
        sta.simulate(l=1, d=5, tf=1, raise_on_fall=True)
    assert e.value.fell_at_s == r["fell_at_s"]
    assert e.value.result["fell"] is True


def test_trace():
    r = sta.simulate(l=10, d=2, tf=6, trace_points=601)
    tr = r["trace"]
    assert tr["t"].shape == (601,) and tr["theta"].shape == (601, 1)
    assert tr["t"][-1] == 6.0
    assert abs(tr["x"][-1] - 2.0) < 1e-12


def test_sweep_and_optimal_tf():
    s = sta.sweep(l=10, d=2, tf_min=4, tf_max=8, points=5)
    assert [p["tf_s"] for p in s["points"]] == [4.0, 5.0, 6.0, 7.0, 8.0]
    mid = s["points"][2]
    assert mid["status"] == "ok"
    assert math.isclose(mid["fictitious_angle_deg"], FIG3, rel_tol=1e-6)
    o = sta.optimal_tf(l=10, d=2, tf_min=2, tf_max=12, scan_points=41)
    assert o["fictitious_angle_deg"] < 0.4 and 2 <= o["tf_opt_s"] <= 12
    assert o["local_minima"]
    with pytest.raises(ValueError):
        sta.sweep(l=10, d=2, tf_min=8, tf_max=4)
    with pytest.raises(ValueError):
        sta.optimal_tf(l=10, d=2, tf_min=0)


def test_sweep_of_a_chain():
    s = sta.sweep(l=[1, 1], system="hanging", d=2, tf_min=3, tf_max=3, points=1)
    (pt,) = s["points"]
    direct = sta.simulate(l=[1, 1], system="hanging", d=2, tf=3)
    assert pt["status"] == "ok"
    assert pt["fictitious_angle_deg"] == direct["fictitious_angle_deg"]
    assert s["params"]["ansatz"] == "poly:11" and s["params"]["l"] == [1.0, 1.0]


def test_docstrings():
    for f in [sta.design, sta.simulate, sta.sweep, sta.optimal_tf, sta.Pendulum, sta.Chain,
              sta.Protocol, sta.Protocol.sample, sta.Protocol.to_json, sta.NoSolution, sta.Fell]:
        assert f.__doc__ and len(f.__doc__) > 20, f
    assert issubclass(sta.NoSolution, RuntimeError)
