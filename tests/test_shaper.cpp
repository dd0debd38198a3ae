#include <algorithm>
#include <cmath>
#include <cstdio>
#include <complex>
#include <numbers>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "inshape/analysis.hpp"
#include "inshape/families.hpp"
#include "inshape/shaper.hpp"

using namespace inshape;

namespace {

std::string error_of(auto&& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "<no std::invalid_argument thrown>";
}

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

// A Zero Overtravel shaper with the shape of seed eq 6, its first amplitude chosen so that
// sum_{i>=2} A_i t_i = 0 exactly: t2 - a t3 = 0.
Shaper exact_zo_like(double period) {
  const double t2 = 0.6451 * period, t3 = 0.7902 * period, a = t2 / t3;
  return Shaper({{a, 0.0}, {1.0, t2}, {-a, t3}});
}

std::complex<double> mode_vector(const Shaper& s, const Mode& m) {
  std::complex<double> z = 0.0;
  for (const Impulse& p : s.impulses())
    z += p.amplitude * std::exp(std::complex<double>(m.damping() * m.omega(), m.damped_omega()) * p.time);
  return z;
}

}  // namespace

TEST(Shaper, BasicQuantities) {
  const Shaper s({{0.25, 0.0}, {0.5, 0.5}, {0.25, 1.0}});
  EXPECT_EQ(s.size(), 3u);
  EXPECT_DOUBLE_EQ(s.duration(), 1.0);
  EXPECT_DOUBLE_EQ(s.sum(), 1.0);
  EXPECT_DOUBLE_EQ(s.first_moment(), 0.5);
  EXPECT_DOUBLE_EQ(s.normalized_overtravel(2.0), 0.25);  // eq 2 with tau = 2 s
  EXPECT_DOUBLE_EQ(s.overtravel(0.35), 0.35 * 0.5);      // eq 1
  EXPECT_DOUBLE_EQ(s.max_partial_sum(), 1.0);
  EXPECT_DOUBLE_EQ(s.min_partial_sum(), 0.25);
  EXPECT_EQ(s.amplitudes(), (std::vector<double>{0.25, 0.5, 0.25}));
  EXPECT_EQ(s.times(), (std::vector<double>{0.0, 0.5, 1.0}));
}

TEST(Shaper, PartialSumsOfNegativeShaper) {
  const Shaper um({{1.0, 0.0}, {-1.0, 1.0 / 6}, {1.0, 1.0 / 3}});
  EXPECT_DOUBLE_EQ(um.max_partial_sum(), 1.0);
  EXPECT_DOUBLE_EQ(um.min_partial_sum(), 0.0);
  const Shaper zo = exact_zo_like(1.0);
  EXPECT_NEAR(zo.max_partial_sum(), 1.0 + 0.6451 / 0.7902, 1e-15);  // exceeds the unshaped speed
}

TEST(Shaper, RejectsBadData) {
  EXPECT_TRUE(contains(error_of([] { Shaper(std::vector<Impulse>{}); }), "at least one impulse"));
  EXPECT_TRUE(contains(error_of([] { Shaper({{NAN, 0.0}}); }), "amplitude of impulse 1 must be finite"));
  EXPECT_TRUE(contains(error_of([] { Shaper({{1.0, 0.0}, {1.0, INFINITY}}); }), "time of impulse 2 must be finite"));
  EXPECT_TRUE(contains(error_of([] { Shaper({{1.0, 0.0}, {1.0, -1.0}}); }), "time of impulse 2 must be >= 0"));
  EXPECT_TRUE(contains(error_of([] { Shaper({{1.0, 0.0}, {1.0, 2.0}, {1.0, 1.0}}); }), "non-decreasing"));
  EXPECT_TRUE(contains(error_of([] { Shaper({{1.0, 0.5}, {1.0, 1.0}}); }), "first impulse must be at t = 0"));
  EXPECT_TRUE(contains(error_of([] { Shaper({{1.0, 0.0}, {-1.0, 1.0}}); }), "must not sum to zero"));
  const double a[] = {1.0, 2.0}, t[] = {0.0};
  EXPECT_TRUE(contains(error_of([&] { Shaper(a, t); }), "2 amplitudes but 1 times"));
  const Shaper ok({{1.0, 0.0}});
  EXPECT_TRUE(contains(error_of([&] { (void)ok.normalized_overtravel(0.0); }), "design_period: must be a finite number > 0 [s], got 0"));
  EXPECT_TRUE(contains(error_of([&] { (void)ok.overtravel(NAN); }), "v_stop: must be a finite number [m/s], got nan"));
  EXPECT_TRUE(contains(error_of([&] { (void)ok.merged(-1.0); }), "tolerance: must be a finite number >= 0 [s], got -1"));
  EXPECT_TRUE(contains(error_of([&] { (void)ok.time_scaled(0.0); }), "factor: must be a finite number > 0, got 0"));
  EXPECT_TRUE(contains(error_of([&] { (void)ok.digitized(0.0, Mode(1.0)); }), "sample_period: must be a finite number > 0 [s], got 0"));
}

