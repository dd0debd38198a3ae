#!/usr/bin/python3
"""Side-by-side: the seed's Fig. 7 sweep (31 ramp times x 5 shaper cases, 80 s at 1 kHz output)
with `inshape sweep` against the same runs in SciPy: scipy.signal.lsim on the linear pendulum
(payload x_p'' = w^2 (x_t - x_p), the trolley position as input) and, for a subset,
scipy.integrate.solve_ivp on the nonlinear pendulum. Usage: bench/sweep_vs_scipy.py [inshape]
"""
import json
import subprocess
import sys
import time

import numpy as np
from scipy import signal
from scipy.integrate import solve_ivp

INSHAPE = sys.argv[1] if len(sys.argv) > 1 else "build/bin/inshape"
G, L, V, STOP, END, DT = 9.80665, 5.0, 0.35, 30.0, 80.0, 0.001
W = np.sqrt(G / L)
TAU = 2 * np.pi / W


def shaper(name):
    if name == "zv":
        return np.array([0.5, 0.5]), np.array([0.0, TAU / 2])
    if name == "ei":
        return np.array([0.2625, 0.475, 0.2625]), np.array([0.0, TAU / 2, TAU])
    j = json.loads(subprocess.run([INSHAPE, "design", "zv-zo", "--fit", "--cable-length", str(L), "--json"],
                                  check=True, capture_output=True, text=True).stdout)
    return np.array(j["amplitudes"]), np.array(j["times"])


def ramp(t, t0, tr):  # 0 -> 1 over [t0, t0 + tr]
    return np.clip((t - t0) / tr, 0, 1) if tr > 0 else (t >= t0).astype(float)


def command(t, tr, case, shapers):
    up = lambda tt: V * ramp(tt, 0.0, tr)
    down = lambda tt: -V * ramp(tt, STOP, tr)
    def shaped(f, a_t):
        a, ts = a_t
        return sum(ai * f(t - ti) for ai, ti in zip(a, ts))
    if case == "unshaped":
        return up(t) + down(t)
    if case == "estop":
        return shaped(up, shapers["zv"]) + down(t)
    if case == "zv-zo":
        return shaped(up, shapers["zv"]) + shaped(down, shapers["zv-zo"])
    return shaped(up, shapers[case]) + shaped(down, shapers[case])


def main():
    shapers = {n: shaper(n) for n in ("zv", "ei", "zv-zo")}
    cases = ["unshaped", "estop", "zv", "ei", "zv-zo"]
    ramps = np.linspace(0, 3, 31)
    t = np.arange(0, END + DT / 2, DT)
    pendulum = signal.lti([W * W], [1, 0, W * W])  # x_p / x_t

    start = time.perf_counter()
    overshoot = {}
    for tr in ramps:
        for case in cases:
            v = command(t, tr, case, shapers)
            x = np.concatenate(([0.0], np.cumsum(0.5 * (v[1:] + v[:-1]) * DT)))
            _, xp, _ = signal.lsim(pendulum, x, t)
            i = int(round(STOP / DT))
            overshoot[(round(tr, 6), case)] = (xp[i:] - x[i]).max()
    scipy_linear = time.perf_counter() - start

    # Nonlinear: solve_ivp (RK45, rtol 1e-10, atol 1e-12) on one ramp time, all cases.
    start = time.perf_counter()
    for case in cases:
        tr = 0.5
        acc = lambda tt: (command(np.array([tt + 1e-6]), tr, case, shapers)[0] - command(np.array([tt - 1e-6]), tr, case, shapers)[0]) / 2e-6
        rhs = lambda tt, y: [y[1], -(G * np.sin(y[0]) + acc(tt) * np.cos(y[0])) / L]
        solve_ivp(rhs, (0, END), [0.0, 0.0], rtol=1e-10, atol=1e-12, t_eval=t, max_step=0.05)
    scipy_nonlinear = time.perf_counter() - start

    ours = []
    for _ in range(5):
        j = json.loads(subprocess.run([INSHAPE, "sweep", "--json"], check=True, capture_output=True, text=True).stdout)
        ours.append(j["elapsed_s"])
    rows = j["rows"]
    diff = max(abs(r["payload_overshoot_max"] - overshoot[(round(r["ramp_time"], 6), r["shaper"])]) for r in rows)
    start = time.perf_counter()
    subprocess.run([INSHAPE, "sweep", "--model", "nonlinear", "--ramp-times", "0.5:0.6:2", "--shapers", ",".join(cases)],
                   check=True, capture_output=True)
    ours_nonlinear = (time.perf_counter() - start) / 2  # two ramp times (0.5 and 0.6 s)

    print(f"linear sweep (155 runs): inshape {1e3 * min(ours):.1f} ms, SciPy lsim {1e3 * scipy_linear:.0f} ms, "
          f"ratio {scipy_linear / min(ours):.0f}x; max |payload overshoot difference| {diff:.2e} m")
    print(f"nonlinear (5 runs, ramp 0.5 s): inshape {1e3 * ours_nonlinear:.1f} ms (whole process), "
          f"SciPy solve_ivp {1e3 * scipy_nonlinear:.0f} ms, ratio {scipy_nonlinear / ours_nonlinear:.0f}x")


if __name__ == "__main__":
    main()
