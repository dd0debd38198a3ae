// The numerical designer: closed forms against the solver, the solver against dense checks.
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "inshape/analysis.hpp"
#include "inshape/design.hpp"
#include "inshape/error.hpp"
#include "inshape/families.hpp"

using namespace inshape;

namespace {

// Independent band check: largest V on a 20001-point grid over [lo, hi] Hz.
double dense_max(const Shaper& s, double lo, double hi, double zeta) {
  double peak = 0.0;
  for (int i = 0; i <= 20000; ++i)
    peak = std::max(peak, residual_vibration(s, lo + (hi - lo) * i / 20000.0, zeta));
  return peak;
}

void expect_same_shaper(const Shaper& a, const Shaper& b, double tol) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_NEAR(a[i].amplitude, b[i].amplitude, tol) << "impulse " << i;
    EXPECT_NEAR(a[i].time, b[i].time, tol) << "impulse " << i;
  }
}

// The JSON spec reader's message for `text`, or "<accepted>".
std::string spec_json_error(const std::string& text) {
  try {
    design_spec_from_json(text);
  } catch (const std::invalid_argument& e) {
    return std::string(e.what());
  }
  return std::string("<accepted>");
}

}  // namespace

TEST(Design, ZvZoReproducesSeedEquation6) {
  const DesignResult r = design_zv_zo(Mode(1.0));
  ASSERT_EQ(r.impulses, 3);
  const Shaper& s = r.shaper;
  EXPECT_NEAR(s[0].amplitude, 0.8164, 5e-5);
  EXPECT_NEAR(s[1].amplitude, 1.0, 5e-5);
  EXPECT_NEAR(s[2].amplitude, -0.8164, 5e-5);
  EXPECT_NEAR(s[1].time, 0.6451, 5e-5);
  EXPECT_NEAR(s[2].time, 0.7902, 5e-5);
  EXPECT_NEAR(s.sum(), 1.0, 1e-12);
  EXPECT_NEAR(r.normalized_overtravel, 0.0, 1e-12);
  EXPECT_LT(residual_vibration(s, Mode(1.0)), 1e-9);
  EXPECT_NEAR(r.insensitivity.width, 0.03, 0.003);  // paper: I(5%) = 0.03
  EXPECT_LE(r.max_constraint_violation, 1.0);
}

TEST(Design, ZvZoWithDampingAndAThoroughSearchAgrees) {
  for (double zeta : {0.05, 0.1, 0.2, 0.3}) {
    const Mode m(0.5, zeta);
    const DesignResult r = design_zv_zo(m);
    EXPECT_LT(residual_vibration(r.shaper, m), 1e-9) << zeta;
    EXPECT_NEAR(r.shaper.normalized_overtravel(m.period()), 0.0, 1e-12);
    for (const Impulse& p : r.shaper.impulses()) EXPECT_LE(std::abs(p.amplitude), 1.0 + 1e-12);
    // Ten times the starts from another seed finds nothing shorter.
    DesignSpec spec;
    spec.constraints = {VibrationConstraint::zero_vibration(m)};
    spec.overtravel = OvertravelConstraint::kZero;
    spec.amplitudes = AmplitudeClass::kBounded;
    spec.impulses = 3;
    spec.starts = 240;
    spec.seed = 12345;
    EXPECT_NEAR(design(spec).duration_s, r.duration_s, 1e-7) << zeta;
  }
}

TEST(Design, TableIFitMatchesTheSolver) {
  for (double zeta = 0.0; zeta <= 0.3 + 1e-12; zeta += 0.0123) {
    const Mode m(0.22, zeta);
    const Shaper fit = zv_zo(m);
    const Shaper solved = design_zv_zo(m).shaper;
    ASSERT_EQ(fit.size(), 3u);
    for (std::size_t i = 0; i < 3; ++i) {
      EXPECT_NEAR(fit[i].time, solved[i].time, 1e-7 * m.period()) << zeta;
      EXPECT_NEAR(fit[i].amplitude, solved[i].amplitude, 1e-7) << zeta;
    }
    EXPECT_NEAR(fit.sum(), 1.0, 1e-15);
    EXPECT_NEAR(fit.normalized_overtravel(m.period()), 0.0, 1e-15);  // exact by construction
    EXPECT_LT(residual_vibration(fit, m), 1e-7);
  }
  EXPECT_THROW(zv_zo(Mode(1.0, 0.31)), DesignError);
}

