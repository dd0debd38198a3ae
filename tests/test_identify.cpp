// Identification against synthetic data with known truth, and the recommendation.
#include <cmath>
#include <numbers>
#include <random>
#include <sstream>

#include <gtest/gtest.h>

#include "inshape/spec.hpp"

#include "identify_signals.hpp"
#include "inshape/analysis.hpp"
#include "inshape/crane.hpp"
#include "inshape/identify.hpp"
#include "inshape/recommend.hpp"

namespace {

using inshape::IdentifiedMode;
using inshape_test::TrueMode;

bool contains(double lo, double hi, double v) { return lo <= v && v <= hi; }

// ---------------------------------------------------------------------------------------------
// Free decay
// ---------------------------------------------------------------------------------------------

TEST(FreeDecay, CraneSwingWithNoiseOffsetAndDrift) {
  const auto t = inshape_test::uniform_times(50.0, 60.0);
  const auto x = inshape_test::free_decay(t, {{0.25, 0.02, 1.0, 0.7}}, 0.3, 0.01, 0.02, 1);
  const inshape::Identification id = inshape::identify_free_decay(t, x);
  ASSERT_EQ(id.modes.size(), 1u);
  const IdentifiedMode& m = id.modes[0];
  EXPECT_NEAR(m.frequency_hz, 0.25, 0.005 * 0.25);
  EXPECT_NEAR(m.damping, 0.02, 0.2 * 0.02);
  EXPECT_TRUE(contains(m.frequency_ci_lo, m.frequency_ci_hi, 0.25)) << m.frequency_ci_lo << " " << m.frequency_ci_hi;
  EXPECT_TRUE(contains(m.damping_ci_lo, m.damping_ci_hi, 0.02)) << m.damping_ci_lo << " " << m.damping_ci_hi;
  // Amplitude at the detected start of the decay (the largest deviation).
  const double t0 = id.curves.at(0).x.at(0);
  EXPECT_NEAR(m.amplitude, std::exp(-0.02 * 2 * std::numbers::pi * 0.25 * t0), 0.05);
  EXPECT_EQ(id.method, "free-decay");
}

TEST(FreeDecay, TwoModes) {
  const auto t = inshape_test::uniform_times(40.0, 40.0);
  const std::vector<TrueMode> truth{{0.22, 0.01, 1.0, 0.2}, {0.93, 0.03, 0.4, 1.9}};
  const auto x = inshape_test::free_decay(t, truth, -0.1, 0.004, 0.01, 2);
  inshape::FreeDecayOptions o;
  o.modes = 2;
  o.start_time = 0.0;
  const inshape::Identification id = inshape::identify_free_decay(t, x, o);
  ASSERT_EQ(id.modes.size(), 2u);
  for (std::size_t k = 0; k < 2; ++k) {
    EXPECT_NEAR(id.modes[k].frequency_hz, truth[k].f, 0.005 * truth[k].f) << k;
    EXPECT_NEAR(id.modes[k].damping, truth[k].zeta, 0.2 * truth[k].zeta) << k;
  }
}

TEST(FreeDecay, PrinterRingingAt3200Hz) {
  const auto t = inshape_test::uniform_times(3200.0, 0.6);
  const auto x = inshape_test::free_decay(t, {{47.0, 0.06, 2000.0, 0.0}, {118.0, 0.08, 500.0, 1.0}}, 9800.0, 0.0, 60.0, 3);
  inshape::FreeDecayOptions o;
  o.modes = 2;
  const inshape::Identification id = inshape::identify_free_decay(t, x, o);
  ASSERT_EQ(id.modes.size(), 2u);
  EXPECT_NEAR(id.modes[0].frequency_hz, 47.0, 0.005 * 47.0);
  EXPECT_NEAR(id.modes[0].damping, 0.06, 0.2 * 0.06);
  EXPECT_NEAR(id.modes[1].frequency_hz, 118.0, 0.005 * 118.0);
  EXPECT_NEAR(id.modes[1].damping, 0.08, 0.2 * 0.08);
}

// The 95 % intervals cover the truth about 95 % of the time (white noise: the fit's assumption).
TEST(FreeDecay, ConfidenceIntervalsCoverAtTheStatedRate) {
  const auto t = inshape_test::uniform_times(20.0, 40.0);
  int f_in = 0, z_in = 0;
  const int runs = 200;
  for (int s = 0; s < runs; ++s) {
    const auto x = inshape_test::free_decay(t, {{0.4, 0.03, 1.0, 0.3 * s}}, 0.05, 0.002, 0.05, 100u + static_cast<unsigned>(s));
    inshape::FreeDecayOptions o;
    o.start_time = 0.0;
    const IdentifiedMode m = inshape::identify_free_decay(t, x, o).modes.at(0);
    f_in += contains(m.frequency_ci_lo, m.frequency_ci_hi, 0.4);
    z_in += contains(m.damping_ci_lo, m.damping_ci_hi, 0.03);
  }
  // Binomial(200, 0.95): 95 % of runs land in [184, 196]; [180, 198] is ~4 sigma wide.
  EXPECT_GE(f_in, 180);
  EXPECT_LE(f_in, 198);
  EXPECT_GE(z_in, 180);
  EXPECT_LE(z_in, 198);
  RecordProperty("frequency_coverage", f_in);
  RecordProperty("damping_coverage", z_in);
}

TEST(FreeDecay, UnevenSamplingIsHandledAndSaid) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> jitter(-0.3, 0.3);
  std::vector<double> t;
  for (int i = 0; i < 3000; ++i) t.push_back((i + jitter(rng)) / 50.0);
  const auto x = inshape_test::free_decay(t, {{0.3, 0.015, 1.0, 0.0}}, 0.0, 0.0, 0.02, 8);
  const inshape::Identification id = inshape::identify_free_decay(t, x);
  EXPECT_NEAR(id.modes.at(0).frequency_hz, 0.3, 0.005 * 0.3);
  EXPECT_NEAR(id.modes.at(0).damping, 0.015, 0.2 * 0.015);
  ASSERT_FALSE(id.warnings.empty());
  EXPECT_NE(id.warnings[0].find("uneven sampling"), std::string::npos);
}

