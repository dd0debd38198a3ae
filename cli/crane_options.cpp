#include "crane_options.hpp"

#include <fmt/format.h>

#include "common.hpp"


namespace inshape::cli {

void CraneOptions::add_to(CLI::App& app) {
  // The library's ranges (crane.cpp validate, metrics.cpp run_scenario), checked here so that the
  // message names the option.
  app.add_option("--cable-length", crane.cable_length, "cable length L [m]")->capture_default_str()->check(positive());
  app.add_option("--gravity", crane.gravity, "gravity [m/s^2]")->capture_default_str()->check(positive());
  app.add_option("--damping", crane.damping, "swing damping ratio")->capture_default_str()->check(number_in(0, 1, false, true));
  app.add_option("--vmax", crane.max_velocity, "commanded velocity Vmax [m/s]")->capture_default_str()->check(positive());
  app.add_option("--stop-at", stop_at, "stop-now time [s]")->capture_default_str()->check(positive());
  app.add_option("--settle", settle, "simulated time after stop-now [s]")->capture_default_str()->check(positive());
  app.add_option("--output-period", output_period, "output sample period [s]")->capture_default_str()->check(positive());
  app.add_option("--model", model, "linear, nonlinear or double")->capture_default_str();  // checked in scenario()
  app.add_option("--hook-mass", crane.hook_mass, "double pendulum: hook mass [kg]")->capture_default_str()->check(positive());
  app.add_option("--payload-mass", crane.payload_mass, "double pendulum: payload mass [kg]")->capture_default_str()->check(positive());
  app.add_option("--rigging-length", crane.rigging_length, "double pendulum: hook to payload [m]")
      ->capture_default_str()
      ->check(positive());
}

Scenario CraneOptions::scenario() const {
  Scenario s;
  s.crane = crane;
  if (model == "linear") s.model = CraneModel::kLinear;
  else if (model == "nonlinear") s.model = CraneModel::kNonlinear;
  else if (model == "double") s.model = CraneModel::kDoublePendulum;
  else throw std::invalid_argument(fmt::format("--model must be linear, nonlinear or double, got '{}'", model));
  s.stop_time = stop_at;
  s.settle_time = settle;
  s.output_period = output_period;
  return s;
}

Mode CraneOptions::design_mode() const {
  // Mode's frequency range (mode.hpp) is the cable length's: named as such.
  return for_option("--cable-length", [&] { return model == "double" ? double_pendulum_modes(crane).first : pendulum_mode(crane); });
}

}  // namespace inshape::cli
