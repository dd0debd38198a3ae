/* step_predict.h - inshape's real-time step: the predicted stop.
 * The step is written once in parts: filter_step.h opens it and states the C subset, and
 * src/core/sources.cmake lists the parts in order (compiled by filter.cpp, embedded in the C
 * export, translated to Structured Text). */
#ifndef ISF_STEP_PREDICT_H
#define ISF_STEP_PREDICT_H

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
  double ma = 0.0;
  double md = 0.0;
  double command = 0.0;
  double r = 0.0;
  bool next = false;
  command = s->last_command;
  isf_end_switches(s);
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
      /* The release's split as isf_split_balanced makes it (one function: isf_fall_back). */
      back = isf_fall_back(s, c, sg, fabs(command), 0.0);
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

#endif /* ISF_STEP_PREDICT_H */
