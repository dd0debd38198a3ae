// Runs the `inshape` command through the shell (so tests can redirect: `> /dev/full`, `3>file`).
#pragma once

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

namespace inshape_test {

struct CliRun {
  int exit_code;
  std::string out, err;
};

// `command` through /bin/sh, stdout captured, stderr into a file.
inline CliRun run_shell(const std::string& command) {
  // One file per call and process: ctest runs the tests of a binary in parallel processes.
  static int calls = 0;
  const std::string err_file = testing::TempDir() + "inshape_cli_stderr_" + std::to_string(getpid()) + "_" +
                               std::to_string(++calls) + ".txt";
  const std::string cmd = command + " 2>" + err_file;
  CliRun r{-1, {}, {}};
  FILE* pipe = popen(cmd.c_str(), "r");
  if (!pipe) return r;
  char buf[4096];
  std::size_t n;
  while ((n = fread(buf, 1, sizeof buf, pipe)) > 0) r.out.append(buf, n);
  const int status = pclose(pipe);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream in(err_file);
  std::stringstream ss;
  ss << in.rdbuf();
  r.err = ss.str();
  std::remove(err_file.c_str());
  return r;
}

inline CliRun run_cli(const std::string& args) { return run_shell(std::string(INSHAPE_CLI) + " " + args); }

inline bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

inline std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace inshape_test
