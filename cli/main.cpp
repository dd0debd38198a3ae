// The `inshape` command. Exit codes: 0 success; 2 usage or input error; 1 a valid request that
// could not be met (e.g. a design outside a fit's range). Errors go to stderr, nothing to stdout.
#include <cstdio>
#include <iostream>
#include <stdexcept>
#include <string>

#include "inshape/error.hpp"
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
  inshape::cli::add_sweep(app, emit);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "inshape: " << e.what() << "\n";
    return 2;
  } catch (const std::invalid_argument& e) {
    std::cerr << "inshape: error: " << e.what() << "\n";
    return 2;
  } catch (const inshape::DesignError& e) {
    std::cerr << "inshape: design failed: " << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "inshape: failed: " << e.what() << "\n";
    return 1;
  }
  std::fwrite(output.text.data(), 1, output.text.size(), stdout);
  return std::fflush(stdout) == 0 ? 0 : 1;
}
