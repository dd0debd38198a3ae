// Issue 27, through the command: every file goes through the one output helper (cli/output.hpp),
// --plot included; a read-only target is refused as the shell's `>` refuses it (as an unprivileged
// user: the suite drops to `nobody` with setpriv when it runs as root); streamed rows before an input
// error reach stdout; a number beyond a double in a shaper file names the file and the key; input
// sizes and given impulse counts are bounded; zero-amplitude impulses are neither reported nor
// allowed to move where V is measured.
#include <fcntl.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>

#include <gtest/gtest.h>

#include "cli_run.hpp"

using inshape_test::CliRun;
using inshape_test::contains;
using inshape_test::run_cli;
using inshape_test::run_shell;
using inshape_test::slurp;

namespace {

std::string temp_dir(const std::string& name) {
  std::string templ = testing::TempDir() + "inshape_writes_" + name + "_XXXXXX";
  const char* made = mkdtemp(templ.data());
  EXPECT_NE(made, nullptr);
  chmod(templ.c_str(), 0777);  // writable by `nobody` too (the unprivileged runs)
  return templ;
}

bool is_png(const std::string& bytes) { return bytes.size() > 1000 && bytes.compare(0, 8, "\x89PNG\r\n\x1a\n") == 0; }

bool no_temporaries(const std::string& dir) {
  for (const auto& e : std::filesystem::directory_iterator(dir))
    if (contains(e.path().filename().string(), "inshape-") || contains(e.path().filename().string(), ".tmp-inshape"))
      return false;
  return true;
}

// The quickest command that draws a plot (0.1 s): recommend for a given frequency.
std::string plot_to(const std::string& target) { return "recommend --frequency 1 --plot " + target + " > /dev/null"; }

// The command as an unprivileged user: directly when we are not root, through setpriv (util-linux)
// or runuser as `nobody` when we are. Empty when neither exists (the caller skips).
std::string unprivileged(const std::string& args) {
  const std::string cli = INSHAPE_CLI;
  if (geteuid() != 0) return cli + " " + args;
  if (run_shell("command -v setpriv > /dev/null").exit_code == 0)
    return "setpriv --reuid=nobody --regid=nogroup --clear-groups " + cli + " " + args;
  if (run_shell("command -v runuser > /dev/null").exit_code == 0)
    return "runuser -u nobody -- " + cli + " " + args;
  return {};
}

mode_t mode_of(const std::string& path) {
  struct stat st {};
  EXPECT_EQ(lstat(path.c_str(), &st), 0) << path;
  return st.st_mode;
}

}  // namespace

