// Shared pieces of the subcommands: the mode options and the shaper report output.
#pragma once

#include <optional>
#include <string>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "inshape/analysis.hpp"
#include "inshape/mode.hpp"

namespace inshape::cli {

// --frequency HZ | --period S | --cable-length M, --damping Z, --gravity G.
struct ModeOptions {
  std::optional<double> frequency_hz, period_s, cable_length_m;
  double damping = 0.0;
  double gravity = kStandardGravity;

  void add_to(CLI::App& app);
  Mode mode() const;  // default 1 Hz, so times read in periods
};

nlohmann::json report_json(const ShaperReport& report);
std::string report_text(const ShaperReport& report, const std::string& title);

// A subcommand produces its whole output before anything is printed, so that an error leaves
// stdout empty (main() writes it through output.hpp). `shape` streams instead: it writes its rows
// itself as they are made and emits nothing here.
struct Output {
  std::string text;
};

}  // namespace inshape::cli
