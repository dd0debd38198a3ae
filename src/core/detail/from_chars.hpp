// std::from_chars for double, with a fallback where the standard library lacks it (libc++ 14, the
// one emscripten 3.1.6 ships for the WebAssembly module: it has from_chars for integers only).
// The fallback keeps from_chars' grammar (no leading whitespace or '+', no "0x" prefix, the C
// locale) by checking the first characters itself before strtod, which reads the same decimal
// and exponent forms; `__cpp_lib_to_chars` is how the library says it has the floating-point
// overloads (P0067R5, [charconv.from.chars]).
#pragma once

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cerrno>
#include <cstdlib>
#include <string>
#include <system_error>

namespace inshape::detail {

// Whether the decimal number in [first, last) (from_chars' grammar, already matched) is below 1 in
// magnitude: the decimal exponent of its first significant digit is negative. Only called when
// from_chars says result_out_of_range, where it tells the two cases apart: below the smallest
// denormal (1e-400, |x| < 2.5e-324) or above DBL_MAX (1e400); no number is near both.
inline bool decimal_below_one(const char* first, const char* last) {
  const char* p = first;
  if (p != last && *p == '-') ++p;
  long long integer_digits = 0, leading_zeros = 0;  // significant digits before the point; zeros after it
  bool significant = false, point = false;
  for (; p != last && (std::isdigit(static_cast<unsigned char>(*p)) || *p == '.'); ++p) {
    if (*p == '.') {
      point = true;
    } else if (*p != '0' || significant) {
      significant = true;
      if (!point) ++integer_digits;
    } else if (point) {
      ++leading_zeros;
    }
    if (significant && point) break;
  }
  long long exponent = 0;
  const char* e = p;
  while (e != last && *e != 'e' && *e != 'E') ++e;
  if (e != last && ++e != last) {
    const bool negative = *e == '-';
    if (*e == '-' || *e == '+') ++e;
    for (; e != last && std::isdigit(static_cast<unsigned char>(*e)); ++e)
      exponent = std::min(exponent * 10 + (*e - '0'), 1'000'000'000'000LL);  // saturated: 1e-99999999999999999 too
    if (negative) exponent = -exponent;
  }
  const long long first_digit = integer_digits > 0 ? integer_digits - 1 : -leading_zeros - 1;
  return first_digit + exponent < 0;
}

// A finite number too small for a double (1e-400) reads as 0 with its sign, as strtod returns it
// (C11 7.22.1.3p10; from_chars reports it as result_out_of_range, [charconv.from.chars]p1);
// only a number too large (1e400) is out of range. Denormals (1e-310) read as they are.
inline std::from_chars_result from_chars_double(const char* first, const char* last, double& value) {
#if defined(__cpp_lib_to_chars) && __cpp_lib_to_chars >= 201611L
  std::from_chars_result r = std::from_chars(first, last, value);
  if (r.ec == std::errc::result_out_of_range && decimal_below_one(first, r.ptr)) {
    value = first != last && *first == '-' ? -0.0 : 0.0;
    r.ec = std::errc();
  }
  return r;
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
