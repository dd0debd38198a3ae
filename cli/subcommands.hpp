// Each subcommand registers itself on the app; its callback builds the whole output and hands it
// to `emit`, which main() prints only when the command succeeded.
#pragma once

#include <functional>

#include <CLI/CLI.hpp>

#include "common.hpp"

namespace inshape::cli {

using Emit = std::function<void(Output)>;
void add_design(CLI::App& app, Emit emit);
void add_analyze(CLI::App& app, Emit emit);
void add_shape(CLI::App& app, Emit emit);
void add_simulate(CLI::App& app, Emit emit);
void add_sweep(CLI::App& app, Emit emit);
void add_export(CLI::App& app, Emit emit);
void add_identify(CLI::App& app, Emit emit);    // issue 13
void add_recommend(CLI::App& app, Emit emit);   // issue 13
void add_study(CLI::App& app, Emit emit);       // issue 23

}  // namespace inshape::cli
