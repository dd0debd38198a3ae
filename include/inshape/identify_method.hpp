// inshape/identify_method.hpp - identify(): the method (free decay, spectrum) chosen from the data (inshape::identify).
#pragma once

#include <cstddef>
#include <limits>
#include <string_view>
#include <vector>

#include "inshape/identification.hpp"

namespace inshape {

enum class IdentifyMethod { kAuto, kFreeDecay, kSpectrum };
struct IdentifyOptions {
  IdentifyMethod method = IdentifyMethod::kAuto;
  int modes = 1;
  double band_lo_hz = 0.0, band_hi_hz = 0.0;
  double start_time = std::numeric_limits<double>::quiet_NaN();
  std::size_t segment = 0;
  double input_exponent = std::numeric_limits<double>::quiet_NaN();
};
// kAuto: the spectrum for Klipper accelerometer files and for signals that do not decay (from the
// fit start, RMS of the last quarter >= 0.89 of the first quarter's) unless their envelope follows
// an exponential (a steady free sway), free decay otherwise. The choice is in
// `warnings`.
Identification identify(const std::vector<Trace>& traces, const IdentifyOptions& options = {});

// "free-decay", "spectrum", "auto".
IdentifyMethod parse_identify_method(std::string_view name);

}  // namespace inshape
