// inshape/metrics.hpp - the "stop now" scenario and the paper's metrics (seed Figs. 2-4, 7, 9).
//
// The operator commands Vmax, ramped over the ramp time, holds it and says "stop now" at stop_time;
// the acceleration is shaped with `accel`, the deceleration with `decel` (E-stop: unshaped), as in
// filter.hpp but in exact continuous time (command.hpp shape_dual). All distances are measured from
// the trolley's position at the stop-now instant.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "inshape/crane.hpp"
#include "inshape/shaper.hpp"

namespace inshape {

struct Scenario {
  CraneParameters crane;
  CraneModel model = CraneModel::kLinear;
  double ramp_time = 0.5;     // [s]
  double stop_time = 30.0;    // the stop-now instant [s]
  std::optional<Shaper> accel;  // unset: unshaped acceleration
  std::optional<Shaper> decel;  // unset: unshaped deceleration
  double settle_time = 50.0;  // simulated after the stop-now instant [s]
  double output_period = 0.001;
  bool keep_trajectory = false;
  std::optional<VelocityProfile> cable_length_profile;  // kNonlinear hoisting
};

struct Metrics {
  double trolley_overtravel_final;  // trolley at the end - trolley at stop-now
  double trolley_overtravel_max;    // largest trolley excursion beyond stop-now
  double payload_overshoot_max;     // largest payload excursion beyond the stop-now position
  double payload_offset_final;      // payload at the end of the simulation - trolley at stop-now
  double residual_amplitude;        // largest payload sway (relative to the trolley) after the command ends
  double max_swing_angle;           // largest |cable angle| [rad]
  double command_end_time;          // when the shaped command reaches zero for good [s]
  std::vector<Sample> trajectory;   // when keep_trajectory
};

Metrics run_scenario(const Scenario& scenario);

// One named case of the seed's sweeps: "unshaped", "estop" (accel shaped with `accel_family`,
// decel unshaped), or a shaper applied as in the paper: standard shapers (zv, ei, ...) on both
// acceleration and deceleration, ZO designs (zv-zo, si-zo) on the deceleration with ZV on the
// acceleration.
struct SweepRow {
  double ramp_time;
  std::string shaper;
  Metrics metrics;
};
// shaper names: unshaped, estop, any family name, zv-zo, si-zo (I(5%) = 0.06). Throws
// std::invalid_argument for an unknown name.
std::vector<SweepRow> sweep(const Scenario& base, const std::vector<double>& ramp_times,
                            const std::vector<std::string>& shapers);
// The shapers a sweep case name stands for, at `mode`.
std::pair<std::optional<Shaper>, std::optional<Shaper>> sweep_case(const std::string& name, const Mode& mode);

}  // namespace inshape
