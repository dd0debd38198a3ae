// The retune handoff under ThreadSanitizer: a planning thread retunes (alternating two cable
// lengths) while the control thread updates. TSan reports any data race and fails the test; the
// program also checks the output stays finite, settles to exactly 0, and that retunes arrived.
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>
#include <thread>

#include "inshape/filter.hpp"

using namespace inshape;

namespace {
// ZV (seed ref [1]) and the undamped ZV-ZO (seed eq 6), by their closed forms: this program links
// only the filter, the shaper and the mode.
Shaper zv_of(const Mode& m) { return Shaper({{0.5, 0.0}, {0.5, 0.5 * m.period()}}); }
Shaper zv_zo_of(const Mode& m) {
  const double t = m.period();
  return Shaper({{0.8164, 0.0}, {1.0, 0.6451 * t}, {-0.8164, 0.7902 * t}});
}
}  // namespace

int main() {
  const Mode m1 = Mode::from_cable_length(12.0), m2 = Mode::from_cable_length(9.0);
  FilterConfig c;
  c.sample_period = 0.001;
  c.mode = m1;
  c.accel_shaper = zv_of(m1);
  c.decel_shaper = zv_zo_of(m1);
  c.max_shaper_duration_s = 10.0;
  OperatorFilter f(c);
  const OperatorFilter::Prepared a = f.prepare(zv_of(m1), zv_zo_of(m1), m1);
  const OperatorFilter::Prepared b = f.prepare(zv_of(m2), zv_zo_of(m2), m2);
  std::atomic<bool> done{false};
  std::atomic<int> handed{0};
  std::thread planner([&] {
    for (int i = 0; !done.load(); ++i) {
      if (f.retune(i % 2 ? a : b) != Status::kRetuneRejected) ++handed;
      std::this_thread::sleep_for(std::chrono::microseconds(300));
    }
  });
  std::mt19937 rng(1);
  std::normal_distribution<double> noise(0.0, 0.005);
  FilterOutput o;
  int pending_seen = 0;
  for (int k = 0; k < 200000; ++k) {
    const double u = (k / 20000) % 2 ? 0.0 : 0.4 + noise(rng);
    if (has(f.update(u, o), Status::kRetunePending)) ++pending_seen;
    if (!std::isfinite(o.velocity) || !std::isfinite(o.predicted_stop)) {
      std::fprintf(stderr, "non-finite output at %d\n", k);
      return 1;
    }
  }
  done = true;
  planner.join();
  for (int k = 0; k < 30000; ++k) f.update(0.0, o);
  if (o.velocity != 0.0 || handed.load() < 10 || pending_seen == 0) {
    std::fprintf(stderr, "velocity %g after rest, %d retunes handed, %d pending\n", o.velocity, handed.load(), pending_seen);
    return 1;
  }
  std::printf("filter_tsan: %d retunes handed over while updating, no race reported\n", handed.load());
  return 0;
}
