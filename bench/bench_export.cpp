// The exported C filter against the C++ OperatorFilter and the C API on the same configuration and
// operator stream (a 5 m crane, ZV / ZV-ZO, balanced policy, Ts = 4 ms): ns per sample
// (`build/bin/inshape_bench_export`; figures in docs/performance.md).
#include <vector>

#include <benchmark/benchmark.h>

#include "inshape/filter_export.hpp"
#include "inshape/spec.hpp"
#include "inshape/filter.hpp"
#include "inshape/inshape.h"

extern "C" {
#include "bench_crane.h"
}

using namespace inshape;

namespace {

const Mode kMode = Mode::from_cable_length(5.0);
constexpr double kTs = 0.004;

std::vector<double> stream() {  // steps, holds with +-1 % jitter, reversals
  std::vector<double> u(4096);
  for (std::size_t k = 0; k < u.size(); ++k)
    u[k] = ((k / 700) % 3 == 0 ? 0.0 : ((k / 700) % 3 == 1 ? 0.35 : -0.2)) + (k % 7 == 3 ? 0.0035 : 0.0);
  return u;
}

FilterConfig config() {
  FilterConfig c;
  c.sample_period = kTs;
  c.mode = kMode;
  c.accel_shaper = parse_shaper("zv", kMode);
  c.decel_shaper = parse_shaper("zv-zo", kMode);
  return c;
}

void BM_ExportCpp(benchmark::State& state) {
  OperatorFilter f(config());
  const auto u = stream();
  FilterOutput o;
  for (auto _ : state)
    for (double v : u) {
      f.update(v, o);
      benchmark::DoNotOptimize(o);
    }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(u.size()));
}

void BM_ExportGeneratedC(benchmark::State& state) {
  static bench_crane_state s;
  bench_crane_init(&s);
  const auto u = stream();
  for (auto _ : state)
    for (double v : u) {
      benchmark::DoNotOptimize(bench_crane_step(&s, v));
      benchmark::DoNotOptimize(bench_crane_predicted_stop(&s));  // the C++ update computes it too
    }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(u.size()));
}

void BM_ExportCApi(benchmark::State& state) {
  const FilterConfig c = config();
  const auto a = c.accel_shaper.amplitudes(), t = c.accel_shaper.times();
  const auto da = c.decel_shaper->amplitudes(), dt = c.decel_shaper->times();
  inshape_filter_config cc;
  inshape_filter_config_init(&cc);
  cc.sample_period = kTs;
  cc.frequency_hz = kMode.frequency_hz();
  cc.accel = {a.data(), t.data(), a.size()};
  cc.decel = {da.data(), dt.data(), da.size()};
  inshape_filter* f = nullptr;
  if (inshape_filter_create(&cc, &f) != INSHAPE_OK) {
    state.SkipWithError(inshape_last_error());
    return;
  }
  const auto u = stream();
  inshape_output o;
  for (auto _ : state)
    for (double v : u) {
      inshape_filter_update(f, v, &o);
      benchmark::DoNotOptimize(o);
    }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(u.size()));
  inshape_filter_destroy(f);
}

BENCHMARK(BM_ExportCpp);
BENCHMARK(BM_ExportGeneratedC);
BENCHMARK(BM_ExportCApi);

}  // namespace
