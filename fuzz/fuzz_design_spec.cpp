// libFuzzer: the design-spec JSON reader never crashes, and rejects with std::invalid_argument only.
#include <cstdint>
#include <stdexcept>
#include <string>

#include "inshape/design.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const inshape::DesignSpec spec = inshape::design_spec_from_json(text);
    if (spec.constraints.empty()) __builtin_trap();  // accepted specs have at least one mode
  } catch (const std::invalid_argument&) {
  }
  return 0;
}
