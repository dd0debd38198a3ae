// inshape/crane.hpp - bridge-crane models driven by a trolley velocity command.
//
// The trolley is velocity-driven (a servo drive follows the commanded velocity exactly, seed
// Section III), so the trolley position is the integral of the command and the payload swings under
// the trolley's acceleration. Deflections are horizontal distances of the payload (and hook) from
// the point below the trolley.
//  - kLinear: small-angle pendulum with viscous damping, d'' + 2 zeta w d' + w^2 d = -a(t),
//    w^2 = g/L, integrated exactly: for a piecewise-linear command the acceleration is piecewise
//    constant (velocity steps are impulses), so each interval is one matrix exponential (Eigen).
//  - kNonlinear: the full pendulum, L th'' + 2 L' th' + g sin th + a cos th = -2 zeta w L th', with an
//    optional hoisting profile L(t); Boost.Odeint's adaptive Dormand-Prince (dopri5) with dense output.
//  - kDoublePendulum: hook (mass m1, cable L) and payload (mass m2, rigging l), linearized, exact
//    like kLinear; its two modes are given by double_pendulum_modes().
#pragma once

#include <functional>
#include <optional>
#include <vector>

#include "inshape/command.hpp"
#include "inshape/export.hpp"
#include "inshape/mode.hpp"

namespace inshape {

struct CraneParameters {
  double cable_length = 5.0;   // L [m] (to the hook for the double pendulum); seed Section III
  double gravity = kStandardGravity;
  double damping = 0.0;        // zeta of the swing
  double max_velocity = 0.35;  // Vmax [m/s] of the seed's industrial crane
  double hook_mass = 1.0;      // double pendulum [kg]
  double payload_mass = 1.0;   // double pendulum [kg]
  double rigging_length = 0.5; // double pendulum, hook to payload [m]
};

enum class CraneModel { kLinear, kNonlinear, kDoublePendulum };

// The swing mode of the single pendulum: f = sqrt(g/L)/(2 pi) with the crane's damping.
INSHAPE_API Mode pendulum_mode(const CraneParameters& crane);
// The two modes (low, high) of the linearized double pendulum, with the crane's damping.
INSHAPE_API std::pair<Mode, Mode> double_pendulum_modes(const CraneParameters& crane);

struct SimulationOptions {
  double output_period = 0.001;  // samples every output_period from the command's start [s]
  double end_time = 80.0;        // [s] from the command's start
  double relative_tolerance = 1e-10;  // kNonlinear (dopri5)
  double absolute_tolerance = 1e-12;  // kNonlinear (dopri5)
  // kNonlinear only: cable length L(t) [m] as a piecewise-linear profile (VelocityProfile's values
  // read as metres). Unset: constant cable_length.
  std::optional<VelocityProfile> cable_length_profile;
};

struct Sample {
  double t;
  double commanded_velocity;
  double trolley_x;
  double payload_x;
  double angle;  // cable angle from vertical [rad] (the hook's cable for the double pendulum)
};

// The most output samples, (end_time - the command's start) / output_period, a simulation makes:
// streamed to `observe`, a bound on its run time; stored (the overload returning them, a kept
// trajectory), a bound on memory: a Sample is 40 bytes, so 1e7 of them are 0.4 GB (and as much again
// in Python's five arrays). Beyond either, std::invalid_argument names output_period and end_time
// and the output_period that would fit.
inline constexpr double kMaxOutputSamples = 1e9;
inline constexpr double kMaxStoredSamples = 1e7;

// Calls `observe` for every output sample, in time order (nothing is stored).
INSHAPE_API void simulate(const CraneParameters& crane, CraneModel model, const VelocityProfile& command,
              const SimulationOptions& options, const std::function<void(const Sample&)>& observe);
// The same, stored (at most kMaxStoredSamples).
INSHAPE_API std::vector<Sample> simulate(const CraneParameters& crane, CraneModel model, const VelocityProfile& command,
                             const SimulationOptions& options = {});

}  // namespace inshape
