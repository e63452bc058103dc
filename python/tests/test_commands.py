"""sta.min_time, sta.export, sta.map, sta.plot and sta.animate: the command line's commands
as functions. Their figures are checked against the cargo-built binary's (the same options),
against closed forms written here (the bang-bang bound), and against the library's own
samples (Protocol.sample)."""

import json
import math
import struct
import subprocess

import numpy as np
import pytest

import sta
from cli_binary import run


def test_min_time_reports_the_command_lines_figures_and_its_bound():
    r = sta.min_time(l=10, d=2, a_max=1)
    cli = json.loads(run("min-time", "--l", "10", "--d", "2", "--a-max", "1",
                         "--format", "json").stdout)
    assert r["tf_s"] == cli["tf_s"] and r["lower_bound_s"] == cli["lower_bound_s"]
    # the bang-bang bound of d = 2 m at |a| <= 1 m/s² without the default jerk limit:
    # 2 sqrt(d / a)
    free = sta.min_time(l=10, d=2, a_max=1, free_jerk=True, fixed_basis=True, xtol=1e-2)
    assert free["lower_bound_s"] == pytest.approx(2 * math.sqrt(2.0), rel=1e-12)
    assert r["tf_below_s"] < r["tf_s"] <= r["tf_below_s"] + r["params"]["xtol"] * 1.0001
    assert r["peak_acceleration_m_s2"] <= 1 + 1e-9


@pytest.mark.parametrize("ansatz", ["poly7", "bernstein:12", "fourier:6", "exact"])
def test_min_time_takes_every_ansatz(ansatz):
    r = sta.min_time(l=10, d=2, a_max=1, ansatz=ansatz, fixed_basis=True, xtol=1e-3)
    assert r["tf_s"] >= r["lower_bound_s"]
    assert r["peak_acceleration_m_s2"] <= 1 + 1e-6


def test_min_time_with_the_optimal_design_matches_the_command_line():
    kw = dict(l=10, d=2, a_max=1, ansatz="optimal", xtol=1e-2)
    r = sta.min_time(**kw)
    cli = json.loads(run("min-time", "--l", "10", "--d", "2", "--a-max", "1", "--ansatz",
                         "optimal", "--xtol", "0.01", "--format", "json").stdout)
    assert r["tf_s"] == cli["tf_s"]
    assert r["lower_bound_s"] <= r["tf_s"]


def test_min_time_without_a_limit_is_a_value_error_in_keywords():
    with pytest.raises(ValueError) as e:
        sta.min_time(l=10, d=2)
    assert "a_max=" in str(e.value) and "--" not in str(e.value)


def test_export_returns_the_librarys_samples_as_arrays():
    p = sta.design(l=10, d=2, tf=6)
    r = sta.export(p, rate=100)
    data = r["data"]
    t = data["t_s"]
    assert t[0] == 0 and t[-1] == pytest.approx(6.0, abs=1e-12) and len(t) == 601
    s = p.sample(t)
    for key, col in (("x", "x_m"), ("v", "v_m_s"), ("a", "a_m_s2")):
        np.testing.assert_allclose(data[col], s[key], rtol=0, atol=1e-12)
    np.testing.assert_allclose(data["theta_rad"], s["angles"][:, 0], atol=1e-12)
    # the keywords design the same move
    k = sta.export(l=10, d=2, tf=6, rate=100)
    np.testing.assert_array_equal(k["data"]["x_m"], data["x_m"])


def test_export_writes_the_files_the_command_line_writes(tmp_path):
    for fmt, suffix in (("csv", ".csv"), ("json", ".json"), ("c", ".h"), ("st", ".st")):
        # code evaluates the move at any t: no sample rate
        rate = ["--rate", "50"] if fmt in ("csv", "json") else []
        out = sta.export(l=10, d=2, tf=6, out=tmp_path / f"move{suffix}",
                         **({"rate": 50} if rate else {}))
        assert out == tmp_path / f"move{suffix}"
        cli = tmp_path / f"cli{suffix}"
        r = run("export", "--l", "10", "--d", "2", "--tf", "6", "--format", fmt, *rate,
                "--out", str(cli))
        assert r.returncode == 0, r.stderr
        assert out.read_bytes() == cli.read_bytes(), fmt
    named = sta.export(l=10, d=2, tf=6, format="c", name="fig3", out=tmp_path / "named.txt")
    assert "fig3_eval" in named.read_text()


