// Shared pieces of the subcommands: the mode options and the shaper report output.
#pragma once

#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <optional>
#include <string>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "inshape/analysis.hpp"
#include "inshape/filter_config.hpp"
#include "inshape/mode.hpp"

namespace inshape::cli {

// CLI11 checks whose messages name the option (CLI11 prefixes its name) and state what is allowed,
// run on the typed text before conversion: `--damping: must be a number in [0, 1), got '1.5'`.
// A whole token as a finite double in the range (an end is strict when *_open; infinite ends are
// written "> lo" / "< hi").
CLI::Validator number_in(double lo, double hi, bool lo_open = false, bool hi_open = false);
inline CLI::Validator positive() { return number_in(0.0, INFINITY, true, true); }
// A whole number in [lo, hi].
CLI::Validator integer_in(long long lo, long long hi);
// Runs `f`; an std::invalid_argument it throws comes back prefixed with `option` (a shaper spec
// or a file the option names: "--accel-shaper: unknown shaper 'x'; known shapers: ..."); a message
// that starts with an option name already is passed on as it is.
template <class F>
auto for_option(const std::string& option, F&& f) -> decltype(f()) {
  try {
    return f();
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    if (what.rfind("--", 0) == 0) throw;  // already names its option (this one or, e.g., --output)
    throw std::invalid_argument(option + ": " + what);
  }
}

// Runs `f`; the filter's ring-bound error (OperatorFilter: "sample period: the shapers span N
// samples ...", also raised through the export's describe) comes back naming --sample-time, the
// option that sets the sample period in shape and export.
template <class F>
auto naming_sample_time(F&& f) -> decltype(f()) {
  try {
    return f();
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what(), prefix = "sample period: ";
    if (what.rfind(prefix, 0) == 0) throw std::invalid_argument("--sample-time: " + what.substr(prefix.size()));
    throw;
  }
}

// The real-time filter's checks of each shaper (DigitalShaper::from: unit gain, at most
// DigitalShaper::kMaxTaps = 64 taps once digitized), one shaper at a time, so that the message
// names --accel-shaper or --decel-shaper (the filter's own message cannot tell which).
void check_filter_shapers(const FilterConfig& config);

// --frequency HZ | --period S | --cable-length M, --damping Z, --gravity G.
struct ModeOptions {
  std::optional<double> frequency_hz, period_s, cable_length_m;
  double damping = 0.0;
  double gravity = kStandardGravity;

  // `frequency_help`: what --frequency's absence means for this subcommand.
  std::string frequency_help = "mode frequency [Hz] (default 1, times then read in periods)";

  void add_to(CLI::App& app);
  Mode mode() const;  // default 1 Hz, so times read in periods
};

// `spec` "@FILE" recording a design mode other than `mode` with times in seconds: a warning on
// stderr (the shaper does not retune; its vibration at `mode` is not what it was designed for).
void warn_if_recorded_mode_differs(const std::string& spec, const Mode& mode, const std::string& command);

// --json output: inshape/report_json.hpp (the library's one builder, shared with the web module).
// --curve LO:HI:N (analyze, design): the sensitivity curve as a text table.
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
  // "\rLABEL: 42 %" for a fraction in [0, 1].
  void fraction(double f);
  // A new label (e.g. the impulse count being tried); shown at the next update.
  void set_label(std::string label) { label_ = std::move(label); }
  bool active() const { return active_; }

 private:
  std::string label_;
  bool active_;
  bool shown_ = false;
  double last_ = -1.0;
  void show(const std::string& text, bool final);
};

// A subcommand produces its whole output before anything is printed, so that an error leaves
// stdout empty (main() writes it through output.hpp). `shape` streams instead: it writes its rows
// itself as they are made and emits nothing here.
struct Output {
  std::string text;
};

}  // namespace inshape::cli
