#include <cmath>
#include <numbers>
#include <stdexcept>

#include <gtest/gtest.h>

#include "inshape/mode.hpp"

using inshape::Mode;

TEST(Mode, FrequencyPeriodAndDamping) {
  const Mode m(0.5, 0.1);
  EXPECT_DOUBLE_EQ(m.omega(), std::numbers::pi);
  EXPECT_DOUBLE_EQ(m.period(), 2.0);
  EXPECT_DOUBLE_EQ(m.damped_period(), 2.0 / std::sqrt(1 - 0.01));
  EXPECT_DOUBLE_EQ(m.damped_omega(), std::numbers::pi * std::sqrt(0.99));
  EXPECT_DOUBLE_EQ(m.decay_per_half_period(), std::exp(-0.1 * std::numbers::pi / std::sqrt(0.99)));
  EXPECT_DOUBLE_EQ(Mode::from_period(4.0).frequency_hz(), 0.25);
}

TEST(Mode, PendulumForm) {
  // The paper's 5 m crane: f = sqrt(g/L)/(2 pi) = 0.22289 Hz, period 4.486 s.
  const Mode crane = Mode::from_cable_length(5.0);
  EXPECT_NEAR(crane.frequency_hz(), std::sqrt(9.80665 / 5.0) / (2 * std::numbers::pi), 1e-15);
  EXPECT_NEAR(crane.period(), 4.48647, 1e-5);
  // Overridable gravity: on the Moon the same pendulum is slower.
  EXPECT_NEAR(Mode::from_cable_length(5.0, 0.0, 1.625).period(), 2 * std::numbers::pi * std::sqrt(5.0 / 1.625), 1e-12);
}

TEST(Mode, RejectsBadInput) {
  EXPECT_THROW((Mode{0.0}), std::invalid_argument);
  EXPECT_THROW((Mode{-1.0}), std::invalid_argument);
  EXPECT_THROW((Mode{NAN}), std::invalid_argument);
  EXPECT_THROW((Mode{INFINITY}), std::invalid_argument);
  EXPECT_THROW((Mode{1.0, 1.0}), std::invalid_argument);
  EXPECT_THROW((Mode{1.0, -0.01}), std::invalid_argument);
  EXPECT_THROW((Mode{1.0, NAN}), std::invalid_argument);
  EXPECT_THROW(Mode::from_cable_length(0.0), std::invalid_argument);
  EXPECT_THROW(Mode::from_cable_length(5.0, 0.0, -9.8), std::invalid_argument);
  EXPECT_THROW(Mode::from_period(-2.0), std::invalid_argument);
  try {
    Mode(1.0, 1.5);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("damping ratio must be in [0, 1)"), std::string::npos) << e.what();
  }
}