TEST(FreeDecay, SeveralRecordsCombineAndNarrowTheInterval) {
  const auto t = inshape_test::uniform_times(20.0, 30.0);
  std::vector<inshape::Trace> traces;
  for (unsigned s = 0; s < 3; ++s)
    traces.push_back({"rec" + std::to_string(s), t, {"angle"},
                      {inshape_test::free_decay(t, {{0.5, 0.02, 1.0, s * 1.0}}, 0.0, 0.0, 0.05, 20 + s)}, 0, false});
  inshape::FreeDecayOptions o;
  o.start_time = 0.0;
  const auto one = inshape::identify_free_decay({traces[0]}, o);
  const auto all = inshape::identify_free_decay(traces, o);
  ASSERT_EQ(all.modes.size(), 1u);
  const double w1 = one.modes[0].frequency_ci_hi - one.modes[0].frequency_ci_lo;
  const double w3 = all.modes[0].frequency_ci_hi - all.modes[0].frequency_ci_lo;
  EXPECT_NEAR(w3 / w1, 1 / std::sqrt(3.0), 0.15);
  EXPECT_NEAR(all.modes[0].frequency_hz, 0.5, 0.005 * 0.5);
}

// The payload of our own nonlinear crane model swinging after a stop (seed Section III crane).
TEST(FreeDecay, NonlinearCraneSwayAfterAStop) {
  inshape::CraneParameters crane;
  crane.cable_length = 5.0;
  crane.damping = 0.01;
  const auto command = inshape::VelocityProfile::trapezoid(0.0, 0.35, 0.5, 10.0);
  inshape::SimulationOptions so;
  so.output_period = 0.02;
  so.end_time = 70.0;
  const auto samples = inshape::simulate(crane, inshape::CraneModel::kNonlinear, command, so);
  std::vector<double> t, angle;
  std::mt19937_64 rng(5);
  std::normal_distribution<double> n(0.0, 2e-4);  // ~0.01 degree encoder noise
  for (const auto& s : samples)
    if (s.t >= 11.0) t.push_back(s.t), angle.push_back(s.angle + n(rng));
  const inshape::Identification id = inshape::identify_free_decay(t, angle);
  const inshape::Mode truth = inshape::pendulum_mode(crane);
  ASSERT_EQ(id.modes.size(), 1u);
  EXPECT_NEAR(id.modes[0].frequency_hz, truth.frequency_hz(), 0.005 * truth.frequency_hz());
  EXPECT_NEAR(id.modes[0].damping, 0.01, 0.2 * 0.01);
}

TEST(FreeDecay, BadOptions) {
  const auto t = inshape_test::uniform_times(20.0, 10.0);
  const auto x = inshape_test::free_decay(t, {{1.0, 0.02, 1.0, 0.0}}, 0, 0, 0.01, 1);
  inshape::FreeDecayOptions o;
  o.modes = 0;
  EXPECT_THROW(inshape::identify_free_decay(t, x, o), std::invalid_argument);
  o.modes = 1;
  o.band_lo_hz = 3;
  o.band_hi_hz = 2;
  EXPECT_THROW(inshape::identify_free_decay(t, x, o), std::invalid_argument);
  o.band_lo_hz = 4;
  o.band_hi_hz = 8;  // no mode there: either no peak at all, or a fit of noise that says so
  try {
    const auto id = inshape::identify_free_decay(t, x, o);
    bool said = false;
    for (const auto& w : id.warnings) said = said || w.find("poorly determined") != std::string::npos;
    EXPECT_TRUE(said);
  } catch (const std::runtime_error&) {
  }
}

