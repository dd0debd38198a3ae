// Benchmarks of the closed-form families and the analysis (make bench).
#include <benchmark/benchmark.h>

#include "inshape/analysis.hpp"
#include "inshape/families.hpp"

using namespace inshape;

static void BM_ZvdClosedForm(benchmark::State& state) {
  const Mode m(0.22, 0.05);
  for (auto _ : state) benchmark::DoNotOptimize(zvd(m));
}
BENCHMARK(BM_ZvdClosedForm);

static void BM_EiDampedNewton(benchmark::State& state) {
  const Mode m(0.22, 0.1);
  for (auto _ : state) benchmark::DoNotOptimize(ei(m));
}
BENCHMARK(BM_EiDampedNewton);

static void BM_ResidualVibration(benchmark::State& state) {
  const Mode m(0.22, 0.05);
  const Shaper s = ei(m);
  for (auto _ : state) benchmark::DoNotOptimize(residual_vibration(s, m));
}
BENCHMARK(BM_ResidualVibration);

static void BM_Insensitivity(benchmark::State& state) {
  const Mode m(0.22, 0.05);
  const Shaper s = ei(m);
  for (auto _ : state) benchmark::DoNotOptimize(insensitivity(s, m));
}
BENCHMARK(BM_Insensitivity);