TEST(Design, SiZoBandsHoldOnADenseGrid) {
  for (double width : {0.06, 0.40}) {
    const Mode m(1.0);
    const DesignResult r = design_si_zo(m, width);
    ASSERT_EQ(r.bands.size(), 1u);
    EXPECT_NEAR(r.bands[0].frequency_lo_hz, 1 - width / 2, 1e-12);
    EXPECT_LE(dense_max(r.shaper, 1 - width / 2, 1 + width / 2, 0.0), 0.05 * (1 + 1e-6)) << width;
    EXPECT_LE(r.bands[0].max_vibration, 0.05 * (1 + 1e-6));
    EXPECT_NEAR(r.normalized_overtravel, 0.0, 1e-9);
    EXPECT_GE(r.insensitivity.width, width - 1e-6);
    for (const Impulse& p : r.shaper.impulses()) EXPECT_LE(std::abs(p.amplitude), 1.0 + 1e-12);
    // The price of robustness (seed IV-B): longer than ZV-ZO.
    EXPECT_GT(r.duration_s, design_zv_zo(m).duration_s);
    // The automatic impulse count reports its trade-off table, durations non-increasing.
    ASSERT_GE(r.impulse_table.size(), 2u);
    double last = INFINITY;
    for (const ImpulseCountRow& row : r.impulse_table)
      if (row.feasible) {
        EXPECT_LE(row.duration_s, last + 1e-9);
        last = row.duration_s;
      }
  }
  // SI-ZO I = 0.40 needs more impulses than I = 0.06.
  EXPECT_GT(design_si_zo(Mode(1.0), 0.40).impulses, design_zv_zo(Mode(1.0)).impulses);
}

TEST(Design, SiZoFixedNIsReproducibleAcrossSeeds) {
  const DesignResult a = design_si_zo(Mode(1.0), 0.06, 0.05, 4);
  DesignSpec spec;
  spec.constraints = {VibrationConstraint::specified_insensitivity(Mode(1.0), 0.06)};
  spec.overtravel = OvertravelConstraint::kZero;
  spec.amplitudes = AmplitudeClass::kBounded;
  spec.impulses = 4;
  spec.starts = 200;
  spec.seed = 99;
  EXPECT_NEAR(design(spec).duration_s, a.duration_s, 1e-6);
}

TEST(Design, SolverReproducesClosedForms) {
  const Mode m(1.0);
  // SI at EI's own insensitivity, three positive impulses: the EI shaper.
  {
    const DesignResult r = design_si(m, 0.39945, 0.05, 3);
    expect_same_shaper(r.shaper, ei(m), 2e-4);
  }
  // V = 0 with one zero derivative, positive, three impulses: ZVD.
  {
    DesignSpec spec;
    spec.constraints = {VibrationConstraint::zero_vibration(Mode(1.0, 0.1), 1)};
    spec.impulses = 3;
    expect_same_shaper(design(spec).shaper, zvd(Mode(1.0, 0.1)), 1e-7);
  }
  // V = 0, unity magnitude, three impulses: UM-ZV (damped, against the Newton-solved family).
  {
    DesignSpec spec;
    spec.constraints = {VibrationConstraint::zero_vibration(Mode(1.0, 0.2))};
    spec.amplitudes = AmplitudeClass::kUnityMagnitude;
    spec.impulses = 3;
    expect_same_shaper(design(spec).shaper, um_zv(Mode(1.0, 0.2)), 1e-7);
  }
  // Specified negative amplitude ZV: solver against the family's Lagrange solve.
  for (double zeta : {0.0, 0.15}) {
    const Mode md(1.0, zeta);
    expect_same_shaper(design_sna(md, 0.4).shaper, sna(md, 0.4), 1e-7);
  }
  // Positive ZV: two impulses.
  {
    DesignSpec spec;
    spec.constraints = {VibrationConstraint::zero_vibration(Mode(0.3, 0.05))};
    const DesignResult r = design(spec);
    expect_same_shaper(r.shaper, zv(Mode(0.3, 0.05)), 1e-7);
    EXPECT_EQ(r.impulse_table.front().impulses, 2);
  }
}

TEST(Design, ReducedOvertravelSitsBetweenZvZoAndUnlimited) {
  const Mode m(1.0);
  const double zo = design_zv_zo(m).duration_s;
  EXPECT_NEAR(design_reduced_overtravel(m, 0.0).duration_s, zo, 1e-7);
  double previous = zo;
  for (double x : {0.05, 0.1, 0.15}) {
    const DesignResult r = design_reduced_overtravel(m, x);
    EXPECT_LE(r.normalized_overtravel, x + 1e-9);
    EXPECT_NEAR(r.normalized_overtravel, x, 1e-7);  // the bound is active
    EXPECT_LT(r.duration_s, previous);
    EXPECT_LT(residual_vibration(r.shaper, m), 1e-9);
    previous = r.duration_s;
  }
}

