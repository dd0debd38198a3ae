// The guard's committed future kept in blocks (src/core/step/step_guard.h, isf_fut_range_add /
// isf_fut_extreme / isf_fut_clear) against a dense independent check: a plain array that takes every
// addition slot by slot and is scanned for its extremes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "core/step/native.hpp"
#include "core/step/sizes.hpp"

namespace {

using namespace inshape::step;

struct Blocks {
  isf_config c{};
  isf_state s{};
  std::vector<double> mem;
  Blocks(std::size_t capacity) {
    const std::size_t ring = ring_for(capacity, std::size_t{1} << 24);
    const std::size_t block = block_for(ring);
    c.capacity = static_cast<std::int64_t>(capacity);
    c.ring_mask = static_cast<std::int64_t>(ring - 1);
    c.block = static_cast<std::int32_t>(block);
    c.blocks = static_cast<std::int32_t>(ring / block);
    mem.assign(ring + 3 * (ring / block), 0.0);
    s.fut = mem.data();
    s.fut_add = s.fut + ring;
    s.fut_lo = s.fut_add + ring / block;
    s.fut_hi = s.fut_lo + ring / block;
  }
  double at(std::int64_t m) const {
    const std::int32_t slot = static_cast<std::int32_t>(m & c.ring_mask);
    return s.fut[slot] + s.fut_add[slot / c.block];
  }
};

TEST(StepBlocks, SizesKeepAClearedBlockOutOfReach) {
  for (std::size_t cap : {0u, 1u, 5u, 62u, 63u, 64u, 1000u, 4094u, 4095u, 5000u, 100000u}) {
    const std::size_t ring = ring_for(cap, std::size_t{1} << 24);
    const std::size_t block = block_for(ring);
    EXPECT_EQ(ring & (ring - 1), 0u) << cap;
    EXPECT_EQ(block & (block - 1), 0u) << cap;
    EXPECT_EQ(ring % block, 0u) << cap;
    EXPECT_GE(ring, cap + 2) << cap;
    EXPECT_GE(ring, cap + block + 1) << cap;
    // About sqrt(ring): a range costs O(block + blocks).
    EXPECT_LE(block * block, ring) << cap;
    EXPECT_GE(block * block * 4, ring / 2) << cap;
  }
}

// Random additions over windows of the capacity ahead of a sliding sample k, with the blocks cleared
// as the window reaches them (as isf_step does), against a dense array of per-sample sums.
TEST(StepBlocks, RangeAddAndExtremesMatchADenseArray) {
  std::mt19937_64 rng(20261224);
  for (std::size_t cap : {3u, 40u, 257u, 1500u}) {
    Blocks b(cap);
    std::fill(b.mem.begin(), b.mem.end(), 0.0);
    std::vector<double> dense;  // by absolute sample index
    const std::int64_t samples = 6 * static_cast<std::int64_t>(b.c.ring_mask + 1) + 17;
    dense.assign(static_cast<std::size_t>(samples + cap + 2), 0.0);
    std::uniform_real_distribution<double> val(-1.0, 1.0);
    for (std::int64_t k = 0; k < samples; ++k) {
      const int ops = static_cast<int>(rng() % 4);
      for (int o = 0; o < ops; ++o) {
        const std::int64_t a = k + static_cast<std::int64_t>(rng() % (cap + 1));
        const std::int64_t e = a + static_cast<std::int64_t>(rng() % (cap + 1 - static_cast<std::size_t>(a - k)));
        const double v = val(rng);
        isf_fut_range_add(&b.s, &b.c, a, e, v);
        for (std::int64_t m = a; m <= e; ++m) dense[static_cast<std::size_t>(m)] += v;
      }
      for (int o = 0; o < 3; ++o) {
        const std::int64_t a = k + static_cast<std::int64_t>(rng() % (cap + 1));
        const std::int64_t e = a + static_cast<std::int64_t>(rng() % (cap + 1 - static_cast<std::size_t>(a - k)));
        for (double sg : {1.0, -1.0}) {
          const double got = isf_fut_extreme(&b.s, &b.c, a, e, sg);
          // Exactly the extreme of the values the structure holds (its block bounds are right) ...
          double want = b.at(a), near = dense[static_cast<std::size_t>(a)];
          for (std::int64_t m = a; m <= e; ++m) {
            if (sg * b.at(m) < sg * want) want = b.at(m);
            if (sg * dense[static_cast<std::size_t>(m)] < sg * near) near = dense[static_cast<std::size_t>(m)];
          }
          ASSERT_EQ(got, want) << "cap " << cap << " k " << k << " [" << a << ", " << e << "] sg " << sg;
          // ... and those values are the dense sums up to rounding.
          ASSERT_NEAR(got, near, 1e-12 * (1.0 + std::fabs(near))) << "cap " << cap << " k " << k;
        }
      }
      // The far end of the next window: cleared when it starts a block, as isf_step does.
      const std::int64_t far = k + 1 + static_cast<std::int64_t>(cap);
      if (far % b.c.block == 0) isf_fut_clear(&b.s, &b.c, far);
      // Every sample the next window sees holds exactly what was added to it.
      if (k % 97 == 0) {
        for (std::int64_t m = k + 1; m <= far; ++m) {
          const double want = dense[static_cast<std::size_t>(m)];
          ASSERT_NEAR(b.at(m), want, 1e-12 * (1.0 + std::fabs(want))) << "cap " << cap << " k " << k << " m " << m;
        }
      }
    }
  }
}

}  // namespace
