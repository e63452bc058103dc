"""sta.track(measure="angle") against `sta track --measure angle`, the draws of every Monte
Carlo run in per_run against `sta track --per-run`, and Protocol.sample of a number."""

import csv
import io
import subprocess

import numpy as np
import pytest

import sta
from test_track import MANY, MANY_ARGS, ONE, ONE_ARGS, built_cli, run_cli, same

OBSERVED = dict(ONE, measure="angle", noise_deg=0.05, rate=200)
OBSERVED_ARGS = ONE_ARGS + ["--measure", "angle", "--noise-deg", "0.05", "--rate", "200"]


def test_an_observed_run_is_beside_the_full_state_one():
    r = sta.track(**OBSERVED)
    assert r["params"]["measure"] == "angle"
    seen, full = r["observed"], r["tracked"]
    assert not seen["fell"]
    # the rates estimated cost a little, far less than no feedback at all
    assert seen["fictitious_angle_deg"] < r["open_loop"]["fictitious_angle_deg"] / 10
    assert seen["fictitious_angle_settled_deg"] < 10 * full["fictitious_angle_settled_deg"] + 0.01
    assert "observed" not in sta.track(**ONE)


@pytest.mark.skipif(built_cli() is None, reason="no sta binary built at the workspace's root")
def test_an_observed_run_is_the_cli_json():
    same(sta.track(**OBSERVED), run_cli(built_cli(), OBSERVED_ARGS), 1e-9)


def test_an_observed_monte_carlo_summarises_the_observed_runs():
    r = sta.track(**dict(MANY, measure="angle"))
    cols = r["per_run"]["observed"]
    assert cols["fell"].shape == (8,)
    assert r["success_rate"]["observed"] == (~cols["fell"] & (
        np.nan_to_num(cols["fictitious_angle_settled_deg"], nan=np.inf) < r["success_deg"])).mean()


def test_a_bad_measure_is_a_value_error_naming_its_keyword():
    with pytest.raises(ValueError, match="measure = 'rates'"):
        sta.track(**ONE, measure="rates")


def test_per_run_keeps_each_runs_draws():
    r = sta.track(**MANY)
    draws = r["per_run"]["draws"]
    assert list(draws["run"]) == list(range(8))
    assert draws["theta0_deg"].shape == (8, 1) and draws["length_factor"].shape == (8,)
    assert len(set(draws["seed"].tolist())) == 8
    # the drawn lengths spread as asked (5 %) and the angles as asked (0.5°), roughly
    assert 0.005 < np.std(draws["length_factor"]) < 0.15
    assert 0.05 < np.std(draws["theta0_deg"]) < 1.5
    exe = built_cli()
    if exe is None:
        return
    out = subprocess.run([str(exe), "track", *MANY_ARGS, "--per-run", "-", "--format", "csv"],
                         capture_output=True, text=True, check=True).stdout
    rows = list(csv.DictReader(io.StringIO(out)))
    assert [int(x["seed"]) for x in rows] == draws["seed"].tolist()
    np.testing.assert_allclose([float(x["length_factor"]) for x in rows],
                               draws["length_factor"], rtol=1e-15)
    np.testing.assert_allclose([float(x["theta0_deg_1"]) for x in rows],
                               draws["theta0_deg"][:, 0], rtol=1e-12)


@pytest.mark.parametrize("t", [3.0, 3, np.float64(3.0), np.array(3.0)])
def test_sample_of_a_number_is_the_values_there(t):
    p = sta.design(l=10, d=2, tf=6)
    one = p.sample(t)
    row = p.sample([3.0])
    assert one["t"] == 3.0
    for k in ["x", "v", "a", "jerk"]:
        assert isinstance(one[k], float) and one[k] == row[k][0], k
    assert one["angles"].shape == (1,) and one["angles"][0] == row["angles"][0, 0]


def test_sample_of_something_else_is_a_value_error():
    with pytest.raises(ValueError, match="invalid t"):
        sta.design(l=10, d=2, tf=6).sample("soon")
