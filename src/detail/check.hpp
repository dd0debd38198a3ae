// Internal: argument checks that throw std::invalid_argument with a message naming the input.
#pragma once

#include <cmath>
#include <stdexcept>
#include <string>
#include <string_view>

#include <fmt/format.h>

namespace inshape::detail {

[[noreturn]] inline void invalid(const std::string& message) { throw std::invalid_argument(message); }

inline void require_finite(double value, std::string_view name) {
  if (!std::isfinite(value)) invalid(fmt::format("{} must be a finite number, got {}", name, value));
}
inline void require_positive(double value, std::string_view name) {
  if (!std::isfinite(value) || value <= 0.0)
    invalid(fmt::format("{} must be a finite number > 0, got {}", name, value));
}
// lo <= value <= hi (lo_open / hi_open make that end strict).
inline void require_range(double value, std::string_view name, double lo, double hi,
                          bool lo_open = false, bool hi_open = false) {
  const bool ok = std::isfinite(value) && (lo_open ? value > lo : value >= lo) &&
                  (hi_open ? value < hi : value <= hi);
  if (!ok)
    invalid(fmt::format("{} must be in {}{:g}, {:g}{}, got {}", name, lo_open ? "(" : "[", lo, hi,
                        hi_open ? ")" : "]", value));
}

}  // namespace inshape::detail
