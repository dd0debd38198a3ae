// inshape/export_hoisting.hpp - hoisting exports: a range of cable lengths or frequencies the exported filter retunes over (inshape::export).
#pragma once

#include <cstddef>
#include <vector>

#include "inshape/filter.hpp"
#include "inshape/filter_config.hpp"
#include "inshape/mode.hpp"
#include "inshape/shaper.hpp"

namespace inshape {

// Hoisting (--cable-length-range / --frequency-range): the exported filter is sized for the slowest
// mode of the range and re-digitizes its shapers at run time. The shapers designed at the export's
// mode (frequency f0) are kept as continuous impulses; for a new frequency f their times are scaled by
// f0 / f (Shaper::retuned) and digitized for Mode(f, damping) with DigitizeMethod::kSplitKeepMode,
// exactly what OperatorFilter::prepare + retune get from hoisting_prepare() below.
struct HoistRange {
  bool by_cable_length = false;  // the range (and the run-time input) is a cable length [m]
  double min = 0, max = 0;       // [m] or [Hz], as given
  double gravity = kStandardGravity;
  // The export's own value of the range's kind (the ST block's input starts there, so a block
  // never fed a new value never retunes); 0: derived from the mode (L = g / (2 pi f)^2).
  double initial = 0;
  double frequency_min() const;  // [Hz] of the range
  double frequency_max() const;
  double frequency_of(double value) const;  // a value of the range's kind -> [Hz]
};

// The hoisting export's grid: values of the range's kind from min to max, neighbours in a ratio of at
// most kHoistGridRatio in frequency (a retune is then off by at most half of that, ~0.5 %). A retune
// copies the nearest point's precomputed shapers: a bounded, cycle-sized cost on a controller.
inline constexpr double kHoistGridRatio = 1.01;
std::vector<double> hoist_grid(const HoistRange& range);
// The grid point a retune to `value` (of the range's kind) takes: the nearest in ratio, as the
// exported NAME_set_* find it (a binary search over the geometric midpoints of neighbours).
std::size_t hoist_grid_index(const std::vector<double>& grid, double value);

// The configuration the C++ OperatorFilter needs to behave as the hoisting export: config with
// max_shaper_duration_s set to the longest shaper at the range's lowest frequency (throws unless
// config.mode lies in the range).
FilterConfig hoisting_config(const FilterConfig& config, const HoistRange& range);
// What the exported NAME_set_frequency(f) hands the filter: config's shapers retuned from its mode's
// frequency to f and digitized (OperatorFilter::prepare). Throws as prepare() does.
OperatorFilter::Prepared hoisting_prepare(const OperatorFilter& filter, const FilterConfig& config, double frequency_hz);

}  // namespace inshape
