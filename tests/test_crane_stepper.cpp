// The real-time crane stepper (crane_stepper.hpp) against the batch nonlinear simulation
// (crane.hpp simulate, kNonlinear: adaptive dopri5 on the same equation), tick by tick.
#include <cmath>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include "inshape/crane.hpp"
#include "inshape/crane_stepper.hpp"

using namespace inshape;
using inshape::sim::CraneStepper;

namespace {

// A jittery operator command on a tick grid: ramps up, holds with noise, reverses, stops.
std::vector<double> operator_ticks(std::size_t n) {
  std::vector<double> v(n);
  unsigned seed = 12345;
  for (std::size_t k = 0; k < n; ++k) {
    seed = seed * 1103515245u + 12345u;
    const double noise = 0.02 * (static_cast<double>((seed >> 16) & 0x7fff) / 32767.0 - 0.5);
    const double t = static_cast<double>(k) * 0.01;
    const double base = t < 1.0 ? 0.35 * t : t < 6.0 ? 0.35 : t < 7.0 ? 0.35 - 0.7 * (t - 6.0) : t < 9.0 ? -0.35 : 0.0;
    v[k] = t < 11.0 ? base + noise : 0.0;
  }
  return v;
}

// The same ticks as a VelocityProfile of steps at k dt (zero-order hold), for simulate().
VelocityProfile staircase(const std::vector<double>& v, double dt) {
  std::vector<VelocityPoint> p;
  for (std::size_t k = 0; k < v.size(); ++k) {
    const double t = static_cast<double>(k) * dt;
    if (k > 0) p.push_back({t, v[k - 1]});
    p.push_back({t, v[k]});
  }
  return VelocityProfile(p);
}

}  // namespace

TEST(CraneStepper, StreamingMatchesBatchSimulation) {
  CraneParameters crane;
  crane.cable_length = 4.0;
  crane.damping = 0.02;
  const double dt = 0.01;
  const std::vector<double> v = operator_ticks(1500);
  SimulationOptions o;
  o.output_period = dt;
  o.end_time = dt * static_cast<double>(v.size());
  const std::vector<Sample> batch = simulate(crane, CraneModel::kNonlinear, staircase(v, dt), o);
  ASSERT_EQ(batch.size(), v.size() + 1);
  CraneStepper stepper(crane);
  double worst_x = 0.0, worst_angle = 0.0, peak_angle = 0.0;
  for (std::size_t k = 0; k < v.size(); ++k) {
    const auto& s = stepper.step(v[k], dt);
    const Sample& b = batch[k + 1];  // the state at (k + 1) dt
    ASSERT_NEAR(s.t, b.t, 1e-9);
    worst_x = std::max(worst_x, std::abs(s.payload_x - b.payload_x));
    worst_angle = std::max(worst_angle, std::abs(s.angle - b.angle));
    peak_angle = std::max(peak_angle, std::abs(b.angle));
    EXPECT_NEAR(s.trolley_x, b.trolley_x, 1e-9);
  }
  EXPECT_GT(peak_angle, 0.02);  // the command really swings the payload
  EXPECT_LT(worst_angle, 1e-8);
  EXPECT_LT(worst_x, 1e-7);
}

TEST(CraneStepper, HoistingMatchesBatchCableLengthProfile) {
  CraneParameters crane;
  crane.cable_length = 5.0;
  const double dt = 1.0 / 60;  // a display frame: sub-stepped inside
  const std::size_t n = 900;
  std::vector<double> v(n);
  for (std::size_t k = 0; k < n; ++k) v[k] = k < 60 ? 0.3 : k < 120 ? -0.2 : 0.0;
  // Hoist up at 0.5 m/s from tick 60 to tick 300 (5 m -> 3 m), then pay out at 0.25 m/s to tick 540.
  std::vector<VelocityPoint> length{{0.0, 5.0}, {60 * dt, 5.0}, {300 * dt, 3.0}, {540 * dt, 4.0}};
  SimulationOptions o;
  o.output_period = dt;
  o.end_time = dt * static_cast<double>(n);
  o.cable_length_profile = VelocityProfile(length);
  const std::vector<Sample> batch = simulate(crane, CraneModel::kNonlinear, staircase(v, dt), o);
  CraneStepper stepper(crane);
  double worst = 0.0, without_coriolis = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    stepper.set_hoist_rate(k < 60 ? 0.0 : k < 300 ? -0.5 : k < 540 ? 0.25 : 0.0);
    const auto& s = stepper.step(v[k], dt);
    worst = std::max(worst, std::abs(s.angle - batch[k + 1].angle));
    without_coriolis = std::max(without_coriolis, std::abs(batch[k + 1].angle));
  }
  EXPECT_NEAR(stepper.state().cable_length, 4.0, 1e-9);
  EXPECT_GT(without_coriolis, 0.01);
  EXPECT_LT(worst, 1e-6);
}

TEST(CraneStepper, HoistStopsAtTheLimitAndResetRestores) {
  CraneParameters crane;
  crane.cable_length = 1.0;
  CraneStepper stepper(crane, {1e-3, 0.5, 2.0});
  stepper.set_hoist_rate(-1.0);
  for (int k = 0; k < 100; ++k) stepper.step(0.0, 0.01);
  EXPECT_DOUBLE_EQ(stepper.state().cable_length, 0.5);
  EXPECT_NEAR(stepper.state().payload_y, -0.5, 1e-12);
  stepper.reset();
  EXPECT_EQ(stepper.state().cable_length, 1.0);
  EXPECT_EQ(stepper.state().hoist_rate, 0.0);
  EXPECT_EQ(stepper.state().t, 0.0);
}

TEST(CraneStepper, BadInputNamesIt) {
  CraneParameters crane;
  CraneStepper stepper(crane);
  try {
    stepper.step(0.1, 0.0);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("dt: must be in (0, 10] [s], got 0"), std::string::npos) << e.what();
  }
  EXPECT_THROW(stepper.step(NAN, 0.01), std::invalid_argument);
  EXPECT_THROW(stepper.set_cable_length(0.01), std::invalid_argument);
  crane.cable_length = -1;
  EXPECT_THROW(CraneStepper{crane}, std::invalid_argument);
}
