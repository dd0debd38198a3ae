// inshape/export_description.hpp - FilterDescription: a configured operator filter as the exporters print it, the one source of every format (inshape::export).
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "inshape/filter.hpp"
#include "inshape/filter_config.hpp"
#include "inshape/mode.hpp"
#include "inshape/shaper.hpp"
#include "inshape/export_bench.hpp"
#include "inshape/export_hoisting.hpp"

namespace inshape {

struct TapTable {
  std::vector<double> amplitude;
  std::vector<std::uint32_t> delay;  // samples
  double moment = 0.0;               // sum amplitude * delay, in tap order (as DigitalShaper)
  double abs_sum = 0.0;              // sum |amplitude| (the clamping prediction's gain bound)
};

struct FilterDescription {
  std::string name;          // C identifier / ST POU name
  double sample_period = 0;  // Ts [s]
  double frequency_hz = 0, damping = 0;
  bool dual = false, estop = false;
  ChangePolicy policy = ChangePolicy::kBalanced;
  std::int64_t jitter_window = 0;  // samples (already limited to the capacity)
  double dip_return_fraction = 0;
  double max_command = 0;
  std::size_t capacity = 0;   // samples (the longest delay)
  std::size_t ring_size = 0;  // a power of two >= capacity + 2 (src/core/step/sizes.hpp)
  std::size_t block = 1;      // samples per block of the guard's ring
  TapTable accel, decel;      // decel: the identity tap for E-stop, empty in single mode
  std::string accel_label, decel_label;  // how the shapers were named (comments only)
  TestBench bench;                       // computed by the C++ OperatorFilter
  // Hoisting: set when the export retunes at run time.
  bool hoisting = false;
  HoistRange hoist;
  Shaper accel_shaper = Shaper({{1.0, 0.0}});  // the continuous shapers at frequency_hz
  std::optional<Shaper> decel_shaper;          // unset in single and E-stop mode
  // Drive limits (clamping), as the C++ filter's DriveLimits.
  DriveLimits limits;
  double clamp_gain = 1.0;  // max(sum |A| accel, sum |A| decel) as the C++ filter bounds a release
  bool guard = false;        // the maneuver invariant (FilterConfig::guard, balanced dual only)
  double guard_reserve = 0;  // FilterConfig::guard_reserve
  OperatorFilter::Prepared shapers;  // the digitized shapers the filter starts with
  // Hoisting: the grid of values (of the range's kind, increasing) the export retunes to, nearest in
  // ratio, and the shapers prepared for each (hoist_tables[i] for hoist_grid[i]).
  std::vector<double> hoist_grid;
  std::vector<OperatorFilter::Prepared> hoist_tables;
  // PLCopen XML: the ST body as CODESYS writes it (<xhtml xmlns=...>) instead of the
  // <xhtml:p><![CDATA[...]]> form every importer (Beremiz, OpenPLC Editor, CODESYS) reads.
  bool plcopen_codesys = false;
  // C: the step's isf_real as float (`export --precision float`, issue 22: a single-precision FPU
  // such as the Cortex-M4F's); positions, prefix sums, levels and the predicted stop stay double.
  bool single_precision = false;
};

// Validates the configuration as OperatorFilter does (throws std::invalid_argument) and describes
// it; drive limits are carried (FilterDescription::limits). Throws also for a retune capacity
// (max_shaper_duration_s: a hoisting range sets it). `name` must be a C and ST identifier (letters, digits,
// '_', not starting with a digit, at most 40 characters).
FilterDescription describe_filter(const FilterConfig& config, std::string_view name,
                                  std::string_view accel_label = "", std::string_view decel_label = "");
// The same with run-time retuning over `range` (config as given to describe_filter, without
// max_shaper_duration_s: hoisting_config() sets it).
FilterDescription describe_hoisting_filter(const FilterConfig& config, const HoistRange& range, std::string_view name,
                                           std::string_view accel_label = "", std::string_view decel_label = "");

}  // namespace inshape
