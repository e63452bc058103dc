#!/usr/bin/env python3
"""Reference values for chains of rigid links with damped joints on a cart (docs/theory.md §10.1
and §10.2, (T10.1)-(T10.8)), computed independently of the Rust code.

The model is derived here from first principles with sympy, not copied from the Rust formulas:
link k (cart outward) has length L_k, mass m_k, its centre of mass at c_k from the joint nearer
the cart and moment of inertia J_k about it; theta_k is its absolute angle from the vertical
(sigma = +1 upright, -1 hanging). With the cart at x0(t),

    x_k = x0 + sum_{j<k} L_j sin th_j + c_k sin th_k
    y_k = sigma (sum_{j<k} L_j cos th_j + c_k cos th_k)
    T   = sum_k [1/2 m_k (x_k'^2 + y_k'^2) + 1/2 J_k th_k'^2],   V = g sum_k m_k y_k
    R   = 1/2 sum_k beta_k (th_k' - th_{k-1}')^2   (th_0' = 0)

and Lagrange's equations d/dt dT/dth_k' - dT/dth_k + dV/dth_k + dR/dth_k' = 0 give
M(th) th'' = f(th, th', x0''), solved numerically (numpy) at every evaluation from the
lambdified sympy expressions.

The drive is the unique linear design of the Rust code (docs/theory.md (T7.9), `poly:(4N+3)`),
reconstructed from its closed form: z = C_N (d/tf^2) tau^(2N+1) (1 - tau)^(2N+1) (1 - 2 tau),
C_N = 1 / int_0^1 (1 - tau) tau^(2N+1) (1 - tau)^(2N+1) (1 - 2 tau) dtau, and x0'' = P(D) z with
P(s) = det K(s) / det K(0), K(s) = A s^2 + C s + K0 the linearisation of the derived equations at
rest (A = dE/dth'', C = dE/dth', K0 = dE/dth at rest; sympy, exact rationals). The parameters are
the decimal inputs as exact rationals; x0''(tau) is a polynomial with rational coefficients,
evaluated at 40 digits (mpmath) and rounded once per evaluation.

Methods and tolerances:
- main value: scipy solve_ivp DOP853, rtol = 1e-13, atol = 1e-15, on [0, tf];
- check: scipy solve_ivp Radau (implicit, a different method), rtol = 1e-12, atol = 1e-14:
  `check.radau_relative_difference` is |Theta_DOP853 - Theta_Radau| / Theta_DOP853.
Figures at tf: theta_k, theta_k', the energy above rest per unit total mass with the cart at
rest, in the positive form for both orientations, dE/M = [T(x0' = 0) - sigma (V - V_rest)] / sum m,
and Theta = 2 asin sqrt(dE / (2 g sum_k h_k / sum m)) (docs/theory.md (T10.4)), with the first
moments h_k read off the derived linearisation (the coefficient of x0'' in equation k at rest).

Run (a minute or two):
    python3 -m venv /tmp/venv && /tmp/venv/bin/pip install sympy mpmath scipy numpy
    /tmp/venv/bin/python tests/reference/rod_chain_reference.py > tests/reference/rod_chain_reference.json
"""

import json
import math
import sys
from fractions import Fraction

import mpmath
import numpy as np
import sympy as sp
from scipy.integrate import solve_ivp

mpmath.mp.dps = 40

G = "9.81"


def rod(l, m):
    """Uniform rods: c = L/2, J = m L^2/12 (as exact rationals of the decimal inputs)."""
    return [sp.Rational(x) / 2 for x in l], [sp.Rational(w) * sp.Rational(x) ** 2 / 12 for x, w in zip(l, m)]


CASES = [
    # name, lengths, masses, orientation, damping (None: frictionless), d, tf, bodies
    # (None: uniform rods; else (com, inertia) as decimal strings)
    ("double_rod_hanging_l1_0.6_m2_1_d1_tf3", ["1", "0.6"], ["2", "1"], "hanging", None, "1", "3", None),
    ("double_rod_hanging_damped_b0.5_0.2_d1_tf3", ["1", "0.6"], ["2", "1"], "hanging", ["0.5", "0.2"], "1", "3", None),
    ("double_rod_inverted_l1_0.6_m2_1_d0.05_tf2", ["1", "0.6"], ["2", "1"], "inverted", None, "0.05", "2", None),
    ("double_rod_inverted_damped_b0.3_0.1_d0.05_tf2", ["1", "0.6"], ["2", "1"], "inverted", ["0.3", "0.1"], "0.05", "2", None),
    ("double_body_hanging_hook_l2_0.5_m1_4_d2_tf4", ["2", "0.5"], ["1", "4"], "hanging", ["0.1", "0.05"], "2", "4",
     (["1", "0.3"], ["0.2", "0.05"])),
    ("triple_rod_hanging_l1_0.7_0.5_m1_2_0.5_d1.5_tf4", ["1", "0.7", "0.5"], ["1", "2", "0.5"], "hanging", None, "1.5", "4", None),
    ("triple_rod_hanging_damped_b0.4_0.2_0.1_d1.5_tf4", ["1", "0.7", "0.5"], ["1", "2", "0.5"], "hanging", ["0.4", "0.2", "0.1"], "1.5", "4", None),
    ("triple_rod_inverted_damped_l1.2_0.8_0.6_d0.01_tf1.5", ["1.2", "0.8", "0.6"], ["1", "1", "0.5"], "inverted", ["0.2", "0.1", "0.05"], "0.01", "1.5", None),
]


