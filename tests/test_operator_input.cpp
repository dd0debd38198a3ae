// The dual-mode filter on real operator input (jitter, quantized joysticks, short jogs, inching,
// reversals, stops mid-ramp, long runs): the targets of docs/operator-input.md asserted on seeded
// traces, the default policy against a brute-force implementation of its specification, and the
// real-time contract (exact rest, huge commands, unit gain, predicted stop under clamping).
#include <atomic>
#include <cmath>
#include <cstdio>
#include <random>
#include <thread>

#include <gtest/gtest.h>

#include "inshape/design.hpp"
#include "inshape/families.hpp"
#include "inshape/filter.hpp"
#include "support/operator_metrics.hpp"
#include "support/operator_traces.hpp"
#include "support/random.hpp"

using namespace inshape;
using namespace inshape::traces;

namespace {

const Mode kCrane12 = Mode::from_cable_length(12.0);
const Mode kCrane5 = Mode::from_cable_length(5.0);

FilterConfig config(const Mode& m, double ts, ChangePolicy policy) {
  FilterConfig c;
  c.sample_period = ts;
  c.mode = m;
  c.accel_shaper = zv(m);
  c.decel_shaper = zv_zo(m);
  c.policy = policy;
  return c;
}

Metrics study(const Trace& t, const Mode& m, ChangePolicy policy) {
  OperatorFilter f(config(m, t.ts, policy));
  return measure(t, run_filter(f, t.u), m, std::max(zv(m).duration(), zv_zo(m).duration()));
}

// The ZO shaper's own return (max partial sum - 1, ~0.8164), of the digitized shaper the filter runs.
double zo_return(const Mode& m, double ts) { return DigitalShaper::from(zv_zo(m), ts, m).max_partial_sum() - 1.0; }

}  // namespace

TEST(OperatorInput, JitterDuringAHoldLeavesNoBiasAndNoReverse) {
  for (double ts : {0.01, 0.001})
    for (double sigma : {0.002, 0.02})
      for (const Mode& m : {kCrane12, kCrane5}) {
        const Trace t = jitter(sigma, ts, 11);
        const Metrics b = study(t, m, ChangePolicy::kBalanced);
        SCOPED_TRACE(t.name);
        EXPECT_LE(std::abs(b.hold_bias), 0.005);
        EXPECT_EQ(b.hold_reverse, 0.0);
        EXPECT_LE(b.residual, 0.10);
        EXPECT_LE(b.stop_reverse, zo_return(m, ts) * (0.5 + 4 * sigma * 0.5));
        EXPECT_GT(b.final_position, 0.0);
        // The seed's literal rule is what the issue measured: a large bias.
        const Metrics p = study(t, m, ChangePolicy::kPaper);
        if (sigma >= 0.02) {
          EXPECT_GT(std::abs(p.hold_bias), 0.05);
        }
      }
}

TEST(OperatorInput, QuantizedJoystickChatterIsAHold) {
  for (int steps : {5, 32})
    for (double ts : {0.01, 0.001}) {
      const Trace t = quantized(steps, ts, 3, 0.5, 0.6, 8.0, 100.0);  // long hold: the chatter's state at the edges weighs ~1e-3
      const Metrics b = study(t, kCrane12, ChangePolicy::kBalanced);
      SCOPED_TRACE(t.name);
      EXPECT_LE(std::abs(b.hold_bias), 0.005);
      EXPECT_EQ(b.hold_reverse, 0.0);
      EXPECT_LE(b.residual, 0.10);
      EXPECT_GT(b.final_position, 0.0);
      EXPECT_LE(b.stop_reverse, zo_return(kCrane12, ts) * 0.5 + 1e-12);
    }
}

TEST(OperatorInput, AJogOfAnyLengthEndsOnTheCommandedSide) {
  int paper_behind = 0;
  for (double v : {0.3, -0.3})
    for (const Mode& m : {kCrane12, kCrane5})
      for (double length = 0.01; length < 8.0; length *= 1.09) {
        Trace t = jog(length, 0.01, v);
        const Metrics b = study(t, m, ChangePolicy::kBalanced);
        EXPECT_GT(b.final_position * v, 0.0) << "jog " << length << " s at " << v;
        // Never further than the command itself would go plus the acceleration shaper's lag.
        EXPECT_LE(std::abs(b.final_position), std::abs(b.commanded) + 1e-12) << length;
        EXPECT_LE(b.residual, 0.10) << length;
        EXPECT_LE(b.stop_reverse, zo_return(m, 0.01) * std::abs(v) + 1e-12) << length;
        paper_behind += study(t, m, ChangePolicy::kPaper).final_position * v < 0;
      }
  EXPECT_GT(paper_behind, 10);  // the defect the default policy removes
}

