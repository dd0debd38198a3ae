// libFuzzer: the operator-trace CSV reader, then exact shaping of whatever it accepts.
#include <cmath>
#include <cstdint>
#include <sstream>
#include <stdexcept>
#include <string>

#include "inshape/command.hpp"
#include "inshape/families.hpp"
#include "inshape/trace_csv.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  try {
    const inshape::VelocityProfile p = inshape::read_velocity_csv(in, "fuzz");
    const inshape::VelocityProfile s = inshape::shape(p, inshape::zv(inshape::Mode(1.0)));
    const double v = s.velocity(p.end_time() + 1.0);
    // Accepted traces are finite; shaping a finite trace must stay finite unless it overflows.
    if (std::isnan(v) && std::isfinite(p.final_velocity())) __builtin_trap();
  } catch (const std::invalid_argument&) {
  }
  return 0;
}
