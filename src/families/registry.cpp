// The family table: names as on the command line, sources, supported damping.
#include <array>
#include <string>

#include <fmt/format.h>

#include "detail/check.hpp"
#include "inshape/families.hpp"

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

}  // namespace inshape