TEST(Design, TwoModesAndDampingRange) {
  DesignSpec spec;
  spec.constraints = {VibrationConstraint::zero_vibration(Mode(0.4, 0.02)),
                      VibrationConstraint::zero_vibration(Mode(1.3, 0.05))};
  const DesignResult r = design(spec);
  EXPECT_LT(residual_vibration(r.shaper, Mode(0.4, 0.02)), 1e-9);
  EXPECT_LT(residual_vibration(r.shaper, Mode(1.3, 0.05)), 1e-9);
  // No longer than convolving the two ZV shapers.
  EXPECT_LE(r.duration_s, zv(Mode(0.4, 0.02)).convolve(zv(Mode(1.3, 0.05))).duration() + 1e-9);

  DesignSpec ranged;
  VibrationConstraint c = VibrationConstraint::specified_insensitivity(Mode(1.0, 0.05), 0.2);
  c.damping_range = VibrationConstraint::DampingRange{0.0, 0.15};
  ranged.constraints = {c};
  const DesignResult rr = design(ranged);
  for (double z : {0.0, 0.03, 0.075, 0.11, 0.15})
    EXPECT_LE(dense_max(rr.shaper, 0.9, 1.1, z), 0.05 * (1 + 1e-5)) << z;
}

TEST(Design, MinimumSpacingAndPartialSums) {
  DesignSpec spec;
  spec.constraints = {VibrationConstraint::specified_insensitivity(Mode(1.0), 0.3)};
  spec.overtravel = OvertravelConstraint::kZero;
  spec.amplitudes = AmplitudeClass::kBounded;
  spec.impulses = 5;
  spec.min_spacing_s = 0.1;
  spec.max_partial_sum = 1.5;
  const DesignResult r = design(spec);
  for (std::size_t i = 1; i < r.shaper.size(); ++i)
    EXPECT_GE(r.shaper[i].time - r.shaper[i - 1].time, 0.1 * (1 - 1e-9));
  EXPECT_LE(r.shaper.max_partial_sum(), 1.5 + 1e-9);
}

TEST(Design, MinimumOvertravelObjective) {
  DesignSpec spec;
  spec.constraints = {VibrationConstraint::zero_vibration(Mode(1.0))};
  spec.amplitudes = AmplitudeClass::kBounded;
  spec.impulses = 3;
  spec.objective = DesignObjective::kMinimumOvertravel;
  spec.max_duration_s = 0.6;  // shorter than ZV-ZO (0.79): zero overtravel is out of reach
  const DesignResult r = design(spec);
  EXPECT_LE(r.duration_s, 0.6 + 1e-9);
  EXPECT_GT(r.normalized_overtravel, 1e-3);
  EXPECT_LT(r.normalized_overtravel, 0.25);  // better than ZV
  spec.max_duration_s = 0.9;
  EXPECT_NEAR(design(spec).normalized_overtravel, 0.0, 1e-6);
}

TEST(Design, DeterministicBitForBit) {
  const DesignResult a = design_si_zo(Mode(0.7, 0.05), 0.1);
  const DesignResult b = design_si_zo(Mode(0.7, 0.05), 0.1);
  EXPECT_EQ(a.shaper, b.shaper);
}

TEST(Design, InfeasibleSpecsSayWhatAndHow) {
  try {
    design_si(Mode(1.0), 0.40, 0.05, 3);  // EI (I = 0.3994) is the best three positive impulses do
    FAIL();
  } catch (const DesignError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("no certified 3-impulse shaper"), std::string::npos) << what;
    EXPECT_NE(what.find("needs at least 4 impulses"), std::string::npos) << what;
  }
  DesignSpec spec;
  spec.constraints = {VibrationConstraint::zero_vibration(Mode(1.0))};
  spec.overtravel = OvertravelConstraint::kZero;  // impossible with positive impulses
  spec.max_impulses = 5;
  spec.starts = 6;
  EXPECT_THROW(design(spec), DesignError);
}