// cli/plot.cpp wrote PATH.tmp-inshape and renamed it over PATH: a FIFO, a device, a symlink were
// replaced, a 0600 file came back 0644, and a symlink planted at the fixed name was followed.
TEST(CliWrites, PlotGoesThroughTheOutputHelper) {
  const std::string dir = temp_dir("plot");
  // A regular file: replaced whole, its mode kept.
  const std::string file = dir + "/rec.png";
  std::ofstream(file) << "old";
  ASSERT_EQ(chmod(file.c_str(), 0600), 0);
  CliRun r = run_cli(plot_to(file));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(is_png(slurp(file)));
  EXPECT_EQ(mode_of(file) & 07777, 0600u);
  const std::string png = slurp(file);

  // A symlink planted at the old fixed temporary name is never followed (the temporary is
  // mkstemp's, O_EXCL), and the file it points to is untouched.
  const std::string victim = dir + "/victim.txt";
  std::ofstream(victim) << "precious\n";
  std::filesystem::create_symlink(victim, file + ".tmp-inshape");
  r = run_cli(plot_to(file));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(slurp(victim), "precious\n");
  EXPECT_TRUE(std::filesystem::is_symlink(file + ".tmp-inshape"));
  std::filesystem::remove(file + ".tmp-inshape");

  // A symlink: the file it points to gets the plot, the link stays a link.
  const std::string link = dir + "/link.png", target = dir + "/target.png";
  std::ofstream(target) << "old";
  std::filesystem::create_symlink("target.png", link);
  r = run_cli(plot_to(link));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(std::filesystem::is_symlink(link));
  EXPECT_EQ(slurp(target), png);

  // A FIFO: written in place, its reader gets the whole PNG, it stays a FIFO.
  const std::string fifo = dir + "/fifo";
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  std::string received;
  std::thread reader([&] { received = slurp(fifo); });
  r = run_cli(plot_to(fifo));
  if (r.exit_code != 0) close(open(fifo.c_str(), O_WRONLY | O_NONBLOCK));  // release the reader
  reader.join();
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(S_ISFIFO(mode_of(fifo)));
  EXPECT_EQ(received, png);

  // /dev/null stays the device (as root the rename replaced it), /dev/full is a failed write.
  r = run_cli(plot_to("/dev/null"));
  EXPECT_EQ(r.exit_code, 0) << r.err;
  struct stat st {};
  ASSERT_EQ(stat("/dev/null", &st), 0);
  EXPECT_TRUE(S_ISCHR(st.st_mode) && major(st.st_rdev) == 1 && minor(st.st_rdev) == 3) << "/dev/null was replaced";
  r = run_cli(plot_to("/dev/full"));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_TRUE(contains(r.err, "--plot: cannot write '/dev/full': No space left on device")) << r.err;
  ASSERT_EQ(stat("/dev/full", &st), 0);
  EXPECT_TRUE(S_ISCHR(st.st_mode) && major(st.st_rdev) == 1 && minor(st.st_rdev) == 7) << "/dev/full was replaced";
  // A copy of /dev/full (a character device node; only root can make one) is written in place too.
  if (geteuid() == 0) {
    const std::string full = dir + "/full";
    ASSERT_EQ(mknod(full.c_str(), S_IFCHR | 0666, makedev(1, 7)), 0);
    r = run_cli(plot_to(full));
    EXPECT_EQ(r.exit_code, 1) << r.err;
    EXPECT_TRUE(contains(r.err, "No space left on device")) << r.err;
    EXPECT_TRUE(S_ISCHR(mode_of(full))) << "the device node was replaced by a file";
  }
  // identify --plot: the same writer (a free decay of 0.5 Hz).
  {
    std::ofstream f(dir + "/decay.csv");
    f << "t,x\n";
    for (int k = 0; k < 2000; ++k) f << k * 0.01 << "," << std::exp(-0.02 * k * 0.01) * std::cos(3.14159 * k * 0.01) << "\n";
  }
  std::ofstream(dir + "/id.png") << "old";
  ASSERT_EQ(chmod((dir + "/id.png").c_str(), 0640), 0);
  r = run_cli("identify --input " + dir + "/decay.csv --plot " + dir + "/id.png > /dev/null");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(is_png(slurp(dir + "/id.png")));
  EXPECT_EQ(mode_of(dir + "/id.png") & 07777, 0640u);
  EXPECT_TRUE(no_temporaries(dir));
  std::filesystem::remove_all(dir);
}

// A 0444 file: the shell's `>` says "Permission denied" to anyone but root; so does every writer.
TEST(CliWrites, ReadOnlyTargetIsRefusedUnlessRoot) {
  const std::string dir = temp_dir("readonly");
  const std::string csv = dir + "/sim.csv", png = dir + "/rec.png", in = dir + "/cmd.csv";
  std::ofstream(in) << "t,v\n0,0\n1,0.1\n";
  chmod(in.c_str(), 0644);
  const std::string writers[] = {"simulate --csv " + csv + " > /dev/null", plot_to(png),
                                 "shape --input " + in + " --sample-time 0.01 --frequency 0.5 --output " + csv};
  const std::string user = unprivileged("--version > /dev/null");
  if (user.empty()) GTEST_SKIP() << "running as root without setpriv or runuser";
  // As `nobody` the binary must be reachable (a build tree under a 0700 home is not).
  if (run_shell(user).exit_code != 0) GTEST_SKIP() << "the command cannot run as nobody: " << user;
  for (const std::string& args : writers) {
    for (const std::string& path : {csv, png}) {
      std::filesystem::remove(path);
      std::ofstream(path) << "keep me\n";
      ASSERT_EQ(chmod(path.c_str(), 0444), 0);
    }
    const CliRun r = run_shell(unprivileged(args));
    EXPECT_EQ(r.exit_code, 2) << args << ": " << r.err;
    EXPECT_TRUE(contains(r.err, "cannot write '" + dir) && contains(r.err, "': Permission denied")) << args << ": " << r.err;
    EXPECT_EQ(slurp(csv), "keep me\n") << args;
    EXPECT_EQ(slurp(png), "keep me\n") << args;
    EXPECT_TRUE(no_temporaries(dir)) << args;
  }
  // Root may write a read-only file, as with `>`; the mode stays 0444.
  if (geteuid() == 0) {
    const CliRun r = run_cli(writers[0]);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(slurp(csv).substr(0, 4), "t,v,");
    EXPECT_EQ(mode_of(csv) & 07777, 0444u);
  }
  // An unprivileged user can still write a file of its own directory (the bound is the permission,
  // not the mode of the old file alone).
  std::filesystem::remove(csv);
  const CliRun ok = run_shell(unprivileged(writers[0]));
  EXPECT_EQ(ok.exit_code, 0) << ok.err;
  EXPECT_EQ(slurp(csv).substr(0, 4), "t,v,");
  std::filesystem::remove_all(dir);
}

