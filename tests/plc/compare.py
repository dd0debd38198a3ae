#!/usr/bin/python3
"""tests/plc/compare.py ST_OUT C_OUT [SHAPE_CSV]: the MatIEC-compiled Structured Text's outputs
(tests/plc/harness_st.c) against the exported C's (harness_c.c) on the same trace, value for value
(velocity, position, predicted stop, status), and, for a block `inshape shape` can express (no
retunes), velocity and position against `shape --position` (t,v,x; shape's rows past the trace, its
run-out to rest, are not compared). Prints one line of numbers
(how many values differ, the largest |difference|); exit 1 unless every value is bit-identical."""
import math
import sys


def rows(path):
    with open(path) as f:
        return [[float(x) for x in line.split()] for line in f]


def same(a, b):
    return a == b or (math.isnan(a) and math.isnan(b))


st, c = rows(sys.argv[1]), rows(sys.argv[2])
ok = len(st) == len(c) and len(st) > 0
parts = [f"{len(st)} samples"]
if len(st) != len(c):
    parts.append(f"C has {len(c)}")
names = ("v", "x", "stop", "status")
worst = {n: 0.0 for n in names}
differ = 0
first = None
for k, (a, b) in enumerate(zip(st, c)):
    for n, x, y in zip(names, a, b):
        if not same(x, y):
            differ += 1
            worst[n] = max(worst[n], abs(x - y))
            first = first or f"k={k} {n}: ST {x!r} C {y!r}"
ok = ok and differ == 0
bits = {b: sum(int(r[3]) & b != 0 for r in st) for b in (0x4, 0x40, 0x10, 0x3)}
parts.append(f"Status 16#4 on {bits[0x4]}, 16#40 on {bits[0x40]}, 16#10 on {bits[0x10]}, limits on {bits[0x3]} samples")
parts.append(f"ST vs C: {differ} of {4 * len(st)} values differ, max |diff| "
             + " ".join(f"{n} {worst[n]:.3g}" for n in names))
if first:
    parts.append(f"first {first}")
if len(sys.argv) > 3:
    with open(sys.argv[3]) as f:
        next(f)
        sh = [[float(x) for x in line.split(",")] for line in f]
    d = {"v": 0.0, "x": 0.0}
    sdiff = 0
    for a, b in zip(st, sh):
        for n, x, y in (("v", a[0], b[1]), ("x", a[1], b[2])):
            if x != y:
                sdiff += 1
                d[n] = max(d[n], abs(x - y))
    ok = ok and sdiff == 0 and len(sh) >= len(st)  # shape goes on until the filter is at rest
    parts.append(f"ST vs shape: {sdiff} of {2 * len(st)} differ, max |diff| v {d['v']:.3g} x {d['x']:.3g}")
print("; ".join(parts))
sys.exit(0 if ok else 1)
