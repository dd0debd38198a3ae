// The core's stream and batch shaping with designed shapers (Zero Overtravel, Specified
// Insensitivity: inshape::design), where the closed-form fit (zv_zo, Table I) is not exact enough:
// a design-layer test, linking inshape::design (and so core) only. The core's own tests
// (test_mode, test_command, test_filter) link inshape::core alone.
#include <cmath>
#include <optional>
#include <random>

#include <gtest/gtest.h>

#include "inshape/analysis.hpp"
#include "inshape/command.hpp"
#include "inshape/families.hpp"
#include "inshape/filter.hpp"
#include "inshape/named_designs.hpp"

using namespace inshape;

namespace {

const Mode kCrane = Mode::from_cable_length(5.0);
constexpr double kTs = 0.01;

std::vector<FilterOutput> run(OperatorFilter& f, const std::vector<double>& u) {
  std::vector<FilterOutput> out(u.size());
  for (std::size_t k = 0; k < u.size(); ++k) f.update(u[k], out[k]);
  return out;
}

// A random operator trace: holds, ramps, reversals and sudden stops (as in test_filter.cpp).
std::vector<double> operator_trace(unsigned seed, std::size_t n) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> level(-0.35, 0.35), hold(0.5, 8.0);
  std::vector<double> u;
  double v = 0.0;
  while (u.size() < n) {
    const double target = rng() % 4 == 0 ? 0.0 : level(rng);
    const int ramp = static_cast<int>(rng() % 120);
    for (int i = 1; i <= ramp; ++i) u.push_back(v + (target - v) * i / ramp);
    v = target;
    for (int i = 0; i < static_cast<int>(hold(rng) / kTs); ++i) u.push_back(v);
  }
  u.resize(n);
  for (int i = 0; i < 3000; ++i) u.push_back(0.0);  // let everything finish
  return u;
}

// The seed's literal policy: these tests compare with the batch dual convolution (command.hpp), which
// implements it.
FilterConfig dual_config(const Shaper& accel, const Shaper& decel, ChangePolicy policy = ChangePolicy::kPaper) {
  FilterConfig c;
  c.policy = policy;
  c.sample_period = kTs;
  c.mode = kCrane;
  c.accel_shaper = accel;
  c.decel_shaper = decel;
  return c;
}

}  // namespace

// Moved from test_mode.cpp (Mode.FrequencyRangeEndsWorkAndOutsideIsNamed): the designer works at
// both ends of the accepted frequency range.
TEST(Mode, DesignedZvZoAtFrequencyRangeEnds) {
  for (const double f : {inshape::kMinFrequencyHz, inshape::kMaxFrequencyHz}) {
    const inshape::Shaper zo = inshape::design_zv_zo(Mode(f, 0.1)).shaper;
    EXPECT_LT(inshape::residual_vibration(zo, Mode(f, 0.1)), 1e-9) << f;
  }
}

TEST(Command, DualShapingWithZoStopsWhereUnshapedDoes) {
  const Mode crane = Mode::from_cable_length(5.0);
  const Shaper accel = zv(crane), decel = design_zv_zo(crane).shaper;
  for (double ramp : {0.0, 0.7, 2.0}) {
    const VelocityProfile cmd = VelocityProfile::trapezoid(0.0, 0.35, ramp, 30.0);
    const VelocityProfile shaped = shape_dual(cmd, accel, decel);
    EXPECT_NEAR(shaped.position(200.0) - shaped.position(30.0), 0.35 * ramp / 2, 1e-12);
    // In absolute terms it ends short of the unshaped command by the lag of the shaped acceleration.
    EXPECT_NEAR(shaped.position(200.0), cmd.position(200.0) - accel.overtravel(0.35), 1e-12);
    // The shaped deceleration briefly reverses (seed IV-A).
    double lowest = 0.0;
    for (double t = 30.0; t < 36.0; t += 0.001) lowest = std::min(lowest, shaped.velocity(t));
    EXPECT_LT(lowest, ramp == 0.0 ? -0.8 * 0.35 : -0.01) << ramp;  // a step stop reverses to -0.8164 V
  }
}



