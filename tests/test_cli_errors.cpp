// Issue 11, "error messages name the option": for every subcommand, bad invocations (an option out
// of range, not a number, missing, an unknown spec key, an empty file, a file holding only a byte
// order mark, a missing file) must exit non-zero with a message on stderr that names the offending
// option and says what is allowed, print nothing on stdout and write no output file.
#include <sys/stat.h>

#include <filesystem>
#include <set>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "cli_run.hpp"
#include "common.hpp"
#include "inshape/filter_config.hpp"

using inshape_test::CliRun;
using inshape_test::contains;
using inshape_test::run_cli;
using inshape_test::run_shell;

namespace {

struct Case {
  std::string args;     // EMPTY, BOMONLY, CRLF, BOMCRLF: input files; OUT, OUTDIR: outputs that must not appear
  std::string option;   // the option (or key) the message must name
  std::string allowed;  // what the message must say is allowed (a range, the values, what is missing)
};

struct Files {
  std::filesystem::path dir;
  Files() {
    dir = std::filesystem::path(testing::TempDir()) / ("inshape_cli_errors_" + std::to_string(getpid()));
    std::filesystem::create_directories(dir);
    write("nothing.csv", "");
    write("bom.csv", "\xEF\xBB\xBF");
    write("crlf.csv", "t,v\r\n0,0\r\n1,1\r\n");
    write("bomcrlf.csv", "\xEF\xBB\xBFt,v\r\n0,0\r\n0.01,0.1\r\n");
  }
  ~Files() { std::filesystem::remove_all(dir); }
  void write(const std::string& name, const std::string& text) const {
    std::ofstream(dir / name, std::ios::binary) << text;
  }
  std::string out() const { return (dir / "out.csv").string(); }
  std::string outdir() const { return (dir / "outdir").string(); }
  std::string expand(std::string s) const {
    const std::vector<std::pair<std::string, std::string>> names = {
        {"BOMCRLF", (dir / "bomcrlf.csv").string()}, {"BOMONLY", (dir / "bom.csv").string()},
        {"EMPTY", (dir / "nothing.csv").string()},     {"CRLF", (dir / "crlf.csv").string()},
        {"OUTDIR", outdir()},                        {"OUT", out()}};
    for (const auto& [key, value] : names)
      for (std::size_t at = s.find(key); at != std::string::npos; at = s.find(key, at + value.size()))
        s.replace(at, key.size(), value);
    return s;
  }
};

void check(const Files& f, const std::vector<Case>& cases) {
  for (const Case& c : cases) {
    const std::string args = f.expand(c.args);
    const CliRun r = run_cli(args + " < /dev/null");
    EXPECT_NE(r.exit_code, 0) << args;
    EXPECT_NE(r.exit_code, -1) << args << ": the command did not exit normally";
    EXPECT_TRUE(r.out.empty()) << args << " printed on stdout: " << r.out;
    EXPECT_TRUE(contains(r.err, c.option)) << args << "\n  does not name " << c.option << ": " << r.err;
    EXPECT_TRUE(contains(r.err, c.allowed)) << args << "\n  does not say '" << c.allowed << "': " << r.err;
    EXPECT_FALSE(std::filesystem::exists(f.out())) << args << " wrote " << f.out();
    EXPECT_FALSE(std::filesystem::exists(f.outdir())) << args << " created " << f.outdir();
    std::filesystem::remove_all(f.out());
    std::filesystem::remove_all(f.outdir());
  }
}

}  // namespace