// The seed's clean trapezoid (steps) is shaped sample for sample as the seed's rule, with zero
// overtravel. Ramped, the seed's rule is not safe any more: its ZO shaper's overshoot of the early
// ramp steps arrives while the command is still positive but small, and the output crosses below the
// bound; the guard moves part of those steps through the acceleration shaper, at a small cost in
// overtravel (measured: 4.6 mm on 12 m).
TEST(OperatorInput, CleanTrapezoidIsExactlyThePapersZeroOvertravel) {
  for (double ramp : {0.0, 1.0, 3.0}) {
    const Trace t = trapezoid(0.01, ramp);
    OperatorFilter balanced(config(kCrane12, 0.01, ChangePolicy::kBalanced));
    OperatorFilter paper(config(kCrane12, 0.01, ChangePolicy::kPaper));
    const FilterRun b = run_filter(balanced, t.u), p = run_filter(paper, t.u);
    double worst = 0.0, against = 0.0;
    for (std::size_t k = 0; k < t.u.size(); ++k) {
      worst = std::max(worst, std::abs(b.y[k] - p.y[k]));
      if (t.u[k] > 0) against = std::max(against, -b.y[k]);
    }
    const Metrics m = measure(t, b, kCrane12, zv_zo(kCrane12).duration());
    EXPECT_EQ(against, 0.0) << ramp;
    EXPECT_LE(m.residual, 1e-3) << ramp;
    if (ramp == 0.0) {
      EXPECT_LT(worst, 1e-12);
      EXPECT_NEAR(m.stop_error, 0.0, 1e-9);  // stop overtravel = the unshaped command's
    } else {
      EXPECT_LE(std::abs(m.stop_error), 0.2) << ramp;  // the guard's cost on a ramped stop (measured: 4.6 mm over 1 s, 145 mm over 3 s)
      std::printf("trapezoid ramped over %.0f s: stop error %.4f m\n", ramp, m.stop_error);
    }
  }
}

TEST(OperatorInput, InchingReversalAndStopMidRamp) {
  for (double ts : {0.01, 0.001}) {
    for (const Trace& t : {inching(ts), reversal(ts), estop_mid_ramp(ts)}) {
      const Metrics b = study(t, kCrane12, ChangePolicy::kBalanced);
      SCOPED_TRACE(t.name);
      EXPECT_GT(b.final_position * b.motion_sign, 0.0);
      EXPECT_LE(b.residual, 0.10);
      EXPECT_LE(b.stop_reverse, zo_return(kCrane12, ts) * 0.5 + 1e-12);
      if (t.hold_end > t.hold_begin) {
        EXPECT_EQ(b.hold_reverse, 0.0);
        EXPECT_LE(std::abs(b.hold_bias), 0.005);
      }
    }
  }
  // Inching taps each move forward: the crane never goes behind a tap's start.
  const Trace t = inching(0.01);
  OperatorFilter f(config(kCrane12, 0.01, ChangePolicy::kBalanced));
  const FilterRun r = run_filter(f, t.u);
  double low = 0.0;
  for (std::size_t k = 0; k < r.x.size(); ++k) low = std::min(low, r.x[k]);
  EXPECT_GE(low, 0.0);
}

