// Crane options shared by `simulate` and `sweep`.
#pragma once

#include <string>

#include <CLI/CLI.hpp>

#include "inshape/metrics.hpp"

namespace inshape::cli {

struct CraneOptions {
  CraneParameters crane;
  std::string model = "linear";
  double stop_at = 30.0, settle = 50.0, output_period = 0.001;

  void add_to(CLI::App& app);
  Scenario scenario() const;  // validated model name
  Mode design_mode() const;   // the mode shapers are designed for (the low mode for "double")
};

}  // namespace inshape::cli
