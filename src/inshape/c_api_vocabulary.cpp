// The umbrella library gives the C API (built into inshape::core) the full shaper vocabulary:
// with libinshape loaded, inshape_design_named("si-zo:insensitivity=0.3", ...) reaches the designer.
// src/core/detail/c_api_registry.hpp explains the split.
#include "core/detail/c_api_registry.hpp"
#include "inshape/export.hpp"
#include "inshape/inshape.h"
#include "inshape/spec.hpp"

namespace {

// Runs when the library is loaded (shared) or linked in (static, when this object is kept).
const bool installed = [] {
  inshape::detail::set_c_api_registry(&inshape::shaper_registry);
  return true;
}();

}  // namespace

// A program linked with --as-needed (Debian's default) drops a library none of whose symbols it
// uses: calling this keeps libinshape and installs the vocabulary explicitly.
extern "C" INSHAPE_API inshape_error inshape_enable_designs(void) {
  inshape::detail::set_c_api_registry(&inshape::shaper_registry);
  return INSHAPE_OK;
}
