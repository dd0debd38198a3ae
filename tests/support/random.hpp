// tests/support/random.hpp - the property tests' random numbers (tests/test_properties.cpp and the
// soak campaign tests/soak_properties.cpp draw from the same generator, so a seed means one thing).
#pragma once

#include <cmath>
#include <cstdint>
#include <random>

namespace inshape_test {

struct Random {
  std::mt19937_64 engine;
  explicit Random(std::uint64_t seed) : engine(seed) {}
  double uniform(double lo, double hi) { return lo + (hi - lo) * static_cast<double>(engine() >> 11) * 0x1.0p-53; }
  double log_uniform(double lo, double hi) { return std::exp(uniform(std::log(lo), std::log(hi))); }
  int integer(int lo, int hi) { return lo + static_cast<int>(engine() % static_cast<std::uint64_t>(hi - lo + 1)); }
};

}  // namespace inshape_test
