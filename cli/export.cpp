// `inshape export`: the configured operator filter as self-contained C, Structured Text or JSON
// (the library's export.hpp does the work; this parses the options and writes the files).
#include <cmath>
#include <filesystem>
#include <fstream>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include "common.hpp"
#include "inshape/filter_export.hpp"
#include "inshape/filter.hpp"
#include "subcommands.hpp"

namespace inshape::cli {

namespace {

// All files or none: each is written to a temporary beside its target, and only when every one is
// complete are they renamed into place (the temporaries are removed on any failure). Local to this
// subcommand so it does not depend on how the other subcommands write (main's cli/output.hpp can
// replace it on merge).
void write_all(const std::filesystem::path& dir, const std::vector<ExportedFile>& files, std::string& listing) {
  std::vector<std::pair<std::filesystem::path, std::filesystem::path>> done;  // (temporary, target)
  auto cleanup = [&] {
    std::error_code ignored;
    for (const auto& [tmp, target] : done) std::filesystem::remove(tmp, ignored);
  };
  for (const auto& f : files) {
    const std::filesystem::path target = dir / f.filename;
    const std::filesystem::path tmp = target.string() + ".tmp-inshape";
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) {
      cleanup();
      throw std::invalid_argument(fmt::format("--output: cannot write '{}'", target.string()));
    }
    done.emplace_back(tmp, target);
    out << f.contents;
    out.flush();
    if (!out) {
      cleanup();
      throw std::runtime_error(fmt::format("--output: writing '{}' failed", target.string()));
    }
  }
  for (const auto& [tmp, target] : done) {
    std::error_code ec;
    std::filesystem::rename(tmp, target, ec);
    if (ec) {
      cleanup();
      throw std::invalid_argument(fmt::format("--output: cannot write '{}': {}", target.string(), ec.message()));
    }
    listing += target.string() + "\n";
  }
}

}  // namespace

void add_export(CLI::App& app, Emit emit) {
  auto* cmd = app.add_subcommand("export", "write the operator filter as self-contained C, IEC 61131-3 ST or JSON");
  struct Args {
    std::string format, accel, decel, name = "inshape_filter", output, policy = "balanced";
    bool estop = false;
    double sample_time = 0.0, jitter_window = FilterConfig{}.jitter_window_s,
           dip_return_fraction = FilterConfig{}.dip_return_fraction;
    ModeOptions mode;
  };
  auto args = std::make_shared<Args>();
  cmd->add_option("--format", args->format, "c (NAME.h, NAME.c), st (NAME.st, NAME.xml PLCopen) or json (NAME.json)")
      ->required();
  // SHIM (issue 14): shaper names through shaper_from_name until spec strings (parse_shaper) are merged.
  cmd->add_option("--accel-shaper", args->accel, "shaper for accelerating changes: a family (zv, zvd, ei, ...), zv-zo, "
                                                 "si-zo or none")->required();
  auto* decel = cmd->add_option("--decel-shaper", args->decel, "shaper for decelerating changes (dual mode)");
  cmd->add_flag("--estop", args->estop, "dual mode with an unshaped deceleration (E-stop)")->excludes(decel);
  args->mode.add_to(*cmd);
  cmd->add_option("--sample-time", args->sample_time, "the controller's cycle time Ts [s]")->required();
  cmd->add_option("--name", args->name, "C / ST identifier of the generated filter")->capture_default_str();
  cmd->add_option("--output", args->output, "directory for the files (created if missing)")->required();
  cmd->add_option("--policy", args->policy, "dual-mode change policy: balanced or paper")->capture_default_str();
  cmd->add_option("--jitter-window", args->jitter_window, "balanced policy: jitter window [s]")->capture_default_str();
  cmd->add_option("--dip-return-fraction", args->dip_return_fraction, "balanced policy: dip return fraction 0..1")
      ->capture_default_str();
  cmd->callback([args, emit] {
    const ExportFormat format = export_format_from_name(args->format);
    if (!(args->sample_time > 0) || !std::isfinite(args->sample_time))
      throw std::invalid_argument(fmt::format("--sample-time must be a finite number > 0, got {}", args->sample_time));
    if (args->policy != "balanced" && args->policy != "paper")
      throw std::invalid_argument(fmt::format("--policy: '{}' is not balanced or paper", args->policy));
    const Mode mode = args->mode.mode();
    FilterConfig config;
    config.sample_period = args->sample_time;
    config.mode = mode;
    config.accel_shaper = shaper_from_name(args->accel, mode);
    if (!args->decel.empty()) config.decel_shaper = shaper_from_name(args->decel, mode);
    config.estop = args->estop;
    config.policy = args->policy == "paper" ? ChangePolicy::kPaper : ChangePolicy::kBalanced;
    config.jitter_window_s = args->jitter_window;
    config.dip_return_fraction = args->dip_return_fraction;
    const FilterDescription d = describe_filter(config, args->name, args->accel, args->decel);
    const auto files = export_filter(d, format);  // everything generated before anything is written
    std::error_code ec;
    std::filesystem::create_directories(args->output, ec);
    if (ec || !std::filesystem::is_directory(args->output))
      throw std::invalid_argument(fmt::format("--output: cannot create directory '{}'", args->output));
    std::string text;
    write_all(args->output, files, text);
    emit({text});
  });
}

}  // namespace inshape::cli
