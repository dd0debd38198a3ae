// Strict parsing of the numbers users type on the command line (also fuzzed, see issue 7).
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace inshape::cli {

// A whole token as a finite double; throws std::invalid_argument naming `what` otherwise.
double parse_number(std::string_view token, std::string_view what);
// "1, 2.5,-3" -> {1, 2.5, -3}. Empty elements, trailing commas and non-numbers are errors that
// name the element (1-based) and the option.
std::vector<double> parse_list(std::string_view text, std::string_view option);

struct Range {
  double lo, hi;
  int points;
};
// "LO:HI:N" with LO < HI and N >= 2.
Range parse_range(std::string_view text, std::string_view option);

}  // namespace inshape::cli
