"""The paper's Fig. 3 case (l = 10 m, d = 2 m, tf = 6 s, g = 9.81, inverted pendulum from rest)
integrated with scipy's solve_ivp(method="DOP853"), and optionally the 12 x 10 map of the least
fictitious angle (d = 1..12 m, l = 2..20 m, optimal tf per cell over omega*tf in [1, 25],
refined to 1e-6 s with a scan then scipy.optimize.minimize_scalar(method="bounded")).

Prints one JSON object per line, in the same form as `examples/bench_simulate.rs`.
Usage: python3 scipy_compare.py [rtol] [atol] [repeats] [map|nomap]
"""
import json
import math
import sys
import time

import numpy as np
from scipy.integrate import solve_ivp
from scipy.optimize import minimize_scalar

G = 9.81


def cart_acceleration_poly(l, d, tf):
    """x0''(t) as a polynomial in tau, divided by tf^2 (docs/theory.md (T2.8))."""
    w2 = G / l
    x = np.polynomial.Polynomial([0, 0, 0, 0, 0, 126, -420, 540, -315, 70]) * d
    alpha = np.polynomial.Polynomial([0, 0, 0, 2520, -12600, 22680, -17640, 5040]) * (d / (w2 * tf * tf))
    acc = (x - alpha).deriv(2)
    return [float(c) / (tf * tf) for c in acc.coef[::-1]]  # highest power first


def simulate(l, d, tf, rtol, atol):
    coef = cart_acceleration_poly(l, d, tf)

    def rhs(t, y):
        tau = t / tf
        a = 0.0
        for c in coef:
            a = a * tau + c
        return [y[1], (G * math.sin(y[0]) - a * math.cos(y[0])) / l]

    def fall(t, y):
        return abs(y[0]) - math.pi / 2

    fall.terminal = True
    sol = solve_ivp(rhs, (0.0, tf), [0.0, 0.0], method="DOP853", rtol=rtol, atol=atol, events=fall)
    th, thd = sol.y[0, -1], sol.y[1, -1]
    fell = sol.status == 1
    r = l * thd * thd / (4 * G) + math.sin(th / 2) ** 2
    return th, thd, fell, r, sol.nfev


def main():
    rtol = float(sys.argv[1]) if len(sys.argv) > 1 else 1e-10
    atol = float(sys.argv[2]) if len(sys.argv) > 2 else 1e-12
    repeats = int(sys.argv[3]) if len(sys.argv) > 3 else 20
    do_map = (sys.argv[4] != "nomap") if len(sys.argv) > 4 else False

    th, thd, _, r, nfev = simulate(10.0, 2.0, 6.0, rtol, atol)
    best = math.inf
    for _ in range(5):
        t0 = time.perf_counter()
        for _ in range(repeats):
            simulate(10.0, 2.0, 6.0, rtol, atol)
        best = min(best, (time.perf_counter() - t0) / repeats)
    theta = math.degrees(2 * math.asin(math.sqrt(r)))
    print(json.dumps({"case": "fig3", "rtol": rtol, "atol": atol, "seconds_per_run": best,
                      "rhs_evaluations": int(nfev), "theta_final": th, "theta_dot_final": thd,
                      "fictitious_angle_deg": theta}))

    if do_map:
        t0 = time.perf_counter()
        sims = 0
        valid = 0
        for d in range(1, 13):
            for l in range(2, 21, 2):
                w = math.sqrt(G / l)

                def ratio(tf):
                    nonlocal sims
                    sims += 1
                    _, _, fell, r, _ = simulate(float(l), float(d), tf, 1e-10, 1e-12)
                    return math.inf if fell else r

                us = np.linspace(1.0, 25.0, 97)
                fs = [ratio(u / w) for u in us]
                best_r = math.inf
                for i in range(len(us)):
                    left = fs[i - 1] if i > 0 else math.inf
                    right = fs[i + 1] if i + 1 < len(us) else math.inf
                    if math.isfinite(fs[i]) and fs[i] < left and fs[i] <= right:
                        a = us[max(i - 1, 0)] / w
                        b = us[min(i + 1, len(us) - 1)] / w
                        res = minimize_scalar(ratio, bounds=(a, b), method="bounded",
                                              options={"xatol": 1e-6})
                        best_r = min(best_r, res.fun, fs[i])
                if best_r <= 1.0:
                    valid += 1
        print(json.dumps({"case": "map12x10", "threads": 1,
                          "seconds_best": time.perf_counter() - t0, "simulations": sims,
                          "cells": 120, "valid_cells": valid}))


if __name__ == "__main__":
    main()
