// `inshape design NAME ...`: a shaper from a named family (closed forms, families.hpp) or a named
// numerical design (design.hpp), with its report.
#include <fstream>
#include <sstream>

#include <fmt/format.h>

#include "common.hpp"
#include "inshape/design.hpp"
#include "inshape/families.hpp"
#include "subcommands.hpp"

namespace inshape::cli {

namespace {

struct NamedDesign {
  const char* name;
  const char* title;
};
constexpr NamedDesign kDesigns[] = {
    {"zv-zo", "Zero Vibration - Zero Overtravel (seed Section IV-A)"},
    {"si-zo", "Specified Insensitivity - Zero Overtravel (seed Section IV-B)"},
    {"ro", "ZV with reduced overtravel (Vaughan & Singhose 2011)"},
    {"si", "Specified Insensitivity, positive impulses"},
    {"um-si", "Unity-magnitude Specified Insensitivity"},
    {"multi", "Design spec from a JSON file"},
};

bool is_design(const std::string& name) {
  for (const NamedDesign& d : kDesigns)
    if (name == d.name) return true;
  return false;
}

nlohmann::json design_json(const DesignResult& d) {
  nlohmann::json bands = nlohmann::json::array();
  for (const BandReport& b : d.bands)
    bands.push_back({{"frequency_lo_hz", b.frequency_lo_hz}, {"frequency_hi_hz", b.frequency_hi_hz},
                     {"damping_lo", b.damping_lo}, {"damping_hi", b.damping_hi}, {"vtol", b.vtol},
                     {"max_vibration", b.max_vibration}});
  nlohmann::json table = nlohmann::json::array();
  for (const ImpulseCountRow& row : d.impulse_table)
    table.push_back({{"impulses", row.impulses}, {"feasible", row.feasible},
                     {"duration", row.feasible ? nlohmann::json(row.duration_s) : nlohmann::json(nullptr)}});
  return {{"n", d.impulses},
          {"bands", bands},
          {"certification", {{"certified", d.max_constraint_violation <= 1.0},
                             {"max_constraint_violation", d.max_constraint_violation},
                             {"vibration_at_modes", d.vibration_at_modes},
                             {"reference_period_s", d.reference_period_s}}},
          {"solver", {{"algorithm", d.algorithm}, {"status", d.solver_status}, {"starts", d.starts_run},
                      {"certified_starts", d.certified_starts}, {"exchange_rounds", d.exchange_rounds},
                      {"evaluations", d.evaluations}, {"path", d.solver_path}}},
          {"solve_time_s", d.solve_time_s},
          {"impulse_table", table}};
}

std::string design_text(const DesignResult& d) {
  std::string out = fmt::format("  certified              yes (worst constraint at {:.3g} of its tolerance)\n",
                                d.max_constraint_violation);
  for (const BandReport& b : d.bands)
    out += fmt::format("  band [{:.6g}, {:.6g}] Hz  max V {:.6f} (<= {})\n", b.frequency_lo_hz, b.frequency_hi_hz,
                       b.max_vibration, b.vtol);
  out += fmt::format("  solver                 {} ({}), {} start{} ({}), {} certified, {} evaluations, {:.4f} s\n",
                     d.algorithm, d.solver_status, d.starts_run, d.starts_run == 1 ? "" : "s",
                     d.solver_path == "map" ? "solution map" : "multi-start",
                     d.certified_starts, d.evaluations, d.solve_time_s);
  if (d.impulse_table.size() > 1) {
    out += "  impulses vs duration  ";
    for (const ImpulseCountRow& row : d.impulse_table)
      out += row.feasible ? fmt::format(" {}: {:.6g} s", row.impulses, row.duration_s) : fmt::format(" {}: -", row.impulses);
    out += "\n";
  }
  return out;
}

std::string read_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::invalid_argument(fmt::format("--spec: cannot read '{}'", path));
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace

void add_design(CLI::App& app, Emit emit) {
  auto* cmd = app.add_subcommand("design", "design a shaper (a named family or a numerical design) and report it");
  struct Args {
    std::string family;
    ModeOptions mode;
    double vtol = 0.05;
    std::optional<int> n;
    double negative = 0.5;
    std::optional<double> insensitivity, max_overtravel;
    std::string spec;
    bool fit = false, json = false;
  };
  auto args = std::make_shared<Args>();
  std::string names;
  for (const FamilyInfo& f : families()) names += (names.empty() ? "" : " ") + std::string(f.name);
  for (const NamedDesign& d : kDesigns) names += " " + std::string(d.name);
  cmd->add_option("family", args->family, "family or design: " + names)->required();
  args->mode.add_to(*cmd);
  cmd->add_option("--vtol", args->vtol, "vibration tolerance (EI-type, SI designs, I(Vtol)), 0 < V < 1")->capture_default_str();
  cmd->add_option("--n", args->n, "zvdn: zero derivatives (default 2); numerical designs: impulses (default automatic; ro: 3)");
  cmd->add_option("--negative", args->negative, "sna: negative amplitude N, 0 < N <= 1")->capture_default_str();
  cmd->add_option("--insensitivity", args->insensitivity, "si-zo, si, um-si: insensitivity I (band width / frequency)");
  cmd->add_option("--max-overtravel", args->max_overtravel, "ro: largest normalized overtravel xbar+ (ZV: 0.25, ZV-ZO: 0)");
  cmd->add_option("--spec", args->spec, "multi: JSON design spec file (docs/design-spec.md)");
  cmd->add_flag("--fit", args->fit, "zv-zo: the closed-form Table I fit instead of the solver");
  cmd->add_flag("--json", args->json, "print one JSON object");
  cmd->callback([args, emit] {
    const std::string& name = args->family;
    const auto need = [&](const auto& opt, const char* option) {
      if (!opt) throw std::invalid_argument(fmt::format("design {}: {} is required", name, option));
      return *opt;
    };
    if (!is_design(name)) {
      const FamilyInfo& info = family_info(name);
      const Mode mode = args->mode.mode();
      const Shaper shaper = design_family(name, mode, {args->vtol, args->n.value_or(2), args->negative});
      const ShaperReport r = report(shaper, mode, args->vtol);
      if (args->json) {
        nlohmann::json j = report_json(r);
        j["family"] = name, j["title"] = info.title, j["source"] = info.source;
        emit({j.dump(2) + "\n"});
      } else {
        emit({report_text(r, fmt::format("{} ({})", info.name, info.title))});
      }
      return;
    }
    std::string title;
    for (const NamedDesign& d : kDesigns)
      if (name == d.name) title = d.title;
    Mode mode = args->mode.mode();
    const int n = args->n.value_or(0);
    std::optional<DesignResult> result;
    std::optional<Shaper> fitted;
    if (name == "zv-zo") {
      if (args->fit) fitted = zv_zo(mode);
      else if (n != 0 && n != 3) throw std::invalid_argument("design zv-zo: has 3 impulses (--n 3 or leave it out)");
      else result = design_zv_zo(mode);
    } else if (name == "si-zo") {
      result = design_si_zo(mode, need(args->insensitivity, "--insensitivity"), args->vtol, n);
    } else if (name == "ro") {
      result = design_reduced_overtravel(mode, need(args->max_overtravel, "--max-overtravel"), args->n.value_or(3));
    } else if (name == "si") {
      result = design_si(mode, need(args->insensitivity, "--insensitivity"), args->vtol, n);
    } else if (name == "um-si") {
      result = design_um_si(mode, need(args->insensitivity, "--insensitivity"), args->vtol, n);
    } else {  // multi
      const DesignSpec spec = design_spec_from_json(read_file(need(std::optional<std::string>(
          args->spec.empty() ? std::nullopt : std::optional<std::string>(args->spec)), "--spec")));
      mode = spec.constraints.front().mode;
      result = design(spec);
    }
    const Shaper& shaper = result ? result->shaper : *fitted;
    const ShaperReport r = report(shaper, mode, args->vtol);
    if (args->json) {
      nlohmann::json j = report_json(r);
      j["family"] = name, j["title"] = title;
      if (result) {
        j.update(design_json(*result));
        j["normalized_overtravel"] = result->normalized_overtravel;  // multi: the spec's reference period
      } else {
        j["source"] = "Table I fit (docs/table1.md)";
      }
      emit({j.dump(2) + "\n"});
    } else {
      std::string out = report_text(r, fmt::format("{} ({})", name, title));
      out += result ? design_text(*result) : "  source                 closed-form Table I fit (docs/table1.md)\n";
      emit({out});
    }
  });
}

}  // namespace inshape::cli
