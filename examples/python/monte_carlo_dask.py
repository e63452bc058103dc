"""Spread a Monte Carlo study (and a design map) over a Dask cluster through the sta package.

How much swing Θ is left when the real crane is not the one the move was designed for? Draw N
plants with a random rope length and gravity error, simulate the nominal poly7 design and a
design robust to the length (first order) on each, and compare the distributions of Θ.
The simulations run in Rust (sta.simulate releases the GIL); Dask spreads the batches over the
workers of a cluster, so the same script scales from a laptop (LocalCluster) to many machines
(pass the scheduler's address).

    python examples/python/monte_carlo_dask.py                       # LocalCluster, 2 workers
    python examples/python/monte_carlo_dask.py --samples 20000 --workers 4
    python examples/python/monte_carlo_dask.py --scheduler tcp://HOST:8786
    python examples/python/monte_carlo_dask.py --map                 # least Θ over (d, l)

Needs `pip install ./python "dask[distributed]"`.
"""

from __future__ import annotations

import argparse
import math
from typing import Dict, List, Sequence

import numpy as np

import sta


def theta_batch(protocol: "sta.Protocol", plant_l: Sequence[float], plant_g: Sequence[float]) -> np.ndarray:
    """Θ (deg) of `protocol` on every plant (plant_l[i], plant_g[i]); NaN where the plant fell
    or Θ is out of range. One Dask task."""
    out = np.empty(len(plant_l))
    for i, (l, g) in enumerate(zip(plant_l, plant_g)):
        r = sta.simulate(protocol, plant_l=float(l), plant_g=float(g))
        theta = r["fictitious_angle_deg"]
        out[i] = math.nan if theta is None else theta
    return out


def draw_plants(samples: int, l: float, g: float, sigma_l: float, sigma_g: float, seed: int):
    """`samples` plants with relative length and gravity errors ~ N(0, sigma) (reproducible)."""
    rng = np.random.default_rng(seed)
    plant_l = l * (1.0 + sigma_l * rng.standard_normal(samples))
    plant_g = g * (1.0 + sigma_g * rng.standard_normal(samples))
    return plant_l, plant_g


def summary(theta: np.ndarray) -> Dict[str, float]:
    """Median, 95th percentile, mean of the defined Θ (deg) and the fraction that fell or was
    out of range."""
    ok = theta[np.isfinite(theta)]
    return {
        "samples": int(theta.size),
        "median_deg": float(np.median(ok)) if ok.size else math.nan,
        "p95_deg": float(np.percentile(ok, 95)) if ok.size else math.nan,
        "mean_deg": float(ok.mean()) if ok.size else math.nan,
        "undefined_fraction": float(1.0 - ok.size / max(theta.size, 1)),
    }


def monte_carlo(
    client,
    designs: Dict[str, "sta.Protocol"],
    samples: int = 2000,
    sigma_l: float = 0.05,
    sigma_g: float = 0.01,
    batch: int = 250,
    seed: int = 0,
) -> Dict[str, np.ndarray]:
    """Θ of every design on the same `samples` random plants, in batches of `batch` plants, one
    Dask task per batch and design. Returns {label: Θ array (deg), in plant order}."""
    first = next(iter(designs.values()))
    base = first.plant
    plant_l, plant_g = draw_plants(samples, base.l, base.g, sigma_l, sigma_g, seed)
    starts = range(0, samples, batch)
    futures = {}
    for label, protocol in designs.items():
        # send each protocol to the workers once (it is pickled as its design description)
        remote = client.scatter(protocol, broadcast=True)
        futures[label] = [
            client.submit(theta_batch, remote, plant_l[s : s + batch], plant_g[s : s + batch], pure=False)
            for s in starts
        ]
    return {label: np.concatenate(client.gather(fs)) for label, fs in futures.items()}


def least_theta(d: float, l: float, ansatz: str) -> Dict[str, float]:
    """The duration of least Θ for a move by d on a pendulum of length l (one Dask task)."""
    r = sta.optimal_tf(l=l, d=d, ansatz=ansatz)
    return {"d": d, "l": l, "tf_opt_s": r["tf_opt_s"], "theta_deg": r["fictitious_angle_deg"]}


def design_map(client, ds: Sequence[float], ls: Sequence[float], ansatz: str = "poly7") -> List[Dict[str, float]]:
    """The least Θ and its duration on the grid ds × ls (the paper's Fig. 5), one task per
    cell, in row-major order (d outer)."""
    futures = [client.submit(least_theta, d, l, ansatz, pure=False) for d in ds for l in ls]
    return client.gather(futures)


def crane_designs(l: float = 5.0, d: float = 2.0, tf: float = 6.0) -> Dict[str, "sta.Protocol"]:
    """A crane (hanging pendulum, rope l m) moved d m in tf s: the nominal poly7 design and a
    design robust to the rope length to first order."""
    crane = sta.Pendulum(l, system="hanging")
    return {
        "poly7": sta.design(crane, d=d, tf=tf),
        "bernstein:12 (robust)": sta.design(crane, d=d, tf=tf, ansatz="bernstein:12", robust=True),
    }


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--scheduler", help="address of a running Dask scheduler (default: a LocalCluster)")
    ap.add_argument("--workers", type=int, default=2, help="LocalCluster workers (default 2)")
    ap.add_argument("--samples", type=int, default=2000)
    ap.add_argument("--sigma-l", type=float, default=0.05, help="relative length error (1 sigma)")
    ap.add_argument("--sigma-g", type=float, default=0.01, help="relative gravity error (1 sigma)")
    ap.add_argument("--batch", type=int, default=250)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--map", action="store_true", help="also compute the least-Θ map over (d, l)")
    args = ap.parse_args(argv)

    from dask.distributed import Client, LocalCluster

    if args.scheduler:
        client, cluster = Client(args.scheduler), None
    else:
        cluster = LocalCluster(n_workers=args.workers, threads_per_worker=1, dashboard_address=":0")
        client = Client(cluster)
    try:
        theta = monte_carlo(
            client, crane_designs(), args.samples, args.sigma_l, args.sigma_g, args.batch, args.seed
        )
        print(f"Θ on {args.samples} plants, length error {args.sigma_l:.0%}, gravity error {args.sigma_g:.0%} (1 sigma):")
        for label, values in theta.items():
            s = summary(values)
            print(
                f"  {label:24s} median {s['median_deg']:.4f} deg, 95 % {s['p95_deg']:.4f} deg,"
                f" undefined {s['undefined_fraction']:.1%}"
            )
        if args.map:
            cells = design_map(client, [1.0, 2.0, 4.0], [2.0, 5.0, 10.0, 20.0])
            print("least Θ over (d, l), inverted pendulum, poly7:")
            for c in cells:
                if c["tf_opt_s"] is None:
                    print(f"  d = {c['d']:4.1f} m, l = {c['l']:5.1f} m: falls or out of range at every tf")
                else:
                    print(
                        f"  d = {c['d']:4.1f} m, l = {c['l']:5.1f} m: tf = {c['tf_opt_s']:.4f} s,"
                        f" Θ = {c['theta_deg']:.3e} deg"
                    )
    finally:
        client.close()
        if cluster is not None:
            cluster.close()


if __name__ == "__main__":
    main()