def test_export_refuses_an_unknown_suffix_without_format(tmp_path):
    with pytest.raises(ValueError, match="format="):
        sta.export(l=10, d=2, tf=6, out=tmp_path / "move.bin")


def test_map_gives_the_grid_as_arrays_of_the_optimal_tf():
    r = sta.map(d=(1, 2, 2), l=(5, 10, 2))
    np.testing.assert_array_equal(r["d_m"], [1, 2])
    np.testing.assert_array_equal(r["l_m"], [5, 10])
    assert r["tf_opt_s"].shape == (2, 2)
    # each cell is sta.optimal_tf of its own (d, l), with the map's scan
    for i, d in enumerate(r["d_m"]):
        for j, l in enumerate(r["l_m"]):
            o = sta.optimal_tf(l=float(l), d=float(d))
            assert r["tf_opt_s"][i, j] == pytest.approx(o["tf_opt_s"], rel=1e-5)
    cli = json.loads(run("map", "--d", "1:2:2", "--l", "5:10:2", "--format", "json").stdout)
    assert [c["tf_opt_s"] for c in cli["cells"]] == list(r["tf_opt_s"].ravel())


def png_size(path):
    head = path.read_bytes()[:24]
    assert head[:8] == b"\x89PNG\r\n\x1a\n"
    return struct.unpack(">II", head[16:24])


def test_plot_writes_the_command_lines_picture(tmp_path):
    p = sta.design(l=10, d=2, tf=6)
    out = sta.plot(p, out=tmp_path / "move.png", points=201)
    cli = tmp_path / "cli.png"
    assert run("plot", "--l", "10", "--d", "2", "--tf", "6", "--points", "201", "--out",
               str(cli)).returncode == 0
    assert png_size(out) == png_size(cli)
    assert out.read_bytes() == cli.read_bytes()
    svg = sta.plot(l=10, d=2, tf=6, out=tmp_path / "move.svg", points=201)
    assert svg.read_text().lstrip().startswith("<svg")


def test_plot_figure_draws_the_simulated_trace():
    matplotlib = pytest.importorskip("matplotlib")
    matplotlib.use("Agg")
    p = sta.design(l=10, d=2, tf=6)
    fig = sta.plot(p, figure=True, points=301)
    axes = fig.axes
    assert len(axes) == 6
    exact, linear = axes[0].lines[:2]
    t, theta = exact.get_data()
    r = sta.simulate(p, trace_points=301)
    np.testing.assert_allclose(t, r["trace"]["t"], atol=1e-12)
    np.testing.assert_allclose(theta, np.degrees(r["trace"]["theta"][:, 0]), rtol=1e-9,
                               atol=1e-12)
    tx, x = axes[2].lines[0].get_data()
    np.testing.assert_allclose(x, p.sample(tx)["x"], atol=1e-9)


def test_plot_needs_out_or_figure():
    with pytest.raises(ValueError, match="out="):
        sta.plot(l=10, d=2, tf=6)


def test_animate_writes_the_command_lines_gif(tmp_path):
    out = sta.animate(l=10, d=2, tf=6, frames=8, out=tmp_path / "move.gif")
    cli = tmp_path / "cli.gif"
    assert run("animate", "--l", "10", "--d", "2", "--tf", "6", "--frames", "8", "--out",
               str(cli)).returncode == 0
    assert out.read_bytes()[:6] == b"GIF89a"
    assert out.read_bytes() == cli.read_bytes()


def test_a_fall_in_a_command_is_fell_with_its_time(tmp_path):
    cli = run("plot", "--l", "1", "--d", "5", "--tf", "1", "--out", str(tmp_path / "c.png"))
    assert cli.returncode == 3
    with pytest.raises(sta.Fell) as e:
        sta.plot(l=1, d=5, tf=1, out=tmp_path / "fell.png")
    assert str(e.value) == cli.stderr.strip().removeprefix("error: ")
    # the time in the line, to its printed digits
    assert f"{e.value.fell_at_s:.6e}"[:6] == "1.4336"


def test_a_bool_is_a_switch_not_a_value():
    with pytest.raises(TypeError, match="switch"):
        sta.min_time(l=10, d=2, a_max=np.bool_(True))