TEST(Shaper, ConvolutionOfZvWithItselfIsZvd) {
  // ZV * ZV = ZVD (Singer & Seering 1990), exactly, with damping too.
  for (double zeta : {0.0, 0.1, 0.3}) {
    const Mode m(0.7, zeta);
    const Shaper conv = zv(m).convolve(zv(m));
    const Shaper ref = zvd(m);
    ASSERT_EQ(conv.size(), ref.size()) << "zeta " << zeta;
    for (std::size_t i = 0; i < ref.size(); ++i) {
      EXPECT_NEAR(conv[i].amplitude, ref[i].amplitude, 1e-14);
      EXPECT_NEAR(conv[i].time, ref[i].time, 1e-14);
    }
  }
}

TEST(Shaper, TwoModeConvolutionCancelsBothModes) {
  const Mode m1(0.5, 0.02), m2(1.7, 0.05);
  const Shaper two = zv(m1).convolve(zvd(m2));
  EXPECT_EQ(two.size(), 6u);
  EXPECT_NEAR(two.sum(), 1.0, 1e-14);
  EXPECT_LT(residual_vibration(two, m1), 1e-14);
  EXPECT_LT(residual_vibration(two, m2), 1e-14);
  // The first moment of a convolution is the sum of the moments (unit-sum factors).
  EXPECT_NEAR(two.first_moment(), zv(m1).first_moment() + zvd(m2).first_moment(), 1e-14);
}

TEST(Shaper, MergeKeepsSumAndMoment) {
  const Shaper s({{0.2, 0.0}, {0.3, 1.0}, {0.1, 1.0005}, {0.4, 2.0}});
  const Shaper m = s.merged(1e-3);
  ASSERT_EQ(m.size(), 3u);
  EXPECT_DOUBLE_EQ(m[1].amplitude, 0.4);
  EXPECT_NEAR(m[1].time, (0.3 * 1.0 + 0.1 * 1.0005) / 0.4, 1e-15);
  EXPECT_NEAR(m.sum(), s.sum(), 1e-15);
  EXPECT_NEAR(m.first_moment(), s.first_moment(), 1e-15);
  // Cancelling impulses vanish; the cluster at t = 0 stays at 0.
  const Shaper c({{1.0, 0.0}, {0.5, 1.0}, {-0.5, 1.0}});
  EXPECT_EQ(c.merged(1e-9).size(), 1u);
  const Shaper z({{0.5, 0.0}, {0.5, 1e-6}, {1.0, 1.0}});
  EXPECT_EQ(z.merged(1e-5)[0].time, 0.0);
  EXPECT_EQ(z.merged(1e-5)[0].amplitude, 1.0);
}

TEST(Shaper, ScalingAndRetuning) {
  const Mode slow(0.25, 0.1), fast(1.0, 0.1);
  const Shaper retuned = ei(slow).retuned(0.25, 1.0);
  const Shaper direct = ei(fast);
  ASSERT_EQ(retuned.size(), direct.size());
  for (std::size_t i = 0; i < direct.size(); ++i) {
    EXPECT_NEAR(retuned[i].time, direct[i].time, 1e-12);
    EXPECT_NEAR(retuned[i].amplitude, direct[i].amplitude, 1e-12);
  }
  EXPECT_DOUBLE_EQ(zv(fast).time_scaled(4.0).duration(), zv(slow).duration());
}

