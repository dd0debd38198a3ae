/* step_split.h - inshape's real-time step: the split of a change between the two pipelines (the
 * change policies).
 * The step is written once in parts: filter_step.h opens it and states the C subset, and
 * src/core/sources.cmake lists the parts in order (compiled by filter.cpp, embedded in the C
 * export, translated to Structured Text). */
#ifndef ISF_STEP_SPLIT_H
#define ISF_STEP_SPLIT_H

/* ---- the split of a change (seed Section IV-A; filter_config.hpp ChangePolicy) ---------------- */

/* The part of isf_future_plain that the changes up to ks alone commit pipeline p to: its input
 * frozen at U[ks] from ks on (sum_{m > k} (y_p[m] - U[ks])). */
static double isf_future_before(const isf_config *c, const isf_pipe *p, const isf_shaper *h, int64_t k, int64_t ks) {
  double s = 0.0;
  double us = 0.0;
  double ps = 0.0;
  double w = 0.0;
  int32_t j = 0;
  us = isf_u_at(c, p, ks);
  ps = isf_p_at(c, p, ks);
  for (j = 0; j < h->taps; ++j) {
    w = isf_frozen_window(c, p, k, h->delay[j], ks, us, ps);
    s += h->amp[j] * (w - ISF_D(h->delay[j]) * us);
  }
  return s;
}

/* kBalanced: the acceleration pipeline's lag still owed by this move, over the moment difference.
 * Only the acceleration pipeline counts: what the ZO pipeline has in flight is its own stop, which by
 * design travels as far as the unshaped one. Only this move's changes count: an earlier move's fall
 * still in flight through the acceleration shaper was that move's own return (it lands that move
 * where its stop said); counted here it cancelled this move's lag, and taps and chatter whose gaps
 * are shorter than the shaper travelled a fraction of an isolated tap (finding 38). The pipeline is
 * linear: the move's own part is the whole future less what the input frozen at the move's start
 * commits (isf_future_before). During a retune's switch the whole future counts (as before).
 * A tap (a move that stops within the jitter window of its start, and within the acceleration
 * shaper's duration: a tap, chatter's first pulse) returns all of its acceleration: shorter than an
 * operator can watch, it lands where the unshaped command does (the standard shaper's stop), not at
 * "here + the unshaped stop", which left it half its distance. A longer jog keeps the ZO stop (the
 * seed's promise to an operator who lets go when the load is at the target). */
static double isf_owed_back(const isf_state *s, const isf_config *c, double sg) {
  double ob = 0.0;
  double dm = 0.0;
  double fa = 0.0;
  double fb = 0.0;
  double fd = 0.0;
  double ar = 0.0;
  double own = 0.0;
  int64_t young = 0;
  bool next = false;
  next = isf_switch_starts_next(s);
  if (next) {
    dm = s->pending_accel.moment - s->pending_decel.moment;
  } else {
    dm = s->accel.active.moment - s->decel.active.moment;
  }
  if (dm > 0.0) {
    fa = isf_future(c, &s->accel, &s->pending_accel, next, s->k, s->accel.level);
    if (!next && !s->accel.switching && s->k - s->move_start < ISF_L(s->accel.active.max_delay)) {
      fb = isf_future_before(c, &s->accel, &s->accel.active, s->k, s->move_start);
      fa = fa - fb;
    }
    /* A move that resumed (rule 4) after a stop whose ZO part is still in flight: that stop's rest
       of the ZO future is this move's too (the stop no longer ends the move; the output already
       carried its early part), so the final stop lands the whole move, not only its acceleration.
       Uncounted, two taps 1.9 s apart on 8 m (ZVD / ZV-ZO) ended 1.4 mm behind their start (rule
       3). The ZO changes up to the resume, less those before the move's start. */
    if (!next && !s->decel.switching && s->resumed_at > s->move_start &&
        s->k - s->resumed_at < ISF_L(s->decel.active.max_delay)) {
      fd = isf_future_before(c, &s->decel, &s->decel.active, s->k, s->resumed_at);
      if (s->k - s->move_start < ISF_L(s->decel.active.max_delay)) {
        fb = isf_future_before(c, &s->decel, &s->decel.active, s->k, s->move_start);
        fd = fd - fb;
      }
      fa = fa + fd;
    }
    ob = -sg * fa / dm;
    /* And no short of where the move would have landed at the resume: the changes since the
       resume, this fall included, must travel forward on their own (sum u - dm x their
       acceleration level along sg >= 0: each change d through a shaper of moment M travels
       d x (its time to the end - M), and they add up to 0). "Here" is not enough there: the
       earlier stop's ZO return may already have carried the output behind the start (a tap, 2.6 s
       at 0, a 60 ms tap on 12 m: 1.3 mm behind). */
    if (!next && !s->accel.switching && s->resumed_at > s->move_start &&
        s->k - s->resumed_at < c->capacity) {
      ar = isf_u_at(c, &s->accel, s->resumed_at);
      ob = isf_max(ob, sg * (s->accel.level - ar) - sg * s->resume_sum / dm);
    }
    young = isf_min_i(c->jitter_window, ISF_L(s->accel.active.max_delay));
    if (s->k - s->move_start <= young) {
      own = isf_u_at(c, &s->accel, s->move_start);
      own = sg * (s->accel.level - own);
      ob = isf_max(ob, own);
    }
  }
  return ob;
}

