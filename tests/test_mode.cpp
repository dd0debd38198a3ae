#include <cmath>
#include <numbers>
#include <stdexcept>

#include <gtest/gtest.h>

#include "inshape/analysis.hpp"
#include "inshape/mode.hpp"
#include "inshape/registry.hpp"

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
    EXPECT_NE(std::string(e.what()).find("damping: must be in [0, 1), got 1.5"), std::string::npos) << e.what();
  }
}

// Findings C6/C10: 5e-324 Hz gave "time of impulse 1 must be finite, got -nan" and 1e308 Hz an
// infinite w_n. The accepted range is [kMinFrequencyHz, kMaxFrequencyHz]; at both ends every family
// (the longest, zvdn:n=40, lasts 20.5 periods) and the solved designs give finite impulse times that
// are the same multiples of the period as at 1 Hz, and just outside the ends the message states it.
TEST(Mode, FrequencyRangeEndsWorkAndOutsideIsNamed) {
  for (const char* spec : {"zv", "zvd", "zvdd", "ei", "zvdn:n=40", "zv-zo:fit"}) {
    const inshape::Shaper unit = inshape::family_registry().parse(spec, Mode(1.0));
    for (const double f : {inshape::kMinFrequencyHz, inshape::kMaxFrequencyHz}) {
      const inshape::Shaper s = inshape::family_registry().parse(spec, Mode(f));
      ASSERT_EQ(s.size(), unit.size()) << spec;
      for (std::size_t i = 0; i < s.size(); ++i) {
        ASSERT_TRUE(std::isfinite(s[i].time)) << spec << " at " << f;
        EXPECT_NEAR(s[i].time * f, unit[i].time, 1e-9 * (1 + unit[i].time)) << spec << " at " << f;
      }
    }
  }
  for (const double f : {5e-324, 1e-13, 1e13, 1e308}) {
    try {
      Mode m(f);
      ADD_FAILURE() << f << " accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("frequency_hz: must be in [1e-12, 1e+12] [Hz]"), std::string::npos) << e.what();
    }
  }
  EXPECT_THROW(Mode::from_period(1e13), std::invalid_argument);
  try {
    Mode::from_cable_length(1e30);
    ADD_FAILURE() << "1e30 m accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("cable_length_m: 1e+30 m with gravity"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("outside [1e-12, 1e+12] Hz"), std::string::npos) << e.what();
  }
}