// 2000 good rows then a bad one, streamed to stdout: the rows stay (README), then the error.
TEST(CliWrites, StreamedRowsBeforeAnInputErrorReachStdout) {
  const std::string dir = temp_dir("stream");
  const std::string in = dir + "/log.csv";
  {
    std::ofstream f(in);
    f << "t,v\n";
    for (int k = 0; k < 2000; ++k) f << k << "e-2,0.1\n";
    f << "20,oops\n";
  }
  const std::string shape = "shape --input " + in + " --input-kind samples --sample-time 0.01 --cable-length 5 --output ";
  // What the 2000 good rows give, for comparison: the rows streamed before the error are its start.
  const std::string good = dir + "/good.csv";
  {
    std::ofstream f(good);
    f << slurp(in).substr(0, slurp(in).rfind("20,oops"));
  }
  const CliRun full = run_cli("shape --input " + good + " --input-kind samples --sample-time 0.01 --cable-length 5 --output -");
  ASSERT_EQ(full.exit_code, 0) << full.err;
  const auto lines_of = [](const std::string& text) {
    std::size_t lines = 0;
    for (char c : text) lines += c == '\n';
    return lines;
  };
  for (const std::string& target : {std::string("-"), std::string("/dev/stdout")}) {
    const CliRun r = run_cli(shape + target);
    EXPECT_EQ(r.exit_code, 2) << target;
    EXPECT_TRUE(contains(r.err, ":2002: velocity 'oops' is not a finite number")) << r.err;
    // Header + a row per good sample, the last one held until the next row is read (was 0 rows).
    EXPECT_GE(lines_of(r.out), 2000u) << target;
    EXPECT_EQ(full.out.compare(0, r.out.size(), r.out), 0) << target << ": not the start of the good rows' output";
    EXPECT_EQ(r.out.back(), '\n') << "whole rows only";
  }
  // A regular file is still all or nothing.
  std::ofstream(dir + "/out.csv") << "previous\n";
  const CliRun r = run_cli(shape + dir + "/out.csv");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(slurp(dir + "/out.csv"), "previous\n");
  std::filesystem::remove_all(dir);
}

// `1e400` is no double: exit 2 naming the file and the key, not nlohmann's out_of_range.406.
TEST(CliWrites, NumberBeyondADoubleNamesTheFileAndKey) {
  const std::string dir = temp_dir("overflow");
  const std::string f = dir + "/s.json";
  std::ofstream(f) << "{\n  \"amplitudes\": [0.5,\n    1e400],\n  \"times\": [0, 0.5],\n  \"times_unit\": \"s\"\n}\n";
  for (const std::string& args : {"design @" + f, "analyze --input " + f, "simulate --decel-shaper @" + f}) {
    const CliRun r = run_cli(args);
    EXPECT_EQ(r.exit_code, 2) << args << ": " << r.err;
    EXPECT_TRUE(contains(r.err, f + ": not valid JSON: line 3, key amplitudes[1]: number 1e400 is beyond the range of a double")) << args << ": " << r.err;
    EXPECT_FALSE(contains(r.err, "json.exception")) << r.err;
    EXPECT_TRUE(r.out.empty());
  }
  const std::string spec = dir + "/spec.json";
  std::ofstream(spec) << R"({"modes": [{"frequency_hz": 1e999}]})";
  const CliRun r = run_cli("design multi --spec " + spec);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_TRUE(contains(r.err, "--spec: design_spec: not valid JSON: line 1, key modes[0].frequency_hz: number 1e999 is beyond")) << r.err;
  std::filesystem::remove_all(dir);
}