TEST(CliErrors, Design) {
  const Files f;
  check(f, {
      {"design zv --damping 1.5", "--damping", "[0, 1)"},
      {"design zv --damping abc", "--damping", "number"},
      {"design zv --damping -0.1", "--damping", "[0, 1)"},
      {"design zv --frequency 0", "--frequency", "> 0"},
      {"design zv --frequency abc", "--frequency", "number"},
      {"design zv --period -1", "--period", "> 0"},
      {"design zv --cable-length 0", "--cable-length", "> 0"},
      {"design zv --cable-length 5 --gravity 0", "--gravity", "> 0"},
      {"design zv --gravity 9.8", "--gravity", "--cable-length"},
      {"design ei --vtol 2", "--vtol", "(0, 1)"},
      {"design ei --vtol x", "--vtol", "number"},
      {"design zv --vtol 2", "--vtol", "(0, 1)"},
      {"design si-zo --insensitivity 5", "--insensitivity", "(0, 2)"},
      {"design si-zo --insensitivity x", "--insensitivity", "number"},
      {"design si-zo --insensitivity 0.3 --n 0", "--n", "[2, 40]"},
      {"design si-zo --insensitivity 0.3 --n x", "--n", "[2, 40]"},
      {"design si-zo --insensitivity 0.3 --n 2.5", "--n", "[2, 40]"},
      {"design sna --negative 3", "--negative", "(0, 1]"},
      {"design ro --max-overtravel 20", "--max-overtravel", "[0, 10]"},
      {"design si-zo", "insensitivity", "required"},
      {"design si-zo:insensitivity=0.3,bogus=1", "bogus", "keys of 'si-zo'"},
      {"design si-zo:insensitivity=0.3,n=0", "n", "[2, 40]"},
      {"design bogus", "bogus", "known shapers"},
      {"design zv --curve 1:2", "--curve", "LO:HI:N"},
      {"design zv --curve 1:2:1", "--curve", "[2, 10000000]"},
      {"design zv --curve a:2:5", "--curve", "number"},
      {"design multi", "--spec", "required"},
      {"design multi --spec EMPTY", "--spec", "JSON"},
      {"design multi --spec BOMONLY", "--spec", "JSON"},
      {"design multi --spec /nonexistent.json", "--spec", "cannot read"},
      {"design zv --spec x.json", "--spec", "multi"},
      {"design zv --n 3", "--n", "keys"},
      {"design zv --bogus", "--bogus", "not expected"},
      {"design zv --frequency 1e400", "--frequency", "number"},
      // Finding C6: a denormal frequency used to reach the shaper ("time of impulse 1 ... -nan").
      {"design zv --frequency 5e-324", "--frequency", "[1e-12, 1e+12]"},
      {"design zv --frequency 1e308", "--frequency", "[1e-12, 1e+12]"},
      {"design zv --period 1e-13", "--period", "[1e-12, 1e+12]"},
      {"design zv --cable-length 1e30", "--cable-length", "outside [1e-12, 1e+12] Hz"},
      {"simulate --cable-length 1e30", "--cable-length", "outside [1e-12, 1e+12] Hz"},
      {"design zv --damping ''", "--damping", "number"},
  });
}

// Finding C10: a spec mode out of range exits 2 (bad input) naming its key, not "violated by infx
// its tolerance" (exit 1, a failed design).
TEST(CliErrors, DesignSpecModeOutOfRange) {
  const Files f;
  f.write("f308.json", R"({"modes":[{"frequency_hz":1e308}]})");
  f.write("damp1.json", R"({"modes":[{"frequency_hz":1,"damping":1}]})");
  const std::string dir = f.dir.string();
  check(f, {
      {"design multi --spec " + dir + "/f308.json", "modes[0].frequency_hz", "[1e-12, 1e+12]"},
      {"design multi --spec " + dir + "/damp1.json", "modes[0].damping", "[0, 1)"},
  });
  const CliRun r = run_shell("cat " + dir + "/f308.json | " + std::string(INSHAPE_CLI) + " design multi --spec -");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_TRUE(contains(r.err, "modes[0].frequency_hz")) << r.err;
}

TEST(CliErrors, Analyze) {
  const Files f;
  check(f, {
      {"analyze --amplitudes 1,1 --times 0,1 --vtol 0", "--vtol", "(0, 1)"},
      {"analyze --amplitudes 1,1 --times 0,1 --vtol abc", "--vtol", "number"},
      {"analyze --amplitudes 1,x --times 0,1", "--amplitudes", "number"},
      {"analyze --amplitudes 1,1 --times 0,y", "--times", "number"},
      {"analyze --amplitudes 1,1 --times 1,0", "--times", "non-decreasing"},
      {"analyze --amplitudes 1", "--times", "required"},
      {"analyze", "--input", "--amplitudes"},
      {"analyze --input EMPTY", "--input", "empty"},
      {"analyze --input BOMONLY", "--input", "empty"},
      {"analyze --input /nonexistent.csv", "--input", "cannot read"},
      {"analyze --amplitudes 1 --times 0 --damping 1", "--damping", "[0, 1)"},
      {"analyze --amplitudes 1 --times 0 --curve 2:1:5", "--curve", "must exceed"},
      {"analyze --amplitudes 1 --times 0 --frequency -2", "--frequency", "> 0"},
  });
}

