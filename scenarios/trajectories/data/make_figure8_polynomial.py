#!/usr/bin/env python3
"""Writes figure8_polynomial.csv (beside this script): a figure-8 in the Crazyflie / crazyswarm
piecewise-polynomial CSV format (header Duration,x^0..x^7,y^0..y^7,z^0..z^7,yaw^0..yaw^7; each
row one piece, coefficients in the piece's own time in seconds).

The curve: x = A sin(w th), y = A/2 sin(2 w th) (A = 4 m, w = 2 pi / P, P = 8 s), z = 0,
yaw = 0, with th(t) a smooth time warp that starts and stops at rest: the rate d th / dt rises
from 0 to 1 over R = 2 s as 10 s^3 - 15 s^4 + 6 s^5 (s = t / R) and falls the same way at the end,
so one lap (th from 0 to P) lasts P + R = 10 s. Each 1 s piece is the degree-7 polynomial that
matches p, v, a and jerk of the curve at both ends (Hermite interpolation: 8 conditions, 8
coefficients), so consecutive pieces join with continuous jerk. Standard library only."""
import math
import os

A, P, R = 4.0, 8.0, 2.0
W = 2.0 * math.pi / P
PIECE = 1.0


def warp(t):
    """th and its first three time derivatives."""
    def ramp(x):
        return (x ** 4 * (2.5 - 3.0 * x + x * x), x ** 3 * (10 - 15 * x + 6 * x * x),
                30 * x * x * (1 - 2 * x + x * x), 60 * x - 180 * x * x + 120 * x ** 3)
    if t < R:
        S, s0, s1, s2 = ramp(t / R)
        return R * S, s0, s1 / R, s2 / R ** 2
    if t > P:
        S, s0, s1, s2 = ramp((P + R - t) / R)
        return P - R * S, s0, -s1 / R, s2 / R ** 2
    return 0.5 * R + (t - R), 1.0, 0.0, 0.0


def axis(amp, w, t):
    """Value and first three time derivatives of amp sin(w th(t))."""
    th, d1, d2, d3 = warp(t)
    f0 = amp * math.sin(w * th)
    f1 = amp * w * math.cos(w * th)
    f2 = -amp * w * w * math.sin(w * th)
    f3 = -amp * w ** 3 * math.cos(w * th)
    return (f0, f1 * d1, f2 * d1 * d1 + f1 * d2, f3 * d1 ** 3 + 3 * f2 * d1 * d2 + f1 * d3)


def solve(m, b):
    """Gaussian elimination with partial pivoting."""
    n = len(b)
    m = [row[:] + [b[i]] for i, row in enumerate(m)]
    for c in range(n):
        p = max(range(c, n), key=lambda r: abs(m[r][c]))
        m[c], m[p] = m[p], m[c]
        for r in range(c + 1, n):
            f = m[r][c] / m[c][c]
            for k in range(c, n + 1):
                m[r][k] -= f * m[c][k]
    x = [0.0] * n
    for r in range(n - 1, -1, -1):
        x[r] = (m[r][n] - sum(m[r][k] * x[k] for k in range(r + 1, n))) / m[r][r]
    return x


def hermite7(d, start, end):
    """Coefficients c_0..c_7 (in t, s) of the polynomial with the given p, v, a, j at 0 and d."""
    rows, rhs = [], []
    for t, vals in ((0.0, start), (d, end)):
        for n in range(4):
            row = []
            for k in range(8):
                f = 1.0
                for i in range(n):
                    f *= k - i
                row.append(f * t ** (k - n) if k >= n else 0.0)
            rows.append(row)
            rhs.append(vals[n])
    return solve(rows, rhs)


def main():
    total = P + R
    pieces = int(round(total / PIECE))
    header = ["Duration"] + [f"{a}^{k}" for a in ("x", "y", "z", "yaw") for k in range(8)]
    lines = [",".join(header)]
    for i in range(pieces):
        t0, t1 = i * PIECE, (i + 1) * PIECE
        row = [PIECE]
        row += hermite7(PIECE, axis(A, W, t0), axis(A, W, t1))
        row += hermite7(PIECE, axis(A / 2, 2 * W, t0), axis(A / 2, 2 * W, t1))
        row += [0.0] * 16  # z and yaw
        lines.append(",".join(repr(float(v)) for v in row))
    out = os.path.join(os.path.dirname(os.path.abspath(__file__)), "figure8_polynomial.csv")
    with open(out, "w") as f:
        f.write("\n".join(lines) + "\n")
    print(f"wrote {out} ({pieces} pieces)")


if __name__ == "__main__":
    main()
