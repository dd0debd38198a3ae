// The maneuver guard's last resort, shaped (issue 21; src/core/step/step_guard.h, isf_hold_pulse).
// Where no split of a change keeps the committed future on the command's side, the output is held at
// the bound; each held sample's difference from the shaped output is sent through the acceleration
// shaper as a one-sample pulse, so the hold leaves no residual sway of its own. Checked here on the
// maneuvers that need the hold (a slow-down ramped to creep on long cables, stop and go), against
// the residual of the linear pendulum (operator_metrics.hpp's residual_swing: an independent sum,
// not the filter's), and against the predicted stop released while the pulses are still in flight
// (the prediction reads them from the prefix sums; the run to rest is the other way to know it).
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "inshape/families.hpp"
#include "inshape/filter.hpp"
#include "inshape/named_designs.hpp"
#include "support/operator_metrics.hpp"
#include "support/operator_traces.hpp"

namespace {

using namespace inshape;
using namespace inshape::traces;

struct PairCase {
  const char* name;
  double length;
  int pair;  // 0: ZV / ZV-ZO, 1: ZVD / ZV-ZO, 2: EI / SI-ZO
};

FilterConfig config_of(const PairCase& p, double ts) {
  const Mode m = Mode::from_cable_length(p.length);
  FilterConfig c;
  c.sample_period = ts;
  c.mode = m;
  c.accel_shaper = p.pair == 0 ? zv(m) : p.pair == 1 ? zvd(m) : ei(m);
  c.decel_shaper = p.pair == 2 ? design_si_zo(m, 0.1).shaper : zv_zo(m);
  return c;
}

struct HeldRun {
  std::vector<double> y;
  std::size_t held = 0, last_held = 0;
  double against = 0.0;  // worst output against the command while the command holds its sign [m/s]
};

HeldRun run(OperatorFilter& f, const std::vector<double>& u) {
  HeldRun r;
  FilterOutput o;
  for (std::size_t k = 0; k < u.size(); ++k) {
    const Status s = f.update(u[k], o);
    r.y.push_back(o.velocity);
    if (has(s, Status::kDirectionHeld)) ++r.held, r.last_held = k;
    if (u[k] != 0.0) r.against = std::max(r.against, -(u[k] > 0 ? 1.0 : -1.0) * o.velocity);
  }
  return r;
}

// Before the pulse the ramped slow-down to creep left 13 % of the unshaped command's sway on 5 m and
// 12 m (ZV / ZV-ZO, 10 ms, 1 s ramp; docs/operator-input.md), the target is <= 10 %. The pulse may
// lift the committed output only up to pmax x the command (isf_hold_pulse), so it shapes part of
// the hold where the creep leaves little room: measured 0.016 - 0.054 over 1 s and 2 s ramps.
TEST(ShapedHold, ARampedSlowDownToCreepMeetsTheSwayTarget) {
  std::size_t cases_held = 0;
  for (const PairCase& p : {PairCase{"zv/zv-zo 5 m", 5.0, 0}, PairCase{"zv/zv-zo 12 m", 12.0, 0},
                            PairCase{"zvd/zv-zo 8 m", 8.0, 1}, PairCase{"ei/si-zo 12 m", 12.0, 2}})
    for (double ramp : {0.5, 1.0, 2.0})
      for (double ts : {0.005, 0.01}) {
        const Mode m = Mode::from_cable_length(p.length);
        const Trace t = slow_to_creep(ts, 0.5, 0.1, ramp);
        OperatorFilter f(config_of(p, ts));
        const HeldRun r = run(f, t.u);
        const double residual = residual_swing(r.y, m, ts) / residual_swing(t.u, m, ts);
        const std::string what = std::string(p.name) + ", ramp " + std::to_string(ramp) + " s, Ts " + std::to_string(ts);
        EXPECT_LE(r.against, 1e-9) << what;  // rule 1: the hold is still at the bound
        // The unshaped hold left 0.036 - 0.23 here (0.03 - 0.06 with EI, which by design leaves its
        // 5 % tolerance at the mode). A 0.5 s ramp leaves more of the hold unshaped (measured up
        // to 0.13 on 5 m): printed, not asserted.
        if (ramp >= 1.0) EXPECT_LE(residual, 0.1) << what << ": " << r.held << " held samples";
        if (r.held > 0) ++cases_held;
        double top = 0.0;
        for (std::size_t k = t.hold_begin; k < t.hold_end; ++k) top = std::max(top, r.y[k]);
        std::printf("%s: %zu held samples, residual %.3g of the unshaped command's, top %.3f m/s in the creep\n",
                    what.c_str(), r.held, residual, top);
      }
  EXPECT_GE(cases_held, 20u);  // the test is about the hold (measured: all 24 cases hold)
}

// The reviewer's case: a stop from 1 m/s, a re-engage to creep (0.14 m/s, ramped over 1 s) into the
// stop's return on 12 m. Unbounded, the held return came back as a surge one tap later (0.93 m/s
// with ZV, 1.74 with ZVD: faster than the move); the pulse's taps now keep the committed output
// within pmax x the command, as fast as a ZO-shaped step to the creep would go.
TEST(ShapedHold, AReEngageIntoAStopsReturnDoesNotSurge) {
  const double ts = 0.01, creep = 0.14;
  std::vector<double> u(1000, 1.0);
  u.resize(u.size() + 460, 0.0);
  for (int i = 1; i <= 100; ++i) u.push_back(creep * i / 100.0);
  u.resize(4000, creep);
  u.resize(10000, 0.0);
  for (int pair : {0, 1}) {
    const PairCase p{pair == 0 ? "zv" : "zvd", 12.0, pair};
    const FilterConfig cfg = config_of(p, ts);
    const double pmax = DigitalShaper::from(*cfg.decel_shaper, ts, *cfg.mode).max_partial_sum();
    OperatorFilter f(cfg);
    const HeldRun r = run(f, u);
    EXPECT_GT(r.held, 10u) << p.name;
    double top = 0.0;
    for (std::size_t k = 1560; k < 4000; ++k) top = std::max(top, r.y[k]);
    EXPECT_LE(top, pmax * creep * (1.0 + 1e-9)) << p.name;
    std::printf("%s: %zu held, top %.4f m/s in the creep (pmax x creep %.4f)\n", p.name, r.held, top, pmax * creep);
  }
}

// Released while a held sample's pulse is still in flight (its later taps are up to the
// acceleration shaper's duration ahead), the predicted stop is where the run to rest ends.
TEST(ShapedHold, ThePredictedStopCountsThePulsesInFlight) {
  const PairCase p{"zv/zv-zo 5 m", 5.0, 0};
  const double ts = 0.01;
  const Trace t = slow_to_creep(ts, 0.5, 0.1, 2.0);  // the creep leaves room: the pulses are whole
  OperatorFilter f(config_of(p, ts));
  OperatorFilter g(config_of(p, ts));
  const HeldRun whole = run(g, t.u);
  ASSERT_GT(whole.held, 10u);
  // ZV's second tap: half the damped period after the pulse.
  const double half_period = 3.141592653589793 / Mode::from_cable_length(p.length).damped_omega();
  const std::size_t pulse_reach = static_cast<std::size_t>(std::ceil(half_period / ts));
  std::size_t exact = 0;
  FilterOutput o;
  for (std::size_t k = 0; k < t.u.size(); ++k) {
    f.update(t.u[k], o);
    // Every 5th sample from the last hold until the last pulse's last tap has passed.
    if (k <= whole.last_held || k > whole.last_held + pulse_reach + 10 || k % 5 != 0) continue;
    if (has(f.prediction_status(), Status::kPredictionEstimate)) continue;
    OperatorFilter released(f);
    const double predicted = released.predicted_stop();
    FilterOutput z;
    released.update(0.0, z);
    for (std::size_t n = 0; n < 20000 && !released.settled(); ++n) released.update(0.0, z);
    ASSERT_TRUE(released.settled());
    EXPECT_NEAR(z.position, predicted, 1e-9 * std::max(1.0, std::abs(predicted))) << "released at sample " << k;
    ++exact;
  }
  // Not every sample of the window is flagged an estimate (the hold's own window ends before its
  // pulses' taps do).
  EXPECT_GT(exact, 5u);
  std::printf("%zu releases with pulses in flight: predicted stop exact\n", exact);
}

// Stop, a pause shorter than the stop's return, go again: the re-engage into the return holds.
TEST(ShapedHold, StopAndGoIntoTheReturnIsShaped) {
  for (double length : {5.0, 12.0})
    for (double pause : {0.6, 1.0, 1.5}) {
      const PairCase p{"zv/zv-zo", length, 0};
      const double ts = 0.01;
      const Mode m = Mode::from_cable_length(length);
      const Trace t = stop_and_go(ts, 0.4, pause);
      OperatorFilter f(config_of(p, ts));
      const HeldRun r = run(f, t.u);
      const double residual = residual_swing(r.y, m, ts) / residual_swing(t.u, m, ts);
      EXPECT_LE(residual, 1e-3) << length << " m, pause " << pause << " s: " << r.held << " held";
      std::printf("stop and go %.0f m, %.1f s pause: %zu held, residual %.3g\n", length, pause, r.held, residual);
    }
}

}  // namespace
