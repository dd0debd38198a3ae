// Crane models and the paper's metrics, checked against theory (seed eq 1, Figs. 7 and 9).
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "inshape/analysis.hpp"
#include "inshape/crane.hpp"
#include "inshape/design.hpp"
#include "inshape/families.hpp"
#include "inshape/metrics.hpp"
#include "inshape/spec.hpp"

using namespace inshape;

namespace {
const CraneParameters kCrane{};  // the seed's 5 m, 0.35 m/s crane
const Mode kMode = pendulum_mode(kCrane);
}  // namespace

TEST(Crane, LinearModelIsExact) {
  // A velocity step V excites d(t) = -(V/w) sin(w t), exactly (undamped).
  SimulationOptions o;
  o.end_time = 20.0;
  const double w = std::sqrt(kCrane.gravity / kCrane.cable_length);
  double worst = 0.0;
  simulate(kCrane, CraneModel::kLinear, VelocityProfile::step(0.0, 0.35), o, [&](const Sample& s) {
    worst = std::max(worst, std::abs((s.payload_x - s.trolley_x) + 0.35 / w * std::sin(w * s.t)));
    EXPECT_NEAR(s.trolley_x, 0.35 * s.t, 1e-9);
  });
  EXPECT_LT(worst, 1e-12);
}

TEST(Crane, OvertravelMatchesSeedEquation1) {
  const double v = kCrane.max_velocity, tau = kMode.period();
  for (double ramp : {0.0, 0.8, 2.0, 3.0}) {
    Scenario sc;
    sc.ramp_time = ramp;
    const double unshaped = run_scenario(sc).trolley_overtravel_final;
    EXPECT_NEAR(unshaped, v * ramp / 2, 1e-10) << ramp;
    for (const auto& [name, extra] : {std::pair{"zv", 0.25 * v * tau}, std::pair{"zvd", 0.5 * v * tau},
                                      std::pair{"ei", 0.5 * v * tau}, std::pair{"zv-zo", 0.0}, std::pair{"estop", 0.0}}) {
      const SweepCase c = sweep_case(name, kMode);
      sc.accel = c.accel, sc.decel = c.decel;
      EXPECT_NEAR(run_scenario(sc).trolley_overtravel_final, unshaped + extra, 1e-9) << name << " ramp " << ramp;
    }
    sc.accel = sc.decel = design_si_zo(kMode, 0.06).shaper;  // any shaper: V sum A_i t_i
    EXPECT_NEAR(run_scenario(sc).trolley_overtravel_final, unshaped + sc.decel->overtravel(v), 1e-9);
  }
}

TEST(Crane, ZvZoPayloadOvershootBelowUnshaped) {
  // Seed Fig. 9(b): the ZV-ZO maximum payload overshoot stays below the unshaped one.
  for (double ramp = 0.0; ramp <= 3.0; ramp += 0.5) {
    Scenario sc;
    sc.ramp_time = ramp;
    const double unshaped = run_scenario(sc).payload_overshoot_max;
    const SweepCase c = sweep_case("zv-zo", kMode);
    sc.accel = c.accel, sc.decel = c.decel;
    const Metrics zo = run_scenario(sc);
    EXPECT_LT(zo.payload_overshoot_max, unshaped) << ramp;
    EXPECT_LT(zo.residual_amplitude, 1e-6);
    EXPECT_NEAR(zo.payload_offset_final, zo.trolley_overtravel_final, 1e-6);  // no swing left
  }
}

TEST(Crane, ResidualSwingMatchesAnalysisTwoWays) {
  // A step shaped by a ZV tuned 15 % off: the swing amplitude is (V/w) V(shaper) (analysis.hpp).
  const Mode wrong = kMode.with_frequency(kMode.frequency_hz() * 1.15);
  const Shaper s = zv(wrong);
  SimulationOptions o;
  o.end_time = 30.0;
  const VelocityProfile cmd = shape(VelocityProfile::step(0.0, 0.35), s);
  double amplitude = 0.0;
  simulate(kCrane, CraneModel::kLinear, cmd, o, [&](const Sample& x) {
    if (x.t > s.duration()) amplitude = std::max(amplitude, std::abs(x.payload_x - x.trolley_x));
  });
  const double w = kMode.omega();
  EXPECT_NEAR(amplitude, 0.35 / w * residual_vibration(s, kMode), 1e-6 * amplitude);
  EXPECT_GT(amplitude, 0.01);
}

