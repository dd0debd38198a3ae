// Internal: argument checks that throw InvalidArgument (inshape/error.hpp): the field (the
// library's name of the input: a parameter, an option struct's member), the value given and the
// allowed range, as data; each front end renames the field through its one table.
#pragma once

#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>
#include <string_view>

#include <fmt/format.h>

#include "inshape/error.hpp"

namespace inshape::detail {

// The value as a message shows it (shortest round trip).
inline std::string value_text(double value) { return fmt::format("{}", value); }

[[noreturn]] inline void invalid(std::string_view field, std::string value, std::string allowed, std::string problem = "") {
  throw InvalidArgument(std::string(field), std::move(value), std::move(allowed), std::move(problem));
}


// `unit` (e.g. "s", "Hz"): appended to the allowed range ("a finite number > 0 [s]").
inline std::string with_unit(std::string allowed, std::string_view unit) {
  return unit.empty() ? allowed : allowed + " [" + std::string(unit) + "]";
}

inline void require_finite(double value, std::string_view field, std::string_view unit = "") {
  if (!std::isfinite(value)) invalid(field, value_text(value), with_unit("a finite number", unit));
}
inline void require_positive(double value, std::string_view field, std::string_view unit = "") {
  if (!std::isfinite(value) || value <= 0.0) invalid(field, value_text(value), with_unit("a finite number > 0", unit));
}
// lo <= value <= hi (lo_open / hi_open make that end strict).
inline void require_range(double value, std::string_view field, double lo, double hi, bool lo_open = false,
                          bool hi_open = false, std::string_view unit = "") {
  const bool ok = std::isfinite(value) && (lo_open ? value > lo : value >= lo) &&
                  (hi_open ? value < hi : value <= hi);
  if (!ok)
    invalid(field, value_text(value),
            with_unit(fmt::format("in {}{:g}, {:g}{}", lo_open ? "(" : "[", lo, hi, hi_open ? ")" : "]"), unit));
}

}  // namespace inshape::detail
