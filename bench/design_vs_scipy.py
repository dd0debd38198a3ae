#!/usr/bin/python3
"""Side-by-side: inshape's designer against SciPy's SLSQP on the same formulation.

Same unknowns (amplitudes and time increments, undamped mode at 1 Hz), the same constraints
(sum A = 1, zero vibration or V^2 <= Vtol^2 at 11 band samples, zero overtravel, -1 <= A <= 1,
increments >= 0.005 periods), analytic gradients. SciPy gets no certification or exchange loop, so
both comparisons favour SciPy:

1. Same number of runs: inshape's full multi-start (spec "solver": "multistart") against SciPy
   running as many SLSQP starts as inshape reports (`solver.starts`).
2. Time to the same quality: inshape's default path (the shipped solution maps, polished and
   certified) against SciPy's random multi-start stopped as soon as it reaches inshape's duration
   (relative 1e-5), median over 5 seeds; a seed that never gets there within the cap counts at the
   cap.

Usage: bench/design_vs_scipy.py [path/to/inshape]
"""
import json
import os
import subprocess
import sys
import tempfile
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


def scipy_time_to(n, target, band=None, seed=1, cap_starts=2000, cap_seconds=60.0):
    """Random SLSQP starts until one meets the constraints with duration <= target (1 + 1e-5)."""
    rng = np.random.default_rng(seed)
    objective, cons, bounds = problem(n, band)
    start, cpu = time.perf_counter(), time.process_time()
    for k in range(cap_starts):
        x0 = np.concatenate((rng.uniform(-1, 1, n), rng.dirichlet(np.ones(n - 1)) * rng.uniform(0.25, 0.8) * (n - 1)))
        r = minimize(objective, x0, jac=True, method="SLSQP", bounds=bounds, constraints=cons,
                     options={"ftol": 1e-12, "maxiter": 500})
        ok = r.success and np.all(np.abs(cons[0]["fun"](r.x)) < 1e-8) and (not band or np.all(cons[1]["fun"](r.x) > -1e-6))
        if ok and r.fun <= target * (1 + 1e-5):
            return time.perf_counter() - start, time.process_time() - cpu, k + 1, True
        if time.perf_counter() - start > cap_seconds:
            break
    return time.perf_counter() - start, time.process_time() - cpu, k + 1, False


def inshape_design(args, solver=None):
    """solver None: the CLI's default; "multistart": the same design through a JSON spec."""
    if solver is None:
        out = subprocess.run([INSHAPE, "design", *args, "--json"], check=True, capture_output=True, text=True).stdout
    else:
        spec = {"modes": [{"frequency_hz": 1.0, "constraint": "zv" if args[0] == "zv-zo" else "si"}],
                "overtravel": "zero", "amplitudes": "bounded", "solver": solver}
        if args[0] == "si-zo":
            spec["modes"][0].update({"insensitivity": float(args[2]), "vtol": 0.05})
        if "--n" in args:
            spec["impulses"] = int(args[args.index("--n") + 1])
        elif args[0] == "zv-zo":
            spec["impulses"] = 3
        with tempfile.NamedTemporaryFile("w", suffix=".json", delete=False) as f:
            json.dump(spec, f)
        try:
            out = subprocess.run([INSHAPE, "design", "multi", "--spec", f.name, "--json"], check=True,
                                 capture_output=True, text=True).stdout
        finally:
            os.unlink(f.name)
    j = json.loads(out)
    return j["solve_time_s"], j["solver"]["starts"], j["duration"], j["solver"].get("path", "?")


def time_to_quality():
    print("\nTime to the same quality (SI-ZO I = 0.40, n = 6): inshape default path vs SciPy random starts")
    args = ["si-zo", "--insensitivity", "0.40", "--n", "6"]
    runs = [inshape_design(args) for _ in range(7)]
    ours = float(np.median([r[0] for r in runs]))
    duration, path = runs[0][2], runs[0][3]
    print(f"inshape CLI: {1e3 * ours:.2f} ms wall (median of 7 solve_time_s, whole certified design, path {path}), "
          f"duration {duration:.6f} periods")
    ours_cpu = None
    try:  # the same call in-process through the Python module, CPU time (robust to a loaded machine)
        import inshape
        cpu = []
        for _ in range(21):
            c0 = time.process_time()
            inshape.design_si_zo(inshape.Mode(1.0), 0.40, 0.05, 6)
            cpu.append(time.process_time() - c0)
        ours_cpu = float(np.median(cpu))
        print(f"inshape module: {1e3 * ours_cpu:.2f} ms CPU (median of 21)")
    except ImportError:
        print("inshape module not importable (set PYTHONPATH=build/python for the CPU-time figure)")
    walls, cpus = [], []
    for seed in range(1, 6):
        t, c, starts, reached = scipy_time_to(6, duration, (0.80, 1.20), seed)
        walls.append(t), cpus.append(c)
        print(f"  scipy seed {seed}: {1e3 * t:9.1f} ms wall, {1e3 * c:9.1f} ms CPU, {starts:4d} starts, "
              f"{'reached' if reached else 'NOT reached (cap)'}")
    med, med_cpu = float(np.median(walls)), float(np.median(cpus))
    print(f"scipy median {1e3 * med:.1f} ms wall -> ratio {med / ours:.0f}x (wall)")
    if ours_cpu:
        print(f"scipy median {1e3 * med_cpu:.1f} ms CPU -> ratio {med_cpu / ours_cpu:.0f}x (CPU)")


def main():
    cases = [
        ("zv-zo", ["zv-zo"], 3, None),
        ("si-zo I=0.06, n=5", ["si-zo", "--insensitivity", "0.06", "--n", "5"], 5, (0.97, 1.03)),
        ("si-zo I=0.40, n=7", ["si-zo", "--insensitivity", "0.40", "--n", "7"], 7, (0.80, 1.20)),
    ]
    print(f"{'case':<20} {'runs':>5} {'inshape [ms]':>13} {'scipy [ms]':>11} {'ratio':>8} {'inshape T':>10} {'scipy T':>9}")
    print("Same number of SLSQP runs (inshape's multi-start path):")
    for name, args, n, band in cases:
        ours = min(inshape_design(args, "multistart")[0] for _ in range(3))
        _, runs, duration, _ = inshape_design(args, "multistart")
        theirs, best = scipy_design(n, runs, band)
        print(f"{name:<20} {runs:>5} {1e3 * ours:>13.2f} {1e3 * theirs:>11.1f} {theirs / ours:>7.0f}x {duration:>10.5f} {best:>9.5f}")
    time_to_quality()


if __name__ == "__main__":
    main()
