#!/usr/bin/env python3
"""High-accuracy reference values for the paper's cart-pole protocol (docs/theory.md §1–§3).

Independent of the Rust code. For every case it simulates the exact pendulum driven by the
paper's degree-7 cart trajectory, starting at rest, and reports the fictitious angle Theta,
theta(tf), theta'(tf), max |theta| and whether the pendulum fell, plus the linear-model result.

Two independent integrations:
  (a) main value: own Taylor-series integrator in mpmath (mp.dps = 40, order 30, fixed steps,
      recursive Taylor coefficients of sin/cos, exact polynomial forcing), formulated in t;
      run twice (n and 2n steps) to estimate its own error;
  (b) check: scipy solve_ivp DOP853, rtol = 1e-13, atol = 1e-15, formulated in tau = t/tf
      with the a1/a2 coefficients written out literally as in docs/theory.md (T3.3).
The linear model is solved in closed form in mpmath (polynomial particular solution plus
cosh/sinh or cos/sin) and checked with DOP853.

Usage:  python3 tests/reference/paper_protocol.py [--output PATH]
(default output: paper_protocol.json next to this script; a summary table goes to stdout).
Needs: pip install mpmath scipy numpy
"""

import argparse
import json
import math
import os
import platform
import sys
import time
from fractions import Fraction

import mpmath
import numpy as np
import scipy
from mpmath import mp, mpf
from scipy.integrate import solve_ivp
from scipy.optimize import minimize_scalar

DPS = 40
TAYLOR_ORDER = 30
STEP_OMEGA_H = 0.05          # fixed step h with omega_p*h <= 0.05 (and at least 100 steps)
SUBDIV = 8                   # sub-intervals per Taylor step scanned for extrema / fall
RTOL, ATOL = 1e-13, 1e-15

# ---------------------------------------------------------------------------------------
# Exact polynomial algebra (Fraction coefficients, index = power of tau)
# ---------------------------------------------------------------------------------------

def pd(c):
    return [k * c[k] for k in range(1, len(c))] or [0]


def pint(c):
    return [Fraction(0)] + [Fraction(c[k]) / (k + 1) for k in range(len(c))]


def pev(c, x):
    r = 0
    for a in reversed(c):
        r = r * x + a
    return r


def padd(a, b):
    n = max(len(a), len(b))
    return [(a[i] if i < len(a) else 0) + (b[i] if i < len(b) else 0) for i in range(n)]


def pscale(a, s):
    return [s * x for x in a]


def pmul(a, b):
    r = [0] * (len(a) + len(b) - 1)
    for i, x in enumerate(a):
        for j, y in enumerate(b):
            r[i + j] += x * y
    return r


# mass position bracket P(tau) = 126 t^5 - 420 t^6 + 540 t^7 - 315 t^8 + 70 t^9
P = [Fraction(0)] * 10
P[5], P[6], P[7], P[8], P[9] = 126, -420, 540, -315, 70
P = [Fraction(x) for x in P]
# alpha shape A(tau) = 2520 t^3 - 12600 t^4 + 22680 t^5 - 17640 t^6 + 5040 t^7
A = [Fraction(x) for x in [0, 0, 0, 2520, -12600, 22680, -17640, 5040]]
A2 = pd(pd(A))  # A'' (tau)


