/* step_guard.h - inshape's real-time step: the maneuver guard: the committed future in blocks, and
 * the bound on a change's split.
 * The step is written once in parts: filter_step.h opens it and states the C subset, and
 * src/core/sources.cmake lists the parts in order (compiled by filter.cpp, embedded in the C
 * export, translated to Structured Text). */
#ifndef ISF_STEP_GUARD_H
#define ISF_STEP_GUARD_H

/* ---- the guard's committed future: a ring in blocks ------------------------------------------ */

/* The value at sample m (within the capacity ahead) is fut[slot] + fut_add[slot / block]. A range
 * of samples takes an addition block by block: a whole block through fut_add, a partial one (at most
 * two per range) slot by slot, its fut_lo / fut_hi recomputed. The extremes of a range are read the
 * same way: whole blocks from fut_lo / fut_hi, which leave fut_add out so that fut_lo + fut_add is
 * exactly the smallest value (rounding is monotone). O(block + blocks) per range, not O(range):
 * about 2 sqrt(ring) where scanning the reach took up to a ring. */
static void isf_block_bounds(isf_state *s, const isf_config *c, int32_t b) {
  isf_real lo = 0.0;
  isf_real hi = 0.0;
  isf_real v = 0.0;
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
static void isf_fut_range_add(isf_state *s, const isf_config *c, int64_t a, int64_t b, isf_real v) {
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
static isf_real isf_fut_extreme(const isf_state *s, const isf_config *c, int64_t a, int64_t b, isf_real sg) {
  isf_real r = 0.0;
  isf_real v = 0.0;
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
static isf_real isf_guard(isf_state *s, const isf_config *c, int64_t k, isf_real prev, isf_real command, isf_real x,
                          isf_real allow, bool commit) {
  isf_real delta = 0.0;
  isf_real sg = 0.0;
  isf_real wmax = 0.0;
  isf_real wmin = 0.0;
  isf_real bound = 0.0;
  isf_real lo = 0.0;
  isf_real hi = 0.0;
  isf_real f0 = 0.0;
  isf_real pa = 0.0;
  isf_real pd = 0.0;
  isf_real qd = 0.0;
  isf_real r = 0.0;
  isf_real v = 0.0;
  isf_real out = 0.0;
  isf_real low = 0.0;
  isf_real blo = 0.0;
  isf_real bhi = 0.0;
  isf_real cap = 0.0;
  isf_real least = 0.0;
  double need = 0.0;
  int64_t n = 0;
  int64_t nlo = 0;
  int64_t window = 0;
  int64_t reach = 0;
  int32_t pass = 0;
  int32_t q = 0;
  bool feasible = true;
  bool more = false;
  bool floored = false;
  delta = command - prev;
  out = x;
  s->guard_feasible = true;

  /* Rounding-level crossings (the committed future is a sum of many taps) do not bind: without this
     slack, inputs 1 ulp apart could take different splits. */
  allow = allow + ISF_SLACK_GUARD * (fabs(prev) + fabs(command) + s->fall_from);
  if (command != 0.0) {
    sg = isf_sign(command);
  } else {
    sg = isf_sign(prev);
  }
  /* The reversal exception: until the old direction's motion is at rest (a capacity after the
     command reversed), only the samples after that must be on the new side. */
  window = isf_reach(s);
  nlo = isf_max_i(0, s->reversed_at + window + 1 - k);
  /* Rule 3's floor (step_split.h, isf_stop_need): a stop keeps at least the need in the acceleration
     pipeline, i.e. sg x >= need - |delta| (x = delta + sg back). The guard may move the rest of the
     split; where rules 1 and 2 leave no split above the floor, the output is held (which only moves
     it towards sg), not the move behind its start. */
  if (command == 0.0 && prev != 0.0) {
    floored = isf_stop_counts(s, c);
    if (floored) {
      need = isf_stop_need(s, sg);
      least = need - fabs(delta);
    }
  }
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
      /* The split's own range is [min(0, delta), max(0, delta)] (each pipeline takes a part of the
         change). Beyond it one pipeline takes more than the change and the other the difference the
         other way: a distance-neutral pair through two zero-vibration shapers (PD - PA), which can lift
         a committed future no split within the range keeps on the command's side (a ramped slow-down
         after the ZO overshoot of its earlier steps, a re-engage into a stop's return). It moves the
         rest position by the pair's size x (M_acc - M_dec), forward, instead of holding the output
         (unshaped). By at most |delta| either side: the two parts then add up to at most
         3 |delta|, which bounds the residual vibration of the digitized shapers (the campaign
         asserts it). clamp(x, lo, hi) picks the range's own point whenever one is feasible. */
      blo = isf_min(0.0, delta);
      bhi = isf_max(0.0, delta);
      lo = blo - fabs(delta);
      hi = bhi + fabs(delta);
      /* A stop's rule-3 pair may go beyond |delta| (isf_fall_back): as far as its floor, no further. */
      if (floored) {
        if (sg > 0.0) {
          hi = isf_max(hi, least);
          lo = isf_max(lo, least);
        } else {
          lo = isf_min(lo, -least);
          hi = isf_min(hi, -least);
        }
      }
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
               still in flight): the middle of the two binding sides, as far as the acceleration
               pipeline's excess allows. Moving a fall's share from the standard shaper into the ZO
               one, or a rise's the other way, leaves acceleration level the policy would not have
               (isf_step counts it in e); repeated on every change of creep chatter into a stop's
               return, it was the seed's rule (rises accelerate, falls decelerate), whose lag ratchets:
               the move ended up to 2.7 x its top speed [m/s -> m] behind its start (rule 3). So
               the middle may add to e only up to dip_return_fraction x the move's peak. */
            out = isf_clamp(0.5 * (lo + hi), blo, bhi);
            cap = c->dip_return_fraction * s->peak;
            if (sg * (out - x) < isf_min(0.0, s->excess - cap)) {
              out = x + sg * isf_min(0.0, s->excess - cap);
            }
            out = isf_clamp(out, blo, bhi);
            if (floored && sg * out < least) {
              out = sg * least;
            }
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

/* The last resort, shaped. Where no split keeps the committed future on the command's side, the
 * output at sample k is held at the bound (isf_step): it differs from the shaped output by h, an
 * unshaped pulse that would leave residual sway (13 % of the unshaped command's on a ramped slow-down
 * to creep). Sent into the acceleration pipeline as a one-sample pulse of U of h / A0 (A0: the
 * shaper's taps at delay 0), it puts out exactly that h now and h A_j / A0 at k + d_j: the pulse goes
 * through a zero-vibration shaper (seed Section II), so the hold leaves only the digitized shaper's
 * own residual, and the predicted stop reads the rest of it from the prefix sums like any change.
 * Those later taps point where h points (the command's side, or the stopped move's), so they cannot
 * break the bound; they are used only when every tap is >= 0 (ZV, ZVD, EI; a shaper with a negative
 * tap, or none at delay 0, keeps the unshaped hold). But they are forward motion the operator did
 * not command (the held return comes back as a surge one tap later: up to 1.7 x the top speed with
 * ZVD after a re-engage into a stop's return), so each later tap may lift the committed output at
 * its sample only up to pmax x |command| (pmax: the ZO shaper's largest partial sum, 1.82 for ZV-ZO:
 * as fast as a ZO-shaped step to the command itself goes; after a stop, 0: no motion past rest),
 * and the pulse shrinks to the tightest tap; what it cannot shape stays the unshaped hold. Returns
 * the part of h the pulse puts out now (A0 q). */
static double isf_hold_pulse(isf_state *s, const isf_config *c, double command, double h) {
  isf_real a0 = 0.0;
  double q = 0.0;
  double room = 0.0;
  double ceiling = 0.0;
  double v = 0.0;
  double part = 0.0;
  double whole = 0.0;
  int64_t m = 0;
  int32_t j = 0;
  int32_t slot = 0;
  isf_real sg = 0.0;
  bool ok = true;
  for (j = 0; j < s->accel.active.taps; ++j) {
    if (s->accel.active.amp[j] < 0.0) {
      ok = false;
    }
    if (s->accel.active.delay[j] == 0) {
      a0 = a0 + s->accel.active.amp[j];
    }
  }
  ok = ok && a0 > 0.0;
  if (ok) {
    sg = isf_sign(h);
    ceiling = s->decel.active.pmax * fabs(command);
    whole = fabs(h) / a0;
    q = whole;
    for (j = 0; j < s->accel.active.taps; ++j) {
      if (s->accel.active.delay[j] > 0 && s->accel.active.amp[j] > 0.0) {
        m = s->k + ISF_L(s->accel.active.delay[j]);
        v = isf_fut_extreme(s, c, m, m, sg);
        room = ceiling - sg * (s->fut_level + v);
        q = isf_min(q, isf_max(0.0, room) / s->accel.active.amp[j]);
      }
    }
    q = sg * q;
  }
  if (q != 0.0) {
    slot = ISF_SLOT(c, s->k);
    s->accel.u[slot] = s->accel.u[slot] + q;
    s->accel.p[slot] = s->accel.p[slot] + q;
    for (j = 0; j < s->accel.active.taps; ++j) {
      if (s->accel.active.delay[j] > 0) {
        m = s->k + ISF_L(s->accel.active.delay[j]);
        isf_fut_range_add(s, c, m, m, q * s->accel.active.amp[j]);
      }
    }
    if (sg * s->lb_sign < 0.0) {
      /* The bound from the last scan holds for additions on its side only. */
      s->lb_sign = 0.0;
    }
    s->pulsed_until = s->k + ISF_L(s->accel.active.max_delay);
    if (fabs(q) == whole) {
      part = h;
    } else {
      part = a0 * q;
    }
  }
  return part;
}

#endif /* ISF_STEP_GUARD_H */
