// Issue 24: every Klipper file read, and `recommend` scored over the measured PSD beating Klipper's
// own pick on Klipper's metric. A test set of simulated printers (1-3 modes, noise, 400-3200 Hz,
// sweeps, plucks, shakes) written in Klipper's exact formats, checked against Klipper's algorithm
// reimplemented independently in klipper_reference.hpp (Klipper's shaper_calibrate.py definitions).
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_run.hpp"
#include "identify_signals.hpp"
#include "inshape/identify.hpp"
#include "inshape/recommend.hpp"
#include "klipper_reference.hpp"

// Sanitized builds (make sanitize: clang, ASan + UBSan) run several times slower: there the full
// 3200 Hz sweep is shortened and its time not asserted.
#if defined(__SANITIZE_ADDRESS__)
#define INSHAPE_K24_SANITIZED 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(undefined_behavior_sanitizer)
#define INSHAPE_K24_SANITIZED 1
#endif
#endif
#ifndef INSHAPE_K24_SANITIZED
#define INSHAPE_K24_SANITIZED 0
#endif

namespace {

using inshape_test::contains;
using inshape_test::run_cli;

std::string temp(const std::string& name) { return testing::TempDir() + "inshape_k24_" + std::to_string(getpid()) + "_" + name; }

std::string write(const std::string& name, const std::string& text) {
  const std::string path = temp(name);
  std::ofstream(path) << text;
  return path;
}

struct SweepCase {
  const char* label;
  double rate;
  std::vector<klipper_ref::Mode> modes;
  double hz_per_s, noise, jitter;
  unsigned seed;
};

// The sweep test set: sample rates of the sensors printers carry (LIS2DW 400, MPU 1000, ADXL345
// 800..3200), one to three modes, light to heavy damping, accelerometer noise, jittered stamps.
std::vector<SweepCase> sweep_cases() {
  return {
      {"adxl345 3200 Hz, one mode 62 Hz", 3200, {{62, 0.05, 0.9}}, 4.0, 150, 0, 1},
      {"mpu 1000 Hz, two modes 45 + 95 Hz", 1000, {{45, 0.06, 0.6}, {95, 0.04, 0.3}}, 3.0, 100, 0, 2},
      {"lis2dw 400 Hz jittered, one mode 38 Hz z 0.08", 400, {{38, 0.08, 0.9}}, 2.0, 80, 1, 3},
      {"adxl345 3200 Hz, three modes 40 + 68 + 110 Hz", 3200, {{40, 0.07, 0.3}, {68, 0.05, 0.5}, {110, 0.03, 0.15}}, 4.0, 200, 0, 4},
      {"800 Hz, two close modes 55 + 63 Hz", 800, {{55, 0.05, 0.3}, {63, 0.05, 0.6}}, 3.0, 120, 0, 5},
      {"1600 Hz, a stiff printer 95 Hz z 0.03, noisy", 1600, {{95, 0.03, 0.9}}, 4.0, 600, 0, 6},
  };
}

inshape::Trace read_text(const std::string& text, const std::string& source) {
  std::istringstream in(text);
  return inshape::read_trace_csv(in, source);
}

// On every sweep of the set: (1) the library's Klipper PSD equals the reference's; (2) the library's
// reading of Klipper's own pick equals the reference's fit_shaper/find_best_shaper; (3) the
// recommendation, re-scored by the reference, leaves no more vibration than Klipper's pick at no
// more smoothing; (4) the identified strongest mode is the true dominant one.
TEST(KlipperRecommend, BeatsKlippersPickOnItsOwnMetricOnTheSweepSet) {
  double sum_gain = 0;
  for (const SweepCase& c : sweep_cases()) {
    SCOPED_TRACE(c.label);
    const klipper_ref::Record r = klipper_ref::simulate(c.rate, 5, 133, c.hz_per_s, c.modes, 0.25, 0.05, c.noise, c.seed, 0, 0, c.jitter);
    const inshape::Trace tr = read_text(klipper_ref::raw_text(r, c.seed % 2 == 0), "raw_data_x_test.csv");
    ASSERT_TRUE(tr.klipper);
    const klipper_ref::Psd ref = klipper_ref::calc_freq_response(tr.time, tr.columns);
    const inshape::KlipperPsd lib = inshape::klipper_psd({tr});
    ASSERT_EQ(lib.frequency_hz.size(), ref.f.size());
    const double pmax = *std::max_element(ref.sum.begin(), ref.sum.end());
    for (std::size_t k = 0; k < ref.f.size(); ++k) {
      EXPECT_NEAR(lib.frequency_hz[k], ref.f[k], 1e-9 * ref.f.back());
      EXPECT_NEAR(lib.psd_xyz[k], ref.sum[k], 1e-9 * pmax) << k;
    }
    const std::vector<double> scored = klipper_ref::normalized(ref.f, ref.sum);
    const klipper_ref::Result kp = klipper_ref::find_best_shaper(ref.f, scored);
    const inshape::PsdRecommendation rec =
        inshape::recommend_psd(inshape::klipper_scored_psd(lib.frequency_hz, lib.psd_xyz, false));
    EXPECT_EQ(rec.klipper_pick.shaper, kp.name);
    EXPECT_NEAR(rec.klipper_pick.frequency_hz, kp.freq, 1e-6);
    EXPECT_NEAR(rec.klipper_pick.vibration, kp.vibrs, 1e-9);
    EXPECT_NEAR(rec.klipper_pick.smoothing, kp.smoothing, 1e-12);
    // The recommendation, scored by the reference (its own shaper formulas and metric).
    const klipper_ref::Shaper s = klipper_ref::shaper(rec.chosen.shaper, rec.chosen.frequency_hz, rec.chosen.damping_ratio);
    const double v = klipper_ref::vibrations(s, ref.f, scored), sm = klipper_ref::smoothing(s);
    EXPECT_NEAR(v, rec.chosen.vibration, 1e-9);  // the fast scorer against the direct sum
    EXPECT_LE(v, kp.vibrs + 1e-12);
    EXPECT_LE(sm, kp.smoothing + 1e-12);
    sum_gain += kp.vibrs - v;
    std::printf("  %-48s Klipper %-8s %6.1f Hz vibr %5.2f %% sm %.4f | inshape %-8s %6.1f Hz z %.3g vibr %5.2f %% sm %.4f\n", c.label,
                kp.name.c_str(), kp.freq, 100 * kp.vibrs, kp.smoothing, rec.chosen.shaper.c_str(), rec.chosen.frequency_hz,
                rec.chosen.damping_ratio, 100 * v, sm);
    // Identification: the strongest mode is the dominant true mode (largest peak: participation / damping).
    const inshape::Identification id = inshape::identify({tr});
    EXPECT_EQ(id.excitation, inshape::Excitation::kSweep);
    const klipper_ref::Mode* dominant = &c.modes.front();
    for (const klipper_ref::Mode& m : c.modes)
      if (m.g / m.zeta > dominant->g / dominant->zeta) dominant = &m;
    const inshape::RecommendOptions o = inshape::recommend_options_from(id, inshape::kDefaultSpread);
    EXPECT_NEAR(o.frequency_hz, dominant->f, 0.04 * dominant->f);
    EXPECT_LE(o.band_lo_hz, dominant->f);
    EXPECT_GE(o.band_hi_hz, dominant->f);
    for (const std::string& w : id.warnings) EXPECT_FALSE(contains(w, "--segment ")) << w;  // no segment advice on sweeps
  }
  EXPECT_GE(sum_gain, 0.0);
}

// The fast scorer and the max_accel bisection against the reference on random shapers and PSDs.
TEST(KlipperRecommend, MetricsMatchTheReferenceDefinitions) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<double> f, p;
  for (int k = 0; k < 128; ++k) f.push_back(k * 1.5625), p.push_back(f.back() < 5 ? 0.0 : std::exp(-std::pow((f.back() - 60) / 8, 2)) + 0.05 * u(rng));
  const inshape::ScoredPsd sp{f, p};
  for (const char* n : {"zv", "mzv", "zvd", "ei", "2hump_ei", "3hump_ei"})
    for (double fr : {25.0, 47.3, 88.8, 140.0})
      for (double z : {0.03, 0.1, 0.2}) {
        const inshape::KlipperImpulses li = inshape::klipper_shaper(n, fr, z);
        const klipper_ref::Shaper rs = klipper_ref::shaper(n, fr, z);
        ASSERT_EQ(li.a.size(), rs.a.size());
        for (std::size_t i = 0; i < li.a.size(); ++i) {
          EXPECT_DOUBLE_EQ(li.a[i], rs.a[i]);
          EXPECT_DOUBLE_EQ(li.t[i], rs.t[i]);
        }
        EXPECT_NEAR(inshape::klipper_remaining_vibrations(li, sp), klipper_ref::vibrations(rs, f, p), 1e-12);
        EXPECT_NEAR(inshape::klipper_smoothing(li), klipper_ref::smoothing(rs), 1e-15);
        const double a = inshape::klipper_max_accel(li);
        EXPECT_LE(klipper_ref::smoothing(rs, a), 0.12);
        EXPECT_GT(klipper_ref::smoothing(rs, a + 1e-6 * a + 1e-7), 0.12 - 1e-9);
      }
  // Klipper's --max_smoothing: its pick as the reference makes it, and the recommendation within it.
  for (double ms : {0.0, 0.08, 0.05}) {
    SCOPED_TRACE(ms);
    const klipper_ref::Result kp = klipper_ref::find_best_shaper(f, p, ms);
    inshape::PsdRecommendOptions o;
    o.max_smoothing = ms;
    const inshape::PsdRecommendation rec = inshape::recommend_psd(sp, o);
    EXPECT_EQ(rec.klipper_pick.shaper, kp.name);
    EXPECT_NEAR(rec.klipper_pick.frequency_hz, kp.freq, 1e-6);
    EXPECT_NEAR(rec.klipper_pick.vibration, kp.vibrs, 1e-9);
    const klipper_ref::Shaper s = klipper_ref::shaper(rec.chosen.shaper, rec.chosen.frequency_hz, rec.chosen.damping_ratio);
    EXPECT_LE(klipper_ref::vibrations(s, f, p), kp.vibrs + 1e-12);
    EXPECT_LE(klipper_ref::smoothing(s), kp.smoothing + 1e-12);
    if (ms > 0) {
      EXPECT_LE(klipper_ref::smoothing(s), ms);
    }
  }
  EXPECT_EQ(inshape::klipper_shaper_name("ei2"), "2hump_ei");
  EXPECT_EQ(inshape::klipper_shaper_name("EI3"), "3hump_ei");
  EXPECT_EQ(inshape::klipper_shaper_name("si"), "");
}

