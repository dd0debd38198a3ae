#!/usr/bin/python3
"""tests/mcu/compare_shape.py HARNESS_CSV SHAPE_CSV: the exported C's outputs (k,t,command,v,x, from
tests/mcu/harness.c on the host) against `inshape shape --position` (t,v,x) on the same trace, bit
for bit (both print %.17g, which round-trips a double). Prints one line; exit 1 on a difference."""
import csv
import sys

with open(sys.argv[1]) as f:
    mine = list(csv.DictReader(f))
with open(sys.argv[2]) as f:
    theirs = list(csv.DictReader(f))
if len(mine) != len(theirs):
    print(f"shape: {len(theirs)} rows, harness {len(mine)}")
    sys.exit(1)
worst = 0.0
diff = 0
first = None
for a, b in zip(mine, theirs):
    for col in ("v", "x"):
        x, y = float(a[col]), float(b[col])
        if x != y:
            diff += 1
            worst = max(worst, abs(x - y))
            if first is None:
                first = f"k={a['k']} {col}: C {a[col]} shape {b[col]}"
if diff:
    print(f"shape: {diff} of {2 * len(mine)} values differ (largest {worst:.3g}); first {first}")
    sys.exit(1)
print(f"shape: identical on {len(mine)} samples (v and x)")