TEST(CliErrors, Shape) {
  const Files f;
  check(f, {
      {"shape --input CRLF --output OUT --sample-time 0 --frequency 1", "--sample-time", "> 0"},
      {"shape --input CRLF --output OUT --sample-time 0.01 --frequency 1 --estop --decel-shaper zv-zo", "--estop", "excludes"},
      {"shape --input CRLF --output OUT --sample-time abc --frequency 1", "--sample-time", "number"},
      {"shape --input CRLF --output OUT --sample-time 0.01 --frequency 0", "--frequency", "> 0"},
      {"shape --input CRLF --output OUT --sample-time 0.01 --frequency 1 --damping 2", "--damping", "[0, 1)"},
      {"shape --input CRLF --output OUT --sample-time 0.01", "--frequency", "--period"},
      {"shape --input EMPTY --output OUT --sample-time 0.01 --frequency 1", "--input", "empty"},
      {"shape --input BOMONLY --output OUT --sample-time 0.01 --frequency 1", "--input", "empty"},
      {"shape --input /nonexistent.csv --output OUT --sample-time 0.01 --frequency 1", "--input", "cannot read"},
      {"shape --input CRLF --output OUT --sample-time 0.01 --frequency 1 --accel-shaper bogus", "--accel-shaper", "known shapers"},
      {"shape --input CRLF --output OUT --sample-time 0.01 --frequency 1 --decel-shaper ei:vtol=5", "--decel-shaper", "(0, 1)"},
      {"shape --input CRLF --output OUT --sample-time 0.01 --frequency 1 --accel-shaper zv:bogus=1", "--accel-shaper", "takes no keys"},
      {"shape --input CRLF --output OUT --sample-time 0.01 --frequency 1 --spacing-tolerance 0.7", "--spacing-tolerance", "(0, 0.5)"},
      {"shape --input CRLF --output OUT --sample-time 0.01 --frequency 1 --jitter-window -1", "--jitter-window", "[0"},
      {"shape --input CRLF --output OUT --sample-time 0.01 --frequency 1 --input-kind foo", "--input-kind", "breakpoints"},
      {"shape --input CRLF --output OUT --sample-time 0.01 --frequency 1 --policy foo", "--policy", "balanced"},
      {"shape --output OUT --sample-time 0.01 --frequency 1", "--input", "required"},
      {"shape --input BOMCRLF --output OUT --sample-time 0.01 --frequency 1 --on-duplicate x", "--on-duplicate", "keep-last"},
      {"shape --input BOMCRLF --output OUT --sample-time 0.01 --cable-length 5 --gravity 0", "--gravity", "> 0"},
  });
}

TEST(CliErrors, Simulate) {
  const Files f;
  check(f, {
      {"simulate --cable-length 0", "--cable-length", "> 0"},
      {"simulate --estop --decel-shaper zv-zo", "--estop", "excludes"},
      {"simulate --cable-length x", "--cable-length", "number"},
      {"simulate --gravity -1", "--gravity", "> 0"},
      {"simulate --damping 1", "--damping", "[0, 1)"},
      {"simulate --vmax 0", "--vmax", "> 0"},
      {"simulate --stop-at 0", "--stop-at", "> 0"},
      {"simulate --settle -1", "--settle", "> 0"},
      {"simulate --output-period 0", "--output-period", "> 0"},
      {"simulate --model foo", "--model", "linear"},
      {"simulate --hook-mass 0 --model double", "--hook-mass", "> 0"},
      {"simulate --payload-mass -1 --model double", "--payload-mass", "> 0"},
      {"simulate --rigging-length 0 --model double", "--rigging-length", "> 0"},
      {"simulate --ramp-time -1", "--ramp-time", "[0"},
      {"simulate --ramp-time 40", "--ramp-time", "--stop-at"},
      {"simulate --accel-shaper bogus", "--accel-shaper", "known shapers"},
      {"simulate --decel-shaper zv:n=2", "--decel-shaper", "takes no keys"},
      {"simulate --settle 0.1 --accel-shaper zvd", "--settle", "outlast"},
      {"simulate --csv /nonexistent-dir/x.csv", "--csv", "cannot write"},
      {"simulate --model double --rigging-length x", "--rigging-length", "number"},
  });
}

