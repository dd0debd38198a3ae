/* filter_step.h - inshape's real-time operator filter step, written once (filter_state.h says how the
 * native filter, the exported C and the exported Structured Text are produced from it).
 *
 * Every sample the operator's velocity command goes in and the shaped command comes out. Each change
 * is split between the acceleration pipeline (a positive shaper: ZV, EI, ...) and, in dual mode, the
 * deceleration pipeline (a Zero Overtravel shaper: ZV-ZO, SI-ZO, seed Section III; or unshaped for an
 * E-stop). Every part goes through a shaper with zero vibration at the mode, so their sum does too;
 * with a ZO deceleration a stop travels as far as the unshaped one (seed eq 1-4).
 *
 * Discrete time: the command is a zero-order hold u[k], u[-1] = 0; pipeline p holds U_p[k], the sum
 * of the changes it received; its output is sum_j A_j U_p[k - D_j] (delays in samples); position[k] =
 * position[k-1] + Ts y[k]. The rings hold U and its prefix sums P (for the predicted stop, O(taps)).
 *
 * Real time: no allocation, no recursion, every loop bounded by the taps or the capacity, problems
 * reported in status bits (the C++ inshape::Status values).
 *
 * The C subset (scripts/step_to_st.py enforces it when it translates this file): functions are
 * static; a function's locals are declared at its top; a function returns a value only by a
 * `return` that is its last statement; calls to isf_* functions stand alone or as the whole right
 * side of an assignment (the ST printer inlines them); loops are `for (j = 0; j < n; ++j)`; if/else
 * always with braces; no ?:, no pointer arithmetic, no casts but the ISF_* conversion macros.
 */
#ifndef ISF_FILTER_STEP_H
#define ISF_FILTER_STEP_H

#define ISF_STATUS_VELOCITY_LIMIT 1u
#define ISF_STATUS_ACCELERATION_LIMIT 2u
#define ISF_STATUS_INVALID_COMMAND 4u
#define ISF_STATUS_RETUNE_PENDING 8u
#define ISF_STATUS_COMMAND_OUT_OF_RANGE 64u
#define ISF_STATUS_PREDICTION_ESTIMATE 128u
#define ISF_STATUS_DIRECTION_HELD 256u

/* Conversions (ST: LINT_TO_LREAL, DINT_TO_LINT, DINT_TO_LREAL, the ring slot as a DINT). */
#define ISF_F(i) ((double)(i))
#define ISF_L(i) ((int64_t)(i))
#define ISF_D(i) ((double)(i))
#define ISF_SLOT(c, i) ((int32_t)((i) & (c)->ring_mask))
/* A sample index long before any (2^40 samples: 35 years at 1 ms). */
#define ISF_NEVER (-1099511627776)

/* std::max, std::min, std::clamp as libstdc++ defines them (ST: MAX, MIN, LIMIT). */
static double isf_max(double a, double b) {
  double r = a;
  if (a < b) {
    r = b;
  }
  return r;
}
static double isf_min(double a, double b) {
  double r = a;
  if (b < a) {
    r = b;
  }
  return r;
}
static double isf_clamp(double v, double lo, double hi) {
  double r = v;
  if (v < lo) {
    r = lo;
  } else if (hi < v) {
    r = hi;
  }
  return r;
}
static int64_t isf_max_i(int64_t a, int64_t b) {
  int64_t r = a;
  if (a < b) {
    r = b;
  }
  return r;
}
static int64_t isf_min_i(int64_t a, int64_t b) {
  int64_t r = a;
  if (b < a) {
    r = b;
  }
  return r;
}

static double isf_sign(double v) {
  double r = 0.0;
  if (v > 0.0) {
    r = 1.0;
  } else if (v < 0.0) {
    r = -1.0;
  }
  return r;
}

/* ---- rings ---------------------------------------------------------------------------------- */

static double isf_u_at(const isf_config *c, const isf_pipe *p, int64_t i) {
  double v = 0.0;
  if (i < p->anchor_index) {
    v = p->anchor_level;
  } else {
    v = p->u[ISF_SLOT(c, i)];
  }
  return v;
}

static double isf_p_at(const isf_config *c, const isf_pipe *p, int64_t i) {
  double v = 0.0;
  if (i < p->anchor_index) {
    v = ISF_F(i - p->anchor_index + 1) * p->anchor_level;
  } else {
    v = p->p[ISF_SLOT(c, i)];
  }
  return v;
}

static void isf_write(const isf_config *c, isf_pipe *p, int64_t k) {
  double v = 0.0;
  v = isf_p_at(c, p, k - 1);
  p->u[ISF_SLOT(c, k)] = p->level;
  p->p[ISF_SLOT(c, k)] = v + p->level;
}

/* The pipeline's output at sample m with U read no later than kc (kc = k: the output now; kc < m:
 * the output the changes made up to kc commit the pipeline to). Changes up to a switch finish
 * through the retiring shaper; later ones (U minus its frozen part) go through the active one. */
static double isf_shaped(const isf_config *c, const isf_pipe *p, int64_t m, int64_t kc) {
  double y = 0.0;
  double v = 0.0;
  int64_t i = 0;
  int32_t j = 0;
  if (!p->switching) {
    for (j = 0; j < p->active.taps; ++j) {
      i = m - ISF_L(p->active.delay[j]);
      if (i > kc) {
        i = kc;
      }
      v = isf_u_at(c, p, i);
      y += p->active.amp[j] * v;
    }
  } else {
    for (j = 0; j < p->retiring.taps; ++j) {
      i = m - ISF_L(p->retiring.delay[j]);
      if (i > kc) {
        i = kc;
      }
      if (i >= p->switch_index) {
        v = p->u_at_switch;
      } else {
        v = isf_u_at(c, p, i);
      }
      y += p->retiring.amp[j] * v;
    }
    for (j = 0; j < p->active.taps; ++j) {
      i = m - ISF_L(p->active.delay[j]);
      if (i > kc) {
        i = kc;
      }
      if (i >= p->switch_index) {
        v = isf_u_at(c, p, i);
        y += p->active.amp[j] * (v - p->u_at_switch);
      }
    }
  }
  return y;
}

