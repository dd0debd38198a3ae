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
#include "core/detail/from_chars.hpp"
#include "output.hpp"
#include "inshape/filter_export.hpp"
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
    std::string format, name = "inshape_filter", output, length_range, frequency_range, st_test = "portable",
                        plcopen_flavor = "beremiz", precision = "double";
    ModeOptions mode;
    FilterOptions filter;  // as shape's (common.hpp): one set of options is one filter everywhere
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
  cmd->add_option("--precision", args->precision,
                  "with --format c, the real type: double (bit-identical to inshape's filter) or float (velocities, "
                  "amplitudes and rings in float for a single-precision FPU such as the Cortex-M4F; position and "
                  "predicted stop stay double: docs/deploy.md)")
      ->capture_default_str()
      ->check(CLI::IsMember({"double", "float"}));
  args->filter.add_to(*cmd, true);
  args->mode.frequency_help = "mode frequency [Hz] (the mode is required: --frequency, --period or --cable-length)";
  args->mode.add_to(*cmd);
  cmd->add_option("--name", args->name, "C / ST identifier of the generated filter")->capture_default_str();
  cmd->add_option("--output", args->output, "directory for the files (created if missing)")->required();
  auto* lr = cmd->add_option("--cable-length-range", args->length_range,
                              "LMIN:LMAX [m]: hoisting; the filter gets NAME_set_cable_length (C) or a CableLength input (ST) "
                              "and is sized for LMAX");
  cmd->add_option("--frequency-range", args->frequency_range,
                  "FMIN:FMAX [Hz]: the same by frequency (NAME_set_frequency, ST input Frequency)")->excludes(lr);
  cmd->callback([args, emit] {
    const ExportFormat format = export_format_from_name(args->format);
    const StTestBench st_bench = st_test_bench_from_name(args->st_test);
    if (st_bench != StTestBench::kPortable && format != ExportFormat::kStructuredText)
      throw std::invalid_argument(fmt::format("--st-test: only with --format st (got --format {})", args->format));
    const Mode mode = args->mode.required_mode("export", "to export the filter for");
    const FilterConfig config = args->filter.config(mode, "export");
    const std::string decel_label = config.decel_shaper ? args->filter.decel : std::string();
    FilterDescription d;
    if (!args->length_range.empty() || !args->frequency_range.empty()) {
      HoistRange range;
      range.by_cable_length = !args->length_range.empty();
      std::tie(range.min, range.max) = range.by_cable_length
                                           ? parse_range(args->length_range, "--cable-length-range")
                                           : parse_range(args->frequency_range, "--frequency-range");
      range.gravity = args->mode.gravity;
      range.initial = range.by_cable_length ? args->mode.cable_length_m.value_or(0.0) : mode.frequency_hz();
      d = describe_hoisting_filter(config, range, args->name, args->filter.accel, decel_label);
    } else {
      d = describe_filter(config, args->name, args->filter.accel, decel_label);  // validates and digitizes once
    }
    if (args->plcopen_flavor != "beremiz" && format != ExportFormat::kStructuredText)
      throw std::invalid_argument(fmt::format("--plcopen-flavor: only with --format st (got --format {})", args->format));
    d.plcopen_codesys = args->plcopen_flavor == "codesys";
    if (args->precision != "double" && format != ExportFormat::kC)
      throw std::invalid_argument(fmt::format(
          "--precision {}: only with --format c (the Structured Text and JSON exports are double; got --format {})",
          args->precision, args->format));
    d.single_precision = args->precision == "float";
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
