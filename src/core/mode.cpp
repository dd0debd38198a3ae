#include "inshape/mode.hpp"

#include <cmath>
#include <numbers>

#include "core/detail/check.hpp"

namespace inshape {

Mode::Mode(double frequency_hz, double damping) : frequency_hz_(frequency_hz), damping_(damping) {
  detail::require_positive(frequency_hz, "frequency_hz", "Hz");
  detail::require_range(frequency_hz, "frequency_hz", kMinFrequencyHz, kMaxFrequencyHz, false, false, "Hz");
  detail::require_range(damping, "damping", 0.0, 1.0, false, true);
}

Mode Mode::from_period(double period_s, double damping) {
  detail::require_positive(period_s, "period_s", "s");
  detail::require_range(period_s, "period_s", 1.0 / kMaxFrequencyHz, 1.0 / kMinFrequencyHz, false, false, "s");
  return Mode(1.0 / period_s, damping);
}

Mode Mode::from_cable_length(double cable_length_m, double damping, double gravity) {
  detail::require_positive(cable_length_m, "cable_length_m", "m");
  detail::require_positive(gravity, "gravity", "m/s^2");
  // Small-angle simple pendulum: w_n = sqrt(g/L).
  const double f = std::sqrt(gravity / cable_length_m) / (2.0 * std::numbers::pi);
  if (!(f >= kMinFrequencyHz && f <= kMaxFrequencyHz))
    detail::invalid("cable_length_m", detail::value_text(cable_length_m),
                    fmt::format("a length giving a frequency in [{:g}, {:g}] Hz", kMinFrequencyHz, kMaxFrequencyHz),
                    fmt::format("{} m with gravity {} m/s^2 gives a frequency of {:g} Hz, outside [{:g}, {:g}] Hz",
                                cable_length_m, gravity, f, kMinFrequencyHz, kMaxFrequencyHz));
  return Mode(f, damping);
}

double Mode::omega() const { return 2.0 * std::numbers::pi * frequency_hz_; }
double Mode::damped_omega() const { return omega() * std::sqrt(1.0 - damping_ * damping_); }
double Mode::period() const { return 1.0 / frequency_hz_; }
double Mode::damped_period() const { return period() / std::sqrt(1.0 - damping_ * damping_); }
double Mode::decay_per_half_period() const {
  return std::exp(-damping_ * std::numbers::pi / std::sqrt(1.0 - damping_ * damping_));
}

}  // namespace inshape
