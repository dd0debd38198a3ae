"""Writes sway_recording.csv, the recording example 04 identifies: what an inclinometer on the hook's
cable logs at 20 Hz while an operator drives a bridge crane at 0.35 m/s and stops it unshaped (ramps
of 0.5 s, the stop at 6 s), and the payload then sways freely. The crane is the nonlinear pendulum of
inshape (6.2 m of cable, damping ratio 0.012, a real crane's losses); the sensor adds white noise of
0.03 deg and rounds to its 0.01 deg resolution. Seeded: the file is reproducible.

    PYTHONPATH=build/python python3 examples/data/make_sway_recording.py examples/data/sway_recording.csv
"""
import math
import sys

import numpy as np

import inshape

crane = inshape.CraneParameters(cable_length=6.2, damping=0.012)
command = inshape.VelocityProfile.trapezoid(0.0, crane.max_velocity, 0.5, 6.0)
run = inshape.simulate(crane, command, model="nonlinear", end_time=70.0, output_period=0.05)
angle = np.degrees(run.angle) + np.random.default_rng(26).normal(0.0, 0.03, len(run))
with open(sys.argv[1] if len(sys.argv) > 1 else "sway_recording.csv", "w") as f:
    f.write("t,angle_deg\n")
    f.write("# inclinometer on the hook's cable [deg], 20 Hz (examples/data/make_sway_recording.py)\n")
    for t, a in zip(run.t, angle):
        f.write("%.2f,%.2f\n" % (t, round(a, 2) + 0.0))
print("true mode: %.5f Hz (small-angle), damping %.3f" % (inshape.pendulum_mode(crane).frequency_hz, crane.damping))