TEST(Design, RejectsBadSpecs) {
  DesignSpec spec;
  EXPECT_THROW(design(spec), std::invalid_argument);  // no constraint
  spec.constraints = {VibrationConstraint::zero_vibration(Mode(1.0))};
  spec.impulses = 1;
  EXPECT_THROW(design(spec), std::invalid_argument);
  spec.impulses = 4;
  spec.amplitudes = AmplitudeClass::kUnityMagnitude;
  EXPECT_THROW(design(spec), std::invalid_argument);  // alternating needs odd n
  EXPECT_THROW(VibrationConstraint::specified_insensitivity(Mode(1.0), 0.0), std::invalid_argument);
  EXPECT_THROW(VibrationConstraint::specified_insensitivity(Mode(1.0), 0.1, 1.0), std::invalid_argument);
  EXPECT_THROW(design_reduced_overtravel(Mode(1.0), -0.1), std::invalid_argument);
}

// Issue 11: the impulse count is a std::optional, no 0 sentinel. Unset is automatic; an explicit
// count outside [2, 40] (0 included) is rejected naming `impulses` and the range; an explicit count
// gives that count.
TEST(Design, ImpulsesIsOptionalWithoutSentinel) {
  EXPECT_FALSE(DesignSpec{}.impulses.has_value());
  DesignSpec spec;
  spec.constraints = {VibrationConstraint::zero_vibration(Mode(1.0))};
  spec.overtravel = OvertravelConstraint::kZero;
  spec.amplitudes = AmplitudeClass::kBounded;
  for (int bad : {0, -1, 1, 41}) {
    spec.impulses = bad;
    try {
      design(spec);
      ADD_FAILURE() << "impulses " << bad << " accepted";
    } catch (const std::invalid_argument& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("impulses: must be an integer in [2, 40]"), std::string::npos) << what;
      EXPECT_NE(what.find("got " + std::to_string(bad)), std::string::npos) << what;
    }
  }
  // The named designs: 0 is no longer "automatic" but an error; nullopt is automatic.
  const Mode m(1.0);
  EXPECT_THROW(design_si_zo(m, 0.06, 0.05, 0), std::invalid_argument);
  EXPECT_THROW(design_si(m, 0.3, 0.05, 0), std::invalid_argument);
  EXPECT_THROW(design_um_si(m, 0.2, 0.05, 0), std::invalid_argument);
  EXPECT_THROW(design_reduced_overtravel(m, 0.1, 0), std::invalid_argument);
  EXPECT_THROW(design_sna(m, 0.5, 0), std::invalid_argument);
  const DesignResult automatic = design_si_zo(m, 0.3, 0.05, std::nullopt);
  EXPECT_EQ(automatic.shaper, design_si_zo(m, 0.3).shaper);  // the default is automatic
  EXPECT_GE(automatic.impulse_table.size(), 2u);             // several counts were weighed
  // An explicit count gives that count; asking for the count automatic chose gives its duration.
  const DesignResult fixed = design_si_zo(m, 0.3, 0.05, automatic.impulses);
  EXPECT_EQ(fixed.impulses, automatic.impulses);
  EXPECT_EQ(fixed.impulse_table.size(), 1u);
  EXPECT_NEAR(fixed.duration_s, automatic.duration_s, 1e-6 * automatic.duration_s);
  const DesignResult four = design_si(m, 0.3, 0.05, 4);
  EXPECT_EQ(four.impulses, 4);
  EXPECT_LE(four.max_constraint_violation, 1.0);
  // Reduced overtravel keeps its real default of three impulses; nullopt lets it choose.
  EXPECT_EQ(design_reduced_overtravel(m, 0.1).impulses, 3);
  const DesignResult ro_auto = design_reduced_overtravel(m, 0.1, std::nullopt);
  EXPECT_GE(ro_auto.impulse_table.size(), 2u);
  EXPECT_LE(ro_auto.duration_s, design_reduced_overtravel(m, 0.1).duration_s * (1 + 1e-9));
}

TEST(DesignSpecJson, ImpulsesAutoOrARealCount) {
  const auto message = spec_json_error;
  EXPECT_FALSE(design_spec_from_json(R"({"modes": [{"frequency_hz": 1}]})").impulses.has_value());
  EXPECT_FALSE(design_spec_from_json(R"({"modes": [{"frequency_hz": 1}], "n": "auto"})").impulses.has_value());
  EXPECT_EQ(design_spec_from_json(R"({"modes": [{"frequency_hz": 1}], "n": 5})").impulses, 5);
  for (const char* bad : {"0", "1", "-3", "41", "1e12", "99999999999999999999", "\"seven\"", "null", "2.5"}) {
    const std::string m = message(std::string(R"({"modes": [{"frequency_hz": 1}], "n": )") + bad + "}");
    EXPECT_EQ(m.rfind("n: must be an integer in [2, 40] or \"auto\", got ", 0), 0u) << bad << ": " << m;
  }
}

