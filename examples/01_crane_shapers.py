"""01: the shapers of the seed paper for its 5 m industrial bridge crane, with their overtravel
(seed eq 1-2) and insensitivity. The Python twin of 01_crane_shapers.cpp: the same numbers on
stdout (the solve times, which vary, go to stderr). Run with PYTHONPATH=build/python."""
import sys

import inshape

cable_length, v_max = 5.0, 0.35  # the paper's crane (Section III)
crane = inshape.Mode.from_cable_length(cable_length)
print("Bridge crane, cable %.1f m: f = %.4f Hz, period tau = %.3f s, Vmax = %.2f m/s\n"
      % (cable_length, crane.frequency_hz, crane.period, v_max))

# ZV-ZO from the certified numerical designer (seed eq 6 is its undamped solution).
zv_zo = inshape.design_zv_zo(crane)
si_zo = inshape.design_si_zo(crane, 0.06)
shapers = [("ZV", inshape.shaper("zv", crane)), ("ZVD", inshape.shaper("zvd", crane)),
           ("EI", inshape.shaper("ei", crane)), ("ZV-ZO", zv_zo.shaper), ("SI-ZO I=0.06", si_zo.shaper)]

print("%-13s %4s %10s %8s %10s %12s %8s" % ("shaper", "n", "duration", "xbar+", "x+ [m]", "V at mode", "I(5%)"))
for name, s in shapers:
    r = inshape.report(s, crane)
    print("%-13s %4d %8.3f s %8.4f %10.4f %12.2e %8.4f" % (name, len(s), r.duration_s, r.normalized_overtravel,
                                                         s.overtravel(v_max), r.residual_vibration_at_design,
                                                         r.insensitivity_5pct.width))
print()
print("ZV-ZO solved in %.1f ms (%d SLSQP starts), SI-ZO in %.1f ms (%d starts)."
      % (1e3 * zv_zo.solve_time_s, zv_zo.starts_run, 1e3 * si_zo.solve_time_s, si_zo.starts_run), file=sys.stderr)
print("x+ is the distance the crane travels beyond an unshaped stop from Vmax (seed eq 1).")
for name, s in shapers:
    print("\n%s impulses (amplitude @ time):" % name, end="")
    for a, t in zip(s.amplitudes, s.times):
        print("  %.4f @ %.3f s" % (a, t), end="")
print()