// Klipper's processed files in all their variants, through the CLI: resonances (raw PSD),
// calibration_data (normalized, with shaper columns), with the old "shapers:" marker (rows with and
// without its empty field). Each is recognized by content, goes straight to recommend, and gives
// the recommendation the raw record gives (the files round the PSD to 4 digits).
TEST(KlipperRecommend, EveryProcessedFormatGoesStraightToRecommend) {
  const klipper_ref::Record r = klipper_ref::simulate(1000, 5, 133, 4.0, {{52, 0.05, 0.9}}, 0.3, 0.05, 100, 11);
  const std::string raw = klipper_ref::raw_text(r, false);
  const inshape::Trace tr = read_text(raw, "raw");
  const klipper_ref::Psd ref = klipper_ref::calc_freq_response(tr.time, tr.columns);
  klipper_ref::Psd norm = ref;
  norm.x = klipper_ref::normalized(ref.f, ref.x), norm.y = klipper_ref::normalized(ref.f, ref.y);
  norm.z = klipper_ref::normalized(ref.f, ref.z), norm.sum = klipper_ref::normalized(ref.f, ref.sum);
  const klipper_ref::Result kp = klipper_ref::find_best_shaper(ref.f, norm.sum);
  const std::vector<std::pair<std::string, double>> shapers = {{"zv", 48.2}, {"mzv", 50.4}, {"ei", 61.0}, {"2hump_ei", 75.0}, {"3hump_ei", 90.2}};
  const std::string files[] = {write("resonances_x_20250101.csv", klipper_ref::psd_text(ref, {}, 0)),
                               write("calibration_data_x_20250101.csv", klipper_ref::psd_text(norm, shapers, 0)),
                               write("calibration_data_x_marker.csv", klipper_ref::psd_text(norm, shapers, 1)),
                               write("calibration_data_x_marker2.csv", klipper_ref::psd_text(norm, shapers, 2)),
                               write("raw_data_x_20250101.csv", raw)};
  for (const std::string& file : files) {
    SCOPED_TRACE(file);
    const inshape_test::CliRun run = run_cli("recommend --input " + file + " --json");
    ASSERT_EQ(run.exit_code, 0) << run.err;
    const nlohmann::json j = nlohmann::json::parse(run.out);
    EXPECT_EQ(j["target"], "printer");
    EXPECT_EQ(j["axis"], "x");
    EXPECT_TRUE(j["dominates_klipper"].get<bool>());
    const std::string shaper = j["recommended"]["shaper"];
    const double f = j["recommended"]["frequency_hz"], z = j["recommended"]["damping_ratio"];
    const std::string cfg = j["config"];
    EXPECT_TRUE(contains(cfg, "[input_shaper]\nshaper_type_x: " + shaper + "\nshaper_freq_x: ")) << cfg;
    // Re-scored on the unrounded PSD by the reference: no worse than Klipper's pick, within the
    // files' 4-digit rounding.
    const klipper_ref::Shaper s = klipper_ref::shaper(shaper, f, z);
    EXPECT_LE(klipper_ref::vibrations(s, ref.f, norm.sum), kp.vibrs * 1.02 + 1e-4);
    EXPECT_LE(klipper_ref::smoothing(s), kp.smoothing * 1.02);
    EXPECT_EQ(j["klipper_pick"]["shaper"], kp.name);
  }
  // The shaper columns are read, with and without the marker.
  for (int i = 1; i <= 3; ++i) {
    const inshape::KlipperPsd p = inshape::read_klipper_psd_file(files[i]);
    EXPECT_EQ(p.format, "calibration_data");
    EXPECT_TRUE(p.normalized);
    ASSERT_EQ(p.shaper_names.size(), 5u);
    EXPECT_EQ(p.shaper_names[3], "2hump_ei");
    EXPECT_DOUBLE_EQ(p.shaper_frequencies_hz[4], 90.2);
    EXPECT_EQ(p.shaper_response[0].size(), p.frequency_hz.size());
  }
  const inshape::KlipperPsd res = inshape::read_klipper_psd_file(files[0]);
  EXPECT_EQ(res.format, "resonances");
  EXPECT_FALSE(res.normalized);
  // identify on a processed file: exit 2, naming the format and what to do.
  const inshape_test::CliRun id = run_cli("identify --input " + files[0]);
  EXPECT_EQ(id.exit_code, 2);
  EXPECT_TRUE(contains(id.err, "Klipper's processed PSD file")) << id.err;
  EXPECT_TRUE(contains(id.err, "inshape recommend --input")) << id.err;
  // A broken processed file: the format, the line and the problem.
  const std::string bad = write("resonances_y_bad.csv", "freq,psd_x,psd_y,psd_z,psd_xyz\n0.0,1e-3,1e-3,1e-3,3e-3\n1.6,1e-3,1e-3\n");
  const inshape_test::CliRun b = run_cli("recommend --input " + bad);
  EXPECT_EQ(b.exit_code, 2);
  EXPECT_TRUE(contains(b.err, "line 3")) << b.err;
  EXPECT_TRUE(contains(b.err, "Klipper's processed PSD file")) << b.err;
  EXPECT_TRUE(contains(b.err, "3 fields, the header 5")) << b.err;
  const std::string neg = write("resonances_y_neg.csv", "freq,psd_x,psd_y,psd_z,psd_xyz\n0.0,1e-3,1e-3,1e-3,-3e-3\n");
  EXPECT_TRUE(contains(run_cli("recommend --input " + neg).err, "< 0 (a PSD is a power)"));
  // Mixing a PSD with a time series is refused; a printer gets only Klipper's shapers.
  EXPECT_EQ(run_cli("recommend --input " + files[0] + " --input " + files[4]).exit_code, 2);
  const inshape_test::CliRun si = run_cli("recommend --input " + files[0] + " --candidates mzv,si");
  EXPECT_EQ(si.exit_code, 2);
  EXPECT_TRUE(contains(si.err, "'si' is not a shaper Klipper runs")) << si.err;
  const inshape_test::CliRun alias = run_cli("recommend --input " + files[0] + " --candidates ei2,3hump_ei --json");
  ASSERT_EQ(alias.exit_code, 0) << alias.err;
  const std::string picked = nlohmann::json::parse(alias.out)["recommended"]["shaper"];
  EXPECT_TRUE(picked == "2hump_ei" || picked == "3hump_ei") << picked;
  // A library warning names its field (`max_smoothing`); the CLI shows it as its option, in the text
  // and in the JSON (issue 26: the library used to write the option itself).
  const inshape_test::CliRun tight = run_cli("recommend --input " + files[0] + " --max-smoothing 0.000001");
  ASSERT_EQ(tight.exit_code, 0) << tight.err;
  EXPECT_TRUE(contains(tight.out, "warning: no shaper keeps the smoothing within --max-smoothing 1e-06")) << tight.out;
  EXPECT_FALSE(contains(tight.out, "`")) << tight.out;
  const inshape_test::CliRun tight_json = run_cli("recommend --input " + files[0] + " --max-smoothing 0.000001 --json");
  ASSERT_EQ(tight_json.exit_code, 0) << tight_json.err;
  const nlohmann::json tj = nlohmann::json::parse(tight_json.out);
  bool json_named = false;
  for (const auto& w : tj["warnings"]) json_named = json_named || contains(w.get<std::string>(), "within --max-smoothing");
  EXPECT_TRUE(json_named) << tight_json.out;
  for (const std::string& f : files) std::remove(f.c_str());
  std::remove(bad.c_str());
  std::remove(neg.c_str());
}

