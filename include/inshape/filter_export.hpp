// inshape/filter_export.hpp - a configured operator filter written out as self-contained code for a
// controller: C99 (NAME.h/NAME.c), IEC 61131-3 Structured Text (+ PLCopen XML), or JSON tables.
//
// One internal description (FilterDescription: the digitized tap tables exactly as the C++
// OperatorFilter holds them, its capacity, ring size and policy parameters) is the single source the
// printers read. The generated code is the algorithm of src/core/filter.cpp, drive limits (clamping)
// included: for a filter that is never retuned (no switch in flight, no pending retune), or, with a
// hoisting range (C only), with retune() and a run-time digitizer. The arithmetic is written in the
// same order, so with IEEE doubles and no FMA contraction it gives the C++ filter's numbers (the
// tests compare them on 1e6 samples to 1e-12).
// docs/deploy.md shows how to use the output.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "inshape/filter.hpp"
#include "inshape/filter_config.hpp"
#include "inshape/mode.hpp"
#include "inshape/shaper.hpp"

namespace inshape {

struct TapTable {
  std::vector<double> amplitude;
  std::vector<std::uint32_t> delay;  // samples
  double moment = 0.0;               // sum amplitude * delay, in tap order (as DigitalShaper)
  double abs_sum = 0.0;              // sum |amplitude| (the clamping prediction's gain bound)
};

// The test bench shipped with every export: a realistic operator trace (accelerate in joystick
// steps, hold with sensor jitter, stop, reverse, jog, rest), given as segments so the generated
// bench can rebuild it, and the C++ filter's outputs at up to 400 checkpoints.
struct BenchSegment {
  double level;
  std::int64_t samples;
  bool jitter;  // + 0.01 when k % 7 == 3, - 0.01 when k % 11 == 5 (k counts from 0 over the trace)
};
// Hoisting benches: before sample `sample`, the bench retunes to `value` (a cable length [m] or a
// frequency [Hz], as the range was given).
struct BenchRetune {
  std::int64_t sample;
  double value;
};
struct TestBench {
  std::vector<BenchSegment> segments;
  std::vector<BenchRetune> retunes;  // hoisting only
  std::vector<std::int64_t> check_sample;
  std::vector<double> velocity, position, predicted_stop;  // at check_sample
  std::int64_t samples = 0;
};
// The command of the bench at sample k of segment `seg` (the rule above).
double bench_command(const BenchSegment& seg, std::int64_t k);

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

struct ExportedFile {
  std::string filename;
  std::string contents;
};
enum class ExportFormat { kC, kStructuredText, kJson };
// The ST test bench: kPortable, PROGRAM NAME_TEST in the portable subset (Done, Failures); kTcUnit,
// FUNCTION_BLOCK FB_NAME_Test EXTENDS TcUnit.FB_TestSuite (TcUnit's TEST / AssertEquals_LREAL /
// TEST_FINISHED; an OOP extension, for TwinCAT with the TcUnit library), the same trace and vectors.
enum class StTestBench { kPortable, kTcUnit };
// kC: NAME.h, NAME.c, NAME_test.c (the bench: exits non-zero on a mismatch beyond 1e-9);
// kStructuredText: NAME.st, NAME.xml (PLCopen TC6 XML), and NAME_test.st (PROGRAM NAME_TEST) or,
// with StTestBench::kTcUnit, FB_NAME_Test.st;
// kJson: NAME.json.
std::vector<ExportedFile> export_filter(const FilterDescription& d, ExportFormat format,
                                        StTestBench st_bench = StTestBench::kPortable);
ExportFormat export_format_from_name(std::string_view name);  // "c", "st", "json"; throws otherwise
StTestBench st_test_bench_from_name(std::string_view name);   // "portable", "tcunit"; throws otherwise


}  // namespace inshape