/* ---- the predicted stop's sums -------------------------------------------------------------- */

/* sum_{m > k} (y_p[m] - final_level) when U stays at final_level after k: for a tap of delay d the
 * window sum of (U[i] - final_level) over i in (k - d, k], from prefix sums. */
static double isf_future_plain(const isf_config *c, const isf_pipe *p, const isf_shaper *h, int64_t k,
                               double final_level) {
  double s = 0.0;
  double pk = 0.0;
  double v = 0.0;
  int32_t j = 0;
  pk = isf_p_at(c, p, k);
  for (j = 0; j < h->taps; ++j) {
    v = isf_p_at(c, p, k - ISF_L(h->delay[j]));
    s += h->amp[j] * (pk - v);
  }
  s = s - h->moment * final_level;
  return s;
}

/* sum of U[min(i, ks)] over i in (k - d, k], U frozen at us from the switch ks on. */
static double isf_frozen_window(const isf_config *c, const isf_pipe *p, int64_t k, int32_t d, int64_t ks, double us,
                                double ps) {
  double w = 0.0;
  double v = 0.0;
  int64_t lo = 0;
  lo = k + 1 - ISF_L(d);
  if (lo > ks) {
    w = ISF_D(d) * us;
  } else {
    v = isf_p_at(c, p, lo - 1);
    w = (ps - v) + ISF_F(k - ks) * us;
  }
  return w;
}

/* The same as isf_future_plain while a switch from `ret` to `act` at ks is in flight. */
static double isf_future_switching(const isf_config *c, const isf_pipe *p, const isf_shaper *act,
                                   const isf_shaper *ret, int64_t ks, double us, double ps, int64_t k,
                                   double final_level) {
  double s = 0.0;
  double pk = 0.0;
  double v = 0.0;
  double w = 0.0;
  int32_t j = 0;
  pk = isf_p_at(c, p, k);
  for (j = 0; j < ret->taps; ++j) {
    w = isf_frozen_window(c, p, k, ret->delay[j], ks, us, ps);
    s += ret->amp[j] * (w - ISF_D(ret->delay[j]) * us);
  }
  for (j = 0; j < act->taps; ++j) {
    w = isf_frozen_window(c, p, k, act->delay[j], ks, us, ps);
    v = isf_p_at(c, p, k - ISF_L(act->delay[j]));
    s += act->amp[j] * (((pk - v) - w) - ISF_D(act->delay[j]) * (final_level - us));
  }
  return s;
}

/* A retune handed over starts its switch at the next step, once no switch is in flight. */
static bool isf_switch_starts_next(const isf_state *s) {
  bool r = s->pending;
  if (s->accel.switching && s->k - s->accel.switch_index <=
                                ISF_L(isf_max_i(s->accel.retiring.max_delay, s->accel.active.max_delay))) {
    r = false;
  }
  if (s->decel.switching && s->k - s->decel.switch_index <=
                                ISF_L(isf_max_i(s->decel.retiring.max_delay, s->decel.active.max_delay))) {
    r = false;
  }
  return r;
}

/* How far back a tap can still see: the longest delay of the shapers in use (the retiring ones
 * too while a switch is in flight). The guard's windows are this, not the capacity (which a filter
 * built for retuning makes longer), so they depend on the shapers alone. */
static int64_t isf_reach(const isf_state *s) {
  int64_t r = 0;
  r = ISF_L(isf_max_i(s->accel.active.max_delay, s->decel.active.max_delay));
  if (s->accel.switching) {
    r = isf_max_i(r, ISF_L(s->accel.retiring.max_delay));
  }
  if (s->decel.switching) {
    r = isf_max_i(r, ISF_L(s->decel.retiring.max_delay));
  }
  return r;
}

/* isf_future_* for pipeline p as it will be for the next change: with the switch to `next` that
 * starts at the next step when `starts` (next_view), else as it is. */
static double isf_future(const isf_config *c, const isf_pipe *p, const isf_shaper *next, bool starts,
                         int64_t k, double final_level) {
  double f = 0.0;
  double ps = 0.0;
  if (starts) {
    ps = isf_p_at(c, p, k);
    f = isf_future_switching(c, p, next, &p->active, k, p->level, ps, k, final_level);
  } else if (p->switching) {
    f = isf_future_switching(c, p, &p->active, &p->retiring, p->switch_index, p->u_at_switch, p->p_at_switch, k,
                             final_level);
  } else {
    f = isf_future_plain(c, p, &p->active, k, final_level);
  }
  return f;
}

/* ---- the split of a change (seed Section IV-A; filter_config.hpp ChangePolicy) ---------------- */

/* kBalanced: the acceleration pipeline's lag still owed, over the moment difference. Only the
 * acceleration pipeline counts: what the ZO pipeline has in flight is its own stop, which by design
 * travels as far as the unshaped one. */
