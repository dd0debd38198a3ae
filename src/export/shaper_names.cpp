// Shaper names for the C API and the exporter: the project's one vocabulary (spec.hpp), so
// `inshape_filter_create_named("si-zo:insensitivity=0.3", ...)` and `inshape export --accel-shaper ...`
// take the same strings as every other command.
#include <string>

#include "inshape/filter_export.hpp"
#include "inshape/spec.hpp"

namespace inshape {

Shaper shaper_from_name(std::string_view name, const Mode& mode) { return parse_shaper(name, mode); }

}  // namespace inshape