// ---------------------------------------------------------------------------------------------
// Spectrum
// ---------------------------------------------------------------------------------------------

// Welch against a direct DFT (O(N^2), no FFT) of the same segments.
TEST(Spectrum, WelchEqualsDirectDft) {
  std::mt19937_64 rng(11);
  std::normal_distribution<double> n(0.0, 1.0);
  std::vector<double> x(300);
  for (double& v : x) v = n(rng) + 3.0;
  const double fs = 100.0;
  const std::size_t seg = 64;
  const inshape::Psd psd = inshape::welch_psd(x, fs, seg);
  std::vector<double> ref(seg / 2 + 1, 0.0);
  double w2 = 0;
  std::vector<double> w(seg);
  for (std::size_t i = 0; i < seg; ++i) w[i] = 0.5 - 0.5 * std::cos(2 * std::numbers::pi * static_cast<double>(i) / static_cast<double>(seg)), w2 += w[i] * w[i];
  int count = 0;
  for (std::size_t s = 0; s + seg <= x.size(); s += seg / 2, ++count) {
    double mean = 0;
    for (std::size_t i = 0; i < seg; ++i) mean += x[s + i] / seg;
    for (std::size_t k = 0; k <= seg / 2; ++k) {
      double re = 0, im = 0;
      for (std::size_t i = 0; i < seg; ++i) {
        const double a = -2 * std::numbers::pi * static_cast<double>(k * i) / static_cast<double>(seg);
        re += (x[s + i] - mean) * w[i] * std::cos(a);
        im += (x[s + i] - mean) * w[i] * std::sin(a);
      }
      ref[k] += (re * re + im * im) / (fs * w2) * ((k == 0 || k == seg / 2) ? 1 : 2);
    }
  }
  ASSERT_EQ(psd.segments, static_cast<std::size_t>(count));
  for (std::size_t k = 0; k <= seg / 2; ++k) EXPECT_NEAR(psd.density[k], ref[k] / count, 1e-12 * (1 + ref[k])) << k;
}

// The window correction matters: a peak of true half-power width ~ 1 bin reads far wider.
TEST(Spectrum, HalfPowerCorrectionForTheWindow) {
  const double fs = 3200, fn = 40, zeta = 0.02;
  const std::size_t seg = 2048;  // 1.5625 Hz bins; true width 2 zeta fn = 1.6 Hz
  // Long stationary white-noise base excitation gives E[PSD] = |T|^2 (x) kernel; a direct check:
  // simulate it and compare the corrected damping with the naive one.
  std::mt19937_64 rng(3);
  std::normal_distribution<double> n(0.0, 1.0);
  const double w = 2 * std::numbers::pi * fn, h = 1 / fs;
  // Exact discretization of y'' + 2 zeta w y' + w^2 y = -a_b with a_b held over each sample.
  std::vector<double> a;
  double y = 0, v = 0;
  const int sub = 8;
  for (int i = 0; i < 3200 * 200; ++i) {
    const double ab = n(rng);
    for (int s = 0; s < sub; ++s) {  // semi-implicit Euler at 8x, ample for w h / 8 = 0.01
      v += h / sub * (-ab - 2 * zeta * w * v - w * w * y);
      y += h / sub * v;
    }
    a.push_back(-2 * zeta * w * v - w * w * y);
  }
  std::vector<double> t(a.size());
  for (std::size_t i = 0; i < t.size(); ++i) t[i] = static_cast<double>(i) / fs;
  inshape::SpectrumOptions o;
  o.segment = seg;
  o.band_lo_hz = 10;
  o.band_hi_hz = 200;
  const inshape::Identification id = inshape::identify_spectrum(t, a, o);
  ASSERT_EQ(id.modes.size(), 1u);
  EXPECT_NEAR(id.modes[0].frequency_hz, fn, 0.01 * fn);
  EXPECT_NEAR(id.modes[0].damping, zeta, 0.2 * zeta);
  // The uncorrected half-power estimate from the same PSD would be ~1.6x too large.
  const inshape::Psd psd = inshape::welch_psd(a, fs, seg);
  std::size_t k = 0;
  for (std::size_t i = 7; i < psd.density.size() / 4; ++i)
    if (psd.density[i] > psd.density[k]) k = i;
  std::size_t l = k, r = k;
  while (psd.density[l] > psd.density[k] / 2) --l;
  while (psd.density[r] > psd.density[k] / 2) ++r;
  const double naive = static_cast<double>(r - l - 1) * fs / static_cast<double>(seg) / (2 * fn);
  EXPECT_GT(naive, 1.3 * zeta);
}

struct SweepCase {
  double fn, zeta;
};

class KlipperSweep : public testing::TestWithParam<SweepCase> {};