TEST(Crane, NonlinearAgreesWithLinearAtSmallAnglesAndConservesEnergy) {
  CraneParameters small = kCrane;
  small.max_velocity = 0.005;
  SimulationOptions o;
  o.end_time = 40.0;
  o.output_period = 0.001;
  const VelocityProfile cmd = VelocityProfile::trapezoid(0.0, 0.005, 0.3, 10.0);
  const std::vector<Sample> lin = simulate(small, CraneModel::kLinear, cmd, o);
  const std::vector<Sample> non = simulate(small, CraneModel::kNonlinear, cmd, o);
  ASSERT_EQ(lin.size(), non.size());
  double peak = 0.0, diff = 0.0;
  for (std::size_t i = 0; i < lin.size(); ++i) {
    peak = std::max(peak, std::abs(lin[i].payload_x - lin[i].trolley_x));
    diff = std::max(diff, std::abs(lin[i].payload_x - non[i].payload_x));
    EXPECT_NEAR(lin[i].trolley_x, non[i].trolley_x, 1e-12);
  }
  EXPECT_LT(diff, 1e-3 * peak);  // O(theta^2) apart; theta ~ 1e-3 rad
  // Undamped, after the command: E = g L (1 - cos th) + (L th')^2 / 2 stays constant.
  const std::vector<Sample> big = simulate(kCrane, CraneModel::kNonlinear, VelocityProfile::trapezoid(0.0, 0.8, 0.0, 5.0), o);
  auto energy = [&](std::size_t i) {
    const double dth = (big[i + 1].angle - big[i - 1].angle) / (2 * o.output_period);
    return kCrane.gravity * kCrane.cable_length * (1 - std::cos(big[i].angle)) + 0.5 * std::pow(kCrane.cable_length * dth, 2);
  };
  const double e0 = energy(6000), e1 = energy(39000);
  EXPECT_GT(e0, 1e-3);
  EXPECT_NEAR(e1, e0, 1e-6 * e0);
}

TEST(Crane, HoistingProfile) {
  SimulationOptions o;
  o.end_time = 30.0;
  const VelocityProfile cmd = VelocityProfile::trapezoid(0.0, 0.35, 0.5, 10.0);
  o.cable_length_profile = VelocityProfile({{0.0, 5.0}});
  const std::vector<Sample> constant = simulate(kCrane, CraneModel::kNonlinear, cmd, o);
  o.cable_length_profile.reset();
  const std::vector<Sample> plain = simulate(kCrane, CraneModel::kNonlinear, cmd, o);
  for (std::size_t i = 0; i < plain.size(); i += 97) EXPECT_NEAR(constant[i].angle, plain[i].angle, 1e-9);
  // Hoisting up (5 m -> 3 m over 10 s) raises the frequency: a ZV tuned for 5 m leaves swing.
  o.cable_length_profile = VelocityProfile({{0.0, 5.0}, {10.0, 3.0}});
  const std::vector<Sample> hoisted = simulate(kCrane, CraneModel::kNonlinear, shape(cmd, zv(kMode)), o);
  double late = 0.0;
  for (const Sample& s : hoisted) if (s.t > 20) late = std::max(late, std::abs(s.angle));
  EXPECT_GT(late, 1e-3);
  EXPECT_TRUE(std::isfinite(hoisted.back().payload_x));
  EXPECT_THROW(simulate(kCrane, CraneModel::kLinear, cmd, o), std::invalid_argument);
}

TEST(Crane, DoublePendulumNeedsATwoModeShaper) {
  CraneParameters c = kCrane;
  c.hook_mass = 1.0, c.payload_mass = 5.0, c.rigging_length = 1.0;
  const auto [low, high] = double_pendulum_modes(c);
  EXPECT_LT(low.frequency_hz(), kMode.frequency_hz());
  EXPECT_GT(high.frequency_hz(), 0.4);
  // A tiny payload: the modes tend to the hook's pendulum and the rigging's pendulum.
  CraneParameters light = c;
  light.payload_mass = 1e-9;
  const auto [l1, l2] = double_pendulum_modes(light);
  EXPECT_NEAR(l1.frequency_hz(), kMode.frequency_hz(), 1e-6);
  EXPECT_NEAR(l2.frequency_hz(), std::sqrt(9.80665 / 1.0) / (2 * std::numbers::pi), 1e-6);
  Scenario sc;
  sc.crane = c;
  sc.model = CraneModel::kDoublePendulum;
  sc.accel = sc.decel = zv(low).convolve(zv(high));
  EXPECT_LT(run_scenario(sc).residual_amplitude, 1e-9);
  sc.accel = sc.decel = zv(low);
  EXPECT_GT(run_scenario(sc).residual_amplitude, 1e-4);  // the high mode swings on
}

