#!/usr/bin/env python3
"""The peer of `sta --ansatz optimal`: the same optimal-control problems posed to CasADi + IPOPT.

Point-mass N-link chain on a cart driven by its acceleration u (absolute angles from the
vertical, hanging or inverted, g = 9.81), the model of docs/theory.md (T7.1):

    sum_k mu_jk l_j l_k [cos(th_j - th_k) th_k'' + sin(th_j - th_k) th_k'^2]
        + mu_j l_j cos(th_j) u + s g mu_j l_j sin(th_j) = 0,

mu_jk = sum_{i >= max(j,k)} m_i, mu_j = sum_{i >= j} m_i, s = +1 hanging, -1 inverted.
Direct multiple shooting on N intervals (RK4 with 4 sub-steps per interval), the cart's
acceleration u continuous and piecewise linear (the jerk piecewise constant), objective
int u^2 dt integrated exactly, rest to rest at d; the end accelerations free or zero; least
time with tf an unknown (time scaled). The input is then re-simulated with scipy's
solve_ivp(DOP853, rtol 1e-12, atol 1e-12) from rest: the end-state error is what CasADi's grid
leaves on the real model.

Swing-up (docs/theory.md §12.4, Kelly 2017): a cart of mass M driven by a force F carrying a
point mass m on l, theta from upright, (M + m) x'' + m l (theta'' cos - theta'^2 sin) = F and
l theta'' = g sin theta - cos theta x'' (docs/theory.md (T10.20), (T7.1)); from hanging
(theta = pi) at rest at 0 to upright at rest at d in tf, least int F^2 dt, |F| <= F_max, F
continuous and piecewise linear, free at the ends. Its end-state error is the largest of
|theta|, |theta'|, |x - d|, |x'| at tf on the re-simulation.

Chain swing-up: the N-link chain of (T7.1), inverted, every link from hanging (theta_i = pi)
at rest at 0 to upright at rest at d in tf. On a force-driven cart of mass M (the cart row
(M + sum m) x'' + sum_j mu_j l_j (cos th_j th_j'' - sin th_j th_j'^2) = F of (T10.20), solved
with the links' rows for x'' and theta''), least int F^2 dt with |F| <= F_max, F continuous
and piecewise linear; on a kinematic cart (cart mass "kin"), least int u^2 dt with |u| <= the
limit (or none with "-"), u continuous and piecewise linear. The end values of F (or u) are
free. Its end-state error is the largest of |theta_i|, |theta_i'|, |x - d|, |x'| at tf on the
re-simulation.

Usage: casadi_optimal.py CASE   (prints one JSON line)
  CASE = energy:<hanging|inverted>:<l1,l2,..>:<m1,m2,..>:<d>:<tf>:<free|zero>:<N>
       | mintime:<hanging|inverted>:<l..>:<m..>:<d>:<a_max>:<zero|free>:<N>
       | swingup:<l>:<m>:<cart mass>:<d>:<tf>:<f_max>:<N>
       | swingchain:<l1,l2,..>:<m1,m2,..>:<cart mass|kin>:<d>:<tf>:<f_max|a_max|->:<N>

With CASADI_GUESS=FILE.csv (`sta export ... --format csv` of the same move) the swingup case
starts IPOPT from that trajectory instead of its straight-line guess.
"""
import json
import os
import sys
import time

import casadi as ca
import numpy as np
from scipy.integrate import solve_ivp

G = 9.81


def accel_fn(lengths, masses, sign, lib):
    """theta'' as a function of (theta, theta', u) in CasADi (lib=ca) or numpy (lib=np)."""
    n = len(lengths)
    mu = [sum(masses[i:]) for i in range(n)]

    def f(th, om, u):
        if lib is ca:
            M = ca.MX.zeros(n, n) if isinstance(th, ca.MX) else ca.SX.zeros(n, n)
            r = ca.MX.zeros(n, 1) if isinstance(th, ca.MX) else ca.SX.zeros(n, 1)
        else:
            M = np.zeros((n, n))
            r = np.zeros(n)
        for j in range(n):
            for k in range(n):
                mjk = mu[max(j, k)] * lengths[j] * lengths[k]
                M[j, k] = mjk * lib.cos(th[j] - th[k])
                r[j] = r[j] - mjk * lib.sin(th[j] - th[k]) * om[k] ** 2
            r[j] = r[j] - mu[j] * lengths[j] * lib.cos(th[j]) * u
            r[j] = r[j] - sign * G * mu[j] * lengths[j] * lib.sin(th[j])
        if lib is ca:
            return ca.solve(M, r)
        return np.linalg.solve(M, r)

    return f