TEST(CliErrors, Sweep) {
  const Files f;
  check(f, {
      {"sweep --ramp-times 0:3", "--ramp-times", "LO:HI:N"},
      {"sweep --ramp-times -1:3:4", "--ramp-times", ">= 0"},
      {"sweep --ramp-times 0:3:1", "--ramp-times", "[2, 10000000]"},
      {"sweep --shapers zv,bogus", "--shapers", "known shapers"},
      {"sweep --shapers zv,,ei", "--shapers", "empty"},
      {"sweep --cable-length -5", "--cable-length", "> 0"},
      {"sweep --vmax abc", "--vmax", "number"},
      {"sweep --model triple", "--model", "linear"},
      {"sweep --ramp-times 0:40:3", "--ramp-times", "--stop-at"},
      {"sweep --settle 0", "--settle", "> 0"},
  });
}

TEST(CliErrors, Export) {
  const Files f;
  check(f, {
      {"export --format foo --accel-shaper zv --frequency 1 --sample-time 0.01 --output OUTDIR", "--format", "st"},
      {"export --format c --accel-shaper bogus --frequency 1 --sample-time 0.01 --output OUTDIR", "--accel-shaper", "zv"},
      {"export --format c --accel-shaper zv --frequency 1 --sample-time 0 --output OUTDIR", "--sample-time", "> 0"},
      {"export --format c --accel-shaper zv --frequency 1 --sample-time 0.01 --output OUTDIR --damping 3", "--damping", "[0, 1)"},
      {"export --format c --accel-shaper zv --frequency 1 --sample-time 0.01 --output OUTDIR --policy x", "--policy", "balanced"},
      {"export --format c --accel-shaper zv --frequency 1 --sample-time 0.01 --output OUTDIR --jitter-window -1", "--jitter-window", "[0"},
      {"export --format c --accel-shaper zv --frequency 1 --sample-time 0.01 --output OUTDIR --dip-return-fraction 2", "--dip-return-fraction", "[0, 1]"},
      {"export --format c --accel-shaper zv --frequency 1 --sample-time 0.01 --output OUTDIR --max-velocity 0", "--max-velocity", "> 0"},
      {"export --format c --accel-shaper zv --frequency 1 --sample-time 0.01 --output OUTDIR --max-acceleration -1", "--max-acceleration", "> 0"},
      {"export --format c --accel-shaper zv --frequency 1 --sample-time 0.01 --output OUTDIR --max-command -1", "--max-command", "[0, 1e+100]"},
      {"export --format c --accel-shaper zv --frequency 1 --sample-time 0.01 --output OUTDIR --cable-length-range 5", "--cable-length-range", "MIN:MAX"},
      {"export --format c --accel-shaper zv --frequency 1 --sample-time 0.01 --output OUTDIR --frequency-range 2:1", "--frequency-range", "MIN <= MAX"},
      {"export --format c --accel-shaper zv --frequency 1 --sample-time 0.01 --output OUTDIR --clamp", "--clamp: ", "drive limit"},
      {"export --format c --accel-shaper zv --frequency 1 --sample-time 0.01 --output OUTDIR --name '1bad'", "--name", "identifier"},
      {"export --format c --accel-shaper zv --frequency 1 --sample-time 0.01", "--output", "required"},
      {"export --format st --accel-shaper zv --decel-shaper bogus --frequency 1 --sample-time 0.01 --output OUTDIR", "--decel-shaper", "zv"},
      {"export --format c --accel-shaper zv --frequency 1 --sample-time 0.01 --output OUTDIR --period 2", "--period", "excludes"},
  });
}

TEST(CliErrors, Identify) {
  const Files f;
  check(f, {
      {"identify --input EMPTY", "--input", "empty"},
      {"identify --input BOMONLY", "--input", "empty"},
      {"identify --input /nonexistent.csv", "--input", "cannot read"},
      {"identify --input CRLF --modes 0", "--modes", "[1, 8]"},
      {"identify --input CRLF --modes x", "--modes", "[1, 8]"},
      {"identify --input CRLF --band 2:1", "--band", "LO < HI"},
      {"identify --input CRLF --method foo", "--method", "free-decay"},
      {"identify --input CRLF --axis q", "--axis", "x"},
      {"identify --input CRLF --signal q", "--signal", "angle"},
      {"identify --input CRLF --cable-length 0", "--cable-length", "> 0"},
      {"identify --input CRLF --segment -3", "--segment", "integer"},
      {"identify --input CRLF --start abc", "--start", "number"},
      {"identify", "--input", "--cable-length"},
      {"identify --input BOMCRLF --input-exponent x", "--input-exponent", "number"},
      {"identify --input BOMCRLF --gravity 0 --cable-length 5", "--gravity", "> 0"},
  });
}