/* Rule 3 of the maneuver invariant (docs/operator-input.md, "The invariant"): a move - from rest to
 * rest, no reversal - never ends behind its start. The pipelines are linear, so where a move ends is
 * known exactly from two running sums, without its history. Pipeline p's output is
 * sum_j A_j U_p[k - D_j] (filter_step.h); summed over every sample from the move's first on, with
 * U_p constant in reach before it (the move left rest: the filter settled at 0, more than a
 * capacity at 0 with no held sample's pulse in flight), it is sum_k U_p[k] - M_p x (U_p's change
 * over the move), M_p the shaper's moment in samples (seed eq 1-4: a change through a shaper is
 * delayed by its moment). U_acc + U_dec = u at every sample
 * and both changes add up to 0 once the command is back at 0, so at rest the move has travelled
 *     Ts (sum u - (M_acc - M_dec) A),
 * sum u the sum of its commands (move_sum) and A the changes the acceleration pipeline received
 * during it (move_accel; the re-anchoring when settled moves level between the pipelines without a
 * change and does not count). A stop that sends b (along the move's sign sg) of its release back
 * through the acceleration shaper leaves A - sg b, so the move ends on its side if and only if
 *     b >= sg A - sg sum u / (M_acc - M_dec)                                   (the stop's need).
 * The need is bounded: no command of the move has the other sign, so sg sum u >= 0 and need <= sg A
 * (returning all of the move's acceleration always meets it: the move then travels the unshaped
 * command's distance, Ts sum u). The hold (isf_step's last resort) only moves the output towards
 * sg (to 0 against a held command, to -rho V after a stop; shaped, isf_hold_pulse, its pulse's
 * later taps too: they are used only where every tap is >= 0, and the pulse changes no level), so
 * where the hold-free output ends on the move's side, the output does. Exact (isf_stop_counts)
 * while the move started from rest and neither reversed nor saw a retune (the moments change in a
 * switch), with M_acc > M_dec (a ZO deceleration: M_dec = 0) and outside E-stop mode (its fall
 * freezes the acceleration pipeline); the drive limits' clamp changes the output outside it. */
static bool isf_stop_counts(const isf_state *s, const isf_config *c) {
  bool r = false;
  bool next = false;
  next = isf_switch_starts_next(s);
  r = s->move_exact && c->balanced && !c->estop && !next && !s->accel.switching && !s->decel.switching &&
      s->accel.active.moment > s->decel.active.moment;
  return r;
}

static double isf_stop_need(const isf_state *s, double sg) {
  double dm = 0.0;
  double need = 0.0;
  dm = s->accel.active.moment - s->decel.active.moment;
  need = sg * s->move_accel - sg * s->move_sum / dm;
  return need;
}

/* The part of a fall of size `fall` (along sg) to `command` that goes back through the acceleration
 * shaper: the one split of a fall, used by the step (isf_split_balanced) and by the predicted stop
 * for the release (isf_predicted_stop), so the two cannot disagree. As far as e, and at least as far
 * as the lag the move still owes (isf_owed_back), within the fall's own size; a stop (command 0)
 * also at least as far as rule 3 needs (isf_stop_need), beyond its own size if it must: the part
 * above the fall is a distance-neutral pair through the two zero-vibration shapers (the ZO pipeline
 * takes it forward, the acceleration one back), which moves the rest position forward by its size
 * x (M_acc - M_dec). At most sg A (the need's bound): the pair never exceeds the move's own
 * acceleration less the fall. The guard keeps the need (isf_guard's floor). */
