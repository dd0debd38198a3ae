"""02: shape an operator's joystick trace sample by sample with the real-time OperatorFilter, as a
crane PLC would (seed Section IV-A): accelerations through ZV, decelerations through ZV-ZO, so a stop
adds no travel beyond the unshaped command's (the ZO shaper's first moment is 0, seed eq 4). Where it
comes to rest still differs from the unshaped command by the lag of the speed-ups (ZV's first
moment, tau/2 per unit of speed, docs/theory.md). The Python twin of 02_shape_joystick.cpp (the same
numbers). Run with PYTHONPATH=build/python."""
import inshape
from joystick import SAMPLE_PERIOD, SAMPLES, joystick

crane = inshape.Mode.from_cable_length(5.0)  # the seed's crane (Section III)
# The balanced change policy is the default.
filt = inshape.OperatorFilter(SAMPLE_PERIOD, crane, inshape.shaper("zv", crane), inshape.design_zv_zo(crane).shaper)
print("ZV / ZV-ZO filter at %.4f Hz, Ts = %.3f s" % (crane.frequency_hz, SAMPLE_PERIOD))

print("%5s %7s %8s %10s %10s %10s %6s" % ("k", "t [s]", "command", "velocity", "position", "stop at", "status"))
unshaped = 0.0  # where the unshaped command would be: the same integral, Ts * u
for k in range(SAMPLES):
    u = joystick(k)
    out = filt.update(u)
    unshaped += SAMPLE_PERIOD * u
    if k % 200 == 0 or k == SAMPLES - 1:
        print("%5d %7.2f %8.4f %10.6f %10.6f %10.6f %6d"
              % (k, k * SAMPLE_PERIOD, u, out.velocity, out.position, out.predicted_stop, out.status))
print("at rest: filter output at %.6f m, unshaped command at %.6f m" % (out.position, unshaped))