static double isf_owed_back(const isf_state *s, const isf_config *c, double sg) {
  double ob = 0.0;
  double dm = 0.0;
  double fa = 0.0;
  bool next = false;
  next = isf_switch_starts_next(s);
  if (next) {
    dm = s->pending_accel.moment - s->pending_decel.moment;
  } else {
    dm = s->accel.active.moment - s->decel.active.moment;
  }
  if (dm > 0.0) {
    fa = isf_future(c, &s->accel, &s->pending_accel, next, s->k, s->accel.level);
    ob = -sg * fa / dm;
  }
  return ob;
}

/* kBalanced (filter_config.hpp): the move's peak |u| P and the acceleration pipeline's excess e decide.
 *  - A rise above P is a new acceleration: accelerate (the seed's rule).
 *  - A rise below P undoes a dip: back through the deceleration shaper the dip went through if the
 *    dip is younger than the jitter window and within dip_return_fraction x P; otherwise accelerate,
 *    and count it in e.
 *  - A fall goes back through the acceleration shaper as far as e, and at least as far as the lag the
 *    acceleration pipeline still owes (a short jog never ends behind its start); the rest
 *    decelerates through the ZO shaper.
 *  - A move that reaches 0 and comes back the same way within the jitter window resumes. */
static void isf_split_balanced(isf_state *s, const isf_config *c, double prev, double command, double shrink,
                               double grow) {
  double sg = 0.0;
  double back = 0.0;
  double ob = 0.0;
  double from = 0.0;
  double above = 0.0;
  double below = 0.0;
  double young = 0.0;
  double dip = 0.0;
  double v = 0.0;
  bool resume = false;
  s->d_accel = 0.0;
  s->d_decel = 0.0;
  if (shrink != 0.0) {
    sg = isf_sign(prev);
    ob = isf_owed_back(s, c, sg);
    back = isf_clamp(isf_max(s->excess, ob), 0.0, fabs(shrink));
    s->excess = isf_max(0.0, s->excess - back);
    s->d_accel -= sg * back;
    s->d_decel += shrink + sg * back;
  }
  if (prev * command < 0.0) {
    s->excess = 0.0;
    s->peak = 0.0;
    s->zero_sign = 0.0;
  } else if (command == 0.0) {
    if (prev != 0.0) {
      s->zero_since = s->k;
      s->zero_sign = isf_sign(prev);
    }
  } else if (prev == 0.0) {
    sg = isf_sign(command);
    resume = sg == s->zero_sign && s->k - s->zero_since <= c->jitter_window;
    if (!resume) {
      s->excess = 0.0;
      s->peak = 0.0;
    }
    s->zero_sign = 0.0;
  }
  if (grow != 0.0) {
    sg = isf_sign(command);
    from = fabs(command) - fabs(grow);
    above = isf_max(0.0, fabs(command) - isf_max(from, s->peak));
    below = fabs(grow) - above;
    back = 0.0;
    if (below > 0.0) {
      if (!resume) {
        v = isf_u_at(c, &s->decel, s->k - c->jitter_window);
        young = sg * (v - s->decel.level);
        dip = s->excess + s->peak - from;
        back = isf_clamp(isf_min(isf_min(young, dip), c->dip_return_fraction * s->peak), 0.0, below);
      }
      s->excess += below - back;
    }
    s->d_accel += sg * (fabs(grow) - back);
    s->d_decel += sg * back;
  }
  s->peak = isf_max(s->peak, fabs(command));
}

/* ---- the guard's committed future: a ring in blocks ------------------------------------------ */

/* The value at sample m (within the capacity ahead) is fut[slot] + fut_add[slot / block]. A range
 * of samples takes an addition block by block: a whole block through fut_add, a partial one (at most
 * two per range) slot by slot, its fut_lo / fut_hi recomputed. The extremes of a range are read the
 * same way: whole blocks from fut_lo / fut_hi, which leave fut_add out so that fut_lo + fut_add is
 * exactly the smallest value (rounding is monotone). O(block + blocks) per range, not O(range):
 * about 2 sqrt(ring) where scanning the reach took up to a ring. */
static void isf_block_bounds(isf_state *s, const isf_config *c, int32_t b) {
  double lo = 0.0;
  double hi = 0.0;
  double v = 0.0;
  int32_t base = 0;
  int32_t j = 0;
  base = b * c->block;
  lo = s->fut[base];
  hi = lo;
  for (j = 0; j < c->block; ++j) {
    v = s->fut[base + j];
    lo = isf_min(lo, v);
    hi = isf_max(hi, v);
  }
  s->fut_lo[b] = lo;
  s->fut_hi[b] = hi;
}

/* Adds v to the committed future at samples a..b (a <= b, within the capacity ahead). */
static void isf_fut_range_add(isf_state *s, const isf_config *c, int64_t a, int64_t b, double v) {
  int64_t size = 0;
  int64_t first = 0;
  int64_t count = 0;
  int64_t q = 0;
  int64_t bs = 0;
  int64_t lo = 0;
  int64_t hi = 0;
  int64_t i = 0;
  int32_t slot = 0;
  int32_t blk = 0;
  size = ISF_L(c->block);
  first = a - a % size;
  count = (b - first) / size + 1;
  for (q = 0; q < count; ++q) {
    bs = first + q * size;
    lo = isf_max_i(a, bs);
    hi = isf_min_i(b, bs + size - 1);
    slot = ISF_SLOT(c, bs);
    blk = slot / c->block;
    if (lo == bs && hi == bs + size - 1) {
      s->fut_add[blk] = s->fut_add[blk] + v;
    } else {
      for (i = 0; i <= hi - lo; ++i) {
        slot = ISF_SLOT(c, lo + i);
        s->fut[slot] = s->fut[slot] + v;
      }
      isf_block_bounds(s, c, blk);
    }
  }
}

