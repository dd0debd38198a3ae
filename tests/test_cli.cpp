// The `inshape` command end to end: output, JSON keys, exit codes, errors on stderr only.
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <numbers>
#include <sstream>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_run.hpp"
#include "inshape/version.hpp"
#include "parse.hpp"

using inshape_test::CliRun;
using inshape_test::contains;
using inshape_test::run_cli;
using inshape_test::run_shell;

namespace {

struct Case {
  const char* args;
  int code;
  const char* message;
};

}  // namespace

TEST(Cli, DesignJson) {
  const CliRun r = run_cli("design zv --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  for (const char* key : {"family", "frequency_hz", "damping", "amplitudes", "times", "duration",
                          "normalized_overtravel", "insensitivity", "residual_vibration_at_design"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["family"], "zv");
  EXPECT_DOUBLE_EQ(j["frequency_hz"].get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(j["times"][1].get<double>(), 0.5);  // default 1 Hz: times in periods
  EXPECT_NEAR(j["normalized_overtravel"].get<double>(), 0.25, 1e-12);
  EXPECT_NEAR(j["insensitivity"]["width"].get<double>(), 0.0637, 1e-4);
  EXPECT_DOUBLE_EQ(j["insensitivity"]["vtol"].get<double>(), 0.05);
}

TEST(Cli, DesignCraneAndOptions) {
  CliRun r = run_cli("design ei --cable-length 5 --damping 0.05 --vtol 0.1 --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto j = nlohmann::json::parse(r.out);
  EXPECT_NEAR(j["frequency_hz"].get<double>(), std::sqrt(9.80665 / 5) / (2 * M_PI), 1e-12);
  EXPECT_NEAR(j["residual_vibration_at_design"].get<double>(), 0.1, 1e-12);
  EXPECT_DOUBLE_EQ(j["insensitivity"]["vtol"].get<double>(), 0.1);
  r = run_cli("design zvdn --n 3 --period 2 --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["amplitudes"].size(), 5u);
  EXPECT_DOUBLE_EQ(j["duration"].get<double>(), 4.0);
  r = run_cli("design sna --negative 0.3 --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_DOUBLE_EQ(nlohmann::json::parse(r.out)["amplitudes"][1].get<double>(), -0.3);
  r = run_cli("design mzv");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(contains(r.out, "overtravel xbar+       0.375000"));
}

TEST(Cli, AnalyzeSeedZvZo) {
  const CliRun r = run_cli("analyze --amplitudes 0.8164,1,-0.8164 --times 0,0.6451,0.7902 --curve 0.9:1.1:21 --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_NEAR(j["normalized_overtravel"].get<double>(), 0.0, 1e-4);
  EXPECT_NEAR(j["insensitivity"]["width"].get<double>(), 0.03, 0.003);
  ASSERT_EQ(j["curve"]["vibration"].size(), 21u);
  EXPECT_LT(j["curve"]["vibration"][10].get<double>(), 1e-4);
  EXPECT_NEAR(j["max_partial_sum"].get<double>(), 1.8164, 1e-12);
}

// A shaper whose V at the mode is above the tolerance has no insensitivity band: the text says so
// instead of "0.000000 [1, 1] Hz"; and the I lines stay aligned for any tolerance.
TEST(Cli, InsensitivityTextWhenThereIsNoBand) {
  CliRun r = run_cli("analyze --amplitudes 1 --times 0 --frequency 1");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("  I(5 %)                 none: V at the mode (100 %) is above 5 %\n"), std::string::npos) << r.out;
  r = run_cli("design ei --vtol 0.02 --frequency 1");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::size_t a = r.out.find("  I(5 %)"), b = r.out.find("  I(2 %)");
  ASSERT_NE(a, std::string::npos);
  ASSERT_NE(b, std::string::npos);
  // the figures start in the same column
  EXPECT_EQ(r.out.find_first_not_of(' ', a + 8) - a, r.out.find_first_not_of(' ', b + 8) - b) << r.out;
}

// A shaper file is read once: from stdin ('-') and from a FIFO, analyze gives the report it gives for
// the regular file (at the file's recorded mode), and @FIFO in simulate does not hang on the
// recorded-mode check.
TEST(Cli, ShaperFileFromStdinAndFifo) {
  const std::string dir = testing::TempDir() + "inshape_shaper_fifo_" + std::to_string(getpid());
  ASSERT_EQ(std::system(("rm -rf " + dir + " && mkdir -p " + dir).c_str()), 0);
  const std::string file = dir + "/sizo.json", fifo = dir + "/fifo";
  ASSERT_EQ(run_cli("design si-zo:insensitivity=0.2 --cable-length 5 --json > " + file).exit_code, 0);
  const CliRun plain = run_cli("analyze --input " + file);
  ASSERT_EQ(plain.exit_code, 0) << plain.err;
  EXPECT_NE(plain.out.find("mode 0.222893 Hz"), std::string::npos) << plain.out;  // the recorded mode
  const CliRun piped = run_shell("cat " + file + " | " + INSHAPE_CLI + " analyze --input -");
  ASSERT_EQ(piped.exit_code, 0) << piped.err;
  EXPECT_EQ(piped.out, plain.out);
  const std::string writer = "mkfifo " + fifo + " && (cat " + file + " > " + fifo + " &) && timeout 20 " + INSHAPE_CLI;
  const CliRun from_fifo = run_shell(writer + " analyze --input " + fifo);
  ASSERT_EQ(from_fifo.exit_code, 0) << from_fifo.err;
  EXPECT_EQ(from_fifo.out, plain.out);
  const CliRun sim_file = run_cli("simulate --cable-length 5 --decel-shaper @" + file + " --json");
  ASSERT_EQ(sim_file.exit_code, 0) << sim_file.err;
  const CliRun sim_fifo = run_shell("rm -f " + fifo + " && " + writer + " simulate --cable-length 5 --decel-shaper @" + fifo + " --json");
  ASSERT_EQ(sim_fifo.exit_code, 0) << sim_fifo.err;  // 124 would be the timeout: a second open of the FIFO
  EXPECT_EQ(sim_fifo.out.substr(0, 200), sim_file.out.substr(0, 200));
  const CliRun empty = run_shell(std::string("printf '' | ") + INSHAPE_CLI + " analyze --input -");
  EXPECT_EQ(empty.exit_code, 2);
  EXPECT_NE(empty.err.find("--input stdin: the file is empty"), std::string::npos) << empty.err;
  std::system(("rm -rf " + dir).c_str());
}

// Finding 29: the text files the CLI reads whole (@FILE shapers, analyze --input, design --spec,
// from a path or stdin) are bounded: /dev/zero is refused at once with the cap named, not read
// until memory runs out (nor reported as "not valid JSON").
TEST(Cli, WholeFileReadsAreBounded) {
  for (const std::string& args : {std::string("design @/dev/zero --frequency 1"), std::string("analyze --input /dev/zero"),
                                  std::string("simulate --cable-length 5 --decel-shaper @/dev/zero")}) {
    const CliRun r = run_shell("timeout 20 " + std::string(INSHAPE_CLI) + " " + args);
    EXPECT_EQ(r.exit_code, 2) << args << ": " << r.err;
    EXPECT_NE(r.err.find("/dev/zero: larger than 16 MiB, not a shaper file"), std::string::npos) << args << ": " << r.err;
  }
  const CliRun piped = run_shell("head -c 20000000 /dev/zero | timeout 20 " + std::string(INSHAPE_CLI) + " analyze --input -");
  EXPECT_EQ(piped.exit_code, 2);
  EXPECT_NE(piped.err.find("--input stdin: larger than 16 MiB, not a shaper file"), std::string::npos) << piped.err;
  const CliRun trace = run_shell("timeout 20 " + std::string(INSHAPE_CLI) + " identify --input /dev/zero");
  EXPECT_EQ(trace.exit_code, 2);  // a CSV trace streams; its lines are bounded
  EXPECT_NE(trace.err.find("/dev/zero: line 1: longer than 65536 bytes (not a CSV trace?)"), std::string::npos) << trace.err;
  EXPECT_LT(trace.err.size(), 1000u);
  const CliRun spec = run_shell("timeout 20 " + std::string(INSHAPE_CLI) + " design multi --spec /dev/zero");
  EXPECT_EQ(spec.exit_code, 2);
  EXPECT_NE(spec.err.find("--spec /dev/zero: larger than 16 MiB, not a design spec"), std::string::npos) << spec.err;
  const CliRun spec_in = run_shell("head -c 20000000 /dev/zero | timeout 20 " + std::string(INSHAPE_CLI) + " design multi --spec -");
  EXPECT_EQ(spec_in.exit_code, 2);
  EXPECT_NE(spec_in.err.find("larger than 16 MiB, not a design spec"), std::string::npos) << spec_in.err;
}

// Finding 44: the output samples of a simulation are bounded, in memory when --csv keeps them (1e7)
// and in time when they only stream into the metrics (1e9); the message names the options and
// the --output-period that fits. Refused before anything is simulated or written.
TEST(Cli, SimulateOutputSamplesAreBounded) {
  const std::string csv = testing::TempDir() + "inshape_sim_bound_" + std::to_string(getpid()) + ".csv";
  CliRun r = run_cli("simulate --cable-length 5 --output-period 1e-7 --csv " + csv);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--output-period: 1e-07 s over --stop-at + --settle = 80 s is 8e+08 output samples, at most 1e+07 "
                       "with --csv (they are kept in memory): use --output-period >= 8e-06 s"),
            std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(csv));
  r = run_cli("simulate --cable-length 5 --output-period 1e-10");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("is 8e+11 output samples, at most 1e+09: use --output-period >= 8e-08 s"), std::string::npos) << r.err;
  r = run_cli("simulate --cable-length 5 --output-period 0.01 --csv " + csv);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(std::filesystem::exists(csv));
  std::filesystem::remove(csv);
}

TEST(Cli, NumericalDesigns) {
  CliRun r = run_cli("design zv-zo --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto j = nlohmann::json::parse(r.out);
  EXPECT_NEAR(j["amplitudes"][0].get<double>(), 0.8164, 5e-5);
  EXPECT_NEAR(j["times"][1].get<double>(), 0.6451, 5e-5);
  EXPECT_NEAR(j["times"][2].get<double>(), 0.7902, 5e-5);
  EXPECT_EQ(j["n"], 3);
  EXPECT_TRUE(j["certification"]["certified"].get<bool>());
  for (const char* key : {"solver", "solve_time_s", "bands", "impulse_table"}) EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["solver"]["algorithm"], "NLopt LD_SLSQP");

  r = run_cli("design si-zo --insensitivity 0.06 --n 4 --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["amplitudes"].size(), 4u);
  EXPECT_LE(j["bands"][0]["max_vibration"].get<double>(), 0.05 * (1 + 1e-6));
  EXPECT_NEAR(j["normalized_overtravel"].get<double>(), 0.0, 1e-9);

  r = run_cli("design ro --max-overtravel 0.1 --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NEAR(nlohmann::json::parse(r.out)["normalized_overtravel"].get<double>(), 0.1, 1e-7);

  r = run_cli("design zv-zo --fit --damping 0.2 --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_LT(nlohmann::json::parse(r.out)["residual_vibration_at_design"].get<double>(), 1e-7);

  const std::string spec = testing::TempDir() + "inshape_spec_" + std::to_string(getpid()) + ".json";
  std::ofstream(spec) << R"({"modes": [{"frequency_hz": 0.5}, {"frequency_hz": 1.5, "damping": 0.02}]})";
  r = run_cli("design multi --spec " + spec + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  j = nlohmann::json::parse(r.out);
  EXPECT_LT(j["certification"]["vibration_at_modes"][1].get<double>(), 1e-9);
  EXPECT_DOUBLE_EQ(j["frequency_hz"].get<double>(), 0.5);
  const CliRun piped = run_cli("design multi --spec - --json < " + spec);  // the spec on stdin
  ASSERT_EQ(piped.exit_code, 0) << piped.err;
  EXPECT_EQ(nlohmann::json::parse(piped.out)["amplitudes"], j["amplitudes"]);
}

TEST(Cli, SpecStringsAndOptionsAgree) {
  // The same shaper written as a spec string and with the legacy options.
  const auto amplitudes = [](const std::string& args) {
    const CliRun r = run_cli(args);
    EXPECT_EQ(r.exit_code, 0) << args << ": " << r.err;
    return r.exit_code == 0 ? nlohmann::json::parse(r.out)["amplitudes"].get<std::vector<double>>() : std::vector<double>{};
  };
  EXPECT_EQ(amplitudes("design ei:vtol=0.1 --damping 0.05 --json"), amplitudes("design ei --vtol 0.1 --damping 0.05 --json"));
  EXPECT_EQ(amplitudes("design zvdn:n=3 --json"), amplitudes("design zvdn --n 3 --json"));
  EXPECT_EQ(amplitudes("design zvdn:n=3 --json").size(), 5u);
  EXPECT_EQ(amplitudes("design 'si-zo:insensitivity=0.06,n=4' --json"),
            amplitudes("design si-zo --insensitivity 0.06 --n 4 --json"));
  // The vtol of the spec is also the report's I(Vtol).
  const CliRun r = run_cli("design ei:vtol=0.1 --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_DOUBLE_EQ(nlohmann::json::parse(r.out)["insensitivity"]["vtol"].get<double>(), 0.1);

  const Case bad[] = {
      {"design ei:vtl=0.1", 2, "ei: unknown key 'vtl' (keys of 'ei': vtol (in (0, 1)) default 0.05)"},
      {"design ei:vtol=0.1,vtol=0.2", 2, "ei: key 'vtol' given twice"},
      {"design ei:vtol=abc", 2, "ei: vtol must be a number, got 'abc'"},
      {"design ei:vtol=0.1 --vtol 0.2", 2, "ei: key 'vtol' given twice"},
      {"design zv --n 3", 2, "design zv: --n does not apply (zv takes no keys)"},
      {"design zv-zo --n 5", 2, "design zv-zo: --n does not apply (its keys: zv-zo[:fit])"},
      {"design zvdn:n=2.5", 2, "zvdn: n must be an integer in [0, 40], got 2.5"},
      {"design zv:", 2, "nothing after ':'"},
      {"design @/nonexistent.json", 2, "@/nonexistent.json: cannot read the file"},
      {"design multi", 2, "design multi: --spec is required"},
      {"design zv --list", 2, "design --list takes no shaper"},
      {"simulate --accel-shaper si-zo", 2, "si-zo: key 'insensitivity' is required"},
      {"sweep --shapers zv,vtol=0.1", 2, "zv: unknown key 'vtol'"},
      {"sweep --shapers zv,,ei", 2, "empty entry"},
      {"design zv --gravity 9.7", 2, "--gravity requires --cable-length"},
  };
  for (const Case& c : bad) {
    const CliRun e = run_cli(c.args);
    EXPECT_EQ(e.exit_code, c.code) << c.args << ": " << e.err;
    EXPECT_TRUE(e.out.empty()) << c.args;
    EXPECT_TRUE(contains(e.err, c.message)) << c.args << " said: " << e.err;
  }
}

TEST(Cli, NoNegativeZeroInReports) {
  // SI-ZO's overtravel is zero to rounding (about -1e-17 here): printed as 0.000000.
  const CliRun r = run_cli("design si-zo:insensitivity=0.3 --cable-length 5");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(contains(r.out, "overtravel xbar+       0.000000")) << r.out;
  EXPECT_FALSE(contains(r.out, "-0.0000")) << r.out;
}

TEST(Cli, VersionComesFromCMake) {
  const CliRun r = run_cli("--version");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_EQ(r.out, std::string("inshape ") + inshape::kVersion + "\n");
  EXPECT_EQ(std::string(inshape::kVersion),
            std::to_string(inshape::kVersionMajor) + "." + std::to_string(inshape::kVersionMinor) + "." +
                std::to_string(inshape::kVersionPatch));
}

TEST(Cli, DesignListShowsEveryNameAndRange) {
  const CliRun r = run_cli("design --list");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* part : {"2hump_ei", "estop", "same", "zvdn[:n=...]", "si-zo[:insensitivity=...,vtol=...,n=...,damping_lo=...,damping_hi=...]", "zv-zo[:fit]", "@FILE", "um-si",
                           "an integer in [0, 40]", "in (0, 2)", "required", "default 0.05"})
    EXPECT_TRUE(contains(r.out, part)) << part;
  const CliRun j = run_cli("design --list --json");
  ASSERT_EQ(j.exit_code, 0) << j.err;
  const auto list = nlohmann::json::parse(j.out)["shapers"];
  EXPECT_GE(list.size(), 20u);
  EXPECT_EQ(list[0]["name"], "unshaped");
}

TEST(Cli, DesignJsonReadsBackAsFile) {
  // design --json -> @FILE round trip: the same impulses, in seconds; simulate and sweep take it.
  const std::string file = testing::TempDir() + "inshape_sizo_" + std::to_string(getpid()) + ".json";
  CliRun r = run_cli("design si-zo:insensitivity=0.2 --cable-length 5 --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::ofstream(file) << r.out;
  const auto original = nlohmann::json::parse(r.out);
  EXPECT_EQ(original["times_unit"], "s");
  CliRun back = run_cli("design @" + file + " --cable-length 5 --json");
  ASSERT_EQ(back.exit_code, 0) << back.err;
  const auto read = nlohmann::json::parse(back.out);
  EXPECT_EQ(read["amplitudes"], original["amplitudes"]);
  EXPECT_EQ(read["times"], original["times"]);
  EXPECT_EQ(read["family"], "@FILE");
  EXPECT_NEAR(read["normalized_overtravel"].get<double>(), 0.0, 1e-9);

  r = run_cli("simulate --cable-length 5 --accel-shaper zv --decel-shaper @" + file + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const CliRun direct = run_cli("simulate --cable-length 5 --accel-shaper zv --decel-shaper si-zo:insensitivity=0.2 --json");
  ASSERT_EQ(direct.exit_code, 0) << direct.err;
  EXPECT_EQ(nlohmann::json::parse(r.out), nlohmann::json::parse(direct.out));
  // Zero overtravel: the trolley stops where the unshaped command stops (ramp 0.5 s: V Tr / 2).
  EXPECT_NEAR(nlohmann::json::parse(r.out)["trolley_overtravel_final"].get<double>(), 0.35 * 0.5 / 2, 1e-6);

  r = run_cli("sweep --ramp-times 0:1:2 --shapers 'unshaped,si-zo:insensitivity=0.2,n=auto,@" + file + "' --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto rows = nlohmann::json::parse(r.out)["rows"];
  ASSERT_EQ(rows.size(), 6u);
  EXPECT_EQ(rows[1]["shaper"], "si-zo:insensitivity=0.2,n=auto");
  EXPECT_EQ(rows[1]["trolley_overtravel_final"], rows[2]["trolley_overtravel_final"]);

  // times in periods retune to the mode they are applied to.
  std::ofstream(file) << R"({"amplitudes": [0.5, 0.5], "times": [0, 0.5], "times_unit": "periods"})";
  r = run_cli("design @" + file + " --period 4 --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_DOUBLE_EQ(nlohmann::json::parse(r.out)["times"][1].get<double>(), 2.0);
  std::ofstream(file) << R"({"amplitudes": [0.5, 0.5], "times": [0, 0.5]})";
  r = run_cli("design @" + file);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(contains(r.err, "\"times_unit\" must state the unit")) << r.err;
  std::remove(file.c_str());
}

// `inshape shape` and the output files of every subcommand: tests/test_cli_shape.cpp.

TEST(Cli, ErrorsGoToStderrWithExitCodes) {
  const Case cases[] = {
      {"design zz", 2, "unknown shaper 'zz'; known shapers: unshaped, zv,"},
      {"design zv --damping 1.2", 2, "--damping: must be a number in [0, 1), got 1.2"},
      {"design zv --frequency -1", 2, "--frequency: must be a finite number > 0, got -1"},
      {"design zv --frequency 1 --period 2", 2, "excludes"},
      {"design zv --frequency abc", 2, "--frequency"},
      {"design ei --vtol 1.5", 2, "--vtol: must be a number in (0, 1), got 1.5"},
      {"design ei3 --damping 0.25", 1, "damping ratio <= 0.2"},
      {"design ei2 --damping 0.3 --vtol 0.1", 1, "could not solve the 2-hump EI conditions"},
      {"design zvdn --n -2", 2, "--n (zvdn's key n) must be an integer in [0, 40], got -2"},
      {"analyze --amplitudes 1,x --times 0,1", 2, "--amplitudes element 2: 'x' is not a number"},
      {"analyze --amplitudes 1,1 --times 0,1,2", 2, "2 amplitudes but 3 times"},
      {"analyze --amplitudes 1,1 --times 0,nan", 2, "must be a finite number"},
      {"analyze --amplitudes 1,1 --times 1,0", 2, "non-decreasing"},
      {"analyze --amplitudes 1,-1 --times 0,1", 2, "must not sum to zero"},
      {"analyze --amplitudes 1 --times 0 --curve 2:1:10", 2, "HI (1) must exceed LO (2)"},
      {"analyze --times 0", 2, "--amplitudes is required"},
      {"", 2, "subcommand"},
      {"design si-zo", 2, "si-zo: key 'insensitivity' is required"},
      {"design si --insensitivity 0.4 --n 3", 1, "needs at least 4 impulses"},
      {"design multi --spec /nonexistent.json", 2, "cannot read '/nonexistent.json'"},
      {"design zv-zo --fit --damping 0.35", 1, "covers damping ratio <= 0.3, got 0.35; beyond it use the solver: the spec zv-zo without fit"},
      {"shape --input /nonexistent.csv --output - --sample-time 0.01 --cable-length 5", 2, "cannot read '/nonexistent.csv'"},
      {"shape --input - --output - --sample-time 0 --cable-length 5 < /dev/null", 2, "--sample-time: must be a finite number > 0, got 0"},
      {"shape --input /dev/null --output /nonexistent-dir/x.csv --sample-time 0.01 --frequency 1", 2, "empty input"},
      {"design zv --frequency nan", 2, "--frequency: must be a finite number > 0, got 'nan'"},
      {"design zv --frequency 0", 2, "--frequency: must be a finite number > 0, got 0"},
      {"design zv --damping inf", 2, "--damping: must be a number in [0, 1), got 'inf'"},
      {"design zv --period -3", 2, "--period: must be a finite number > 0, got -3"},
      {"design zv --cable-length 0", 2, "--cable-length: must be a finite number > 0, got 0"},
      {"design ei --vtol 0", 2, "--vtol: must be a number in (0, 1), got 0"},
      {"design si-zo --insensitivity 0", 2, "--insensitivity (si-zo's key insensitivity) must be in (0, 2), got 0"},
      {"design si-zo:insensitivity=-0.1", 2, "si-zo: insensitivity must be in (0, 2), got -0.1"},
      {"design si-zo --insensitivity 0.1 --n 1", 2, "--n (si-zo's key n) must be an integer in [2, 40] or auto, got 1"},
      {"design ro --max-overtravel -1", 2, "--max-overtravel (ro's key max_overtravel) must be in [0, 10], got -1"},
      {"design sna --negative 0", 2, "--negative (sna's key negative) must be in (0, 1], got 0"},
      {"analyze --amplitudes '' --times ''", 2, "--amplitudes element 1: '' is not a number"},
      {"analyze --amplitudes 1,2 --times 0,inf", 2, "must be a finite number"},
      {"design multi --spec /dev/null", 2, "--spec: '/dev/null' is empty"},
      {"simulate --cable-length 0", 2, "--cable-length: must be a finite number > 0, got 0"},
      {"simulate --model foo", 2, "--model must be linear, nonlinear or double"},
      {"simulate --ramp-time -1", 2, "--ramp-time: must be a number in [0, 1e+06], got -1"},
      {"simulate --csv /nonexistent-dir/x.csv", 2, "cannot write '/nonexistent-dir/x.csv'"},
      {"sweep --ramp-times 3:0:4", 2, "HI (0) must exceed LO (3)"},
      {"sweep --shapers zv,bogus", 2, "unknown shaper 'bogus'; known shapers:"},
      {"shape --input - --output - --sample-time 0.01 --period 3 --accel-shaper bogus < /dev/null", 2, "unknown shaper 'bogus'"},
      {"shape --input - --output - --sample-time 0.01 < /dev/null", 2, "--frequency HZ, --period S or --cable-length M"},
      {"shape --input /tmp --output - --sample-time 0.01 --frequency 1", 2, "cannot read '/tmp': is a directory"},
      {"shape --input - --output - --sample-time 0.01 --frequency 1 --input-kind foo < /dev/null", 2, "--input-kind"},
      {"shape --input - --output - --sample-time 0.01 --frequency 1 --on-duplicate foo < /dev/null", 2, "--on-duplicate"},
      {"shape --input - --output - --sample-time 0.01 --frequency 1 --spacing-tolerance 0.5 < /dev/null", 2,
       "--spacing-tolerance: must be a number in (0, 0.5), got 0.5"},
  };
  for (const Case& c : cases) {
    const CliRun r = run_cli(c.args);
    EXPECT_EQ(r.exit_code, c.code) << c.args << ": " << r.err;
    EXPECT_TRUE(r.out.empty()) << c.args << " printed: " << r.out;
    EXPECT_TRUE(contains(r.err, c.message)) << c.args << " said: " << r.err;
  }
}

TEST(CliParse, NumbersListsAndRanges) {
  using namespace inshape::cli;
  EXPECT_EQ(parse_list("1, 2.5,-3,+4e-1", "--x"), (std::vector<double>{1, 2.5, -3, 0.4}));
  EXPECT_THROW(parse_list("1,,2", "--x"), std::invalid_argument);
  EXPECT_THROW(parse_list("1,2,", "--x"), std::invalid_argument);
  EXPECT_THROW(parse_list("", "--x"), std::invalid_argument);
  EXPECT_THROW(parse_list("1e999", "--x"), std::invalid_argument);
  EXPECT_THROW(parse_list("0x10", "--x"), std::invalid_argument);
  const Range r = parse_range("0.5:1.5:11", "--curve");
  EXPECT_EQ(r.lo, 0.5);
  EXPECT_EQ(r.hi, 1.5);
  EXPECT_EQ(r.points, 11);
  EXPECT_THROW(parse_range("0.5:1.5", "--curve"), std::invalid_argument);
  EXPECT_THROW(parse_range("0.5:1.5:2.5", "--curve"), std::invalid_argument);
  EXPECT_THROW(parse_range("0.5:1.5:1", "--curve"), std::invalid_argument);
  EXPECT_THROW(parse_range("a:1.5:10", "--curve"), std::invalid_argument);
}

// Issue 11 rough edges: design --curve, analyze --input, the design spec reader, capped I, tiny
// and huge frequencies, progress only on a terminal.
TEST(Cli, DesignCurveMatchesAnalyzeCurve) {
  CliRun d = run_cli("design zv --curve 0.5:1.5:11 --json");
  ASSERT_EQ(d.exit_code, 0) << d.err;
  const auto dj = nlohmann::json::parse(d.out);
  CliRun a = run_cli("analyze --amplitudes 0.5,0.5 --times 0,0.5 --curve 0.5:1.5:11 --json");
  ASSERT_EQ(a.exit_code, 0) << a.err;
  const auto aj = nlohmann::json::parse(a.out);
  ASSERT_EQ(dj["curve"]["vibration"].size(), 11u);
  for (std::size_t i = 0; i < 11; ++i)
    EXPECT_NEAR(dj["curve"]["vibration"][i].get<double>(), aj["curve"]["vibration"][i].get<double>(), 1e-12) << i;
  EXPECT_NEAR(dj["curve"]["vibration"][5].get<double>(), 0.0, 1e-12);  // V = 0 at the mode (1 Hz)
  EXPECT_NEAR(dj["curve"]["vibration"][0].get<double>(), std::abs(std::cos(std::numbers::pi * 0.5 * 0.5)), 1e-12);
  const CliRun text = run_cli("design zv --curve 0.5:1.5:3");
  ASSERT_EQ(text.exit_code, 0) << text.err;
  EXPECT_TRUE(contains(text.out, "frequency [Hz]")) << text.out;
  const CliRun bad = run_cli("design zv --curve 1:0.5:3");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_TRUE(contains(bad.err, "--curve")) << bad.err;
}

TEST(Cli, AnalyzeInputFileJsonAndCsv) {
  const std::string dir = testing::TempDir() + "inshape_input_" + std::to_string(getpid());
  CliRun d = run_cli("design zv-zo --json");
  ASSERT_EQ(d.exit_code, 0) << d.err;
  std::ofstream(dir + ".json") << d.out;
  const auto expected = nlohmann::json::parse(d.out);
  CliRun a = run_cli("analyze --input " + dir + ".json --json");
  ASSERT_EQ(a.exit_code, 0) << a.err;
  EXPECT_EQ(nlohmann::json::parse(a.out)["amplitudes"], expected["amplitudes"]);
  // CSV with a BOM, CRLF, a header and a comment; 3000 impulses, beyond what a command line holds
  // comfortably (the two 1/3000 trains make a long positive shaper).
  {
    std::ofstream csv(dir + ".csv", std::ios::binary);
    csv << "\xEF\xBB\xBF" << "amplitude,time\r\n# a comment\r\n";
    csv << std::setprecision(17);
    for (int i = 0; i < 3000; ++i) csv << 1.0 / 3000 << "," << i * 0.001 << "\r\n";
  }
  a = run_cli("analyze --input " + dir + ".csv --json");
  ASSERT_EQ(a.exit_code, 0) << a.err;
  const auto j = nlohmann::json::parse(a.out);
  EXPECT_EQ(j["impulses"], 3000);
  EXPECT_NEAR(j["sum"].get<double>(), 1.0, 1e-9);
  EXPECT_NEAR(j["duration"].get<double>(), 2.999, 1e-12);
  std::ofstream(dir + "_bad.csv") << "amplitude,time\n0.5,0\n0.5,zero\n";
  const std::pair<std::string, std::string> bad[] = {
      {"analyze --input /nonexistent.csv", "--input /nonexistent.csv: cannot read the file"},
      {"analyze --input " + dir + "_bad.csv", "line 3: the time must be a finite number, got 'zero'"},
      {"analyze --input " + dir + ".csv --amplitudes 1 --times 0", "either --amplitudes and --times, or --input"},
      {"analyze --amplitudes 1", "--times is required with --amplitudes"},
      {"analyze", "either --amplitudes and --times, or --input"},
  };
  for (const auto& [args, message] : bad) {
    const CliRun e = run_cli(args);
    EXPECT_EQ(e.exit_code, 2) << args << ": " << e.err;
    EXPECT_TRUE(e.out.empty()) << args;
    EXPECT_TRUE(contains(e.err, message)) << args << " said: " << e.err;
  }
}

TEST(Cli, DesignSpecReaderIsStrict) {
  const std::string spec = testing::TempDir() + "inshape_strict_" + std::to_string(getpid()) + ".json";
  const Case cases[] = {
      {R"({"modes": [{"frequency_hz": 1}], "max_duration_s": 3})", 2, "max_duration_s needs"},
      {R"({"modes": [{"frequency_hz": 1}], "negative_amplitude": 0.5})", 2, "negative_amplitude needs"},
      {R"({"modes": [{"frequency_hz": 1, "gravity": 9.7}]})", 2, "modes[0].gravity: applies to cable_length_m only"},
      {R"({"modes": [{"frequency_hz": 1}], "amplitudes": "bounded", "amplitudes": "positive"})", 2, "duplicate key 'amplitudes'"},
  };
  for (const Case& c : cases) {
    std::ofstream(spec) << c.args;
    const CliRun e = run_cli("design multi --spec - < " + spec);
    EXPECT_EQ(e.exit_code, c.code) << c.args << ": " << e.err;
    EXPECT_TRUE(contains(e.err, c.message)) << c.args << " said: " << e.err;
  }
  // A zv constraint over a damping range, and the same mode again at a damping of that range, design
  // now (they failed: 3 dampings solved, 9 certified; a repeated zero made SLSQP's problem degenerate).
  std::ofstream(spec) << R"({"modes": [{"frequency_hz": 1, "damping_range": [0, 0.1]}, {"frequency_hz": 1}]})";
  const CliRun ok = run_cli("design multi --spec " + spec + " --json");
  ASSERT_EQ(ok.exit_code, 0) << ok.err;
  const nlohmann::json j = nlohmann::json::parse(ok.out);
  EXPECT_TRUE(j["certification"]["certified"].get<bool>());
  EXPECT_EQ(j["impulses"].get<int>(), 4);  // as the range alone: the repeat at its edge adds no zero
  EXPECT_NEAR(j["duration"].get<double>(), 1.503, 1e-3);
}

TEST(Cli, CappedInsensitivityAndExtremeFrequencies) {
  // ZVD on a heavily damped mode (zeta 0.5): its last impulse is K^2 / (1 + K)^2 = 0.02 and the
  // earlier ones decay, so V stays below 5 % up to the search limit (10x the mode): capped.
  CliRun r = run_cli("design zvd --damping 0.5 --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(nlohmann::json::parse(r.out)["insensitivity_5pct"]["upper_capped"].get<bool>());
  r = run_cli("design zvd --damping 0.5");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(contains(r.out, "(capped: V <= vtol up to the search limit")) << r.out;
  const CliRun zv = run_cli("design zv");  // 1 Hz: not capped, no flag
  EXPECT_FALSE(contains(zv.out, "capped")) << zv.out;
  // A 1 MHz mode: the times are 0 and 5e-7 s, printed visibly, not as 0.0000005000.
  const CliRun huge = run_cli("design zv --frequency 1e6");
  ASSERT_EQ(huge.exit_code, 0) << huge.err;
  EXPECT_TRUE(contains(huge.out, "5e-07")) << huge.out;
  const CliRun tiny = run_cli("design zv --frequency 1e-6 --json");
  ASSERT_EQ(tiny.exit_code, 0) << tiny.err;
  EXPECT_NEAR(nlohmann::json::parse(tiny.out)["times"][1].get<double>(), 5e5, 1e-6);
}

TEST(Cli, ProgressOnlyOnATerminal) {
  // Through a pipe (as here) or with --json: nothing on stderr.
  CliRun r = run_cli("sweep --ramp-times 0:1:3 --shapers zv --cable-length 5");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(r.err.empty()) << r.err;
  // On a terminal (script(1) gives the command a pty): the progress line, erased at the end.
  r = inshape_test::run_shell(std::string("script -qec '") + INSHAPE_CLI +
                              " sweep --ramp-times 0:1:3 --shapers zv --cable-length 5' /dev/null");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(contains(r.out, "sweep: runs: 3/3")) << r.out;
  r = inshape_test::run_shell(std::string("script -qec '") + INSHAPE_CLI +
                              " sweep --ramp-times 0:1:3 --shapers zv --cable-length 5 --json' /dev/null");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_FALSE(contains(r.out, "sweep: runs")) << r.out;
}

// Findings A3 (design @FILE reported at 1 Hz, V 231.7 % for an SI-ZO file designed at 5 m), D18
// (zv-zo:fit titled "solved and certified") and E26 (" zv" titled "shaper read from zv").
TEST(Cli, DesignFileAtItsRecordedModeAndTruthfulTitles) {
  const std::string file = testing::TempDir() + "inshape_recorded_" + std::to_string(getpid()) + ".json";
  CliRun r = run_cli("design si-zo:insensitivity=0.2 --cable-length 5 --damping 0.05 --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::ofstream(file) << r.out;
  const auto original = nlohmann::json::parse(r.out);
  // No mode given: the file's frequency_hz and damping, so V at design is what the design reported.
  CliRun back = run_cli("design @" + file + " --json");
  ASSERT_EQ(back.exit_code, 0) << back.err;
  auto j = nlohmann::json::parse(back.out);
  EXPECT_DOUBLE_EQ(j["frequency_hz"].get<double>(), original["frequency_hz"].get<double>());
  EXPECT_DOUBLE_EQ(j["damping"].get<double>(), 0.05);
  EXPECT_NEAR(j["residual_vibration_at_design"].get<double>(), original["residual_vibration_at_design"].get<double>(), 1e-12);
  EXPECT_LE(j["residual_vibration_at_design"].get<double>(), 0.05 + 1e-9);
  // The same as analyze --input FILE, which already did this.
  const CliRun a = run_cli("analyze --input " + file + " --json");
  ASSERT_EQ(a.exit_code, 0) << a.err;
  EXPECT_DOUBLE_EQ(nlohmann::json::parse(a.out)["frequency_hz"].get<double>(), j["frequency_hz"].get<double>());
  // A given mode wins (here 1 Hz: far off the design, V large), and --damping alone keeps the file's frequency.
  j = nlohmann::json::parse(run_cli("design @" + file + " --frequency 1 --json").out);
  EXPECT_DOUBLE_EQ(j["frequency_hz"].get<double>(), 1.0);
  EXPECT_GT(j["residual_vibration_at_design"].get<double>(), 1.0);
  j = nlohmann::json::parse(run_cli("design @" + file + " --damping 0 --json").out);
  EXPECT_DOUBLE_EQ(j["frequency_hz"].get<double>(), original["frequency_hz"].get<double>());
  EXPECT_DOUBLE_EQ(j["damping"].get<double>(), 0.0);
  // Text report: the recorded mode in the header.
  r = run_cli("design @" + file);
  EXPECT_TRUE(contains(r.out, "mode 0.222893 Hz")) << r.out;
  std::remove(file.c_str());

  r = run_cli("design zv-zo:fit");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(contains(r.out, "closed-form Table I fit): mode")) << r.out;
  EXPECT_FALSE(contains(r.out, "solved and certified")) << r.out;
  EXPECT_TRUE(contains(run_cli("design zv-zo").out, "solved and certified"));
  r = run_cli("design ' zv '");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(contains(r.out, "zv (Zero Vibration (Smith 1957")) << r.out;
  EXPECT_FALSE(contains(r.out, "shaper read from")) << r.out;
}

std::string fmt_settle(double s) { return "give --settle " + std::to_string(static_cast<long>(s)) + " or more"; }

// Findings E25 (a 2000 s swing judged over an 80 s window, silently) and E26 (simulate --json did
// not echo the crane).
TEST(Cli, SimulateWarnsOfAShortWindowAndEchoesTheCrane) {
  CliRun r = run_cli("simulate --cable-length 1e6 --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(contains(r.err, "warning: the metrics window after the move ends (49.5 s")) << r.err;
  EXPECT_TRUE(contains(r.err, "fewer than 2")) << r.err;
  const double period = 2 * std::numbers::pi * std::sqrt(1e6 / 9.80665);
  EXPECT_TRUE(contains(r.err, fmt_settle(std::ceil(0.5 + 2 * period)))) << r.err;
  auto j = nlohmann::json::parse(r.out);
  EXPECT_DOUBLE_EQ(j["crane"]["cable_length_m"].get<double>(), 1e6);
  EXPECT_NEAR(j["crane"]["frequency_hz"].get<double>(), 1 / period, 1e-15);
  EXPECT_DOUBLE_EQ(j["crane"]["damping"].get<double>(), 0.0);
  EXPECT_EQ(j["crane"]["model"], "linear");
  // The suggested --settle is enough: no warning, and the window holds two periods.
  r = run_cli("simulate --cable-length 1e6 --settle " + std::to_string(static_cast<long>(std::ceil(0.5 + 2 * period))) + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_FALSE(contains(r.err, "warning")) << r.err;
  // The default crane (5 m, 4.5 s period, 49.5 s window): no warning, and the JSON says its mode.
  r = run_cli("simulate --cable-length 5 --damping 0.02 --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(r.err.empty()) << r.err;
  j = nlohmann::json::parse(r.out);
  EXPECT_NEAR(j["crane"]["frequency_hz"].get<double>(), std::sqrt(9.80665 / 5) / (2 * std::numbers::pi), 1e-12);
  EXPECT_DOUBLE_EQ(j["crane"]["damping"].get<double>(), 0.02);
  EXPECT_DOUBLE_EQ(j["crane"]["stop_at_s"].get<double>(), 30.0);
}
