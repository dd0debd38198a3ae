// The certified multi-start designer (designer.hpp): design() tries the solution maps first, then
// the multi-start. Its pieces, one concept a file, are listed in design/designer_detail.hpp.

#include <functional>
#include <utility>

#include "design/designer_detail.hpp"

namespace inshape {

using design_detail::Clock;
using design_detail::Context;
using design_detail::Counters;

namespace {
thread_local std::function<void(const DesignProgress&)> g_progress;  // ScopedDesignProgress
}  // namespace

ScopedDesignProgress::ScopedDesignProgress(std::function<void(const DesignProgress&)> callback)
    : previous_(std::exchange(g_progress, std::move(callback))) {}

ScopedDesignProgress::~ScopedDesignProgress() { g_progress = std::move(previous_); }

DesignResult design(const DesignSpec& spec) {
  if (!spec.progress && g_progress) {
    DesignSpec with = spec;
    with.progress = g_progress;
    return design(with);
  }
  design_detail::validate(spec);
  if (const auto m = design_detail::merge_duplicates(spec)) {  // duplicate modes
    DesignResult r = design_detail::expand(design(m->spec), *m, spec);
    if (r.max_constraint_violation <= 1.0) return r;
    // A near-equal mode that the merged design misses by more than the tolerance: solve them apart.
  }
  const auto start_time = Clock::now();
  Counters counters;
  if (spec.solution_maps) {
    const Context ctx = design_detail::make_context(spec);
    bool trusted = true;
    // A certified map result is returned even when it stayed above the map's prediction after the
    // ring search (`trusted` false): the multi-start as a check cost 0.3-0.5 s, 10x the goal's worst
    // case, and bench/design_grid.cpp compares the map path with the multi-start over a grid.
    std::optional<DesignResult> r = design_detail::from_map(ctx, counters, start_time, trusted);
    if (r) return std::move(*r);
  }
  // Outside the maps, or the map start did not certify: the full search (its counters include
  // the map's polish runs, if any).
  return design_detail::multistart(spec, nullptr, start_time, counters);
}

}  // namespace inshape
