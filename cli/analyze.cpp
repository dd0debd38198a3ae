// `inshape analyze --amplitudes ... --times ... | --input FILE`: the report for any shaper typed in
// or saved (JSON from `design --json`, or CSV `amplitude,time`: impulse lists longer than the
// shell's argument limit).
#include <iostream>
#include <sstream>

#include <fmt/format.h>

#include "common.hpp"
#include "inshape/report_json.hpp"
#include "inshape/shaper_file.hpp"
#include "parse.hpp"
#include "subcommands.hpp"

namespace inshape::cli {

void add_analyze(CLI::App& app, std::function<void(Output)> emit) {
  auto* cmd = app.add_subcommand("analyze", "report on a shaper given by its impulses");
  struct Args {
    std::string amplitudes, times, curve, input;
    ModeOptions mode;
    double vtol = 0.05;
    bool json = false;
  };
  auto args = std::make_shared<Args>();
  cmd->add_option("--amplitudes", args->amplitudes, "impulse amplitudes A1,A2,... (with --times)");
  cmd->add_option("--times", args->times, "impulse times T1,T2,... [s], T1 = 0, non-decreasing (with --amplitudes)");
  cmd->add_option("--input", args->input,
                  "the shaper from a file instead ('-': stdin): JSON as `design --json` writes it, or CSV lines amplitude,time [s]");
  args->mode.add_to(*cmd);
  cmd->add_option("--vtol", args->vtol, "vibration tolerance for I(Vtol), 0 < V < 1")
      ->capture_default_str()
      ->check(number_in(0, 1, true, true));
  cmd->add_option("--curve", args->curve, "also the sensitivity curve over LO:HI:N frequencies [Hz]");
  cmd->add_flag("--json", args->json, "print one JSON object");
  cmd->callback([cmd, args, emit] {
    Mode mode = args->mode.mode();
    // The file (or stdin for '-') is read once: a FIFO or a pipe cannot be read twice.
    std::string text;
    const std::string source = args->input == "-" ? std::string("stdin") : args->input;
    if (cmd->count("--input") > 0) {
      if (args->input == "-") {
        try {
          text = read_text_bounded(std::cin, "stdin");
        } catch (const std::invalid_argument& e) {
          throw std::invalid_argument(fmt::format("--input {}", e.what()));
        }
      } else {
        try {
          text = read_shaper_file_text(args->input);
        } catch (const std::invalid_argument& e) {
          throw std::invalid_argument(fmt::format("--input {}", e.what()));
        }
      }
    }
    // A shaper file from `design --json` records its design mode: analysed there unless a mode is given.
    const bool mode_given = args->mode.frequency_hz || args->mode.period_s || args->mode.cable_length_m;
    if (!mode_given && cmd->count("--input") > 0)
      if (const std::optional<RecordedMode> file = recorded_mode_from_text(text))
        mode = Mode(file->mode.frequency_hz(), cmd->count("--damping") > 0 ? args->mode.damping : file->mode.damping());
    const bool has_a = cmd->count("--amplitudes") > 0, has_t = cmd->count("--times") > 0;
    const bool listed = has_a || has_t;
    if (listed == (cmd->count("--input") > 0))
      throw std::invalid_argument("analyze: give either --amplitudes and --times, or --input FILE");
    if (has_a != has_t)
      throw std::invalid_argument(fmt::format("analyze: {} is required with {}", has_t ? "--amplitudes" : "--times",
                                              has_t ? "--times" : "--amplitudes"));
    const Shaper shaper = listed ? [&] {
                                     std::vector<double> a = parse_list(args->amplitudes, "--amplitudes");  // first: its error first
                                     std::vector<double> t = parse_list(args->times, "--times");
                                     if (a.size() > kMaxShaperFileImpulses)  // the bound of --input's files
                                       throw std::invalid_argument(fmt::format(
                                           "--amplitudes: {} impulses, more than the {} inshape reports on (the cost "
                                           "grows as about impulses^2)", a.size(), kMaxShaperFileImpulses));
                                     try {
                                       return Shaper(std::move(a), std::move(t));
                                     } catch (const std::invalid_argument& e) {  // name the option at fault
                                       const std::string what = e.what();
                                       throw std::invalid_argument(
                                           fmt::format("{}: {}", what.find("time") != std::string::npos ? "--times" : "--amplitudes", what));
                                     }
                                   }()
                                 : [&] {
                                     try {
                                       return shaper_from_text(text, mode, source);
                                     } catch (const std::invalid_argument& e) {
                                       throw std::invalid_argument(fmt::format("--input {}", e.what()));
                                     }
                                   }();
    const ShaperReport r = report(shaper, mode, args->vtol);
    std::optional<SensitivityCurve> curve;
    if (!args->curve.empty()) {
      const Range range = parse_range(args->curve, "--curve");
      curve = frequency_sensitivity(shaper, range.lo, range.hi, range.points, mode.damping());
    }
    if (args->json) {
      ReportJsonFields fields;
      fields.family = "custom";
      if (curve) fields.curve = &*curve;
      emit({report_json(r, fields) + "\n"});
      return;
    }
    std::string out = report_text(r, "custom shaper");
    if (curve) out += curve_text(*curve);
    emit({out});
  });
}

}  // namespace inshape::cli