// One key name per concept (issue 26): the JSON says `n` as the spec grammar does (si-zo:n=5 the
// impulse count, zvdn:n=2 the zero derivatives). The names earlier versions wrote still load, to
// the same spec, with a warning naming the new key; both names at once is an error.
TEST(DesignSpecJson, OldKeyNamesLoadWithAWarning) {
  std::vector<std::string> warnings;
  const DesignSpec now = design_spec_from_json(R"({"modes": [{"frequency_hz": 1, "n": 2}], "n": 7})", &warnings);
  EXPECT_TRUE(warnings.empty());
  const DesignSpec old = design_spec_from_json(R"({"modes": [{"frequency_hz": 1, "derivatives": 2}], "impulses": 7})", &warnings);
  EXPECT_EQ(old.impulses, 7);
  EXPECT_EQ(now.impulses, 7);
  ASSERT_EQ(old.constraints.size(), 1u);
  EXPECT_EQ(old.constraints[0].derivatives, 2);
  EXPECT_EQ(now.constraints[0].derivatives, 2);
  ASSERT_EQ(warnings.size(), 2u);
  EXPECT_NE(warnings[0].find("\"impulses\" is the old name of \"n\""), std::string::npos) << warnings[0];
  EXPECT_NE(warnings[1].find("modes[0]: \"derivatives\" is the old name of \"n\""), std::string::npos) << warnings[1];
  EXPECT_NO_THROW(design_spec_from_json(R"({"modes": [{"frequency_hz": 1}], "impulses": 3})"));  // no sink: silent
  try {
    design_spec_from_json(R"({"modes": [{"frequency_hz": 1, "n": 1, "derivatives": 1}]})");
    ADD_FAILURE() << "both names accepted";
  } catch (const InvalidArgument& e) {
    EXPECT_EQ(e.field, "modes[0].derivatives") << e.what();
  }
  EXPECT_NE(spec_json_error(R"({"modes": [{"frequency_hz": 1}], "n": 3, "impulses": 3})").find("old name of \"n\""),
            std::string::npos);
  // An old file's bad value is reported under the key it is now read as.
  EXPECT_EQ(spec_json_error(R"({"modes": [{"frequency_hz": 1}], "impulses": 41})").rfind("n: ", 0), 0u);
}

// Issue 11: DesignSpec::progress sees every multi-start start (the impulse count, starts done of
// the count's total), and ScopedDesignProgress reaches designs made through a name; the result is
// the same with or without a callback.
TEST(Design, ProgressCallbackFollowsTheMultiStart) {
  DesignSpec spec;  // beyond the solution maps (I > 0.8): the multi-start runs
  spec.constraints = {VibrationConstraint::specified_insensitivity(Mode(1.0), 0.9)};
  const DesignResult quiet = design(spec);
  std::vector<DesignProgress> seen;
  spec.progress = [&](const DesignProgress& p) { seen.push_back(p); };
  const DesignResult r = design(spec);
  EXPECT_EQ(r.shaper, quiet.shaper);
  ASSERT_FALSE(seen.empty());
  EXPECT_LE(static_cast<int>(seen.size()), r.starts_run);  // the starts (runs also count the exchange re-solves)
  // Each count's starts in order, 1..starts, and the counts rising.
  for (std::size_t i = 0; i < seen.size(); ++i) {
    const DesignProgress& p = seen[i];
    EXPECT_GE(p.impulses, 2);
    EXPECT_LE(p.impulses, spec.max_impulses);
    EXPECT_EQ(p.starts_done, i == 0 || seen[i - 1].impulses != p.impulses ? 1 : seen[i - 1].starts_done + 1) << i;
    if (i + 1 == seen.size() || seen[i + 1].impulses != p.impulses) {
      EXPECT_EQ(p.starts_done, p.starts) << i;
      if (i + 1 < seen.size()) {
        EXPECT_GT(seen[i + 1].impulses, p.impulses);
      }
    }
  }
  EXPECT_EQ(seen.back().impulses, r.impulse_table.back().impulses);
  int scoped = 0;
  {
    const ScopedDesignProgress hook([&](const DesignProgress&) { ++scoped; });
    EXPECT_EQ(design_si(Mode(1.0), 0.9).shaper, quiet.shaper);
  }
  EXPECT_EQ(scoped, static_cast<int>(seen.size()));
  design_si(Mode(1.0), 0.9);  // the scope has ended: no more calls
  EXPECT_EQ(scoped, static_cast<int>(seen.size()));
}