// The default policy, implemented again from its specification by brute force: full histories of
// both levels, the owed lag as an explicit sum of the future outputs with the levels held, the
// window by direct lookup. Compared with the streaming filter on messy traces.
TEST(OperatorInput, BalancedPolicyMatchesABruteForceImplementationOfItsSpecification) {
  const Mode m = Mode::from_cable_length(2.0);
  const double ts = 0.01;
  for (const Shaper& positive : {zv(m), zvd(m)}) {
    const Shaper a = positive.digitized(ts, m), d = zv_zo(m).digitized(ts, m);
    auto delays = [&](const Shaper& s) {
      std::vector<long> out;
      for (std::size_t i = 0; i < s.size(); ++i) out.push_back(std::lround(s[i].time / ts));
      return out;
    };
    const std::vector<long> da = delays(a), dd = delays(d);
    double ma = 0, md = 0;
    for (std::size_t i = 0; i < a.size(); ++i) ma += a[i].amplitude * double(da[i]);
    for (std::size_t i = 0; i < d.size(); ++i) md += d[i].amplitude * double(dd[i]);
    const long window = 25;  // 0.25 s
    for (unsigned seed = 1; seed <= 4; ++seed) {
      std::mt19937 rng(seed);
      std::normal_distribution<double> noise(0.0, 0.01);
      std::uniform_real_distribution<double> level(-0.5, 0.5);
      std::vector<double> u;
      while (u.size() < 3000) {  // jogs, holds with jitter, reversals, chatter to 0 (short zeros)
        if (rng() % 6 == 1) {  // rule 3's family (campaign sequence 984314 of 1e6): a tap, a zero short
          const double tap = level(rng);  // enough that the move resumes, a smaller re-engage, a creep,
          u.insert(u.end(), 10 + rng() % 30, tap);  // a stop long enough to rest (the next move starts
          u.insert(u.end(), 5 + rng() % 60, 0.0);   // from rest: rule 3's account)
          const double again = tap * (0.1 + 0.1 * double(rng() % 9));
          u.insert(u.end(), 2 + rng() % 10, again);
          u.insert(u.end(), 20 + rng() % 150, again * (0.05 + 0.05 * double(rng() % 6)));
          u.insert(u.end(), 300 + rng() % 100, 0.0);
          continue;
        }
        if (rng() % 6 == 0) {  // a tap, a zero longer than the window, a larger tap: the move resumes
          const double tap = level(rng);  // (rule 4) with the first stop's ZO part still in flight
          u.insert(u.end(), 10 + rng() % 40, tap);
          u.insert(u.end(), 30 + rng() % 100, 0.0);
          u.insert(u.end(), 10 + rng() % 40, tap * (1.1 + 0.1 * double(rng() % 5)));
          continue;
        }
        const double target = rng() % 3 == 0 ? 0.0 : level(rng);
        const int n = target == 0.0 && rng() % 2 ? 1 + int(rng() % 40) : 5 + int(rng() % 150);
        const bool jittery = rng() % 2;
        for (int i = 0; i < n; ++i) u.push_back(target + (jittery ? noise(rng) : 0.0));
      }
      u.resize(u.size() + 400, 0.0);
      const std::size_t n = u.size();
      std::vector<double> A(n), D(n);
      auto at = [](const std::vector<double>& v, long i) { return i < 0 ? 0.0 : v[std::size_t(i)]; };
      auto y_of = [&](const Shaper& s, const std::vector<long>& del, const std::vector<double>& U, long k, long upto,
                      double held) {
        double y = 0;
        for (std::size_t j = 0; j < s.size(); ++j) {
          const long i = k - del[j];
          y += s[j].amplitude * (i > upto ? held : at(U, i));
        }
        return y;
      };
      // The policy's rules 1-4 (docs/operator-input.md); the maneuver guard that moves a split where
      // the committed future would cross its bound is checked by tests/test_maneuvers.cpp.
      FilterConfig unguarded = config(m, ts, ChangePolicy::kBalanced);
      unguarded.accel_shaper = positive;
      unguarded.guard = false;
      OperatorFilter f(unguarded);
      const std::size_t capacity = f.capacity_samples();
      FilterOutput o;
      double prev = 0.0, worst = 0.0, peak = 0.0, excess = 0.0, zero_sign = 0.0, last_sign = 0.0;
      long zero_since = 0, last_rise = -1000000, move_start = -1000000, resumed_at = -1000000;
      long zeros = 1000000, rest_start = -1;  // rule 3: the samples at 0, where the move left rest (-1: none)
      std::vector<double> Y(n, 0.0);
      const long reach_a = *std::max_element(da.begin(), da.end());
      const double rho = 0.25;
      for (long k = 0; k < long(n); ++k) {
        const double c = u[std::size_t(k)];
        double grow = 0, shrink = 0;
        if (prev * c < 0) shrink = -prev, grow = c;
        else if (std::abs(c) >= std::abs(prev)) grow = c - prev;
        else shrink = c - prev;
        const double A0 = at(A, k - 1), D0 = at(D, k - 1);
        double dA = 0, dD = 0;
        if (shrink != 0) {
          const double s = prev > 0 ? 1 : -1;
          // The move's own owed lag: the sum over the future of (level - output) of the acceleration
          // pipeline with the level held, less the same sum for the history frozen at the move's start.
          const double As = at(A, move_start);
          double owed = 0;
          for (long mm = k; mm < k + 400; ++mm)
            owed += (A0 - y_of(a, da, A, mm, k - 1, A0)) - (As - y_of(a, da, A, mm, move_start, As));
          // A resumed move (rule 4): the ZO future of its changes up to the last resume (an earlier
          // stop's return still in flight) is the move's too.
          if (resumed_at > move_start) {
            const double Dr = at(D, resumed_at), Ds = at(D, move_start);
            for (long mm = k; mm < k + 400; ++mm)
              owed += (Dr - y_of(d, dd, D, mm, resumed_at, Dr)) - (Ds - y_of(d, dd, D, mm, move_start, Ds));
          }
          double ob = s * owed / (ma - md);
          // ... and no short of where it would have landed at the resume: the changes since then,
          // this fall included, travel forward on their own (sum u - (ma - md) x their acceleration).
          if (resumed_at > move_start && k - 1 - resumed_at < long(capacity)) {
            double since = 0;
            for (long i = resumed_at + 1; i <= k - 1; ++i) since += u[std::size_t(i)];
            ob = std::max(ob, s * (A0 - at(A, resumed_at)) - s * since / (ma - md));
          }
          if (k - 1 - move_start <= std::min(window, reach_a)) ob = std::max(ob, s * (A0 - As));  // a tap: all of it
          double back = std::clamp(std::max(excess, ob), 0.0, std::abs(shrink));
          // Rule 3 (a move from rest never ends behind its start): a stop returns, beyond its own size
          // if it must, as much as makes the move's distance -- its outputs so far plus the future
          // ones with this release all through the ZO shaper, summed explicitly -- nonnegative along
          // its sign; each unit sent back through the acceleration shaper adds (ma - md) to it.
          if (c == 0 && rest_start >= 0) {
            double moved = 0;
            for (long i = rest_start; i < k; ++i) moved += Y[std::size_t(i)];
            for (long mm = k; mm < k + 400; ++mm)
              moved += y_of(a, da, A, mm, k - 1, A0) + y_of(d, dd, D, mm, k - 1, D0 + shrink);
            back = std::max(back, -s * moved / (ma - md));
          }
          excess = std::max(0.0, excess - back);
          dA -= s * back;
          dD += shrink + s * back;
        }
        // A move that reaches 0 resumes if the command comes back the same way within the window,
        // ... or while its last rise is still in the acceleration shaper (chatter, tap trains).
        bool resume = false;
        if (c * last_sign < 0) rest_start = -1;  // a reversal (directly or through 0)
        if (c != 0 && prev == 0 && zeros > long(capacity)) rest_start = k;
        zeros = c == 0 ? zeros + 1 : 0;
        if (c != 0) last_sign = c > 0 ? 1 : -1;
        if (prev * c < 0) {
          excess = peak = zero_sign = 0;
          move_start = k - 1;
        } else if (c == 0) {
          if (prev != 0) zero_since = k, zero_sign = prev > 0 ? 1 : -1;
        } else if (prev == 0) {
          resume = (c > 0 ? 1.0 : -1.0) == zero_sign && (k - zero_since <= window || k - last_rise <= reach_a);
          if (!resume) excess = peak = 0, move_start = k - 1;
          else resumed_at = k - 1;
          zero_sign = 0;
        }
        if (grow != 0) {
          last_rise = k;
          const double s = c > 0 ? 1 : -1;
          const double from = std::abs(c) - std::abs(grow);
          const double above = std::max(0.0, std::abs(c) - std::max(from, peak));
          const double below = std::abs(grow) - above;
          double back = 0;
          if (below > 0) {
            if (!resume) {  // a resumed move's rise accelerates and counts in e
              const double young = s * (at(D, k - 1 - window) - D0);
              back = std::clamp(std::min({young, excess + peak - from, rho * peak}), 0.0, below);
            }
            excess += below - back;
          }
          dA += s * (std::abs(grow) - back);
          dD += s * back;
        }
        peak = std::max(peak, std::abs(c));
        A[std::size_t(k)] = A0 + dA;
        D[std::size_t(k)] = D0 + dD;
        prev = c;
        const double y = y_of(a, da, A, k, k, 0) + y_of(d, dd, D, k, k, 0);
        Y[std::size_t(k)] = y;
        f.update(c, o);
        worst = std::max(worst, std::abs(o.velocity - y));
      }
      EXPECT_LT(worst, 1e-9) << "seed " << seed;
    }
  }
}