TEST(Crane, SweepAndBadInput) {
  Scenario base;
  std::vector<SweepCase> cases;
  for (const char* spec : {"unshaped", "estop", "zv", "ei", "zv-zo"}) cases.push_back(sweep_case(spec, kMode));
  const std::vector<SweepRow> rows = sweep(base, {0.0, 1.0}, cases);
  ASSERT_EQ(rows.size(), 10u);
  EXPECT_EQ(rows[3].shaper, "ei");
  EXPECT_EQ(rows[7].ramp_time, 1.0);
  EXPECT_THROW(sweep_case("bogus", kMode), std::invalid_argument);
  Scenario bad;
  bad.ramp_time = -1;
  EXPECT_THROW(run_scenario(bad), std::invalid_argument);
  bad = Scenario{};
  bad.crane.cable_length = 0.0;
  EXPECT_THROW(run_scenario(bad), std::invalid_argument);
  bad = Scenario{};
  bad.settle_time = 1.0;
  bad.accel = bad.decel = ei3(kMode);
  EXPECT_THROW(run_scenario(bad), std::invalid_argument);
}

// Issue 11: Scenario::progress reports the fraction of the simulated time, rising to 1, about a
// hundred times a run whatever its length, and the metrics are the same with or without it.
TEST(Crane, ScenarioProgressReportsTheSimulatedFraction) {
  for (CraneModel model : {CraneModel::kLinear, CraneModel::kNonlinear}) {
    Scenario sc;
    sc.model = model;
    sc.settle_time = 200.0;
    sc.accel = sc.decel = zv(pendulum_mode(sc.crane));
    const Metrics quiet = run_scenario(sc);
    std::vector<double> seen;
    sc.progress = [&](double f) { seen.push_back(f); };
    const Metrics m = run_scenario(sc);
    EXPECT_EQ(m.trolley_overtravel_final, quiet.trolley_overtravel_final);
    EXPECT_EQ(m.residual_amplitude, quiet.residual_amplitude);
    ASSERT_GE(seen.size(), 50u);
    EXPECT_LE(seen.size(), 102u);
    EXPECT_EQ(seen.front(), 0.0);
    EXPECT_GE(seen.back(), 0.99);
    EXPECT_LE(seen.back(), 1.0);
    for (std::size_t i = 1; i < seen.size(); ++i) EXPECT_GT(seen[i], seen[i - 1]);
  }
}

// Finding 44: the stored simulations are bounded in memory (kMaxStoredSamples) before a sample is
// simulated, with the options and what would fit named; so is a scenario that keeps its trajectory.
TEST(Simulation, StoredOutputIsBoundedInMemory) {
  const CraneParameters crane;
  const VelocityProfile cmd = VelocityProfile::trapezoid(0, 0.35, 1, 5);
  SimulationOptions o;
  o.output_period = 1e-7;
  try {
    simulate(crane, CraneModel::kLinear, cmd, o);
    FAIL() << "8e8 samples were stored";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()),
              "output_period: end_time 80 s / output_period 1e-07 s = 8e+08 output samples to store, at most 1e+07 (0.4 GB): "
              "an output_period >= 8e-06 s for this end_time, or an end_time <= 1 s for this output_period");
  }
  o.output_period = 8e-6;  // 1e7 samples: allowed (checked only: the run itself is not needed here)
  o.end_time = 0.01;       // ... and a short one runs
  EXPECT_EQ(simulate(crane, CraneModel::kLinear, cmd, o).size(), 1251u);
  Scenario sc;
  sc.crane = crane;
  sc.output_period = 1e-7;
  sc.keep_trajectory = true;
  EXPECT_THROW(run_scenario(sc), std::invalid_argument);
  sc.keep_trajectory = false;  // streamed into the metrics: 8e8 samples are within the time bound 1e9
  sc.output_period = 1e-11;
  EXPECT_THROW(run_scenario(sc), std::invalid_argument);
}
