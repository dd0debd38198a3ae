// src/core/step/native.hpp - the real-time step compiled into the library (src/core/filter.cpp) and read by
// the exporters (src/export/): the step's own types, with run-time ring sizes and shaper slots of
// DigitalShaper::kMaxTaps taps, and the conversion of a DigitalShaper into the step's shaper.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <utility>

#include "inshape/digital_shaper.hpp"

#ifdef INSHAPE_TRACE_GUARD
#include <cstdio>
#define ISF_TRACE(k, prev, command, x, lo, hi, feasible, out, low, nlo, reach)                                     \
  std::fprintf(stderr, "guard k %ld %g->%g pol %g lo %g hi %g feas %d out %g low %g nlo %ld reach %ld\n", (long)k, \
               prev, command, x, lo, hi, (int)feasible, out, low, (long)nlo, (long)reach)
#endif

namespace inshape::step {
#define ISF_MAX_TAPS 64
#define ISF_REAL double
#define ISF_RING(name) double* name
#define ISF_SUMS(name) double* name
#define ISF_BLOCKS(name) double* name
using std::fabs;
// The step's functions are static (as in the exported C); a file that includes this header only for
// the types (the exporters) uses none of them.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-function"
#include "core/step/filter_state.h"
#include "core/step/filter_step.h"
#include "core/step/step_rings.h"
#include "core/step/step_split.h"
#include "core/step/step_guard.h"
#include "core/step/step_update.h"
#include "core/step/step_predict.h"
#pragma GCC diagnostic pop
static_assert(ISF_MAX_TAPS == inshape::DigitalShaper::kMaxTaps);

inline isf_shaper to_step(const DigitalShaper& d) {
  isf_shaper h{};
  h.taps = static_cast<std::int32_t>(d.taps());
  for (std::size_t j = 0; j < d.taps(); ++j) {
    h.amp[j] = d.amplitude(j);
    h.delay[j] = static_cast<std::int32_t>(d.delay(j));
  }
  h.moment = d.moment();
  h.abs_sum = d.abs_sum();
  h.pmax = d.max_partial_sum();
  h.max_delay = static_cast<std::int32_t>(d.max_delay());
  // The step response as steps in delay order (taps at one delay act as one impulse).
  std::array<std::size_t, DigitalShaper::kMaxTaps> order{};
  for (std::size_t j = 0; j < d.taps(); ++j) order[j] = j;
  // Insertion sort, stable: this runs on the control thread (a retune's handoff), where
  // std::stable_sort's temporary buffer would allocate.
  for (std::size_t i = 1; i < d.taps(); ++i)
    for (std::size_t j = i; j > 0 && d.delay(order[j - 1]) > d.delay(order[j]); --j) std::swap(order[j - 1], order[j]);
  double partial = 0.0;
  h.pmin = d.delay(order[0]) > 0 ? 0.0 : std::numeric_limits<double>::infinity();
  h.steps = 0;
  for (std::size_t i = 0; i < d.taps(); ++i) {
    partial += d.amplitude(order[i]);
    if (i + 1 == d.taps() || d.delay(order[i + 1]) != d.delay(order[i])) {
      h.step_delay[h.steps] = static_cast<std::int32_t>(d.delay(order[i]));
      h.step_sum[h.steps] = partial;
      ++h.steps;
      h.pmin = std::min(h.pmin, partial);
    }
  }
  return h;
}

}  // namespace inshape::step
