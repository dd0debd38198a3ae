// The family table: names as on the command line, sources, supported damping.
#include <array>
#include <string>

#include <fmt/format.h>

#include "detail/check.hpp"
#include "inshape/families.hpp"
#include "inshape/registry.hpp"

namespace inshape {

namespace {
constexpr double kAny = 1.0;  // closed form: any 0 <= zeta < 1
constexpr std::array<FamilyInfo, 12> kFamilies{{
    {"zv", "Zero Vibration", "Smith 1957; Singer & Seering 1990", kAny, false, false, false},
    {"zvd", "Zero Vibration and Derivative", "Singer & Seering 1990", kAny, false, false, false},
    {"zvdd", "ZV and two derivatives", "Singer & Seering 1990", kAny, false, false, false},
    {"zvdn", "ZV and n derivatives (ZV-D^n)", "Singer & Seering 1990", kAny, false, true, false},
    {"mzv", "Modified ZV (3/8 period spacing)", "Singhose, Seering & Singer 1996", kAny, false, false, false},
    {"ei", "Extra Insensitive", "Singhose, Seering & Singer 1994", 0.3, true, false, false},
    {"ei2", "Two-hump EI", "Singhose, Seering & Singer 1994", 0.3, true, false, false},
    {"ei3", "Three-hump EI", "Singhose, Seering & Singer 1994", 0.2, true, false, false},
    {"um-zv", "Unity-magnitude ZV", "Singhose, Singer & Seering 1997", 0.3, false, false, false},
    {"um-zvd", "Unity-magnitude ZVD", "Singhose, Singer & Seering 1997", 0.3, false, false, false},
    {"um-ei", "Unity-magnitude EI", "Singhose, Singer & Seering 1997", 0.3, true, false, false},
    {"sna", "Specified negative amplitude ZV", "Singhose, Biediger, Chen & Mills 2004", 0.3, false, false, true},
}};
}  // namespace

std::span<const FamilyInfo> families() { return kFamilies; }

const FamilyInfo& family_info(std::string_view name) {
  for (const FamilyInfo& f : kFamilies)
    if (f.name == name) return f;
  std::string known;
  for (const FamilyInfo& f : kFamilies) known += (known.empty() ? "" : ", ") + std::string(f.name);
  detail::invalid(fmt::format("unknown shaper family '{}'; known families: {}", name, known));
}

Shaper design_family(std::string_view name, const Mode& mode, const FamilyOptions& options) {
  const FamilyInfo& info = family_info(name);
  if (name == "zv") return zv(mode);
  if (name == "zvd") return zvd(mode);
  if (name == "zvdd") return zvdd(mode);
  if (name == "zvdn") return zv_dn(mode, options.derivatives);
  if (name == "mzv") return mzv(mode);
  if (name == "ei") return ei(mode, options.vtol);
  if (name == "ei2") return ei2(mode, options.vtol);
  if (name == "ei3") return ei3(mode, options.vtol);
  if (name == "um-zv") return um_zv(mode);
  if (name == "um-zvd") return um_zvd(mode);
  if (name == "um-ei") return um_ei(mode, options.vtol);
  if (name == "sna") return sna(mode, options.negative);
  detail::invalid(fmt::format("family '{}' is listed but not dispatched", info.name));
}

void register_families(ShaperRegistry& registry) {
  const ShaperSpecKey vtol{"vtol", "vibration tolerance at the humps / the mode (fraction)", 0.0, 1.0, 0.05, false, true, true};
  registry.add({"unshaped", "no shaping: one impulse of 1 at t = 0", {}},
               [](const Mode&, const ShaperSpecValues&) { return ShaperRegistry::Built{Shaper({{1.0, 0.0}}), {}}; });
  for (const FamilyInfo& f : kFamilies) {
    ShaperSpecInfo info{std::string(f.name), fmt::format("{} ({})", f.title, f.source), {}};
    if (f.uses_vtol) info.keys.push_back(vtol);
    if (f.uses_derivatives)
      info.keys.push_back({"n", "number of zero derivatives (0: ZV, 1: ZVD, 2: ZVDD)", 0, 40, 2, true});
    if (f.uses_negative)
      info.keys.push_back({"negative", "negative amplitude N (1: UM-ZV)", 0.0, 1.0, 0.5, false, true, false});
    std::string name(f.name);
    registry.add(std::move(info), [name](const Mode& mode, const ShaperSpecValues& v) {
      FamilyOptions o;
      if (const auto x = v.find("vtol")) o.vtol = *x;
      if (const auto x = v.find("n")) o.derivatives = static_cast<int>(*x);
      if (const auto x = v.find("negative")) o.negative = *x;
      return ShaperRegistry::Built{design_family(name, mode, o), {}};
    });
  }
  registry.add({"ei2-fit", "two-hump EI, the published V = 5 % curve fit (for comparison; zeta <= 0.3)", {vtol}},
               [](const Mode& mode, const ShaperSpecValues& v) { return ShaperRegistry::Built{ei2_fit(mode, v.get("vtol")), {}}; });
  registry.add({"ei3-fit", "three-hump EI, the published V = 5 % curve fit (for comparison; zeta <= 0.2)", {vtol}},
               [](const Mode& mode, const ShaperSpecValues& v) { return ShaperRegistry::Built{ei3_fit(mode, v.get("vtol")), {}}; });
  // Core knows only the closed form of ZV-ZO; inshape::design replaces this entry by one that
  // solves by default (named_designs.hpp register_designs).
  registry.add({"zv-zo", "Zero Vibration - Zero Overtravel (seed Section IV-A); here only the Table I fit (zv-zo:fit)",
                {{"fit", "the closed-form Table I fit (docs/table1.md), zeta <= 0.3", 0, 1, 0, true, false, false, true}}},
               [](const Mode& mode, const ShaperSpecValues& v) {
                 if (v.get("fit") != 1.0)
                   throw std::invalid_argument("zv-zo: solving needs inshape::design (parse_shaper in spec.hpp); "
                                               "inshape::core has only the fit, zv-zo:fit");
                 return ShaperRegistry::Built{zv_zo(mode), {}};
               });
}

const ShaperRegistry& family_registry() {
  static const ShaperRegistry registry = [] {
    ShaperRegistry r;
    register_families(r);
    return r;
  }();
  return registry;
}

}  // namespace inshape