def exact_checks():
    """Check the protocol in exact rational arithmetic; returns a dict of findings."""
    out = {}
    assert pd(pd(P)) == A, "A must be P''"
    out["A_equals_P_second_derivative"] = True
    for j in range(3):
        Aj = A
        for _ in range(j):
            Aj = pd(Aj)
        assert pev(Aj, 0) == 0 and pev(Aj, 1) == 0
    out["alpha_and_two_derivatives_vanish_at_ends"] = True
    assert pev(pint(A), 1) == 0
    assert pev(pint(pmul([1, -1], A)), 1) == 1
    out["int_A"] = "0"
    out["int_(1-tau)A"] = "1"
    # x0_tau(tau) = d P - sigma c A,  c = d/(w^2 tf^2); check with arbitrary rationals
    for sigma in (1, -1):
        d, w2tf2 = Fraction(7, 3), Fraction(11, 5)
        c = d / w2tf2
        alpha = pscale(A, sigma * c)
        x0 = padd(pscale(P, d), pscale(alpha, -1))
        x1, x2 = pd(x0), pd(pd(x0))
        assert pev(x0, 0) == 0 and pev(x0, 1) == d
        assert pev(x1, 0) == 0 and pev(x1, 1) == 0
        assert pev(x2, 0) == 0 and pev(x2, 1) == 0
        # x0_tautau = sigma w^2 tf^2 alpha - alpha_tautau
        rhs = padd(pscale(alpha, sigma * w2tf2), pscale(pd(pd(alpha)), -1))
        lhs = x2
        n = max(len(lhs), len(rhs))
        lhs += [0] * (n - len(lhs)); rhs += [0] * (n - len(rhs))
        assert all(Fraction(a) == Fraction(b) for a, b in zip(lhs, rhs))
    out["x0(0)=0, x0(tf)=d, x0'(0)=x0'(tf)=0, x0''(0)=x0''(tf)=0"] = True
    out["x0''=sigma*omega^2*alpha-alpha'' (both orientations)"] = True
    out["x0_tautau_over_d"] = "A(tau) - sigma/(omega^2 tf^2) A''(tau), A''(tau) = " + " ".join(
        f"{'+' if a > 0 else '-'} {abs(a)}*tau^{k}" for k, a in enumerate(A2) if a != 0).lstrip("+ ")
    return out


# ---------------------------------------------------------------------------------------
# Cases
# ---------------------------------------------------------------------------------------

def case(name, system, l, d, tf, g="9.81", plant_l=None, plant_g=None):
    return dict(name=name, system=system, l=l, d=d, tf=tf, g=g,
                plant_l=plant_l if plant_l is not None else l,
                plant_g=plant_g if plant_g is not None else g)


CASES = [
    case("fig3_inverted_l10_d2_tf6", "inverted", "10", "2", "6"),
    case("inverted_l10_d5_tf6", "inverted", "10", "5", "6"),
    case("inverted_l10_d10_tf6", "inverted", "10", "10", "6"),
    case("inverted_l16_d6_tf8", "inverted", "16", "6", "8"),
    case("inverted_l1_d0.5_tf3", "inverted", "1", "0.5", "3"),
    case("inverted_l20_d12_tf10", "inverted", "20", "12", "10"),
    case("inverted_l2_d1_tf2.5", "inverted", "2", "1", "2.5"),
    case("scaling_k4_inverted_l40_d8_tf12", "inverted", "40", "8", "12"),
    case("hanging_l10_d2_tf6", "hanging", "10", "2", "6"),
    case("hanging_l1_d1_tf2", "hanging", "1", "1", "2"),
    case("hanging_l5_d3_tf1.5", "hanging", "5", "3", "1.5"),
    case("mismatch_inverted_design_l10_plant_l10.5_d2_tf6", "inverted", "10", "2", "6", plant_l="10.5"),
    case("mismatch_inverted_design_l10_plant_l9.5_d2_tf6", "inverted", "10", "2", "6", plant_l="9.5"),
    case("mismatch_inverted_design_g9.81_plant_g9.7_l10_d2_tf6", "inverted", "10", "2", "6", plant_g="9.7"),
    case("falling_inverted_l0.5_d1_tf2", "inverted", "0.5", "1", "2"),
]


# ---------------------------------------------------------------------------------------
# (a) mpmath: Taylor-series integrator
# ---------------------------------------------------------------------------------------

