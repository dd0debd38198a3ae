// inshape/command.hpp - velocity command profiles and their exact shaping (inshape::core). Reading
// operator traces from CSV is I/O, in trace_csv.hpp (inshape::io).
//
// The seed paper's commands are velocity commands (Section I). A VelocityProfile is piecewise
// linear in time (steps are ramps of zero length), held constant after its last point and zero
// before its first. Shaping such a profile with a shaper is exact in continuous time: the result
// is again piecewise linear, with breakpoints at every profile breakpoint plus every impulse time.
#pragma once

#include <span>
#include <string>
#include <vector>

#include "inshape/export.hpp"
#include "inshape/shaper.hpp"

namespace inshape {

struct VelocityPoint {
  double time;      // [s]
  double velocity;  // [m/s] (or any unit per second)
};

class INSHAPE_API VelocityProfile {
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

// Exact continuous-time shaping: sum_i A_i v(t - t_i).
INSHAPE_API VelocityProfile shape(const VelocityProfile& command, const Shaper& shaper);

// Dual shaping in continuous time (seed Section IV-A): every piece of the command where |v| grows
// is shaped by `accel`, every piece where |v| shrinks by `decel`; a segment that crosses zero is
// split at the crossing into both.
INSHAPE_API VelocityProfile shape_dual(const VelocityProfile& command, const Shaper& accel, const Shaper& decel);

// Batch reference for the streaming filter: y[k] = sum_j A_j u[k - d_j] with d_j = t_j / Ts
// (the shaper must be on the sample grid, e.g. from Shaper::digitized), u[k < 0] = 0.
INSHAPE_API std::vector<double> convolve_samples(std::span<const double> command, const Shaper& digitized,
                                     double sample_period);
// Batch dual shaping of samples: the changes u[k] - u[k-1] split as in shape_dual.
INSHAPE_API std::vector<double> convolve_samples_dual(std::span<const double> command, const Shaper& accel_digitized,
                                          const Shaper& decel_digitized, double sample_period);

}  // namespace inshape
