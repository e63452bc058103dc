"""sta.track against the command line's `sta track`: the same figures under the same keys,
the tracked move ending at rest where the open loop does not, a Monte Carlo's per-run arrays,
and the errors."""

import json
import math
import subprocess
from pathlib import Path

import numpy as np
import pytest

import sta

ROOT = Path(__file__).resolve().parents[2]
FIXTURES = Path(__file__).resolve().parent / "fixtures"
CONTROLLERS = ["open_loop", "tracked", "lqr_only"]

# the paper's move (l = 10 m, d = 2 m, tf = 6 s), the true pole 5 % longer
ONE = dict(l=10, d=2, tf=6, plant_l=10.5)
ONE_ARGS = ["--l", "10", "--d", "2", "--tf", "6", "--plant-l", "10.5"]
# a Monte Carlo of docs/tracking.md's kind, small
MANY = dict(l=10, d=2, tf=6, runs=8, seed=1, l_error_std=0.05, theta0_std_deg=0.5, rate=100,
            noise_deg=0.05)
MANY_ARGS = ["--l", "10", "--d", "2", "--tf", "6", "--runs", "8", "--seed", "1",
             "--l-error-std", "0.05", "--theta0-std-deg", "0.5", "--rate", "100",
             "--noise-deg", "0.05"]


# docs/tracking.md's force-driven run: an inverted link on a 1.5 kg cart, the true link 5 % longer,
# the controllers acting on the force, limited to 5 N
FORCE = dict(d=0.5, tf=3, plant_l=1.05, input="force", drive_f_max=5)
FORCE_ARGS = ["--l", "1", "--m", "0.5", "--cart-mass", "1.5", "--d", "0.5", "--tf", "3",
              "--plant-l", "1.05", "--input", "force", "--drive-f-max", "5"]


def force_plant():
    return sta.Chain([1], [0.5], cart_mass=1.5)


def built_cli():
    """The newest `sta` binary built at the workspace's root, or None."""
    built = [p for p in (ROOT / "target" / d / "sta" for d in ["release", "debug"]) if p.exists()]
    return max(built, key=lambda p: p.stat().st_mtime) if built else None


def run_cli(exe, args):
    out = subprocess.run([str(exe), "track", *args, "--format", "json"],
                         capture_output=True, text=True, check=True).stdout
    return json.loads(out)


def cli_json(args, fixture):
    """`sta track ARGS --format json` and the tolerance to compare with: from the newest
    binary built at the workspace's root (`cargo build --release --bin sta`), the same code,
    to rounding (rebuild it when it is older than the library); without one, the fixture it
    wrote, to 1e-6 (another platform's libm rounds differently, and an open loop that falls
    amplifies it)."""
    exe = built_cli()
    if exe is None:
        return json.loads((FIXTURES / fixture).read_text()), 1e-6
    return run_cli(exe, args), 1e-12


def same(a, b, rel, path="result"):
    """Equal trees: the same keys and types everywhere, the numbers to `rel`."""
    if isinstance(a, dict):
        assert isinstance(b, dict) and sorted(a) == sorted(b), path
        for k in a:
            same(a[k], b[k], rel, f"{path}[{k!r}]")
    elif isinstance(a, list):
        assert isinstance(b, list) and len(a) == len(b), path
        for i, (x, y) in enumerate(zip(a, b)):
            same(x, y, rel, f"{path}[{i}]")
    elif isinstance(a, float) and not isinstance(b, bool) and isinstance(b, (int, float)):
        assert math.isclose(a, b, rel_tol=rel, abs_tol=rel * 1e-3), (path, a, b)
    else:
        assert a == b and type(a) is type(b), (path, a, b)


def test_tracked_run_ends_closer_to_rest_than_open_loop_under_a_length_error():
    r = sta.track(**ONE)
    ol, tr = r["open_loop"], r["tracked"]
    # docs/tracking.md: 9.43° open loop, 0.204° tracked at tf; over the default settle (two
    # periods, 12.7 s) the open loop falls and the tracked move comes to rest
    assert ol["fell"] is True and tr["fell"] is False
    assert ol["fictitious_angle_deg"] > 9.0
    assert tr["fictitious_angle_deg"] < ol["fictitious_angle_deg"] / 20
    assert tr["fictitious_angle_settled_deg"] < 0.01
    assert tr["cart_final_error_m"] < 0.01
    short = sta.track(**ONE, settle=2)
    assert short["open_loop"]["fell"] is False
    assert short["tracked"]["fictitious_angle_settled_deg"] < 0.1 < \
        short["open_loop"]["fictitious_angle_settled_deg"]
    assert r["params"]["plant_l"] == [10.5] and r["params"]["l"] == 10.0