TEST_P(KlipperSweep, PeakAndDampingWithin2And35Percent) {
  const SweepCase c = GetParam();
  const double fs = 3200;
  // Klipper's defaults: 5..133 Hz at 1 Hz/s, accel_per_hz 75 mm/s^2; a noisy accelerometer
  // (ADXL345 noise ~ 100 mm/s^2 RMS at 3200 Hz) with gravity on the axis.
  const auto a = inshape_test::klipper_sweep(fs, 5, 133, 1.0, c.fn, c.zeta, 75.0, 100.0, 9);
  std::vector<double> t(a.size()), az(a.size());
  for (std::size_t i = 0; i < t.size(); ++i) t[i] = static_cast<double>(i) / fs;
  for (std::size_t i = 0; i < t.size(); ++i) az[i] = a[i] + 9806.65;
  inshape::Trace trace{"sweep", t, {"accel_x"}, {az}, 0, true};
  const inshape::Identification id = inshape::identify_spectrum({trace});
  ASSERT_EQ(id.modes.size(), 1u);
  EXPECT_NEAR(id.modes[0].frequency_hz, c.fn, 0.02 * c.fn);
  EXPECT_NEAR(id.modes[0].damping, c.zeta, 0.35 * c.zeta);
  RecordProperty("frequency_error_pct", std::to_string(100 * (id.modes[0].frequency_hz / c.fn - 1)));
  RecordProperty("damping_error_pct", std::to_string(100 * (id.modes[0].damping / c.zeta - 1)));
}

INSTANTIATE_TEST_SUITE_P(Modes, KlipperSweep,
                         testing::Values(SweepCase{38.0, 0.10}, SweepCase{55.0, 0.05}, SweepCase{72.0, 0.15},
                                         SweepCase{45.0, 0.03}),
                         [](const testing::TestParamInfo<SweepCase>& p) {
                           return "f" + std::to_string(static_cast<int>(p.param.fn)) + "_zeta" +
                                  std::to_string(static_cast<int>(std::lround(100 * p.param.zeta)));
                         });

// Crane sway (0.05..2 Hz) at log rates of 20..1000 Hz and 10..120 s, free decays and randomly
// excited responses, with known truth. The default segment and band find the mode: a free decay
// within 2 %, and the truth inside the 95 % interval (at that rate); a record too short to resolve it (fewer than 4 cycles in it) is an
// error that says so, never a confident wrong frequency.
TEST(Spectrum, FindsCraneSway) {
  std::mt19937_64 rng(5);
  std::normal_distribution<double> n(0.0, 1.0);
  int found = 0, refused = 0, covered = 0;
  for (double f : {0.05, 0.21, 0.8, 2.0})
    for (double zeta : {0.002, 0.02})
      for (double rate : {20.0, 1000.0})
        for (double duration : {10.0, 60.0, 120.0})
          for (int kind = 0; kind < 2; ++kind) {  // 0: free decay with 2 % noise, 1: white-noise excited
            const std::vector<double> t = inshape_test::uniform_times(rate, duration);
            std::vector<double> x;
            if (kind == 0) {
              x = inshape_test::free_decay(t, {{f, zeta, 1.0, 0.3}}, 0.2, 0.0, 0.02, 7);
            } else {
              // y'' + 2 zeta w y' + w^2 y = noise, semi-implicit Euler at 20x the rate, plus 2 % noise.
              const double w = 2 * std::numbers::pi * f, h = 1 / (20 * rate);
              double y = 0, v = 0;
              for (std::size_t i = 0; i < t.size(); ++i) {
                for (int j = 0; j < 20; ++j) {
                  v += h * (-2 * zeta * w * v - w * w * y + w * w * n(rng) / std::sqrt(h * rate));
                  y += h * v;
                }
                x.push_back(y);
              }
              double rms = 0;
              for (double q : x) rms += q * q / static_cast<double>(x.size());
              for (double& q : x) q += 0.02 * std::sqrt(rms) * n(rng);
            }
            const std::string what = ::testing::PrintToString(std::vector<double>{f, zeta, rate, duration, double(kind)});
            const bool resolvable = f * duration >= 4.5;
            try {
              const inshape::Identification id = inshape::identify_spectrum(t, x);
              ASSERT_TRUE(resolvable || f * duration >= 4.0) << what << " read " << id.modes.at(0).frequency_hz;
              ASSERT_EQ(id.modes.size(), 1u) << what;
              const IdentifiedMode& m = id.modes[0];
              // A free decay pins the frequency; a random response over a few of its correlation
              // times (1 / (zeta w)) only as well as its interval says (checked by the coverage): a single
              // periodogram of 12 cycles at 0.21 Hz reads 0.166 Hz.
              EXPECT_NEAR(m.frequency_hz, f, (kind == 0 ? 0.02 : 0.25) * f) << what;
              covered += contains(m.frequency_ci_lo, m.frequency_ci_hi, f);
              ++found;
            } catch (const std::runtime_error& e) {
              EXPECT_FALSE(resolvable) << what << ": " << e.what();
              const std::string m = e.what();  // the peak seen but unresolved, or the sway below the band
              EXPECT_TRUE(m.find("needed to resolve it") != std::string::npos || m.find(", 4 are needed") != std::string::npos) << m;
              ++refused;
            }
          }
  EXPECT_EQ(found + refused, 4 * 2 * 2 * 3 * 2);
  EXPECT_GE(found, 70);  // 72: the rest hold fewer than 4.5 cycles
  EXPECT_GE(covered, 0.95 * found);
}

