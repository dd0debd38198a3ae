// inshape/digital_shaper.hpp - a shaper on the sample grid, in fixed storage, with its invariants.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "inshape/export.hpp"
#include "inshape/mode.hpp"
#include "inshape/shaper.hpp"

namespace inshape {

// What the real-time filter convolves with: at most kMaxTaps taps (amplitude, delay in samples),
// amplitudes summing to 1 (a shaper that does not would make the output settle at the wrong speed).
// The fields are private so the invariants hold for every object: built by from(), identity() or the
// validating constructor, all of which throw std::invalid_argument (off the real-time path).
class INSHAPE_API DigitalShaper {
 public:
  static constexpr std::size_t kMaxTaps = 64;
  static constexpr double kGainTolerance = 1e-9;  // |sum A - 1| allowed

  DigitalShaper() = default;  // no taps: not usable until assigned (the filter rejects it)
  // Taps with delays in samples; throws unless 1 <= size <= kMaxTaps, sizes agree, amplitudes are
  // finite and sum to 1 within kGainTolerance.
  DigitalShaper(std::span<const double> amplitudes, std::span<const std::uint32_t> delays);
  // Digitizes `shaper` for `mode` (DigitizeMethod::kSplitKeepMode: sum, first moment and vibration
  // vector at the mode are kept). Throws when it needs more than kMaxTaps taps, the sampling is too
  // coarse or the amplitudes do not sum to 1.
  static DigitalShaper from(const Shaper& shaper, double sample_period, const Mode& mode);
  // One tap of 1 at delay 0: an unshaped pipeline (the E-stop deceleration).
  static DigitalShaper identity();

  std::size_t taps() const { return taps_; }
  double amplitude(std::size_t i) const { return amplitude_[i]; }
  std::uint32_t delay(std::size_t i) const { return delay_[i]; }
  std::uint32_t max_delay() const { return max_delay_; }
  double gain() const { return gain_; }            // sum of amplitudes (1 within tolerance)
  double moment() const { return moment_; }        // sum amplitude * delay [samples]
  double abs_sum() const { return abs_sum_; }      // sum |amplitude|: bound on the gain to any change
  double max_partial_sum() const { return max_partial_; }  // largest partial sum in delay order

 private:
  void finish();  // derived quantities and the checks
  std::array<double, kMaxTaps> amplitude_{};
  std::array<std::uint32_t, kMaxTaps> delay_{};
  std::size_t taps_ = 0;
  std::uint32_t max_delay_ = 0;
  double gain_ = 0.0, moment_ = 0.0, abs_sum_ = 0.0, max_partial_ = 0.0;
};

}  // namespace inshape