TEST(CliErrors, Recommend) {
  const Files f;
  check(f, {
      {"recommend --frequency 0", "--frequency", "> 0"},
      {"recommend --frequency 1 --vtol 0", "--vtol", "(0, 1)"},
      {"recommend --frequency 1 --damping 1", "--damping", "[0, 1)"},
      {"recommend --frequency 1 --uncertainty -1", "--uncertainty", "[0, 1)"},
      {"recommend --frequency 1 --max-overtravel -1", "--max-overtravel", ">= 0"},
      {"recommend --frequency 1 --damping-range 0.2:0.1", "--damping-range", "0 <= LO <= HI < 1"},
      {"recommend --frequency 1 --candidates zv,,ei", "--candidates", "empty"},
      {"recommend --frequency 1 --candidates bogus", "--candidates", "known shapers"},
      {"recommend --cable-length 0", "--cable-length", "> 0"},
      {"recommend --cable-length 5:x", "--cable-length", "number"},
      {"recommend", "--input", "--frequency"},
      {"recommend --input EMPTY", "--input", "empty"},
      {"recommend --frequency 1 --plot /nonexistent-dir/x.png", "--plot", "cannot write"},
      {"recommend --frequency 1 --vtol abc", "--vtol", "number"},
      {"recommend --frequency 1 --gravity 0", "--gravity", "> 0"},
  });
}

// 142 cases in all.

// Finding D16: shape requires a mode, so its --help must not promise "default 1"; design's does.
TEST(CliErrors, ShapeHelpSaysTheModeIsRequired) {
  const CliRun shape = run_cli("shape --help");
  EXPECT_EQ(shape.exit_code, 0);
  EXPECT_FALSE(contains(shape.out, "default 1, times then read in periods")) << shape.out;
  EXPECT_TRUE(contains(shape.out, "the mode is required: --frequency, --period or --cable-length")) << shape.out;
  EXPECT_TRUE(contains(run_cli("design --help").out, "default 1, times then read in periods"));
}

// Finding C8: |v| beyond the filter's command range (1e12, FilterConfig::max_command) was held at
// the previous command (all zeros out, exit 0, a status note); now it is an input error naming
// the line and the range, as NaN is, early or after the rows the output already streamed.
TEST(CliErrors, ShapeVelocityBeyondTheCommandRange) {
  const Files f;
  f.write("huge.csv", "t,v\n0,0\n1,1e200\n2,0\n");
  std::string late = "t,v\n";
  for (int i = 0; i < 200; ++i) late += std::to_string(0.01 * i) + "," + (i == 150 ? "-2e12" : "0.1") + "\n";
  f.write("late.csv", late);
  const std::string dir = f.dir.string();
  check(f, {
      {"shape --input " + dir + "/huge.csv --output OUT --sample-time 0.01 --cable-length 5", "huge.csv:3",
       "allowed |v| <= 1e+12"},
      {"shape --input " + dir + "/late.csv --output OUT --sample-time 0.01 --cable-length 5", "late.csv:152",
       "allowed |v| <= 1e+12"},
  });
  // At the limit itself the command is shaped (not held): the output reaches it.
  f.write("edge.csv", "t,v\n0,0\n1,1e12\n2,1e12\n");
  const CliRun r = run_cli("shape --input " + dir + "/edge.csv --output - --sample-time 0.01 --cable-length 5");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(contains(r.out, ",1000000000000\n")) << r.out.substr(r.out.size() > 200 ? r.out.size() - 200 : 0);
}

// The real-time filter's 64-tap limit names the option whose shaper exceeds it (it did not): zvdn
// with n = 40 has 42 impulses, 83 taps once digitized; n = 30 (32 impulses, 63 taps) fits.
TEST(CliErrors, TapLimitNamesTheShaperOption) {
  const Files f;
  check(f, {
      {"shape --input CRLF --output OUT --sample-time 0.01 --cable-length 5 --accel-shaper zvdn:n=40", "--accel-shaper: the digitized shaper has 83 taps", "more than the 64"},
      {"shape --input CRLF --output OUT --sample-time 0.01 --cable-length 5 --decel-shaper zvdn:n=40", "--decel-shaper: the digitized shaper has 83 taps", "more than the 64"},
      {"shape --input CRLF --output OUT --sample-time 0.01 --cable-length 5 --accel-shaper zvdn:n=31", "--accel-shaper", "65 taps, more than the 64"},
      {"export --format c --accel-shaper zvdn:n=40 --sample-time 0.01 --cable-length 5 --output OUTDIR", "--accel-shaper", "more than the 64"},
      {"export --format c --accel-shaper zv --decel-shaper zvdn:n=40 --sample-time 0.01 --cable-length 5 --output OUTDIR", "--decel-shaper", "more than the 64"},
  });
  const CliRun ok = run_cli("shape --input " + (f.dir / "crlf.csv").string() +
                            " --output - --sample-time 0.01 --cable-length 5 --accel-shaper zvdn:n=30");
  EXPECT_EQ(ok.exit_code, 0) << ok.err;
}

