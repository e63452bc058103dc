#!/usr/bin/env python3
"""Reference values for the N-link chain on a cart (docs/theory.md §7, (T7.1)-(T7.8)),
computed independently of the Rust code.

For each case: N point masses m_i on massless rods l_i (cart outward), absolute angles theta_i
from the vertical, sigma = +1 inverted, -1 hanging, started at rest and driven by the unique
linear design (T7.9) of docs/theory.md (the `poly:(4N+3)` design, poly:11 for N = 2,
poly:15 for N = 3):

    z(t)   = C_N (d/tf^2) tau^(2N+1) (1 - tau)^(2N+1) (1 - 2 tau),   tau = t/tf
    x0''   = P(D) z,   P(s) = det(I - sigma s^2 G0^-1 M0)

with C_N fixed here by tf^2 * int_0^1 (1 - tau) z dtau = d (and checked against 2520, 72072,
1750320). The exact equations (T7.1),

    sum_j mu_ij l_i l_j [cos(th_i - th_j) th_j'' + sin(th_i - th_j) th_j'^2]
        - sigma mu_ii g l_i sin th_i = -mu_ii l_i cos th_i x0'',   mu_ij = sum_{k >= max(i,j)} m_k

are integrated by solving the mass-matrix system with numpy at every evaluation.

Methods and tolerances:
- main value: scipy solve_ivp DOP853, rtol = 1e-13, atol = 1e-15, on [0, tf];
- check: scipy solve_ivp Radau (implicit, a different method), rtol = 1e-12, atol = 1e-14;
  `check.radau_relative_difference` is |Theta_DOP853 - Theta_Radau| / Theta_DOP853.
Figures at tf: theta_i, theta_i', the energy above rest per unit total mass
  dE/M = [1/2 th'^T M(th) th' + g sum_i mu_ii l_i (1 - cos th_i)] / sum m
and Theta = 2 asin sqrt(dE / (2 g sum_k m_k L_k)), L_k = l_1 + ... + l_k (T7.8); max |theta_i|
over the run from the dense output on a fine grid (for information). A case in which some
|theta_i| reaches pi/2 is marked `fell: true` (integrated on through it; its final figures are
for information only, the simulator stops at the fall): `double_inverted_l2_1.5_m1_3_d0.1_tf4`.
The forcing is evaluated in 40-digit arithmetic (mpmath): the shape's integer coefficients,
C_N as an exact fraction, P's coefficients by Faddeev-LeVerrier on G0^-1 M0 from the decimal
inputs, and every term of P(D) z summed at 40 digits before it is rounded once to a double. A
double-precision cart polynomial of degree 4N + 3 has large alternating coefficients, and its
evaluation is noisy at 1e-7 relative near tau = 1 for N = 3: the integrator answers such noise
at rtol 1e-13 with tiny steps, and the final state inherits it. The cart's end state is
computed the same way (`cart_final_*`).

Run: python3 tests/reference/chain_reference.py > tests/reference/chain_reference.json
(needs numpy, scipy and mpmath; a few minutes).
"""

import json
import math
import sys

from fractions import Fraction

import mpmath

try:
    import numpy as np
    from scipy.integrate import solve_ivp
except ImportError:  # the 40-digit design alone (chain_inverted_gbs.py) needs mpmath only
    np = solve_ivp = None

mpmath.mp.dps = 40

G = 9.81

CASES = [
    # name, lengths, masses, orientation, d, tf
    ("double_hanging_l1_1_d2_tf3", [1.0, 1.0], [1.0, 1.0], "hanging", 2.0, 3.0),
    ("double_inverted_l1_1_d0.05_tf2", [1.0, 1.0], [1.0, 1.0], "inverted", 0.05, 2.0),
    ("double_hanging_crane_l5_2_d8_tf6", [5.0, 2.0], [1.0, 1.0], "hanging", 8.0, 6.0),
    ("double_hanging_l0.7_1.3_m2_0.5_d1_tf4", [0.7, 1.3], [2.0, 0.5], "hanging", 1.0, 4.0),
    ("double_inverted_l2_1.5_m1_3_d0.1_tf4", [2.0, 1.5], [1.0, 3.0], "inverted", 0.1, 4.0),
    ("triple_hanging_l1_0.8_0.6_d2_tf5", [1.0, 0.8, 0.6], [1.0, 1.0, 1.0], "hanging", 2.0, 5.0),
    ("triple_inverted_l1_1_1_d0.01_tf3", [1.0, 1.0, 1.0], [1.0, 1.0, 1.0], "inverted", 0.01, 3.0),
    ("triple_inverted_l3_2_1_m1_2_1_d0.02_tf5", [3.0, 2.0, 1.0], [1.0, 2.0, 1.0], "inverted", 0.02, 5.0),
]