/* The committed future's value at samples a..b (a <= b) that is lowest along sg: its minimum for
 * sg > 0, its maximum for sg < 0. */
static double isf_fut_extreme(const isf_state *s, const isf_config *c, int64_t a, int64_t b, double sg) {
  double r = 0.0;
  double v = 0.0;
  int64_t size = 0;
  int64_t first = 0;
  int64_t count = 0;
  int64_t q = 0;
  int64_t bs = 0;
  int64_t lo = 0;
  int64_t hi = 0;
  int64_t i = 0;
  int32_t slot = 0;
  int32_t blk = 0;
  bool any = false;
  size = ISF_L(c->block);
  first = a - a % size;
  count = (b - first) / size + 1;
  for (q = 0; q < count; ++q) {
    bs = first + q * size;
    lo = isf_max_i(a, bs);
    hi = isf_min_i(b, bs + size - 1);
    slot = ISF_SLOT(c, bs);
    blk = slot / c->block;
    if (lo == bs && hi == bs + size - 1) {
      if (sg > 0.0) {
        v = s->fut_lo[blk] + s->fut_add[blk];
      } else {
        v = s->fut_hi[blk] + s->fut_add[blk];
      }
      if (!any || sg * v < sg * r) {
        r = v;
        any = true;
      }
    } else {
      for (i = 0; i <= hi - lo; ++i) {
        slot = ISF_SLOT(c, lo + i);
        v = s->fut[slot] + s->fut_add[blk];
        if (!any || sg * v < sg * r) {
          r = v;
          any = true;
        }
      }
    }
  }
  return r;
}

/* Clears the block of the ring that sample m (the far end of the capacity ahead) starts: its slots
 * last held samples a ring ago, which no tap sees any more. */
static void isf_fut_clear(isf_state *s, const isf_config *c, int64_t m) {
  int32_t blk = 0;
  int32_t base = 0;
  int32_t j = 0;
  blk = ISF_SLOT(c, m) / c->block;
  base = blk * c->block;
  for (j = 0; j < c->block; ++j) {
    s->fut[base + j] = 0.0;
  }
  s->fut_add[blk] = 0.0;
  s->fut_lo[blk] = 0.0;
  s->fut_hi[blk] = 0.0;
}

/* The two shapers' step responses side by side, interval by interval: isf_cursor_next moves
 * s->cur to the next samples [n, end] (n <= reach) on which both partial sums are constant (pa, pd)
 * and says whether there is one. steps_a + steps_d + 1 calls reach past the reach. */
static void isf_cursor_start(isf_state *s) {
  s->cur.ia = 0;
  s->cur.id = 0;
  s->cur.pa = 0.0;
  s->cur.pd = 0.0;
  s->cur.n = 0;
  s->cur.end = -1;
}

static bool isf_cursor_next(isf_state *s, int64_t reach) {
  int64_t nb = 0;
  bool more = false;
  s->cur.n = s->cur.end + 1;
  more = s->cur.n <= reach;
  if (more) {
    if (s->cur.ia < s->accel.active.steps) {
      if (ISF_L(s->accel.active.step_delay[s->cur.ia]) == s->cur.n) {
        s->cur.pa = s->accel.active.step_sum[s->cur.ia];
        s->cur.ia = s->cur.ia + 1;
      }
    }
    if (s->cur.id < s->decel.active.steps) {
      if (ISF_L(s->decel.active.step_delay[s->cur.id]) == s->cur.n) {
        s->cur.pd = s->decel.active.step_sum[s->cur.id];
        s->cur.id = s->cur.id + 1;
      }
    }
    nb = reach + 1;
    if (s->cur.ia < s->accel.active.steps) {
      nb = isf_min_i(nb, ISF_L(s->accel.active.step_delay[s->cur.ia]));
    }
    if (s->cur.id < s->decel.active.steps) {
      nb = isf_min_i(nb, ISF_L(s->decel.active.step_delay[s->cur.id]));
    }
    s->cur.end = nb - 1;
  }
  return more;
}

/* The maneuver invariant (docs/operator-input.md, "The invariant"). While the command holds a sign,
 * the output must not take the opposite one; after the command reaches 0 the output may return (the
 * ZO shaper's own overshoot) by at most (pmax - 1) x the speed the fall started from (`allow`). The
 * filter knows the future its changes commit it to: with the command held at its new value, the
 * output at sample m = k + n is F0(m) + delta PA(n) + x (PD(n) - PA(n)), where F0 is what the earlier
 * changes commit, PA / PD the step responses of the two shapers and x the part of this change the ZO
 * shaper takes. Each future sample bounds x on one side, so the allowed x is an interval: the
 * policy's share `x` is moved into it (the nearest point); where the bound binds, the change is
 * partly standard-shaped. Both parts stay shaped, so the residual vibration stays zero and the
 * predicted stop exact (isf_predicted_stop asks the same question for the release). Returns the ZO
 * share. O(taps x (block + blocks)) (isf_fut_extreme), only where something is in flight. k: the
 * sample of the change. */
