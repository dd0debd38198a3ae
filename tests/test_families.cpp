// Every family checked by its defining property, never by its coefficients.
#include <cmath>
#include <numbers>
#include <string>

#include <gtest/gtest.h>

#include "inshape/analysis.hpp"
#include "inshape/error.hpp"
#include "inshape/families.hpp"

using namespace inshape;

namespace {

constexpr double kDampings[] = {0.0, 0.05, 0.1, 0.2, 0.3};

// Largest V between the lowest and highest zeros (local minima below 1 %) of the sensitivity curve
// in [0.3, 1.7] x the mode: the humps of an EI-type shaper.
double peak_between_outer_zeros(const Shaper& s, const Mode& m) {
  std::vector<double> r, v;
  for (int i = 0; i <= 14000; ++i) {
    r.push_back(0.3 + 1.4 * i / 14000.0);
    v.push_back(residual_vibration(s, m.frequency_hz() * r.back(), m.damping()));
  }
  std::size_t first = 0, last = 0;
  for (std::size_t i = 1; i + 1 < v.size(); ++i)
    if (v[i] <= v[i - 1] && v[i] <= v[i + 1] && v[i] < 0.01) {
      if (first == 0) first = i;
      last = i;
    }
  double peak = 0.0;
  for (std::size_t i = first; i <= last; ++i) peak = std::max(peak, v[i]);
  return peak;
}

}  // namespace

struct FamilyCase {
  const char* name;
  double expected_v;     // V at the design mode: 0, or vtol for EI-type
  double v_tolerance;    // how exactly that holds (exact solves: 1e-12; published fits: their error)
};

class EveryFamily : public testing::TestWithParam<FamilyCase> {};

TEST_P(EveryFamily, UnitSumAndDesignVibrationOverDamping) {
  const FamilyCase c = GetParam();
  const FamilyInfo& info = family_info(c.name);
  for (double zeta : kDampings) {
    const Mode m(0.8, zeta);
    if (zeta > info.max_damping) {
      EXPECT_THROW(design_family(c.name, m), DesignError) << c.name << " zeta " << zeta;
      continue;
    }
    const Shaper s = design_family(c.name, m);
    EXPECT_NEAR(s.sum(), 1.0, 1e-12) << c.name << " zeta " << zeta;
    EXPECT_EQ(s[0].time, 0.0);
    const double tol = c.v_tolerance;
    EXPECT_NEAR(residual_vibration(s, m), c.expected_v, tol) << c.name << " zeta " << zeta;
  }
}

INSTANTIATE_TEST_SUITE_P(
    Families, EveryFamily,
    testing::Values(FamilyCase{"zv", 0.0, 1e-12}, FamilyCase{"zvd", 0.0, 1e-12}, FamilyCase{"zvdd", 0.0, 1e-12},
                    FamilyCase{"zvdn", 0.0, 1e-12}, FamilyCase{"mzv", 0.0, 1e-12}, FamilyCase{"ei", 0.05, 1e-12},
                    FamilyCase{"ei2", 0.0, 1e-12}, FamilyCase{"ei3", 0.05, 1e-12},
                    FamilyCase{"um-zv", 0.0, 1e-12}, FamilyCase{"um-zvd", 0.0, 1e-12},
                    FamilyCase{"um-ei", 0.05, 1e-12}, FamilyCase{"sna", 0.0, 1e-12}),
    [](const auto& param_info) {
      std::string n = param_info.param.name;
      for (char& ch : n) if (ch == '-') ch = '_';
      return n;
    });

TEST(Families, ZvDnIsBinomialAndHasZeroDerivatives) {
  for (int n : {0, 1, 2, 3, 5}) {
    for (double zeta : {0.0, 0.2}) {
      const Mode m(1.0, zeta);
      const Shaper s = zv_dn(m, n);
      ASSERT_EQ(s.size(), static_cast<std::size_t>(n + 2));
      EXPECT_NEAR(s.duration(), (n + 1) * m.damped_period() / 2, 1e-14);
      // V(r) near the mode behaves like |r - 1|^(n+1): halving the offset divides V by 2^(n+1).
      const double v1 = residual_vibration(s, m.frequency_hz() * 1.02, zeta);
      const double v2 = residual_vibration(s, m.frequency_hz() * 1.01, zeta);
      EXPECT_NEAR(std::log2(v1 / v2), n + 1, 0.05) << "n " << n << " zeta " << zeta;
    }
  }
  EXPECT_THROW(zv_dn(Mode(1.0), -1), std::invalid_argument);
  EXPECT_THROW(zv_dn(Mode(1.0), 41), std::invalid_argument);
}

