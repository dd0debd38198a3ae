// The cost model of the exported C (src/export/cost_model.cpp, issue 22): its loop counts against the
// step's own code (the guard's cursor run by the step itself, the block scan by brute force), its
// terms against the configuration (more taps, a finer sample time, the guard, hoisting: larger
// bounds), and the header stating the figures the model computes. The bounds against measured
// instructions on Cortex-M are `make mcu-check`'s (scripts/mcu-check), not this test's.
#include <algorithm>
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/step/native.hpp"
#include "export/cost_model.hpp"
#include "export/printers.hpp"
#include "inshape/filter_export.hpp"
#include "inshape/spec.hpp"

namespace {

using namespace inshape;
using namespace inshape::detail;

FilterConfig config(const char* accel, const char* decel, double ts, double length = 5.0, bool estop = false,
                    ChangePolicy policy = ChangePolicy::kBalanced) {
  FilterConfig c;
  c.sample_period = ts;
  c.mode = Mode::from_cable_length(length);
  c.accel_shaper = parse_shaper(accel, *c.mode);
  if (decel) c.decel_shaper = parse_shaper(decel, *c.mode);
  c.estop = estop;
  c.policy = policy;
  return c;
}

const CostConstants& target(const char* id) {
  for (const CostConstants& k : cost_targets())
    if (std::string(k.id) == id) return k;
  throw std::runtime_error("no target");
}

// The intervals the step's own isf_cursor_next walks (the code the exported C runs).
std::vector<std::uint64_t> step_intervals(const step::isf_shaper& a, const step::isf_shaper& d, std::int64_t reach) {
  auto s = std::make_unique<step::isf_state>();
  s->accel.active = a;
  s->decel.active = d;
  std::vector<std::uint64_t> out;
  step::isf_cursor_start(s.get());
  for (int q = 0; q <= a.steps + d.steps; ++q)
    if (step::isf_cursor_next(s.get(), reach)) out.push_back(static_cast<std::uint64_t>(s->cur.end - s->cur.n + 1));
  return out;
}

TEST(CostModel, CursorIntervalsAreTheStepsOwn) {
  for (const char* accel : {"zv", "zvd", "ei", "zvdd"})
    for (double ts : {0.001, 0.004, 0.01}) {
      const FilterDescription d = describe_filter(config(accel, "zv-zo", ts), "x");
      const step::isf_shaper a = step::to_step(d.shapers.accel), z = step::to_step(d.shapers.decel);
      for (std::int64_t reach : {static_cast<std::int64_t>(std::max(a.max_delay, z.max_delay)),
                                 static_cast<std::int64_t>(d.capacity), std::int64_t{3}}) {
        const auto mine = cursor_intervals({a.step_delay, static_cast<std::size_t>(a.steps)},
                                           {z.step_delay, static_cast<std::size_t>(z.steps)}, reach);
        EXPECT_EQ(mine, step_intervals(a, z, reach)) << accel << " ts " << ts << " reach " << reach;
        std::uint64_t sum = 0;
        for (auto l : mine) sum += l;
        EXPECT_EQ(sum, static_cast<std::uint64_t>(reach + 1));  // they cover [0, reach]
        EXPECT_LE(mine.size(), static_cast<std::size_t>(a.steps + z.steps + 1));
      }
    }
}

// isf_fut_extreme's loop, sample by sample: the blocks a range of l samples touches, and in those
// it does not cover whole, its samples; the most over every alignment.
RangeScan brute_scan(std::uint64_t l, std::uint64_t block) {
  RangeScan w;
  for (std::uint64_t o = 0; o < block; ++o) {
    std::vector<std::uint64_t> in((o + l + block - 1) / block, 0);
    for (std::uint64_t i = o; i < o + l; ++i) ++in[i / block];
    RangeScan r;
    for (std::uint64_t c : in) {
      if (c == 0) continue;
      ++r.visits;
      if (c != block) {
        r.slots += c;
        ++r.partial_blocks;
      }
    }
    w.visits = std::max(w.visits, r.visits);
    w.slots = std::max(w.slots, r.slots);
    w.partial_blocks = std::max(w.partial_blocks, r.partial_blocks);
  }
  return w;
}

TEST(CostModel, RangeScanIsTheWorstAlignmentAndGrowsWithTheRange) {
  for (std::uint64_t block : {1u, 2u, 4u, 16u, 64u}) {
    RangeScan most;  // over every length up to len: the guard may scan an interval from a later start
    for (std::uint64_t len = 1; len <= 4 * block + 3; ++len) {
      const RangeScan r = range_scan(len, block), b = brute_scan(len, block);
      most.visits = std::max(most.visits, b.visits);
      most.slots = std::max(most.slots, b.slots);
      most.partial_blocks = std::max(most.partial_blocks, b.partial_blocks);
      EXPECT_EQ(r.visits, most.visits) << len << " in blocks of " << block;
      EXPECT_EQ(r.slots, most.slots) << len << " in blocks of " << block;
      EXPECT_EQ(r.partial_blocks, most.partial_blocks) << len << " in blocks of " << block;
      EXPECT_LE(r.partial_blocks, 2u);
    }
  }
  // Not monotone sample by sample (why the model takes the most over shorter ranges): 6 samples
  // can lie in two partial blocks of 4, 7 cannot.
  EXPECT_EQ(brute_scan(6, 4).slots, 6u);
  EXPECT_EQ(brute_scan(7, 4).slots, 3u);
}

TEST(CostModel, CountsFollowTheConfiguration) {
  const FilterDescription zv = describe_filter(config("zv", "zv-zo", 0.01), "x");
  const step::isf_shaper a = step::to_step(zv.shapers.accel), z = step::to_step(zv.shapers.decel);
  const LoopCounts n = loop_counts(zv);
  // isf_shaped over both pipelines, and a held sample's pulse (isf_hold_pulse: two loops over the
  // acceleration taps)
  EXPECT_EQ(n.shaped_taps, static_cast<std::uint64_t>(3 * a.taps + z.taps));
  // isf_future_plain + isf_future_before over the acceleration taps, and a resumed move's two
  // isf_future_before over the deceleration taps (isf_owed_back)
  EXPECT_EQ(n.step_future_taps, static_cast<std::uint64_t>(2 * a.taps + 2 * z.taps));
  EXPECT_EQ(n.stop_future_taps, static_cast<std::uint64_t>(3 * a.taps + 3 * z.taps));
  EXPECT_EQ(n.guard_turns, static_cast<std::uint64_t>(a.steps + z.steps + 1));
  EXPECT_EQ(n.copies, 0u);  // never retuned
  EXPECT_TRUE(n.guard);
  // Every interval's scan at most its length, at least one block visit each, two passes.
  EXPECT_LE(n.guard_slots, 2 * (zv.capacity + 1));
  EXPECT_GE(n.guard_blocks, 2 * cursor_intervals({a.step_delay, std::size_t(a.steps)}, {z.step_delay, std::size_t(z.steps)},
                                                 std::max(a.max_delay, z.max_delay)).size());

  for (const char* id : {"m4f", "m7"}) {
    const CostConstants& k = target(id);
    const CostBound b = cost_bound(n, k);
    // More taps (ZVD: 3 impulses, ZV 2): larger bounds.
    const FilterDescription zvd = describe_filter(config("zvd", "zv-zo", 0.01), "x");
    EXPECT_GT(loop_counts(zvd).shaped_taps, n.shaped_taps);
    EXPECT_GT(cost_bound(loop_counts(zvd), k).step, b.step) << id;
    EXPECT_GT(cost_bound(loop_counts(zvd), k).predicted_stop, b.predicted_stop) << id;
    // A finer sample time: a longer reach, larger blocks, more of the guard's work.
    const FilterDescription fine = describe_filter(config("zv", "zv-zo", 0.001), "x");
    EXPECT_GT(loop_counts(fine).guard_blocks + loop_counts(fine).guard_slots, n.guard_blocks + n.guard_slots);
    EXPECT_GT(cost_bound(loop_counts(fine), k).step, b.step) << id;
    // Without the guard (E-stop, paper policy) the guard's terms vanish and the bound is smaller.
    for (const FilterDescription& plain : {describe_filter(config("zv", nullptr, 0.01, 5.0, true), "x"),
                                           describe_filter(config("zv", "zv-zo", 0.01, 5.0, false, ChangePolicy::kPaper), "x")}) {
      const LoopCounts p = loop_counts(plain);
      EXPECT_FALSE(p.guard);
      EXPECT_EQ(p.guard_turns + p.guard_blocks + p.guard_slots + p.add_slots + p.probe_slots, 0u);
      EXPECT_LT(cost_bound(p, k).step, b.step) << id;
    }
    // The terms are the constants times the counts: one more tap costs shaped_tap more.
    LoopCounts one = n;
    ++one.shaped_taps;
    EXPECT_NEAR(static_cast<double>(cost_bound(one, k).step - b.step), k.shaped_tap, 1.0);
    EXPECT_EQ(b.retune, 0u);
    EXPECT_GE(b.stack_step, 256u);
  }
}

TEST(CostModel, HoistingCountsTheSwitchAndTheRetune) {
  HoistRange r;
  r.by_cable_length = true;
  r.min = 2;
  r.max = 12;
  const FilterDescription fixed = describe_filter(config("zv", "zv-zo", 0.01), "x");
  const FilterDescription h = describe_hoisting_filter(config("zv", "zv-zo", 0.01), r, "x");
  const LoopCounts n = loop_counts(h), f = loop_counts(fixed);
  EXPECT_TRUE(n.hoisting);
  EXPECT_GT(n.copies, 0u);
  EXPECT_GT(n.shaped_taps, f.shaped_taps);          // the retiring shapers while a switch is in flight
  EXPECT_GE(n.guard_slots + n.guard_blocks, f.guard_slots + f.guard_blocks);  // reach = capacity then
  std::uint64_t turns = 0;
  while ((std::uint64_t{1} << turns) < h.hoist_grid.size()) ++turns;
  EXPECT_EQ(n.retune_turns, turns);
  EXPECT_GE(h.hoist_grid.size(), 2u);
  EXPECT_EQ(n.retune_bytes, 2 * c_shaper_bytes(h));
  for (const CostConstants& k : cost_targets()) {
    const CostBound b = cost_bound(n, k);
    EXPECT_GT(b.retune, 0u);
    EXPECT_GT(b.step, cost_bound(f, k).step);
    EXPECT_GT(b.stack_retune, 0u);
  }
}

TEST(CostModel, HeaderStatesTheModelsFigures) {
  HoistRange r;
  r.by_cable_length = true;
  r.min = 2;
  r.max = 12;
  for (const FilterDescription& d : {describe_filter(config("zvd", "zv-zo", 0.004, 2.0), "crane_x"),
                                     describe_hoisting_filter(config("zv", "zv-zo", 0.01), r, "hoist_x")}) {
    const std::string h = print_c_header(d);
    const LoopCounts n = loop_counts(d);
    for (const CostConstants& k : cost_targets()) {
      if (std::string(k.precision) != "double") continue;  // a double export's rows
      const CostBound b = cost_bound(n, k);
      std::string id = k.id;
      for (char& c : id) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
      const std::string p = "#define " + d.name + "_";
      EXPECT_NE(h.find(p + "WCET_STEP_" + id + " " + std::to_string(b.step) + "u"), std::string::npos) << id;
      EXPECT_NE(h.find(p + "WCET_PREDICTED_STOP_" + id + " " + std::to_string(b.predicted_stop) + "u"), std::string::npos);
      EXPECT_NE(h.find(p + "STACK_STEP_" + id + " " + std::to_string(b.stack_step) + "u"), std::string::npos);
      EXPECT_NE(h.find(d.name + "_step <= " + std::to_string(b.step) + " instructions"), std::string::npos);
      EXPECT_NE(h.find(std::string(k.cpu) + " (" + k.toolchain), std::string::npos);
      EXPECT_EQ(h.find(p + "WCET_RETUNE_" + id) != std::string::npos, d.hoisting);
      if (d.hoisting) {
        EXPECT_NE(h.find(p + "WCET_RETUNE_" + id + " " + std::to_string(b.retune) + "u"), std::string::npos);
      }
    }
  }
  // export --precision float has rows of its own: the M4F's single-precision FPU makes its bound a
  // fraction of the soft double's; the M7's double FPU costs about the same either way.
  const FilterDescription dd = describe_filter(config("zv", "zv-zo", 0.001), "x");
  FilterDescription df = dd;
  df.single_precision = true;
  const std::string hf = cost_header_text(df);
  EXPECT_EQ(hf.find("not measured"), std::string::npos) << hf;
  EXPECT_NE(hf.find("single-precision FPU"), std::string::npos) << hf;
  const auto m4f_step = [](const FilterDescription& x) {
    for (const CostConstants& k : cost_targets())
      if (std::string(k.id) == "m4f" && std::string(k.precision) == (x.single_precision ? "float" : "double"))
        return cost_bound(loop_counts(x), k).step;
    ADD_FAILURE() << "no m4f row";
    return std::uint64_t{0};
  };
  EXPECT_LT(3 * m4f_step(df), m4f_step(dd));
}

}  // namespace