// design @huge.json (100 000 impulses) took 4 min; a given impulse count ran for minutes unseen.
TEST(CliWrites, InputSizesAndLongDesignsAreBounded) {
  const std::string dir = temp_dir("huge");
  const std::string json = dir + "/huge.json", csv = dir + "/huge.csv";
  {
    std::ofstream j(json), c(csv);
    j << "{\"times_unit\": \"s\", \"amplitudes\": [";
    c << "amplitude,time\n";
    for (int k = 0; k < 100000; ++k) {
      j << (k ? "," : "") << "1e-5";
      c << "1e-5," << k * 1e-3 << "\n";
    }
    j << "], \"times\": [";
    for (int k = 0; k < 100000; ++k) j << (k ? "," : "") << k * 1e-3;
    j << "]}\n";
  }
  const auto t0 = std::chrono::steady_clock::now();
  CliRun r = run_cli("design @" + json);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(contains(r.err, "@" + json + ": \"amplitudes\" has 100000 elements, more than the 10000 impulses a shaper file may hold")) << r.err;
  r = run_cli("analyze --input " + csv);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(contains(r.err, csv + ": line 10002: more than the 10000 impulses")) << r.err;
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_LT(seconds, 10.0) << "refused only after " << seconds << " s";
  // 10 000 impulses (the bound) are reported (spread over 0.1 periods: V is near 1 at once and the
  // insensitivity scan stops there, so this is quick also under the sanitizers).
  {
    std::ofstream c(csv);
    for (int k = 0; k < 10000; ++k) c << "1e-4," << k * 1e-5 << "\n";
  }
  r = run_cli("analyze --input " + csv + " --json");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(contains(r.out, "\"impulses\": 10000")) << r.out.substr(0, 300);
  std::filesystem::remove_all(dir);
}

TEST(CliWrites, GivenImpulseCountIsBoundedInTime) {
  // si-zo with n=30 ran past 120 s: now refused once a start shows the count would exceed the 30 s
  // bound (a start past 2 x 30 s / 24 starts), with the time it would take at least.
  const auto t0 = std::chrono::steady_clock::now();
  const CliRun r = run_cli("design si-zo:insensitivity=0.3,n=30");
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_TRUE(contains(r.err, "design: 30 impulses would take more than 60 s (start 1 of 24 ran past 2.5 s")) << r.err;
  EXPECT_TRUE(contains(r.err, "the search for a given count is bounded at 30 s")) << r.err;
  EXPECT_LT(seconds, 25.0);
  EXPECT_TRUE(r.out.empty());
}

// zv-zo at damping 0.95 "certified" [1, 0, -0] with V = 1.1e-10, measured 3.8 periods late.
TEST(CliWrites, DegenerateZvZoIsRefusedWithItsRange) {
  CliRun r = run_cli("design zv-zo --frequency 1 --damping 0.95");
  EXPECT_EQ(r.exit_code, 1) << r.out;
  EXPECT_TRUE(contains(r.err, "zv-zo: no certified ZV-ZO at damping 0.95")) << r.err;
  EXPECT_TRUE(contains(r.err, "zv-zo is certified for damping ratio in [0, 0.92]")) << r.err;
  EXPECT_TRUE(r.out.empty());
  // At the top of the range it still certifies, every reported impulse acting.
  r = run_cli("design zv-zo --frequency 1 --damping 0.92 --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(contains(r.out, "\"impulses\": 3")) << r.out;
  // V is measured from the last impulse that acts: a zero at the end changes nothing (it gave
  // V = exp(-zeta w 5) ~ 1e-13 for the unshaped step).
  r = run_cli("analyze --amplitudes 1,0 --times 0,5 --frequency 1 --damping 0.9 --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(contains(r.out, "\"residual_vibration_at_design\": 1.0")) << r.out;
}