// Digitizing (DigitizeMethod): kSplit keeps sum and first moment, kSplitKeepMode keeps the
// vibration vector too. The sample period is not a divisor of any impulse time.
TEST(Shaper, DigitizeSplitKeepsSumAndMomentButNotVibration) {
  const Mode m(1.0, 0.05);
  const Shaper s = zv(m);
  const double ts = 0.013;
  const Shaper d = s.digitized(ts, m, DigitizeMethod::kSplit);
  EXPECT_NEAR(d.sum(), 1.0, 1e-14);
  EXPECT_NEAR(d.first_moment(), s.first_moment(), 1e-14);
  for (const Impulse& p : d.impulses())
    EXPECT_NEAR(p.time / ts, std::round(p.time / ts), 1e-9);
  // A pitfall of public implementations (docs/theory.md): linear splitting leaves O((w Ts)^2) vibration.
  const double v = residual_vibration(d, m);
  const double wts = m.omega() * ts;
  EXPECT_GT(v, 0.01 * wts * wts);
  EXPECT_LT(v, wts * wts);
}

TEST(Shaper, DigitizeKeepModeKeepsVibrationSumAndMoment) {
  for (double zeta : {0.0, 0.1, 0.3}) {
    const Mode m(1.0, zeta);
    for (const Shaper& s : {zv(m), ei(m), um_zv(m), exact_zo_like(1.0)}) {
      for (double ts : {0.001, 0.013, 0.07}) {
        const Shaper d = s.digitized(ts, m);
        EXPECT_NEAR(d.sum(), s.sum(), 1e-12);
        EXPECT_NEAR(d.first_moment(), s.first_moment(), 1e-12);
        // A positive shaper whose correction would need a negative tap keeps the plain split
        // (DigitizeSplitKeepModeKeepsAPositiveShaperPositive); the vibration is then kSplit's.
        if (d == s.digitized(ts, m, DigitizeMethod::kSplit) && s.max_partial_sum() <= 1.0 + 1e-12) {
          for (const Impulse& p : d.impulses()) EXPECT_GE(p.amplitude, 0.0);
          continue;
        }
        // The residual oscillation after both have ended is the same: equal vibration vectors
        // sum A_i exp(sigma t_i) exp(j wd t_i) (V itself is referred to each shaper's own t_n).
        EXPECT_NEAR(std::abs(mode_vector(d, m) - mode_vector(s, m)), 0.0, 1e-10) << "zeta " << zeta << " ts " << ts;
        const double decay = std::exp(-zeta * m.omega() * (d.duration() - s.duration()));
        EXPECT_NEAR(residual_vibration(d, m), residual_vibration(s, m) * decay, 1e-10);
        for (const Impulse& p : d.impulses()) EXPECT_NEAR(p.time / ts, std::round(p.time / ts), 1e-9);
      }
    }
  }
}

TEST(Shaper, DigitizedZeroOvertravelStaysZero) {
  const Shaper zo = exact_zo_like(4.486);
  ASSERT_NEAR(zo.first_moment(), 0.0, 1e-15);
  const Mode m = Mode::from_period(4.486);
  for (DigitizeMethod method : {DigitizeMethod::kSplit, DigitizeMethod::kSplitKeepMode})
    for (double ts : {0.001, 0.01, 0.05})
      EXPECT_NEAR(zo.digitized(ts, m, method).normalized_overtravel(4.486), 0.0, 1e-13);
  // Rounding to the nearest sample does not keep it.
  EXPECT_GT(std::abs(zo.digitized(0.05, m, DigitizeMethod::kNearest).normalized_overtravel(4.486)), 1e-4);
}

TEST(Shaper, DigitizeRejectsTooCoarseSampling) {
  const Mode m(1.0);
  EXPECT_TRUE(contains(error_of([&] { (void)mzv(m).digitized(0.5, m); }), "too coarse"));
}

// Second tester's finding 41: a 5 m crane's ZV digitized for a 1e-6 Hz mode (its period 1e6 s) was
// refused as "sample period 0.01 s is too coarse ... at most a quarter period, 250000 s". The cause
// is the shaper being far shorter than the mode's period; the message now says that, and the
// sampling that really is too coarse keeps its message.
TEST(Shaper, DigitizeOnAFarSlowerModeSaysWhy) {
  const Shaper s(std::vector<Impulse>{{0.5, 0.0}, {0.5, 2.2432}});
  const std::string e = error_of([&] { (void)s.digitized(0.01, Mode(1e-6)); });
  EXPECT_FALSE(contains(e, "too coarse")) << e;
  EXPECT_TRUE(contains(e, "the shaper lasts 2.2432 s, 2.24e-06 of the mode's 1e+06 s period")) << e;
  EXPECT_TRUE(contains(e, "made for a faster mode")) << e;
  // At a mode 1000x slower than the design it still works, and keeps the vibration vector exactly.
  const Mode slow(1e-3);
  const Shaper d = s.digitized(0.01, slow);
  EXPECT_NEAR(d.sum(), 1.0, 1e-12);
  EXPECT_NEAR(residual_vibration(d, slow), residual_vibration(s, slow), 1e-9);
  EXPECT_TRUE(contains(error_of([&] { (void)s.digitized(0.3, Mode(1.0)); }), "too coarse"));
}

