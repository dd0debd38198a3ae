// 03: simulate the seed's bridge crane (5 m cable, Vmax 0.35 m/s, Section III) through the "stop now"
// maneuver of its Figs. 3, 7 and 9: ramp to Vmax, hold, stop, with the acceleration and deceleration
// shaped. Linear (exact) and nonlinear (full pendulum) models. 03_simulate_crane.py is its Python
// twin (the same numbers).
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include <inshape/crane.hpp>
#include <inshape/families.hpp>
#include <inshape/metrics.hpp>
#include <inshape/named_designs.hpp>

int main() {
  using namespace inshape;
  const CraneParameters crane;  // 5 m, Vmax 0.35 m/s, undamped
  const Mode mode = pendulum_mode(crane);
  const Shaper zv_shaper = zv(mode), zv_zo_shaper = design_zv_zo(mode).shaper;
  struct Case {
    const char* name;
    std::optional<Shaper> accel, decel;
  };
  // E-stop: the acceleration shaped, the stop unshaped. ZV / ZV-ZO: the seed's proposal (Section IV-A).
  const std::vector<Case> cases{{"unshaped", std::nullopt, std::nullopt},
                                {"ZV", zv_shaper, zv_shaper},
                                {"E-stop", zv_shaper, std::nullopt},
                                {"ZV / ZV-ZO", zv_shaper, zv_zo_shaper}};
  std::printf("Stop now from %.2f m/s, ramp 0.5 s, cable %.1f m (f = %.4f Hz)\n", crane.max_velocity,
              crane.cable_length, mode.frequency_hz());
  std::printf("%-10s %-9s %11s %11s %11s %11s %9s\n", "shaper", "model", "overtravel", "max trolley",
              "max payload", "residual", "max angle");
  for (const char* model : {"linear", "nonlinear"}) {
    for (const Case& c : cases) {
      Scenario s;
      s.crane = crane;
      s.model = std::string(model) == "linear" ? CraneModel::kLinear : CraneModel::kNonlinear;
      s.ramp_time = 0.5;
      s.accel = c.accel;
      s.decel = c.decel;
      const Metrics m = run_scenario(s);  // stop-now at 30 s, 50 s after it simulated
      std::printf("%-10s %-9s %9.4f m %9.4f m %9.4f m %9.5f m %7.3f deg\n", c.name, model,
                  m.trolley_overtravel_final, m.trolley_overtravel_max, m.payload_overshoot_max,
                  m.residual_amplitude, m.max_swing_angle * 180.0 / 3.141592653589793);
    }
  }

  // The same maneuver by hand: the command shaped in continuous time (seed Section IV-A) and the
  // nonlinear crane simulated under it, sampled every 2.5 s.
  const VelocityProfile command = VelocityProfile::trapezoid(0.0, crane.max_velocity, 0.5, 10.0);
  const VelocityProfile shaped = shape_dual(command, zv_shaper, zv_zo_shaper);
  SimulationOptions options;
  options.end_time = 25.0;
  options.output_period = 0.01;
  const std::vector<Sample> run = simulate(crane, CraneModel::kNonlinear, shaped, options);
  std::printf("\nZV / ZV-ZO, nonlinear, %zu samples:\n%7s %9s %10s %10s %10s\n", run.size(), "t [s]", "v [m/s]",
              "trolley", "payload", "angle");
  for (std::size_t i = 0; i < run.size(); i += 250)
    std::printf("%7.2f %9.4f %8.4f m %8.4f m %6.3f deg\n", run[i].t, run[i].commanded_velocity, run[i].trolley_x,
                run[i].payload_x, run[i].angle * 180.0 / 3.141592653589793);
}