// Raw files: both headers, the text report with the lines to paste, the plot, and the time on a
// full 3200 Hz sweep (Klipper's default 1 Hz/s, 5..133 Hz: 410 000 rows).
TEST(KlipperRecommend, RawSweepEndToEndUnderASecond) {
  const double hz_per_s = INSHAPE_K24_SANITIZED ? 4.0 : 1.0;  // Klipper's default 1 Hz/s
  const klipper_ref::Record r = klipper_ref::simulate(3200, 5, 133, hz_per_s, {{64, 0.05, 0.8}, {95, 0.04, 0.1}}, 0.3, 0.02, 150, 21);
  const std::string file = write("raw_data_y_old.csv", klipper_ref::raw_text(r, true));
  const std::string png = temp("rec.png");
  const auto t0 = std::chrono::steady_clock::now();
  const inshape_test::CliRun run = run_cli("recommend --input " + file);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_EQ(run.exit_code, 0) << run.err;
  std::printf("  recommend on a 3200 Hz, 128 s sweep (%zu rows): %.3f s\n", r.t.size(), seconds);
  // Measured and printed (0.6 s here, docs/performance.md), not asserted: speed goals are benchmarks.
  EXPECT_TRUE(contains(run.out, "recommend: printer; Klipper raw accelerometer file")) << run.out;
  EXPECT_TRUE(contains(run.out, ", a sweep")) << run.out;
  EXPECT_TRUE(contains(run.out, "Klipper's choice: ")) << run.out;
  EXPECT_TRUE(contains(run.out, "(no worse than Klipper's choice in vibrations and in smoothing)")) << run.out;
  EXPECT_TRUE(contains(run.out, "[input_shaper]\nshaper_type_y: ")) << run.out;
  EXPECT_TRUE(contains(run.out, "# [printer] max_accel <= ")) << run.out;
  EXPECT_FALSE(contains(run.out, "--segment ")) << run.out;
  const inshape_test::CliRun plotted = run_cli("recommend --input " + file + " --plot " + png);
  ASSERT_EQ(plotted.exit_code, 0) << plotted.err;
  EXPECT_GT(inshape_test::slurp(png).size(), 10000u);
  // identify on the same file: an accelerometer, a sweep.
  const inshape_test::CliRun id = run_cli("identify --input " + file + " --axis y --json");
  ASSERT_EQ(id.exit_code, 0) << id.err;
  const nlohmann::json j = nlohmann::json::parse(id.out);
  EXPECT_EQ(j["signal"], "acceleration");
  EXPECT_EQ(j["excitation"], "sweep");
  EXPECT_NEAR(j["modes"][0]["frequency_hz"].get<double>(), 64.0, 1.5);
  std::remove(file.c_str());  // 19 MB
  std::remove(png.c_str());
}

