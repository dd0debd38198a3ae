// inshape/shaper.hpp - an input shaper: a sequence of impulses (amplitude, time).
//
// Shaping a command means convolving it with the impulses. Overtravel definitions follow the seed
// paper (Vaughan & Singhose, "Input shapers for reducing overshoot in human-operated flexible
// systems"): eq 1 (absolute) and eq 2 (normalized by the design period).
#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include "inshape/export.hpp"

namespace inshape {

class Mode;

struct Impulse {
  double amplitude;
  double time;  // [s]
  friend bool operator==(const Impulse&, const Impulse&) = default;
};

// How impulse times between samples are mapped onto a sample grid t = k*Ts.
enum class DigitizeMethod {
  // Move each impulse to the nearest sample. Keeps sum A_i; shifts the first moment and residual
  // vibration by up to Ts/2 per impulse. Only for comparison.
  kNearest,
  // Split A at t = (k + f)Ts into A(1 - f) at k*Ts and A*f at (k + 1)Ts. Keeps sum A_i and the first
  // moment sum A_i t_i exactly (so a Zero Overtravel shaper stays ZO), but not the vibration vector:
  // the residual vibration at the mode grows as O((w Ts)^2).
  kSplit,
  // kSplit, then the minimum-norm correction of the amplitudes on the occupied samples that makes
  // sum A_i, sum A_i t_i and the vibration vector at the design mode exact again (4 linear
  // equations, solved by complete orthogonal decomposition). The default. Needs a sample period of
  // at most a quarter of the damped period. A positive shaper (all A_i >= 0) whose correction
  // would make an amplitude negative (the correction is ill-conditioned on 3 adjacent taps: the 5 m
  // ZV at 10 ms got a -0.054 tap, its step response overshooting by 5.4 %) keeps the kSplit result
  // instead: positive and ZO-exact, with the residual vibration of kSplit (O((w Ts)^2)).
  kSplitKeepMode,
};

class INSHAPE_API Shaper {
 public:
  // Validates: non-empty; every amplitude and time finite; times non-decreasing; t_1 = 0; times >= 0;
  // sum of amplitudes not zero. Throws std::invalid_argument naming the offending impulse otherwise.
  explicit Shaper(std::vector<Impulse> impulses);
  Shaper(std::span<const double> amplitudes, std::span<const double> times);

  std::size_t size() const { return impulses_.size(); }
  const std::vector<Impulse>& impulses() const { return impulses_; }
  const Impulse& operator[](std::size_t i) const { return impulses_[i]; }
  std::vector<double> amplitudes() const;
  std::vector<double> times() const;

  double duration() const { return impulses_.back().time; }  // t_n [s]
  double sum() const;                                         // sum A_i
  double first_moment() const;                                // sum A_i t_i [s]
  // Seed eq 2: xbar+ = (1/tau) sum_{i>=2} A_i t_i, with tau the period the shaper was designed for.
  double normalized_overtravel(double design_period) const;
  // Seed eq 1: x+ = V_stop sum_{i>=2} A_i t_i, the travel beyond the unshaped command after a stop
  // from velocity v_stop [m].
  double overtravel(double v_stop) const;
  // Largest and smallest partial sum sum_{i<=k} A_i: a step command shaped by this shaper overshoots
  // the unshaped level by max_partial_sum() (> 1 for negative-impulse shapers).
  double max_partial_sum() const;
  double min_partial_sum() const;

  // Amplitudes divided by their sum (a unit-gain shaper).
  Shaper normalized() const;
  // Convolution: the impulses of both shapers pairwise multiplied and added in time (multi-mode
  // shapers). Impulses that land at the same time are merged (tolerance 1e-12 s).
  Shaper convolve(const Shaper& other) const;
  // Impulses closer than `tolerance` seconds to the previous one are merged into one whose amplitude
  // is their sum and whose time keeps their first moment (the cluster containing t = 0 stays at 0).
  // Impulses whose amplitude cancels to below 1e-14 are dropped.
  Shaper merged(double tolerance) const;
  // Times multiplied by `factor` > 0 (same shape, a mode factor-times slower).
  Shaper time_scaled(double factor) const;
  // A shaper designed for `from` retuned to frequency `to_hz` (times scale by from/to; exact for
  // every family whose times are proportional to the period at fixed damping).
  Shaper retuned(double from_hz, double to_hz) const;
  // Impulses on the grid t = k*Ts (see DigitizeMethod). `mode` is the design mode, used by
  // kSplitKeepMode. Throws std::invalid_argument unless Ts is finite and > 0.
  Shaper digitized(double sample_period, const Mode& mode,
                   DigitizeMethod method = DigitizeMethod::kSplitKeepMode) const;

  friend bool operator==(const Shaper&, const Shaper&) = default;

 private:
  std::vector<Impulse> impulses_;
};

}  // namespace inshape