TEST(OperatorInput, AtRestAfterAnyHistoryTheOutputIsExactlyZero) {
  for (unsigned seed = 1; seed <= 3; ++seed) {
    const Trace t = jitter(0.02, 0.01, seed, 0.4, 0.5, 20.0, 0.0);
    for (ChangePolicy policy : {ChangePolicy::kBalanced, ChangePolicy::kPaper}) {
      OperatorFilter f(config(kCrane12, 0.01, policy));
      FilterOutput o;
      for (double c : t.u) f.update(c, o);
      for (std::size_t k = 0; k < f.capacity_samples() + 2; ++k) f.update(0.0, o);
      const double rest = o.position;
      for (int k = 0; k < 1000; ++k) {
        f.update(0.0, o);
        ASSERT_EQ(o.velocity, 0.0);
        ASSERT_EQ(o.position, rest);
        ASSERT_EQ(o.predicted_stop, rest);
      }
    }
  }
}

TEST(OperatorInput, AHugeFiniteCommandIsRejectedAndHeld) {
  OperatorFilter f(config(kCrane12, 0.01, ChangePolicy::kBalanced));
  FilterOutput o;
  for (int k = 0; k < 100; ++k) f.update(0.3, o);
  const Status s = f.update(1e300, o);
  EXPECT_TRUE(has(s, Status::kCommandOutOfRange));
  EXPECT_TRUE(std::isfinite(o.velocity) && std::isfinite(o.position) && std::isfinite(o.predicted_stop));
  for (int k = 0; k < 3000; ++k) f.update(-1e200, o);
  for (int k = 0; k < 3000; ++k) f.update(0.0, o);
  EXPECT_EQ(o.velocity, 0.0);
  EXPECT_TRUE(std::isfinite(o.position));
}

