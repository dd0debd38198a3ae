// The named designs (named_designs.hpp): each one DesignSpec of the designer.

#include <optional>

#include <fmt/format.h>

#include "core/detail/check.hpp"
#include "inshape/error.hpp"
#include "inshape/named_designs.hpp"

namespace inshape {

namespace {

// The named designs: one constraint on one mode, an overtravel rule and an amplitude class.
DesignResult named(const VibrationConstraint& constraint, OvertravelConstraint overtravel, AmplitudeClass amplitudes,
                   std::optional<int> impulses, double max_overtravel = 0.0, double negative = 0.5) {
  DesignSpec spec;
  spec.constraints = {constraint};
  spec.overtravel = overtravel;
  spec.max_overtravel = max_overtravel;
  spec.amplitudes = amplitudes;
  spec.negative_amplitude = negative;
  spec.impulses = impulses;
  return design(spec);
}

}  // namespace

// The highest damping at which the 3-impulse ZV-ZO certifies (measured at 0.1-50 Hz: certified at
// 0.92, none at 0.925-0.999). Its second and third impulses shrink as the damping grows (0.69 at
// 0.6, 0.02 at 0.8, 8e-6 at 0.9, 6e-7 at 0.92): the mode's own decay does the work and the shaper
// tends to the unshaped step; past this the solver only found that step (issue 27: [1, 0, -0]
// "certified" at 0.95 by a zero-amplitude impulse 3.8 periods late, now measured from t = 0, V = 1).
constexpr double kZvZoMaxDamping = 0.92;

DesignResult design_zv_zo(const Mode& mode) {
  try {
    return named(VibrationConstraint::zero_vibration(mode), OvertravelConstraint::kZero, AmplitudeClass::kBounded, 3);
  } catch (const DesignError&) {
    if (!(mode.damping() > kZvZoMaxDamping)) throw;
    // The designer's hint ("needs at least 4 impulses") does not apply: zv-zo is 3 impulses.
    throw DesignError(fmt::format(
        "zv-zo: no certified ZV-ZO at damping {}: its second and third impulses shrink to 0 as the damping "
        "grows (8e-6 of the step at 0.9) and the design degenerates to the unshaped step; zv-zo is certified "
        "for damping ratio in [0, {}]",
        mode.damping(), kZvZoMaxDamping));
  }
}

DesignResult design_si_zo(const Mode& mode, double insensitivity_width, double vtol, std::optional<int> impulses) {
  return named(VibrationConstraint::specified_insensitivity(mode, insensitivity_width, vtol), OvertravelConstraint::kZero,
               AmplitudeClass::kBounded, impulses);
}

DesignResult design_reduced_overtravel(const Mode& mode, double max_overtravel, std::optional<int> impulses) {
  detail::require_range(max_overtravel, "max_overtravel", 0.0, 10.0);
  return named(VibrationConstraint::zero_vibration(mode), OvertravelConstraint::kAtMost, AmplitudeClass::kBounded,
               impulses, max_overtravel);
}

DesignResult design_si(const Mode& mode, double insensitivity_width, double vtol, std::optional<int> impulses) {
  return named(VibrationConstraint::specified_insensitivity(mode, insensitivity_width, vtol), OvertravelConstraint::kNone,
               AmplitudeClass::kPositive, impulses);
}

DesignResult design_um_si(const Mode& mode, double insensitivity_width, double vtol, std::optional<int> impulses) {
  return named(VibrationConstraint::specified_insensitivity(mode, insensitivity_width, vtol), OvertravelConstraint::kNone,
               AmplitudeClass::kUnityMagnitude, impulses);
}

DesignResult design_sna(const Mode& mode, double negative, std::optional<int> impulses) {
  return named(VibrationConstraint::zero_vibration(mode), OvertravelConstraint::kNone, AmplitudeClass::kSpecifiedNegative,
               impulses, 0.0, negative);
}

}  // namespace inshape
