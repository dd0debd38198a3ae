// Issue 11: long runs of `design` (the multi-start) and `simulate` show progress on a terminal, and
// never in a pipe, a file or --json (common.hpp Progress). The terminal is a pseudo-terminal made by
// util-linux `script`, which gives the command one for both stdout and stderr.
#include <cstdlib>
#include <string>

#include <gtest/gtest.h>

#include "cli_run.hpp"

using inshape_test::CliRun;
using inshape_test::contains;
using inshape_test::run_cli;
using inshape_test::run_shell;

namespace {

// A design outside the shipped solution maps (I > 0.8), so the multi-start runs: a second or so.
const std::string kDesign = "design si:insensitivity=0.9";
// A long simulation: 2000 s of output at 1 ms.
const std::string kSimulate = "simulate --settle 2000";

bool have_script() { return run_shell("script -qec true /dev/null > /dev/null").exit_code == 0; }

// The command's terminal output (stdout and stderr together, as a user sees them).
CliRun on_terminal(const std::string& args) {
  return run_shell("script -qec '" + std::string(INSHAPE_CLI) + " " + args + "' /dev/null < /dev/null");
}

}  // namespace

TEST(CliProgress, PipesAndJsonGetNone) {
  for (const std::string& args : {kDesign, kSimulate, kDesign + " --json", kSimulate + " --json"}) {
    const CliRun r = run_cli(args);  // stdout a pipe, stderr a file
    EXPECT_EQ(r.exit_code, 0) << args << ": " << r.err;
    EXPECT_TRUE(r.err.empty()) << args << " wrote on stderr: " << r.err;
    EXPECT_FALSE(contains(r.out, "\r")) << args;
    EXPECT_FALSE(r.out.empty()) << args;
  }
  // stdout a terminal but stderr a pipe: still none (the progress line would land in a log).
  if (have_script()) {
    const CliRun r = run_shell("script -qec '" + std::string(INSHAPE_CLI) + " " + kDesign + " 2>&1 | cat' /dev/null < /dev/null");
    EXPECT_EQ(r.exit_code, 0);
    EXPECT_FALSE(contains(r.out, "impulses, starts:")) << r.out;
  }
}

TEST(CliProgress, TerminalGetsIt) {
  if (!have_script()) GTEST_SKIP() << "no util-linux script(1) for a pseudo-terminal";
  const CliRun d = on_terminal(kDesign);
  EXPECT_EQ(d.exit_code, 0) << d.out;
  // "\r\033[Kdesign: N impulses, starts: k/24", the last one of each count complete, then erased.
  EXPECT_TRUE(contains(d.out, "\r\033[Kdesign: ")) << d.out;
  EXPECT_TRUE(contains(d.out, " impulses, starts: ")) << d.out;
  EXPECT_TRUE(contains(d.out, "/24")) << d.out;
  EXPECT_TRUE(contains(d.out, "certified")) << d.out;  // the report follows
  const CliRun s = on_terminal(kSimulate);
  EXPECT_EQ(s.exit_code, 0) << s.out;
  EXPECT_TRUE(contains(s.out, "\r\033[Ksimulate: simulated time: ")) << s.out;
  EXPECT_TRUE(contains(s.out, "100 %")) << s.out;
  EXPECT_TRUE(contains(s.out, "trolley_overtravel_final")) << s.out;
  // --json on a terminal: no progress either.
  for (const std::string& args : {kDesign + " --json", kSimulate + " --json"}) {
    const CliRun j = on_terminal(args);
    EXPECT_EQ(j.exit_code, 0) << j.out;
    EXPECT_FALSE(contains(j.out, "\r\033[K")) << args << ": " << j.out;
  }
}
