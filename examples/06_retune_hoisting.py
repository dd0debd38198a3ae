"""06: retune the operator filter while the hook hoists: the cable shortens from 8 m to 3 m during
the move, so the swing mode rises from 0.176 to 0.288 Hz, and every 0.5 s the planner hands the
filter shapers for the new length (OperatorFilter.retune). Changes already made finish on their old
timing, so the shaped command never steps. The shapers are closed forms (ZV; the ZV-ZO of our
Table I fit, docs/table1.md), cheap enough to redesign every retune. The Python twin of
06_retune_hoisting.cpp (the same numbers). Run with PYTHONPATH=build/python."""
import inshape
from joystick import SAMPLE_PERIOD, SAMPLES, joystick


def cable_length(k: int) -> float:
    """The hook's cable: 8 m until 3 s, hoisted at 0.5 m/s to 3 m (reached at 13 s)."""
    return min(max(8.0 - 0.5 * (k - 300) * SAMPLE_PERIOD, 3.0), 8.0)


low = inshape.Mode.from_cable_length(cable_length(0))
accel, decel = inshape.shaper("zv", low), inshape.zv_zo_fit(low)
# The rings must hold the longest shaper of the whole range: the slowest mode's, at 8 m.
capacity = max(accel.duration, decel.duration)
filt = inshape.OperatorFilter(SAMPLE_PERIOD, low, accel, decel, max_shaper_duration=capacity)
print("ZV / ZV-ZO (fit) filter, Ts = %.3f s, capacity %.3f s" % (SAMPLE_PERIOD, capacity))

print("%5s %7s %7s %8s %10s %10s %10s %6s"
      % ("k", "t [s]", "L [m]", "command", "velocity", "position", "stop at", "status"))
tuned_length = cable_length(0)
for k in range(SAMPLES):
    length = cable_length(k)
    if k % 50 == 0 and length != tuned_length:
        # Off the real-time path in a controller (a planner thread): design and digitize, then hand over.
        mode = inshape.Mode.from_cable_length(length)
        status = filt.retune(inshape.shaper("zv", mode), inshape.zv_zo_fit(mode), mode)
        print("retune at %.2f s to %.2f m (%.4f Hz): status %d" % (k * SAMPLE_PERIOD, length, mode.frequency_hz, status))
        tuned_length = length
    u = joystick(k)
    out = filt.update(u)
    if k % 200 == 0 or k == SAMPLES - 1:
        print("%5d %7.2f %7.2f %8.4f %10.6f %10.6f %10.6f %6d"
              % (k, k * SAMPLE_PERIOD, length, u, out.velocity, out.position, out.predicted_stop, out.status))
print("at rest at %.6f m" % out.position)
