// inshape/metrics.hpp - the "stop now" scenario and the paper's metrics (seed Figs. 2-4, 7, 9).
//
// The operator commands Vmax, ramped over the ramp time, holds it and says "stop now" at stop_time;
// the acceleration is shaped with `accel`, the deceleration with `decel` (E-stop: unshaped), as in
// filter.hpp but in exact continuous time (command.hpp shape_dual). All distances are measured from
// the trolley's position at the stop-now instant.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "inshape/crane.hpp"
#include "inshape/export.hpp"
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
  // Optional: called from the simulating thread with the fraction of the simulated time done
  // (0 to 1), at most about 100 times a run, e.g. for a progress display. Unset: not called.
  std::function<void(double)> progress;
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

INSHAPE_API Metrics run_scenario(const Scenario& scenario);

// One case of the seed's sweeps: a name for the table and the shapers of the acceleration and
// the deceleration (unset: unshaped). spec.hpp sweep_case() builds one from a shaper spec string.
struct SweepCase {
  std::string name;
  std::optional<Shaper> accel, decel;
};
struct SweepRow {
  double ramp_time;
  std::string shaper;  // the case's name
  Metrics metrics;
};
// Every case at every ramp time, rows ordered by ramp time then case (run on all cores).
// `progress`, when set, is called after each run with (runs done, runs in all), from the worker
// threads one call at a time (a command shows it on a terminal).
INSHAPE_API std::vector<SweepRow> sweep(const Scenario& base, const std::vector<double>& ramp_times,
                                        const std::vector<SweepCase>& cases,
                                        const std::function<void(std::size_t, std::size_t)>& progress = {});

}  // namespace inshape