TEST(Families, UndampedInsensitivityMatchesPublished) {
  const Mode m(1.0);
  EXPECT_NEAR(insensitivity(zv(m), m).width, 0.0637, 1e-4);
  EXPECT_NEAR(insensitivity(zvd(m), m).width, 0.2871, 1e-4);
  EXPECT_NEAR(insensitivity(zvdd(m), m).width, 0.4804, 1e-4);
  EXPECT_NEAR(insensitivity(mzv(m), m).width, 0.1035, 1e-4);
  EXPECT_NEAR(insensitivity(ei(m), m).width, 0.3994, 1e-4);
  EXPECT_NEAR(insensitivity(ei2(m), m).width, 0.7245, 1e-4);
  EXPECT_NEAR(insensitivity(ei3(m), m).width, 0.9639, 1e-4);
  EXPECT_NEAR(insensitivity(um_zv(m), m).width, 0.0551, 1e-4);
}

TEST(Families, UndampedNormalizedOvertravel) {
  const Mode m(0.3);  // tau = 3.33 s: xbar+ must not depend on the frequency
  const double tau = m.period();
  EXPECT_NEAR(zv(m).normalized_overtravel(tau), 0.25, 1e-12);
  EXPECT_NEAR(zvd(m).normalized_overtravel(tau), 0.5, 1e-12);
  EXPECT_NEAR(ei(m).normalized_overtravel(tau), 0.5, 1e-12);
  EXPECT_NEAR(zvdd(m).normalized_overtravel(tau), 0.75, 1e-12);
  EXPECT_NEAR(ei2(m).normalized_overtravel(tau), 0.75, 1e-12);
  EXPECT_NEAR(ei3(m).normalized_overtravel(tau), 1.0, 1e-12);
  EXPECT_NEAR(um_zv(m).normalized_overtravel(tau), 1.0 / 6.0, 1e-12);
}

TEST(Families, EiShapersPeakAtVtolAndTouchZeroOnBothSides) {
  for (double zeta : {0.0, 0.1, 0.3}) {
    for (double vtol : {0.02, 0.05, 0.1}) {
      const Mode m(1.0, zeta);
      for (const Shaper& s : {ei(m, vtol), um_ei(m, vtol)}) {
        EXPECT_NEAR(residual_vibration(s, m), vtol, 1e-12);
        // The design point is a hump: nothing in the band around it exceeds vtol.
        EXPECT_LE(peak_between_outer_zeros(s, m), vtol * (1 + 1e-9)) << "zeta " << zeta << " vtol " << vtol << " n " << s.size();
        const Insensitivity band = insensitivity(s, m, vtol);
        EXPECT_GT(band.width, 0.1) << "zeta " << zeta << " vtol " << vtol;
      }
      const Shaper positive = ei(m, vtol);
      for (const Impulse& p : positive.impulses()) EXPECT_GT(p.amplitude, 0.0);
    }
  }
}

TEST(Families, MultiHumpFitsStayNearVtol) {
  // docs/theory.md: the published multi-hump fits peak slightly above Vtol (5.2-5.5 %), and miss the
  // mode by up to 0.36 % (two-hump) / 4.43-5.05 % instead of 5 % (three-hump).
  for (double zeta : {0.05, 0.1, 0.2}) {
    const Mode m(1.0, zeta);
    EXPECT_LT(peak_between_outer_zeros(ei2_fit(m), m), 0.056) << zeta;
    EXPECT_LT(peak_between_outer_zeros(ei3_fit(m), m), 0.056) << zeta;
    EXPECT_GT(peak_between_outer_zeros(ei2_fit(m), m), 0.049) << zeta;  // the humps are there
  }
  EXPECT_THROW(ei2_fit(Mode(1.0, 0.1), 0.1), DesignError);  // no published fit for other tolerances
}

