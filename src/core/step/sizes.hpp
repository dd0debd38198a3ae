// src/core/step/sizes.hpp - the sizes of the real-time step's rings, one rule for the native filter
// (src/core/filter.cpp) and the exports (src/export/describe.cpp).
#pragma once

#include <cstddef>

namespace inshape::step {

// The guard's ring is read and added to in blocks (step_guard.h, isf_fut_range_add): about
// sqrt(ring) samples each, so a range costs O(block + blocks) instead of O(range).
inline std::size_t block_for(std::size_t ring) {
  std::size_t b = 1;
  while (b * b * 4 <= ring) b *= 2;
  return b;
}

// Every ring is a power of two >= capacity + 2 (a tap's reach and the slot being written), and
// >= capacity + block + 1, so the block the guard clears as its future reaches it holds no sample
// the taps still see. `limit`: past it the exact size does not matter (an error follows), and on a
// 32-bit size_t (wasm32) the doubling would wrap to 0.
inline std::size_t ring_for(std::size_t capacity, std::size_t limit) {
  if (capacity > limit) return capacity;
  std::size_t r = 1;
  while (r < capacity + 2 || r < capacity + block_for(r) + 1) r *= 2;
  return r;
}

}  // namespace inshape::step