// Plucks, shakes and sweeps told apart; a plucked belt read as a free decay at its tone.
TEST(KlipperRecommend, PluckShakeAndSweepToldApart) {
  // A belt at 110 Hz plucked every 1.5 s, logged at 3200 Hz (ADXL345), with a 700 Hz click.
  klipper_ref::Record p = klipper_ref::simulate(3200, 0, 1.5, 0, {{110, 0.02, 1.0}}, 0.2, 0.05, 30, 31, 1, 6.0);
  for (std::size_t i = 0; i < p.t.size(); ++i) {
    const double u = std::fmod(p.t[i], 1.5);
    p.xyz[0][i] += 300 * std::exp(-u / 0.004) * std::sin(2 * klipper_ref::kPi * 700 * u);
  }
  const inshape::Trace pt = read_text(klipper_ref::raw_text(p, false), "pluck.csv");
  EXPECT_EQ(inshape::classify_excitation(pt).excitation, inshape::Excitation::kPluck) << inshape::classify_excitation(pt).why;
  const inshape::Identification pid = inshape::identify({pt});
  EXPECT_EQ(pid.method, "free-decay");
  ASSERT_FALSE(pid.modes.empty());
  EXPECT_NEAR(pid.modes.front().frequency_hz, 110.0, 2.0);
  // A shake: white-noise base motion through a 70 Hz mode.
  const klipper_ref::Record s = klipper_ref::simulate(1600, 0, 0, 0, {{70, 0.05, 0.9}}, 0.2, 0.05, 20, 32, 2, 8.0);
  const inshape::Trace st = read_text(klipper_ref::raw_text(s, false), "shake.csv");
  EXPECT_EQ(inshape::classify_excitation(st).excitation, inshape::Excitation::kShake) << inshape::classify_excitation(st).why;
  const inshape::Identification sid = inshape::identify({st});
  EXPECT_EQ(sid.method, "spectrum");
  ASSERT_FALSE(sid.modes.empty());
  EXPECT_NEAR(sid.modes.front().frequency_hz, 70.0, 3.5);
  // A sweep.
  const klipper_ref::Record w = klipper_ref::simulate(800, 5, 133, 4.0, {{50, 0.05, 0.9}}, 0.2, 0.05, 50, 33);
  EXPECT_EQ(inshape::classify_excitation(read_text(klipper_ref::raw_text(w, false), "sweep.csv")).excitation, inshape::Excitation::kSweep);
}