TEST(OperatorInput, ShapersMustHaveUnitGain) {
  const Shaper half({{0.45, 0.0}, {0.45, 1.0}});
  FilterConfig c = config(kCrane12, 0.01, ChangePolicy::kBalanced);
  c.decel_shaper = half;
  EXPECT_THROW(OperatorFilter{c}, std::invalid_argument);
  const double amps[] = {0.5, 0.4};
  const std::uint32_t dels[] = {0, 10};
  EXPECT_THROW(DigitalShaper(amps, dels), std::invalid_argument);
  const double ok[] = {0.5, 0.5};
  const DigitalShaper good(ok, dels);
  EXPECT_EQ(good.taps(), 2u);
  EXPECT_DOUBLE_EQ(good.moment(), 5.0);
  const std::uint32_t far[] = {0, 1u << 30};
  OperatorFilter f(config(kCrane12, 0.01, ChangePolicy::kBalanced));
  EXPECT_EQ(f.retune({DigitalShaper(ok, far), DigitalShaper::identity()}), Status::kRetuneRejected);
}

TEST(OperatorInput, PredictedStopIsFlaggedWhenClampingCanChangeIt) {
  FilterConfig c = config(kCrane12, 0.01, ChangePolicy::kBalanced);
  c.limits.max_velocity = 0.5;
  c.limits.max_acceleration = 0.2;
  c.limits.clamp = true;
  OperatorFilter f(c);
  const Trace t = trapezoid(0.01, 0.5, 0.45, 0.5, 20.0, 0.0);
  FilterOutput o;
  int checked_exact = 0, flagged = 0;
  for (std::size_t k = 0; k < t.u.size(); k += 1) {
    f.update(t.u[k], o);
    if (k % 211 != 0) continue;
    OperatorFilter released = f;
    FilterOutput r;
    for (int i = 0; i < 3000; ++i) released.update(0.0, r);
    if (has(o.status, Status::kPredictionEstimate)) {
      ++flagged;
    } else {
      ++checked_exact;
      EXPECT_NEAR(o.predicted_stop, r.position, 1e-9) << k;
    }
  }
  EXPECT_GT(flagged, 0);
  // Without clamping (and without the maneuver guard's last-resort hold, the other source of
  // estimates: tests/test_maneuvers.cpp) the prediction is never an estimate.
  c.limits.clamp = false;
  c.guard = false;
  OperatorFilter plain(c);
  for (double v : t.u) EXPECT_FALSE(has(plain.update(v, o), Status::kPredictionEstimate));
}

