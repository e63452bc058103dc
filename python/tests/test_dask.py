"""The Dask example on a LocalCluster of 2 worker processes: the distributed Monte Carlo and
design map agree with the same computations made serially in this process."""

import importlib
import math
import os
import sys
from pathlib import Path

import numpy as np
import pytest

distributed = pytest.importorskip("dask.distributed")

import sta  # noqa: E402

EXAMPLE = Path(__file__).resolve().parents[2] / "examples" / "python" / "monte_carlo_dask.py"


@pytest.fixture(scope="module")
def example():
    # the example's functions are pickled by reference: make it importable here and in the
    # worker processes (which inherit the environment)
    folder = str(EXAMPLE.parent)
    sys.path.insert(0, folder)
    old = os.environ.get("PYTHONPATH")
    os.environ["PYTHONPATH"] = folder if not old else folder + os.pathsep + old
    try:
        yield importlib.import_module("monte_carlo_dask")
    finally:
        sys.path.remove(folder)
        if old is None:
            os.environ.pop("PYTHONPATH", None)
        else:
            os.environ["PYTHONPATH"] = old


@pytest.fixture(scope="module")
def client(example):
    cluster = distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=":0"
    )
    c = distributed.Client(cluster)
    try:
        yield c
    finally:
        c.close()
        cluster.close()


def test_monte_carlo_on_two_workers(example, client):
    assert len(client.scheduler_info()["workers"]) == 2
    designs = example.crane_designs()
    theta = example.monte_carlo(client, designs, samples=60, batch=10, seed=7)
    plant_l, plant_g = example.draw_plants(60, 5.0, 9.81, 0.05, 0.01, 7)
    for label, protocol in designs.items():
        assert theta[label].shape == (60,)
        serial = example.theta_batch(protocol, plant_l, plant_g)
        np.testing.assert_array_equal(theta[label], serial)
    # the robust design leaves less swing on the uncertain cranes
    nominal = example.summary(theta["poly7"])
    robust = example.summary(theta["bernstein:12 (robust)"])
    assert robust["median_deg"] < nominal["median_deg"]
    assert nominal["undefined_fraction"] == 0.0


def test_design_map_on_two_workers(example, client):
    cells = example.design_map(client, [1.0, 2.0], [5.0, 10.0])
    assert [(c["d"], c["l"]) for c in cells] == [(1.0, 5.0), (1.0, 10.0), (2.0, 5.0), (2.0, 10.0)]
    for c in cells:
        direct = sta.optimal_tf(l=c["l"], d=c["d"])
        assert c["tf_opt_s"] == direct["tf_opt_s"]
        assert math.isclose(c["theta_deg"], direct["fictitious_angle_deg"])


def test_main_runs(example, capsys):
    example.main(["--samples", "20", "--batch", "10"])
    out = capsys.readouterr().out
    assert "poly7" in out and "robust" in out