def derive(l, m, sigma, beta, com, inertia):
    """The equations of motion from the Lagrangian: lambdified M(th), f(th, th', u), the energy
    above rest, the linearisation (A, C, K0, b) at rest as exact rationals."""
    n = len(l)
    t = sp.Symbol("t")
    g = sp.Rational(G)
    u = sp.Symbol("u")
    v0 = sp.Symbol("v0")
    th = [sp.Function(f"th{k}")(t) for k in range(n)]
    x0 = sp.Function("x0")(t)
    L = [sp.Rational(x) for x in l]
    M = [sp.Rational(x) for x in m]
    T = 0
    V = 0
    for k in range(n):
        xk = x0 + sum(L[j] * sp.sin(th[j]) for j in range(k)) + com[k] * sp.sin(th[k])
        yk = sigma * (sum(L[j] * sp.cos(th[j]) for j in range(k)) + com[k] * sp.cos(th[k]))
        T += sp.Rational(1, 2) * M[k] * (sp.diff(xk, t) ** 2 + sp.diff(yk, t) ** 2)
        T += sp.Rational(1, 2) * inertia[k] * sp.diff(th[k], t) ** 2
        V += g * M[k] * yk
    b = [sp.Rational(x) for x in beta] if beta else [0] * n
    R = 0
    for k in range(n):
        prev = sp.diff(th[k - 1], t) if k > 0 else 0
        R += sp.Rational(1, 2) * b[k] * (sp.diff(th[k], t) - prev) ** 2
    q = sp.symbols(f"q0:{n}")
    w = sp.symbols(f"w0:{n}")
    a = sp.symbols(f"a0:{n}")
    subs = {}
    for k in range(n):
        subs[sp.diff(th[k], t, 2)] = a[k]
    for k in range(n):
        subs[sp.diff(th[k], t)] = w[k]
    for k in range(n):
        subs[th[k]] = q[k]
    subs_x = {sp.diff(x0, t, 2): u, sp.diff(x0, t): v0}
    eqs = []
    for k in range(n):
        e = (
            sp.diff(sp.diff(T, sp.diff(th[k], t)), t)
            - sp.diff(T, th[k])
            + sp.diff(V, th[k])
            + sp.diff(R, sp.diff(th[k], t))
        )
        e = e.subs(subs_x).subs(subs)
        eqs.append(sp.expand(e))
    mass = sp.Matrix(n, n, lambda i, j: sp.diff(eqs[i], a[j]))
    rest = [-(eqs[i].subs({aj: 0 for aj in a})) for i in range(n)]
    mass_f = sp.lambdify([q], mass, "numpy")
    rest_f = sp.lambdify([q, w, u], rest, "numpy")
    at_rest = {**{qk: 0 for qk in q}, **{wk: 0 for wk in w}, **{ak: 0 for ak in a}, u: 0}
    A = sp.Matrix(n, n, lambda i, j: sp.diff(eqs[i], a[j]).subs(at_rest))
    C = sp.Matrix(n, n, lambda i, j: sp.diff(eqs[i], w[j]).subs(at_rest))
    K0 = sp.Matrix(n, n, lambda i, j: sp.diff(eqs[i], q[j]).subs(at_rest))
    h = [sp.diff(eqs[i], u).subs(at_rest) for i in range(n)]
    kinetic = T.subs({sp.diff(x0, t): 0}).subs(subs)
    v_sym = V.subs(subs)
    v_rest = v_sym.subs({qk: 0 for qk in q})
    energy = sp.lambdify([q, w], kinetic - sigma * (v_sym - v_rest), "math")
    return mass_f, rest_f, energy, A, C, K0, h


def design(A, C, K0, n, d, tf):
    """x0''(tau) as rational polynomial coefficients in tau, P's coefficients and C_N."""
    s = sp.Symbol("s")
    det_k = sp.expand((A * s**2 + C * s + K0).det())
    p_s = [sp.Rational(x) for x in sp.Poly(det_k / K0.det(), s).all_coeffs()[::-1]]
    tau = sp.Symbol("tau")
    shape = tau ** (2 * n + 1) * (1 - tau) ** (2 * n + 1) * (1 - 2 * tau)
    c_n = 1 / sp.integrate((1 - tau) * shape, (tau, 0, 1))
    d, tf = sp.Rational(d), sp.Rational(tf)
    z = c_n * d / tf**2 * shape
    accel = sum(p * sp.diff(z, tau, j) / tf**j for j, p in enumerate(p_s))
    coeffs = sp.Poly(sp.expand(accel), tau).all_coeffs()[::-1]
    return [Fraction(int(sp.fraction(c)[0]), int(sp.fraction(c)[1])) for c in coeffs], p_s, c_n


