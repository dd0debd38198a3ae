#include <cmath>
#include <complex>
#include <sstream>

#include <gtest/gtest.h>

#include "inshape/command.hpp"
#include "inshape/families.hpp"

using namespace inshape;

TEST(Command, TrapezoidValuesAndExactPosition) {
  const VelocityProfile p = VelocityProfile::trapezoid(1.0, 0.35, 2.0, 30.0);
  EXPECT_DOUBLE_EQ(p.velocity(0.5), 0.0);
  EXPECT_DOUBLE_EQ(p.velocity(2.0), 0.175);
  EXPECT_DOUBLE_EQ(p.velocity(10.0), 0.35);
  EXPECT_DOUBLE_EQ(p.velocity(31.0), 0.175);
  EXPECT_DOUBLE_EQ(p.velocity(40.0), 0.0);
  EXPECT_NEAR(p.position(100.0), 0.35 * 29.0, 1e-12);
  EXPECT_NEAR(p.position(100.0) - p.position(30.0), 0.35 * 2.0 / 2, 1e-12);  // unshaped overtravel V Tr / 2
  EXPECT_NEAR(VelocityProfile::trapezoid_accel(0.0, 0.35, 0.7, 10.0).points()[1].time, 0.5, 1e-15);
  const VelocityProfile s = VelocityProfile::step(2.0, 1.0);
  EXPECT_DOUBLE_EQ(s.velocity(1.999), 0.0);
  EXPECT_DOUBLE_EQ(s.velocity(2.0), 1.0);
}

TEST(Command, ShapedOvertravelIsSeedEquation1) {
  const Mode crane = Mode::from_cable_length(5.0);
  const double v = 0.35;
  for (double ramp : {0.0, 0.5, 1.5, 3.0}) {
    const VelocityProfile cmd = VelocityProfile::trapezoid(0.0, v, ramp, 30.0);
    for (const Shaper& s : {zv(crane), ei(crane), zvd(crane)}) {
      const VelocityProfile shaped = shape(cmd, s);
      const double overtravel = shaped.position(200.0) - shaped.position(30.0);
      EXPECT_NEAR(overtravel, v * ramp / 2 + s.overtravel(v), 1e-12) << "ramp " << ramp;
    }
  }
}

TEST(Command, DualShapingSplitsReversals) {
  // +1 -> -1 in one ramp: the half to zero is decelerating, the rest accelerating.
  const VelocityProfile cmd({{0.0, 0.0}, {0.0, 1.0}, {5.0, 1.0}, {7.0, -1.0}});
  const Shaper delay_accel({{1.0, 0.0}});
  const Shaper delay_decel({{0.5, 0.0}, {0.5, 1.0}});
  const VelocityProfile out = shape_dual(cmd, delay_accel, delay_decel);
  // Only the decelerating half (5..6 s) is averaged with its 1 s delayed copy.
  EXPECT_NEAR(out.velocity(5.5), 0.5 * (0.5 + 1.0), 1e-12);
  // At 6.5 s: accelerating part A = 1 - 0.5, decelerating part D(6.5) = -1 and D(5.5) = -0.5.
  EXPECT_NEAR(out.velocity(6.5), 0.5 + 0.5 * -1.0 + 0.5 * -0.5, 1e-12);
  EXPECT_NEAR(out.velocity(20.0), -1.0, 1e-12);
}

TEST(Command, ProfileRejectsBadPoints) {
  EXPECT_THROW(VelocityProfile({}), std::invalid_argument);
  EXPECT_THROW(VelocityProfile({{0.0, NAN}}), std::invalid_argument);
  EXPECT_THROW(VelocityProfile({{1.0, 0.0}, {0.5, 1.0}}), std::invalid_argument);
  EXPECT_THROW(VelocityProfile::trapezoid(0.0, 1.0, 2.0, 1.0), std::invalid_argument);
  EXPECT_THROW(VelocityProfile::trapezoid(0.0, 1.0, -1.0, 10.0), std::invalid_argument);
  EXPECT_THROW(convolve_samples(std::vector<double>{1.0}, zv(Mode(1.0)), 0.3), std::invalid_argument);
}
