"""04: identify the swing mode of a crane from a recording (the cable angle logged by an
inclinometer after an unshaped stop, data/sway_recording.csv) and let inshape recommend a Zero
Overtravel shaper that covers the identified band. The Python twin of 04_identify_recording.cpp
(the same numbers). Usage: PYTHONPATH=build/python python3 04_identify_recording.py [recording.csv]"""
import math
import sys

import inshape

path = sys.argv[1] if len(sys.argv) > 1 else "examples/data/sway_recording.csv"
columns = inshape.read_csv(path)  # {"t": times, column name: values}
name = [c for c in columns if c != "t"][0]
# Method auto: a free decay here (damped-sinusoid least squares started from a matrix pencil).
ident = inshape.identify(columns["t"], columns[name], axis=name)
print("%d rows of %s at %.2f Hz, method %s" % (len(columns["t"]), name, ident.sample_rate_hz, ident.method))
for m in ident.modes:
    # A pendulum's length from its frequency: f = sqrt(g / L) / (2 pi).
    length = 9.80665 / (2.0 * 3.141592653589793 * m.frequency_hz) ** 2
    print("mode: f = %.5f Hz [%.5f, %.5f], zeta = %.5f [%.5f, %.5f], a pendulum of %.3f m"
          % (m.frequency_hz, m.frequency_hz_ci[0], m.frequency_hz_ci[1], m.damping, m.damping_ci[0], m.damping_ci[1],
             length))

# The band: the 95 % interval of the mode widened to +-5 % (a real crane's spread, e.g. payloads of
# different height); a Zero Overtravel shaper asked for (xbar+ = 0, seed eq 4).
r = inshape.recommend(identification=ident, uncertainty=0.05, max_overtravel=0.0,
                      candidates=["zv", "zvd", "ei", "zv-zo", "si-zo"])
print("band %.5f..%.5f Hz, damping %.5f..%.5f, V <= %.2f"
      % (r.band_hz[0], r.band_hz[1], r.damping_range[0], r.damping_range[1], r.vtol))
print("%-50s %10s %10s %8s %s" % ("candidate", "worst V", "duration", "xbar+", "ok"))
for c in r.candidates:
    print("%-50s %10.5f %8.3f s %8.4f %s" % (c.spec, c.worst_vibration, c.duration_s, c.normalized_overtravel,
                                             "yes" if c.ok else "no"))
if r.best is None:
    print("no candidate meets the tolerances")
    sys.exit(0)
print("recommended: %s\nimpulses (amplitude @ time):" % r.best.spec, end="")
for a, t in zip(r.best.amplitudes, r.best.times):
    print("  %.4f @ %.3f s" % (a, t), end="")
print()
