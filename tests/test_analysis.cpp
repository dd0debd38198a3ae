#include <cmath>
#include <numbers>
#include <stdexcept>

#include <gtest/gtest.h>

#include "inshape/analysis.hpp"
#include "inshape/families.hpp"

using namespace inshape;

namespace {

// Residual vibration computed a second way: superpose impulse responses of the damped oscillator
// h(t) = exp(-sigma t) sin(wd t)/wd, then read the oscillation amplitude at a time after the last
// impulse from position and velocity, relative to a single unit impulse at t_n (Singer-Seering).
double simulated_vibration(const Shaper& s, double omega, double zeta) {
  const double sigma = zeta * omega, wd = omega * std::sqrt(1 - zeta * zeta);
  const double t = s.duration() + 0.37 / (omega / (2 * std::numbers::pi));  // some time after t_n
  double x = 0.0, v = 0.0;
  for (const Impulse& p : s.impulses()) {
    const double u = t - p.time;
    x += p.amplitude * std::exp(-sigma * u) * std::sin(wd * u) / wd;
    v += p.amplitude * std::exp(-sigma * u) * (std::cos(wd * u) - sigma * std::sin(wd * u) / wd);
  }
  // For x = (C/wd) e^{-sigma u} sin(wd u + phi): C e^{-sigma u} = sqrt((wd x)^2 + (v + sigma x)^2).
  const double c = std::hypot(wd * x, v + sigma * x) * std::exp(sigma * (t - s.duration()));
  return c;
}

}  // namespace

TEST(Analysis, ResidualVibrationAgreesWithSimulatedOscillator) {
  for (double zeta : {0.0, 0.05, 0.2}) {
    const Mode m(0.9, zeta);
    for (const Shaper& s : {zv(m), ei(m), um_zvd(m), zv(m).convolve(ei(Mode(2.3, zeta)))}) {
      for (double r : {0.5, 0.93, 1.0, 1.4, 2.7}) {
        const double omega = m.omega() * r;
        EXPECT_NEAR(residual_vibration(s, m.frequency_hz() * r, zeta), simulated_vibration(s, omega, zeta), 1e-12)
            << "zeta " << zeta << " r " << r;
      }
    }
  }
}

TEST(Analysis, ZvTypeClosedFormOfTheSensitivityCurve) {
  // Undamped ZV-D^(n-1): V = |cos(pi r / 2)|^n (docs/theory.md).
  const Mode m(1.0);
  for (int n = 1; n <= 3; ++n) {
    const Shaper s = zv_dn(m, n - 1);
    for (double r = 0.05; r < 3.0; r += 0.0537)
      EXPECT_NEAR(residual_vibration(s, m.frequency_hz() * r, 0.0), std::pow(std::abs(std::cos(std::numbers::pi * r / 2)), n), 1e-13);
  }
}

TEST(Analysis, InsensitivityMatchesClosedFormToRootFindingPrecision) {
  // I = (4/pi) asin(Vtol^(1/n)) for undamped ZV-type shapers.
  const Mode m(2.0);
  for (int n = 1; n <= 3; ++n) {
    for (double vtol : {0.01, 0.05, 0.2}) {
      const Insensitivity band = insensitivity(zv_dn(m, n - 1), m, vtol);
      EXPECT_NEAR(band.width, 4 / std::numbers::pi * std::asin(std::pow(vtol, 1.0 / n)), 1e-6);
      EXPECT_FALSE(band.upper_capped);
      EXPECT_NEAR(band.lower_hz + band.upper_hz, 2 * m.frequency_hz(), 1e-6);  // symmetric
    }
  }
}

TEST(Analysis, BandEdgesSitOnVtol) {
  const Mode m(0.5, 0.1);
  const Shaper s = ei(m);
  const Insensitivity band = insensitivity(s, m, 0.05);
  const double w = 1.0;  // residual_vibration takes Hz
  EXPECT_NEAR(residual_vibration(s, w * band.lower_hz, 0.1), 0.05, 1e-7);
  EXPECT_NEAR(residual_vibration(s, w * band.upper_hz, 0.1), 0.05, 1e-7);
  EXPECT_GT(residual_vibration(s, w * band.upper_hz * (1 + 1e-5), 0.1), 0.05);
  EXPECT_GT(residual_vibration(s, w * band.lower_hz * (1 - 1e-5), 0.1), 0.05);
  // EI: V = Vtol exactly at the design frequency, still inside the band.
  EXPECT_LT(band.lower_hz, 0.5);
  EXPECT_GT(band.upper_hz, 0.5);
}

