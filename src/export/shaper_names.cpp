// SHIM (issue 14): shaper names -> Shaper, until the shaper spec strings (spec.hpp, parse_shaper) are
// merged; the lead replaces the body with `return parse_shaper(name, mode);`. The names and the
// choices are those of `inshape shape` (cli/shape.cpp named_shaper), with vtol 5 %.
#include <string>

#include "inshape/design.hpp"
#include "inshape/export.hpp"
#include "inshape/families.hpp"

namespace inshape {

Shaper shaper_from_name(std::string_view name, const Mode& mode) {
  if (name == "none") return Shaper({{1.0, 0.0}});
  if (name == "zv-zo") return mode.damping() <= 0.3 ? zv_zo(mode) : design_zv_zo(mode).shaper;
  if (name == "si-zo") return design_si_zo(mode, 0.06, 0.05).shaper;
  return design_family(name, mode, {0.05, 2, 0.5});  // throws naming the known families
}

}  // namespace inshape