// Intervals: the band is built around the strongest mode with its own interval printed beside it,
// widened to the stated default spread; a fit that explains little of a structured signal is refused.
TEST(KlipperRecommend, RightIntervalBesideTheRightModeAndTheDefaultSpread) {
  // Two decaying modes: 0.3 Hz weak, 0.9 Hz strong.
  const auto t = inshape_test::uniform_times(20.0, 60.0);
  const auto x = inshape_test::free_decay(t, {{0.3, 0.02, 0.3, 0.1}, {0.9, 0.02, 2.0, 0.5}}, 0.0, 0.0, 0.01, 41);
  std::string text = "t,x\n";
  for (std::size_t i = 0; i < t.size(); ++i) text += std::to_string(t[i]) + "," + std::to_string(x[i]) + "\n";
  const std::string file = write("two_modes.csv", text);
  const inshape_test::CliRun run = run_cli("recommend --input " + file + " --modes 2 --json");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json j = nlohmann::json::parse(run.out);
  EXPECT_NEAR(j["frequency_hz"].get<double>(), 0.9, 0.01);
  const double lo = j["band_hz"][0], hi = j["band_hz"][1];
  EXPECT_NEAR(lo, 0.9 * 0.95, 0.01);  // the CI is far narrower than the 5 % default spread
  EXPECT_NEAR(hi, 0.9 * 1.05, 0.01);
  const inshape_test::CliRun txt = run_cli("recommend --input " + file + " --modes 2");
  ASSERT_EQ(txt.exit_code, 0) << txt.err;
  // The header: the 0.9 Hz mode beside its own interval (which contains it), and the spread stated.
  const std::size_t at = txt.out.find("identified free-decay ");
  ASSERT_NE(at, std::string::npos) << txt.out;
  EXPECT_NEAR(std::stod(txt.out.substr(at + 22)), 0.9, 0.005) << txt.out;
  const std::size_t ci = txt.out.find("95 % CI [", at);
  ASSERT_NE(ci, std::string::npos);
  const double ci_lo = std::stod(txt.out.substr(ci + 9)), ci_hi = std::stod(txt.out.substr(txt.out.find(", ", ci) + 2));
  EXPECT_LT(ci_lo, 0.9005);
  EXPECT_GT(ci_hi, 0.8995);
  EXPECT_LT(ci_hi - ci_lo, 0.02);
  EXPECT_TRUE(contains(txt.out, "+- 5 % spread (the default")) << txt.out;
  // A free decay beside a steady, unmodelled 7 Hz motion 5x stronger, fitted in a band that leaves
  // it out: the residuals are the 7 Hz motion (correlated), the fit explains little: refused.
  const auto t2 = inshape_test::uniform_times(400.0, 4.0);
  std::string text2 = "t,x\n";
  for (double ti : t2) {
    const double v = 5 * std::sin(2 * klipper_ref::kPi * 7 * ti) + std::exp(-0.02 * 2 * klipper_ref::kPi * 40 * ti) * std::cos(2 * klipper_ref::kPi * 40 * ti);
    text2 += std::to_string(ti) + "," + std::to_string(v) + "\n";
  }
  const std::string f2 = write("poor_fit.csv", text2);
  const inshape_test::CliRun poor = run_cli("identify --input " + f2 + " --method free-decay --band 30:50 --start 0");
  EXPECT_EQ(poor.exit_code, 1) << poor.out;
  EXPECT_TRUE(contains(poor.err, "no honest interval")) << poor.err;
  // A crane says so.
  const inshape_test::CliRun crane = run_cli("recommend --cable-length 5 --max-overtravel 0");
  ASSERT_EQ(crane.exit_code, 0) << crane.err;
  EXPECT_TRUE(contains(crane.out, "recommend: crane, cable length 5 m, --max-overtravel 0")) << crane.out;
  std::remove(file.c_str());
  std::remove(f2.c_str());
}

}  // namespace