static double isf_guard(isf_state *s, const isf_config *c, int64_t k, double prev, double command, double x,
                        double allow, bool commit) {
  double delta = 0.0;
  double sg = 0.0;
  double wmax = 0.0;
  double wmin = 0.0;
  double bound = 0.0;
  double lo = 0.0;
  double hi = 0.0;
  double f0 = 0.0;
  double pa = 0.0;
  double pd = 0.0;
  double qd = 0.0;
  double r = 0.0;
  double v = 0.0;
  double out = 0.0;
  double low = 0.0;
  double blo = 0.0;
  double bhi = 0.0;
  int64_t n = 0;
  int64_t nlo = 0;
  int64_t window = 0;
  int64_t reach = 0;
  int32_t pass = 0;
  int32_t q = 0;
  bool feasible = true;
  bool more = false;
  delta = command - prev;
  out = x;
  s->guard_feasible = true;
  /* Rounding-level crossings (the committed future is a sum of many taps) do not bind: without this
     slack, inputs 1 ulp apart could take different splits. */
  allow = allow + 1e-12 * (fabs(prev) + fabs(command) + s->fall_from);
  if (command != 0.0) {
    sg = isf_sign(command);
  } else {
    sg = isf_sign(prev);
  }
  /* The reversal exception: until the old direction's motion is at rest (a capacity after the
     command reversed), only the samples after that must be on the new side. */
  window = isf_reach(s);
  nlo = isf_max_i(0, s->reversed_at + window + 1 - k);
  if (delta != 0.0) {
    /* First the bound the last scan left: a change moves the future by at most its size times the
       largest partial sum against sg, and by at least its size times the smallest along it. */
    wmax = isf_max(s->accel.active.pmax, s->decel.active.pmax);
    wmin = isf_min(0.0, isf_min(s->accel.active.pmin, s->decel.active.pmin));
    if (sg * delta < 0.0) {
      bound = s->lb - fabs(delta) * wmax;
    } else {
      bound = s->lb + fabs(delta) * wmin;
    }
    if (s->lb_sign == sg && bound >= -allow) {
      if (commit) {
        s->lb = bound;
      }
    } else {
      reach = ISF_L(isf_max_i(s->accel.active.max_delay, s->decel.active.max_delay));
      if (s->accel.switching || s->decel.switching) {
        reach = c->capacity;
      }
      lo = isf_min(0.0, delta);
      hi = isf_max(0.0, delta);
      blo = lo;
      bhi = hi;
      /* Pass 0 narrows [lo, hi]; pass 1 (committing) records the bound for the split chosen. On each
         interval of constant partial sums the bound binds where the committed future is lowest
         along sg, and every expression below is monotone in it: its extreme gives the interval's. */
      for (pass = 0; pass < 2; ++pass) {
        if (pass == 0 || commit) {
          low = sg * command;
          isf_cursor_start(s);
          for (q = 0; q <= s->accel.active.steps + s->decel.active.steps; ++q) {
            more = isf_cursor_next(s, reach);
            if (more) {
              n = isf_max_i(s->cur.n, nlo);
              if (n <= s->cur.end) {
                v = isf_fut_extreme(s, c, k + n, k + s->cur.end, sg);
                f0 = s->fut_level + v;
                pa = s->cur.pa;
                pd = s->cur.pd;
                if (pass == 0) {
                  r = -allow - sg * (f0 + delta * pa);
                  qd = sg * (pd - pa);
                  if (qd > 0.0) {
                    lo = isf_max(lo, r / qd);
                  } else if (qd < 0.0) {
                    hi = isf_min(hi, r / qd);
                  } else if (r > 0.0) {
                    feasible = false;
                  }
                } else {
                  low = isf_min(low, sg * ((f0 + delta * pa) + out * (pd - pa)));
                }
              }
            }
          }
        }
        if (pass == 0) {
          if (feasible && lo <= hi) {
            out = isf_clamp(x, lo, hi);
          } else {
            s->guard_feasible = false;
            /* No split keeps every future sample within the bound (a re-engage smaller than a return
               still in flight): the middle of the two binding sides. */
            out = isf_clamp(0.5 * (lo + hi), blo, bhi);
          }
        }
      }
      if (commit) {
        s->lb = low;
        s->lb_sign = sg;
        if (!s->guard_feasible) {
          /* The committed future breaks the bound somewhere before k + reach: the output may be held
             until then, so a predicted stop is an estimate. */
          s->held_until = k + reach;
        }
      }
#ifdef ISF_TRACE
      ISF_TRACE(k, prev, command, x, lo, hi, feasible, out, low, nlo, reach);
#endif
    }
  }
  return out;
}

/* The committed future after a change of d_accel / d_decel at sample k (config guard): each part's
 * step response minus its final value, over the taps' reach, interval by interval. */
static void isf_fut_add(isf_state *s, const isf_config *c, int64_t k) {
  int64_t reach = 0;
  int32_t q = 0;
  bool more = false;
  reach = ISF_L(isf_max_i(s->accel.active.max_delay, s->decel.active.max_delay));
  isf_cursor_start(s);
  for (q = 0; q <= s->accel.active.steps + s->decel.active.steps; ++q) {
    more = isf_cursor_next(s, reach);
    if (more) {
      isf_fut_range_add(s, c, k + s->cur.n, k + s->cur.end,
                        s->d_accel * (s->cur.pa - 1.0) + s->d_decel * (s->cur.pd - 1.0));
    }
  }
}

/* The speed a fall from prev to command starts from (the guard's bound after a stop): a rise or a
 * reversal sets it to the new |command|; a fall after a hold longer than every delay starts a new
 * run of falls at |prev|; a fall within a run keeps it. */
static double isf_fall_from(const isf_state *s, double prev, double command) {
  double f = 0.0;
  int64_t window = 0;
  window = isf_reach(s);
  f = s->fall_from;
  if (prev * command < 0.0 || command * s->last_sign < 0.0) {
    f = fabs(command);
  } else if (fabs(command) > fabs(prev)) {
    /* A rise starts a new run, unless it re-engages within a capacity of a stop whose return may
       still be in flight: that return keeps its bound. */
    if (prev == 0.0 && s->k + 1 - s->zero_at <= window) {
      f = isf_max(f, fabs(command));
    } else {
      f = fabs(command);
    }
  } else if (fabs(command) < fabs(prev) && s->steady > window) {
    f = fabs(prev);
  }
  return f;
}