TEST(Filter, StreamingEqualsBatchDualMode) {
  const Shaper accel = zv(kCrane), decel = design_si_zo(kCrane, 0.06).shaper;
  OperatorFilter f(dual_config(accel, decel));
  const std::vector<double> u = operator_trace(2, 30000);
  const std::vector<FilterOutput> out = run(f, u);
  const std::vector<double> batch = convolve_samples_dual(u, accel.digitized(kTs, kCrane), decel.digitized(kTs, kCrane), kTs);
  double err = 0.0;
  for (std::size_t k = 0; k < u.size(); ++k) err = std::max(err, std::abs(out[k].velocity - batch[k]));
  EXPECT_LT(err, 1e-12);
}



TEST(Filter, StopNowOvertravel) {
  // Hold 0.35 m/s, then release: seed eq 1 with the deceleration shaper.
  std::vector<double> u(6000, 0.35);
  for (int i = 0; i < 50; ++i) u[static_cast<std::size_t>(i)] = 0.35 * (i + 1) / 50.0;
  const std::size_t stop = 4000;
  for (std::size_t k = stop; k < u.size(); ++k) u[k] = 0.0;
  auto overtravel = [&](const FilterConfig& c) {
    OperatorFilter f(c);
    const std::vector<FilterOutput> out = run(f, u);
    return out.back().position - out[stop - 1].position;
  };
  FilterConfig unshaped = dual_config(Shaper({{1.0, 0.0}}), Shaper({{1.0, 0.0}}));
  const double base = overtravel(unshaped);
  EXPECT_NEAR(base, 0.0, 1e-12);  // a step release on the sample grid stops at once
  EXPECT_NEAR(overtravel(dual_config(zv(kCrane), design_zv_zo(kCrane).shaper)), base, 1e-12);
  const Shaper zvd_digital = zvd(kCrane).digitized(kTs, kCrane);
  EXPECT_NEAR(overtravel(dual_config(zv(kCrane), zvd(kCrane))), 0.35 * zvd_digital.first_moment(), 1e-12);
  FilterConfig estop = dual_config(zv(kCrane), zv(kCrane));
  estop.decel_shaper.reset();
  estop.estop = true;
  EXPECT_NEAR(overtravel(estop), base, 1e-12);
}



TEST(Filter, PredictedStopIsWhereItStops) {
  const std::vector<double> u = operator_trace(7, 6000);
  for (int variant : {0, 1, 2}) {
    const bool dual = variant > 0;
    FilterConfig c = dual_config(zv(kCrane), design_zv_zo(kCrane).shaper,
                                 variant == 2 ? ChangePolicy::kBalanced : ChangePolicy::kPaper);
    if (!dual) c.decel_shaper.reset();
    OperatorFilter f(c);
    FilterOutput o;
    for (std::size_t k = 0; k < u.size(); ++k) {
      f.update(u[k], o);
      if (k % 997 == 500) {
        if (k == 2494) {
          std::optional<Shaper> decel;
          if (dual) decel = design_zv_zo(kCrane.with_frequency(0.25)).shaper;
          f.retune(f.prepare(zv(kCrane.with_frequency(0.25)), decel, kCrane.with_frequency(0.25)));
        }
        OperatorFilter released = f;  // the operator lets go now
        FilterOutput r;
        for (int i = 0; i < 2000; ++i) released.update(0.0, r);
        // Counting the retune just handed over (it starts at the next update).
        EXPECT_NEAR(f.predicted_stop(), r.position, 1e-9) << "k " << k << " variant " << variant;
        if (k != 2494) {
          EXPECT_NEAR(o.predicted_stop, r.position, 1e-9) << "k " << k << " variant " << variant;
        }
      }
    }
  }
}

