// inshape/design_spec_json.hpp - a DesignSpec from JSON text (schema: docs/design-spec.md); part
// of inshape::design (the spec builds the designer's constraints).
#pragma once

#include <string>
#include <vector>

#include "inshape/designer.hpp"
#include "inshape/export.hpp"

namespace inshape {

// A design spec from JSON text (schema: docs/design-spec.md). Throws InvalidArgument (error.hpp)
// whose field is the offending key's path ("modes[0].damping", "n"). The keys are the spec
// grammar's: `n` for the impulse count (top level) and for the zero derivatives (a 'zv' mode);
// the names earlier versions wrote ("impulses", "derivatives") are still read, each with a line in
// `warnings` (when given) saying so.
INSHAPE_API DesignSpec design_spec_from_json(const std::string& json_text, std::vector<std::string>* warnings = nullptr);

}  // namespace inshape
