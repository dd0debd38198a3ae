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
// 12 m (ZV / ZV-ZO, 10 ms; docs/operator-input.md), the target is <= 10 %.
TEST(ShapedHold, ARampedSlowDownToCreepLeavesNoSwayOfItsOwn) {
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
        // ZV and ZVD are zero-vibration at the mode: what is left is the digitized shapers' own
        // (1e-8 - 1e-5 of the unshaped command's here; the unshaped hold left 0.04 - 0.23). A pulse
        // that were not shaped, or shaped by the wrong taps, would leave its size times the mode's
        // response. EI is designed to leave its tolerance (5 %) at the mode, so a pulse through it
        // leaves 5 % of its own size: measured 0.029 - 0.037 (the unshaped hold: 0.029 - 0.063).
        EXPECT_LE(residual, p.pair == 2 ? 0.05 : 1e-3) << what << ": " << r.held << " held samples";
        if (r.held > 0) ++cases_held;
        std::printf("%s: %zu held samples, residual %.3g of the unshaped command's\n", what.c_str(), r.held, residual);
      }
  // The test is about the hold: most of these cases must need it (measured: all 24).
  EXPECT_GE(cases_held, 12u);
}

// Released while a held sample's pulse is still in flight (its later taps are up to the
// acceleration shaper's duration ahead), the predicted stop is where the run to rest ends.
TEST(ShapedHold, ThePredictedStopCountsThePulsesInFlight) {
  const PairCase p{"zv/zv-zo 5 m", 5.0, 0};
  const double ts = 0.01;
  const Trace t = slow_to_creep(ts, 0.5, 0.1, 1.0);
  OperatorFilter f(config_of(p, ts));
  OperatorFilter g(config_of(p, ts));
  const HeldRun whole = run(g, t.u);
  ASSERT_GT(whole.held, 20u);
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
