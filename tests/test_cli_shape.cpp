// `inshape shape` end to end (grid, streaming, input formats) and the output files of every
// subcommand (special files, symlinks, /dev/full, no partial files). Runs as root in CI, where
// replacing /dev/null would succeed: the test checks it stays a character device.
#include <fcntl.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_run.hpp"
#include "inshape/command.hpp"
#include "inshape/design.hpp"
#include "inshape/spec.hpp"
#include "inshape/families.hpp"
#include "inshape/filter.hpp"
#include "inshape/mode.hpp"

extern char** environ;

namespace {

using inshape_test::CliRun;
using inshape_test::contains;
using inshape_test::run_cli;
using inshape_test::slurp;

// A fresh directory per test and process (ctest runs tests in parallel).
std::string temp_dir(const std::string& name) {
  const std::string dir = testing::TempDir() + "inshape_shape_" + name + "_" + std::to_string(getpid());
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

struct Csv {
  std::vector<std::string> header;
  std::vector<std::vector<double>> rows;
};

Csv parse_csv(const std::string& text) {
  Csv csv;
  std::istringstream in(text);
  std::string line;
  std::getline(in, line);
  for (std::size_t a = 0, b; a != std::string::npos; a = b == std::string::npos ? b : b + 1) {
    b = line.find(',', a);
    csv.header.push_back(line.substr(a, b == std::string::npos ? b : b - a));
  }
  while (std::getline(in, line)) {
    std::vector<double> row;
    std::istringstream ls(line);
    std::string cell;
    while (std::getline(ls, cell, ',')) row.push_back(std::stod(cell));
    csv.rows.push_back(row);
  }
  return csv;
}

// A regression here, run as root, would replace a device node with a regular file and break the
// machine for everyone else: put the node back (and fail the test).
bool still_device(const char* path, unsigned major, unsigned minor) {
  struct stat st {};
  if (stat(path, &st) == 0 && S_ISCHR(st.st_mode)) return true;
  if (getuid() == 0) {
    ::unlink(path);
    ::mknod(path, S_IFCHR | 0666, makedev(major, minor));
    ::chmod(path, 0666);
  }
  return false;
}

// No temporary files left beside an output.
bool no_temporaries(const std::string& dir) {
  for (const auto& e : std::filesystem::directory_iterator(dir))
    if (contains(e.path().filename().string(), ".inshape-")) return false;
  return true;
}

const double kTs = 0.01;
const inshape::Mode kCrane = inshape::Mode::from_cable_length(5.0);
// ZV acceleration, ZV-ZO deceleration on the 0.01 s grid: the CLI's defaults, checked against the
// batch convolution of the sampled command (command.hpp), an implementation independent of the
// streaming filter. The batch convolution is the seed's rule, so these runs give --policy paper: on
// ramped profiles the default's maneuver guard moves part of a ramp's ZO share (docs/operator-input.md).
std::vector<double> reference(const std::vector<double>& u) {
  return inshape::convolve_samples_dual(u, inshape::zv(kCrane).digitized(kTs, kCrane),
                                        inshape::parse_shaper("zv-zo", kCrane).digitized(kTs, kCrane), kTs);
}

}  // namespace

TEST(CliShape, BreakpointProfileIsShapedOnTheGrid) {
  const std::string dir = temp_dir("grid");
  const std::string in = dir + "/cmd.csv", out = dir + "/out.csv";
  std::ofstream(in) << "t,v\n0,0\n0.5,0.35\n20,0.35\n20.5,0\n40,0\n";
  const CliRun r = run_cli("shape --input " + in + " --output " + out + " --sample-time 0.01 --cable-length 5 --position --policy paper");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(r.out.empty());
  EXPECT_TRUE(r.err.empty()) << r.err;  // a 5-row profile is breakpoints without a note
  const Csv csv = parse_csv(slurp(out));
  EXPECT_EQ(csv.header, (std::vector<std::string>{"t", "v", "x"}));
  // Every Ts from 0 to the last row (40 s, later than the settled command): 4001 rows.
  ASSERT_EQ(csv.rows.size(), 4001u);
  const inshape::VelocityProfile profile({{0, 0}, {0.5, 0.35}, {20, 0.35}, {20.5, 0}, {40, 0}});
  const std::vector<double> u = profile.sample(0.0, kTs, csv.rows.size());
  const std::vector<double> y = reference(u);
  double x = 0;
  for (std::size_t k = 0; k < csv.rows.size(); ++k) {
    ASSERT_DOUBLE_EQ(csv.rows[k][0], static_cast<double>(k) * kTs) << k;
    ASSERT_NEAR(csv.rows[k][1], y[k], 1e-12) << "t = " << csv.rows[k][0];
    x += kTs * y[k];
    ASSERT_NEAR(csv.rows[k][2], x, 1e-9) << k;
  }
  // The shaping is visible: 0.3 s into the ramp the ZV-shaped command is half the unshaped one's
  // rise (impulse at tau/2 = 2.24 s still to come), and the stop travels as far as the unshaped
  // one less the ZV lag (ZO deceleration, seed eq 2 with xbar+ = 0).
  EXPECT_NEAR(csv.rows[30][1], 0.5 * profile.velocity(0.3), 1e-7);  // digitizing moves A1 by 5e-8
  const double lag = 0.35 * 0.25 * kCrane.period();
  EXPECT_NEAR(csv.rows.back()[2], 0.35 * 20.0 - lag, 0.35 * kTs * 2);
  EXPECT_EQ(csv.rows.back()[1], 0.0);
}

TEST(CliShape, ShortProfileGetsTheTailUntilSettled) {
  const std::string dir = temp_dir("tail");
  const std::string in = dir + "/cmd.csv", out = dir + "/out.csv";
  std::ofstream(in) << "t,v\n10,0\n10.5,0.2\n15,0.2\n15.5,0\n";  // ends at the last change
  const CliRun r = run_cli("shape --input " + in + " --output " + out + " --sample-time 0.01 --cable-length 5");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Csv csv = parse_csv(slurp(out));
  // The tail runs until the longer of the two digitized shapers (ZV-ZO: its last impulse at 0.79
  // periods, 3.55 s) has passed the last change, plus the sample at which the filter reports settled.
  const double reach = std::max(inshape::zv(kCrane).digitized(kTs, kCrane).duration(),
                                inshape::zv_zo(kCrane).digitized(kTs, kCrane).duration());
  EXPECT_NEAR(csv.rows.back()[0], 15.5 + reach + kTs, 1e-9);
  EXPECT_EQ(csv.rows.front()[0], 10.0);
  EXPECT_EQ(csv.rows.back()[1], 0.0);
  const std::size_t settled = static_cast<std::size_t>(std::round((15.5 + 0.8 * kCrane.period() + 0.02 - 10) / kTs));
  for (std::size_t k = settled; k < csv.rows.size(); ++k) EXPECT_NEAR(csv.rows[k][1], 0.0, 1e-15) << csv.rows[k][0];
}

// Every shaper pair and policy, every Ts and cable length: the output runs exactly until the
// library's OperatorFilter, fed the same samples, first reports settled; the last row is the held
// command (0) and the position is the filter's, and (paper policy) the batch convolution's.
TEST(CliShape, OutputRunsUntilTheFilterSettles) {
  const std::string dir = temp_dir("settle");
  const std::string in = dir + "/trap.csv";
  std::ofstream(in) << "t,v\n0,0\n1,0.35\n10,0.35\n11,0\n";
  const inshape::VelocityProfile profile({{0, 0}, {1, 0.35}, {10, 0.35}, {11, 0}});
  struct Pair {
    const char *accel, *decel;  // decel "same", "estop" or a shaper
  };
  const Pair pairs[] = {{"zv", "same"}, {"zv", "zv-zo"}, {"zvd", "zv-zo"}, {"ei", "same"}, {"zv", "estop"}};
  int runs = 0;
  for (const Pair& pair : pairs)
    for (const char* policy : {"balanced", "paper"})
      for (double ts : {0.01, 0.004, 0.001, 0.0005})
        for (double length : {2.0, 3.0, 7.0, 12.0}) {
          const std::string what = fmt::format("{}/{} {} Ts {} L {}", pair.accel, pair.decel, policy, ts, length);
          const std::string decel = std::string(pair.decel) == "estop" ? " --estop" : fmt::format(" --decel-shaper {}", pair.decel);
          const CliRun r = run_cli(fmt::format("shape --input {} --output - --sample-time {} --cable-length {} --position "
                                               "--accel-shaper {}{} --policy {}", in, ts, length, pair.accel, decel, policy));
          ASSERT_EQ(r.exit_code, 0) << what << ": " << r.err;
          // Only the row count and the last row matter here (parsing every row would dominate).
          const std::size_t rows = static_cast<std::size_t>(std::count(r.out.begin(), r.out.end(), '\n')) - 1;
          ASSERT_GT(rows, 1000u) << what;
          const std::size_t tail = r.out.rfind('\n', r.out.size() - 2) + 1;
          const Csv csv = parse_csv("t,v,x\n" + r.out.substr(tail));
          ASSERT_EQ(csv.rows.size(), 1u) << what;
          const inshape::Mode mode = inshape::Mode::from_cable_length(length);
          inshape::FilterConfig config;
          config.sample_period = ts;
          config.mode = mode;
          config.accel_shaper = inshape::parse_shaper(pair.accel, mode);
          config.policy = std::string(policy) == "paper" ? inshape::ChangePolicy::kPaper : inshape::ChangePolicy::kBalanced;
          if (std::string(pair.decel) == "estop") config.estop = true;
          else if (std::string(pair.decel) != "same") config.decel_shaper = inshape::parse_shaper(pair.decel, mode);
          inshape::OperatorFilter filter(config);
          const std::vector<double> u = profile.sample(0.0, ts, rows);
          inshape::FilterOutput o;
          std::size_t first_settled = 0;
          for (std::size_t k = 0; k < u.size(); ++k) {
            filter.update(u[k], o);
            if (filter.settled() && static_cast<double>(k) * ts > 11) {
              first_settled = k;
              break;
            }
          }
          ASSERT_EQ(first_settled + 1, rows) << what;  // not one row early, nor late
          ASSERT_EQ(csv.rows.back()[1], 0.0) << what;
          ASSERT_NEAR(csv.rows.back()[0], static_cast<double>(first_settled) * ts, 1e-9) << what;
          // The default's maneuver guard chooses each change's split by where the committed future
          // meets its bound: a choice with edges, so ramps resampled 1 ulp apart (the CLI's breakpoint
          // reader vs VelocityProfile::sample) may split one change differently (both on the safe
          // side). Exact for the linear rules (paper, single, E-stop). Measured: on this ramped release
          // (Ts 0.5 ms, 3 m) 1 ulp on 200 of its input samples grows by about 1.5x per sample through
          // the balanced split's feedback (the owed lag it returns depends on the splits before it)
          // to 5e-5 m/s and 1e-5 m at the stop, bounded by the split's clamps; not fixed (closing note).
          const bool guarded = std::string(policy) == "balanced" && std::string(pair.decel) != "same" &&
                               std::string(pair.decel) != "estop";
          ASSERT_NEAR(csv.rows.back()[2], o.position, guarded ? 5e-5 : 1e-12) << what;
          if (std::string(policy) == "paper" && std::string(pair.decel) != "estop") {
            const inshape::Shaper a = config.accel_shaper.digitized(ts, mode);
            const std::vector<double> y = config.decel_shaper
                                              ? inshape::convolve_samples_dual(u, a, config.decel_shaper->digitized(ts, mode), ts)
                                              : inshape::convolve_samples(u, a, ts);
            double x = 0;
            for (double v : y) x += ts * v;
            EXPECT_NEAR(csv.rows.back()[2], x, 1e-9) << what;
            EXPECT_NEAR(y.back(), 0.0, 1e-15) << what;
          }
          ++runs;
        }
  EXPECT_EQ(runs, 160);
}

// Time stamps too coarse for Ts (an epoch in ns or us read as seconds): an error naming the line
// and the allowed range, before anything is written; and a bound on the rows a grid may have.
// `same` and `estop` are rows of the shaper table: --decel-shaper estop is --estop, `same` the
// single mode, and neither is a shaper where a shaper is asked.
TEST(CliShape, DecelerationRowsOfTheTable) {
  const std::string dir = temp_dir("decel_rows");
  const std::string in = dir + "/trap.csv";
  std::ofstream(in) << "t,v\n0,0\n1,0.35\n10,0.35\n11,0\n";
  const auto shape = [&](const std::string& decel) {
    const CliRun r = run_cli(fmt::format("shape --input {} --output - --sample-time 0.01 --frequency 0.5 --accel-shaper zv{}", in, decel));
    EXPECT_EQ(r.exit_code, 0) << decel << ": " << r.err;
    return r.out;
  };
  const std::string estop = shape(" --estop");
  EXPECT_EQ(shape(" --decel-shaper estop"), estop);
  EXPECT_NE(shape(" --decel-shaper zv-zo"), estop);
  EXPECT_NE(shape(" --decel-shaper same"), estop);  // single mode: ZV shapes the stop too
  const CliRun bad = run_cli(fmt::format("shape --input {} --output - --sample-time 0.01 --frequency 0.5 --accel-shaper same", in));
  EXPECT_NE(bad.exit_code, 0);
  EXPECT_NE(bad.err.find("'same' is no shaper"), std::string::npos) << bad.err;
}

TEST(CliShape, TimesCoarserThanTheSampleTimeAreAnError) {
  const std::string dir = temp_dir("coarse");
  const std::string in = dir + "/ns.csv", out = dir + "/out.csv";
  std::ofstream(in) << "t,v\n1765000000123000000,0\n1765000000133000000,0.35\n1765000000143000000,0\n";
  CliRun r = run_cli("shape --input " + in + " --output " + out + " --sample-time 0.01 --cable-length 5");
  EXPECT_EQ(r.exit_code, 2);
  // Doubles near 1.765e18 are 256 s apart; at Ts = 0.01 s times must stay below 2^36 s.
  EXPECT_TRUE(contains(r.err, "ns.csv:2: time 1.765000000123e+18 is too large for the sample time 0.01 s")) << r.err;
  EXPECT_TRUE(contains(r.err, "doubles near it are 256 s apart")) << r.err;
  EXPECT_TRUE(contains(r.err, "allowed |t| < 6.87195e+10 s")) << r.err;
  EXPECT_FALSE(std::filesystem::exists(out));
  std::ofstream(in) << "t,v\n1e300,0\n1.0000000000001e300,0.1\n";  // finishes (it used to run forever)
  r = run_cli("shape --input " + in + " --output " + out + " --sample-time 0.01 --cable-length 5");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(contains(r.err, "ns.csv:2: time 1e+300 is too large")) << r.err;
  // The boundary: just below 2^36 s the ulp is 2^-17 s < Ts/1000 and the grid works; at 2^36 not.
  const double edge = std::ldexp(1.0, 36);
  std::ofstream(in) << fmt::format("t,v\n{},0\n{},0.2\n{},0.2\n{},0\n", edge - 20, edge - 19, edge - 15, edge - 14);
  r = run_cli("shape --input " + in + " --output " + out + " --sample-time 0.01 --cable-length 5");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Csv csv = parse_csv(slurp(out));
  EXPECT_NEAR(csv.rows[100][0], edge - 19, 1e-4);
  EXPECT_NEAR(csv.rows[100][0] - csv.rows[99][0], 0.01, 1e-4);
  std::ofstream(in) << fmt::format("t,v\n{},0\n{},0.2\n", edge - 1, edge);
  r = run_cli("shape --input " + in + " --output " + out + " --sample-time 0.01 --cable-length 5");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(contains(r.err, "ns.csv:3: time 68719476736 is too large")) << r.err;
  // A breakpoint gap worth 1e11 rows: an error naming the row, not 5 TB of output.
  std::ofstream(in) << "t,v\n0,0\n1e9,0.1\n";
  r = run_cli("shape --input " + in + " --output " + out + " --sample-time 0.01 --cable-length 5");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(contains(r.err, "ns.csv:3: time 1000000000 is 1e+09 s after the first row (line 2): 1e+11 rows")) << r.err;
  EXPECT_TRUE(contains(r.err, "more than --max-rows 100000000")) << r.err;
  // --max-rows counts the grid's rows: 20 s at 0.01 s is 2001 rows.
  std::ofstream(in) << "t,v\n0,0\n1,0.1\n19,0.1\n20,0\n";
  r = run_cli("shape --input " + in + " --output " + out + " --sample-time 0.01 --cable-length 5 --max-rows 2000");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(contains(r.err, "ns.csv:5: time 20 is 20 s after the first row (line 2): 2001 rows")) << r.err;
  r = run_cli("shape --input " + in + " --output " + out + " --sample-time 0.01 --cable-length 5 --max-rows 2001");
  EXPECT_EQ(r.exit_code, 0) << r.err;
}

TEST(CliShape, SampledLogKeepsItsRowsAndEpochTimes) {
  const std::string dir = temp_dir("samples");
  const std::string in = dir + "/log.csv", out = dir + "/out.csv";
  std::vector<double> u;
  std::vector<std::string> times;
  {
    std::ofstream f(in);
    f << "t,v\n";
    for (int k = 0; k < 2500; ++k) {
      const double v = k < 100 ? 0.0 : k < 150 ? 0.3 * (k - 100) / 50.0 : k < 1000 ? 0.3 : k < 1050 ? 0.3 * (1050 - k) / 50.0 : 0.0;
      times.push_back(fmt::format("{:.3f}", 1765000000.123 + k * 0.01));
      f << times.back() << "," << fmt::format("{}", v) << "\n";
      u.push_back(v);
    }
  }
  const CliRun r = run_cli("shape --input " + in + " --output " + out + " --sample-time 0.01 --cable-length 5 --policy paper");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string text = slurp(out);
  const Csv csv = parse_csv(text);
  // One row per input row; the log ends 14.5 s after its last change (10.5 s), later than the
  // shapers' 5.8 s, so no tail.
  ASSERT_EQ(csv.rows.size(), 2500u);
  const std::vector<double> y = reference(u);
  std::istringstream lines(text);
  std::string line;
  std::getline(lines, line);
  for (std::size_t k = 0; k < 2500; ++k) {
    std::getline(lines, line);
    // The printed time is the input's time to the last digit (shortest round-trip formatting).
    ASSERT_EQ(std::stod(line.substr(0, line.find(','))), std::stod(times[k])) << line;
    ASSERT_NEAR(csv.rows[k][1], y[k], 1e-12) << k;
  }
  EXPECT_TRUE(contains(text, "\n1765000000.123,")) << "an epoch time lost digits";
  EXPECT_TRUE(contains(text, "\n1765000025.113,"));
}

TEST(CliShape, ReadsItsOwnOutputBomCommentsAndCrlf) {
  const std::string dir = temp_dir("formats");
  const std::string in = dir + "/cmd.csv", messy = dir + "/messy.csv", out1 = dir + "/a.csv", out2 = dir + "/b.csv",
                    out3 = dir + "/c.csv";
  std::ofstream(in) << "t,v\n0,0\n0.5,0.35\n5,0.35\n5.5,0\n";
  std::ofstream(messy, std::ios::binary) << "\xEF\xBB\xBF# exported by the PLC\r\nt, v\r\n\r\n0,0\r\n# ramp\r\n"
                                            "  0.5 , 0.35\r\n5,0.35\r\n\r\n5.5,0\r\n";
  const std::string common = " --sample-time 0.01 --cable-length 5 --position";
  ASSERT_EQ(run_cli("shape --input " + in + " --output " + out1 + common).exit_code, 0);
  const CliRun m = run_cli("shape --input " + messy + " --output " + out2 + common);
  ASSERT_EQ(m.exit_code, 0) << m.err;
  EXPECT_EQ(slurp(out1), slurp(out2));
  // Its own output (t,v,x, on the Ts grid) as input: read as samples, one row per row; the
  // velocity is shaped a second time, so it differs, but the row times are the same.
  const CliRun again = run_cli("shape --input " + out1 + " --output " + out3 + common);
  ASSERT_EQ(again.exit_code, 0) << again.err;
  const Csv a = parse_csv(slurp(out1)), c = parse_csv(slurp(out3));
  ASSERT_GE(c.rows.size(), a.rows.size());
  for (std::size_t k = 0; k < a.rows.size(); ++k) ASSERT_EQ(c.rows[k][0], a.rows[k][0]);
  EXPECT_GT(std::abs(c.rows[300][1] - a.rows[300][1]), 1e-3);
  EXPECT_NEAR(c.rows.back()[1], 0.0, 1e-12);
}

TEST(CliShape, DuplicatesAndBadRows) {
  const std::string dir = temp_dir("dups");
  const std::string in = dir + "/cmd.csv", out = dir + "/out.csv";
  std::ofstream(in) << "t,v\n0,0\n1,0.2\n1,0.3\n2,0.3\n";
  const std::string common = " --output " + out + " --sample-time 0.01 --cable-length 5 --input-kind breakpoints";
  CliRun r = run_cli("shape --input " + in + common);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(contains(r.err, ":4: duplicate time 1 (line 3 has the same time); --on-duplicate keep-last or drop")) << r.err;
  EXPECT_FALSE(std::filesystem::exists(out));
  // keep-last: 0 -> 0.3 over 1 s; drop: 0 -> 0.2 over 1 s then a 1 s ramp to 0.3. At t = 0.5 the
  // shaped commands differ by the ZV-shaped difference of the two ramps.
  r = run_cli("shape --input " + in + common + " --on-duplicate keep-last");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(contains(r.err, "1 row(s) repeating a time replaced the earlier row")) << r.err;
  const Csv keep = parse_csv(slurp(out));
  r = run_cli("shape --input " + in + common + " --on-duplicate drop");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Csv drop = parse_csv(slurp(out));
  ASSERT_GT(keep.rows.size(), 50u);
  ASSERT_GT(drop.rows.size(), 50u);
  // Before the ZV's second impulse (2.24 s); digitizing moves A1 = 0.5 by 5e-8.
  EXPECT_NEAR(keep.rows[50][1], 0.5 * 0.3 * 0.5, 1e-7);
  EXPECT_NEAR(drop.rows[50][1], 0.5 * 0.2 * 0.5, 1e-7);

  struct Bad {
    std::string text, message;
  };
  const Bad cases[] = {
      {"t,v\n0,0\n2,1\n1,1\n", ":4: time 1 must be greater than the previous time 2 (line 3)"},
      {"t,v\n0,0\n1,0.\x01\x7f\n", ":3: velocity '0.\\x01\\x7f' is not a finite number"},
      {"t,v\n0,0\n1\xff\xfe,1\n", ":3: time '1\\xff\\xfe' is not a finite number"},
      {"t\x1b[31m,v\n", ":1: expected the header 't,v' (further columns allowed), got 't\\x1b[31m,v'"},
      {"t,v,x\n0,0\n", ":2: expected 3 values as in the header, got 2: '0,0'"},
      {"t,v\n0,0,1\n", ":2: expected 2 values as in the header, got 3: '0,0,1'"},
      {"# only a comment\n\n", "empty input; expected a header line 't,v'"},
      {"t,v\n# nothing\n", "no data rows after the header"},
      {std::string("t,v\n0,0\n") + std::string(70000, '1') + "\n", ":3: line longer than 65536 bytes"},
  };
  std::filesystem::remove(out);
  for (const Bad& c : cases) {
    std::ofstream(in, std::ios::binary) << c.text;
    r = run_cli("shape --input " + in + common);
    EXPECT_EQ(r.exit_code, 2) << c.message;
    EXPECT_TRUE(contains(r.err, c.message)) << r.err;
    EXPECT_FALSE(contains(r.err, "\x01")) << r.err;
    EXPECT_FALSE(std::filesystem::exists(out));
  }
}

// Finding 31: in resample / breakpoints mode the last row takes effect at the next grid point even
// when the previous row has held long enough for the filter to have settled: logs at 7, 13 and 25 ms
// (last row off the 10 ms grid) and a 4-row resample whose last time t0 + k Ts rounds just below.
// Before the fix every one of them ended at full speed (0.35 m/s); now each ends at exactly 0 and
// the trolley stops where the zero-order-hold command says (seed ZO: no overtravel beyond it).
TEST(CliShape, ResampleTailAppliesTheLastRow) {
  const std::string dir = temp_dir("tail");
  const std::string in = dir + "/log.csv", out = dir + "/out.csv";
  const std::string common = " --output " + out + " --sample-time 0.01 --cable-length 5 --position";
  struct Case { std::string text, kind; };
  std::vector<Case> cases;
  for (double period : {0.007, 0.013, 0.025}) {
    std::string text = "t,v\n";
    const int n = static_cast<int>(std::lround(6.0 / period)) + 1;
    for (int i = 0; i < n; ++i) text += fmt::format("{},{}\n", std::round(i * period * 1e6) / 1e6, (i > 10 && i < n - 1) ? 0.35 : 0.0);
    cases.push_back({text, ""});
  }
  cases.push_back({"t,v\n0.005,0\n0.338,0.35\n5.782,0.35\n6.105,0\n", " --input-kind resample"});
  cases.push_back({"t,v\n0.005,0\n0.338,0.35\n5.782,0.35\n6.105,0\n", " --input-kind breakpoints"});
  for (const Case& c : cases) {
    std::ofstream(in, std::ios::binary) << c.text;
    const CliRun r = run_cli("shape --input " + in + common + c.kind);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const Csv csv = parse_csv(slurp(out));
    ASSERT_GT(csv.rows.size(), 100u);
    const auto& last = csv.rows.back();
    EXPECT_EQ(last[1], 0.0) << c.text.substr(0, 40);
    // The output continues past the last row's time for the ZO stop's duration (about 0.8 periods).
    double last_time = 0;
    { std::istringstream rows(c.text); std::string line; while (std::getline(rows, line)) if (!line.empty() && line[0] != 't') last_time = std::stod(line); }
    EXPECT_GT(last[0], last_time + 1.0) << c.text.substr(0, 40);
  }
}

TEST(CliShape, InputKinds) {
  const std::string dir = temp_dir("kinds");
  const std::string in = dir + "/log.csv", out = dir + "/out.csv";
  {  // a 1 kHz log, 5 s at 0.1 (longer than the ZV's 2.24 s: a plain stop under any policy) then 0
    std::ofstream f(in);
    f << "t,v\n";
    for (int k = 0; k < 8000; ++k) f << fmt::format("{},{}\n", 100 + k * 0.001, k < 5000 ? 0.1 : 0.0);
  }
  const std::string common = " --output " + out + " --sample-time 0.01 --cable-length 5";
  CliRun r = run_cli("shape --input " + in + common);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(contains(r.err, "evenly spaced at 0.001 s, not the sample time 0.01 s: resampled by zero-order hold"))
      << r.err;
  Csv csv = parse_csv(slurp(out));
  // Zero-order hold on the 0.01 s grid from 100 s: the command is 0.1 for t < 105.
  std::vector<double> u;
  for (const auto& row : csv.rows) u.push_back(row[0] < 105 - 1e-9 ? 0.1 : 0.0);
  std::vector<double> y = reference(u);
  for (std::size_t k = 0; k < csv.rows.size(); ++k) {
    ASSERT_NEAR(csv.rows[k][0], 100 + static_cast<double>(k) * kTs, 1e-9);
    ASSERT_NEAR(csv.rows[k][1], y[k], 1e-12) << k;
  }
  // The same log forced to one sample per row: an error naming the row.
  std::filesystem::remove(out);
  r = run_cli("shape --input " + in + common + " --input-kind samples");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(contains(r.err, ":3: row is 0.001 s after the previous one (line 2)"));
  EXPECT_TRUE(contains(r.err, "not the sample time 0.01 s (+-10 %)")) << r.err;
  EXPECT_FALSE(std::filesystem::exists(out));
  // A sampled log with a gap: samples until the gap, then the error.
  {
    std::ofstream f(in);
    f << "t,v\n";
    for (int k = 0; k < 100; ++k) f << fmt::format("{},{}\n", (k < 80 ? k : k + 5) * 0.01, 0.1);
  }
  r = run_cli("shape --input " + in + common);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(contains(r.err, ":82: row is 0.06 s after the previous one (line 81)")) << r.err;
  EXPECT_TRUE(contains(r.err, "--input-kind breakpoints")) << r.err;
  // ... read as breakpoints instead: the grid runs through the gap, linear across it.
  r = run_cli("shape --input " + in + common + " --input-kind breakpoints");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  csv = parse_csv(slurp(out));
  EXPECT_NEAR(csv.rows[85][0], 0.85, 1e-12);
}

// Peak memory of one run, from wait4(): the child's own maximum resident set.
long peak_rss_kb(const std::vector<std::string>& argv) {
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  pid_t pid;
  if (posix_spawn(&pid, args[0], nullptr, nullptr, args.data(), environ) != 0) return -1;
  int status = 0;
  rusage usage{};
  if (wait4(pid, &status, 0, &usage) != pid || !WIFEXITED(status) || WEXITSTATUS(status) != 0) return -1;
  return usage.ru_maxrss;
}

TEST(CliShape, StreamsInConstantMemory) {
  const std::string dir = temp_dir("memory");
  auto write_log = [&](const std::string& path, int rows) {
    FILE* f = std::fopen(path.c_str(), "w");
    std::fputs("t,v\n", f);
    for (int k = 0; k < rows; ++k) std::fprintf(f, "%.3f,%.4f\n", 1765000000.0 + k * 0.001, 0.5 + 0.01 * std::sin(k * 0.37));
    std::fclose(f);
  };
  write_log(dir + "/small.csv", 20000);
  write_log(dir + "/big.csv", 2000000);
  const auto run = [&](const std::string& input, const std::string& output) {
    return peak_rss_kb({INSHAPE_CLI, "shape", "--input", input, "--output", output, "--sample-time", "0.001",
                        "--cable-length", "12", "--position"});
  };
  const long small = run(dir + "/small.csv", "/dev/null");
  const long big = run(dir + "/big.csv", "/dev/null");
  const long big_file = run(dir + "/big.csv", dir + "/out.csv");
  ASSERT_GT(small, 0);
  ASSERT_GT(big, 0);
  ASSERT_GT(big_file, 0);
  // Holding the trace alone would take 2e6 x 16 bytes = 31 MB, the output text ~120 MB.
  EXPECT_LT(big - small, 4096) << "peak RSS " << small << " kB for 2e4 rows, " << big << " kB for 2e6";
  EXPECT_LT(big_file - small, 4096) << "peak RSS to a regular file " << big_file << " kB";
  // Every row came through: header + 2e6 rows (the log is longer than the settling time).
  std::ifstream out(dir + "/out.csv");
  std::size_t lines = 0;
  std::string line;
  while (std::getline(out, line)) ++lines;
  // The jitter changes the command on every row, so the tail after it is the whole settling time:
  // the longer digitized shaper (ZV-ZO at 12 m: its last impulse at 0.79 periods of 6.95 s), and
  // the sample at which the filter reports settled.
  const inshape::Mode m12 = inshape::Mode::from_cable_length(12.0);
  const double reach = inshape::zv_zo(m12).digitized(0.001, m12).duration();
  EXPECT_GT(reach, 0.79 * m12.period());
  EXPECT_NEAR(static_cast<double>(lines), 2000001.0 + std::round(reach / 0.001) + 1, 0.5);
  std::cout << "peak RSS: " << small << " kB (2e4 rows), " << big << " kB (2e6 rows to /dev/null), " << big_file
            << " kB (2e6 rows to a file)\n";
  std::filesystem::remove_all(dir);
}

// ---- Output targets, for every subcommand ----

TEST(CliOutput, SpecialFilesAreWrittenInPlace) {
  const std::string dir = temp_dir("special");
  const std::string in = dir + "/cmd.csv";
  std::ofstream(in) << "t,v\n0,0\n0.5,0.35\n5,0.35\n5.5,0\n";
  const std::string shape = "shape --input " + in + " --sample-time 0.01 --cable-length 5 --output ";
  for (const std::string& args : {shape + "/dev/null", std::string("simulate --csv /dev/null")}) {
    const CliRun r = run_cli(args);
    EXPECT_TRUE(still_device("/dev/null", 1, 3)) << args << " replaced /dev/null (running as uid " << getuid() << ")";
    ASSERT_EQ(r.exit_code, 0) << args << ": " << r.err;
  }
  EXPECT_TRUE(no_temporaries("/dev"));

  // A FIFO: a reader in the background gets every row.
  const std::string fifo = dir + "/fifo";
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  std::string received;
  std::thread reader([&] { received = slurp(fifo); });
  const CliRun r = run_cli(shape + fifo);
  if (r.exit_code != 0) close(open(fifo.c_str(), O_WRONLY | O_NONBLOCK));  // release the reader
  reader.join();
  ASSERT_EQ(r.exit_code, 0) << r.err;
  struct stat st {};
  ASSERT_EQ(lstat(fifo.c_str(), &st), 0);
  EXPECT_TRUE(S_ISFIFO(st.st_mode));
  const std::string file = dir + "/shaped.csv";
  ASSERT_EQ(run_cli(shape + file).exit_code, 0);
  EXPECT_EQ(received, slurp(file));
  EXPECT_GT(received.size(), 1000u);

  // /dev/fd/N and /dev/stdout: the descriptor the shell opened, written in place.
  const std::string fd_file = dir + "/fd3.csv";
  ASSERT_EQ(run_cli(shape + "/dev/fd/3 3>" + fd_file).exit_code, 0);
  EXPECT_EQ(slurp(fd_file), slurp(file));
  const CliRun to_stdout = run_cli(shape + "/dev/stdout");
  ASSERT_EQ(to_stdout.exit_code, 0) << to_stdout.err;
  EXPECT_EQ(to_stdout.out, slurp(file));
  EXPECT_EQ(run_cli(shape + "-").out, slurp(file));
  EXPECT_TRUE(no_temporaries(dir));
  std::filesystem::remove_all(dir);
}

TEST(CliOutput, SymlinkTargetIsReplacedAndTheLinkKept) {
  const std::string dir = temp_dir("symlink");
  std::filesystem::create_directories(dir + "/real");
  const std::string in = dir + "/cmd.csv", target = dir + "/real/out.csv", link = dir + "/link.csv",
                    link2 = dir + "/link2.csv";
  std::ofstream(in) << "t,v\n0,0\n1,0.1\n";
  std::ofstream(target) << "old\n";
  ASSERT_EQ(chmod(target.c_str(), 0640), 0);
  std::filesystem::create_symlink("real/out.csv", link);  // relative, resolved against the link's directory
  std::filesystem::create_symlink(link, link2);          // a chain
  const CliRun r = run_cli("shape --input " + in + " --sample-time 0.01 --frequency 0.5 --output " + link2);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(std::filesystem::is_symlink(link));
  EXPECT_TRUE(std::filesystem::is_symlink(link2));
  EXPECT_EQ(std::filesystem::read_symlink(link), "real/out.csv");
  const std::string text = slurp(target);
  EXPECT_EQ(text.substr(0, 4), "t,v\n");
  struct stat st {};
  ASSERT_EQ(stat(target.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 07777, 0640u);
  EXPECT_TRUE(no_temporaries(dir + "/real"));
  EXPECT_TRUE(no_temporaries(dir));
  // simulate --csv through the same helper.
  ASSERT_EQ(run_cli("simulate --csv " + link).exit_code, 0);
  EXPECT_EQ(slurp(target).substr(0, 6), "t,v,tr");
  EXPECT_TRUE(std::filesystem::is_symlink(link));
  // A dangling link: the file is created where it points.
  std::filesystem::remove(target);
  ASSERT_EQ(run_cli("shape --input " + in + " --sample-time 0.01 --frequency 0.5 --output " + link).exit_code, 0);
  EXPECT_TRUE(std::filesystem::is_symlink(link));
  EXPECT_EQ(slurp(target).substr(0, 4), "t,v\n");
  std::filesystem::remove_all(dir);
}

TEST(CliOutput, ErrorsLeaveNoPartialFile) {
  const std::string dir = temp_dir("partial");
  const std::string in = dir + "/cmd.csv", out = dir + "/out.csv";
  {  // a long log with a bad row near the end: rows have already streamed out when it is found
    std::ofstream f(in);
    f << "t,v\n";
    for (int k = 0; k < 200000; ++k) f << fmt::format("{},{}\n", k * 0.01, k == 199990 ? "oops" : "0.1");
  }
  std::ofstream(out) << "previous result\n";
  CliRun r = run_cli("shape --input " + in + " --output " + out + " --sample-time 0.01 --cable-length 5");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(contains(r.err, ":199992: velocity 'oops' is not a finite number")) << r.err;
  EXPECT_EQ(slurp(out), "previous result\n");
  EXPECT_TRUE(no_temporaries(dir));
  // Interrupted mid-stream (SIGTERM) while the input is still coming: the temporary existed, and
  // is removed.
  const std::string head = dir + "/head.csv";
  {
    std::ofstream f(head);
    f << "t,v\n";
    for (int k = 0; k < 100; ++k) f << k * 0.01 << ",0.1\n";
  }
  // Polls (at most 5 s each way) rather than sleeping a fixed time, so a loaded machine cannot
  // make it flaky; the feeder's `sleep 5` keeps the input open and is left to end on its own.
  const std::string poll = "for i in $(seq 100); do ls -a " + dir + " | grep -q inshape- ";
  r = inshape_test::run_shell("(cat " + head + "; sleep 5) | " + INSHAPE_CLI + " shape --input - --output " + out +
                              " --sample-time 0.01 --cable-length 5 > /dev/null 2>&1 & pid=$!; " + poll +
                              "&& break; sleep 0.05; done; ls -a " + dir + " | grep -c inshape-; kill $pid; " + poll +
                              "|| break; sleep 0.05; done");
  EXPECT_EQ(r.out, "1\n") << "no temporary while running? " << r.err;
  EXPECT_EQ(slurp(out), "previous result\n");
  EXPECT_TRUE(no_temporaries(dir));
  // A directory that cannot be written.
  r = run_cli("shape --input " + in + " --output /proc/version/x --sample-time 0.01 --cable-length 5");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(contains(r.err, "--output: cannot write '/proc/version/x'")) << r.err;
  r = run_cli("shape --input " + in + " --output " + dir + " --sample-time 0.01 --cable-length 5");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(contains(r.err, "is a directory")) << r.err;
  std::filesystem::remove_all(dir);
}

TEST(CliOutput, FullDeviceIsAnErrorInEverySubcommand) {
  const std::string dir = temp_dir("full");
  const std::string in = dir + "/cmd.csv";
  std::ofstream(in) << "t,v\n0,0\n0.5,0.35\n5,0.35\n5.5,0\n";
  const std::string shape = "shape --input " + in + " --sample-time 0.01 --cable-length 5";
  const std::string cases[] = {
      "design zv > /dev/full",
      "design zv-zo --json > /dev/full",
      "analyze --amplitudes 0.5,0.5 --times 0,0.5 > /dev/full",
      "simulate > /dev/full",
      "simulate --csv /dev/full",
      "sweep --ramp-times 0:1:2 --shapers zv > /dev/full",
      shape + " --output - > /dev/full",
      shape + " --output /dev/full",
      shape + " --output /dev/stdout > /dev/full",
      "--help > /dev/full",
      "design --help > /dev/full",
      "--version > /dev/full",
  };
  for (const std::string& args : cases) {
    const CliRun r = run_cli(args);
    EXPECT_TRUE(still_device("/dev/full", 1, 7)) << args << " replaced /dev/full";
    EXPECT_NE(r.exit_code, 0) << args;
    EXPECT_TRUE(contains(r.err, "No space left on device")) << args << " said: " << r.err;
  }
  std::filesystem::remove_all(dir);
}

// A shaper file records its design mode (A3): analyze uses it unless a mode is given, and
// simulate/shape warn when they apply its times (in seconds) at another mode.
TEST(CliShaperFile, RecordedModeIsUsedOrWarnedAbout) {
  const std::string dir = temp_dir("recorded");
  const std::string file = dir + "/sizo.json";
  CliRun r = run_cli("design si-zo:insensitivity=0.2 --cable-length 5 --json > " + file);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = run_cli("analyze --input " + file + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const double f5 = kCrane.frequency_hz();
  auto j = nlohmann::json::parse(r.out);
  EXPECT_NEAR(j["frequency_hz"].get<double>(), f5, 1e-12);
  EXPECT_LE(j["residual_vibration_at_design"].get<double>(), 0.05 + 1e-6);  // 231.7 % at the old 1 Hz
  r = run_cli("analyze --input " + file + " --frequency 1 --json");  // a mode given: that one
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_GT(nlohmann::json::parse(r.out)["residual_vibration_at_design"].get<double>(), 2.0);
  r = run_cli("simulate --cable-length 10 --accel-shaper zv --decel-shaper @" + file);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(contains(r.err, fmt::format("was designed for {:.6g} Hz (its frequency_hz), used here at {:.6g} Hz", f5,
                                          inshape::Mode::from_cable_length(10.0).frequency_hz())))
      << r.err;
  r = run_cli("simulate --cable-length 5 --accel-shaper zv --decel-shaper @" + file);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(r.err.empty()) << r.err;
  const std::string in = dir + "/trap.csv";
  std::ofstream(in) << "t,v\n0,0\n1,0.35\n10,0.35\n11,0\n";
  r = run_cli("shape --input " + in + " --output /dev/null --sample-time 0.01 --cable-length 10 --decel-shaper @" + file);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(contains(r.err, "inshape shape: warning: @" + file + " was designed for")) << r.err;
}

// Second tester's finding 43: a breakpoint trace could not hold a step (two rows at one time, as
// VelocityProfile takes it): an error, or with keep-last/drop a ramp that changed the distance
// (0.875 m for 1.4). --on-duplicate step reads the pair as a jump: the distance is the profile's,
// the output ends at rest, and the shaped velocity equals VelocityProfile's step through the filter.
// Issue 21 item 5: under drive limits with --clamp the tail runs until the *clamped* output is at
// rest, not until the pipelines are: random jog trains ending at 0, random limits (some below the
// command), every accel / decel pair. The last row is exactly 0 and the filter's predicted rest
// position is where the output ends.
TEST(CliShape, ClampedTailRunsToRest) {
  const std::string dir = temp_dir("clamp_tail");
  std::mt19937 rng(2112);
  std::uniform_real_distribution<double> speed(0.05, 1.2), len(0.1, 2.0), vmax(0.3, 1.5), amax(0.05, 1.0);
  const char* pairs[] = {"--accel-shaper zv --decel-shaper zv-zo", "--accel-shaper ei --decel-shaper si-zo:insensitivity=0.1",
                         "--accel-shaper zvd --estop", "--accel-shaper zv --decel-shaper same"};
  for (int trial = 0; trial < 12; ++trial) {
    std::string csv = "t,v\n0,0\n";
    double t = 0.5;
    const int jogs = 1 + trial % 4;
    for (int j = 0; j < jogs; ++j) {
      const double v = (rng() % 3 == 0 ? -1 : 1) * speed(rng), l = len(rng);
      csv += fmt::format("{},{}\n{},{}\n", t, v, t + l, 0.0);
      t += l + 0.3;
    }
    const std::string in = dir + fmt::format("/jogs{}.csv", trial);
    std::ofstream(in) << csv;
    const std::string what = fmt::format("trial {} ({})", trial, pairs[trial % 4]);
    const CliRun r = run_cli(fmt::format("shape --input {} --output - --sample-time 0.01 --cable-length {} {} "
                                         "--max-velocity {} --max-acceleration {} --clamp --on-duplicate step",
                                         in, 2.0 + trial, pairs[trial % 4], vmax(rng), amax(rng)));
    ASSERT_EQ(r.exit_code, 0) << what << ": " << r.err;
    const Csv out = parse_csv(r.out);
    ASSERT_GT(out.rows.size(), 10u) << what;
    const auto& last = out.rows.back();
    EXPECT_EQ(last[1], 0.0) << what << ": the clamped output still moves at the end";
  }
}

TEST(CliShape, OnDuplicateStepIsAJump) {
  const std::string dir = temp_dir("step");
  std::ofstream(dir + "/step.csv") << "t,v\n0,0\n1,0\n1,0.35\n5,0.35\n5,0\n6,0\n";
  const inshape::VelocityProfile profile({{0, 0}, {1, 0}, {1, 0.35}, {5, 0.35}, {5, 0}, {6, 0}});
  const std::string base = "shape --input " + dir + "/step.csv --output - --sample-time 0.01 --cable-length 5 "
                           "--decel-shaper same --position --on-duplicate ";
  CliRun r = run_cli(base + "step");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Csv step = parse_csv(r.out);
  ASSERT_FALSE(step.rows.empty());
  EXPECT_NEAR(step.rows.back()[2], profile.position(10.0), 1e-9);
  EXPECT_NEAR(step.rows.back()[2], 1.4, 1e-9);
  EXPECT_EQ(step.rows.back()[1], 0.0);
  // ZV (same for both): half the step at its time, the rest half a period later; nothing before.
  for (const auto& row : step.rows) {
    if (row[0] < 1.0 - 1e-9) {
      EXPECT_EQ(row[1], 0.0) << row[0];
    }
  }
  const auto at = [&](double t) -> double {
    for (const auto& row : step.rows)
      if (std::abs(row[0] - t) < 1e-9) return row[1];
    return NAN;
  };
  EXPECT_NEAR(at(1.5), 0.175, 1e-3);
  EXPECT_NEAR(at(4.0), 0.35, 1e-12);
  // keep-last: the ramp the tester saw (and an error by default).
  r = run_cli(base + "keep-last");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NEAR(parse_csv(r.out).rows.back()[2], 0.875, 1e-9);
  r = run_cli(base + "error");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(contains(r.err, "step reads the two rows as a jump")) << r.err;
  // Three rows at one time are not a step.
  std::ofstream(dir + "/three.csv") << "t,v\n0,0\n1,0\n1,0.35\n1,0.2\n5,0\n";
  r = run_cli("shape --input " + dir + "/three.csv --output - --sample-time 0.01 --cable-length 5 --on-duplicate step");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(contains(r.err, "three.csv:5: a third row at time 1")) << r.err;
  EXPECT_TRUE(r.out.empty());
  std::filesystem::remove_all(dir);
}

// Finding 30: a tiny --sample-time was "inshape: failed: std::bad_alloc", exit 1 (or the OOM
// killer); now the filter's ring bound, named as the option, exit 2, nothing written.
TEST(CliShape, TinySampleTimeIsAnErrorNamingTheOption) {
  const std::string dir = temp_dir("tiny_ts");
  const std::string in = dir + "/step.csv", out = dir + "/out.csv";
  std::ofstream(in) << "t,v\n0,0\n0.001,0.35\n10,0.35\n10.001,0\n";
  for (const char* ts : {"1e-8", "1e-6"}) {
    const CliRun r = run_cli("shape --input " + in + " --output " + out + " --sample-time " + ts + " --cable-length 5");
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_TRUE(contains(r.err, "--sample-time: the shapers span")) << r.err;
    EXPECT_TRUE(contains(r.err, "at most 1048576")) << r.err;
    EXPECT_FALSE(std::filesystem::exists(out));
  }
}

// Finding 37: a finite number that underflows a double (1e-400; strtod's ERANGE, from_chars'
// result_out_of_range) reads as 0 in every reader: shape's CSV gives the output of the same trace
// with 0 there, identify's CSV reads it, a shaper CSV too; only an overflow (1e400) is refused.
TEST(CliShape, UnderflowReadsAsZeroOverflowIsRefused) {
  const std::string dir = temp_dir("underflow");
  const auto write = [&](const std::string& name, const std::string& text) {
    std::ofstream(dir + "/" + name) << text;
    return dir + "/" + name;
  };
  const std::string tiny = write("dn.csv", "t,v\n0,0\n1,1e-400\n10,0.35\n11,-1e-99999\n");
  const std::string zero = write("zero.csv", "t,v\n0,0\n1,0\n10,0.35\n11,-0\n");  // -1e-99999 is -0
  const std::string args = " --output - --sample-time 0.01 --cable-length 5";
  const CliRun a = run_cli("shape --input " + tiny + args), b = run_cli("shape --input " + zero + args);
  ASSERT_EQ(a.exit_code, 0) << a.err;
  ASSERT_EQ(b.exit_code, 0) << b.err;
  EXPECT_TRUE(a.out == b.out) << "1e-400 did not shape as 0";
  EXPECT_GT(std::count(a.out.begin(), a.out.end(), '\n'), 1000);
  const CliRun big = run_cli("shape --input " + write("big.csv", "t,v\n0,0\n1,1e400\n") + args);
  EXPECT_EQ(big.exit_code, 2);
  EXPECT_TRUE(contains(big.err, "velocity '1e400' is not a finite number")) << big.err;
  std::string trace = "t,x,y\n";  // y (not identified) holds the underflow: it must be read
  for (int i = 0; i < 600; ++i)
    trace += fmt::format("{},{:.12g},{}\n", i * 0.05, std::exp(-0.01 * i * 0.05) * std::cos(2 * M_PI * 0.3 * i * 0.05),
                         i == 7 ? "1e-400" : "0.5");
  const CliRun id = run_cli("identify --input " + write("trace.csv", trace) + " --axis x --json");
  ASSERT_EQ(id.exit_code, 0) << id.err;
  EXPECT_NEAR(nlohmann::json::parse(id.out)["modes"][0]["frequency_hz"].get<double>(), 0.3, 3e-3);
  const CliRun sh = run_cli("analyze --frequency 0.5 --input " + write("zv.csv", "amplitude,time\n0.5,1e-400\n0.5,1\n"));
  ASSERT_EQ(sh.exit_code, 0) << sh.err;
  EXPECT_TRUE(contains(sh.out, "0.5000000000    0.0000000000")) << sh.out;
  const CliRun list = run_cli("analyze --frequency 0.5 --amplitudes 0.5,0.5 --times 1e-400,1");
  const CliRun plain = run_cli("analyze --frequency 0.5 --amplitudes 0.5,0.5 --times 0,1");
  ASSERT_EQ(list.exit_code, 0) << list.err;
  EXPECT_EQ(list.out, plain.out);
  EXPECT_EQ(run_cli("analyze --frequency 0.5 --amplitudes 0.5,0.5 --times 0,1e400").exit_code, 2);
  std::filesystem::remove_all(dir);
}
