// The real-time filter: ns per sample against the number of impulses, single and dual mode, with
// memcpy of the same stream as the physical floor (make bench; figures in docs/performance.md).
#include <algorithm>
#include <chrono>
#include <cstring>
#include <vector>

#include <benchmark/benchmark.h>

#include "inshape/filter.hpp"

using namespace inshape;

namespace {

constexpr std::size_t kBlock = 4096;
constexpr double kTs = 0.001;

// n impulses of equal amplitude on the sample grid (exactly n taps after digitizing), 50 ms apart.
Shaper grid_shaper(int n) {
  std::vector<Impulse> p;
  for (int i = 0; i < n; ++i) p.push_back({1.0 / n, i * 50 * kTs});
  return Shaper(p);
}

std::vector<double> stream() {
  std::vector<double> u(kBlock);
  for (std::size_t k = 0; k < kBlock; ++k) u[k] = (k / 512) % 2 ? 0.35 : -0.2 + 1e-4 * static_cast<double>(k % 512);
  return u;
}

void run_filter(benchmark::State& state, bool dual, ChangePolicy policy = ChangePolicy::kBalanced) {
  const int n = static_cast<int>(state.range(0));
  FilterConfig c;
  c.policy = policy;
  c.sample_period = kTs;
  c.mode = Mode(0.2);
  c.accel_shaper = grid_shaper(n);
  if (dual) c.decel_shaper = grid_shaper(n);
  OperatorFilter f(c);
  const std::vector<double> u = stream();
  std::vector<FilterOutput> out(kBlock);
  for (auto _ : state) {
    for (std::size_t k = 0; k < kBlock; ++k) f.update(u[k], out[k]);
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * kBlock));
  state.counters["ns_per_sample"] = benchmark::Counter(static_cast<double>(state.iterations() * kBlock),
                                                       benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

}  // namespace

static void BM_FilterSingle(benchmark::State& state) { run_filter(state, false); }
BENCHMARK(BM_FilterSingle)->Arg(3)->Arg(5)->Arg(9)->Arg(25);
static void BM_FilterDual(benchmark::State& state) { run_filter(state, true); }
BENCHMARK(BM_FilterDual)->Arg(3)->Arg(5)->Arg(9)->Arg(25);
// The seed's literal change rule, for the cost of the default policy's bookkeeping.
static void BM_FilterDualPaper(benchmark::State& state) { run_filter(state, true, ChangePolicy::kPaper); }
BENCHMARK(BM_FilterDualPaper)->Arg(3)->Arg(5)->Arg(9)->Arg(25);

// The floor: copying the same stream (one double in, one FilterOutput-sized record out per sample).
static void BM_MemcpyStream(benchmark::State& state) {
  const std::vector<double> u = stream();
  std::vector<FilterOutput> out(kBlock);
  std::vector<FilterOutput> src(kBlock);
  for (std::size_t k = 0; k < kBlock; ++k) src[k].velocity = u[k];
  for (auto _ : state) {
    std::memcpy(out.data(), src.data(), kBlock * sizeof(FilterOutput));
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  state.counters["ns_per_sample"] = benchmark::Counter(static_cast<double>(state.iterations() * kBlock),
                                                       benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_MemcpyStream);

// Worst case per update: a long operator stream with a retune every 2000 samples (switches in
// flight), each update timed on its own (steady_clock, ~20 ns of overhead included).
static void BM_FilterWorstCaseUpdate(benchmark::State& state) {
  FilterConfig c;
  c.sample_period = kTs;
  c.mode = Mode(0.2);
  c.accel_shaper = grid_shaper(3);
  c.decel_shaper = grid_shaper(3);
  c.max_shaper_duration_s = 1.0;
  OperatorFilter f(c);
  const OperatorFilter::Prepared a = f.prepare(grid_shaper(3), grid_shaper(3), Mode(0.2));
  const OperatorFilter::Prepared b = f.prepare(grid_shaper(5), grid_shaper(5), Mode(0.2));
  const std::vector<double> u = stream();
  FilterOutput out;
  double worst = 0.0;
  std::vector<double> times;
  times.reserve(200000);
  for (auto _ : state) {
    times.clear();
    for (std::size_t k = 0; k < 200000; ++k) {
      if (k % 2000 == 0) f.retune((k / 2000) % 2 ? a : b);
      const auto t0 = std::chrono::steady_clock::now();
      f.update(u[k % kBlock], out);
      const auto t1 = std::chrono::steady_clock::now();
      times.push_back(std::chrono::duration<double, std::nano>(t1 - t0).count());
    }
    benchmark::DoNotOptimize(out);
  }
  std::sort(times.begin(), times.end());
  worst = times.back();
  state.counters["median_ns"] = times[times.size() / 2];
  state.counters["p99_99_ns"] = times[static_cast<std::size_t>(0.9999 * static_cast<double>(times.size()))];
  state.counters["max_ns"] = worst;
}
BENCHMARK(BM_FilterWorstCaseUpdate)->Iterations(3)->Unit(benchmark::kMillisecond);
