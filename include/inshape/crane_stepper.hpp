// inshape/crane_stepper.hpp - the nonlinear crane of crane.hpp (CraneModel::kNonlinear), stepped in
// real time: one call per control tick with the trolley velocity of that tick, for an interactive
// simulation (the web page's crane) or a hardware-in-the-loop test, where the command is not known
// in advance as simulate() needs it.
//
// Same model as simulate()'s kNonlinear (src/sim/crane.cpp): the full pendulum with hoisting,
//   L th'' + 2 L' th' + g sin th + a cos th = -2 zeta w_n(L) L th',   w_n(L) = sqrt(g / L),
// a velocity-driven trolley (the drive follows the command exactly, seed Section III) and the
// command held constant over each step (zero-order hold), so a change of command between steps is
// a velocity step: an acceleration impulse that changes th' by -dv cos(th) / L, as simulate() does
// at a step of its VelocityProfile. Within a step the equation is integrated with Boost.Odeint's
// classic fixed-step runge_kutta4 (fixed cost per tick, no step-size control to stall a frame),
// sub-stepped so no internal step exceeds Options::max_step.
//
// Hoisting: set_hoist_rate(L') winds the cable at a constant rate from the next step on (the 2 L' th'
// term), stopping at the Options' length limits; set_cable_length(L) jumps the length at once (th and
// th' kept), for a configuration change rather than a motion.
#pragma once

#include "inshape/crane.hpp"
#include "inshape/export.hpp"

namespace inshape::sim {

struct CraneState {
  double t = 0.0;             // [s] since construction or reset()
  double trolley_x = 0.0;     // [m]
  double trolley_v = 0.0;     // the velocity of the last step [m/s]
  double payload_x = 0.0;     // trolley_x + L sin th [m]
  double payload_y = 0.0;     // -L cos th: height of the payload relative to the trolley [m]
  double angle = 0.0;         // th, cable angle from vertical [rad]
  double angular_velocity = 0.0;  // th' [rad/s]
  double cable_length = 0.0;  // L [m]
  double hoist_rate = 0.0;    // L' [m/s] (positive: paying out, the payload goes down)
};

class INSHAPE_API CraneStepper {
 public:
  struct Options {
    double max_step = 1e-3;          // largest internal RK4 step [s]
    double min_cable_length = 0.1;   // hoisting stops here [m]
    double max_cable_length = 1000;  // and here [m]
  };
  // Uses the crane's cable_length, gravity and damping; throws std::invalid_argument for bad ones.
  explicit CraneStepper(const CraneParameters& crane);
  CraneStepper(const CraneParameters& crane, const Options& options);

  // Advances by dt > 0 [s] with the trolley at `trolley_velocity` [m/s] throughout. Throws
  // std::invalid_argument for a non-finite velocity or dt not in (0, 10] s.
  const CraneState& step(double trolley_velocity, double dt);

  // The cable winds at `rate` [m/s] from the next step on (0 stops).
  void set_hoist_rate(double rate);
  // The length jumps to `length` [m] (within the Options' limits; throws otherwise).
  void set_cable_length(double length);

  const CraneState& state() const { return state_; }
  // Back to rest at x = 0, t = 0 with the constructor's cable length and no hoisting.
  void reset();

 private:
  void refresh();
  CraneParameters crane_;
  Options options_;
  CraneState state_;
};

}  // namespace inshape::sim