TEST(Analysis, NoBandWhenTheModeItselfVibrates) {
  const Mode m(1.0);
  const Insensitivity band = insensitivity(zv(Mode(1.3)), m, 0.05);
  EXPECT_EQ(band.width, 0.0);
}

TEST(Analysis, SeedZvZoCoefficientsTypedIn) {
  // Seed eq 6: A = [0.8164, 1, -0.8164], t = [0, 0.6451, 0.7902] tau. Paper: xbar+ = 0, I(5%) = 0.03.
  const double a[] = {0.8164, 1.0, -0.8164}, t[] = {0.0, 0.6451, 0.7902};
  const Shaper s(a, t);
  const ShaperReport r = report(s, Mode(1.0));
  EXPECT_NEAR(r.normalized_overtravel, 0.0, 1e-4);
  EXPECT_NEAR(r.insensitivity_5pct.width, 0.03, 0.003);
  EXPECT_LT(r.residual_vibration_at_design, 1e-4);  // 4-digit coefficients
  EXPECT_NEAR(r.max_partial_sum, 1.8164, 1e-12);
}

TEST(Analysis, VectorizedMatchesScalarAndCurves) {
  const Mode m(1.0, 0.05);
  const Shaper s = zvd(m);
  const std::vector<double> f{0.5, 1.0, 1.5};
  const std::vector<double> v = residual_vibration(s, f, 0.05);
  for (std::size_t i = 0; i < f.size(); ++i)
    EXPECT_DOUBLE_EQ(v[i], residual_vibration(s, f[i], 0.05));
  // Every overload in Hz: ZV on 2 Hz is zero at 2 (not at 2 rad/s), as the Mode overload says.
  EXPECT_LT(residual_vibration(zv(Mode(2.0)), 2.0, 0.0), 1e-15);
  EXPECT_EQ(residual_vibration(zv(Mode(2.0)), 3.0, 0.0), residual_vibration(zv(Mode(2.0)), Mode(3.0)));
  EXPECT_EQ(residual_vibration(zv(Mode(2.0)), 3.0, 0.0), residual_vibration(zv(Mode(2.0)), std::vector<double>{3.0}, 0.0)[0]);
  const SensitivityCurve c = frequency_sensitivity(s, 0.5, 1.5, 101, 0.05);
  ASSERT_EQ(c.parameter.size(), 101u);
  EXPECT_DOUBLE_EQ(c.parameter[50], 1.0);
  EXPECT_LT(c.vibration[50], 1e-15);
  const SensitivityCurve d = damping_sensitivity(s, 0.0, 0.3, 31, 1.0);
  EXPECT_NEAR(d.parameter[5], 0.05, 1e-15);
  EXPECT_LT(d.vibration[5], 1e-15);
  EXPECT_GT(d.vibration[30], 0.01);  // the damping error shows
}

TEST(Analysis, Report) {
  const Mode m = Mode::from_cable_length(5.0);
  const ShaperReport r = report(zv(m), m, 0.1);
  EXPECT_NEAR(r.duration_periods, 0.5, 1e-14);
  EXPECT_NEAR(r.normalized_overtravel, 0.25, 1e-14);
  EXPECT_NEAR(r.insensitivity.width, 4 / std::numbers::pi * std::asin(0.1), 1e-6);
  EXPECT_NEAR(r.insensitivity_5pct.width, 0.0637, 1e-4);
}

TEST(Analysis, RejectsBadInput) {
  const Shaper s = zv(Mode(1.0));
  EXPECT_THROW(residual_vibration(s, 0.0, 0.0), std::invalid_argument);
  EXPECT_THROW(residual_vibration(s, 1.0, 1.0), std::invalid_argument);
  EXPECT_THROW(residual_vibration(s, std::vector<double>{1.0, NAN}, 0.0), std::invalid_argument);
  EXPECT_THROW(insensitivity(s, Mode(1.0), 0.0), std::invalid_argument);
  EXPECT_THROW(insensitivity(s, Mode(1.0), 1.0), std::invalid_argument);
  EXPECT_THROW(frequency_sensitivity(s, 2.0, 1.0, 10, 0.0), std::invalid_argument);
  EXPECT_THROW(frequency_sensitivity(s, 0.5, 1.0, 1, 0.0), std::invalid_argument);
  EXPECT_THROW(damping_sensitivity(s, 0.2, 0.1, 10, 1.0), std::invalid_argument);
}
