// `inshape design SPEC ...`: the shaper a spec string names (spec.hpp: a family, a numerical
// design, @FILE), or `multi --spec FILE`, with its report; `--list` prints the vocabulary.
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include <fmt/format.h>

#include "common.hpp"
#include "parse.hpp"
#include "inshape/design.hpp"
#include "inshape/families.hpp"
#include "inshape/report_json.hpp"
#include "inshape/shaper_file.hpp"
#include "inshape/spec.hpp"
#include "subcommands.hpp"

namespace inshape::cli {

namespace {

std::string trim_blank(const std::string& s) {
  const auto b = s.find_first_not_of(" \t"), e = s.find_last_not_of(" \t");
  return b == std::string::npos ? std::string() : s.substr(b, e - b + 1);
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
  // Bounded as shaper files are (a spec is a few kB): --spec /dev/zero is refused, not read until
  // memory runs out.
  constexpr std::string_view what = "a design spec";
  if (path == "-") return read_text_bounded(std::cin, "--spec -: stdin", what);  // the spec on stdin
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw std::invalid_argument(fmt::format("--spec: cannot read '{}'", path));
  return read_text_file_bounded(path, fmt::format("--spec {}", path), what);
}

}  // namespace

// The vocabulary, one entry a paragraph: usage, summary, each key with its range.
std::string vocabulary_text() {
  std::string out = "Shaper specs: NAME[:key=value,...] or @FILE (a `design ... --json` output)\n";
  for (const ShaperSpecInfo& info : shaper_vocabulary()) {
    out += fmt::format("\n  {}\n      {}\n", describe_keys(info), info.summary);
    for (const ShaperSpecKey& k : info.keys)
      out += fmt::format("      {:<15} {:<42} {}\n", k.name, describe_key(k), k.summary);
  }
  out += "\n  @FILE\n      a shaper saved by `inshape design ... --json`: amplitudes, times, times_unit \"s\" or \"periods\"\n";
  // The table's other rows: aliases, and the deceleration choices of shape / simulate / export.
  for (const ShaperSpecInfo& row : shaper_registry().rows()) {
    if (row.kind == ShaperSpecKind::kAlias) out += fmt::format("\n  {}\n      {} (an alias: the same keys)\n", row.name, row.summary);
    if (row.kind == ShaperSpecKind::kSameAsAcceleration || row.kind == ShaperSpecKind::kEstop)
      out += fmt::format("\n  {}\n      (a deceleration shaper only) {}\n", row.name, row.summary);
  }
  out += "\n  multi --spec FILE   (design only) a JSON design spec, docs/design-spec.md\n";
  return out;
}

nlohmann::json vocabulary_json() {
  nlohmann::json list = nlohmann::json::array();
  for (const ShaperSpecInfo& info : shaper_vocabulary()) {
    nlohmann::json keys = nlohmann::json::array();
    for (const ShaperSpecKey& k : info.keys)
      keys.push_back({{"name", k.name}, {"summary", k.summary}, {"min", k.min}, {"max", k.max},
                      {"min_open", k.min_open}, {"max_open", k.max_open}, {"integer", k.integer}, {"flag", k.flag},
                      {"automatic", k.automatic},
                      {"default", k.default_value ? nlohmann::json(*k.default_value) : nlohmann::json(nullptr)}});
    list.push_back({{"name", info.name}, {"summary", info.summary}, {"keys", keys}});
  }
  return {{"shapers", list}};
}

void add_design(CLI::App& app, Emit emit) {
  auto* cmd = app.add_subcommand("design", "design a shaper from a spec (NAME[:key=value,...], @FILE; --list) and report it");
  struct Args {
    std::string spec_string;
    ModeOptions mode;
    std::optional<double> vtol, negative, insensitivity, max_overtravel;
    std::optional<std::string> n;  // a count, or `auto` where the key allows it (the numerical designs)
    std::string spec, curve;
    bool fit = false, json = false, list = false;
  };
  auto args = std::make_shared<Args>();
  cmd->add_option("shaper", args->spec_string, "shaper spec, e.g. zv, ei:vtol=0.02, si-zo:insensitivity=0.3, @FILE, "
                                               "or multi (with --spec); --list shows them all");
  args->mode.add_to(*cmd);
  cmd->add_option("--vtol", args->vtol, "vibration tolerance: the spec's vtol key where it has one, and I(Vtol) in the "
                                        "report (default 0.05)")->check(number_in(0, 1, true, true));
  cmd->add_option("--n", args->n, "the spec's n key: zvdn zero derivatives, numerical designs impulses (or auto)");
  // Their ranges are the spec keys' (checked below, per shaper); here: numbers.
  cmd->add_option("--negative", args->negative, "the spec's negative key (sna)")->check(number_in(-INFINITY, INFINITY));
  cmd->add_option("--insensitivity", args->insensitivity, "the spec's insensitivity key (si-zo, si, um-si)")
      ->check(number_in(-INFINITY, INFINITY));
  cmd->add_option("--max-overtravel", args->max_overtravel, "the spec's max_overtravel key (ro)")
      ->check(number_in(-INFINITY, INFINITY));
  cmd->add_option("--spec", args->spec, "multi: JSON design spec file (docs/design-spec.md); '-' reads stdin");
  cmd->add_flag("--fit", args->fit, "zv-zo: the closed-form Table I fit (the spec's fit flag)");
  cmd->add_option("--curve", args->curve, "also the sensitivity curve over LO:HI:N frequencies [Hz] (as analyze)");
  cmd->add_flag("--json", args->json, "print one JSON object");
  cmd->add_flag("--list", args->list, "list every shaper spec with its keys and ranges");
  cmd->callback([cmd, args, emit] {
    if (args->list) {
      if (!args->spec_string.empty()) throw std::invalid_argument("design --list takes no shaper");
      if (!args->curve.empty()) throw std::invalid_argument("design --list: --curve does not apply");
      emit({args->json ? vocabulary_json().dump(2) + "\n" : vocabulary_text()});
      return;
    }
    if (args->spec_string.empty())
      throw std::invalid_argument("design: a shaper spec is required (inshape design --list shows them)");
    // Blanks around the spec are not part of it: " zv" is zv (and its title), not a file "zv".
    std::string spec = trim_blank(args->spec_string);
    Mode mode = args->mode.mode();
    // The multi-start's progress on a terminal (common.hpp Progress: not in --json, not in pipes).
    Progress progress("design", args->json);
    const auto show = [&progress](const DesignProgress& p) {
      progress.set_label(fmt::format("design: {} impulses, starts", p.impulses));
      progress(static_cast<std::size_t>(p.starts_done), static_cast<std::size_t>(p.starts));
    };
    std::optional<ScopedDesignProgress> scoped;
    if (progress.active()) scoped.emplace(show);
    // Parsed before any design runs, so a bad range fails fast.
    const std::optional<Range> range = args->curve.empty() ? std::nullopt : std::optional(parse_range(args->curve, "--curve"));
    const auto curve_of = [range](const Shaper& s, const Mode& m) {
      return range ? std::optional(frequency_sensitivity(s, range->lo, range->hi, range->points, m.damping())) : std::nullopt;
    };
    if (spec == "multi") {
      if (args->spec.empty()) throw std::invalid_argument("design multi: --spec is required");
      for (const auto& [given, option] : {std::pair{args->n.has_value(), "--n"}, {args->negative.has_value(), "--negative"},
                                          {args->insensitivity.has_value(), "--insensitivity"},
                                          {args->max_overtravel.has_value(), "--max-overtravel"}, {args->fit, "--fit"}})
        if (given) throw std::invalid_argument(fmt::format("design multi: {} does not apply (the spec file says it all)", option));
      const DesignSpec ds = for_option("--spec", [&] {
        const std::string text = read_file(args->spec);
        const std::size_t body = text.rfind("\xEF\xBB\xBF", 0) == 0 ? 3 : 0;  // a UTF-8 byte order mark
        if (text.find_first_not_of(" \t\r\n", body) == std::string::npos)
          throw std::invalid_argument(fmt::format("'{}' is empty (expected a JSON design spec, docs/design-spec.md)", args->spec));
        std::vector<std::string> warnings;  // keys under their old names ("impulses", "derivatives")
        DesignSpec parsed = design_spec_from_json(text, &warnings);
        for (const std::string& w : warnings) std::cerr << "inshape design: warning: " << w << "\n";
        return parsed;
      });
      mode = ds.constraints.front().mode;
      const DesignResult result = design(ds);
      const ShaperReport r = report(result.shaper, mode, args->vtol.value_or(0.05));
      const auto curve = curve_of(result.shaper, mode);
      if (args->json) {
        ReportJsonFields fields;
        fields.family = "multi", fields.title = "Design spec from a JSON file", fields.times_unit = "s";
        fields.design = &result;
        fields.normalized_overtravel = result.normalized_overtravel;  // the spec's reference period
        if (curve) fields.curve = &*curve;
        emit({report_json(r, fields) + "\n"});
      } else {
        emit({report_text(r, "multi (Design spec from a JSON file)") + design_text(result) + (curve ? curve_text(*curve) : "")});
      }
      return;
    } else if (!args->spec.empty()) {
      throw std::invalid_argument(fmt::format("design {}: --spec applies to multi only", spec));
    }
    // The options are keys of the spec, so both spellings (--insensitivity 0.3 and
    // si-zo:insensitivity=0.3) mean the same; giving one key both ways is an error.
    const bool is_file = !spec.empty() && spec.front() == '@';
    const ShaperSpecInfo* info = is_file ? nullptr : shaper_registry().find(spec.substr(0, spec.find(':')));
    if (!is_file && !info) shaper_registry().resolve(spec);  // throws: unknown name, with the known ones
    const auto has_key = [&](const char* key) {
      if (!info) return false;
      for (const ShaperSpecKey& k : info->keys)
        if (k.name == key) return true;
      return false;
    };
    const auto add_key = [&](const std::string& item) { spec += (spec.find(':') == std::string::npos ? ":" : ",") + item; };
    const auto option_key = [&](bool given, const char* option, const char* key, const std::string& value) {
      if (!given) return;
      if (info && !value.empty())
        for (const ShaperSpecKey& k : info->keys) {
          if (k.name != key || (k.automatic && value == "auto")) continue;
          const auto bad = [&] {
            return std::invalid_argument(fmt::format("{} ({}'s key {}) must be {}, got {}", option, info->name, key,
                                                     describe_range(k), value));
          };
          double v = 0.0;
          try {
            v = parse_number(value, option);
          } catch (const std::invalid_argument&) {
            throw bad();
          }
          if (!k.accepts(v)) throw bad();
        }
      if (!has_key(key))
        throw std::invalid_argument(fmt::format("design {}: {} does not apply ({})", args->spec_string, option,
                                                info ? (info->keys.empty() ? info->name + " takes no keys"
                                                                           : "its keys: " + describe_keys(*info))
                                                     : std::string("a file shaper takes no keys")));
      add_key(value.empty() ? key : fmt::format("{}={}", key, value));
    };
    if (args->n && trim_blank(*args->n).empty())
      throw std::invalid_argument("--n must be an integer (an impulse count or zvdn's derivatives) or auto, got ''");
    option_key(args->n.has_value(), "--n", "n", args->n.value_or(""));
    option_key(args->negative.has_value(), "--negative", "negative", args->negative ? fmt::format("{}", *args->negative) : "");
    option_key(args->insensitivity.has_value(), "--insensitivity", "insensitivity",
               args->insensitivity ? fmt::format("{}", *args->insensitivity) : "");
    option_key(args->max_overtravel.has_value(), "--max-overtravel", "max_overtravel",
               args->max_overtravel ? fmt::format("{}", *args->max_overtravel) : "");
    option_key(args->fit, "--fit", "fit", "");
    if (args->vtol && has_key("vtol")) option_key(true, "--vtol", "vtol", fmt::format("{}", *args->vtol));
    double report_vtol = args->vtol.value_or(0.05);
    if (info && !args->vtol)
      if (const auto v = shaper_registry().resolve(spec).find("vtol")) report_vtol = *v;
    // @FILE: read once (a FIFO cannot be read twice); a file from `design --json` records its design
    // mode, where it is reported unless a mode is given (as `analyze --input FILE`, finding A3).
    const ParsedShaper parsed = [&] {
      if (!is_file) return parse_shaper_detailed(spec, mode);
      const std::string path = trim_blank(spec.substr(1));
      if (path.empty()) throw std::invalid_argument("shaper spec '@': no file name after '@'");
      std::string text;
      try {
        text = read_shaper_file_text(path);
      } catch (const std::invalid_argument& e) {
        throw std::invalid_argument("@" + std::string(e.what()));  // the reader names the file and why
      }
      const bool mode_given = args->mode.frequency_hz || args->mode.period_s || args->mode.cable_length_m;
      if (!mode_given)
        if (const std::optional<RecordedMode> file = recorded_mode_from_text(text))
          mode = Mode(file->mode.frequency_hz(), cmd->count("--damping") > 0 ? args->mode.damping : file->mode.damping());
      return ParsedShaper{shaper_from_json(text, mode, "@" + path), "@FILE", std::nullopt};
    }();
    const std::string name = parsed.name;
    // zv-zo:fit is the closed form, not the solver the zv-zo entry's summary describes (finding D18).
    const std::string title = info ? spec_report_title(info->name, info->summary, parsed.design ? &*parsed.design : nullptr)
                                   : "shaper read from " + trim_blank(spec.substr(1));
    const ShaperReport r = report(parsed.shaper, mode, report_vtol);
    const auto curve = curve_of(parsed.shaper, mode);
    if (args->json) {
      ReportJsonFields fields = spec_report_fields(spec, name, title, parsed.design ? &*parsed.design : nullptr);
      if (curve) fields.curve = &*curve;
      emit({report_json(r, fields) + "\n"});
    } else {
      std::string out = report_text(r, fmt::format("{} ({})", spec, title));
      if (parsed.design) out += design_text(*parsed.design);
      else if (name == "zv-zo") out += "  source                 closed-form Table I fit (docs/table1.md)\n";
      if (curve) out += curve_text(*curve);
      emit({out});
    }
  });
}

}  // namespace inshape::cli