def swing_up(case):
    _, l, m, mc, d, tf, f_max, N = case.split(":")
    l, m, mc, d, tf, f_max, N = (float(l), float(m), float(mc), float(d), float(tf),
                                 float(f_max), int(N))

    def accel(th, om, F, lib):
        s, c = lib.sin(th), lib.cos(th)
        u = (F - m * G * s * c + m * l * om**2 * s) / (mc + m * s**2)
        return u, (G * s - c * u) / l

    # state: x, theta, v, omega, F, cost; input: dF/dt
    xs = ca.SX.sym("x", 6)
    js = ca.SX.sym("j")
    u, thdd = accel(xs[1], xs[3], xs[4], ca)
    f = ca.Function("f", [xs, js], [ca.vertcat(xs[2], xs[3], u, thdd, js, xs[4] ** 2)])
    hs = ca.SX.sym("h")
    y = xs
    sub = 4
    for _ in range(sub):
        k1 = f(y, js)
        k2 = f(y + hs / sub / 2 * k1, js)
        k3 = f(y + hs / sub / 2 * k2, js)
        k4 = f(y + hs / sub * k3, js)
        y = y + hs / sub / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    step = ca.Function("step", [xs, js, hs], [y])
    opti = ca.Opti()
    X = opti.variable(6, N + 1)
    J = opti.variable(1, N)
    h = tf / N
    for k in range(N):
        opti.subject_to(X[:, k + 1] == step(X[:, k], J[k], h))
    opti.subject_to(X[0, 0] == 0)
    opti.subject_to(X[1, 0] == np.pi)
    opti.subject_to(X[2:4, 0] == 0)
    opti.subject_to(X[5, 0] == 0)
    opti.subject_to(X[0, N] == d)
    opti.subject_to(X[1:4, N] == 0)
    opti.subject_to(opti.bounded(-f_max, X[4, :], f_max))
    opti.minimize(X[5, N])
    tau = np.linspace(0, 1, N + 1)
    guess = os.environ.get("CASADI_GUESS")
    if guess:
        # another solver's answer (`sta export … --format csv`) as IPOPT's first iterate: does
        # IPOPT stay there, i.e. is it a local optimum of this same problem?
        with open(guess) as fh:
            lines = [ln for ln in fh if not ln.startswith("#")]
        g = np.genfromtxt(lines, delimiter=",", names=True)
        tg = g["t_s"]
        force = g["f_n"].copy()
        # the export's end samples are the cart at rest outside the move: the force from inside
        force[0], force[-1] = 2 * force[1] - force[2], 2 * force[-2] - force[-3]
        grid = tau * tf
        th = np.interp(grid, tg, g["theta_rad"])
        opti.set_initial(X[0, :], np.interp(grid, tg, g["x_m"]))
        opti.set_initial(X[1, :], th)
        opti.set_initial(X[2, :], np.interp(grid, tg, g["v_m_s"]))
        opti.set_initial(X[3, :], np.gradient(th, grid))
        fk = np.interp(grid, tg, force)
        opti.set_initial(X[4, :], fk)
        cost = np.concatenate([[0.0], np.cumsum(0.5 * (fk[1:] ** 2 + fk[:-1] ** 2) * (tf / N))])
        opti.set_initial(X[5, :], cost)
        opti.set_initial(J, np.diff(fk) / (tf / N))
    else:
        opti.set_initial(X[0, :], d * tau)
        opti.set_initial(X[1, :], np.pi * (1 - tau))
    opti.solver("ipopt", {"print_time": False}, {"print_level": 0, "sb": "yes", "tol": 1e-10,
                                                 "max_iter": 3000})
    t0, c0 = time.perf_counter(), time.process_time()
    try:
        sol = opti.solve()
        status = "solved"
    except RuntimeError:
        sol = opti.debug
        status = "failed"
    seconds = time.perf_counter() - t0
    # the CPU time of this process: on a shared machine the wall time counts the other jobs'
    cpu_seconds = time.process_time() - c0
    xv = np.array(sol.value(X))
    times = np.linspace(0, tf, N + 1)

    def rhs_np(t, y):
        F = np.interp(t, times, xv[4, :])
        uu, tt = accel(y[1], y[3], F, np)
        return [y[2], y[3], uu, tt]

    out = solve_ivp(rhs_np, (0, tf), [0.0, np.pi, 0.0, 0.0], method="DOP853", rtol=1e-12,
                    atol=1e-12, t_eval=[tf], max_step=tf / N)
    end = out.y[:, -1] - np.array([d, 0.0, 0.0, 0.0])
    return {
        "case": case,
        "status": status,
        "objective": float(xv[5, N]),
        "tf": tf,
        "seconds": seconds,
        "cpu_seconds": cpu_seconds,
        "end_state_error": float(np.max(np.abs(end))),
        "peak_force": float(np.max(np.abs(xv[4, :]))),
        "intervals": N,
    }


