// inshape/design_spec_json.hpp - a DesignSpec from JSON text (schema: docs/design-spec.md); part
// of inshape::design (the spec builds the designer's constraints).
#pragma once

#include <string>

#include "inshape/designer.hpp"
#include "inshape/export.hpp"

namespace inshape {

// A design spec from JSON text (schema: docs/design-spec.md). Throws std::invalid_argument naming
// the offending key.
INSHAPE_API DesignSpec design_spec_from_json(const std::string& json_text);

}  // namespace inshape