def test_one_run_is_the_cli_json():
    same(sta.track(**ONE), *cli_json(ONE_ARGS, "track_one.json"))


def test_monte_carlo_is_the_cli_json_and_per_run_arrays():
    r = sta.track(**MANY)
    per_run = r.pop("per_run")
    same(r, *cli_json(MANY_ARGS, "track_many.json"))
    assert r["runs"] == 8 and sorted(per_run) == sorted(CONTROLLERS + ["draws"])
    names = sorted(sta.track(**ONE)["tracked"])
    for c in CONTROLLERS:
        cols = per_run[c]
        assert sorted(cols) == names
        for name, col in cols.items():
            assert isinstance(col, np.ndarray) and col.shape == (8,), (c, name)
        assert cols["fell"].dtype == np.bool_
        assert cols["fictitious_angle_settled_deg"].dtype == np.float64
        # the summary is of these runs
        assert r["fell_rate"][c] == cols["fell"].mean()
        settled = cols["fictitious_angle_settled_deg"]
        ok = ~cols["fell"] & (np.nan_to_num(settled, nan=np.inf) < r["success_deg"])
        assert r["success_rate"][c] == ok.mean()
        if not np.isnan(settled).any():
            assert r["quantiles"][c]["fictitious_angle_settled_deg"]["max"] == settled.max()
    # the tracked move succeeds where the open loop does not
    assert r["success_rate"]["tracked"] == 1.0 > r["success_rate"]["open_loop"]


@pytest.mark.skipif(built_cli() is None, reason="no sta binary built at the workspace's root")
def test_fixtures_are_the_cli_output():
    # regenerate: target/release/sta track ARGS --format json > python/tests/fixtures/NAME
    # the fixtures stand in for the binary at 1e-6 (cli_json), which is what is checked here:
    # the library's rounding-level changes (1e-9 on a tracked run) do not make them stale
    for args, fixture in [(ONE_ARGS, "track_one.json"), (MANY_ARGS, "track_many.json"),
                          (FORCE_ARGS, "track_force.json")]:
        same(json.loads((FIXTURES / fixture).read_text()), run_cli(built_cli(), args), 1e-6)


def test_a_force_input_is_the_cli_json():
    r = sta.track(force_plant(), **FORCE)
    same(r, *cli_json(FORCE_ARGS, "track_force.json"))
    assert r["input"] == "force" and r["params"]["drive_f_max_n"] == 5
    for c in CONTROLLERS:
        assert r[c]["peak_force_n"] <= 5 * (1 + 1e-9)
    # the tracker catches the longer link that the open loop drops
    assert r["open_loop"]["fell"] is True and r["tracked"]["fell"] is False
    assert sta.track(**ONE)["params"]["drive_f_max_n"] is None


@pytest.mark.parametrize("kw, name", [
    (dict(drive_f_max=-1), "drive_f_max"),
    (dict(drive_f_max=0), "drive_f_max"),
    (dict(input="acceleration"), "drive_f_max"),
    (dict(input="torque"), "input"),
])
def test_a_bad_force_setting_is_a_value_error_naming_its_keyword(kw, name):
    with pytest.raises(ValueError, match=name):
        sta.track(force_plant(), **{**FORCE, **kw})


def test_a_force_input_needs_a_cart_mass():
    with pytest.raises(ValueError, match="cart"):
        sta.track(l=1, d=0.5, tf=3, input="force")


def test_monte_carlo_is_reproducible():
    a, b = sta.track(**MANY), sta.track(**MANY)
    for c in CONTROLLERS:
        for name, col in a["per_run"][c].items():
            np.testing.assert_array_equal(col, b["per_run"][c][name])
    c = sta.track(**{**MANY, "seed": 2})
    assert not np.array_equal(c["per_run"]["tracked"]["cart_final_error_m"],
                              a["per_run"]["tracked"]["cart_final_error_m"])


def test_a_protocol_is_tracked_as_its_keywords():
    p = sta.design(l=10, d=2, tf=6)
    assert sta.track(p, plant_l=10.5) == sta.track(**ONE)