class MpProblem:
    def __init__(self, c):
        self.sigma = 1 if c["system"] == "inverted" else -1
        self.l_d, self.g_d = mpf(c["l"]), mpf(c["g"])
        self.l_p, self.g_p = mpf(c["plant_l"]), mpf(c["plant_g"])
        self.d, self.tf = mpf(c["d"]), mpf(c["tf"])
        cc = self.d * self.l_d / (self.g_d * self.tf ** 2)         # d/(omega_d^2 tf^2)
        # F(t) = x0''(t) = (1/tf^2) [d A(tau) - sigma cc A''(tau)], as a polynomial in tau
        K = [mpf(0)] * 8
        for k, a in enumerate(A):
            K[k] += self.d * mpf(a.numerator) / a.denominator
        for k, a in enumerate(A2):
            K[k] -= self.sigma * cc * mpf(a.numerator) / a.denominator
        self.Ktau = [x / self.tf ** 2 for x in K]
        # same polynomial in t
        self.Kt = [self.Ktau[k] / self.tf ** k for k in range(8)]
        self.omega_p = mp.sqrt(self.g_p / self.l_p)

    def forcing_taylor(self, t0):
        """Taylor coefficients f_k = F^(k)(t0)/k! (k = 0..7) of the forcing about t0."""
        c = list(self.Kt)
        out = []
        fact = mpf(1)
        for k in range(8):
            out.append(pev(c, t0) / fact)
            c = [j * c[j] for j in range(1, len(c))] or [mpf(0)]
            fact *= (k + 1)
        return out

    def taylor(self, th0, om0, t0, N):
        a = [mpf(0)] * (N + 1)
        a[0], a[1] = th0, om0
        s = [mp.sin(th0)] + [mpf(0)] * N
        co = [mp.cos(th0)] + [mpf(0)] * N
        f = self.forcing_taylor(t0)
        sg, l = self.sigma * self.g_p, self.l_p
        for k in range(0, N - 1):
            if k >= 1:
                ss = mpf(0); cs = mpf(0)
                for j in range(1, k + 1):
                    ja = j * a[j]
                    ss += ja * co[k - j]
                    cs += ja * s[k - j]
                s[k] = ss / k
                co[k] = -cs / k
            conv = mpf(0)
            for j in range(0, min(k, 7) + 1):
                conv += f[j] * co[k - j]
            a[k + 2] = (sg * s[k] - conv) / (l * (k + 1) * (k + 2))
        return a


def odefun_final(c, dps=25):
    """Third, independent check: mpmath.odefun (mpmath's own adaptive Taylor method) to tf."""
    with mp.workdps(dps):
        pr = MpProblem(c)
        sg, l = pr.sigma * pr.g_p, pr.l_p
        sol = mp.odefun(lambda t, y: [y[1], (sg * mp.sin(y[0]) - pev(pr.Kt, t) * mp.cos(y[0])) / l],
                        0, [mpf(0), mpf(0)])
        th, om = sol(pr.tf)
        Th, r = theta_fict_mp(pr.l_p, pr.g_p, th, om)
        return (None if Th is None else +Th), +r


def poly_val(a, u):
    r = mpf(0)
    for x in reversed(a):
        r = r * u + x
    return r


def root_bracketed(fun, dfun, lo, hi):
    """Safeguarded Newton on [lo, hi] where fun changes sign."""
    flo = fun(lo)
    x = (lo + hi) / 2
    tol = mpf(10) ** (-(mp.dps - 6))
    for _ in range(400):
        fx = fun(x)
        if fx == 0:
            return x
        if (fx > 0) == (flo > 0):
            lo, flo = x, fx
        else:
            hi = x
        dfx = dfun(x)
        xn = x - fx / dfx if dfx != 0 else (lo + hi) / 2
        if not (lo < xn < hi):
            xn = (lo + hi) / 2
        if abs(xn - x) <= tol * (1 + abs(x)) or hi - lo <= tol * (1 + abs(x)):
            return xn
        x = xn
    return x


