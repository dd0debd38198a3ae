"""The README's picture of the dual-mode filter on a jittery joystick hold (docs/images/operator_jitter.png).

A 12 m crane, ZV acceleration / ZV-ZO deceleration, 0.5 m/s held with 2 % of Vmax of sensor jitter at
100 Hz, then released; then a 1 s jog. The seed's literal rule (policy="paper") against the default
(policy="balanced"). Run: PYTHONPATH=build/python /usr/bin/python3 scripts/operator_figure.py
"""
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

import inshape


def main(out="docs/images/operator_jitter.png"):
    mode = inshape.Mode.from_cable_length(12.0)
    ts = 0.01
    rng = np.random.default_rng(11)
    hold = 0.5 + 0.01 * rng.standard_normal(3000)
    u = np.concatenate([np.linspace(0.005, 0.5, 100), hold, np.zeros(1500), np.full(100, 0.3), np.zeros(1500)])
    t = ts * np.arange(u.size)
    runs = {}
    for policy in ("paper", "balanced"):
        f = inshape.OperatorFilter(ts, mode, inshape.family("zv", mode), inshape.zv_zo_fit(mode), policy=policy)
        runs[policy] = f.update_block(u)
    fig, (a, b) = plt.subplots(2, 1, figsize=(9, 6), sharex=True)
    a.plot(t, u, color="0.7", lw=0.8, label="operator command (2 % jitter, then a 1 s jog)")
    a.plot(t, runs["paper"].velocity, color="tab:red", lw=1, label="seed IV-A rule (policy='paper')")
    a.plot(t, runs["balanced"].velocity, color="tab:blue", lw=1, label="default (policy='balanced')")
    a.axhline(0, color="k", lw=0.5)
    a.set_ylabel("trolley velocity [m/s]")
    a.legend(loc="lower left", fontsize=8)
    b.plot(t, np.cumsum(u) * ts, color="0.7", lw=1, label="integral of the command")
    b.plot(t, runs["paper"].position, color="tab:red", lw=1)
    b.plot(t, runs["balanced"].position, color="tab:blue", lw=1)
    b.axhline(0, color="k", lw=0.5)
    b.set_ylabel("trolley position [m]")
    b.set_xlabel("time [s]")
    b.legend(loc="upper left", fontsize=8)
    fig.suptitle("12 m crane, ZV / ZV-ZO, 100 Hz: jitter drives the paper's rule backwards", fontsize=10)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    print("wrote", out)


if __name__ == "__main__":
    main(*sys.argv[1:])
