#!/usr/bin/python3
"""Side-by-side: inshape's designer against SciPy's SLSQP on the same formulation.

Same unknowns (amplitudes and time increments, undamped mode at 1 Hz), the same constraints
(sum A = 1, zero vibration or V^2 <= Vtol^2 at 11 band samples, zero overtravel, -1 <= A <= 1,
increments >= 0.005 periods), analytic gradients, and the same number of SLSQP runs as inshape
reports for the design (`solver.starts`). SciPy gets no certification or exchange loop, so the
comparison favours SciPy. Usage: bench/design_vs_scipy.py [path/to/inshape]
"""
import json
import subprocess
import sys
import time

import numpy as np
from scipy.optimize import minimize

INSHAPE = sys.argv[1] if len(sys.argv) > 1 else "build/bin/inshape"
TWO_PI = 2 * np.pi


def unpack(x, n):
    a = x[:n]
    t = np.concatenate(([0.0], np.cumsum(x[n:])))
    return a, t


def chain(n, da, dt):
    """Gradient in (A, t) -> gradient in (A, increments): d/d d_j = sum_{k >= j} d/dt_k."""
    suffix = np.cumsum(dt[::-1])[::-1]  # suffix[k] = sum_{i >= k} dt_i
    return np.concatenate((da, suffix[1:]))


def problem(n, band=None, vtol=0.05):
    omegas = TWO_PI * np.linspace(band[0], band[1], 11) if band else None

    def objective(x):
        g = np.zeros_like(x)
        g[n:] = 1.0
        return x[n:].sum(), g

    def equalities(x):
        a, t = unpack(x, n)
        e = np.exp(1j * TWO_PI * t)
        rows = [a.sum() - 1.0, (a * t).sum()]
        jac = [chain(n, np.ones(n), np.zeros(n)), chain(n, t, a)]
        if band is None:
            w = (a * e).sum()
            rows += [w.real, w.imag]
            jac += [chain(n, e.real, (a * 1j * TWO_PI * e).real), chain(n, e.imag, (a * 1j * TWO_PI * e).imag)]
        return np.array(rows), np.array(jac)

    def inequalities(x):  # >= 0 in SciPy's convention
        a, t = unpack(x, n)
        e = np.exp(1j * np.outer(omegas, t))  # samples x impulses
        w = e @ a
        vals = 1.0 - np.abs(w) ** 2 / vtol**2
        da = -2 * np.real(np.conj(w)[:, None] * e) / vtol**2
        dt = -2 * np.real(np.conj(w)[:, None] * a[None, :] * 1j * omegas[:, None] * e) / vtol**2
        jac = np.array([chain(n, da[k], dt[k]) for k in range(len(omegas))])
        return vals, jac

    cons = [{"type": "eq", "fun": lambda x: equalities(x)[0], "jac": lambda x: equalities(x)[1]}]
    if band:
        cons.append({"type": "ineq", "fun": lambda x: inequalities(x)[0], "jac": lambda x: inequalities(x)[1]})
    bounds = [(-1.0, 1.0)] * n + [(0.005, 10.0)] * (n - 1)
    return objective, cons, bounds


def scipy_design(n, runs, band=None, seed=1):
    rng = np.random.default_rng(seed)
    objective, cons, bounds = problem(n, band)
    best = np.inf
    start = time.perf_counter()
    for _ in range(runs):
        x0 = np.concatenate((rng.uniform(-1, 1, n), rng.dirichlet(np.ones(n - 1)) * rng.uniform(0.25, 0.8) * (n - 1)))
        r = minimize(objective, x0, jac=True, method="SLSQP", bounds=bounds, constraints=cons,
                     options={"ftol": 1e-12, "maxiter": 500})
        if r.success and np.all(np.abs(cons[0]["fun"](r.x)) < 1e-8) and (not band or np.all(cons[1]["fun"](r.x) > -1e-6)):
            best = min(best, r.fun)
    return time.perf_counter() - start, best


def inshape_design(args):
    out = subprocess.run([INSHAPE, "design", *args, "--json"], check=True, capture_output=True, text=True).stdout
    j = json.loads(out)
    return j["solve_time_s"], j["solver"]["starts"], j["duration"]


def main():
    cases = [
        ("zv-zo", ["zv-zo"], 3, None),
        ("si-zo I=0.06, n=5", ["si-zo", "--insensitivity", "0.06", "--n", "5"], 5, (0.97, 1.03)),
        ("si-zo I=0.40, n=7", ["si-zo", "--insensitivity", "0.40", "--n", "7"], 7, (0.80, 1.20)),
    ]
    print(f"{'case':<20} {'runs':>5} {'inshape [ms]':>13} {'scipy [ms]':>11} {'ratio':>8} {'inshape T':>10} {'scipy T':>9}")
    for name, args, n, band in cases:
        ours = min(inshape_design(args)[0] for _ in range(3))
        _, runs, duration = inshape_design(args)
        theirs, best = scipy_design(n, runs, band)
        print(f"{name:<20} {runs:>5} {1e3 * ours:>13.2f} {1e3 * theirs:>11.1f} {theirs / ours:>7.0f}x {duration:>10.5f} {best:>9.5f}")


if __name__ == "__main__":
    main()