// A segment that cannot resolve the sway, and a band that leaves its strongest component out: an
// error with what to do, or (band given) a warning; never the ignored peak's neighbour instead.
TEST(Spectrum, StrongestComponentOutsideTheBandOrUnresolvedIsSaid) {
  const std::vector<double> t = inshape_test::uniform_times(50.0, 30.0);
  const std::vector<double> x = inshape_test::free_decay(t, {{0.21, 0.003, 0.05, 0.0}}, 0.0, 0.0, 0.0005, 1);
  inshape::SpectrumOptions o;
  o.segment = 256;  // 0.195 Hz bins: the sway is in bin 1
  try {
    inshape::identify_spectrum(t, x, o);
    ADD_FAILURE() << "no error";
  } catch (const std::runtime_error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("the strongest component (0.1953 Hz"), std::string::npos) << m;
    EXPECT_NE(m.find("use a segment of 1024 samples or more"), std::string::npos) << m;
  }
  o.segment = 512;  // the peak at 2.2 bins
  try {
    inshape::identify_spectrum(t, x, o);
    ADD_FAILURE() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("fewer than the 4 needed to resolve it: use a segment of 942 samples or more"), std::string::npos)
        << e.what();
  }
  o.segment = 1024;  // 4.3 bins: found
  EXPECT_NEAR(inshape::identify_spectrum(t, x, o).modes.at(0).frequency_hz, 0.21, 0.004);
  o.segment = 0;
  o.band_lo_hz = 0.5;  // a band that leaves the sway out: the 1 Hz ripple is found, with a warning
  o.band_hi_hz = 20;
  std::vector<double> y = x;
  for (std::size_t i = 0; i < y.size(); ++i) y[i] += 0.001 * std::cos(2 * std::numbers::pi * 1.3 * t[i]);
  const inshape::Identification id = inshape::identify_spectrum(t, y, o);
  ASSERT_EQ(id.modes.size(), 1u);
  EXPECT_NEAR(id.modes[0].frequency_hz, 1.3, 0.01);
  bool warned = false;
  for (const std::string& w : id.warnings) warned = warned || w.find("the strongest component (0.2") != std::string::npos;
  EXPECT_TRUE(warned);
}

// Method auto on a long undamped sway (constant amplitude: the RMS does not fall) is a free decay.
TEST(Identify, AutoTakesASteadySwayAsAFreeDecay) {
  const std::vector<double> t = inshape_test::uniform_times(100.0, 49.0);
  std::vector<double> x = inshape_test::free_decay(t, {{0.2229, 0.0, 0.06, 1.0}}, 0.0, 0.0, 0.0003, 3);
  for (std::size_t i = 0; i < 100; ++i) x[i] *= static_cast<double>(i) / 100.0;  // the stop: sway builds up
  const inshape::Identification id = inshape::identify({inshape::Trace{"sway", t, {"angle"}, {x}, 0, false}});
  EXPECT_EQ(id.method, "free-decay");
  ASSERT_EQ(id.modes.size(), 1u);
  EXPECT_NEAR(id.modes[0].frequency_hz, 0.2229, 1e-4);
  EXPECT_LT(std::abs(id.modes[0].damping), 1e-3);
  ASSERT_FALSE(id.warnings.empty());
  EXPECT_NE(id.warnings[0].find("its envelope follows an exponential"), std::string::npos) << id.warnings[0];
}

TEST(Spectrum, TwoAxesFromTwoKlipperFiles) {
  const double fs = 3200;
  const auto ax = inshape_test::klipper_sweep(fs, 5, 133, 2.0, 42.0, 0.08, 75.0, 100.0, 1);
  const auto ay = inshape_test::klipper_sweep(fs, 5, 133, 2.0, 61.0, 0.06, 75.0, 100.0, 2);
  std::vector<double> t(ax.size());
  for (std::size_t i = 0; i < t.size(); ++i) t[i] = static_cast<double>(i) / fs;
  const inshape::Identification id = inshape::identify_spectrum(
      {inshape::Trace{"x.csv", t, {"accel_x"}, {ax}, 0, true}, inshape::Trace{"y.csv", t, {"accel_y"}, {ay}, 0, true}});
  ASSERT_EQ(id.modes.size(), 2u);
  EXPECT_EQ(id.modes[0].axis, "accel_x");
  EXPECT_NEAR(id.modes[0].frequency_hz, 42.0, 0.02 * 42.0);
  EXPECT_EQ(id.modes[1].axis, "accel_y");
  EXPECT_NEAR(id.modes[1].frequency_hz, 61.0, 0.02 * 61.0);
  EXPECT_NEAR(id.modes[1].damping, 0.06, 0.35 * 0.06);
}

