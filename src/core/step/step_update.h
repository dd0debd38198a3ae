/* step_update.h - inshape's real-time step: the per-sample update (the fall bound, retuning, reset,
 * the E-stop fall, the step itself).
 * The step is written once in parts: filter_step.h opens it and states the C subset, and
 * src/core/sources.cmake lists the parts in order (compiled by filter.cpp, embedded in the C
 * export, translated to Structured Text). */
#ifndef ISF_STEP_UPDATE_H
#define ISF_STEP_UPDATE_H

/* The speed a fall from prev to command starts from (the guard's bound after a stop): a rise or a
 * reversal sets it to the new |command|; a fall after a hold longer than every delay starts a new
 * run of falls at |prev|; a fall within a run keeps it. */
static isf_real isf_fall_from(const isf_state *s, isf_real prev, isf_real command) {
  isf_real f = 0.0;
  int64_t window = 0;
  int64_t held = 0;
  window = isf_reach(s);
  /* The hold counts from the last switch's start too (a start restarted it before isf_step's
     settling could end a switch; the guard's runs keep the bounds they were tested with). */
  held = isf_min_i(s->steady, s->k - s->accel.switch_index);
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
  } else if (fabs(command) < fabs(prev) && held > window) {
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
  s->accel.switch_index = ISF_NEVER;
  s->accel.level = 0.0;
  s->accel.anchor_index = 0;
  s->accel.anchor_level = 0.0;
  s->decel.switching = false;
  s->decel.switch_index = ISF_NEVER;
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
  s->move_start = ISF_NEVER;
  s->last_rise = ISF_NEVER;
  s->resumed_at = ISF_NEVER;
  s->resume_sum = 0.0;
  s->move_exact = false;
  s->move_sum = 0.0;
  s->move_accel = 0.0;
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
  s->pulsed_until = ISF_NEVER;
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
static void isf_prediction_flag(isf_state *s, const isf_config *c, isf_real command, isf_real ideal) {
  isf_real gain = 0.0;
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

/* Switches in flight end once no tap can still see the frozen history: at the start of a step, and
 * in the predicted stop, which must see the pipelines as the release's step will (a hoisting
 * release at the sample a switch ended split its fall with the switching view's owed lag and
 * stopped 0.24 m from its prediction, unflagged). */
static void isf_end_switches(isf_state *s) {
  if (s->accel.switching &&
      s->k - s->accel.switch_index > ISF_L(isf_max_i(s->accel.retiring.max_delay, s->accel.active.max_delay))) {
    s->accel.switching = false;
  }
  if (s->decel.switching &&
      s->k - s->decel.switch_index > ISF_L(isf_max_i(s->decel.retiring.max_delay, s->decel.active.max_delay))) {
    s->decel.switching = false;
  }
}

/* One sample: returns the shaped velocity; s->status holds the status bits. */
static isf_real isf_step(isf_state *s, const isf_config *c, isf_real command) {
  uint32_t status = 0u;
  double prev = 0.0; /* double: the split of command - prev is exact (filter_state.h) */
  double shrink = 0.0;
  double grow = 0.0;
  isf_real ideal = 0.0;
  bool may_pulse = false;
  isf_real held_y = 0.0;
  double shaped = 0.0;
  isf_real yd = 0.0;
  isf_real y = 0.0;
  isf_real max_step = 0.0;
  double step = 0.0;
  double t = 0.0;
  isf_real allow = 0.0;
  isf_real x = 0.0;
  isf_real share = 0.0;
  isf_real tol = 0.0;
  isf_real sg = 0.0;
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
  isf_end_switches(s);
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
    /* The policy's share as the guard sees it (a float export's guard works in isf_real): moved only
       if the guard moved it. */
    share = s->d_decel;
    x = isf_guard(s, c, s->k + 1, prev, command, share, allow, true);
    if (x != share) {
      /* A rise moved into the ZO pipeline is not acceleration the next fall must return through the
         acceleration shaper (an up and its down through one shaper: no lag, no ratchet); a fall
         moved out of the acceleration pipeline, or a rise into it, is (the guard's last resort). */
      sg = isf_sign(command);
      if (command == 0.0) {
        sg = isf_sign(prev);
      }
      if (sg * (x - s->d_decel) > 0.0) {
        s->excess = isf_max(0.0, s->excess - fabs(x - s->d_decel));
      } else {
        s->excess = s->excess + fabs(x - s->d_decel);
      }
      s->d_decel = x;
      s->d_accel = (command - prev) - x;
    }
  }
  /* Rule 3's account of the move (step_split.h, isf_stop_need): its commands and the changes its
     acceleration pipeline received, exact while no retune is in flight. */
  s->move_sum = s->move_sum + command;
  s->move_accel = s->move_accel + s->d_accel;
  if (s->busy) {
    s->move_exact = false;
  }
  s->last_command = command;
  s->resume_sum = s->resume_sum + command;
  s->k = s->k + 1;
  if (command == prev) {
    s->steady = s->steady + 1;
  } else {
    s->steady = 0;
  }

  settled = s->steady > c->capacity && s->k > s->pulsed_until;
  if (settled) {
    /* Every U in reach of a tap equals the level (no held sample's pulse, isf_hold_pulse, in reach
       either): re-anchor both pipelines so the levels and prefix sums cannot drift over long runs,
       and the output is exactly the command. A switch in flight ends here: it started at most its
       longest delay <= capacity < steady samples ago, so after the command's last change; its frozen
       value is then the level, what the active taps add (U - u_at_switch) is 0, and its sum is the
       level's, the active shaper's alone (unity gain, seed eq 1-4). Waiting for its end instead let
       retunes every few seconds keep a switch in flight for good: the levels were never re-anchored
       and wandered (to -4 and +4 at command 0), and the rest's output was their rounding (1e-15 in
       double, an ulp of 4 in float, issue 22). */
    s->accel.switching = false;
    s->decel.switching = false;
    s->busy = s->pending;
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
    tol = ISF_SLACK_OUTPUT * s->fall_from;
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
    /* The held sample is shaped (isf_hold_pulse) after the drive limits, if they leave it as it
       is. Only within the reach of a change that had no split: a hold after it is rounding (levels
       a few ulps off at rest, on every sample until the pipelines settle), which a pulse would
       only prolong. */
    may_pulse = y != ideal && s->k <= s->held_until;
    held_y = y;
  }
  /* Drive limits. */
  max_step = c->max_acceleration * c->ts;
  if (c->limit_acceleration && fabs(y - s->last_output) >
                                    max_step * (1.0 + ISF_SLACK_LIMIT) + ISF_SLACK_ULPS * (fabs(y) + fabs(s->last_output))) {
    status |= ISF_STATUS_ACCELERATION_LIMIT;
    if (c->clamp) {
      if (y - s->last_output < 0.0) {
        y = s->last_output - max_step;
      } else {
        y = s->last_output + max_step;
      }
    }
  }
  if (c->limit_velocity && fabs(y) > c->max_velocity * (1.0 + ISF_SLACK_LIMIT)) {
    status |= ISF_STATUS_VELOCITY_LIMIT;
    if (c->clamp) {
      if (y < 0.0) {
        y = -c->max_velocity;
      } else {
        y = c->max_velocity;
      }
    }
  }
  if (may_pulse && y == held_y) {
    shaped = isf_hold_pulse(s, c, command, y - ideal);
    if (shaped == y - ideal) {
      ideal = y;
    } else {
      ideal = ideal + shaped;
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

#endif /* ISF_STEP_UPDATE_H */