TEST(OperatorInput, RetuneFromAPlanningThread) {
  FilterConfig c = config(kCrane12, 0.001, ChangePolicy::kBalanced);
  c.max_shaper_duration_s = 10.0;
  OperatorFilter f(c);
  const Mode m2 = Mode::from_cable_length(10.0);
  const OperatorFilter::Prepared a = f.prepare(zv(kCrane12), zv_zo(kCrane12), kCrane12);
  const OperatorFilter::Prepared b = f.prepare(zv(m2), zv_zo(m2), m2);
  std::atomic<bool> done{false};
  std::thread planner([&] {
    for (int i = 0; !done.load(); ++i) {
      f.retune(i % 2 ? a : b);
      std::this_thread::sleep_for(std::chrono::microseconds(200));
    }
  });
  const Trace t = jitter(0.01, 0.001, 5, 0.4, 0.5, 20.0, 20.0);
  FilterOutput o;
  double largest_step = 0.0, prev = 0.0;
  for (std::size_t k = 0; k < t.u.size(); ++k) {
    f.update(t.u[k], o);
    ASSERT_TRUE(std::isfinite(o.velocity));
    // Before the release (a step of 0.4 the ZO shaper passes on at 0.8164 x), the command changes
    // by jitter only: a torn or stepping handoff would show as a jump.
    if (k < t.stop) largest_step = std::max(largest_step, std::abs(o.velocity - prev));
    prev = o.velocity;
  }
  done = true;
  planner.join();
  EXPECT_LT(largest_step, 0.1);
  for (std::size_t k = 0; k < 25000; ++k) f.update(0.0, o);
  EXPECT_EQ(o.velocity, 0.0);
}

// The predicted stop counts a retune that is pending (held behind a switch in flight) or handed over
// since the last update: checked against letting go for real, at every 37th sample of a jittery
// move with retunes every 0.7 s (faster than a switch completes, so most are pending).
TEST(OperatorInput, PredictedStopCountsPendingRetunes) {
  const Mode m1 = Mode::from_cable_length(6.0), m2 = Mode::from_cable_length(4.0);
  for (ChangePolicy policy : {ChangePolicy::kBalanced, ChangePolicy::kPaper}) {
    FilterConfig c = config(m1, 0.01, policy);
    c.max_shaper_duration_s = 10.0;
    OperatorFilter f(c);
    const OperatorFilter::Prepared a = f.prepare(zv(m1), zv_zo(m1), m1), b = f.prepare(ei(m2), zv_zo(m2), m2);
    const Trace t = jitter(0.01, 0.01, 9, 0.4, 0.5, 20.0, 0.0);
    FilterOutput o;
    int checked = 0, while_pending = 0;
    for (std::size_t k = 0; k < t.u.size(); ++k) {
      if (k % 70 == 0) f.retune((k / 70) % 2 ? a : b);
      const Status s = f.update(t.u[k], o);
      if (k % 37 != 0) continue;
      const bool after = k % 74 == 0;  // a retune issued between this update and the next
      if (after) f.retune((k / 70) % 2 ? b : a);
      OperatorFilter released = f;
      FilterOutput r;
      for (int i = 0; i < 2500; ++i) released.update(0.0, r);
      if (!after) {
        ASSERT_NEAR(o.predicted_stop, r.position, 1e-9) << k;
      }
      ASSERT_NEAR(f.predicted_stop(), r.position, 1e-9) << k;
      ++checked;
      while_pending += has(s, Status::kRetunePending);
    }
    EXPECT_GT(checked, 30);
    EXPECT_GT(while_pending, 5);
  }
}