TEST(DesignSpecJson, ParsesEveryField) {
  const DesignSpec s = design_spec_from_json(R"({
    "modes": [{"cable_length_m": 5, "damping": 0.01},
              {"frequency_hz": 1.2, "constraint": "si", "insensitivity": 0.2, "vtol": 0.03,
               "damping_range": [0.0, 0.1]}],
    "overtravel": "at-most", "max_overtravel": 0.1, "amplitudes": "bounded", "n": "auto",
    "max_impulses": 9, "improvement": 0.02, "min_spacing_s": 0.01, "starts": 8, "seed": 3,
    "max_partial_sum": 1.9})");
  ASSERT_EQ(s.constraints.size(), 2u);
  EXPECT_NEAR(s.constraints[0].mode.period(), 4.48647, 1e-5);
  EXPECT_EQ(s.constraints[1].kind, VibrationConstraint::Kind::kSpecifiedInsensitivity);
  EXPECT_NEAR(s.constraints[1].band_hi_hz, 1.32, 1e-12);
  ASSERT_TRUE(s.constraints[1].damping_range.has_value());
  EXPECT_EQ(s.constraints[1].damping_range->hi, 0.1);
  EXPECT_FALSE(s.constraints[0].damping_range.has_value());
  EXPECT_FALSE(s.min_partial_sum.has_value());
  EXPECT_EQ(s.overtravel, OvertravelConstraint::kAtMost);
  EXPECT_EQ(s.max_overtravel, 0.1);
  EXPECT_EQ(s.amplitudes, AmplitudeClass::kBounded);
  EXPECT_FALSE(s.impulses.has_value());  // "auto"
  EXPECT_EQ(s.max_impulses, 9);
  EXPECT_EQ(s.starts, 8);
  EXPECT_EQ(s.max_partial_sum, 1.9);
}

TEST(DesignSpecJson, ErrorsNameTheKey) {
  const auto message = spec_json_error;
  EXPECT_NE(message("{").find("not valid JSON"), std::string::npos);
  EXPECT_NE(message("77e777").find("not valid JSON"), std::string::npos);  // found by fuzz_design_spec
  EXPECT_NE(message("[]").find("top level must be a JSON object"), std::string::npos);
  EXPECT_NE(message(R"({"modes": []})").find("'modes' must be a non-empty array"), std::string::npos);
  EXPECT_NE(message(R"({"modes": [{"frequency_hz": 1}], "overtavel": "zero"})").find("unknown key 'overtavel'"), std::string::npos);
  EXPECT_NE(message(R"({"modes": [{"frequency_hz": 1, "period_s": 1}]})").find("exactly one of"), std::string::npos);
  EXPECT_NE(message(R"({"modes": [{"frequency_hz": "1"}]})").find("modes[0].frequency_hz: must be a number"), std::string::npos);
  EXPECT_NE(message(R"({"modes": [{"frequency_hz": -1}]})").find("modes[0].frequency_hz: must be a finite number > 0 [Hz], got -1"), std::string::npos);
  EXPECT_NE(message(R"({"modes": [{"frequency_hz": 1, "constraint": "si"}]})").find("exactly one of insensitivity, band_hz"), std::string::npos);
  EXPECT_NE(message(R"({"modes": [{"frequency_hz": 1}], "amplitudes": "weird"})").find("amplitudes must be"), std::string::npos);
  EXPECT_NE(message(R"({"modes": [{"frequency_hz": 1}], "n": 2.5})").find("must be an integer"), std::string::npos);
}

