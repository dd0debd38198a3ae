/* step_rings.h - inshape's real-time step: the pipelines' rings and the sums the predicted stop
 * reads.
 * The step is written once in parts: filter_step.h opens it and states the C subset, and
 * src/core/sources.cmake lists the parts in order (compiled by filter.cpp, embedded in the C
 * export, translated to Structured Text). */
#ifndef ISF_STEP_RINGS_H
#define ISF_STEP_RINGS_H

/* ---- rings ---------------------------------------------------------------------------------- */

static isf_real isf_u_at(const isf_config *c, const isf_pipe *p, int64_t i) {
  isf_real v = 0.0;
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
static isf_real isf_shaped(const isf_config *c, const isf_pipe *p, int64_t m, int64_t kc) {
  isf_real y = 0.0;
  isf_real v = 0.0;
  isf_real mid = 0.0;
  int64_t i = 0;
  int32_t j = 0;
  /* (filter_step.h, ISF_CENTER: 0 in double, where v - 0 and y + 0 leave every bit as it was) */
  mid = ISF_CENTER(p->level);
  if (!p->switching) {
    for (j = 0; j < p->active.taps; ++j) {
      i = m - ISF_L(p->active.delay[j]);
      if (i > kc) {
        i = kc;
      }
      v = isf_u_at(c, p, i);
      y += p->active.amp[j] * (v - mid);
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
      y += p->retiring.amp[j] * (v - mid);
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
  y = y + mid;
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

#endif /* ISF_STEP_RINGS_H */