TEST(Families, MultiHumpSolvedExactly) {
  // Ours: the multi-hump conditions solved exactly, for any tolerance the continuation reaches.
  for (double zeta : {0.0, 0.05, 0.1, 0.2}) {
    for (double vtol : {0.02, 0.05, 0.1}) {
      const Mode m(1.0, zeta);
      if (zeta == 0.2 && vtol == 0.1) {  // beyond the three-hump continuation: said, not hidden
        EXPECT_THROW(ei3(m, vtol), DesignError);
        continue;
      }
      const Shaper two = ei2(m, vtol), three = ei3(m, vtol);
      EXPECT_LT(residual_vibration(two, m), 1e-12);
      EXPECT_NEAR(residual_vibration(three, m), vtol, 1e-12);
      for (const Shaper& s : {two, three}) {
        EXPECT_LE(peak_between_outer_zeros(s, m), vtol * (1 + 1e-6)) << zeta << " " << vtol;
        EXPECT_GT(peak_between_outer_zeros(s, m), vtol * (1 - 1e-3)) << zeta << " " << vtol;
        for (const Impulse& p : s.impulses()) EXPECT_GT(p.amplitude, 0.0);
      }
      // More robust than the fit it replaces.
      if (zeta > 0 && vtol == 0.05) {
        EXPECT_GT(insensitivity(two, m).width, insensitivity(ei2_fit(m), m).width);
      }
    }
  }
  EXPECT_THROW(ei2(Mode(1.0, 0.3), 0.1), DesignError);  // the continuation's limit: said, not hidden
}

TEST(Families, UnityMagnitudeAmplitudesAreUnity) {
  for (double zeta : kDampings) {
    const Mode m(1.0, zeta);
    for (const Shaper& s : {um_zv(m), um_zvd(m), um_ei(m)}) {
      double sign = 1.0;
      for (const Impulse& p : s.impulses()) {
        EXPECT_EQ(p.amplitude, sign);
        sign = -sign;
      }
    }
    // UM-ZVD has a zero derivative: V grows quadratically away from the mode.
    const double v1 = residual_vibration(um_zvd(m), m.frequency_hz() * 1.02, zeta);
    const double v2 = residual_vibration(um_zvd(m), m.frequency_hz() * 1.01, zeta);
    EXPECT_NEAR(std::log2(v1 / v2), 2.0, 0.05);
  }
}

TEST(Families, SpecifiedNegativeAmplitude) {
  for (double n : {0.2, 0.5, 1.0}) {
    const Shaper s = sna(Mode(1.0), n);
    EXPECT_DOUBLE_EQ(s[1].amplitude, -n);
    EXPECT_NEAR(s[2].time, 2 * std::acos(n / (1 + n)) / (2 * std::numbers::pi), 1e-15);
    for (double zeta : {0.1, 0.3}) {
      const Mode m(1.0, zeta);
      const Shaper d = sna(m, n);
      EXPECT_DOUBLE_EQ(d[1].amplitude, -n);
      EXPECT_LT(residual_vibration(d, m), 1e-12);
      // Minimum duration: moving t2 either way along the zero-vibration curve lengthens it,
      // checked against a brute-force search over t2.
      double best_t3 = INFINITY;
      for (int i = 1; i < 4000; ++i) {
        const double t2 = d[1].time * (0.8 + 0.4 * i / 4000.0);
        // Solve the imaginary and real parts for (A3, t3) by bisection on t3.
        const double sigma = m.omega() * zeta, wd = m.damped_omega();
        auto real_part = [&](double t3) {
          const double a3 = n * std::exp(sigma * t2) * std::sin(wd * t2) / (std::exp(sigma * t3) * std::sin(wd * t3));
          return 1 + n - a3 - n * std::exp(sigma * t2) * std::cos(wd * t2) + a3 * std::exp(sigma * t3) * std::cos(wd * t3);
        };
        double lo = t2 * 1.01, hi = std::min(0.499 * 2 * std::numbers::pi / wd, t2 * 3);
        if (real_part(lo) * real_part(hi) > 0) continue;
        for (int k = 0; k < 100; ++k) {
          const double mid = 0.5 * (lo + hi);
          (real_part(lo) * real_part(mid) <= 0 ? hi : lo) = mid;
        }
        best_t3 = std::min(best_t3, lo);
      }
      EXPECT_NEAR(d.duration(), best_t3, 1e-6) << "N " << n << " zeta " << zeta;
    }
  }
  EXPECT_THROW(sna(Mode(1.0), 0.0), std::invalid_argument);
  EXPECT_THROW(sna(Mode(1.0), 1.5), std::invalid_argument);
}

