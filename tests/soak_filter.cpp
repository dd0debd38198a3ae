// Soak test of the operator filter (issue: long runs must not drift). Random jogging in both
// directions at 1 kHz on a 12 m crane (ZV acceleration, ZV-ZO deceleration, the default policy):
// ramps between random levels (straight through zero for reversals), each followed by a hold or a
// rest longer than the shapers. At the end of every hold the filter's position is compared with a
// reference built from the command alone: a shaper of unit gain delays each change by its first
// moment (seed eq 1), so once everything has settled
//   x = Ts (sum_k u[k] - (M_acc - M_dec) A - M_dec u),
// with M the shapers' first moments in samples and A the sum of the changes that went through the
// acceleration shaper, known from the ramps alone (on clean ramps after settled holds the default
// policy is the seed's rule, except that a rise below the move's peak is returned by the next fall).
// Sums in long double, compensated.
// Also checked: at rest the output is exactly 0 and the position does not change.
//   inshape_soak [--samples N] [--seconds S] [--seed K]   (exit 1 on any failure)
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <algorithm>
#include <random>
#include <string>

#include "inshape/design.hpp"
#include "inshape/families.hpp"
#include "inshape/filter.hpp"

using namespace inshape;

namespace {
struct Kahan {
  long double sum = 0, c = 0;
  void add(long double x) {
    const long double y = x - c, t = sum + y;
    c = (t - sum) - y;
    sum = t;
  }
};
}  // namespace

int main(int argc, char** argv) {
  double total = 1e7, seconds = 600;
  unsigned seed = 1;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i];
    if (a == "--samples") total = std::atof(argv[i + 1]);
    else if (a == "--seconds") seconds = std::atof(argv[i + 1]);
    else if (a == "--seed") seed = unsigned(std::atoi(argv[i + 1]));
    else {
      std::fprintf(stderr, "inshape_soak: unknown option '%s' (allowed: --samples N, --seconds S, --seed K)\n", argv[i]);
      return 2;
    }
  }
  if (!(total >= 1 && total <= 1e12) || !(seconds > 0)) {
    std::fprintf(stderr, "inshape_soak: --samples must be in [1, 1e12] and --seconds > 0\n");
    return 2;
  }
  const double ts = 0.001;
  const Mode mode = Mode::from_cable_length(12.0);
  FilterConfig c;
  c.sample_period = ts;
  c.mode = mode;
  c.accel_shaper = zv(mode);
  c.decel_shaper = zv_zo(mode);
  // The reference above knows which changes went through which shaper from the ramps alone; the
  // maneuver guard moves part of a slow-down's ZO share to the acceleration shaper where the ZO
  // overshoot would reach 0, which only the filter's committed future tells. So this run checks the
  // numerics (drift over 1e9 samples) with the guard off; tests/test_maneuvers.cpp checks the guard
  // (its invariant, exact predicted stops) on random maneuvers, `make soak` on 1e7 of them.
  c.guard = false;
  OperatorFilter f(c);
  const long double m_acc = c.accel_shaper.first_moment() / ts, m_dec = c.decel_shaper->first_moment() / ts;
  const std::int64_t settle = std::int64_t(f.capacity_samples()) + std::int64_t(c.jitter_window_s / ts) + 4;

  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<int> level(-100, 100);  // 0.01 m/s steps, up to 1 m/s
  Kahan sum_u, accel;
  double peak = 0.0, excess = 0.0;
  double u = 0.0, worst = 0.0, rest_worst = 0.0;
  FilterOutput o;
  std::uint64_t k = 0, checks = 0, next_report = std::uint64_t(total / 10);
  const auto start = std::chrono::steady_clock::now();
  bool timed_out = false;
  auto step = [&](double cmd) {
    f.update(cmd, o);
    sum_u.add(cmd);
    ++k;
  };
  while (double(k) < total) {
    const double target = rng() % 3 == 0 ? 0.0 : 0.01 * level(rng);
    const int ramp = int(rng() % 3000);
    const double a = u;
    for (int i = 1; i <= ramp; ++i) step(a + (target - a) * i / ramp);
    if (ramp == 0) step(target);
    // What goes through the acceleration shaper on a -> target (filter_config.hpp, kBalanced, on
    // clean ramps after settled holds): rises above the move's peak (seed Section IV-A), rises below
    // it (counted as excess), and falls take the excess back; a stop or reversal starts a new move.
    const double s = a != 0.0 ? (a > 0 ? 1.0 : -1.0) : (target > 0 ? 1.0 : -1.0);
    if (a * target < 0 || target == 0.0) {
      accel.add(-s * std::min(excess, std::abs(a)));
      excess = peak = 0.0;
      if (target != 0.0) accel.add(target), peak = std::abs(target);
    } else if (std::abs(target) > std::abs(a)) {
      const double above = std::abs(target) - std::max(std::abs(a), peak);
      const double below = std::abs(target) - std::abs(a) - std::max(0.0, above);
      accel.add(target - a);
      excess += std::max(0.0, below);
      peak = std::max(peak, std::abs(target));
    } else {
      const double back = std::min(excess, std::abs(a) - std::abs(target));
      excess -= back;
      accel.add(-s * back);
    }
    u = target;
    const std::int64_t hold = settle + std::int64_t(rng() % std::uint64_t(3 * settle));
    for (std::int64_t i = 0; i < hold; ++i) step(u);
    const long double ref = ts * (sum_u.sum - (m_acc - m_dec) * accel.sum - m_dec * u);
    worst = std::max(worst, double(std::abs((long double)o.position - ref)));
    ++checks;
    if (u == 0.0) {  // at rest: exactly 0, and the position stands still
      const double x = o.position;
      for (int i = 0; i < 100; ++i) {
        step(0.0);
        if (o.velocity != 0.0 || o.position != x) rest_worst = std::max({rest_worst, std::abs(o.velocity), std::abs(o.position - x), 1e-300});
      }
    }
    if (k >= next_report) {
      const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      std::printf("soak: %.3g samples (%.1f days at 1 kHz), %llu checks, worst position error %.3g m, %.1f s\n",
                  double(k), double(k) * ts / 86400, (unsigned long long)checks, worst, el);
      std::fflush(stdout);
      next_report += std::uint64_t(total / 10);
      if (el > seconds) {
        timed_out = true;
        break;
      }
    }
  }
  const bool ok = worst < 1e-9 && rest_worst == 0.0;
  std::printf("soak: %s after %.3g samples%s: worst position error %.3g m (limit 1e-9), at rest %s\n",
              ok ? "passed" : "FAILED", double(k), timed_out ? " (time limit)" : "", worst,
              rest_worst == 0.0 ? "exactly 0" : "NOT exactly 0");
  return ok ? 0 : 1;
}