def test_the_drive_saturates_the_command_and_the_design_limits_the_design():
    r = sta.track(**ONE, drive_a_max=1.2, drive_v_max=0.5)
    assert r["params"]["limits"] == {} and r["params"]["ansatz"] == "poly7"
    assert r["params"]["drive_a_max"] == 1.2 and r["params"]["drive_v_max"] == 0.5
    assert r["open_loop"]["saturated_fraction"] > 0
    # the commanded peak is the controller's, before saturation: above the limit; the applied
    # one is the drive's
    for c in CONTROLLERS:
        assert r[c]["peak_applied_acceleration_m_s2"] <= 1.2
        assert r[c]["peak_speed_m_s"] <= 0.5 * (1 + 1e-6)
    assert r["open_loop"]["peak_acceleration_m_s2"] > 1.2
    free = sta.track(**ONE)
    assert free["open_loop"]["saturated_fraction"] == 0.0
    # a_max is the design's limit, as in sta.design: the paper's poly7 (peak 1.4955 m/s²)
    # cannot meet it, a basis with room designs under it
    with pytest.raises(ValueError, match="a basis with room"):
        sta.track(**ONE, a_max=1.2)
    limited = sta.track(**ONE, a_max=1.2, ansatz="bernstein:16")
    assert limited["params"]["limits"]["a_max"] == 1.2
    assert limited["open_loop"]["peak_acceleration_m_s2"] <= 1.2 * (1 + 1e-9)


def test_the_exact_model_and_the_default_settle():
    r = sta.track(l=5, d=2, tf=4, system="hanging", plant_l=5.5)
    # two periods of the slowest mode: 8.97 s for a 5 m crane
    assert abs(r["params"]["settle"] - 2 * 2 * math.pi / math.sqrt(9.81 / 5)) < 1e-12
    exact = r["exact_model_theta_deg"]
    assert 0 <= exact["design_plant_deg"] < exact["true_plant_deg"]


def test_a_chain_with_an_initial_error():
    # docs/tracking.md: the inverted double pendulum started 1.5° off falls open loop
    r = sta.track(l=[1, 1], d=0.05, tf=2, theta0_deg=[1.5, 0])
    assert r["open_loop"]["fell"] is True and r["open_loop"]["fictitious_angle_deg"] is None
    assert r["tracked"]["fell"] is False and r["tracked"]["fictitious_angle_settled_deg"] < 0.1
    assert r["params"]["ansatz"] == "poly:11"


def test_a_fall_of_the_tracked_run_is_reported_or_raised():
    kw = dict(l=1, d=0.05, tf=2, push_at=1.0, push_rad_s=20.0)
    r = sta.track(**kw)
    assert r["tracked"]["fell"] is True and r["tracked"]["fell_at_s"] > 1.0
    with pytest.raises(sta.Fell) as e:
        sta.track(**kw, raise_on_fall=True)
    assert e.value.fell_at_s == r["tracked"]["fell_at_s"]
    assert e.value.result == r


@pytest.mark.parametrize("kw", [
    dict(runs=0),
    dict(runs=2_000_000),
    dict(settle=-1),
    dict(q_cart=-1),
    dict(r=0),
    dict(rate=0),
    dict(delay_ms=-5),
    dict(noise_deg=float("nan")),
    dict(push_at=1.0),
    dict(push_rad_s=1.0),
    dict(theta0_deg="one degree"),
    dict(plant_l=[10, 10]),
    dict(plant_g=-9.81),
    dict(runs=4, l_error_std=-0.1),
    dict(runs=4, l_error_std=0.5),
    dict(rate=1e9),
    dict(settle=1e6),
    dict(drive_a_max=0),
    dict(runs=4, success_deg=0),
    dict(runs=4, raise_on_fall=True),
])
def test_bad_input_is_value_error(kw):
    with pytest.raises(ValueError):
        sta.track(**{**dict(l=10, d=2, tf=6), **kw})


def test_bad_design_input_is_value_error():
    with pytest.raises(ValueError):
        sta.track(l=10, d=2)
    with pytest.raises(ValueError):
        sta.track(l=-10, d=2, tf=6)
    with pytest.raises(ValueError):
        sta.track(sta.design(l=10, d=2, tf=6), tf=5)


def test_docstring():
    assert "sta track --format json" in sta.track.__doc__
    assert "track" in sta.__all__
