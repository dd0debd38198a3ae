// TEMPORARY SHIM (issue 13 branch), replaced by issue 11's parse_shaper on merge: see spec_shim.hpp.
#include "spec_shim.hpp"

#include <cstdlib>
#include <map>
#include <stdexcept>
#include <string>

#include <fmt/format.h>

#include "inshape/design.hpp"
#include "inshape/families.hpp"

namespace inshape {

Shaper parse_shaper(std::string_view spec, const Mode& mode) {
  const std::string s(spec);
  const std::size_t colon = s.find(':');
  const std::string name = s.substr(0, colon);
  std::map<std::string, double> kv;
  std::size_t pos = colon;
  while (pos != std::string::npos) {
    const std::size_t next = s.find(':', pos + 1);
    const std::string item = s.substr(pos + 1, next == std::string::npos ? std::string::npos : next - pos - 1);
    const std::size_t eq = item.find('=');
    char* end = nullptr;
    const double v = eq == std::string::npos ? 0.0 : std::strtod(item.c_str() + eq + 1, &end);
    if (eq == std::string::npos || end == item.c_str() + eq + 1 || *end != '\0')
      throw std::invalid_argument(fmt::format("shaper spec '{}': '{}' is not key=number", s, item));
    kv[item.substr(0, eq)] = v;
    pos = next;
  }
  const auto get = [&](const char* key, double dflt) {
    const auto it = kv.find(key);
    if (it == kv.end()) return dflt;
    const double v = it->second;
    kv.erase(it);
    return v;
  };
  Shaper out{std::vector<Impulse>{{1.0, 0.0}}};
  if (name == "zv-zo") {
    out = design_zv_zo(mode).shaper;
  } else if (name == "si-zo" || name == "si" || name == "um-si") {
    const double ins = get("insensitivity", 0.2), vtol = get("vtol", 0.05);
    const int n = static_cast<int>(get("n", 0));
    out = name == "si-zo" ? design_si_zo(mode, ins, vtol, n).shaper
          : name == "si"  ? design_si(mode, ins, vtol, n).shaper
                          : design_um_si(mode, ins, vtol, n).shaper;
  } else if (name == "ro") {
    const double x = get("max_overtravel", 0.1);
    out = design_reduced_overtravel(mode, x, static_cast<int>(get("n", 3))).shaper;
  } else {
    FamilyOptions fo;
    fo.vtol = get("vtol", fo.vtol);
    fo.derivatives = static_cast<int>(get("derivatives", fo.derivatives));
    fo.negative = get("negative", fo.negative);
    out = design_family(name, mode, fo);
  }
  if (!kv.empty())
    throw std::invalid_argument(fmt::format("shaper spec '{}': '{}' is not a parameter of '{}'", s, kv.begin()->first, name));
  return out;
}

}  // namespace inshape