def mp_simulate(c, nsteps, N=TAYLOR_ORDER, stop_at_fall=True):
    pr = MpProblem(c)
    tf = pr.tf
    h = tf / nsteps
    th, om = mpf(0), mpf(0)
    half_pi = mp.pi / 2
    max_abs, t_max = mpf(0), mpf(0)
    for i in range(nsteps):
        t0 = h * i
        a = pr.taylor(th, om, t0, N)
        da = [k * a[k] for k in range(1, len(a))]
        ue = [h * j / SUBDIV for j in range(SUBDIV + 1)]
        vals = [poly_val(a, u) for u in ue]
        dvals = [poly_val(da, u) for u in ue]
        # fall: first sub-interval where |theta| reaches pi/2
        fell_u = None
        for j in (range(SUBDIV) if stop_at_fall else ()):
            if abs(vals[j + 1]) >= half_pi:
                sgn = 1 if vals[j + 1] > 0 else -1
                fell_u = root_bracketed(lambda u: poly_val(a, u) - sgn * half_pi,
                                        lambda u: poly_val(da, u), ue[j], ue[j + 1])
                break
        limit = SUBDIV if fell_u is None else j + 1
        # extrema of theta inside the step (roots of theta')
        for j in range(limit):
            if dvals[j] == 0:
                cand = [ue[j]]
            elif (dvals[j] > 0) != (dvals[j + 1] > 0):
                cand = [root_bracketed(lambda u: poly_val(da, u),
                                       lambda u: poly_val([k * da[k] for k in range(1, len(da))], u),
                                       ue[j], ue[j + 1])]
            else:
                cand = []
            cand.append(ue[j + 1])
            for u in cand:
                if fell_u is not None and u > fell_u:
                    continue
                v = abs(poly_val(a, u))
                if v > max_abs:
                    max_abs, t_max = v, t0 + u
        if fell_u is not None:
            thf, omf = poly_val(a, fell_u), poly_val(da, fell_u)
            return dict(fell=True, fell_at=t0 + fell_u, theta=thf, theta_dot=omf,
                        max_abs=half_pi, t_max=t0 + fell_u, pr=pr)
        th, om = vals[-1], poly_val(da, h)
    return dict(fell=False, fell_at=None, theta=th, theta_dot=om, max_abs=max_abs, t_max=t_max, pr=pr)


def radicand(l, g, th, om, sin=math.sin):
    return l * om ** 2 / (4 * g) + sin(th / 2) ** 2


def theta_fict_mp(l, g, th, om):
    r = radicand(l, g, th, om, sin=mp.sin)
    if r > 1:
        return None, r
    return mp.degrees(2 * mp.asin(mp.sqrt(r))), r


def mp_linear(pr):
    """Closed-form linear model q'' - sigma w^2 q = -F(t), q(0)=q'(0)=0, at t = tf."""
    w2 = pr.g_p / pr.l_p
    w = mp.sqrt(w2)
    sigma = pr.sigma
    # q_p = sum_k (sigma/w^2)^(k+1) F^(2k)
    Fc = list(pr.Kt)
    qp = [mpf(0)] * 8
    fac = sigma / w2
    cur = list(Fc)
    while any(x != 0 for x in cur):
        for i, x in enumerate(cur):
            qp[i] += fac * x
        cur = pd(pd(cur)) if len(cur) > 2 else [mpf(0)]
        fac *= sigma / w2
    dqp = pd(qp)
    q0, v0 = -pev(qp, 0), -pev(dqp, 0)   # homogeneous part initial data
    t = pr.tf
    if sigma == 1:
        qh = q0 * mp.cosh(w * t) + v0 * mp.sinh(w * t) / w
        vh = q0 * w * mp.sinh(w * t) + v0 * mp.cosh(w * t)
    else:
        qh = q0 * mp.cos(w * t) + v0 * mp.sin(w * t) / w
        vh = -q0 * w * mp.sin(w * t) + v0 * mp.cos(w * t)
    q = pev(qp, t) + qh
    v = pev(dqp, t) + vh
    return q / pr.l_p, v / pr.l_p


# ---------------------------------------------------------------------------------------
# (b) scipy DOP853 in tau, coefficients written out literally (docs/theory.md (T3.3))
# ---------------------------------------------------------------------------------------

A1_LIT = np.array([5040., -17640., 22680., -12600., 2520., 0., 0., 0.])          # a1, highest first
A2_LIT = np.array([-211680., 529200., -453600., 151200., -15120., 0.])            # a2 = -A''


