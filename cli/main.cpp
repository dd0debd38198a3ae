// The `inshape` command. Exit codes: 0 success; 2 usage or input error; 1 a valid request that
// could not be met (e.g. a design outside a fit's range, a failed write). Errors go to stderr, nothing to
// stdout.
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <stdexcept>
#include <string>

#include "inshape/error.hpp"
#include "common.hpp"
#include "output.hpp"
#include "inshape/version.hpp"
#include "subcommands.hpp"

int main(int argc, char** argv) {
  CLI::App app{"inshape: input shapers for flexible machines, with Zero Overtravel shapers"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("inshape ") + inshape::kVersion);
  inshape::cli::Output output;
  auto emit = [&output](inshape::cli::Output o) { output = std::move(o); };
  inshape::cli::add_design(app, emit);
  inshape::cli::add_analyze(app, emit);
  inshape::cli::add_shape(app, emit);
  inshape::cli::add_simulate(app, emit);
  inshape::cli::add_export(app, emit);
  inshape::cli::add_sweep(app, emit);
  inshape::cli::add_identify(app, emit);
  inshape::cli::add_recommend(app, emit);
  inshape::cli::add_study(app, emit);  // issue 23
  // Help and version go through std::cout: a failed write there is an error too.
  const auto printed = [](int code) {
    if (std::cout.flush() && std::fflush(stdout) == 0) return code;
    std::cerr << "inshape: failed: cannot write standard output: " << std::strerror(errno) << "\n";
    return 1;
  };
  try {
    app.parse(argc, argv);
    // Every subcommand's stdout goes through the same writer as its files (output.hpp), which
    // reports a failed write (`> /dev/full`, a closed pipe's EPIPE) instead of exiting 0.
    inshape::cli::write_output("-", "", output.text);
  } catch (const CLI::CallForHelp& e) {
    return printed(app.exit(e));
  } catch (const CLI::CallForAllHelp& e) {
    return printed(app.exit(e));
  } catch (const CLI::CallForVersion& e) {
    return printed(app.exit(e));
  } catch (const CLI::ParseError& e) {
    std::cerr << "inshape: " << e.what() << "\n";
    return 2;
  } catch (const std::invalid_argument& e) {
    // A library InvalidArgument names its field; the CLI's table names the option (common.hpp).
    std::cerr << "inshape: error: " << inshape::cli::cli_message(e) << "\n";
    return 2;
  } catch (const inshape::DesignError& e) {
    std::cerr << "inshape: design failed: " << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "inshape: failed: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
