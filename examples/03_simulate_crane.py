"""03: simulate the seed's bridge crane (5 m cable, Vmax 0.35 m/s, Section III) through the "stop
now" maneuver of its Figs. 3, 7 and 9: ramp to Vmax, hold, stop, with the acceleration and
deceleration shaped. Linear (exact) and nonlinear (full pendulum) models. The Python twin of
03_simulate_crane.cpp (the same numbers). Run with PYTHONPATH=build/python."""
import inshape

crane = inshape.CraneParameters()  # 5 m, Vmax 0.35 m/s, undamped
mode = inshape.pendulum_mode(crane)
zv, zv_zo = inshape.shaper("zv", mode), inshape.design_zv_zo(mode).shaper
# E-stop: the acceleration shaped, the stop unshaped. ZV / ZV-ZO: the seed's proposal (Section IV-A).
cases = [("unshaped", None, None), ("ZV", zv, zv), ("E-stop", zv, None), ("ZV / ZV-ZO", zv, zv_zo)]
print("Stop now from %.2f m/s, ramp 0.5 s, cable %.1f m (f = %.4f Hz)"
      % (crane.max_velocity, crane.cable_length, mode.frequency_hz))
print("%-10s %-9s %11s %11s %11s %11s %9s"
      % ("shaper", "model", "overtravel", "max trolley", "max payload", "residual", "max angle"))
for model in ("linear", "nonlinear"):
    for name, accel, decel in cases:
        m = inshape.run_scenario(crane, 0.5, accel, decel, model=model)  # stop-now at 30 s, 50 s after it simulated
        print("%-10s %-9s %9.4f m %9.4f m %9.4f m %9.5f m %7.3f deg"
              % (name, model, m.trolley_overtravel_final, m.trolley_overtravel_max, m.payload_overshoot_max,
                 m.residual_amplitude, m.max_swing_angle * 180.0 / 3.141592653589793))

# The same maneuver by hand: the command shaped in continuous time (seed Section IV-A) and the
# nonlinear crane simulated under it, sampled every 2.5 s.
command = inshape.VelocityProfile.trapezoid(0.0, crane.max_velocity, 0.5, 10.0)
shaped = inshape.shape_dual(command, zv, zv_zo)
run = inshape.simulate(crane, shaped, model="nonlinear", end_time=25.0, output_period=0.01)
print("\nZV / ZV-ZO, nonlinear, %d samples:\n%7s %9s %10s %10s %10s" % (len(run), "t [s]", "v [m/s]", "trolley",
                                                                          "payload", "angle"))
for i in range(0, len(run), 250):
    print("%7.2f %9.4f %8.4f m %8.4f m %6.3f deg"
          % (run.t[i], run.v[i], run.trolley_x[i], run.payload_x[i], run.angle[i] * 180.0 / 3.141592653589793))