// Every sample of random moves with retunes at random intervals (most while a switch is in flight):
// the predicted stop is where letting go ends, or it is flagged an estimate. A release at the
// sample a switch ended was split with the switching view's owed lag and stopped 0.24 m from its
// unflagged prediction (hoisting export, ZV / ZV-ZO 9 m, found by review).
TEST(OperatorInput, PredictedStopIsExactOrFlaggedThroughRetunes) {
  inshape_test::Random r(4049);
  const Mode m0 = Mode::from_cable_length(9.0);
  FilterConfig c = config(m0, 0.01, ChangePolicy::kBalanced);
  c.max_shaper_duration_s = 12.0;
  OperatorFilter f(c);
  std::vector<OperatorFilter::Prepared> tunings;
  for (double length : {4.0, 7.0, 9.3, 10.1, 12.46}) {
    const Mode m = Mode::from_cable_length(length);
    tunings.push_back(f.prepare(zv(m), zv_zo(m), m));
  }
  FilterOutput o;
  double command = 0.0;
  std::size_t next_change = 0, next_retune = 0, checked = 0, flagged = 0;
  for (std::size_t k = 0; k < 3000; ++k) {
    if (k == next_retune) {
      f.retune(tunings[static_cast<std::size_t>(r.uniform(0.0, 4.999))]);
      next_retune = k + 5 + static_cast<std::size_t>(r.uniform(0.0, 100.0));
    }
    if (k == next_change) {
      command = r.uniform(0.0, 1.0) < 0.25 ? 0.0 : r.uniform(-1.0, 1.0);
      next_change = k + 10 + static_cast<std::size_t>(r.uniform(0.0, 300.0));
    }
    const Status s = f.update(command, o);
    if (has(s, Status::kPredictionEstimate)) {
      ++flagged;
      continue;
    }
    OperatorFilter released = f;
    FilterOutput z;
    released.update(0.0, z);
    for (int i = 0; i < 20000 && !released.settled(); ++i) released.update(0.0, z);
    ASSERT_TRUE(released.settled()) << k;
    ASSERT_NEAR(o.predicted_stop, z.position, 1e-9 * std::max(1.0, std::abs(z.position))) << "released after sample " << k;
    ++checked;
  }
  EXPECT_GT(checked, 1000u);
  std::printf("retunes at random: %zu releases exact, %zu flagged estimates\n", checked, flagged);
}

// Finding 40: a joystick chattering between 0 and its first step (the deadband edge). Each 0 ended
// the move, so every rise accelerated anew and every fall went through the ZO shaper: the crane
// travelled 5 % of the commanded distance and drove backwards in 37 % of the samples (at up to 94 %
// of the command). Now a move back from 0 within the jitter window resumes (its rises count in e),
// so the chatter stays in the positive acceleration shaper. Randomized campaign: duty, level, mode,
// sample period; asserted: no reverse velocity beyond a small fraction of the command, the travel
// within a few % of the commanded one, and the output exactly 0 at the end.
TEST(OperatorInput, ChatterToZeroNeitherReversesNorLosesTheDistance) {
  inshape_test::Random r(40);
  double worst_reverse = 0.0, worst_fraction = 1.0, worst_reverse_held = 0.0, worst_fraction_held = 1.0;
  for (int c = 0; c < 24; ++c) {
    const Mode m = Mode::from_cable_length(r.uniform(2.0, 20.0));
    const double ts = r.integer(0, 1) ? 0.01 : 0.002;
    const double v = r.uniform(0.02, 0.5) * (r.integer(0, 1) ? 1 : -1);
    const double duty = r.uniform(0.2, 0.9);
    // Half the cases hold v for 10 s first: the first drop after a hold cannot be told from a stop
    // and is one (the ZO shaper's return, <= its max partial sum - 1 times v, by design).
    const bool held = c % 2 == 1;
    std::vector<double> u(held ? static_cast<std::size_t>(10.0 / ts) : 0, v);
    const std::size_t n = u.size() + static_cast<std::size_t>(30.0 / ts);
    for (std::size_t k = u.size(); k < n; ++k) u.push_back(r.uniform(0, 1) < duty ? v : 0.0);
    u.resize(n + static_cast<std::size_t>(3 * m.period() / ts), 0.0);
    OperatorFilter f(config(m, ts, ChangePolicy::kBalanced));
    const FilterRun run = run_filter(f, u);
    double commanded = 0.0, reverse = 0.0;
    for (std::size_t k = 0; k < u.size(); ++k) {
      commanded += ts * u[k];
      reverse = std::max(reverse, -run.y[k] * (v > 0 ? 1 : -1));
    }
    const double fraction = run.x.back() / commanded;
    SCOPED_TRACE(::testing::Message() << m.frequency_hz() << " Hz, Ts " << ts << ", v " << v << ", duty " << duty);
    // The first fall's part through the ZO shaper (the acceleration had begun) is all that reverses.
    EXPECT_LE(reverse, (held ? zo_return(m, ts) + 1e-9 : 0.03) * std::abs(v));
    EXPECT_GE(fraction, held ? 0.0 : 0.95);
    // After a hold the first drop went through the ZO shaper as a stop; the chatter that follows
    // stays in the acceleration shaper, so the crane ends short by at most (M_acc - M_dec) |v|.
    if (held) {
      EXPECT_LE((commanded - run.x.back()) / std::abs(v), zv(m).first_moment() - zv_zo(m).first_moment() + 0.02);
    }
    EXPECT_LE(fraction, 1.0 + 1e-9);
    EXPECT_EQ(run.y.back(), 0.0);
    double& wr = held ? worst_reverse_held : worst_reverse;
    double& wf = held ? worst_fraction_held : worst_fraction;
    wr = std::max(wr, reverse / std::abs(v));
    wf = std::min(wf, fraction);
  }
  std::printf("chatter to 0 from rest: worst reverse %.4f x command, worst distance fraction %.4f; after a hold: %.4f, %.4f\n",
              worst_reverse, worst_fraction, worst_reverse_held, worst_fraction_held);
  // A real stop (0 held longer than the window) is still the ZO stop: the clean trapezoid stays
  // the seed's (CleanTrapezoidIsExactlyThePapersZeroOvertravel), and a jog with a 0.3 s gap is two moves.
}

