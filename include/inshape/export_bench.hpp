// inshape/export_bench.hpp - the test bench shipped with every export: an operator trace and the C++ filter's outputs (inshape::export).
#pragma once

#include <cstdint>
#include <vector>

namespace inshape {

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

}  // namespace inshape
