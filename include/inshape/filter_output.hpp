// inshape/filter_output.hpp - one sample out of the OperatorFilter.
#pragma once

#include "inshape/status.hpp"

namespace inshape {

struct FilterOutput {
  double velocity = 0.0;        // shaped command (after clamping, if enabled)
  double ideal_velocity = 0.0;  // shaped command before clamping
  double position = 0.0;        // integral of velocity (compensated sum: no drift over long runs)
  // Where the output comes to rest if the operator releases now (command 0 from the next sample),
  // including a retune that will start at the next sample. Exact unless status has
  // kPredictionEstimate (clamping enabled and active, or the release itself would clamp).
  double predicted_stop = 0.0;
  Status status = Status::kOk;
};

}  // namespace inshape
