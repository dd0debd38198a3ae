// Shared pieces of the subcommands: the mode options and the shaper report output.
#pragma once

#include <cstddef>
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

// `spec` "@FILE" recording a design mode other than `mode` with times in seconds: a warning on
// stderr (the shaper does not retune; its vibration at `mode` is not what it was designed for).
void warn_if_recorded_mode_differs(const std::string& spec, const Mode& mode, const std::string& command);

nlohmann::json report_json(const ShaperReport& report);
// --curve LO:HI:N (analyze, design): the sensitivity curve as JSON and as a text table.
nlohmann::json curve_json(const SensitivityCurve& curve);
std::string curve_text(const SensitivityCurve& curve);
std::string report_text(const ShaperReport& report, const std::string& title);

// Progress of a long run on stderr, only when both stdout and stderr are terminals and the output
// is not JSON (a pipe, a file or a --json reader never sees it): "\rLABEL: done/total", at most
// every 0.1 s, erased when the run ends.
class Progress {
 public:
  Progress(std::string label, bool json);
  ~Progress();
  void operator()(std::size_t done, std::size_t total);
  bool active() const { return active_; }

 private:
  std::string label_;
  bool active_;
  bool shown_ = false;
  double last_ = -1.0;
};

// A subcommand produces its whole output before anything is printed, so that an error leaves
// stdout empty (main() writes it through output.hpp). `shape` streams instead: it writes its rows
// itself as they are made and emits nothing here.
struct Output {
  std::string text;
};

}  // namespace inshape::cli
