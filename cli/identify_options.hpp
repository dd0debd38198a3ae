// Options shared by `identify` and `recommend --input`: the files, axis, method and band.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "inshape/identify.hpp"
#include "plot.hpp"

namespace inshape::cli {

struct IdentifyArgs {
  std::vector<std::string> inputs;
  std::string signal = "angle", axis = "all", method = "auto", band;
  int modes = 1;
  std::optional<double> start_time, input_exponent;
  std::size_t segment = 0;
  bool skip_bad_rows = false;

  void add_to(CLI::App& app, bool inputs_required);
  // Reads every file, keeps the columns of --axis, runs the identification.
  Identification run() const;
};

nlohmann::json identification_json(const Identification& id);
std::string identification_text(const Identification& id);
// The signal and its fit (free decay) or the PSD with the peaks marked (spectrum), per axis.
std::vector<PlotPanel> identification_panels(const Identification& id, const std::string& signal);

}  // namespace inshape::cli