/* ---- retuning ------------------------------------------------------------------------------- */

static void isf_copy_shaper(isf_shaper *dst, const isf_shaper *src) {
  int32_t j = 0;
  for (j = 0; j < src->taps; ++j) {
    dst->amp[j] = src->amp[j];
    dst->delay[j] = src->delay[j];
  }
  for (j = 0; j < src->steps; ++j) {
    dst->step_delay[j] = src->step_delay[j];
    dst->step_sum[j] = src->step_sum[j];
  }
  dst->taps = src->taps;
  dst->moment = src->moment;
  dst->abs_sum = src->abs_sum;
  dst->pmax = src->pmax;
  dst->pmin = src->pmin;
  dst->max_delay = src->max_delay;
  dst->steps = src->steps;
}

/* A switch in flight has ended before a new one starts, so the pipeline is its active shaper alone
 * and the retiring one can be dropped. */
static void isf_start_switch(const isf_config *c, isf_pipe *p, const isf_shaper *next, int64_t k) {
  double v = 0.0;
  isf_copy_shaper(&p->retiring, &p->active);
  isf_copy_shaper(&p->active, next);
  p->switching = true;
  p->switch_index = k;
  p->u_at_switch = p->level;
  v = isf_p_at(c, p, k);
  p->p_at_switch = v;
}

/* ---- the step ------------------------------------------------------------------------------- */

static void isf_reset(isf_state *s, const isf_config *c) {
  int64_t n = 0;
  int32_t j = 0;
  if (c->guard) {
    for (n = 0; n <= c->ring_mask; ++n) {
      s->fut[ISF_SLOT(c, n)] = 0.0;
    }
    for (j = 0; j < c->blocks; ++j) {
      s->fut_add[j] = 0.0;
      s->fut_lo[j] = 0.0;
      s->fut_hi[j] = 0.0;
    }
  }
  s->accel.switching = false;
  s->accel.level = 0.0;
  s->accel.anchor_index = 0;
  s->accel.anchor_level = 0.0;
  s->decel.switching = false;
  s->decel.level = 0.0;
  s->decel.anchor_index = 0;
  s->decel.anchor_level = 0.0;
  s->k = -1;
  s->steady = 0;
  s->settled = false;
  s->last_command = 0.0;
  s->last_output = 0.0;
  s->last_ideal = 0.0;
  s->position = 0.0;
  s->position_comp = 0.0;
  s->peak = 0.0;
  s->excess = 0.0;
  s->zero_sign = 0.0;
  s->zero_since = 0;
  s->fall_from = 0.0;
  s->last_sign = 0.0;
  s->zero_at = ISF_NEVER;
  s->return_bound = 0.0;
  s->reversed_at = ISF_NEVER;
  s->d_accel = 0.0;
  s->d_decel = 0.0;
  s->fut_level = 0.0;
  s->lb = 0.0;
  s->lb_sign = 0.0;
  s->last_clamp = ISF_NEVER;
  s->held_until = ISF_NEVER;
  s->prediction_status = 0u;
  s->status = 0u;
  s->busy = s->pending;
}

/* E-stop mode, a fall: the deceleration is unshaped, so the acceleration still in flight must not
 * finish on top of it (finding 32). The acceleration pipeline holds from now on the value it outputs
 * now (a), and the fall goes straight to the command (to 0 first through a reversal, whose new
 * direction then accelerates through the shaper). A slow-down while still accelerating instead
 * accelerates from where the output is to the command. The output never passes the command. */
static void isf_estop_fall(isf_state *s, const isf_config *c, double prev, double command) {
  double a = 0.0;
  double sg = 0.0;
  double held = 0.0;
  double to = 0.0;
  isf_write(c, &s->accel, s->k);
  a = isf_shaped(c, &s->accel, s->k, s->k);
  s->accel.switching = false;
  s->accel.anchor_index = s->k;
  s->accel.anchor_level = a;
  sg = isf_sign(prev);
  held = a + s->decel.level;
  to = command;
  if (prev * command < 0.0) {
    to = 0.0;
  }
  if (sg * to <= sg * held) {
    s->decel.level = to - a;
    s->accel.level = a + (command - to);
  } else {
    s->accel.level = command - s->decel.level;
  }
  s->excess = 0.0;
  s->d_accel = 0.0;
  s->d_decel = 0.0;
}

/* The prediction assumes the output follows the ideal shaped command; with clamping it is exact only
 * if nothing clamps between now and the stop: an estimate when something clamped within the shapers'
 * reach, or when the release itself could clamp (bounded by the sum of |amplitudes|). */
static void isf_prediction_flag(isf_state *s, const isf_config *c, double command, double ideal) {
  double gain = 0.0;
  bool recent = false;
  bool may = false;
  s->prediction_status = 0u;
  recent = s->k - s->last_clamp <= c->capacity + 1 || s->k <= s->held_until;
  if (c->clamp) {
    gain = isf_max(s->accel.active.abs_sum, s->decel.active.abs_sum);
    may = fabs(command) * gain > c->max_acceleration * c->ts ||
          fabs(ideal) + fabs(command) * gain > c->max_velocity;
  }
  if (recent || may) {
    s->prediction_status = ISF_STATUS_PREDICTION_ESTIMATE;
  }
}

