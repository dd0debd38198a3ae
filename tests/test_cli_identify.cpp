// `inshape identify` / `inshape recommend` end to end on files written here with known truth.
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_run.hpp"
#include "identify_signals.hpp"

namespace {

using inshape_test::CliRun;
using inshape_test::run_cli;

// The first line identify prints for r6.csv with two axes (400 rows at 20 Hz).
std::string fmt_rows(int samples) {
  return "identify: free-decay, 400 rows at 20 Hz (" + std::to_string(samples) + " samples fitted, summed over 2 axes)\n";
}

std::string temp(const std::string& name) { return testing::TempDir() + "inshape_id_" + std::to_string(getpid()) + "_" + name; }

std::string write_decay(const std::string& name, double f, double zeta, unsigned seed) {
  const auto t = inshape_test::uniform_times(20.0, 60.0);
  const auto x = inshape_test::free_decay(t, {{f, zeta, 2.0, 0.4}}, 0.1, 0.002, 0.02, seed);
  const std::string path = temp(name);
  std::ofstream out(path);
  out << "t,angle\n";
  for (std::size_t i = 0; i < t.size(); ++i) out << t[i] << "," << x[i] << "\n";
  return path;
}

std::string write_klipper(const std::string& name, double fn, double zeta) {
  const double fs = 3200;
  const auto a = inshape_test::klipper_sweep(fs, 5, 133, 2.0, fn, zeta, 75.0, 100.0, 4);
  const std::string path = temp(name);
  std::ofstream out(path);
  out << "#time,accel_x,accel_y,accel_z\n";
  out.precision(10);
  for (std::size_t i = 0; i < a.size(); ++i) out << 500.0 + static_cast<double>(i) / fs << "," << a[i] << "," << 0.1 * a[i] << ",9806.65\n";
  return path;
}

TEST(CliIdentify, FreeDecayJsonSchema) {
  const std::string file = write_decay("decay.csv", 0.3, 0.015, 1);
  const CliRun r = run_cli("identify --input " + file + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["method"], "free-decay");
  ASSERT_EQ(j["modes"].size(), 1u);
  const auto& m = j["modes"][0];
  EXPECT_NEAR(m["frequency_hz"].get<double>(), 0.3, 0.0015);
  EXPECT_NEAR(m["damping"].get<double>(), 0.015, 0.003);
  EXPECT_EQ(m["frequency_hz_ci"].size(), 2u);
  EXPECT_EQ(m["damping_ci"].size(), 2u);
  EXPECT_EQ(m["axis"], "angle");
  EXPECT_TRUE(m.contains("amplitude"));
  EXPECT_GT(j["samples"].get<int>(), 1000);
  EXPECT_NEAR(j["sample_rate_hz"].get<double>(), 20.0, 1e-9);
  EXPECT_TRUE(j["warnings"].is_array());
  EXPECT_TRUE(r.err.empty());
}

TEST(CliIdentify, KlipperSweepTextAndPlot) {
  const std::string file = write_klipper("raw_data_x.csv", 52.0, 0.07);
  const std::string png = temp("sweep.png");
  const CliRun r = run_cli("identify --input " + file + " --axis x --plot " + png);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("identify: spectrum"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("accel_x"), std::string::npos);
  EXPECT_EQ(r.out.find("accel_y"), std::string::npos);  // --axis x
  EXPECT_NE(r.out.find("Hann window of 2048 samples"), std::string::npos);
  std::ifstream in(png, std::ios::binary);
  char sig[8] = {};
  in.read(sig, 8);
  EXPECT_EQ(std::string(sig + 1, 3), "PNG");
  const CliRun j = run_cli("identify --input " + file + " --axis x --json");
  const auto m = nlohmann::json::parse(j.out)["modes"][0];
  EXPECT_NEAR(m["frequency_hz"].get<double>(), 52.0, 0.02 * 52.0);
  EXPECT_NEAR(m["damping"].get<double>(), 0.07, 0.35 * 0.07);
}

TEST(CliIdentify, CableLengthBesideTheData) {
  const CliRun alone = run_cli("identify --cable-length 5");
  ASSERT_EQ(alone.exit_code, 0) << alone.err;
  EXPECT_NE(alone.out.find("pendulum estimate (L = 5 m): 0.222893 Hz"), std::string::npos) << alone.out;
  const std::string file = write_decay("crane.csv", 0.2229, 0.01, 2);
  const CliRun both = run_cli("identify --input " + file + " --cable-length 5");
  ASSERT_EQ(both.exit_code, 0) << both.err;
  EXPECT_NE(both.out.find("measured 0.22"), std::string::npos) << both.out;
}

TEST(CliIdentify, BadInputNamesTheLine) {
  const std::string path = temp("bad.csv");
  {
    std::ofstream out(path);
    out << "t,x\n";
    for (int i = 0; i < 30; ++i) out << i * 0.1 << "," << std::exp(-0.02 * i) * std::sin(i) << "\n";
    out << "2.9,1\n";  // repeated timestamp on line 32
    for (int i = 31; i < 60; ++i) out << i * 0.1 << "," << std::exp(-0.02 * i) * std::sin(i) << "\n";
  }
  const CliRun r = run_cli("identify --input " + path);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(r.out.empty());
  EXPECT_NE(r.err.find("line 32"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("repeated timestamp"), std::string::npos) << r.err;
  const CliRun skip = run_cli("identify --input " + path + " --skip-bad-rows --method free-decay");
  EXPECT_EQ(skip.exit_code, 0) << skip.err;
  EXPECT_NE(skip.out.find("1 bad rows skipped"), std::string::npos) << skip.out;
  EXPECT_EQ(run_cli("identify --input " + path + " --axis y").exit_code, 2);
  EXPECT_EQ(run_cli("identify --input /nonexistent.csv").exit_code, 2);
  EXPECT_EQ(run_cli("identify").exit_code, 2);
  EXPECT_EQ(run_cli("identify --cable-length 5 --band 3:1 --input " + path).exit_code, 2);
}

// Findings 33 and 36: a header naming a column twice is refused naming both columns (it mixed the
// two modes into one that does not exist); the text counts rows, not the samples summed over the
// axes; a bad row's message names the CLI's --skip-bad-rows (the library's names no option).
TEST(CliIdentify, RepeatedColumnRowsAndTheSkipHint) {
  const std::string path = temp("r6.csv");
  const auto write = [&](const char* header) {
    std::ofstream out(path);
    out << header << "\n";
    out.precision(12);
    for (int i = 0; i < 400; ++i) {
      const double t = i * 0.05;
      out << t << "," << 0.05 * std::exp(-0.01 * t) * std::cos(2 * std::numbers::pi * 0.21 * t) << ","
          << 0.03 * std::exp(-0.05 * t) * std::cos(2 * std::numbers::pi * 0.5 * t) << "\n";
    }
  };
  write("time,x,x");
  CliRun r = run_cli("identify --input " + path + " --axis all");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(r.out.empty()) << r.out;
  EXPECT_NE(r.err.find("r6.csv: line 1: column 'x' appears twice (columns 2 and 3)"), std::string::npos) << r.err;
  write("time,x,y");
  r = run_cli("identify --input " + path + " --axis all --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["modes"].size(), 2u);
  EXPECT_NEAR(j["modes"][0]["frequency_hz"].get<double>(), 0.21, 1e-3);
  EXPECT_NEAR(j["modes"][1]["frequency_hz"].get<double>(), 0.5, 1e-3);
  EXPECT_EQ(j["rows"].get<int>(), 400);
  EXPECT_GT(j["samples"].get<int>(), 400);  // fitted, summed over the two axes
  r = run_cli("identify --input " + path + " --axis all");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out.rfind(fmt_rows(j["samples"].get<int>()), 0), 0u) << r.out;
  {
    std::ofstream out(path);
    out << "t,angle\n0,0.1\n0.02,nan\n0.04,0.08\n";
  }
  r = run_cli("identify --input " + path);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("line 3: column 'angle' is not finite ('nan') (--skip-bad-rows drops such rows)"), std::string::npos)
      << r.err;
}

// Time stamps coarser than their spacing allows (a us epoch read as seconds plus a ms offset
// here): an error naming the input and the allowed range; the same log from t = 0 is identified.
TEST(CliIdentify, TimesTooLargeForTheirSpacing) {
  const std::string path = temp("coarse.csv");
  const auto write = [&](double offset) {
    std::ofstream out(path);
    out << "t,x\n";
    out.precision(17);
    for (int i = 0; i < 1200; ++i) {
      const double t = i * 0.05;
      out << offset + t << "," << std::exp(-0.01 * 2 * std::numbers::pi * 0.3 * t) * std::cos(2 * std::numbers::pi * 0.3 * t) << "\n";
    }
  };
  write(1.765e15);  // doubles there are 0.25 s apart: 5 x the 0.05 s spacing, times repeat
  CliRun r = run_cli("identify --input " + path);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("line 3: time 1765000000000000 does not increase"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("doubles near 1765000000000000 are 0.25 s apart, too coarse"), std::string::npos) << r.err;
  write(1.76e13);  // 2^-8 s apart: the times increase, but are quantized to 8 % of the spacing
  r = run_cli("identify --input " + path);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(r.out.empty());
  EXPECT_NE(r.err.find("coarse.csv: times near 17600000000059.95 are too large for their 0.05 s spacing"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("doubles there are 0.00391 s apart"), std::string::npos) << r.err;
  // 1e-3 x 0.05 s = 5e-5 s > 2^-15 s: |t| < 2^38 s.
  EXPECT_NE(r.err.find("allowed |t| < 2.74878e+11 s"), std::string::npos) << r.err;
  write(1.765e9);  // an epoch in seconds: fine
  r = run_cli("identify --input " + path + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NEAR(nlohmann::json::parse(r.out)["modes"][0]["frequency_hz"].get<double>(), 0.3, 0.003);
}

TEST(CliRecommend, FromAFrequencyTableAndLine) {
  const CliRun r = run_cli("recommend --frequency 0.3 --uncertainty 0.1");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("Recommended: "), std::string::npos);
  for (const char* c : {"zv ", "mzv", "ei2", "zv-zo", "si-zo:insensitivity=0.2"}) EXPECT_NE(r.out.find(c), std::string::npos) << c;
}

TEST(CliRecommend, ZeroOvertravelFromData) {
  const std::string file = write_decay("crane2.csv", 0.2229, 0.01, 3);
  const std::string png = temp("rec.png");
  const CliRun r = run_cli("recommend --input " + file + " --uncertainty 0.08 --max-overtravel 0 --json --plot " + png);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  const std::string best = j["recommended"];
  for (const auto& c : j["candidates"])
    if (c["spec"] == best) {
      EXPECT_NEAR(c["normalized_overtravel"].get<double>(), 0.0, 1e-6);
      EXPECT_LE(c["worst_vibration"].get<double>(), 0.05 * 1.001);
    }
  EXPECT_NEAR(j["band_hz"][0].get<double>(), 0.2229 * 0.92, 0.001);
  EXPECT_TRUE(j.contains("identification"));
}

TEST(CliRecommend, Errors) {
  EXPECT_EQ(run_cli("recommend").exit_code, 2);
  EXPECT_EQ(run_cli("recommend --frequency 1 --cable-length 5").exit_code, 2);
  EXPECT_EQ(run_cli("recommend --frequency 1 --vtol 2").exit_code, 2);
  const CliRun bogus = run_cli("recommend --frequency 1 --candidates zv,bogus");
  EXPECT_EQ(bogus.exit_code, 2);
  EXPECT_NE(bogus.err.find("--candidates: 'bogus'"), std::string::npos) << bogus.err;
  const CliRun none = run_cli("recommend --frequency 1 --uncertainty 0.3 --candidates zv,mzv");
  EXPECT_EQ(none.exit_code, 1);
  EXPECT_TRUE(none.out.empty());
  EXPECT_NE(none.err.find("no candidate keeps V <= 5 %"), std::string::npos) << none.err;
}

}  // namespace

// Finding E21: identify --input - reads standard input (as analyze --input - and shape --input -).
TEST(CliIdentify, InputDashIsStdin) {
  const std::string file = write_decay("stdin.csv", 0.3, 0.015, 3);
  const CliRun from_file = run_cli("identify --input " + file + " --json");
  const CliRun from_stdin = run_cli("identify --input - --json < " + file);
  ASSERT_EQ(from_stdin.exit_code, 0) << from_stdin.err;
  const auto a = nlohmann::json::parse(from_file.out), b = nlohmann::json::parse(from_stdin.out);
  EXPECT_EQ(a["modes"], b["modes"]);
  EXPECT_NEAR(b["modes"][0]["frequency_hz"].get<double>(), 0.3, 0.0015);
  const CliRun twice = run_cli("identify --input - --input - < " + file);
  EXPECT_EQ(twice.exit_code, 2);
  EXPECT_NE(twice.err.find("'-' (stdin) given twice"), std::string::npos) << twice.err;
  const CliRun bad = run_cli("identify --input - < /dev/null");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("stdin"), std::string::npos) << bad.err;
  std::remove(file.c_str());
}
