// Benchmarks of the numerical designer and the Table I fast path (make bench).
#include <optional>

#include <benchmark/benchmark.h>

#include "inshape/design.hpp"

using namespace inshape;

// The benchmark argument as an impulse count: Arg(0) stands for automatic (std::nullopt).
static std::optional<int> count(const benchmark::State& state) {
  return state.range(0) > 0 ? std::optional<int>(static_cast<int>(state.range(0))) : std::nullopt;
}

static void BM_DesignZvZo(benchmark::State& state) {
  const Mode m(0.2229, 0.0);
  for (auto _ : state) benchmark::DoNotOptimize(design_zv_zo(m));
}
BENCHMARK(BM_DesignZvZo)->Unit(benchmark::kMillisecond);

static void BM_ZvZoFit(benchmark::State& state) {
  const Mode m(0.2229, 0.1);
  for (auto _ : state) benchmark::DoNotOptimize(zv_zo(m));
}
BENCHMARK(BM_ZvZoFit);

static void BM_DesignSiZo006(benchmark::State& state) {
  const Mode m(0.2229, 0.0);
  for (auto _ : state) benchmark::DoNotOptimize(design_si_zo(m, 0.06, 0.05, count(state)));
}
BENCHMARK(BM_DesignSiZo006)->Arg(5)->Arg(0)->Unit(benchmark::kMillisecond);

static void BM_DesignSiZo040(benchmark::State& state) {
  const Mode m(0.2229, 0.0);
  for (auto _ : state) benchmark::DoNotOptimize(design_si_zo(m, 0.40, 0.05, count(state)));
}
BENCHMARK(BM_DesignSiZo040)->Arg(6)->Arg(7)->Arg(0)->Unit(benchmark::kMillisecond);

static void BM_DesignTwoModeSi(benchmark::State& state) {
  DesignSpec spec;
  spec.constraints = {VibrationConstraint::specified_insensitivity(Mode(0.2229, 0.0), 0.2),
                      VibrationConstraint::specified_insensitivity(Mode(0.7, 0.02), 0.2)};
  for (auto _ : state) benchmark::DoNotOptimize(design(spec));
}
BENCHMARK(BM_DesignTwoModeSi)->Unit(benchmark::kMillisecond);

// The same designs through the full multi-start (DesignSpec::solution_maps = false), for comparison
// with the map path above (docs/performance.md).
static DesignSpec multistart_spec(const VibrationConstraint& c, OvertravelConstraint o, AmplitudeClass a,
                                  std::optional<int> n) {
  DesignSpec spec;
  spec.constraints = {c};
  spec.overtravel = o;
  spec.amplitudes = a;
  spec.impulses = n;
  spec.solution_maps = false;
  return spec;
}

static void BM_DesignZvZoMultistart(benchmark::State& state) {
  const DesignSpec spec = multistart_spec(VibrationConstraint::zero_vibration(Mode(0.2229, 0.0)),
                                          OvertravelConstraint::kZero, AmplitudeClass::kBounded, 3);
  for (auto _ : state) benchmark::DoNotOptimize(design(spec));
}
BENCHMARK(BM_DesignZvZoMultistart)->Unit(benchmark::kMillisecond);

static void BM_DesignSiZo040Multistart(benchmark::State& state) {
  const DesignSpec spec =
      multistart_spec(VibrationConstraint::specified_insensitivity(Mode(0.2229, 0.0), 0.40),
                      OvertravelConstraint::kZero, AmplitudeClass::kBounded, count(state));
  for (auto _ : state) benchmark::DoNotOptimize(design(spec));
}
BENCHMARK(BM_DesignSiZo040Multistart)->Arg(6)->Arg(0)->Unit(benchmark::kMillisecond);
