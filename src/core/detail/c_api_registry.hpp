// Internal: which shaper vocabulary the C API's inshape_design_named() uses.
//
// The C API is built into inshape::core (no NLopt): by default it names shapers through
// family_registry() (the classic families and the ZV-ZO Table I fit). The umbrella library
// inshape::inshape, when it is loaded, installs the full vocabulary (shaper_registry(): numerical
// designs, @FILE) at static initialization (src/inshape/c_api_vocabulary.cpp).
#pragma once

#include "inshape/export.hpp"
#include "inshape/registry.hpp"

namespace inshape::detail {

using RegistryGetter = const ShaperRegistry& (*)();
// Installs `get` (nullptr: back to family_registry()). Not thread-safe; called at load time.
INSHAPE_API void set_c_api_registry(RegistryGetter get) noexcept;

}  // namespace inshape::detail
