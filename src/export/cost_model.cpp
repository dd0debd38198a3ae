// The cost model of the exported C (cost_model.hpp): worst-case loop counts from the configuration,
// times per-iteration costs measured on the target. Every count below names the loop of
// src/core/step/ it bounds; when a loop of the step changes, its count here must follow (the unit
// test tests/test_cost_model.cpp and `make mcu-check`, which compares every bound with the measured
// worst, catch a count that falls short).
#include "export/cost_model.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include <fmt/format.h>

#include "core/step/native.hpp"
#include "export/text.hpp"

namespace inshape::detail {

namespace {

// Measured by scripts/mcu-check --costs (tests/mcu/costs.c) on QEMU 7.2.22 (Debian bookworm's
// qemu-system-arm 1:7.2+dfsg-7+deb12u18, -icount shift=7: instructions, not cycles; deterministic,
// the same on any host), 2026-12-25, on the shared 2-core AMD EPYC build VM; the step of main
// e3d7ff8 (isf_real = double) compiled by Debian's arm-none-eabi-gcc 12.2.rel1 (newlib 3.3.0)
// with -std=c99 -O2 -ffp-contract=off and the CPU flags of scripts/mcu-check. Re-measure after a
// change to a loop of the step or to the toolchain (make mcu-check MCU_CHECK_FLAGS=--costs prints
// these rows' numbers). Stack: the deepest painted stack of the entry points over mcu-check's
// configurations and costs.c, + 25 %, rounded up to 32 bytes (the stack does not grow with the
// configuration: no recursion, no arrays on the stack; it depends on the compiler's inlining,
// hence the margin). A float variant of the step (export --precision float) adds rows with
// precision "float" (costs.c built with -DCOSTS_REAL=float, its own stack measurements).
constexpr std::array<CostConstants, 4> kTargets = {{
    {"m4f", "Cortex-M4F", "double", "arm-none-eabi-gcc 12.2 -O2, soft double",
     "QEMU mps2-an386, 2026-12-25", 221.03, 712.50, 10.88, 200.28, 102.73, 275.75, 1654.08, 1166.75, 515.92,
     14841, 9445, 6808, 5179, 472, 52, 0.5312, 800, 640, 96},
    {"m7", "Cortex-M7", "double", "arm-none-eabi-gcc 12.2 -O2, double FPU",
     "QEMU mps2-an500, 2026-12-25", 31.25, 97.47, 10.88, 20.97, 12.98, 59.95, 536.42, 272.21, 261.38,
     5198, 2925, 2085, 1482, 282, 7, 0.5312, 736, 576, 32},
    // `export --precision float` (MCU_COSTS_REAL=float scripts/mcu-check --costs; stacks: the float
    // configurations fixed-1ms-float, estop-10ms-float, clamp-10ms-float, hoist-1ms-float and costs.c).
    {"m4f", "Cortex-M4F", "float", "arm-none-eabi-gcc 12.2 -O2, single-precision FPU",
     "QEMU mps2-an386, 2026-12-25", 30.31, 724.38, 7.91, 20.93, 12.98, 52.83, 538.58, 272.04, 545.79,
     9550, 7677, 5752, 5269, 491, 52, 0.5312, 800, 640, 96},
    {"m7", "Cortex-M7", "float", "arm-none-eabi-gcc 12.2 -O2, FPU",
     "QEMU mps2-an500, 2026-12-25", 31.28, 98.47, 7.91, 20.97, 13.98, 60.95, 534.25, 269.92, 263.46,
     5245, 2934, 2016, 1488, 285, 7, 0.5312, 736, 576, 32},
}};

// The API shell around the step's functions (NAME_step's call of isf_step, NAME_predicted_stop's
// status or-ing): not in costs.c's fixed parts, which time the isf_* functions themselves.
constexpr double kShell = 32;

struct Pair {
  step::isf_shaper a, d;
};

std::vector<Pair> pairs_of(const FilterDescription& d) {
  std::vector<Pair> p{{step::to_step(d.shapers.accel), step::to_step(d.shapers.decel)}};
  for (const auto& t : d.hoist_tables) p.push_back({step::to_step(t.accel), step::to_step(t.decel)});
  return p;
}

std::span<const std::int32_t> steps_of(const step::isf_shaper& h) {
  return {h.step_delay, static_cast<std::size_t>(std::max(0, h.steps))};
}

// Block visits and slots of isf_fut_extreme (scan) or isf_fut_range_add (add) over every interval
// of one pair at one reach.
RangeScan scan_of(const Pair& p, std::int64_t reach, std::uint64_t block) {
  RangeScan s;
  for (std::uint64_t len : cursor_intervals(steps_of(p.a), steps_of(p.d), reach)) {
    const RangeScan r = range_scan(len, block);
    s.visits += r.visits;
    s.slots += r.slots;
    s.partial_blocks += r.partial_blocks;
  }
  return s;
}

std::uint64_t u(std::int64_t v) { return static_cast<std::uint64_t>(std::max<std::int64_t>(0, v)); }

}  // namespace

std::span<const CostConstants> cost_targets() { return kTargets; }

RangeScan range_scan(std::uint64_t length, std::uint64_t block) {
  // isf_fut_extreme / isf_fut_range_add over [a, a + length - 1], o = a % block: the q loop runs
  // (o + length - 1) / block + 1 times, most for o = block - 1; a block is whole when the range
  // covers it, else its slots in the range are visited one by one (at most two such blocks: the
  // first and the last). The guard scans from max(n, nlo), a range shortened at its start, and the
  // slots are not monotone in the length (2 block - 2 samples can be all in two partial blocks,
  // one more fills one of them): the counts are the largest over every length up to `length` and
  // every alignment: min(length, 2 (block - 1)) slots in min(length, 2) partial blocks.
  RangeScan w;
  if (length == 0 || block == 0) return w;
  w.visits = (length + block - 2) / block + 1;
  if (block > 1) {
    w.slots = std::min(length, 2 * (block - 1));
    w.partial_blocks = std::min<std::uint64_t>(length, 2);
  }
  return w;
}

std::vector<std::uint64_t> cursor_intervals(std::span<const std::int32_t> steps_a, std::span<const std::int32_t> steps_d,
                                            std::int64_t reach) {
  // isf_cursor_start / isf_cursor_next (step_guard.h), the same walk: the interval starts at n,
  // takes the steps at n, and ends before the next step of either response (or at reach).
  std::vector<std::uint64_t> out;
  std::size_t ia = 0, id = 0;
  std::int64_t end = -1;
  for (std::size_t q = 0; q <= steps_a.size() + steps_d.size(); ++q) {
    const std::int64_t n = end + 1;
    if (n > reach) break;
    if (ia < steps_a.size() && steps_a[ia] == n) ++ia;
    if (id < steps_d.size() && steps_d[id] == n) ++id;
    std::int64_t nb = reach + 1;
    if (ia < steps_a.size()) nb = std::min<std::int64_t>(nb, steps_a[ia]);
    if (id < steps_d.size()) nb = std::min<std::int64_t>(nb, steps_d[id]);
    end = nb - 1;
    out.push_back(u(end - n + 1));
  }
  return out;
}

LoopCounts loop_counts(const FilterDescription& d) {
  LoopCounts n;
  n.guard = d.guard;
  n.hoisting = d.hoisting;
  const std::vector<Pair> pairs = pairs_of(d);
  // Hoisting: any grid point can be retiring (or pending: the next) while another is active.
  std::uint64_t ta_max = 0, td_max = 0, sa_max = 0, sd_max = 0;
  for (const Pair& p : pairs) {
    ta_max = std::max(ta_max, u(p.a.taps));
    td_max = std::max(td_max, u(p.d.taps));
    sa_max = std::max(sa_max, u(p.a.steps));
    sd_max = std::max(sd_max, u(p.d.steps));
  }
  const std::uint64_t other_a = d.hoisting ? ta_max : 0, other_d = d.hoisting ? td_max : 0;
  const std::uint64_t block = d.block;
  for (const Pair& p : pairs) {
    const std::uint64_t ta = u(p.a.taps), td = u(p.d.taps);
    LoopCounts c;
    // isf_step -> isf_shaped (step_rings.h): the active taps, and the retiring ones while switching;
    // the E-stop fall (isf_estop_fall) shapes the acceleration pipeline once more.
    c.shaped_taps = (ta + other_a) * (d.estop ? 2 : 1) + (d.dual ? td + other_d : 0);
    // A fall (isf_split_balanced -> isf_owed_back): isf_future (plain: taps; switching or a switch
    // starting next: active + retiring / next) and isf_future_before (plain only: taps); a move that
    // resumed after a stop adds the ZO future since the resume and before the move's start (two
    // isf_future_before over the deceleration shaper's taps).
    const std::uint64_t owed = d.dual && d.policy == ChangePolicy::kBalanced ? ta + std::max(ta, other_a) + 2 * td : 0;
    c.step_future_taps = owed;
    // A switch starting (isf_start_switch): retiring <- active, active <- next, per pipeline; each
    // isf_copy_shaper copies its source's taps and steps.
    if (d.hoisting) c.copies = 2 * (ta_max + sa_max) + (d.dual ? 2 * (td_max + sd_max) : 0);
    if (d.guard) {
      const std::int64_t reach = std::max(p.a.max_delay, p.d.max_delay);
      // isf_guard: the cursor loop turns steps_a + steps_d + 1 times per pass; each interval's
      // isf_fut_extreme over [k + n, k + end]. Its reach is the capacity while a switch is in flight.
      c.guard_turns = u(p.a.steps) + u(p.d.steps) + 1;
      RangeScan g = scan_of(p, reach, block);
      if (d.hoisting) {
        const RangeScan gs = scan_of(p, static_cast<std::int64_t>(d.capacity), block);
        g.visits = std::max(g.visits, gs.visits);
        g.slots = std::max(g.slots, gs.slots);
      }
      c.guard_blocks = 2 * g.visits;
      c.guard_slots = 2 * g.slots;
      // isf_fut_add: the same cursor over the actives' reach; isf_fut_range_add per interval, a
      // partial block slot by slot and then isf_block_bounds (block slots); isf_fut_clear: a block.
      const RangeScan a = scan_of(p, reach, block);
      c.add_turns = c.guard_turns;
      c.add_blocks = a.visits;
      c.add_slots = a.slots + a.partial_blocks * block + block;
      // A held sample, shaped (isf_hold_pulse, step_guard.h): two loops over the acceleration
      // taps, and per tap one isf_fut_range_add of a single sample (one block visit, one slot and
      // isf_block_bounds' block). It can follow a change's guard and fut_add in the same step.
      c.shaped_taps += 2 * ta;
      c.add_blocks += ta;
      c.add_slots += ta * (1 + block);
      // isf_predicted_stop's isf_guard (commit false): pass 0 alone.
      c.probe_turns = c.guard_turns;
      c.probe_blocks = g.visits;
      c.probe_slots = g.slots;
    }
    // isf_predicted_stop: isf_future of both pipelines, and the release's owed lag.
    c.stop_future_taps = ta + other_a + (d.dual ? td + other_d : 0) + owed;
    n.shaped_taps = std::max(n.shaped_taps, c.shaped_taps);
    n.step_future_taps = std::max(n.step_future_taps, c.step_future_taps);
    n.copies = std::max(n.copies, c.copies);
    n.guard_turns = std::max(n.guard_turns, c.guard_turns);
    n.guard_blocks = std::max(n.guard_blocks, c.guard_blocks);
    n.guard_slots = std::max(n.guard_slots, c.guard_slots);
    n.add_turns = std::max(n.add_turns, c.add_turns);
    n.add_blocks = std::max(n.add_blocks, c.add_blocks);
    n.add_slots = std::max(n.add_slots, c.add_slots);
    n.stop_future_taps = std::max(n.stop_future_taps, c.stop_future_taps);
    n.probe_turns = std::max(n.probe_turns, c.probe_turns);
    n.probe_blocks = std::max(n.probe_blocks, c.probe_blocks);
    n.probe_slots = std::max(n.probe_slots, c.probe_slots);
  }
  if (d.hoisting) {
    // NAME_set_*: 32 turns of which ceil(log2(points)) have lo < hi; two shapers copied.
    std::uint64_t turns = 0;
    while ((std::uint64_t{1} << turns) < d.hoist_grid.size()) ++turns;
    n.retune_turns = turns;
    n.retune_bytes = 2 * c_shaper_bytes(d);
  }
  return n;
}

CostBound cost_bound(const LoopCounts& n, const CostConstants& k) {
  // Per-pair maxima summed: each term is an upper bound on its loop's work, so the sum bounds the
  // call (branches that exclude each other in one call, e.g. a switch starting and the guard, are
  // both counted: conservative).
  const double step = (n.guard ? k.fixed_step_guard : k.fixed_step_plain) + kShell +
                      k.shaped_tap * static_cast<double>(n.shaped_taps) +
                      k.future_tap * static_cast<double>(n.step_future_taps) + k.copy * static_cast<double>(n.copies) +
                      k.guard_interval * static_cast<double>(n.guard_turns) +
                      k.block * static_cast<double>(n.guard_blocks + n.add_blocks) +
                      k.scan_slot * static_cast<double>(n.guard_slots) +
                      k.add_interval * static_cast<double>(n.add_turns) +
                      k.update_slot * static_cast<double>(n.add_slots);
  const double stop = (n.guard ? k.fixed_stop_guard : k.fixed_stop_plain) + kShell +
                      k.future_tap * static_cast<double>(n.stop_future_taps) +
                      k.probe_interval * static_cast<double>(n.probe_turns) +
                      k.block * static_cast<double>(n.probe_blocks) + k.scan_slot * static_cast<double>(n.probe_slots);
  CostBound b;
  b.step = static_cast<std::uint64_t>(std::ceil(step));
  b.predicted_stop = static_cast<std::uint64_t>(std::ceil(stop));
  if (n.hoisting)
    b.retune = static_cast<std::uint64_t>(std::ceil(k.retune_fixed + kShell + k.retune_turn * static_cast<double>(n.retune_turns) +
                                                    k.copy_byte * static_cast<double>(n.retune_bytes)));
  b.stack_step = k.stack_step;
  b.stack_stop = k.stack_stop;
  b.stack_retune = n.hoisting ? k.stack_retune : 0;
  return b;
}

std::string cost_header_text(const FilterDescription& d) {
  const char* precision = d.single_precision ? "float" : "double";
  const LoopCounts n = loop_counts(d);
  const std::string retune_fn = d.hoisting ? (d.hoist.by_cable_length ? "set_cable_length" : "set_frequency") : "";
  std::string lines, macros;
  for (const CostConstants& k : kTargets) {
    if (std::string_view(k.precision) != precision) continue;
    const CostBound b = cost_bound(n, k);
    std::string id = k.id;
    for (char& ch : id) ch = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
    lines += fmt::format(" *   {} ({}; {}):\n *     @N@_step <= {} instructions, @N@_predicted_stop <= {}", k.cpu, k.toolchain,
                         k.measured, b.step, b.predicted_stop);
    if (d.hoisting) lines += fmt::format(", @N@_{} <= {}", retune_fn, b.retune);
    lines += fmt::format(";\n *     stack @N@_step <= {} B, @N@_predicted_stop <= {} B", b.stack_step, b.stack_stop);
    if (d.hoisting) lines += fmt::format(", @N@_{} <= {} B", retune_fn, b.stack_retune);
    lines += ".\n";
    macros += fmt::format("#define @N@_WCET_STEP_{0} {1}u /* instructions, {2} */\n"
                          "#define @N@_WCET_PREDICTED_STOP_{0} {3}u\n",
                          id, b.step, k.cpu, b.predicted_stop);
    if (d.hoisting) macros += fmt::format("#define @N@_WCET_RETUNE_{} {}u /* @N@_{} */\n", id, b.retune, retune_fn);
    macros += fmt::format("#define @N@_STACK_STEP_{0} {1}u /* bytes */\n#define @N@_STACK_PREDICTED_STOP_{0} {2}u\n", id,
                          b.stack_step, b.stack_stop);
    if (d.hoisting) macros += fmt::format("#define @N@_STACK_RETUNE_{} {}u\n", id, b.stack_retune);
  }
  if (lines.empty())
    return fmt::format("/* Worst-case instructions and stack: not measured for the {} step (src/export/cost_model.cpp has\n"
                       " * no target row for it). */\n",
                       precision);
  const std::string loops = fmt::format(
      "shaper taps {} (isf_shaped), {} (a fall's owed lag) / {} (predicted stop: isf_future){}{}",
      n.shaped_taps, n.step_future_taps, n.stop_future_taps,
      d.hoisting ? fmt::format(";\n *   a switch's copies {}; a retune's search turns {}, {} B copied", n.copies,
                               n.retune_turns, n.retune_bytes)
                 : std::string(),
      d.guard ? fmt::format(";\n *   the guard's cursor {} turns, its scans {} block visits + {} slots (2 passes; {} + {} "
                            "probing a stop),\n *   the committed future's update {} block visits + {} slots (blocks of {})",
                            n.guard_turns, n.guard_blocks, n.guard_slots, n.probe_blocks, n.probe_slots, n.add_blocks,
                            n.add_slots, d.block)
              : std::string());
  return subst(
      "/* Worst-case work of each call: a bound from inshape's cost model (src/export/cost_model.cpp). The\n"
      " * step's loops at their worst-case iterations for this configuration (derived from the shapers'\n"
      " * taps and steps, the guard's reach and blocks; a retune's switch in flight counted) times\n"
      " * per-iteration instruction costs measured on the target, plus the work outside the loops\n"
      " * (scripts/mcu-check --costs; `make mcu-check` checks each bound against the measured worst):\n"
      " *   iterations: @LOOPS@.\n@LINES@ */\n@MACROS@",
      {{"@LOOPS@", loops}, {"@LINES@", lines}, {"@MACROS@", macros}});
}

}  // namespace inshape::detail
