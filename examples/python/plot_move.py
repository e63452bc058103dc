"""Plot a move with matplotlib through the sta package: θ(t) and the cart of the paper's
Fig. 3 move (an inverted 10 m pendulum moved 2 m in 6 s) and of a crane (a hanging double
pendulum, hook and load on 1 m ropes, moved 2 m in 3 s).

    python examples/python/plot_move.py --out move.png

θ(t) is the exact nonlinear model's response (sta.simulate with trace_points) next to the
angles the design predicts (Protocol.sample); the cart's position, speed and acceleration are
sampled at 1 kHz. Needs `pip install ./python matplotlib`.
"""

from __future__ import annotations

import argparse

import numpy as np

import sta


def panel(axes, protocol: "sta.Protocol", title: str, rate_hz: float = 1000.0) -> dict:
    """Draws θ(t) (top) and the cart (bottom) of `protocol` into the two `axes`; returns the
    simulation result."""
    tf = protocol.duration
    t = np.linspace(0.0, tf, int(round(tf * rate_hz)) + 1)
    s = protocol.sample(t)
    r = sta.simulate(protocol, trace_points=601)
    tr = r["trace"]
    top, bottom = axes
    for i in range(protocol.links):
        top.plot(tr["t"], np.degrees(tr["theta"][:, i]), label=f"θ{i + 1} exact model")
        top.plot(t, np.degrees(s["angles"][:, i]), "--", label=f"θ{i + 1} designed")
    theta = r["fictitious_angle_deg"]
    top.set_title(f"{title}\n{protocol.label}, Θ = {theta:.3g}°" if theta is not None else title)
    top.set_ylabel("angle (deg)")
    top.legend(fontsize="small", loc="best")
    bottom.plot(t, s["x"], label="x (m)")
    bottom.plot(t, s["v"], label="v (m/s)")
    bottom.plot(t, s["a"], label="a (m/s²)")
    bottom.set_xlabel("t (s)")
    bottom.set_ylabel("cart")
    bottom.legend(fontsize="small", loc="best")
    for ax in axes:
        ax.grid(alpha=0.3)
    return r


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--out", default="plot_move.png", help="image file (PNG, SVG, PDF, …)")
    args = ap.parse_args(argv)

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig3 = sta.design(l=10, d=2, tf=6)
    crane = sta.design(sta.Chain([1.0, 1.0], system="hanging"), d=2, tf=3)
    fig, axes = plt.subplots(2, 2, figsize=(11, 7), sharex="col", constrained_layout=True)
    panel(axes[:, 0], fig3, "inverted pendulum, l = 10 m, d = 2 m, tf = 6 s")
    panel(axes[:, 1], crane, "crane (double pendulum), l = 1 + 1 m, d = 2 m, tf = 3 s")
    fig.savefig(args.out, dpi=120)
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
