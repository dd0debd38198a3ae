// `inshape design FAMILY ...`: a shaper from a named family, with its report.
#include <fmt/format.h>

#include "common.hpp"
#include "inshape/families.hpp"
#include "subcommands.hpp"

namespace inshape::cli {

void add_design(CLI::App& app, std::function<void(Output)> emit) {
  auto* cmd = app.add_subcommand("design", "design a shaper from a named family and report it");
  struct Args {
    std::string family;
    ModeOptions mode;
    double vtol = 0.05;
    int n = 2;
    double negative = 0.5;
    bool json = false;
  };
  auto args = std::make_shared<Args>();
  std::string names;
  for (const FamilyInfo& f : families()) names += (names.empty() ? "" : " ") + std::string(f.name);
  cmd->add_option("family", args->family, "shaper family: " + names)->required();
  args->mode.add_to(*cmd);
  cmd->add_option("--vtol", args->vtol, "vibration tolerance for EI-type families and I(Vtol), 0 < V < 1")
      ->capture_default_str();
  cmd->add_option("--n", args->n, "zvdn: number of zero derivatives (0 = ZV, 1 = ZVD, ...)")->capture_default_str();
  cmd->add_option("--negative", args->negative, "sna: negative amplitude N, 0 < N <= 1")->capture_default_str();
  cmd->add_flag("--json", args->json, "print one JSON object");
  cmd->callback([args, emit] {
    const Mode mode = args->mode.mode();
    const FamilyInfo& info = family_info(args->family);
    const Shaper shaper = design_family(args->family, mode, {args->vtol, args->n, args->negative});
    const ShaperReport r = report(shaper, mode, args->vtol);
    if (args->json) {
      nlohmann::json j = report_json(r);
      j["family"] = args->family;
      j["title"] = info.title;
      j["source"] = info.source;
      emit({j.dump(2) + "\n"});
    } else {
      emit({report_text(r, fmt::format("{} ({})", info.name, info.title))});
    }
  });
}

}  // namespace inshape::cli
