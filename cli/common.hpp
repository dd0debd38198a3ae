// Shared pieces of the subcommands: the mode options and the shaper report output.
#pragma once

#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <optional>
#include <string>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <string_view>
#include <utility>
#include <vector>

#include "inshape/analysis.hpp"
#include "inshape/error.hpp"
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
// The CLI's one table of names: a library field (InvalidArgument::field: a FilterConfig member,
// an option struct's member such as RecommendOptions::vtol) -> the option that sets it. main()
// reports every InvalidArgument under its option through it; nullptr for a field no option sets.
const char* option_for(std::string_view field);
// The rows of the table (tests/test_cli_errors.cpp runs a bad value of each filter option).
const std::vector<std::pair<std::string_view, std::string_view>>& option_table();
// e's message with its field named by option_for (the message as it is for a field not in it).
std::string cli_message(const std::invalid_argument& e);
// A library warning or note with each `field` it names shown as its option (error.hpp rename_fields).
std::string cli_text(std::string_view text);
std::vector<std::string> cli_texts(const std::vector<std::string>& texts);

// Runs `f`; an std::invalid_argument it throws comes back prefixed with `option` (a shaper spec
// or a file the option names: "--accel-shaper: unknown shaper 'x'; known shapers: ..."); a message
// that starts with an option name already, or an InvalidArgument whose field the table names, is
// passed on as it is.
template <class F>
auto for_option(const std::string& option, F&& f) -> decltype(f()) {
  try {
    return f();
  } catch (const InvalidArgument& e) {
    if (option_for(e.field) != nullptr) throw;
    // A field that is the whole text the option gave (a shaper spec, a list of them, an operator
    // model's name: its problem quotes the text): the option is its name here.
    const bool whole = e.field == "spec" || e.field == "list" || e.field == "text" || e.field == "operator_model" ||
                       e.field == "family" || e.field == "klipper_shaper" || e.field == "metric";
    throw std::invalid_argument(option + ": " + (whole ? e.problem : std::string(e.what())));
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    if (what.rfind("--", 0) == 0) throw;  // already names its option (this one or, e.g., --output)
    throw std::invalid_argument(option + ": " + what);
  }
}

// The operator filter's options, shared by shape and export (one set of options is one filter
// everywhere): each sets one field of the library's FilterConfig, and the library checks every one
// (validate_filter_config when the filter is built; a bad value is reported under its option by
// option_for). CLI11 checks only that a number is a number.
struct FilterOptions {
  double sample_time = 0.0;
  std::string accel = "zv", decel = "zv-zo", policy = "balanced";
  bool estop = false, clamp = false, no_guard = false;
  double jitter_window = FilterConfig{}.jitter_window_s;
  double dip_return_fraction = FilterConfig{}.dip_return_fraction;
  double guard_reserve = FilterConfig{}.guard_reserve;
  double max_velocity = INFINITY, max_acceleration = INFINITY, max_command = FilterConfig{}.max_command;

  // `accel_required`: export has no default acceleration shaper.
  void add_to(CLI::App& app, bool accel_required);
  // The configuration (shapers parsed once, for `mode`); `command` names the subcommand in the
  // warning about a shaper file recorded for another mode.
  FilterConfig config(const Mode& mode, const std::string& command) const;
};

// --frequency HZ | --period S | --cable-length M, --damping Z, --gravity G.
struct ModeOptions {
  std::optional<double> frequency_hz, period_s, cable_length_m;
  double damping = 0.0;
  double gravity = kStandardGravity;

  // `frequency_help`: what --frequency's absence means for this subcommand.
  std::string frequency_help = "mode frequency [Hz] (default 1, times then read in periods)";

  void add_to(CLI::App& app);
  Mode mode() const;  // default 1 Hz, so times read in periods
  // The mode with no default, for a filter (shape, export): one built for a made-up 1 Hz would be
  // silently wrong for a real crane. `purpose`: "to shape for", "to export the filter for".
  Mode required_mode(const std::string& command, const std::string& purpose) const;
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
