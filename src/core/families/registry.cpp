// The core rows of the shaper table (registry.hpp): the classic families, `unshaped`, the ZV-ZO fit,
// Klipper's names of the multi-hump EI, and the deceleration choices `same` and `estop`. Each row
// carries its keys and its factory (as Klipper's shaper_defs.py does); FamilyInfo, design_family()
// and the designer's closed-form starts are views of these rows.
#include <string>
#include <vector>

#include <fmt/format.h>

#include "core/detail/check.hpp"
#include "inshape/families.hpp"
#include "inshape/registry.hpp"

namespace inshape {

namespace {

using Built = ShaperRegistry::Built;
constexpr double kAny = 1.0;  // closed form: any 0 <= zeta < 1

const ShaperSpecKey kVtol{"vtol", "vibration tolerance at the humps / the mode (fraction)", 0.0, 1.0, 0.05, false, true, true};
const ShaperSpecKey kDerivatives{"n", "number of zero derivatives (0: ZV, 1: ZVD, 2: ZVDD)", 0, 40, 2, true};
const ShaperSpecKey kNegative{"negative", "negative amplitude N (1: UM-ZV)", 0.0, 1.0, 0.5, false, true, false};

// One family row: `rank` orders the designer's closed-form starts (the order they have always had:
// the order of the starts changes which of two equally short solutions a design returns).
ShaperSpecInfo family_row(std::string name, std::string title, std::string source, double max_damping,
                          std::vector<ShaperSpecKey> keys, int rank, bool start_with_spec_vtol = false) {
  ShaperSpecInfo row = shaper_row(std::move(name), fmt::format("{} ({})", title, source), std::move(keys));
  row.family = ShaperSpecInfo::Family{std::move(title), std::move(source), max_damping, rank, start_with_spec_vtol};
  return row;
}

template <class F>
ShaperRegistry::Factory shaper_of(F f) {
  return [f](const Mode& mode, const ShaperSpecValues& v) { return Built{f(mode, v), {}}; };
}

ShaperSpecInfo other_row(std::string name, std::string alias_of, ShaperSpecKind kind, std::string summary) {
  ShaperSpecInfo row = shaper_row(std::move(name), std::move(summary));
  row.kind = kind;
  row.alias_of = std::move(alias_of);
  return row;
}

}  // namespace

void register_families(ShaperRegistry& registry) {
  using V = const ShaperSpecValues&;
  registry.add(shaper_row("unshaped", "no shaping: one impulse of 1 at t = 0", {}),
               shaper_of([](const Mode&, V) { return Shaper({{1.0, 0.0}}); }));
  registry.add(family_row("zv", "Zero Vibration", "Smith 1957; Singer & Seering 1990", kAny, {}, 0),
               shaper_of([](const Mode& m, V) { return zv(m); }));
  registry.add(family_row("zvd", "Zero Vibration and Derivative", "Singer & Seering 1990", kAny, {}, 1),
               shaper_of([](const Mode& m, V) { return zvd(m); }));
  registry.add(family_row("zvdd", "ZV and two derivatives", "Singer & Seering 1990", kAny, {}, 6),
               shaper_of([](const Mode& m, V) { return zvdd(m); }));
  // As a start of n impulses it is ZV-D^(n-2) (n impulses: n - 2 derivatives).
  registry.add(family_row("zvdn", "ZV and n derivatives (ZV-D^n)", "Singer & Seering 1990", kAny, {kDerivatives}, 11),
               shaper_of([](const Mode& m, V v) { return zv_dn(m, v.get_int("n")); }));
  registry.add(family_row("mzv", "Modified ZV (3/8 period spacing)", "Singhose, Seering & Singer 1996", kAny, {}, 3),
               shaper_of([](const Mode& m, V) { return mzv(m); }));
  registry.add(family_row("ei", "Extra Insensitive", "Singhose, Seering & Singer 1994", 0.3, {kVtol}, 2, true),
               shaper_of([](const Mode& m, V v) { return ei(m, v.get("vtol")); }));
  registry.add(family_row("ei2", "Two-hump EI", "Singhose, Seering & Singer 1994", 0.3, {kVtol}, 7),
               shaper_of([](const Mode& m, V v) { return ei2(m, v.get("vtol")); }));
  registry.add(family_row("ei3", "Three-hump EI", "Singhose, Seering & Singer 1994", 0.2, {kVtol}, 10),
               shaper_of([](const Mode& m, V v) { return ei3(m, v.get("vtol")); }));
  registry.add(family_row("um-zv", "Unity-magnitude ZV", "Singhose, Singer & Seering 1997", 0.3, {}, 4),
               shaper_of([](const Mode& m, V) { return um_zv(m); }));
  registry.add(family_row("um-zvd", "Unity-magnitude ZVD", "Singhose, Singer & Seering 1997", 0.3, {}, 8),
               shaper_of([](const Mode& m, V) { return um_zvd(m); }));
  registry.add(family_row("um-ei", "Unity-magnitude EI", "Singhose, Singer & Seering 1997", 0.3, {kVtol}, 9),
               shaper_of([](const Mode& m, V v) { return um_ei(m, v.get("vtol")); }));
  registry.add(family_row("sna", "Specified negative amplitude ZV", "Singhose, Biediger, Chen & Mills 2004", 0.3,
                          {kNegative}, 5),
               shaper_of([](const Mode& m, V v) { return sna(m, v.get("negative")); }));
  registry.add(shaper_row("ei2-fit", "two-hump EI, the published V = 5 % curve fit (for comparison; zeta <= 0.3)", {kVtol}),
               shaper_of([](const Mode& m, V v) { return ei2_fit(m, v.get("vtol")); }));
  registry.add(shaper_row("ei3-fit", "three-hump EI, the published V = 5 % curve fit (for comparison; zeta <= 0.2)", {kVtol}),
               shaper_of([](const Mode& m, V v) { return ei3_fit(m, v.get("vtol")); }));
  // Core knows only the closed form of ZV-ZO; inshape::design replaces this entry by one that
  // solves by default (named_designs.hpp register_designs).
  registry.add(shaper_row("zv-zo", "Zero Vibration - Zero Overtravel (seed Section IV-A); here only the Table I fit (zv-zo:fit)",
                {{"fit", "the closed-form Table I fit (docs/table1.md), zeta <= 0.3", 0, 1, 0, true, false, false, true}}),
               [](const Mode& mode, const ShaperSpecValues& v) {
                 if (v.get("fit") != 1.0)
                   throw InvalidArgument("spec", "zv-zo", "zv-zo:fit (inshape::core)",
                                         "zv-zo: solving needs inshape::design (parse_shaper in spec.hpp); "
                                         "inshape::core has only the fit, zv-zo:fit");
                 return Built{zv_zo(mode), {}};
               });
  // Klipper's names (its shaper_defs.py) of the multi-hump EI.
  registry.add(other_row("2hump_ei", "ei2", ShaperSpecKind::kAlias, "Klipper's name of ei2"), nullptr);
  registry.add(other_row("3hump_ei", "ei3", ShaperSpecKind::kAlias, "Klipper's name of ei3"), nullptr);
  // The deceleration choices of a dual-mode filter (seed Section V): no shapers of their own.
  registry.add(other_row("same", "", ShaperSpecKind::kSameAsAcceleration,
                         "the acceleration shaper decelerates too (one mode for every change)"),
               nullptr);
  registry.add(other_row("estop", "", ShaperSpecKind::kEstop,
                         "the deceleration is left unshaped (an E-stop: the crane brakes at once)"),
               nullptr);
}

const ShaperRegistry& family_registry() {
  static const ShaperRegistry registry = [] {
    ShaperRegistry r;
    register_families(r);
    return r;
  }();
  return registry;
}

// ---- The views: FamilyInfo and design_family ----------------------------------------------------

std::span<const FamilyInfo> families() {
  static const std::vector<FamilyInfo> view = [] {
    std::vector<FamilyInfo> out;
    for (const ShaperSpecInfo& row : family_registry().rows()) {
      if (!row.family) continue;
      const auto has = [&](std::string_view key) {
        for (const ShaperSpecKey& k : row.keys)
          if (k.name == key) return true;
        return false;
      };
      out.push_back({row.name, row.family->title, row.family->source, row.family->max_damping, has("vtol"), has("n"),
                     has("negative")});
    }
    return out;
  }();
  return view;
}

const FamilyInfo& family_info(std::string_view name) {
  for (const FamilyInfo& f : families())
    if (f.name == name) return f;
  std::string known;
  for (const FamilyInfo& f : families()) known += (known.empty() ? "" : ", ") + std::string(f.name);
  detail::invalid("family", std::string(name), known, fmt::format("unknown shaper family '{}'; known families: {}", name, known));
}

Shaper design_family(std::string_view name, const Mode& mode, const FamilyOptions& options) {
  family_info(name);  // an unknown name: the list of families
  const ShaperSpecInfo& row = *family_registry().find(name);
  // The options as the row's key values, unchecked: each family checks its own (families.hpp).
  std::map<std::string, double, std::less<>> values;
  for (const ShaperSpecKey& k : row.keys) {
    if (k.name == "vtol") values[k.name] = options.vtol;
    if (k.name == "n") values[k.name] = options.n;
    if (k.name == "negative") values[k.name] = options.negative;
  }
  return family_registry().build(ShaperSpecValues(row, std::move(values), {}), mode).shaper;
}

}  // namespace inshape
