// The umbrella library gives the C API (built into inshape::core) the full shaper vocabulary:
// with libinshape loaded, inshape_design_named("si-zo:insensitivity=0.3", ...) reaches the designer.
// src/detail/c_api_registry.hpp explains the split.
#include "detail/c_api_registry.hpp"
#include "inshape/spec.hpp"

namespace {

// Runs when the library is loaded (shared) or linked in (static, when this object is kept).
const bool installed = [] {
  inshape::detail::set_c_api_registry(&inshape::shaper_registry);
  return true;
}();

}  // namespace
