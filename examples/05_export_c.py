"""05: the Python twin of 05_export_c.cpp. The Python module has no code exporter (the C++ library,
the CLI `inshape export` and the C API do), so this prints what the exported C of that example must
print: the same filter (ZV / ZV-ZO, 5 m, Ts = 10 ms) run by the module's OperatorFilter on the same
joystick trace. The test comparing the two outputs checks the generated C against the library's
filter. Run with PYTHONPATH=build/python."""
import inshape
from joystick import SAMPLE_PERIOD, SAMPLES, joystick

crane = inshape.Mode.from_cable_length(5.0)
accel, decel = inshape.shaper("zv", crane), inshape.design_zv_zo(crane).shaper

# The taps the export (and the C++ filter) hold: the shapers on the 10 ms grid, keeping sum, first
# moment and zero vibration at the mode exactly (Shaper.digitized, "split-keep-mode").
for name, s in (("ZV", accel), ("ZV-ZO", decel)):
    taps = s.digitized(SAMPLE_PERIOD, crane)
    print("%s on the %.0f ms grid, %d taps (amplitude @ sample):" % (name, 1e3 * SAMPLE_PERIOD, len(taps)), end="")
    for a, t in zip(taps.amplitudes, taps.times):
        print("  %.6f @ %.0f" % (a, t / SAMPLE_PERIOD), end="")
    print()

filt = inshape.OperatorFilter(SAMPLE_PERIOD, crane, accel, decel)
print("exported C (crane_x.c), Ts = %.3f s:" % SAMPLE_PERIOD)
print("%5s %7s %8s %10s %10s %10s %6s" % ("k", "t [s]", "command", "velocity", "position", "stop at", "status"))
for k in range(SAMPLES):
    u = joystick(k)
    out = filt.update(u)
    if k % 200 == 0 or k == SAMPLES - 1:
        print("%5d %7.2f %8.4f %10.6f %10.6f %10.6f %6d"
              % (k, k * SAMPLE_PERIOD, u, out.velocity, out.position, out.predicted_stop, out.status))