static double isf_fall_back(const isf_state *s, const isf_config *c, double sg, double fall, double command) {
  double ob = 0.0;
  double back = 0.0;
  double need = 0.0;
  bool counts = false;
  ob = isf_owed_back(s, c, sg);
  back = isf_clamp(isf_max(s->excess, ob), 0.0, fall);
  if (command == 0.0) {
    counts = isf_stop_counts(s, c);
    if (counts) {
      need = isf_stop_need(s, sg);
      back = isf_max(back, need);
    }
  }
  return back;
}

/* kBalanced (filter_config.hpp): the move's peak |u| P and the acceleration pipeline's excess e decide.
 *  - A rise above P is a new acceleration: accelerate (the seed's rule).
 *  - A rise below P undoes a dip: back through the deceleration shaper the dip went through if the
 *    dip is younger than the jitter window and within dip_return_fraction x P; otherwise accelerate,
 *    and count it in e.
 *  - A fall goes back through the acceleration shaper as far as e, and at least as far as the lag the
 *    acceleration pipeline still owes for this move (a short jog never ends behind its start; a tap,
 *    all of its acceleration: isf_owed_back); the rest decelerates through the ZO shaper.
 *  - A move that reaches 0 and comes back the same way within the jitter window, or while its last
 *    rise is still in the acceleration shaper (chatter, tap trains), resumes. */
static void isf_split_balanced(isf_state *s, const isf_config *c, double prev, double command, double shrink,
                               double grow) {
  double sg = 0.0;
  double back = 0.0;
  double from = 0.0;
  double above = 0.0;
  double below = 0.0;
  double young = 0.0;
  double dip = 0.0;
  double v = 0.0;
  int64_t window = 0;
  bool resume = false;
  s->d_accel = 0.0;
  s->d_decel = 0.0;
  if (shrink != 0.0) {
    sg = isf_sign(prev);
    back = isf_fall_back(s, c, sg, fabs(shrink), command);
    s->excess = isf_max(0.0, s->excess - back);
    s->d_accel -= sg * back;
    s->d_decel += shrink + sg * back;
  }
  /* Rule 3's account (isf_stop_need): a reversal, directly or through 0, leaves it; a move that
     leaves rest starts it. Rest is settled at 0 (or nothing commanded since the reset): the
     pipelines then hold constant levels in reach. A capacity at 0 is not enough: a held sample's
     pulse (isf_hold_pulse) may still be in flight, and its taps would move this move's output. */
  if (command * s->last_sign < 0.0) {
    s->move_exact = false;
  }
  if (prev == 0.0 && command != 0.0 && (s->settled || s->last_sign == 0.0)) {
    s->move_exact = true;
    s->move_sum = 0.0;
    s->move_accel = 0.0;
  }
  if (prev * command < 0.0) {
    s->excess = 0.0;
    s->peak = 0.0;
    s->zero_sign = 0.0;
    s->move_start = s->k;
  } else if (command == 0.0) {
    if (prev != 0.0) {
      s->zero_since = s->k;
      s->zero_sign = isf_sign(prev);
    }
  } else if (prev == 0.0) {
    sg = isf_sign(command);
    /* The move resumes after a zero shorter than the jitter window (a deadband reading), or while
       its last rise is still in the acceleration shaper (chatter, a train of taps: the operator
       cannot have watched the load stop). A re-engage after a held move is a new move: its stop
       keeps the seed's promise. */
    window = ISF_L(s->accel.active.max_delay);
    resume = sg == s->zero_sign && (s->k - s->zero_since <= c->jitter_window || s->k - s->last_rise <= window);
    if (!resume) {
      s->excess = 0.0;
      s->peak = 0.0;
      s->move_start = s->k;
    } else {
      s->resumed_at = s->k;
      s->resume_sum = 0.0;
    }
    s->zero_sign = 0.0;
  }
  if (grow != 0.0) {
    s->last_rise = s->k;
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

#endif /* ISF_STEP_SPLIT_H */
