#!/usr/bin/python3
"""tests/mcu/compare_shape.py [--tolerance T] HARNESS_CSV SHAPE_CSV: the exported C's outputs
(k,t,command,v,x, from tests/mcu/harness.c on the host) against `inshape shape --position` (t,v,x) on
the same trace, bit for bit (both print %.17g, which round-trips a double), or with --tolerance
within T x max(1, |shape's value|) (a `--precision float` export against the double filter).
Prints one line; exit 1 on a difference."""
import csv
import sys

args = sys.argv[1:]
tol = 0.0
if args and args[0] == "--tolerance":
    tol = float(args[1])
    args = args[2:]
with open(args[0]) as f:
    mine = list(csv.DictReader(f))
with open(args[1]) as f:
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
        worst = max(worst, abs(x - y) / max(1.0, abs(y)))
        if abs(x - y) > tol * max(1.0, abs(y)):
            diff += 1
            if first is None:
                first = f"k={a['k']} {col}: C {a[col]} shape {b[col]}"
if diff:
    print(f"shape: {diff} of {2 * len(mine)} values differ beyond {tol:g} (largest {worst:.3g}); first {first}")
    sys.exit(1)
if tol:
    print(f"shape: within {tol:g} on {len(mine)} samples (v and x; largest {worst:.3g})")
else:
    print(f"shape: identical on {len(mine)} samples (v and x)")