// Finding 32: an E-stop during the acceleration drove the trolley backwards (the unshaped stop on
// top of the ZV impulse in flight: -45 % of the speed for 0.24 s after a 2 s jog on 5 m). Now the
// acceleration in flight is dropped: from the E-stop on the output is 0, at every phase of the
// acceleration, for every policy and shaper; a slow-down while accelerating never reverses either;
// and the predicted stop is where it stops.
TEST(OperatorInput, EStopAtAnyPhaseOfTheAccelerationNeverReverses) {
  int cases = 0;
  for (double length : {2.0, 5.0, 12.0})
    for (double ts : {0.01, 0.002})
      for (ChangePolicy policy : {ChangePolicy::kBalanced, ChangePolicy::kPaper})
        for (int shaper = 0; shaper < 3; ++shaper) {
          const Mode m = Mode::from_cable_length(length);
          FilterConfig c = config(m, ts, policy);
          c.accel_shaper = shaper == 0 ? zv(m) : shaper == 1 ? zvd(m) : ei(m);
          c.decel_shaper.reset();
          c.estop = true;
          const long span = std::lround(c.accel_shaper.duration() / ts) + 5;
          for (long jog = 1; jog <= span; jog += std::max(1L, span / 23)) {
            for (double after : {0.0, 0.1}) {  // E-stop to 0, or a slow-down from 0.35 to 0.1
              OperatorFilter f(c);
              FilterOutput o;
              double low = 0.0, predicted = 0.0, beyond = 0.0;
              for (long k = 0; k < jog; ++k) f.update(0.35, o);
              predicted = f.predicted_stop();
              for (long k = 0; k < 3 * span; ++k) {
                f.update(after, o);
                low = std::min(low, o.velocity);
                beyond = std::max(beyond, o.velocity - 0.35);  // nor beyond the jog's speed
                if (after == 0.0) {
                  EXPECT_LE(std::abs(o.velocity), 1e-12) << length << " m, jog " << jog << ", k " << k;
                }
              }
              EXPECT_GE(low, -1e-12) << length << " m, Ts " << ts << ", jog " << jog << ", after " << after;
              EXPECT_LE(beyond, 1e-12);
              if (after == 0.0) {
                EXPECT_NEAR(o.position, predicted, 1e-9) << length << " m, jog " << jog;
              }
              ++cases;
            }
          }
        }
  EXPECT_GT(cases, 500);
}