def mu(m, i, j):
    return sum(m[max(i, j):])


def char_poly(a):
    """det(x I - A) = x^N + c_1 x^(N-1) + ... + c_N of an mpmath matrix, by Faddeev-LeVerrier:
    [1, c_1, ..., c_N]."""
    n = a.rows
    c = [mpmath.mpf(1)]
    mk = mpmath.zeros(n, n)
    for k in range(1, n + 1):
        mk = a * mk + c[-1] * mpmath.eye(n)
        c.append(-sum((a * mk)[i, i] for i in range(n)) / k)
    return c


def poly_pow(p, k):
    out = [1]
    for _ in range(k):
        out = poly_mul(out, p)
    return out


def poly_mul(p, q):
    out = [0] * (len(p) + len(q) - 1)
    for i, a in enumerate(p):
        for j, b in enumerate(q):
            out[i + j] += a * b
    return out


def poly_der(p):
    return [k * a for k, a in enumerate(p)][1:]


def poly_val(p, x):
    acc = mpmath.mpf(0)
    for a in reversed(p):
        acc = acc * x + a
    return acc


def design(l, m, sigma, d, tf):
    """The design at 40 digits: [(coefficient, d^j shape/dtau^j as integer powers of tau)] for
    x0''(tau) = sum_j coefficient_j shape^(j)(tau), P's coefficients in powers of s, and C_N."""
    n = len(l)
    lm = [mpmath.mpf(str(v)) for v in l]
    mm = [mpmath.mpf(str(v)) for v in m]
    g = mpmath.mpf(str(G))
    m0 = mpmath.matrix(n, n)
    g0 = mpmath.matrix(n, n)
    for i in range(n):
        for j in range(n):
            m0[i, j] = sum(mm[max(i, j):]) * lm[i] * lm[j]
        g0[i, i] = sum(mm[i:]) * g * lm[i]
    # det(I - sigma x A), A = G0^-1 M0, x = s^2: from A's characteristic polynomial
    # det(x I - A) = x^N + c_1 x^(N-1) + ... + c_N, so det(I - sigma x A) = sum_j sigma^j c_j x^j
    c = char_poly(mpmath.inverse(g0) * m0)
    p_s = [mpmath.mpf(0)] * (2 * n + 1)
    for j in range(n + 1):
        p_s[2 * j] = sigma**j * c[j]
    # shape tau^(2N+1) (1 - tau)^(2N+1) (1 - 2 tau), integer coefficients
    shape = poly_mul(poly_pow([0, 1], 2 * n + 1), poly_mul(poly_pow([1, -1], 2 * n + 1), [1, -2]))
    # C_N = 1 / int_0^1 (1 - tau) shape, exactly
    weighted = poly_mul([1, -1], shape)
    c_n = 1 / sum(Fraction(a, k + 1) for k, a in enumerate(weighted))
    scale = mpmath.mpf(c_n.numerator) / c_n.denominator * mpmath.mpf(str(d)) / mpmath.mpf(str(tf)) ** 2
    tfm = mpmath.mpf(str(tf))
    terms = []
    dz = shape
    for j, p in enumerate(p_s):
        if j > 0:
            dz = poly_der(dz)
        if p != 0:
            terms.append((scale * p / tfm**j, dz))
    return terms, p_s, c_n


def accel_at(terms, tau):
    """x0''(tau) at 40 digits, rounded once."""
    t = mpmath.mpf(tau)
    return float(sum(c * poly_val(p, t) for c, p in terms))


def cart_end(terms, tf):
    """(x0(tf), x0'(tf)): the acceleration integrated exactly from rest, at 40 digits."""
    tfm = mpmath.mpf(str(tf))
    vel = sum(c * sum(mpmath.mpf(a) / (k + 1) for k, a in enumerate(p)) for c, p in terms)
    pos = sum(c * sum(mpmath.mpf(a) / ((k + 1) * (k + 2)) for k, a in enumerate(p)) for c, p in terms)
    return float(pos * tfm**2), float(vel * tfm)