def swing_chain(case):
    _, ls, ms, mc, d, tf, limit, N = case.split(":")
    lengths = [float(v) for v in ls.split(",")]
    masses = [float(v) for v in ms.split(",")]
    kinematic = mc == "kin"
    mc = 0.0 if kinematic else float(mc)
    d, tf, N = float(d), float(tf), int(N)
    limit = None if limit == "-" else float(limit)
    n = len(lengths)
    mu = [sum(masses[i:]) for i in range(n)]
    sign = -1.0
    link_accel = accel_fn(lengths, masses, sign, ca)
    link_accel_np = accel_fn(lengths, masses, sign, np)

    def force_accel(th, om, F, lib):
        """(x'', theta'') of the chain on a cart of mass mc under the force F."""
        if lib is ca:
            A = ca.SX.zeros(n + 1, n + 1)
            r = ca.SX.zeros(n + 1, 1)
        else:
            A = np.zeros((n + 1, n + 1))
            r = np.zeros(n + 1)
        A[0, 0] = mc + sum(masses)
        r[0] = F
        for j in range(n):
            A[0, j + 1] = mu[j] * lengths[j] * lib.cos(th[j])
            A[j + 1, 0] = mu[j] * lengths[j] * lib.cos(th[j])
            r[0] = r[0] + mu[j] * lengths[j] * lib.sin(th[j]) * om[j] ** 2
            for k in range(n):
                mjk = mu[max(j, k)] * lengths[j] * lengths[k]
                A[j + 1, k + 1] = mjk * lib.cos(th[j] - th[k])
                r[j + 1] = r[j + 1] - mjk * lib.sin(th[j] - th[k]) * om[k] ** 2
            r[j + 1] = r[j + 1] - sign * G * mu[j] * lengths[j] * lib.sin(th[j])
        z = ca.solve(A, r) if lib is ca else np.linalg.solve(A, r)
        return z[0], z[1:]

    # state: theta (n), omega (n), x, v, input value (F or u), cost; input: its rate
    nx = 2 * n + 4
    xs = ca.SX.sym("x", nx)
    js = ca.SX.sym("j")
    th, om, w = xs[:n], xs[n:2 * n], xs[2 * n + 2]
    if kinematic:
        acc, thdd = w, link_accel(th, om, w)
    else:
        acc, thdd = force_accel(th, om, w, ca)
    f = ca.Function("f", [xs, js], [ca.vertcat(om, thdd, xs[2 * n + 1], acc, js, w * w)])
    hs = ca.SX.sym("h")
    y = xs
    sub = 4
    for _ in range(sub):
        k1 = f(y, js)
        k2 = f(y + hs / sub / 2 * k1, js)
        k3 = f(y + hs / sub / 2 * k2, js)
        k4 = f(y + hs / sub * k3, js)
        y = y + hs / sub / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    step = ca.Function("step", [xs, js, hs], [y])
    opti = ca.Opti()
    X = opti.variable(nx, N + 1)
    J = opti.variable(1, N)
    h = tf / N
    for k in range(N):
        opti.subject_to(X[:, k + 1] == step(X[:, k], J[k], h))
    opti.subject_to(X[:n, 0] == np.pi)
    opti.subject_to(X[n:2 * n + 2, 0] == 0)
    opti.subject_to(X[2 * n + 3, 0] == 0)
    opti.subject_to(X[:2 * n, N] == 0)
    opti.subject_to(X[2 * n, N] == d)
    opti.subject_to(X[2 * n + 1, N] == 0)
    if limit is not None:
        opti.subject_to(opti.bounded(-limit, X[2 * n + 2, :], limit))
    opti.minimize(X[2 * n + 3, N])
    tau = np.linspace(0, 1, N + 1)
    opti.set_initial(X[2 * n, :], d * tau)
    for i in range(n):
        opti.set_initial(X[i, :], np.pi * (1 - tau))
    opti.solver("ipopt", {"print_time": False}, {"print_level": 0, "sb": "yes", "tol": 1e-10,
                                                 "max_iter": 3000})
    t0, c0 = time.perf_counter(), time.process_time()
    try:
        sol = opti.solve()
        status = "solved"
    except RuntimeError:
        sol = opti.debug
        status = "failed"
    seconds = time.perf_counter() - t0
    cpu_seconds = time.process_time() - c0
    xv = np.array(sol.value(X))
    times = np.linspace(0, tf, N + 1)

    def rhs_np(t, y):
        wv = np.interp(t, times, xv[2 * n + 2, :])
        if kinematic:
            acc, thdd = wv, link_accel_np(y[:n], y[n:2 * n], wv)
        else:
            acc, thdd = force_accel(y[:n], y[n:2 * n], wv, np)
        return np.concatenate([y[n:2 * n], thdd, [y[2 * n + 1], acc]])

    y0 = np.concatenate([np.full(n, np.pi), np.zeros(n + 2)])
    out = solve_ivp(rhs_np, (0, tf), y0, method="DOP853", rtol=1e-12, atol=1e-12,
                    t_eval=[tf], max_step=tf / N)
    end = out.y[:, -1] - np.concatenate([np.zeros(2 * n), [d, 0.0]])
    return {
        "case": case,
        "status": status,
        "objective": float(xv[2 * n + 3, N]),
        "tf": tf,
        "seconds": seconds,
        "cpu_seconds": cpu_seconds,
        "end_state_error": float(np.max(np.abs(end))),
        "peak_input": float(np.max(np.abs(xv[2 * n + 2, :]))),
        "intervals": N,
    }


