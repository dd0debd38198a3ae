// inshape/filter_output.hpp - one sample out of the OperatorFilter.
#pragma once

#include "inshape/status.hpp"

namespace inshape {

struct FilterOutput {
  double velocity = 0.0;        // shaped command (after clamping, if enabled)
  double ideal_velocity = 0.0;  // shaped command before clamping
  // The integral of velocity through the end of this sample: the position at t_k + Ts, where the drive
  // is when the next command arrives (shape's x on row t_k, an export's NAME_position after the step of
  // t_k). A compensated sum: no drift over long runs.
  double position = 0.0;
  // Where the output comes to rest if the operator releases now (command 0 from the next sample),
  // including a retune that will start at the next sample. Exact unless status has
  // kPredictionEstimate (clamping enabled and active, or the release itself would clamp).
  double predicted_stop = 0.0;
  Status status = Status::kOk;
};

}  // namespace inshape
