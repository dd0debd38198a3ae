// libFuzzer: the `analyze` impulse parser (two comma lists split at the first newline), the Shaper
// checks and the report on what is accepted.
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "inshape/analysis.hpp"
#include "parse.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const std::size_t split = text.find('\n');
  if (split == std::string::npos) return 0;
  try {
    const auto a = inshape::cli::parse_list(text.substr(0, split), "--amplitudes");
    const auto t = inshape::cli::parse_list(text.substr(split + 1), "--times");
    if (a.size() > 64) return 0;
    const inshape::Shaper s(a, t);
    const inshape::ShaperReport r = inshape::report(s, inshape::Mode(1.0));
    if (std::isnan(r.insensitivity_5pct.width)) __builtin_trap();
  } catch (const std::invalid_argument&) {
  }
  return 0;
}
