// Internal: the cost model of the exported C (issue 22): a bound on the instructions and the stack of
// each entry point (NAME_step, NAME_predicted_stop, the hoisting retune) on a target CPU, printed in
// NAME.h. The bound is the step's loops at their worst-case iteration counts for this configuration
// (LoopCounts, derived from the loops of src/core/step/) times per-iteration instruction costs
// measured on the target (CostConstants, by tests/mcu/costs.c), plus the work outside the loops
// measured the same way. scripts/mcu-check checks every bound against the measured worst.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "inshape/filter_export.hpp"

namespace inshape::detail {

// Measured on one target (scripts/mcu-check --costs runs tests/mcu/costs.c under QEMU -icount).
// Instructions per iteration of each loop kind, and the fixed parts (everything outside the loops,
// the worst calls of long random traces on a minimal configuration). A row per (CPU, precision):
// a float build of the step (export --precision float) needs its own measured row.
struct CostConstants {
  const char* id;          // scripts/mcu-check's CPU id: "m4f", "m7" (the header's macro suffix, upper case)
  const char* cpu;         // "Cortex-M4F"
  const char* precision;   // the step's real type: "double"
  const char* toolchain;   // how it was built, as the header says it
  const char* measured;    // where and when
  double shaped_tap;       // isf_shaped: one tap of one shaper (plain, retiring or active loop)
  double future_tap;       // isf_future_plain / _switching / isf_future_before: one tap
  double copy;             // isf_copy_shaper: one tap or one step copied
  double scan_slot;        // isf_fut_extreme: one slot of a partial block
  double update_slot;      // isf_fut_range_add's slot, isf_block_bounds' slot, isf_fut_clear's slot
  double block;            // isf_fut_extreme / isf_fut_range_add: one block visited (the q loop)
  double guard_interval;   // isf_guard committing (a step): one turn of the cursor loop, both passes
  double probe_interval;   // isf_guard probing (a predicted stop): one turn, pass 0
  double add_interval;     // isf_fut_add: one turn of the cursor loop
  double fixed_step_guard, fixed_stop_guard;  // outside the loops, with the maneuver guard
  double fixed_step_plain, fixed_stop_plain;  // without it (E-stop, paper policy, one pipeline)
  double retune_fixed;     // NAME_set_cable_length: all but the search's turns and the shaper copies
  double retune_turn;      // one turn of the binary search with lo < hi
  double copy_byte;        // memcpy (the struct assignment of a shaper), per byte
  unsigned stack_step, stack_stop, stack_retune;  // bytes: the deepest painted stack + margin
};
std::span<const CostConstants> cost_targets();

// The worst-case iteration counts of one entry point's loops for a configuration (the largest over
// the shaper pairs it can run: the initial one and, hoisting, every grid point; while a retune's
// switch is in flight the retiring shapers count too, and the guard's reach is the capacity).
struct LoopCounts {
  // NAME_step
  std::uint64_t shaped_taps = 0;      // isf_shaped: both pipelines (switching: retiring + active), E-stop fall
  std::uint64_t step_future_taps = 0; // isf_owed_back on a fall (balanced, dual): isf_future + isf_future_before
  std::uint64_t copies = 0;           // a retune's switch starting: isf_copy_shaper x 2 per pipeline
  std::uint64_t guard_turns = 0;      // isf_guard's cursor loop (steps_a + steps_d + 1)
  std::uint64_t guard_blocks = 0;     // its two passes' block visits (isf_fut_extreme)
  std::uint64_t guard_slots = 0;      // its two passes' partial-block slots
  std::uint64_t add_turns = 0;        // isf_fut_add's cursor loop
  std::uint64_t add_blocks = 0;       // isf_fut_range_add's block visits
  std::uint64_t add_slots = 0;        // its partial slots + isf_block_bounds' (block per partial block) + isf_fut_clear's
  // NAME_predicted_stop
  std::uint64_t stop_future_taps = 0; // isf_future of both pipelines + isf_owed_back
  std::uint64_t probe_turns = 0;      // isf_guard probing the release: one pass
  std::uint64_t probe_blocks = 0;
  std::uint64_t probe_slots = 0;
  // the hoisting retune
  std::uint64_t retune_turns = 0;     // ceil(log2(grid points))
  std::uint64_t retune_bytes = 0;     // 2 x sizeof(NAME_isf_shaper)
  bool guard = false, hoisting = false;
};
LoopCounts loop_counts(const FilterDescription& d);

// For isf_fut_extreme / isf_fut_range_add over a range of `length` samples in blocks of `block`:
// the most block visits, partial-block slots and partial blocks over every alignment of the range.
struct RangeScan {
  std::uint64_t visits = 0, slots = 0, partial_blocks = 0;
};
RangeScan range_scan(std::uint64_t length, std::uint64_t block);
// The intervals of constant partial sums the guard's cursor walks (isf_cursor_next) for two step
// responses (the steps' delays, increasing) over [0, reach]: their lengths.
std::vector<std::uint64_t> cursor_intervals(std::span<const std::int32_t> steps_a, std::span<const std::int32_t> steps_d,
                                            std::int64_t reach);

struct CostBound {
  std::uint64_t step = 0, predicted_stop = 0, retune = 0;  // instructions
  unsigned stack_step = 0, stack_stop = 0, stack_retune = 0;
};
CostBound cost_bound(const LoopCounts& n, const CostConstants& k);

// The header's comment and macros (NAME_WCET_STEP_M4F, ...), one line per target measured for the
// export's precision (d.single_precision: "float", else "double").
std::string cost_header_text(const FilterDescription& d);

// sizeof(NAME_isf_shaper) of an export (print_c.cpp reads the state's text).
std::size_t c_shaper_bytes(const FilterDescription& d);

}  // namespace inshape::detail
