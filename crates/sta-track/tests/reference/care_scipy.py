"""Reference solutions of the continuous algebraic Riccati equation for sta-track's tests.

Run from this directory: `python3 care_scipy.py > care_scipy.json` (numpy + scipy).
Each case: A, B, Q, R (row-major lists), scipy.linalg.solve_continuous_are's S, the gain
K = R^-1 B^T S and the relative residual of S.
"""
import json

import numpy as np
from scipy.linalg import solve_continuous_are


def case(name, a, b, q, r):
    a, b, q, r = (np.array(m, dtype=float) for m in (a, b, q, r))
    s = solve_continuous_are(a, b, q, r)
    k = np.linalg.solve(r, b.T @ s)
    g = b @ np.linalg.solve(r, b.T)
    res = a.T @ s + s @ a - s @ g @ s + q
    scale = np.linalg.norm(q) + 2 * np.linalg.norm(a) * np.linalg.norm(s) + np.linalg.norm(g) * np.linalg.norm(s) ** 2
    return {
        "name": name,
        "a": a.tolist(), "b": b.tolist(), "q": q.tolist(), "r": r.tolist(),
        "s": s.tolist(), "k": k.tolist(),
        "relative_residual": float(np.linalg.norm(res) / scale),
    }


g, l = 9.81, 10.0
# cart + inverted pendulum linearised at rest, state (x0, x0', theta, theta'), u = x0''
pendulum = [[0, 1, 0, 0], [0, 0, 0, 0], [0, 0, 0, 1], [0, 0, g / l, 0]]
# cart + inverted double pendulum (l = 1, 1, equal masses): M0 theta'' - G0 theta = -b0 u
m0 = np.array([[2.0, 1.0], [1.0, 1.0]])
g0 = np.diag([2 * g, g])
b0 = np.array([2.0, 1.0])
aq = np.linalg.solve(m0, g0)
bu = -np.linalg.solve(m0, b0)
double = np.zeros((6, 6))
double[0, 1] = 1
double[2, 4] = double[3, 5] = 1
double[4:, 2:4] = aq
bd = np.zeros((6, 1))
bd[1, 0] = 1
bd[4:, 0] = bu
cases = [
    case("cart_pendulum_l10", pendulum, [[0], [1], [0], [-1 / l]], np.diag([1, 1, 100, 10]), [[1]]),
    case("cart_double_pendulum", double.tolist(), bd.tolist(), np.diag([1, 1, 10, 10, 1, 1]), [[0.1]]),
    case(
        "two_inputs",
        [[0.5, 1.0, 0.0], [-1.0, 0.2, 0.3], [0.0, 0.4, -0.7]],
        [[1.0, 0.0], [0.0, 0.5], [0.3, 1.0]],
        [[2.0, 0.5, 0.0], [0.5, 1.0, 0.1], [0.0, 0.1, 0.5]],
        [[1.0, 0.2], [0.2, 2.0]],
    ),
]
print(json.dumps(cases, indent=1))
