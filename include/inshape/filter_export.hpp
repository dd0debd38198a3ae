// inshape/filter_export.hpp - a configured operator filter written out as self-contained code for a
// controller: C99 (NAME.h/NAME.c), IEC 61131-3 Structured Text (+ PLCopen XML), or JSON tables.
//
// One internal description (FilterDescription: the digitized tap tables exactly as the C++
// OperatorFilter holds them, its capacity, ring size and policy parameters) is the single source the
// printers read. The generated code is the algorithm of src/filter.cpp for a filter that is never
// retuned (no switch in flight, no pending retune) and has no drive limits (clamping belongs to the
// drive); the arithmetic is written in the same order, so with IEEE doubles and no FMA contraction
// it gives the C++ filter's numbers (the tests compare them on 1e6 samples to 1e-12).
// docs/deploy.md shows how to use the output.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "inshape/filter_config.hpp"
#include "inshape/mode.hpp"
#include "inshape/shaper.hpp"

namespace inshape {

struct TapTable {
  std::vector<double> amplitude;
  std::vector<std::uint32_t> delay;  // samples
  double moment = 0.0;               // sum amplitude * delay, in tap order (as DigitalShaper)
};

// The test bench shipped with every export: a realistic operator trace (accelerate in joystick
// steps, hold with sensor jitter, stop, reverse, jog, rest), given as segments so the generated
// bench can rebuild it, and the C++ filter's outputs at up to 400 checkpoints.
struct BenchSegment {
  double level;
  std::int64_t samples;
  bool jitter;  // + 0.01 when k % 7 == 3, - 0.01 when k % 11 == 5 (k counts from 0 over the trace)
};
struct TestBench {
  std::vector<BenchSegment> segments;
  std::vector<std::int64_t> check_sample;
  std::vector<double> velocity, position, predicted_stop;  // at check_sample
  std::int64_t samples = 0;
};
// The command of the bench at sample k of segment `seg` (the rule above).
double bench_command(const BenchSegment& seg, std::int64_t k);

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
  std::size_t ring_size = 0;  // a power of two >= capacity + 2
  TapTable accel, decel;      // decel: the identity tap for E-stop, empty in single mode
  std::string accel_label, decel_label;  // how the shapers were named (comments only)
  TestBench bench;                       // computed by the C++ OperatorFilter
};

// Validates the configuration as OperatorFilter does (throws std::invalid_argument) and describes
// it. Throws also when the configuration uses what the export does not carry: drive limits,
// a retune capacity (max_shaper_duration_s). `name` must be a C and ST identifier (letters, digits,
// '_', not starting with a digit, at most 40 characters).
FilterDescription describe_filter(const FilterConfig& config, std::string_view name,
                                  std::string_view accel_label = "", std::string_view decel_label = "");

struct ExportedFile {
  std::string filename;
  std::string contents;
};
enum class ExportFormat { kC, kStructuredText, kJson };
// kC: NAME.h, NAME.c, NAME_test.c (the bench: exits non-zero on a mismatch beyond 1e-9);
// kStructuredText: NAME.st, NAME.xml (PLCopen TC6 XML), NAME_test.st (PROGRAM NAME_TEST, the bench);
// kJson: NAME.json.
std::vector<ExportedFile> export_filter(const FilterDescription& d, ExportFormat format);
ExportFormat export_format_from_name(std::string_view name);  // "c", "st", "json"; throws otherwise

// SHIM (issue 14): a shaper from a name (zv, zvd, ei, ..., zv-zo, si-zo, none) until the shaper spec
// strings (spec.hpp parse_shaper) are merged; src/export/shaper_names.cpp. Throws
// std::invalid_argument for an unknown name.
Shaper shaper_from_name(std::string_view name, const Mode& mode);

}  // namespace inshape
