// inshape/mode.hpp - a vibration mode: natural frequency and damping ratio.
#pragma once

#include "inshape/export.hpp"

namespace inshape {

// Standard gravity [m/s^2] (CGPM 1901), the default for the pendulum form.
inline constexpr double kStandardGravity = 9.80665;

// The frequencies a Mode accepts [Hz]: a period from 1e-12 s to about 31700 years. Beyond them
// the arithmetic breaks before physics does (5e-324 Hz has an infinite period, 1e308 Hz an
// infinite w_n, and a 40-impulse shaper's times overflow near 1e-307 Hz), and any such value is a
// units slip rather than a machine's mode; inside them every family's times, w_n and w_n*t stay
// finite and normal.
inline constexpr double kMinFrequencyHz = 1e-12;
inline constexpr double kMaxFrequencyHz = 1e12;

// One lightly damped second-order mode, w_n = 2*pi*frequency_hz, 0 <= damping < 1.
// Conventions (docs/theory.md, Published shaper formulas): tau = 2*pi/w_n is the undamped period, the one the
// seed paper normalizes overtravel by (eq 2); Td = tau/sqrt(1 - zeta^2) the damped period.
class INSHAPE_API Mode {
 public:
  // Throws std::invalid_argument unless frequency_hz is finite and > 0 and in
  // [kMinFrequencyHz, kMaxFrequencyHz] and 0 <= damping < 1.
  explicit Mode(double frequency_hz, double damping = 0.0);

  static Mode from_frequency(double frequency_hz, double damping = 0.0) {
    return Mode(frequency_hz, damping);
  }
  // Undamped period tau [s].
  static Mode from_period(double period_s, double damping = 0.0);
  // Small-angle pendulum: f = sqrt(g/L) / (2*pi), L the cable length [m] (to the payload's centre).
  static Mode from_cable_length(double cable_length_m, double damping = 0.0,
                                double gravity = kStandardGravity);

  double frequency_hz() const { return frequency_hz_; }
  double damping() const { return damping_; }
  double omega() const;           // w_n [rad/s]
  double damped_omega() const;    // w_d = w_n sqrt(1 - zeta^2) [rad/s]
  double period() const;          // tau = 1/f [s]
  double damped_period() const;   // Td = tau / sqrt(1 - zeta^2) [s]
  // K = exp(-zeta*pi/sqrt(1 - zeta^2)): the decay over half a damped period.
  double decay_per_half_period() const;

  // The same damping at another frequency.
  Mode with_frequency(double frequency_hz) const { return Mode(frequency_hz, damping_); }

 private:
  double frequency_hz_;
  double damping_;
};

}  // namespace inshape