def scipy_simulate(c, stop_at_fall=True):
    sigma = 1.0 if c["system"] == "inverted" else -1.0
    l_d, g_d = float(c["l"]), float(c["g"])
    l_p, g_p = float(c["plant_l"]), float(c["plant_g"])
    d, tf = float(c["d"]), float(c["tf"])
    k_sin = sigma * g_p * tf ** 2 / l_p
    k_a1 = d / l_p
    # x0_tautau/l_p = (d/l_p) a1 - sigma (d l_d/(g_d tf^2 l_p)) A'' = (d/l_p) a1 + sigma(...) a2
    k_a2 = sigma * d * l_d / (g_d * tf ** 2 * l_p)

    def rhs(tau, y):
        th, om = y
        forcing = k_a1 * np.polyval(A1_LIT, tau) + k_a2 * np.polyval(A2_LIT, tau)
        return [om, k_sin * math.sin(th) - forcing * math.cos(th)]

    def ev_pos(tau, y):
        return y[0] - math.pi / 2
    def ev_neg(tau, y):
        return y[0] + math.pi / 2
    ev_pos.terminal = ev_neg.terminal = True

    sol = solve_ivp(rhs, (0.0, 1.0), [0.0, 0.0], method="DOP853", rtol=RTOL, atol=ATOL,
                    dense_output=True, events=[ev_pos, ev_neg] if stop_at_fall else None)
    assert sol.success, sol.message
    fell = sol.status == 1
    tend = sol.t[-1]
    th_f, om_f = sol.y[0, -1], sol.y[1, -1] / tf
    # max |theta|: scan the dense output (8 sub-intervals per step), refine every local
    # maximum of |theta| on that grid with bounded Brent over its two neighbouring cells
    ts = sol.t
    grid = np.unique(np.concatenate([np.linspace(ts[i], ts[i + 1], 9) for i in range(len(ts) - 1)]))
    v = np.abs(sol.sol(grid)[0])
    best = float(v.max())
    for i in range(1, len(grid) - 1):
        if v[i] >= v[i - 1] and v[i] >= v[i + 1]:
            r = minimize_scalar(lambda x: -abs(sol.sol(x)[0]), bounds=(grid[i - 1], grid[i + 1]),
                                method="bounded", options={"xatol": 1e-15})
            best = max(best, -float(r.fun))
    if fell:
        best = math.pi / 2
    # linear model with DOP853 too (in tau): q = l_p * theta_lin
    def rhs_lin(tau, y):
        forcing = k_a1 * np.polyval(A1_LIT, tau) + k_a2 * np.polyval(A2_LIT, tau)
        return [y[1], k_sin * y[0] - forcing]
    sl = solve_ivp(rhs_lin, (0.0, 1.0), [0.0, 0.0], method="DOP853", rtol=RTOL, atol=ATOL)
    return dict(fell=fell, fell_at=(tend * tf if fell else None), theta=th_f, theta_dot=om_f,
                max_abs=best, lin_theta=sl.y[0, -1], lin_theta_dot=sl.y[1, -1] / tf,
                l_p=l_p, g_p=g_p)


# ---------------------------------------------------------------------------------------

def f(x):
    return None if x is None else float(x)


def reldiff(a, b):
    """Relative difference, computed in mpmath when both are mpf (so tiny values survive)."""
    if a is None or b is None:
        return None
    if not (isinstance(a, mpmath.mpf) and isinstance(b, mpmath.mpf)):
        a, b = float(a), float(b)
    if a == b:
        return 0.0
    return float(abs(a - b) / max(abs(a), abs(b)))