// ---------------------------------------------------------------------------------------------
// CSV traces
// ---------------------------------------------------------------------------------------------

std::string rows(int n, double dt = 0.01) {
  std::string s;
  for (int i = 0; i < n; ++i) s += std::to_string(i * dt) + "," + std::to_string(std::sin(i * 0.3)) + "\n";
  return s;
}

TEST(TraceCsv, KlipperHeaderAndColumns) {
  std::istringstream in("#time,accel_x,accel_y,accel_z\n" + [] {
    std::string s;
    for (int i = 0; i < 20; ++i) s += std::to_string(100 + i / 3200.0) + ",1.5,-2,9800\n";
    return s;
  }());
  const inshape::Trace t = inshape::read_trace_csv(in, "raw_data_x.csv");
  EXPECT_TRUE(t.klipper);
  ASSERT_EQ(t.names.size(), 3u);
  EXPECT_EQ(t.names[2], "accel_z");
  EXPECT_EQ(t.columns[2][5], 9800);
}

void expect_error(const std::string& text, const std::string& needle) {
  std::istringstream in(text);
  try {
    inshape::read_trace_csv(in, "f.csv");
    FAIL() << "no error for: " << needle;
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

TEST(TraceCsv, BadRowsNameTheLine) {
  expect_error("t,x\n" + rows(5) + "0.05,nan\n" + rows(20, 1.0).substr(0), "line 7: column 'x' is not finite");
  expect_error("t,x\n" + rows(5) + "0.05,abc\n", "line 7: column 'x' is not a number ('abc')");
  expect_error("t,x\n" + rows(5) + "0.04,1\n", "line 7: time 0.04 does not increase (line 6 has 0.04): repeated timestamp");
  expect_error("t,x\n" + rows(5) + "1,2,3\n", "line 7: has 3 fields, the header has 2");
  expect_error("x,t\n" + rows(20), "line 1: the header's first column must be the time");
  expect_error("t,x\n" + rows(5), "5 data rows, at least 16");
}

// Findings 33, 36, 37: a repeated column name is an error naming both columns (results are keyed
// by name); a bad row is a BadTraceRowError naming no CLI option (the front ends add theirs); a
// value that underflows a double reads as 0, one that overflows is not finite.
TEST(TraceCsv, RepeatedNamesBadRowTypeAndUnderflow) {
  expect_error("time,x,x\n" + rows(20), "f.csv: line 1: column 'x' appears twice (columns 2 and 3)");
  expect_error("t,a,b,a\n" + rows(20), "line 1: column 'a' appears twice (columns 2 and 4)");
  std::istringstream bad("t,x\n" + rows(5) + "0.05,nan\n" + rows(20, 1.0));
  try {
    inshape::read_trace_csv(bad, "f.csv");
    FAIL() << "no error for a NaN";
  } catch (const inshape::BadTraceRowError& e) {
    EXPECT_EQ(std::string(e.what()), "f.csv: line 7: column 'x' is not finite ('nan')");
  }
  std::istringstream tiny("t,x\n" + rows(20) + "5,1e-400\n6,-2.5e-99999\n7,1e-310\n");
  const inshape::Trace t = inshape::read_trace_csv(tiny, "f.csv");
  ASSERT_EQ(t.time.size(), 23u);
  EXPECT_EQ(t.columns[0][20], 0.0);
  EXPECT_EQ(t.columns[0][21], 0.0);
  EXPECT_TRUE(std::signbit(t.columns[0][21]));
  EXPECT_EQ(t.columns[0][22], 1e-310);  // a denormal reads as it is
  expect_error("t,x\n" + rows(20) + "5,1e400\n", "line 22: column 'x' is not a number ('1e400')");
}

// A line longer than 64 KiB (a file without line ends: /dev/zero, a binary) is refused after that
// much, not read whole; a line of exactly the bound is read.
TEST(TraceCsv, LinesAreBounded) {
  expect_error(std::string(70000, 'a'), "f.csv: line 1: longer than 65536 bytes (not a CSV trace?), starting 'aaaa");
  expect_error(std::string(70000, '\0'), "starting '\\x00\\x00");
  expect_error("t,x\n" + rows(3) + "0.5," + std::string(70000, '1') + "\n", "f.csv: line 5: longer than 65536 bytes");
  std::istringstream exact("t," + std::string(65534, 'x') + "\n" + rows(20));  // 65536 bytes, then the '\n'
  EXPECT_EQ(inshape::read_trace_csv(exact, "f.csv").time.size(), 20u);
  std::istringstream last("t,x\n" + rows(20) + "5,1");  // the last line without a '\n' is read
  EXPECT_EQ(inshape::read_trace_csv(last, "f.csv").time.back(), 5.0);
}

TEST(TraceCsv, SkipBadRowsCounts) {
  std::istringstream in("t,x\n" + rows(10) + "0.09,1\nbad,row\n0.5,nan\n" + std::string("1.0,2\n1.1,3\n1.2,4\n1.3,5\n1.4,6\n1.5,7\n1.6,8\n"));
  inshape::TraceReadOptions o;
  o.skip_bad_rows = true;
  const inshape::Trace t = inshape::read_trace_csv(in, "f.csv", o);
  EXPECT_EQ(t.skipped_rows, 3u);
  EXPECT_EQ(t.time.size(), 17u);
}

// ---------------------------------------------------------------------------------------------
// Recommendation
// ---------------------------------------------------------------------------------------------

double dense_worst(const inshape::Shaper& s, const inshape::RecommendOptions& o) {
  double worst = 0;
  for (int j = 0; j <= 6; ++j)
    for (int i = 0; i <= 6000; ++i) {
      const double f = o.band_lo_hz + (o.band_hi_hz - o.band_lo_hz) * i / 6000.0;
      const double z = o.damping_lo + (o.damping_hi - o.damping_lo) * j / 6.0;
      worst = std::max(worst, inshape::residual_vibration(s, f, z));
    }
  return worst;
}

inshape::RecommendOptions band(double f, double rel, double z, double zlo, double zhi) {
  inshape::RecommendOptions o;
  o.frequency_hz = f;
  o.band_lo_hz = f * (1 - rel);
  o.band_hi_hz = f * (1 + rel);
  o.damping = z;
  o.damping_lo = zlo;
  o.damping_hi = zhi;
  return o;
}

TEST(Recommend, ShortestThatKeepsVBelowTolerance) {
  const inshape::RecommendOptions o = band(0.3, 0.1, 0.02, 0.0, 0.05);
  const inshape::Recommendation r = inshape::recommend(o);
  ASSERT_GE(r.best, 0);
  const auto& best = r.candidates[static_cast<std::size_t>(r.best)];
  // Independent dense check of the winner and of every shorter candidate.
  EXPECT_LE(dense_worst(*best.shaper, o), o.vtol * 1.0001);
  for (const auto& c : r.candidates) {
    if (!c.shaper) continue;
    const double dense = dense_worst(*c.shaper, o);
    EXPECT_NEAR(c.worst_vibration, dense, 1e-4) << c.spec;
    EXPECT_GE(c.worst_vibration, dense - 1e-9) << c.spec;  // the refined maximum is never below the grid's
    if (c.duration_s < best.duration_s) {
      EXPECT_GT(dense, o.vtol) << c.spec;
    }
  }
  EXPECT_NE(r.line.find("Recommended: "), std::string::npos);
  // The band-sized candidates (si, si-zo) report the spec they were designed from, damping range
  // included, in the spec grammar: designing that spec gives the same shaper (checked on si, the
  // cheaper one to design again).
  int sized = 0;
  for (const auto& c : r.candidates) {
    if (!c.shaper || c.spec.find(":insensitivity=") == std::string::npos) continue;
    ++sized;
    EXPECT_NE(c.spec.find(",damping_lo=0,damping_hi=0.05"), std::string::npos) << c.spec;
    if (c.candidate == "si") {
      EXPECT_EQ(inshape::parse_shaper(c.spec, inshape::Mode(c.design_frequency_hz, c.design_damping)), *c.shaper) << c.spec;
    }
  }
  EXPECT_GE(sized, 2);
}

TEST(Recommend, ZeroOvertravelPicksAZoShaperSizedToTheBand) {
  inshape::RecommendOptions o = band(0.223, 0.09, 0.0, 0.0, 0.0);
  o.max_overtravel = 0.0;
  const inshape::Recommendation r = inshape::recommend(o);
  ASSERT_GE(r.best, 0);
  const auto& best = r.candidates[static_cast<std::size_t>(r.best)];
  EXPECT_NEAR(best.normalized_overtravel, 0.0, 1e-6);
  EXPECT_EQ(best.candidate, "si-zo");  // ZV-ZO alone leaves V > 5 % at +-9 %
  EXPECT_LE(dense_worst(*best.shaper, o), o.vtol * 1.001);
  for (const auto& c : r.candidates)
    if (c.shaper && c.meets_vtol && std::abs(c.normalized_overtravel) <= 1e-6) {
      EXPECT_GE(c.duration_s, best.duration_s - 1e-12);
    }
}

TEST(Recommend, FromAnIdentification) {
  const auto t = inshape_test::uniform_times(20.0, 60.0);
  const auto x = inshape_test::free_decay(t, {{0.3, 0.02, 1.0, 0.0}}, 0, 0, 0.02, 4);
  const auto id = inshape::identify_free_decay(t, x);
  const inshape::RecommendOptions o = inshape::recommend_options_from(id, 0.05);
  EXPECT_NEAR(o.band_lo_hz, 0.3 * 0.95, 0.002);
  EXPECT_NEAR(o.band_hi_hz, 0.3 * 1.05, 0.002);
  EXPECT_LE(o.damping_lo, o.damping);
  const inshape::Recommendation r = inshape::recommend(o);
  EXPECT_GE(r.best, 0);
}

TEST(Recommend, BadInput) {
  inshape::RecommendOptions o = band(1.0, 0.1, 0.0, 0.0, 0.0);
  o.band_lo_hz = 1.2;
  EXPECT_THROW(inshape::recommend(o), std::invalid_argument);
  o = band(1.0, 0.1, 0.0, 0.0, 0.0);
  o.vtol = 0;
  EXPECT_THROW(inshape::recommend(o), std::invalid_argument);
  o = band(1.0, 0.1, 0.0, 0.0, 0.0);
  o.candidates = {"zv", "nope"};
  EXPECT_THROW(inshape::recommend(o), std::invalid_argument);
  // A design that cannot be met stays in the table with its error: EI3 covers damping <= 0.2.
  o = band(1.0, 0.1, 0.25, 0.25, 0.25);
  o.candidates = {"ei3", "zvd"};
  const auto r = inshape::recommend(o);
  EXPECT_FALSE(r.candidates[0].shaper.has_value());
  EXPECT_NE(r.candidates[0].error.find("0.2"), std::string::npos) << r.candidates[0].error;
  EXPECT_EQ(r.best, 1);
}

}  // namespace

// Finding E24: a 3200 Hz log with %.6f stamps (Klipper) has intervals of 312 or 313 us; the median
// read 3194.89 Hz (-0.16 %). The least-squares rate is right to ~1e-7 with known truth, for other
// rates and roundings too, and an epoch offset does not cost digits; exact stamps stay exact.
TEST(Sampling, RoundedStampsGiveTheTrueRate) {
  struct Case {
    double rate, decimals, t0;
  };
  for (const Case c : {Case{3200, 6, 0}, Case{3200, 6, 1765000000}, Case{1000, 3, 12.5}, Case{2998, 5, 0},
                       Case{333, 4, 100}}) {
    const double scale = std::pow(10.0, c.decimals);
    std::vector<double> t;
    for (int k = 0; k < 20000; ++k) {
      // Written with `decimals` digits and read back: the rounding a logger's printf does.
      std::ostringstream s;
      s.precision(static_cast<int>(c.decimals));
      s << std::fixed << c.t0 + k / c.rate;
      t.push_back(std::stod(s.str()));
    }
    const inshape::Sampling got = inshape::sampling(t);
    // Uniform when the rounding is below 1 % of the interval (then the least-squares slope, else
    // span / count: 2998 Hz to 10 us, 333 Hz to 0.1 ms round by 3 %).
    const bool fine = 1 / scale < 0.01 / c.rate || std::fmod(scale / c.rate, 1.0) == 0.0;
    EXPECT_EQ(got.uniform, fine) << c.rate;
    EXPECT_NEAR(got.sample_rate_hz / c.rate - 1, 0.0, fine ? 2e-7 : 1e-6) << c.rate << " Hz, " << c.decimals << " decimals";
    if (c.rate == 3200) {  // the median interval, 313 us, was 0.16 % off
      EXPECT_GT(std::abs(1 / (std::ceil(scale / c.rate) / scale) / c.rate - 1), 1e-3);
    }
  }
  std::vector<double> exact;
  for (int k = 0; k < 1000; ++k) exact.push_back(k * 0.25);  // binary-exact stamps
  EXPECT_EQ(inshape::sampling(exact).sample_rate_hz, 4.0);
}

// The same end to end: a 0.21 Hz sway at 3200 Hz with %.6f stamps is identified without the -0.16 % bias.
TEST(Sampling, RoundedStampsDoNotBiasTheFrequency) {
  std::vector<double> t, x;
  for (int k = 0; k < 3200 * 40; ++k) {
    std::ostringstream s;
    s.precision(6);
    s << std::fixed << k / 3200.0;
    t.push_back(std::stod(s.str()));
    const double tt = k / 3200.0;
    x.push_back(0.05 * std::exp(-0.01 * 2 * std::numbers::pi * 0.21 * tt) * std::cos(2 * std::numbers::pi * 0.21 * tt));
  }
  const inshape::Identification id = inshape::identify_free_decay(t, x);
  ASSERT_EQ(id.modes.size(), 1u);
  EXPECT_NEAR(id.sample_rate_hz, 3200.0, 3200.0 * 1e-6);
  EXPECT_NEAR(id.modes[0].frequency_hz / 0.21 - 1, 0.0, 1e-4);  // the median's bias was -1.6e-3
}
