#!/usr/bin/python3
"""tests/plc/maneuver.py: a random operator maneuver for scripts/plc-check (`make plc-check`).

  maneuver.py --samples N --seed S --sample-time TS --max-command M [--range LO:HI] TRACE SHAPE_CSV

TRACE gets one line per sample, "command retune value", the input of tests/plc/harness_st.c and
harness_c.c: joystick steps to random levels in [-1, 1], holds with +-0.01 jitter, stops, reversals,
short jogs, and a few commands the filter must refuse (NaN, +-inf, 10 * M: held, Status 16#4 /
16#40). With --range (a hoisting block), the tuning input changes every 40-400 samples (a fifth of
the changes within 2-20 samples of the previous one, while its switch is in flight), some values
out of the range or NaN (rejected, Status 16#10), the others uniform in the range.

SHAPE_CSV gets the same trace as `inshape shape` input (t,v) with each refused command replaced by
the command the filter holds (the last accepted one), so shape's v and x must equal the block's.
"""
import argparse
import math
import random


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--samples", type=int, required=True)
    ap.add_argument("--seed", type=int, required=True)
    ap.add_argument("--sample-time", type=float, required=True)
    ap.add_argument("--max-command", type=float, required=True)
    ap.add_argument("--range")
    ap.add_argument("trace")
    ap.add_argument("shape_csv")
    a = ap.parse_args()
    rng = random.Random(a.seed)
    n = a.samples

    u, level = [], 0.0
    while len(u) < n:
        r = rng.random()
        hold = rng.randint(2, 300)
        jitter = False
        if r < 0.2:
            level, hold = 0.0, hold + 100
        elif r < 0.35:
            level = -level
        elif r < 0.45:  # a jog: a short pulse, then stop
            pulse = round(rng.uniform(-0.4, 0.4), 2)
            u += [pulse] * rng.randint(2, 40)
            level = 0.0
        elif r < 0.7:
            level = round(rng.uniform(-1, 1), 2)
        else:
            jitter = True
        for _ in range(hold):
            u.append(level + (0.01 * rng.choice([-1, 1]) if jitter and rng.random() < 0.3 else 0.0))
    u = u[:n]
    for k, bad in zip(sorted(rng.sample(range(100, n), 8)),
                      (math.nan, math.inf, -math.inf, 10 * a.max_command, -10 * a.max_command, math.nan,
                       10 * a.max_command, math.inf)):
        u[k] = bad

    retune = {}
    if a.range:
        lo, hi = (float(x) for x in a.range.split(":"))
        k = rng.randint(5, 50)
        last = None
        while k < n:
            r = rng.random()
            v = math.nan if r < 0.03 else (hi * 1.5 if r < 0.06 else (lo * 0.5 if r < 0.08 else rng.uniform(lo, hi)))
            if v != last:  # the block retunes on a change of its input only
                retune[k] = v
                last = v
            k += rng.randint(40, 400) if rng.random() > 0.2 else rng.randint(2, 20)

    with open(a.trace, "w") as f:
        for k, c in enumerate(u):
            f.write(f"{c!r} {1 if k in retune else 0} {retune.get(k, 0.0)!r}\n")
    held = 0.0
    with open(a.shape_csv, "w") as f:
        f.write("t,v\n")
        for k, c in enumerate(u):
            if math.isfinite(c) and abs(c) <= a.max_command:
                held = c
            f.write(f"{k * a.sample_time!r},{held!r}\n")


if __name__ == "__main__":
    main()