def run_case(c):
    pr0 = MpProblem(c)
    n = max(100, int(mp.ceil(pr0.omega_p * pr0.tf / STEP_OMEGA_H)))
    r1 = mp_simulate(c, n)
    r2 = mp_simulate(c, 2 * n)
    pr = r2["pr"]
    Th2, rad2 = (None, None) if r2["fell"] else theta_fict_mp(pr.l_p, pr.g_p, r2["theta"], r2["theta_dot"])
    Th1, rad1 = (None, None) if r1["fell"] else theta_fict_mp(pr.l_p, pr.g_p, r1["theta"], r1["theta_dot"])
    lin_th, lin_om = mp_linear(pr)
    s = scipy_simulate(c)
    Tho, rado = (None, None) if r2["fell"] else odefun_final(c)
    if s["fell"]:
        Ths, rads = None, None
    else:
        rads = radicand(s["l_p"], s["g_p"], s["theta"], s["theta_dot"])
        Ths = None if rads > 1 else math.degrees(2 * math.asin(math.sqrt(rads)))

    out_of_range = (not r2["fell"]) and Th2 is None
    continued = None
    if r2["fell"] and c["system"] == "hanging":
        # informational only: a hanging pendulum can pass |theta| = pi/2; integrate on to tf
        rc = mp_simulate(c, 2 * n, stop_at_fall=False)
        Thc, radc = theta_fict_mp(pr.l_p, pr.g_p, rc["theta"], rc["theta_dot"])
        sc = scipy_simulate(c, stop_at_fall=False)
        radsc = radicand(sc["l_p"], sc["g_p"], sc["theta"], sc["theta_dot"])
        Thsc = None if radsc > 1 else math.degrees(2 * math.asin(math.sqrt(radsc)))
        continued = {
            "note": "not stopped at |theta|=pi/2 (informational; the main fields follow the stop rule)",
            "fictitious_angle_deg": f(Thc), "out_of_range": Thc is None, "radicand": f(radc),
            "theta_final_rad": f(rc["theta"]), "theta_dot_final_rad_s": f(rc["theta_dot"]),
            "max_abs_theta_deg": float(mp.degrees(rc["max_abs"])),
            "max_abs_theta_at_s": float(rc["t_max"]),
            "check": {"scipy_dop853_fictitious_angle_deg": Thsc,
                      "scipy_dop853_max_abs_theta_deg": math.degrees(sc["max_abs"]),
                      "relative_difference": reldiff(Thc, Thsc) if Thc is not None else reldiff(radc, radsc),
                      "relative_difference_applies_to": "fictitious_angle_deg" if Thc is not None else "radicand"},
        }
    res = {
        "name": c["name"], "system": c["system"],
        "l": float(c["l"]), "d": float(c["d"]), "tf": float(c["tf"]), "g": float(c["g"]),
        "plant_l": float(c["plant_l"]), "plant_g": float(c["plant_g"]),
        "omega_tf": float(pr.omega_p * pr.tf), "d_over_l": float(pr.d / pr.l_d),
        "fictitious_angle_deg": f(Th2),
        "out_of_range": out_of_range,
        "radicand": f(rad2),
        "theta_final_rad": f(r2["theta"]),
        "theta_dot_final_rad_s": f(r2["theta_dot"]),
        "max_abs_theta_deg": float(mp.degrees(r2["max_abs"])),
        "max_abs_theta_at_s": float(r2["t_max"]),
        "fell": bool(r2["fell"]),
        "fell_at_s": f(r2["fell_at"]),
        "linear": {"theta_final_rad": float(lin_th), "theta_dot_final_rad_s": float(lin_om)},
        "high_precision": {
            "fictitious_angle_deg": None if Th2 is None else mp.nstr(Th2, 30),
            "theta_final_rad": mp.nstr(r2["theta"], 30),
            "theta_dot_final_rad_s": mp.nstr(r2["theta_dot"], 30),
            "fell_at_s": None if r2["fell_at"] is None else mp.nstr(r2["fell_at"], 30),
            "linear_theta_final_rad": mp.nstr(lin_th, 30),
            "linear_theta_dot_final_rad_s": mp.nstr(lin_om, 30),
        },
        "check": {
            "scipy_dop853_fictitious_angle_deg": Ths,
            "relative_difference": reldiff(Th2, Ths) if Th2 is not None else
                (reldiff(r2["fell_at"], s["fell_at"]) if r2["fell"] else reldiff(rad2, rads)),
            "relative_difference_applies_to": "fictitious_angle_deg" if Th2 is not None else
                ("fell_at_s" if r2["fell"] else "radicand"),
            "mpmath_odefun_dps25_fictitious_angle_deg": f(Tho),
            "mpmath_odefun_relative_difference": None if r2["fell"] else
                (reldiff(Th2, Tho) if Th2 is not None else reldiff(rad2, rado)),
            "scipy_dop853_theta_final_rad": s["theta"],
            "scipy_dop853_theta_dot_final_rad_s": s["theta_dot"],
            "scipy_dop853_max_abs_theta_deg": math.degrees(s["max_abs"]),
            "scipy_dop853_fell": bool(s["fell"]),
            "scipy_dop853_fell_at_s": s["fell_at"],
            "scipy_dop853_linear_theta_final_rad": s["lin_theta"],
            "scipy_dop853_linear_theta_dot_final_rad_s": s["lin_theta_dot"],
            "mp_taylor_steps": [n, 2 * n],
            "mp_self_relative_difference": reldiff(Th2, Th1) if Th2 is not None else
                (reldiff(r2["fell_at"], r1["fell_at"]) if r2["fell"] else reldiff(rad2, rad1)),
            "mp_self_theta_final_abs_difference": float(abs(r2["theta"] - r1["theta"])),
        },
        "continued_past_fall": continued,
    }
    return res


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--output", default=os.path.join(os.path.dirname(os.path.abspath(__file__)),
                                                     "paper_protocol.json"))
    ap.add_argument("--only", default=None, help="run only cases whose name contains this")
    args = ap.parse_args()
    mp.dps = DPS
    checks = exact_checks()
    cases = [c for c in CASES if args.only is None or args.only in c["name"]]
    results = []
    t0 = time.time()
    print(f"{'case':55s} {'Theta_deg (mp)':>24s} {'rel diff scipy':>14s} {'odefun':>9s} {'mp self':>9s} {'fell':>5s}")
    for c in cases:
        r = run_case(c)
        results.append(r)
        th = r["fictitious_angle_deg"]
        ths = "null (fell at %.6f s)" % r["fell_at_s"] if r["fell"] else (
            "null (out of range)" if th is None else repr(th))
        print(f"{r['name']:55s} {ths:>24s} {r['check']['relative_difference']:14.3e} "
              f"{'-' if r['fell'] else format(r['check']['mpmath_odefun_relative_difference'], '9.1e'):>9s} "
              f"{r['check']['mp_self_relative_difference']:9.1e} {str(r['fell']):>5s}", flush=True)
    # scaling check
    base = next((r for r in results if r["name"].startswith("fig3")), None)
    scaled = next((r for r in results if r["name"].startswith("scaling")), None)
    scaling = None
    if base and scaled:
        scaling = {
            "base": base["name"], "scaled": scaled["name"], "k": 4,
            "fictitious_angle_relative_difference": reldiff(base["fictitious_angle_deg"],
                                                            scaled["fictitious_angle_deg"]),
            "high_precision_base": base["high_precision"]["fictitious_angle_deg"],
            "high_precision_scaled": scaled["high_precision"]["fictitious_angle_deg"],
        }
        print("scaling check relative difference:", scaling["fictitious_angle_relative_difference"])
    doc = {
        "generator": "tests/reference/paper_protocol.py (python %s, mpmath %s, scipy %s, numpy %s)" % (
            platform.python_version(), mpmath.__version__, scipy.__version__, np.__version__),
        "method": ("main values: own Taylor-series integrator in mpmath (mp.dps=%d, order %d, fixed "
                   "steps with omega_p*h <= %g and >= 100 steps, run with n and 2n steps; extrema and "
                   "the |theta|=pi/2 crossing located on the Taylor polynomials by safeguarded Newton), "
                   "exact model in t with the forcing x0''(t) derived in exact rational arithmetic; "
                   "linear model in closed form (polynomial particular solution + cosh/sinh or cos/sin) "
                   "in mpmath. check: scipy solve_ivp DOP853 in tau=t/tf with the a1/a2 "
                   "coefficients written out literally, dense output + bounded Brent for max|theta|, "
                   "terminal events at |theta|=pi/2. second check (cases that do not fall): "
                   "mpmath.odefun at dps=25 to tf. Parameters are the decimal values as written "
                   "(mpf from strings). For a fallen case fictitious_angle_deg is null and "
                   "theta_final_rad/theta_dot_final_rad_s are the state at fell_at_s."
                   % (DPS, TAYLOR_ORDER, STEP_OMEGA_H)),
        "tolerances": ("mpmath: dps=%d, Taylor order %d, step-halving self-difference reported per case "
                       "(check.mp_self_relative_difference); scipy DOP853: rtol=%g, atol=%g"
                       % (DPS, TAYLOR_ORDER, RTOL, ATOL)),
        "exact_protocol_checks": checks,
        "scaling_check": scaling,
        "cases": results,
    }
    with open(args.output, "w") as fh:
        json.dump(doc, fh, indent=2)
        fh.write("\n")
    print("wrote", args.output, "in %.1f s" % (time.time() - t0))


if __name__ == "__main__":
    main()