TEST(Families, RegistryByName) {
  EXPECT_EQ(families().size(), 12u);
  EXPECT_EQ(design_family("zvdn", Mode(1.0), {.n = 4}).size(), 6u);
  EXPECT_EQ(design_family("sna", Mode(1.0), {.negative = 0.3})[1].amplitude, -0.3);
  try {
    design_family("zz", Mode(1.0));
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("unknown shaper family 'zz'; known families: zv, zvd"), std::string::npos);
  }
  EXPECT_THROW(ei(Mode(1.0), 0.0), std::invalid_argument);
  EXPECT_THROW(ei(Mode(1.0), 1.0), std::invalid_argument);
}

// ---- Regression tests for the pitfalls of docs/theory.md --------------------------------------------

TEST(Pitfalls, MzvMustUseKToTheThreeQuarters) {
  // One firmware used K instead of K^0.75: V at the mode 1.4 / 2.5 / 3.7 % at zeta 0.05 / 0.1 / 0.2.
  const double expected[] = {0.014, 0.025, 0.037};
  const double zetas[] = {0.05, 0.1, 0.2};
  for (int i = 0; i < 3; ++i) {
    const Mode m(1.0, zetas[i]);
    const double k = m.decay_per_half_period();
    const double a1 = 1 - 1 / std::sqrt(2.0), a2 = (std::sqrt(2.0) - 1) * k, a3 = a1 * k * k;
    const double s = a1 + a2 + a3, td = m.damped_period();
    const Shaper buggy({{a1 / s, 0.0}, {a2 / s, 0.375 * td}, {a3 / s, 0.75 * td}});
    EXPECT_NEAR(residual_vibration(buggy, m), expected[i], 1.5e-3);  // the bug is visible
    EXPECT_LT(residual_vibration(mzv(m), m), 1e-14);                 // ours is exact
  }
}

TEST(Pitfalls, MultiHumpFitTimesAreInTheUndampedPeriod) {
  // Scaling the fitted times by Td instead of tau leaves ~0.65 % at zeta = 0.2.
  const Mode m(1.0, 0.2);
  const double stretch = 1.0 / std::sqrt(1 - 0.04);
  const double ours = residual_vibration(ei2_fit(m), m);
  const double buggy = residual_vibration(ei2_fit(m).time_scaled(stretch), m);
  EXPECT_LT(ours, 1e-3);
  EXPECT_GT(buggy, 5e-3);
  EXPECT_LT(std::abs(residual_vibration(ei3_fit(m), m) - 0.05), 7e-3);
  EXPECT_GT(std::abs(residual_vibration(ei3_fit(m).time_scaled(stretch), m) - 0.05),
            std::abs(residual_vibration(ei3_fit(m), m) - 0.05));
}

TEST(Pitfalls, CubicTermsOfTheFitsAreThere) {
  // A missing comma once turned a cubic fit into a quadratic. At zeta = 0.3 the cubic terms matter:
  // the two-hump fit stays below 0.11 % at the mode only with all four coefficients.
  const Mode m(1.0, 0.3);
  EXPECT_LT(residual_vibration(ei2_fit(m), m), 1.2e-3);
  const Shaper s = ei2_fit(m);
  // t2 = 0.4989 + 0.1627 z - 0.54262 z^2 + 6.1618 z^3 (docs/theory.md), checked at z = 0.3.
  EXPECT_NEAR(s[1].time, 0.4989 + 0.1627 * 0.3 - 0.54262 * 0.09 + 6.1618 * 0.027, 1e-12);
}

TEST(Pitfalls, ZvdMiddleAmplitudeIsTwoK) {
  // A C port wrote ZVD as [1, K, K^2]; it does not cancel the mode.
  const Mode m(1.0, 0.1);
  const double k = m.decay_per_half_period();
  const Shaper s = zvd(m);
  EXPECT_NEAR(s[1].amplitude / s[0].amplitude, 2 * k, 1e-14);
  const double n = 1 + k + k * k;
  const Shaper buggy({{1 / n, 0.0}, {k / n, m.damped_period() / 2}, {k * k / n, m.damped_period()}});
  EXPECT_GT(residual_vibration(buggy, m), 0.1);
  EXPECT_LT(residual_vibration(s, m), 1e-15);
}