/* One sample: returns the shaped velocity; s->status holds the status bits. */
static double isf_step(isf_state *s, const isf_config *c, double command) {
  uint32_t status = 0u;
  double prev = 0.0;
  double shrink = 0.0;
  double grow = 0.0;
  double ideal = 0.0;
  double yd = 0.0;
  double y = 0.0;
  double max_step = 0.0;
  double step = 0.0;
  double t = 0.0;
  double allow = 0.0;
  double x = 0.0;
  double tol = 0.0;
  double sg = 0.0;
  int64_t window = 0;
  bool settled = false;
  bool start = false;
  /* NaN/inf (x - x is NaN for both; portable where isfinite() is not) or out of range: hold. */
  if (command != command || command - command != 0.0) {
    status |= ISF_STATUS_INVALID_COMMAND;
    command = s->last_command;
  } else if (fabs(command) > c->max_command) {
    status |= ISF_STATUS_COMMAND_OUT_OF_RANGE;
    command = s->last_command;
  }
  /* Switches in flight end once no tap can still see the frozen history. */
  if (s->accel.switching &&
      s->k - s->accel.switch_index > ISF_L(isf_max_i(s->accel.retiring.max_delay, s->accel.active.max_delay))) {
    s->accel.switching = false;
  }
  if (s->decel.switching &&
      s->k - s->decel.switch_index > ISF_L(isf_max_i(s->decel.retiring.max_delay, s->decel.active.max_delay))) {
    s->decel.switching = false;
  }
  if (s->pending) {
    if (s->accel.switching || s->decel.switching) {
      status |= ISF_STATUS_RETUNE_PENDING;
    } else {
      start = true;
    }
  }
  if (start) {
    isf_start_switch(c, &s->accel, &s->pending_accel, s->k);
    if (c->dual) {
      isf_start_switch(c, &s->decel, &s->pending_decel, s->k);
    }
    s->pending = false;
    s->steady = 0;
  }
  s->busy = s->pending || s->accel.switching || s->decel.switching;

  /* The split: the part of the change towards 0 (shrink) and the part away from it (grow). */
  prev = s->last_command;
  s->d_accel = 0.0;
  s->d_decel = 0.0;
  if (!c->dual) {
    s->d_accel = command - prev;
  } else {
    if (prev * command < 0.0) {
      shrink = -prev;
      grow = command;
    } else if (fabs(command) >= fabs(prev)) {
      grow = command - prev;
    } else {
      shrink = command - prev;
    }
    s->d_accel = grow;
    if (c->balanced) {
      isf_split_balanced(s, c, prev, command, shrink, grow);
    } else {
      s->d_decel = shrink;
    }
  }
  /* The guard's bookkeeping: where the current run of falls started, when the command last reversed. */
  s->fall_from = isf_fall_from(s, prev, command);
  if (command * s->last_sign < 0.0) {
    /* The command reversed, directly or through 0 (a stop, then the other way). */
    s->reversed_at = s->k + 1;
  }
  if (command != 0.0) {
    s->last_sign = isf_sign(command);
  } else if (prev != 0.0) {
    s->zero_at = s->k + 1;
  }
  if (command == 0.0 && prev != 0.0) {
    s->return_bound = (s->decel.active.pmax - 1.0) * s->fall_from;
  }
  if (c->guard && command != prev && !start) {
    allow = 0.0;
    if (command == 0.0) {
      allow = s->return_bound;
    }
    if (command != 0.0 && fabs(command) < fabs(prev) && prev * command > 0.0) {
      /* A slow-down keeps a reserve: the committed future stays above reserve x the new command, so
         that a further slow-down (through the acceleration shaper, at most its own size) stays on
         the command's side too. */
      allow = -c->reserve * fabs(command);
    }
    x = isf_guard(s, c, s->k + 1, prev, command, s->d_decel, allow, true);
    if (x != s->d_decel) {
      /* A rise moved into the ZO pipeline is not acceleration the next fall must return through the
         acceleration shaper (an up and its down through one shaper: no lag, no ratchet). */
      if (command * (x - s->d_decel) > 0.0) {
        s->excess = isf_max(0.0, s->excess - fabs(x - s->d_decel));
      }
      s->d_decel = x;
      s->d_accel = (command - prev) - x;
    }
  }
  s->last_command = command;
  s->k = s->k + 1;
  if (command == prev) {
    s->steady = s->steady + 1;
  } else {
    s->steady = 0;
  }

  settled = s->steady > c->capacity && !s->accel.switching && !s->decel.switching;
  if (settled) {
    /* Every U in reach of a tap equals the level: re-anchor both pipelines so the levels and prefix
       sums cannot drift over long runs, and the output is exactly the command. */
    s->accel.level = command;
    s->decel.level = 0.0;
    s->accel.anchor_index = s->k + 1;
    s->accel.anchor_level = s->accel.level;
    s->decel.anchor_index = s->k + 1;
    s->decel.anchor_level = s->decel.level;
    ideal = command;
    if (c->guard) {
      s->fut_level = command;
      s->lb = fabs(command);
      s->lb_sign = isf_sign(command);
    }
  } else {
    if (c->estop && (prev * command < 0.0 || fabs(command) < fabs(prev))) {
      isf_estop_fall(s, c, prev, command);
    }
    s->accel.level += s->d_accel;
    s->decel.level += s->d_decel;
    isf_write(c, &s->accel, s->k);
    isf_write(c, &s->decel, s->k);
    if (c->guard && command != prev) {
      isf_fut_add(s, c, s->k);
      s->fut_level = s->accel.level + s->decel.level;
    }
    ideal = isf_shaped(c, &s->accel, s->k, s->k);
    if (c->dual) {
      yd = isf_shaped(c, &s->decel, s->k, s->k);
      ideal = ideal + yd;
    } else {
      ideal = ideal + 0.0;
    }
  }

  /* The invariant's last resort: where no split could keep the committed future on the command's
     side (isf_guard found no feasible share), the output is held at the bound instead. */
  y = ideal;
  window = isf_reach(s);
  if (c->guard && s->k - s->reversed_at > window) {
    /* The guard works on its own sum of the committed future; the output's sum of the same taps
       differs by rounding: below 1e-9 of the move's speed a crossing is rounding, not motion. */
    tol = 1e-9 * s->fall_from;
    if (command != 0.0) {
      sg = isf_sign(command);
      if (sg * y < -tol) {
        y = 0.0;
        status |= ISF_STATUS_DIRECTION_HELD;
      }
    } else if (s->last_sign * y < -s->return_bound - tol) {
      y = -s->last_sign * s->return_bound;
      status |= ISF_STATUS_DIRECTION_HELD;
    }
  }
  /* Drive limits. */
  max_step = c->max_acceleration * c->ts;
  if (c->limit_acceleration && fabs(y - s->last_output) > max_step * (1.0 + 1e-12)) {
    status |= ISF_STATUS_ACCELERATION_LIMIT;
    if (c->clamp) {
      if (y - s->last_output < 0.0) {
        y = s->last_output - max_step;
      } else {
        y = s->last_output + max_step;
      }
    }
  }
  if (c->limit_velocity && fabs(y) > c->max_velocity * (1.0 + 1e-12)) {
    status |= ISF_STATUS_VELOCITY_LIMIT;
    if (c->clamp) {
      if (y < 0.0) {
        y = -c->max_velocity;
      } else {
        y = c->max_velocity;
      }
    }
  }
  if (y != ideal) {
    s->last_clamp = s->k;
  }
  /* Settled: the pipelines hold the command and the output stays: it is the shaped command, or,
     clamped, no longer moves (a drive limit's ramp to the command is not at rest yet). */
  s->settled = settled && (y == ideal || y == s->last_output);
  s->last_output = y;
  s->last_ideal = ideal;
  /* Neumaier-compensated position: 1e9 samples of Ts y keep ~1e-15 relative error. */
  step = c->ts * y;
  t = s->position + step;
  if (fabs(s->position) >= fabs(step)) {
    s->position_comp += (s->position - t) + step;
  } else {
    s->position_comp += (step - t) + s->position;
  }
  s->position = t;
  isf_prediction_flag(s, c, command, ideal);
  status |= s->prediction_status;
  if (c->guard && (s->k + 1 + c->capacity) % ISF_L(c->block) == 0) {
    /* The next step's future reaches a new block (stale since a ring ago). */
    isf_fut_clear(s, c, s->k + 1 + c->capacity);
  }
  s->status = status;
  return y;
}