def rhs_factory(l, m, sigma, terms, tf):
    n = len(l)
    mu_ = np.array([[mu(m, i, j) for j in range(n)] for i in range(n)])
    ll = np.outer(l, l)

    def rhs(t, y):
        th, w = y[:n], y[n:]
        tau = t / tf
        u = accel_at(terms, tau) if 0.0 < tau < 1.0 else 0.0
        diff = th[:, None] - th[None, :]
        mass = mu_ * ll * np.cos(diff)
        b = (
            sigma * np.diag(mu_) * G * np.array(l) * np.sin(th)
            - np.diag(mu_) * np.array(l) * np.cos(th) * u
            - (mu_ * ll * np.sin(diff)) @ (w * w)
        )
        return np.concatenate([w, np.linalg.solve(mass, b)])

    return rhs


def excitation(l, m, th, w):
    n = len(l)
    e = 0.0
    for i in range(n):
        for j in range(n):
            e += 0.5 * mu(m, i, j) * l[i] * l[j] * math.cos(th[i] - th[j]) * w[i] * w[j]
        e += G * mu(m, i, i) * l[i] * (1.0 - math.cos(th[i]))
    total = sum(m)
    height, moment = 0.0, 0.0
    for k in range(n):
        height += l[k]
        moment += m[k] * height
    energy = e / total
    radicand = e / (2.0 * G * moment)
    theta = math.degrees(2.0 * math.asin(math.sqrt(radicand))) if radicand <= 1.0 else None
    return energy, radicand, theta


def run(case, method, rtol, atol):
    name, l, m, orientation, d, tf = case
    sigma = 1.0 if orientation == "inverted" else -1.0
    terms, p_s, c_n = design(l, m, sigma, d, tf)
    n = len(l)
    rhs = rhs_factory(l, m, sigma, terms, tf)
    sol = solve_ivp(rhs, (0.0, tf), np.zeros(2 * n), method=method, rtol=rtol, atol=atol,
                    dense_output=True)
    if not sol.success:
        raise RuntimeError(f"{name}: {sol.message}")
    y = sol.y[:, -1]
    grid = np.linspace(0.0, tf, 20001)
    dense = sol.sol(grid)
    maxima = [float(np.max(np.abs(dense[i]))) for i in range(n)]
    fell = any(mx >= math.pi / 2 for mx in maxima)
    energy, radicand, theta = excitation(l, m, y[:n], y[n:])
    # the cart's end state, from the same forcing (a check of the design)
    x_end, v_end = cart_end(terms, tf)
    return {
        "c_n": float(c_n),
        "p_s": [float(v_) for v_ in p_s],
        "theta_final_rad": [float(v_) for v_ in y[:n]],
        "theta_dot_final_rad_s": [float(v_) for v_ in y[n:]],
        "max_abs_theta_deg": [math.degrees(mx) for mx in maxima],
        "excitation_energy_j_per_kg": energy,
        "radicand": radicand,
        "fictitious_angle_deg": theta,
        "fell": fell,
        "cart_final_position_m": x_end,
        "cart_final_velocity_m_s": v_end,
        "evaluations": int(sol.nfev),
    }


def main():
    out = []
    for case in CASES:
        name, l, m, orientation, d, tf = case
        main_run = run(case, "DOP853", 1e-13, 1e-15)
        check = run(case, "Radau", 1e-12, 1e-14)
        t1, t2 = main_run["fictitious_angle_deg"], check["fictitious_angle_deg"]
        rel = abs(t1 - t2) / t1 if (t1 is not None and t2 is not None) else None
        entry = {
            "name": name,
            "lengths": l,
            "masses": m,
            "system": orientation,
            "d": d,
            "tf": tf,
            "g": G,
            "ansatz": f"poly:{4 * len(l) + 3}",
        }
        entry.update(main_run)
        entry["check"] = {
            "method": "Radau rtol 1e-12 atol 1e-14",
            "fictitious_angle_deg": t2,
            "radau_relative_difference": rel,
        }
        out.append(entry)
        print(f"{name}: Theta = {t1} deg (Radau rel diff {rel:.1e}), C_N = {main_run['c_n']:.6f}",
              file=sys.stderr)
    doc = {
        "description": "N-link chain on a cart under the unique linear design (docs/theory.md, T7.9); "
                       "scipy DOP853 rtol 1e-13 atol 1e-15, checked with Radau rtol 1e-12; "
                       "generated by tests/reference/chain_reference.py",
        "g": G,
        "cases": out,
    }
    json.dump(doc, sys.stdout, indent=1)
    print()


if __name__ == "__main__":
    main()