// Issue 26: the library reports a bad field under its own name (InvalidArgument::field); the CLI
// names the option through its one table (cli/common.cpp option_table). Every filter field but two
// has an option in it, each option exists in both shape and export, and a bad value of each is
// reported as "--OPTION: ..." (the message starts with it), by the library's check, not a copy.
TEST(CliErrors, FilterFieldsAreReportedUnderTheirOption) {
  std::set<std::string> missing;
  for (const inshape::FilterConfigKey& k : inshape::filter_config_keys())
    if (inshape::cli::option_for(k.name) == nullptr) missing.insert(std::string(k.name));
  // predict: shape prints no predicted stop, an export's code always predicts; max_shaper_duration_s:
  // shape never retunes, an export sizes it from its hoisting range.
  EXPECT_EQ(missing, (std::set<std::string>{"predict", "max_shaper_duration_s"}));
  const CliRun shape_help = run_cli("shape --help"), export_help = run_cli("export --help");
  for (const inshape::FilterConfigKey& k : inshape::filter_config_keys()) {
    const char* option = inshape::cli::option_for(k.name);
    if (option == nullptr || std::string(k.name) == "mode") continue;  // mode: --frequency | --period | --cable-length
    EXPECT_TRUE(contains(shape_help.out, std::string(option) + " ")) << option << " is not a shape option";
    EXPECT_TRUE(contains(export_help.out, std::string(option) + " ")) << option << " is not an export option";
  }
  const Files f;
  struct Bad {
    std::string args, option, allowed;
  };
  const std::vector<Bad> bad = {
      {"--sample-time 0", "--sample-time", "> 0"},
      {"--sample-time 1e-7", "--sample-time", "ring"},
      {"--sample-time abc", "--sample-time", "number"},
      {"--jitter-window 2e4", "--jitter-window", "[0, 10000]"},
      {"--dip-return-fraction 1.5", "--dip-return-fraction", "[0, 1]"},
      {"--guard-reserve -0.1", "--guard-reserve", "[0, 1]"},
      {"--max-command -1", "--max-command", "[0, 1e+100]"},
      {"--max-velocity -1", "--max-velocity", "> 0"},
      {"--max-acceleration 0", "--max-acceleration", "> 0"},
      {"--clamp", "--clamp", "drive limit"},
      {"--policy fast", "--policy", "balanced or paper"},
      {"--accel-shaper zvdn:n=40", "--accel-shaper", "more than the 64"},
      {"--decel-shaper zvdn:n=40", "--decel-shaper", "more than the 64"},
  };
  for (const Bad& b : bad)
    for (const std::string& command : {std::string("shape --input CRLF --output OUT"),
                                       std::string("export --format c --output OUTDIR")}) {
      const std::string args = f.expand(command + " --cable-length 5 " +
                                        (contains(b.args, "--accel-shaper") ? "" : "--accel-shaper zv ") +
                                        (contains(b.args, "--sample-time") ? "" : "--sample-time 0.01 ") + b.args);
      const CliRun r = run_cli(args + " < /dev/null");
      EXPECT_EQ(r.exit_code, 2) << args << ": " << r.err;
      // "inshape: error: --OPTION: ..." (the library's check) or "inshape: --OPTION: ..." (CLI11's).
      const bool starts = r.err.rfind("inshape: error: " + b.option + ": ", 0) == 0 ||
                          r.err.rfind("inshape: " + b.option + ": ", 0) == 0;
      EXPECT_TRUE(starts) << args << "\n  does not start with " << b.option << ": " << r.err;
      EXPECT_TRUE(contains(r.err, b.allowed)) << args << "\n  does not say '" << b.allowed << "': " << r.err;
      EXPECT_FALSE(contains(r.err, "sample_period") || contains(r.err, "_shaper") || contains(r.err, "max_command"))
          << args << " names a library field: " << r.err;
      std::filesystem::remove_all(f.out());
      std::filesystem::remove_all(f.outdir());
    }
}