def poly_val(coeffs, x):
    acc = mpmath.mpf(0)
    for c in reversed(coeffs):
        acc = acc * x + c
    return acc


def run(case):
    name, l, m, system, beta, d, tf, bodies = case
    n = len(l)
    sigma = 1 if system == "inverted" else -1
    if bodies is None:
        com, inertia = rod(l, m)
    else:
        com = [sp.Rational(x) for x in bodies[0]]
        inertia = [sp.Rational(x) for x in bodies[1]]
    mass_f, rest_f, energy, A, C, K0, h = derive(l, m, sigma, beta, com, inertia)
    coeffs, p_s, c_n = design(A, C, K0, n, d, tf)
    mp_coeffs = [mpmath.mpf(c.numerator) / c.denominator for c in coeffs]
    tff = float(sp.Rational(tf))

    def accel(t):
        tau = mpmath.mpf(t) / mpmath.mpf(sp.Rational(tf).p) * mpmath.mpf(sp.Rational(tf).q)
        return float(poly_val(mp_coeffs, tau)) if 0.0 < t < tff else 0.0

    def rhs(t, y):
        qq, ww = y[:n], y[n:]
        u = accel(t)
        return np.concatenate([ww, np.linalg.solve(np.array(mass_f(qq), dtype=float),
                                                   np.array(rest_f(qq, ww, u), dtype=float))])

    def theta(y):
        e = energy(list(y[:n]), list(y[n:])) / float(sum(sp.Rational(x) for x in m))
        span = 2.0 * float(sp.Rational(G)) * float(sum(h)) / float(sum(sp.Rational(x) for x in m))
        r = e / span
        return e, (math.degrees(2.0 * math.asin(math.sqrt(r))) if r <= 1.0 else None)

    y0 = np.zeros(2 * n)
    main = solve_ivp(rhs, (0.0, tff), y0, method="DOP853", rtol=1e-13, atol=1e-15, dense_output=True)
    check = solve_ivp(rhs, (0.0, tff), y0, method="Radau", rtol=1e-12, atol=1e-14)
    end = main.y[:, -1]
    e, big_theta = theta(end)
    _, theta_radau = theta(check.y[:, -1])
    grid = np.linspace(0.0, tff, 4001)
    max_abs = float(np.max(np.abs(main.sol(grid)[:n])))
    # the flat form's modes (for information): the roots of P
    roots = np.roots([float(p) for p in p_s[::-1]])
    # the cart's end state, the acceleration integrated exactly
    vel = sum(c / (k + 1) for k, c in enumerate(coeffs)) * Fraction(sp.Rational(tf).p, sp.Rational(tf).q)
    pos = sum(c / ((k + 1) * (k + 2)) for k, c in enumerate(coeffs)) * Fraction(sp.Rational(tf).p, sp.Rational(tf).q) ** 2
    return {
        "name": name,
        "lengths": [float(x) for x in l],
        "masses": [float(x) for x in m],
        "com": [float(x) for x in com],
        "inertia": [float(x) for x in inertia],
        "damping": [float(x) for x in beta] if beta else [0.0] * n,
        "system": system,
        "d": float(d),
        "tf": tff,
        "first_moments": [float(x) for x in h],
        "p_coefficients": [float(p) for p in p_s],
        "c_n": int(c_n),
        "roots": [[float(r.real), float(r.imag)] for r in sorted(roots, key=lambda r: (r.real, r.imag))],
        "theta_final_rad": [float(x) for x in end[:n]],
        "theta_dot_final_rad_s": [float(x) for x in end[n:]],
        "excitation_energy_j_per_kg": e,
        "fictitious_angle_deg": big_theta,
        "max_abs_theta_deg": math.degrees(max_abs),
        "cart_final_position_m": float(pos),
        "cart_final_velocity_m_s": float(vel),
        "check": {
            "radau_fictitious_angle_deg": theta_radau,
            "radau_relative_difference": abs(big_theta - theta_radau) / big_theta if big_theta else None,
        },
    }


def main():
    out = {
        "about": "rigid-link chains with damped joints on a cart driven by the unique linear design "
        "(docs/theory.md §10); see tests/reference/rod_chain_reference.py",
        "g": float(G),
        "method": "sympy Lagrangian, scipy DOP853 rtol 1e-13 atol 1e-15; check Radau rtol 1e-12",
        "cases": [],
    }
    for case in CASES:
        print(case[0], file=sys.stderr)
        out["cases"].append(run(case))
    json.dump(out, sys.stdout, indent=1)
    print()


if __name__ == "__main__":
    main()
