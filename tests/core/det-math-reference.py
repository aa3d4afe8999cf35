#!/usr/bin/env python3
"""Reference values for tests/core/det-math.test.ts, from an independent source: mpmath at 256 bits,
rounded once to the nearest double (exactly, through fractions.Fraction), i.e. the correctly rounded
result. Deterministic (seeded); regenerate with:

    python3 tests/core/det-math-reference.py > tests/core/fixtures/det-math-reference.json
"""
import json
import random
from fractions import Fraction

import mpmath
from mpmath import mp, mpf

mp.prec = 256


def rounded(v):
    """The double nearest the mpf v (ties to even), via exact rational arithmetic."""
    sign, man, exp, _ = mpf(v)._mpf_
    if man == 0:
        return 0.0
    q = Fraction(man) * (Fraction(2) ** exp)
    return float(-q if sign else q)  # CPython's Fraction -> float is correctly rounded


rng = random.Random(20261215)


def u(lo, hi, n):
    return [lo + (hi - lo) * rng.random() for _ in range(n)]


cases = {
    "exp": u(-50, 50, 300) + u(-1, 1, 100) + u(-745, -700, 30) + u(700, 709.7, 30) + [1.0, -1.0, 0.5, 1e-10, -1e-10],
    "log": u(1e-6, 1, 100) + u(1, 2, 100) + u(2, 1e6, 150) + [2.0, 10.0, 0.5, 1e-300],
    "sin": u(-10, 10, 300) + u(-1e5, 1e5, 50) + [1.0, 3.141592653589793, 1.5707963267948966, 1e-9],
    "cos": u(-10, 10, 300) + u(-1e5, 1e5, 50) + [1.0, 3.141592653589793, 1.5707963267948966, 1e-9],
    "tanh": u(-25, 25, 200) + u(-1, 1, 150) + u(-1e-6, 1e-6, 20) + [1.0, -1.0, 0.5, 21.9, 22.1],
    "asin": u(-1, 1, 300) + u(-1e-3, 1e-3, 20) + u(0.99, 1, 30) + [1.0, -1.0, 0.5],
    "atan2": [[y, x] for y, x in zip(u(-1, 1, 300), u(-1, 1, 300))]
    + [[y, x] for y, x in zip(u(-100, 100, 50), u(-1e-3, 1e-3, 50))]
    + [[1.0, 1.0], [1.0, -1.0], [-1.0, -1.0], [0.5, 2.0]],
    "hypot2": [[x, y] for x, y in zip(u(-10, 10, 200), u(-10, 10, 200))] + [[3.0, 4.0], [1e-200, 1e-200], [1e200, 1e200]],
    "hypot3": [[x, y, z] for x, y, z in zip(u(-10, 10, 200), u(-10, 10, 200), u(-1, 1, 200))] + [[1.0, 2.0, 2.0]],
}

fn = {
    "exp": mpmath.exp, "log": mpmath.log, "sin": mpmath.sin, "cos": mpmath.cos, "tanh": mpmath.tanh, "asin": mpmath.asin,
    "atan2": lambda y, x: mpmath.atan2(y, x),
    "hypot2": lambda x, y: mpmath.sqrt(x * x + y * y),
    "hypot3": lambda x, y, z: mpmath.sqrt(x * x + y * y + z * z),
}

out = {
    "source": f"mpmath {mpmath.__version__} at {mp.prec} bits, rounded to the nearest double (tests/core/det-math-reference.py)",
    "cases": {},
}
for name, args in cases.items():
    rows = []
    for a in args:
        a = a if isinstance(a, list) else [a]
        rows.append(a + [rounded(fn[name](*[mpf(v) for v in a]))])
    out["cases"][name] = rows
print(json.dumps(out, separators=(",", ":")))
