// std::from_chars for double, with a fallback where the standard library lacks it (libc++ 14, the
// one emscripten 3.1.6 ships for the WebAssembly module: it has from_chars for integers only).
// The fallback keeps from_chars' grammar (no leading whitespace or '+', no "0x" prefix, the C
// locale) by checking the first characters itself before strtod, which reads the same decimal
// and exponent forms; `__cpp_lib_to_chars` is how the library says it has the floating-point
// overloads (P0067R5, [charconv.from.chars]).
#pragma once

#include <charconv>
#include <cmath>
#include <cerrno>
#include <cstdlib>
#include <string>
#include <system_error>

namespace inshape::detail {

inline std::from_chars_result from_chars_double(const char* first, const char* last, double& value) {
#if defined(__cpp_lib_to_chars) && __cpp_lib_to_chars >= 201611L
  return std::from_chars(first, last, value);
#else
  const char* p = first;
  if (p != last && *p == '-') ++p;
  const bool starts_ok = p != last && (std::isdigit(static_cast<unsigned char>(*p)) || *p == '.' || *p == 'i' ||
                                       *p == 'I' || *p == 'n' || *p == 'N');
  const bool hex = p + 1 < last && p[0] == '0' && (p[1] == 'x' || p[1] == 'X');
  if (!starts_ok) return {first, std::errc::invalid_argument};
  const std::string text(first, hex ? p + 1 : last);  // "0x1" reads as from_chars does: the 0 only
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(text.c_str(), &end);
  if (end == text.c_str()) return {first, std::errc::invalid_argument};
  const char* ptr = first + (end - text.c_str());
  if (errno == ERANGE && std::isinf(v)) return {ptr, std::errc::result_out_of_range};
  value = v;
  return {ptr, std::errc()};
#endif
}

}  // namespace inshape::detail
