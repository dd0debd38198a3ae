// TEMPORARY SHIM (issue 13 branch): issue 11 adds include/inshape/spec.hpp with exactly this
// function; on merge, delete this file and spec_shim.cpp and include "inshape/spec.hpp" instead.
#pragma once

#include <string_view>

#include "inshape/mode.hpp"
#include "inshape/shaper.hpp"

namespace inshape {

// "name[:key=value]...": a family of families.hpp (keys vtol, derivatives, negative) or a named
// design of design.hpp: zv-zo, si-zo / si / um-si (insensitivity, vtol, n), ro (max_overtravel, n).
Shaper parse_shaper(std::string_view spec, const Mode& mode);

}  // namespace inshape
