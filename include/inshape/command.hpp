// inshape/command.hpp - velocity commands: profiles, operator traces, exact shaping.
//
// The seed paper's commands are velocity commands (Section I). A VelocityProfile is piecewise
// linear in time (steps are ramps of zero length), held constant after its last point and zero
// before its first. Shaping such a profile with a shaper is exact in continuous time: the result
// is again piecewise linear, with breakpoints at every profile breakpoint plus every impulse time.
#pragma once

#include <istream>
#include <span>
#include <string>
#include <vector>

#include "inshape/shaper.hpp"
#include "inshape/trace_csv.hpp"

namespace inshape {

struct VelocityPoint {
  double time;      // [s]
  double velocity;  // [m/s] (or any unit per second)
};

class VelocityProfile {
 public:
  // Times non-decreasing (equal times make a step), all finite; throws std::invalid_argument.
  explicit VelocityProfile(std::vector<VelocityPoint> points);

  // A step to `velocity` at t0.
  static VelocityProfile step(double t0, double velocity);
  // The operator's trapezoid: ramp 0 -> v over ramp_time from t0, hold, and at stop_time ("stop
  // now") ramp back to 0 over ramp_time. ramp_time = 0 gives a pulse.
  static VelocityProfile trapezoid(double t0, double velocity, double ramp_time, double stop_time);
  // The same with the ramp time given by an acceleration limit: ramp_time = |v| / max_accel.
  static VelocityProfile trapezoid_accel(double t0, double velocity, double max_accel, double stop_time);

  const std::vector<VelocityPoint>& points() const { return points_; }
  double start_time() const { return points_.front().time; }
  double end_time() const { return points_.back().time; }
  double final_velocity() const { return points_.back().velocity; }
  // v(t): 0 before the first point, linear between points (right-continuous at steps), held after.
  double velocity(double t) const;
  // x(t) = integral of v from the first point's time (0 before it), exact.
  double position(double t) const;
  // Samples v(t0 + k Ts), k = 0..count-1.
  std::vector<double> sample(double t0, double sample_period, std::size_t count) const;

 private:
  std::vector<VelocityPoint> points_;
};

// Reads a whole operator trace (the format of trace_csv.hpp: header "t,v[,...]", one
// "time,velocity[,...]" row per line, times strictly increasing). Errors name the line number and
// the problem. `source` names the input in messages. For long logs read row by row with
// TraceCsvReader instead.
VelocityProfile read_velocity_csv(std::istream& in, const std::string& source,
                                  DuplicateTimes duplicates = DuplicateTimes::kError);

// Exact continuous-time shaping: sum_i A_i v(t - t_i).
VelocityProfile shape(const VelocityProfile& command, const Shaper& shaper);

// Dual shaping in continuous time (seed Section IV-A): every piece of the command where |v| grows
// is shaped by `accel`, every piece where |v| shrinks by `decel`; a segment that crosses zero is
// split at the crossing into both.
VelocityProfile shape_dual(const VelocityProfile& command, const Shaper& accel, const Shaper& decel);

// Batch reference for the streaming filter: y[k] = sum_j A_j u[k - d_j] with d_j = t_j / Ts
// (the shaper must be on the sample grid, e.g. from Shaper::digitized), u[k < 0] = 0.
std::vector<double> convolve_samples(std::span<const double> command, const Shaper& digitized,
                                     double sample_period);
// Batch dual shaping of samples: the changes u[k] - u[k-1] split as in shape_dual.
std::vector<double> convolve_samples_dual(std::span<const double> command, const Shaper& accel_digitized,
                                          const Shaper& decel_digitized, double sample_period);

}  // namespace inshape