// Finding C6's library side: a retune to an unusable frequency overflowed to inf or underflowed to
// 0 (two impulses then merge at t = 0 silently); both are errors naming the factor.
TEST(Shaper, TimeScalingRejectsOverflowAndUnderflow) {
  const Shaper s(std::vector<Impulse>{{0.5, 0.0}, {0.5, 0.5}});
  EXPECT_TRUE(contains(error_of([&] { (void)s.retuned(1.0, 1e-320); }), "factor: must be a finite number > 0, got inf"));  // 1/1e-320 = inf
  EXPECT_TRUE(contains(error_of([&] { (void)s.retuned(1.0, 1e308); }), "0.5 s becomes 5e-309 s, outside the normal"));
  EXPECT_TRUE(contains(error_of([&] { (void)s.time_scaled(1e308).time_scaled(10.0); }), "time scale factor 10: impulse "
                                                                                          "time 5e+307 s becomes inf s"));
  EXPECT_DOUBLE_EQ(s.retuned(1.0, 1e12)[1].time, 0.5e-12);  // the Mode range's end works
  EXPECT_DOUBLE_EQ(s.retuned(1.0, 1e-12)[1].time, 0.5e12);
}

// Finding 27: the correction of kSplitKeepMode gave the positive ZV a negative tap (5 m, 10 ms:
// 0.5, 0.2839, 0.2705, -0.0544; partial sums up to 1.0544, so a step command was overshot by 5.4 %;
// the worst over 1-30 m and 0.5-20 ms was 1.0625). A positive shaper now stays positive: every
// digitized ZV / ZVD / MZV / EI over that grid has amplitudes >= 0 and partial sums <= 1, and where
// the plain split was kept its residual vibration stays small (measured worst below).
TEST(Shaper, DigitizeSplitKeepModeKeepsAPositiveShaperPositive) {
  const Mode five = Mode::from_cable_length(5.0);
  const Shaper zv5 = zv(five).digitized(0.01, five);
  EXPECT_LE(zv5.max_partial_sum(), 1.0 + 1e-12);
  for (const Impulse& p : zv5.impulses()) EXPECT_GE(p.amplitude, 0.0);
  int fallbacks = 0, cases = 0;
  double worst_v = 0.0;
  for (double length : {1.0, 2.0, 3.0, 5.0, 8.0, 12.0, 20.0, 30.0})
    for (double ts : {0.0005, 0.001, 0.002, 0.004, 0.005, 0.01, 0.013, 0.02})
      for (double zeta : {0.0, 0.05}) {
        const Mode m(Mode::from_cable_length(length).frequency_hz(), zeta);
        for (const Shaper& s : {zv(m), zvd(m), mzv(m), ei(m)}) {
          const Shaper d = s.digitized(ts, m);
          ++cases;
          EXPECT_NEAR(d.sum(), 1.0, 1e-12);
          EXPECT_NEAR(d.first_moment(), s.first_moment(), 1e-12 * (1 + s.duration()));
          EXPECT_LE(d.max_partial_sum(), 1.0 + 1e-12) << length << " m, Ts " << ts;
          for (const Impulse& p : d.impulses()) EXPECT_GE(p.amplitude, 0.0) << length << " m, Ts " << ts;
          if (d == s.digitized(ts, m, DigitizeMethod::kSplit) &&
              std::abs(mode_vector(d, m) - mode_vector(s, m)) > 1e-9) {
            ++fallbacks;
            worst_v = std::max(worst_v, residual_vibration(d, m));
          }
        }
      }
  EXPECT_GT(fallbacks, 0);
  EXPECT_LT(fallbacks, cases);
  // kSplit's residual is O((w Ts)^2): at most ~(w Ts)^2 / 8 for these; 2e-3 bounds the grid's
  // worst (20 ms on a 1 m cable, w Ts = 0.063).
  EXPECT_LT(worst_v, 2e-3);
  std::printf("positive-shaper fallbacks to kSplit: %d of %d cases, worst residual V %.3g\n", fallbacks, cases, worst_v);
}
