// `inshape export`: the configured operator filter as self-contained C, Structured Text or JSON
// (the library's export.hpp does the work; this parses the options and writes the files).
#include <cmath>
#include <filesystem>
#include <memory>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include "common.hpp"
#include "detail/from_chars.hpp"
#include "output.hpp"
#include "inshape/filter_export.hpp"
#include "inshape/spec.hpp"
#include "inshape/filter.hpp"
#include "subcommands.hpp"

namespace inshape::cli {

namespace {

// "A:B" -> (A, B), both finite numbers (the option named in the error).
std::pair<double, double> parse_range(const std::string& text, const char* option) {
  const auto colon = text.find(':');
  auto number = [&](std::string part) {
    while (!part.empty() && (part.front() == ' ' || part.front() == '\t')) part.erase(0, 1);  // as stod allowed
    while (!part.empty() && (part.back() == ' ' || part.back() == '\t')) part.pop_back();
    // from_chars_double, not std::stod: stod throws on an underflow (1e-400), a finite number.
    const char* b = part.data() + (!part.empty() && part[0] == '+' ? 1 : 0);
    double v = 0;
    const auto [ptr, ec] = detail::from_chars_double(b, part.data() + part.size(), v);
    if (part.empty() || ec != std::errc() || ptr != part.data() + part.size() || !std::isfinite(v))
      throw std::invalid_argument(fmt::format("{}: '{}' is not MIN:MAX with two finite numbers", option, text));
    return v;
  };
  if (colon == std::string::npos)
    throw std::invalid_argument(fmt::format("{}: '{}' is not MIN:MAX with two finite numbers", option, text));
  const double lo = number(text.substr(0, colon)), hi = number(text.substr(colon + 1));
  if (!(lo > 0) || !(hi >= lo))
    throw std::invalid_argument(fmt::format("{}: needs 0 < MIN <= MAX, got {}", option, text));
  return {lo, hi};
}

}  // namespace

void add_export(CLI::App& app, Emit emit) {
  auto* cmd = app.add_subcommand("export", "write the operator filter as self-contained C, IEC 61131-3 ST or JSON");
  struct Args {
    std::string format, accel, decel = "zv-zo", name = "inshape_filter", output, policy = "balanced", length_range, frequency_range,
        st_test = "portable", plcopen_flavor = "beremiz";
    bool estop = false, clamp = false;
    double max_velocity = INFINITY, max_acceleration = INFINITY, max_command = FilterConfig{}.max_command;
    double sample_time = 0.0, jitter_window = FilterConfig{}.jitter_window_s,
           dip_return_fraction = FilterConfig{}.dip_return_fraction;
    ModeOptions mode;
  };
  auto args = std::make_shared<Args>();
  cmd->add_option("--format", args->format, "c (NAME.h, NAME.c), st (NAME.st, NAME.xml PLCopen) or json (NAME.json)")
      ->required()
      ->check(CLI::IsMember({"c", "st", "json"}));
  cmd->add_option("--st-test", args->st_test,
                  "with --format st, the test bench: portable (PROGRAM NAME_TEST, IEC 61131-3 subset) or tcunit "
                  "(FB_NAME_Test.st, a TcUnit test suite for TwinCAT)")->capture_default_str();
  cmd->add_option("--plcopen-flavor", args->plcopen_flavor,
                  "with --format st, the ST body in NAME.xml: beremiz (<xhtml:p><![CDATA[...]]>, what Beremiz, "
                  "OpenPLC Editor and CODESYS import) or codesys (<xhtml xmlns=...>, as CODESYS exports)")
      ->capture_default_str()
      ->check(CLI::IsMember({"beremiz", "codesys"}));
  cmd->add_option("--accel-shaper", args->accel, "shaper for accelerating changes: a family (zv, zvd, ei, ...), zv-zo, "
                                                 "si-zo or unshaped")->required();
  // The same defaults and vocabulary as `shape` (issue 21: one set of options is one filter
  // everywhere): a ZV-ZO deceleration unless 'same' (single mode) or --estop.
  auto* decel = cmd->add_option("--decel-shaper", args->decel, "shaper for decelerating changes (dual mode); 'same' "
                                                               "shapes everything with the acceleration shaper, 'estop' is --estop")
                    ->capture_default_str();
  cmd->add_flag("--estop", args->estop, "dual mode with an unshaped deceleration (E-stop)")->excludes(decel);
  args->mode.add_to(*cmd);
  cmd->add_option("--sample-time", args->sample_time, "the controller's cycle time Ts [s]")->required()->check(positive());
  cmd->add_option("--name", args->name, "C / ST identifier of the generated filter")->capture_default_str();
  cmd->add_option("--output", args->output, "directory for the files (created if missing)")->required();
  cmd->add_option("--policy", args->policy, "dual-mode change policy: balanced or paper")->capture_default_str();
  // The filter's ranges (filter.cpp), checked here so that the message names the option.
  cmd->add_option("--jitter-window", args->jitter_window, "balanced policy: jitter window [s]")
      ->capture_default_str()
      ->check(number_in(0, 1e4));
  cmd->add_option("--dip-return-fraction", args->dip_return_fraction, "balanced policy: dip return fraction 0..1")
      ->capture_default_str()
      ->check(number_in(0, 1));
  auto* lr = cmd->add_option("--cable-length-range", args->length_range,
                              "LMIN:LMAX [m]: hoisting; the filter gets NAME_set_cable_length (C) or a CableLength input (ST) "
                              "and is sized for LMAX");
  cmd->add_option("--frequency-range", args->frequency_range,
                  "FMIN:FMAX [Hz]: the same by frequency (NAME_set_frequency, ST input Frequency)")->excludes(lr);
  cmd->add_option("--max-velocity", args->max_velocity, "drive limit on |velocity| (flagged; clamped with --clamp)")
      ->check(positive());
  cmd->add_option("--max-acceleration", args->max_acceleration,
                  "drive limit on |change| / Ts (flagged; clamped with --clamp)")
      ->check(positive());
  cmd->add_flag("--clamp", args->clamp, "clamp the output to --max-velocity / --max-acceleration");
  cmd->add_option("--max-command", args->max_command, "|command| above this is rejected (previous held)")
      ->capture_default_str()
      ->check(number_in(0, 1e100, true, false));
  cmd->callback([args, emit] {
    const ExportFormat format = export_format_from_name(args->format);
    const StTestBench st_bench = st_test_bench_from_name(args->st_test);
    if (st_bench != StTestBench::kPortable && format != ExportFormat::kStructuredText)
      throw std::invalid_argument(fmt::format("--st-test: only with --format st (got --format {})", args->format));
    if (!(args->sample_time > 0) || !std::isfinite(args->sample_time))
      throw std::invalid_argument(fmt::format("--sample-time must be a finite number > 0, got {}", args->sample_time));
    if (args->policy != "balanced" && args->policy != "paper")
      throw std::invalid_argument(fmt::format("--policy: '{}' is not balanced or paper", args->policy));
    const Mode mode = args->mode.mode();
    FilterConfig config;
    config.sample_period = args->sample_time;
    config.mode = mode;
    config.accel_shaper = for_option("--accel-shaper", [&] { return parse_shaper(args->accel, mode); });
    // `same` and `estop` are rows of the shaper table (registry.hpp ShaperSpecKind).
    const ShaperSpecKind decel_kind = args->estop ? ShaperSpecKind::kEstop : for_option("--decel-shaper", [&] {
      return shaper_registry().kind_of(args->decel);
    });
    if (decel_kind == ShaperSpecKind::kShaper)
      config.decel_shaper = for_option("--decel-shaper", [&] { return parse_shaper(args->decel, mode); });
    const std::string decel_label = config.decel_shaper ? args->decel : std::string();
    config.estop = decel_kind == ShaperSpecKind::kEstop;
    check_filter_shapers(config);
    config.policy = args->policy == "paper" ? ChangePolicy::kPaper : ChangePolicy::kBalanced;
    config.jitter_window_s = args->jitter_window;
    config.dip_return_fraction = args->dip_return_fraction;
    config.max_command = args->max_command;
    config.limits.max_velocity = args->max_velocity;
    config.limits.max_acceleration = args->max_acceleration;
    config.limits.clamp = args->clamp;
    if (args->clamp && std::isinf(args->max_velocity) && std::isinf(args->max_acceleration))
      throw std::invalid_argument("--clamp: give --max-velocity and/or --max-acceleration to clamp to");
    FilterDescription d;
    if (!args->length_range.empty() || !args->frequency_range.empty()) {
      HoistRange range;
      range.by_cable_length = !args->length_range.empty();
      std::tie(range.min, range.max) = range.by_cable_length
                                           ? parse_range(args->length_range, "--cable-length-range")
                                           : parse_range(args->frequency_range, "--frequency-range");
      range.gravity = args->mode.gravity;
      range.initial = range.by_cable_length ? args->mode.cable_length_m.value_or(0.0) : mode.frequency_hz();
      d = naming_sample_time([&] { return describe_hoisting_filter(config, range, args->name, args->accel, decel_label); });
    } else {
      d = naming_sample_time([&] { return describe_filter(config, args->name, args->accel, decel_label); });
    }
    if (args->plcopen_flavor != "beremiz" && format != ExportFormat::kStructuredText)
      throw std::invalid_argument(fmt::format("--plcopen-flavor: only with --format st (got --format {})", args->format));
    d.plcopen_codesys = args->plcopen_flavor == "codesys";
    const auto files = export_filter(d, format, st_bench);  // everything generated before anything is written
    std::error_code ec;
    std::filesystem::create_directories(args->output, ec);
    if (ec || !std::filesystem::is_directory(args->output))
      throw std::invalid_argument(fmt::format("--output: cannot create directory '{}'", args->output));
    // All files or none: each goes to a temporary beside its target (output.hpp: special files such
    // as /dev/null or a FIFO are written in place, a symlink's target is replaced); only when every
    // one is complete are they renamed into place. An error before that removes the temporaries.
    std::vector<std::unique_ptr<OutputFile>> outputs;
    std::string text;
    for (const auto& f : files) {
      const std::string target = (std::filesystem::path(args->output) / f.filename).string();
      outputs.push_back(std::make_unique<OutputFile>(target, "--output"));
      outputs.back()->write(f.contents);
      text += target + "\n";
    }
    for (auto& o : outputs) o->commit();
    emit({text});
  });
}

}  // namespace inshape::cli