// Issue 11: a cluster of same-sign impulses acts as one impulse of their summed amplitude (two +1
// impulses 0.005 tau apart are an impulse of ~2 at the mode), so bounded designs could defeat seed
// eq 5 with +1/+1 pairs. Every run of consecutive impulses now obeys
// |A_i + ... + A_j| <= 1 + (t_j - t_i) / (tau / 3).
TEST(Design, BoundedClassesCannotCheatEquation5WithClusters) {
  DesignSpec spec;
  spec.constraints = {VibrationConstraint::zero_vibration(Mode(1.0))};
  spec.overtravel = OvertravelConstraint::kZero;
  spec.amplitudes = AmplitudeClass::kBounded;
  const DesignResult automatic = design(spec);
  const Shaper& s = automatic.shaper;
  for (std::size_t i = 0; i + 1 < s.size(); ++i) {
    double run = 0.0;
    for (std::size_t j = i; j < s.size(); ++j) {
      run += s[j].amplitude;
      EXPECT_LE(std::abs(run), 1.0 + (s[j].time - s[i].time) * 3.0 + 1e-9) << "impulses " << i << ".." << j;
    }
    // No near-coincident pair acting as an impulse beyond eq 5 (the reported +1/+1 pairs 5 ms apart).
    if (s[i + 1].time - s[i].time < 0.02) {
      EXPECT_LE(std::abs(s[i].amplitude + s[i + 1].amplitude), 1.08 + 1e-9) << i;
    }
  }
  EXPECT_LT(residual_vibration(s, Mode(1.0)), 1e-9);
  EXPECT_NEAR(s.normalized_overtravel(1.0), 0.0, 1e-9);
  // What automatic n may legitimately find: a shaper no longer than ZV-ZO (n = 3 is among the
  // counts tried); a shorter one only with more real impulses.
  EXPECT_LE(automatic.duration_s, 0.7902 + 1e-4);
  if (automatic.duration_s < 0.7902 - 1e-4) {
    EXPECT_GT(automatic.impulses, 3);
  }

  spec.impulses = 3;  // the same spec with three impulses: ZV-ZO, seed eq 6
  const DesignResult three = design(spec);
  EXPECT_NEAR(three.duration_s, 0.7902, 5e-5);
  EXPECT_NEAR(three.shaper[0].amplitude, 0.8164, 5e-5);

  spec.impulses.reset();  // automatic again
  spec.cluster_window_s = 0.0;  // the rule off: clusters are back, and shorter than ZV-ZO
  const DesignResult loose = design(spec);
  EXPECT_LT(loose.duration_s, automatic.duration_s * (1 - 1e-3));
  std::printf("bounded ZO, one zv mode: automatic n = %d, %.6f tau; without the cluster rule n = %d, %.6f tau\n",
              automatic.impulses, automatic.duration_s, loose.impulses, loose.duration_s);
}

// Issue 11: the same mode twice must neither fail nor lengthen the shaper.
TEST(Design, DuplicateModesAreMerged) {
  DesignSpec spec;
  spec.constraints = {VibrationConstraint::zero_vibration(Mode(1.0)), VibrationConstraint::zero_vibration(Mode(1.0))};
  spec.overtravel = OvertravelConstraint::kZero;
  spec.amplitudes = AmplitudeClass::kBounded;
  spec.impulses = 3;
  const DesignResult twice = design(spec);
  EXPECT_NEAR(twice.duration_s, 0.7902, 5e-5);
  ASSERT_EQ(twice.vibration_at_modes.size(), 2u);  // one figure per constraint given
  EXPECT_LT(twice.vibration_at_modes[1], 1e-9);

  DesignSpec zvd_like;  // V = 0 and V = 0 with one derivative on one mode: the ZVD
  zvd_like.constraints = {VibrationConstraint::zero_vibration(Mode(0.5, 0.1)),
                          VibrationConstraint::zero_vibration(Mode(0.5, 0.1), 1)};
  EXPECT_NEAR(design(zvd_like).duration_s, zvd(Mode(0.5, 0.1)).duration(), 1e-6);

  DesignSpec bands;  // an insensitivity constraint twice: the SI shaper of one
  bands.constraints = {VibrationConstraint::specified_insensitivity(Mode(1.0), 0.3),
                       VibrationConstraint::specified_insensitivity(Mode(1.0), 0.3)};
  const DesignResult si2 = design(bands);
  EXPECT_NEAR(si2.duration_s, design_si(Mode(1.0), 0.3).duration_s, 1e-6);
  EXPECT_EQ(si2.bands.size(), 2u);
}

// Issue 11: a zero-vibration constraint with a damping range was solved at 3 damping values and
// certified at 9, so it could never certify. It now holds V = 0 at the range's ends and middle,
// solved and certified on that set.
TEST(Design, ZeroVibrationWithADampingRangeCertifies) {
  DesignSpec spec;
  VibrationConstraint c = VibrationConstraint::zero_vibration(Mode(1.0, 0.05));
  c.damping_range = VibrationConstraint::DampingRange{0.0, 0.1};
  spec.constraints = {c};
  const DesignResult r = design(spec);
  for (double z : {0.0, 0.05, 0.1}) EXPECT_LT(residual_vibration(r.shaper, 1.0, z), 1e-9) << z;
  EXPECT_LT(residual_vibration(r.shaper, 1.0, 0.025), 0.01);  // small between them
  EXPECT_LE(r.max_constraint_violation, 1.0);
}