/* Where the output comes to rest if the command is 0 from the next sample on, counting a retune
 * handed over since the last step. future_sum is linear in the final level with slope -moment of the
 * shaper new changes enter, so the split of the release only moves it. The guard may move part of
 * a release's ZO share to the acceleration shaper; the prediction reads that split (isf_guard),
 * so it stays the stop the next step will commit to. */
static double isf_predicted_stop(isf_state *s, const isf_config *c) {
  double sg = 0.0;
  double ff = 0.0;
  double allow = 0.0;
  double x = 0.0;
  double future = 0.0;
  double fa = 0.0;
  double fd = 0.0;
  double to_accel = 0.0;
  double to_decel = 0.0;
  double back = 0.0;
  double dm = 0.0;
  double owed = 0.0;
  double ma = 0.0;
  double md = 0.0;
  double command = 0.0;
  double r = 0.0;
  bool next = false;
  command = s->last_command;
  next = isf_switch_starts_next(s);
  if (next) {
    ma = s->pending_accel.moment;
    md = s->pending_decel.moment;
  } else {
    ma = s->accel.active.moment;
    md = s->decel.active.moment;
  }
  fa = isf_future(c, &s->accel, &s->pending_accel, next, s->k, s->accel.level);
  future = fa;
  to_accel = -command;
  to_decel = 0.0;
  if (c->dual) {
    fd = isf_future(c, &s->decel, &s->pending_decel, next, s->k, s->decel.level);
    future += fd;
    back = 0.0;
    sg = isf_sign(command);
    if (c->balanced && command != 0.0) {
      dm = ma - md;
      owed = 0.0;
      if (dm > 0.0) {
        owed = -sg * fa / dm;
      }
      back = isf_clamp(isf_max(s->excess, owed), 0.0, fabs(command));
    }
    to_accel = -sg * back;
    to_decel = -command - to_accel;
    if (c->guard && command != 0.0 && !next) {
      /* The release as the next step would split it (isf_step: the guard after the policy). */
      ff = isf_fall_from(s, command, 0.0);
      allow = (s->decel.active.pmax - 1.0) * ff;
      x = isf_guard(s, c, s->k + 1, command, 0.0, to_decel, allow, false);
      if (!s->guard_feasible) {
        /* The release could not be split within the bound: the output would be held (isf_step). */
        s->prediction_status = s->prediction_status | ISF_STATUS_PREDICTION_ESTIMATE;
      }
      if (x != to_decel) {
        to_decel = x;
        to_accel = -command - x;
      }
    }
    future -= ma * to_accel + md * to_decel;
  } else {
    future -= ma * to_accel;
  }
  if (c->estop && command != 0.0) {
    future = 0.0;
  }
  r = s->position + s->position_comp + c->ts * future;
  return r;
}

#endif /* ISF_FILTER_STEP_H */