def solve(case):
    parts = case.split(":")
    if parts[0] == "swingup":
        return swing_up(case)
    if parts[0] == "swingchain":
        return swing_chain(case)
    kind, system = parts[0], parts[1]
    lengths = [float(v) for v in parts[2].split(",")]
    masses = [float(v) for v in parts[3].split(",")]
    d = float(parts[4])
    n = len(lengths)
    sign = 1.0 if system == "hanging" else -1.0
    acc = accel_fn(lengths, masses, sign, ca)
    if kind == "energy":
        tf_fixed, ends, N = float(parts[5]), parts[6], int(parts[7])
        a_max = None
    else:
        tf_fixed, a_max, ends, N = None, float(parts[5]), parts[6], int(parts[7])

    # state: theta (n), omega (n), x, v, a, cost; input: jerk
    nx = 2 * n + 4
    xs = ca.SX.sym("x", nx)
    js = ca.SX.sym("j")
    th, om = xs[:n], xs[n:2 * n]
    a = xs[2 * n + 2]
    rhs = ca.vertcat(om, acc(th, om, a), xs[2 * n + 1], a, js, a * a)
    f = ca.Function("f", [xs, js], [rhs])
    hs = ca.SX.sym("h")
    y = xs
    sub = 4
    for _ in range(sub):
        k1 = f(y, js)
        k2 = f(y + hs / sub / 2 * k1, js)
        k3 = f(y + hs / sub / 2 * k2, js)
        k4 = f(y + hs / sub * k3, js)
        y = y + hs / sub / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    step = ca.Function("step", [xs, js, hs], [y])

    opti = ca.Opti()
    X = opti.variable(nx, N + 1)
    J = opti.variable(1, N)
    T = opti.variable() if tf_fixed is None else tf_fixed
    h = T / N
    for k in range(N):
        opti.subject_to(X[:, k + 1] == step(X[:, k], J[k], h))
    # from rest at 0 (angles, rates, cart position and speed, cost); the start acceleration
    # zero unless the ends are free
    opti.subject_to(X[:2 * n + 2, 0] == 0)
    opti.subject_to(X[2 * n + 3, 0] == 0)
    opti.subject_to(X[:2 * n, N] == 0)
    opti.subject_to(X[2 * n, N] == d)
    opti.subject_to(X[2 * n + 1, N] == 0)
    if ends == "zero":
        opti.subject_to(X[2 * n + 2, 0] == 0)
        opti.subject_to(X[2 * n + 2, N] == 0)
    if a_max is not None:
        opti.subject_to(opti.bounded(-a_max, X[2 * n + 2, :], a_max))
    if tf_fixed is None:
        opti.subject_to(T >= 0.1)
        opti.set_initial(T, 2.0 * 2.0 * np.sqrt(d / a_max))
        opti.minimize(T)
    else:
        opti.minimize(X[2 * n + 3, N])
    # a guess: the cart's rest-to-rest quintic, the angles at rest
    tfg = tf_fixed if tf_fixed is not None else 4.0 * np.sqrt(d / a_max)
    tau = np.linspace(0, 1, N + 1)
    opti.set_initial(X[2 * n, :], d * (10 * tau**3 - 15 * tau**4 + 6 * tau**5))
    opti.set_initial(X[2 * n + 1, :], d / tfg * (30 * tau**2 - 60 * tau**3 + 30 * tau**4))
    opti.set_initial(X[2 * n + 2, :], d / tfg**2 * (60 * tau - 180 * tau**2 + 120 * tau**3))
    opti.solver("ipopt", {"print_time": False}, {"print_level": 0, "sb": "yes", "tol": 1e-10,
                                                 "max_iter": 3000})
    t0, c0 = time.perf_counter(), time.process_time()
    try:
        sol = opti.solve()
        status = "solved"
    except RuntimeError:
        sol = opti.debug
        status = "failed"
    seconds = time.perf_counter() - t0
    # the CPU time of this process: on a shared machine the wall time counts the other jobs'
    cpu_seconds = time.process_time() - c0
    xv = np.array(sol.value(X))
    jv = np.atleast_1d(np.array(sol.value(J)))
    tf = float(sol.value(T)) if tf_fixed is None else tf_fixed
    objective = tf if tf_fixed is None else float(xv[2 * n + 3, N])

    # re-simulate the input (u piecewise linear from the knots) with a real integrator
    a_knots = xv[2 * n + 2, :]
    times = np.linspace(0, tf, N + 1)
    fnp = accel_fn(lengths, masses, sign, np)

    def rhs_np(t, y):
        u = np.interp(t, times, a_knots)
        return np.concatenate([y[n:], fnp(y[:n], y[n:], u)])

    out = solve_ivp(rhs_np, (0, tf), np.zeros(2 * n), method="DOP853", rtol=1e-12, atol=1e-12,
                    t_eval=[tf], max_step=tf / N)
    end = out.y[:, -1]
    return {
        "case": case,
        "status": status,
        "objective": objective,
        "tf": tf,
        "seconds": seconds,
        "cpu_seconds": cpu_seconds,
        "end_state_error": float(np.max(np.abs(end))),
        "intervals": N,
    }


if __name__ == "__main__":
    print(json.dumps(solve(sys.argv[1])))
