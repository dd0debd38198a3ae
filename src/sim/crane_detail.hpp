// Internal: a piecewise-linear command as events for the exact integrators.
#pragma once

#include <functional>

#include <cmath>
#include <vector>

#include "inshape/crane.hpp"

#include "inshape/command.hpp"

namespace inshape::crane_detail {

struct Event {
  double time;
  double jump;      // velocity step at this time (right - left)
  double velocity;  // value just after
  double slope;     // acceleration until the next event
};

std::vector<Event> events_of(const VelocityProfile& command);

// What run_scenario needs of a simulation, gathered inside the integration loop (no per-sample
// callback or angle evaluation on the linear models' fast path).
struct Extremes {
  double after_stop_trolley_max = -INFINITY;   // max trolley x over t >= stop_time
  double after_stop_payload_max = -INFINITY;   // max payload x over t >= stop_time
  double residual_max = 0.0;                    // max |payload - trolley| over t >= command_end
  double sin_angle_max = 0.0;                   // max |sin(angle)|
  double last_trolley = 0.0, last_payload = 0.0;
};
// Throws when (end_time - start) / output_period exceeds kMaxStoredSamples (stored) or
// kMaxOutputSamples (streamed), naming both options and what would fit (crane.hpp).
void check_output_samples(const VelocityProfile& command, const SimulationOptions& options, bool stored);

Extremes scan(const CraneParameters& crane, CraneModel model, const VelocityProfile& command,
              const SimulationOptions& options, double stop_time, double command_end,
              std::vector<Sample>* trajectory, const std::function<void(double)>& progress = {});

}  // namespace inshape::crane_detail