// Issue 11 (the case left open last session): `zv` with a damping range plus the same mode listed
// again lengthened the shaper (5 impulses, 2.0 s, instead of 4, 1.50 s) when the mode's damping was
// not the range's middle: the range's zeros were its ends and middle, so the mode's own damping was
// a fourth zero (and V at the mode itself was not zero). The range's inner zero is now the mode's
// damping. Neighbours: the same mode at the range's edge, and two modes 1e-12 apart (merged; that
// 1 + 1e-12 is 1.0000889e-12 away from 1 in binary must not split them into a 3-impulse design).
TEST(Design, SameModeAgainInsideAZeroVibrationRangeIsMerged) {
  VibrationConstraint ranged = VibrationConstraint::zero_vibration(Mode(1.0, 0.02));
  ranged.damping_range = VibrationConstraint::DampingRange{0.0, 0.1};
  DesignSpec alone;
  alone.constraints = {ranged};
  const DesignResult a = design(alone);
  EXPECT_EQ(a.impulses, 4);
  EXPECT_NEAR(a.duration_s, 1.50, 0.01);
  EXPECT_LE(a.max_constraint_violation, 1.0);
  for (double z : {0.0, 0.02, 0.1}) EXPECT_LT(residual_vibration(a.shaper, 1.0, z), 1e-9) << z;  // the mode itself too

  for (double again : {0.02, 0.1}) {  // the mode's own damping; the range's edge
    DesignSpec twice = alone;
    twice.constraints.push_back(VibrationConstraint::zero_vibration(Mode(1.0, again)));
    const DesignResult t = design(twice);
    EXPECT_EQ(t.impulses, 4) << again;
    EXPECT_NEAR(t.duration_s, a.duration_s, 1e-9) << again;
    EXPECT_LE(t.max_constraint_violation, 1.0) << again;
    ASSERT_EQ(t.vibration_at_modes.size(), 2u);
    EXPECT_LT(t.vibration_at_modes[1], 1e-9) << again;
  }

  DesignSpec near;  // 1e-12 relative apart: one ZV
  near.constraints = {VibrationConstraint::zero_vibration(Mode(1.0)), VibrationConstraint::zero_vibration(Mode(1.000000000001))};
  const DesignResult n = design(near);
  EXPECT_EQ(n.impulses, 2);
  EXPECT_NEAR(n.duration_s, 0.5, 1e-9);
  ASSERT_EQ(n.vibration_at_modes.size(), 2u);
  // Measured at the mode given, not copied from the one it merged with.
  EXPECT_DOUBLE_EQ(n.vibration_at_modes[1], residual_vibration(n.shaper, 1.000000000001, 0.0));
  EXPECT_LT(n.vibration_at_modes[1], 1e-9);
}

TEST(DesignSpecJson, RejectsKeysThatDoNotApplyAndDuplicates) {
  const auto message = spec_json_error;
  EXPECT_NE(message(R"({"modes": [{"frequency_hz": 1}], "max_duration_s": 2})").find("max_duration_s needs"), std::string::npos);
  EXPECT_NE(message(R"({"modes": [{"frequency_hz": 1}], "negative_amplitude": 0.5})").find("negative_amplitude needs"), std::string::npos);
  EXPECT_NE(message(R"({"modes": [{"frequency_hz": 1}], "amplitudes": "bounded", "negative_amplitude": 0.5})")
                .find("negative_amplitude needs"), std::string::npos);
  EXPECT_NE(message(R"({"modes": [{"frequency_hz": 1, "gravity": 9.7}]})").find("modes[0].gravity: applies to cable_length_m only"), std::string::npos);
  EXPECT_NE(message(R"({"modes": [{"frequency_hz": 1}], "n": 3, "max_impulses": 7})").find("max_impulses applies"), std::string::npos);
  EXPECT_NE(message(R"({"modes": [{"frequency_hz": 1}], "overtravel": "zero", "overtravel": "none"})").find("duplicate key 'overtravel'"), std::string::npos);
  EXPECT_NE(message(R"({"modes": [{"frequency_hz": 1, "damping": 0.1, "damping": 0.2}]})").find("duplicate key 'damping'"), std::string::npos);
  // The same key in different objects is fine, and the keys that do apply are accepted.
  EXPECT_EQ(message(R"({"modes": [{"frequency_hz": 1, "damping": 0.1}, {"frequency_hz": 2, "damping": 0.1}]})"), "<accepted>");
  EXPECT_EQ(message(R"({"modes": [{"cable_length_m": 2, "gravity": 9.7}], "amplitudes": "negative", "negative_amplitude": 0.5,
                       "objective": "overtravel", "max_duration_s": 3})"), "<accepted>");
}
