#include "parse.hpp"

#include <charconv>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "core/detail/from_chars.hpp"

namespace inshape::cli {

static std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

double parse_number(std::string_view token, std::string_view what) {
  const std::string_view t = trim(token);
  double value = 0.0;
  const char* begin = t.data();
  const char* end = t.data() + t.size();
  if (!t.empty() && *begin == '+') ++begin;  // from_chars does not take a leading '+'
  const auto [ptr, ec] = detail::from_chars_double(begin, end, value);  // 1e-400 reads as 0, 1e400 is an error
  if (t.empty() || ec != std::errc() || ptr != end)
    throw std::invalid_argument(fmt::format("{}: '{}' is not a number", what, t));
  if (!std::isfinite(value))
    throw std::invalid_argument(fmt::format("{}: '{}' must be a finite number", what, t));
  return value;
}

std::vector<double> parse_list(std::string_view text, std::string_view option) {
  std::vector<double> out;
  std::size_t start = 0;
  for (int element = 1;; ++element) {
    const std::size_t comma = text.find(',', start);
    const std::string_view piece = text.substr(start, comma == std::string_view::npos ? text.npos : comma - start);
    out.push_back(parse_number(piece, fmt::format("{} element {}", option, element)));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return out;
}

Range parse_range(std::string_view text, std::string_view option) {
  const std::size_t a = text.find(':');
  const std::size_t b = a == text.npos ? text.npos : text.find(':', a + 1);
  if (a == text.npos || b == text.npos || text.find(':', b + 1) != text.npos)
    throw std::invalid_argument(fmt::format("{}: expected LO:HI:N, got '{}'", option, text));
  Range r{parse_number(text.substr(0, a), fmt::format("{} LO", option)),
          parse_number(text.substr(a + 1, b - a - 1), fmt::format("{} HI", option)), 0};
  const double n = parse_number(text.substr(b + 1), fmt::format("{} N", option));
  if (!(r.hi > r.lo)) throw std::invalid_argument(fmt::format("{}: HI ({}) must exceed LO ({})", option, r.hi, r.lo));
  if (n != std::floor(n) || n < 2 || n > 1e7)
    throw std::invalid_argument(fmt::format("{}: N must be an integer in [2, 10000000], got {}", option, n));
  r.points = static_cast<int>(n);
  return r;
}

}  // namespace inshape::cli
