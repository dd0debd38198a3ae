// `inshape simulate`: one stop-now scenario on the crane, its metrics and (optionally) time series.
#include <cmath>
#include <iostream>

#include <fmt/format.h>

#include "common.hpp"
#include "crane_options.hpp"
#include "output.hpp"
#include "inshape/command.hpp"
#include "inshape/spec.hpp"
#include "subcommands.hpp"

namespace inshape::cli {


nlohmann::json metrics_json(const Metrics& m) {
  return {{"trolley_overtravel_final", m.trolley_overtravel_final},
          {"trolley_overtravel_max", m.trolley_overtravel_max},
          {"payload_overshoot_max", m.payload_overshoot_max},
          {"payload_offset_final", m.payload_offset_final},
          {"residual_amplitude", m.residual_amplitude},
          {"max_swing_angle", m.max_swing_angle}};
}

void add_simulate(CLI::App& app, Emit emit) {
  auto* cmd = app.add_subcommand("simulate", "simulate the paper's stop-now scenario on a bridge crane");
  struct Args {
    CraneOptions crane;
    double ramp = 0.5;
    std::string accel = "unshaped", decel = "same", csv;
    bool estop = false, json = false;
  };
  auto args = std::make_shared<Args>();
  args->crane.add_to(*cmd);
  cmd->add_option("--ramp-time", args->ramp, "velocity ramp time [s], at most --stop-at")
      ->capture_default_str()
      ->check(number_in(0, 1e6));
  cmd->add_option("--accel-shaper", args->accel, "acceleration shaper spec (inshape design --list)")->capture_default_str();
  auto* decel = cmd->add_option("--decel-shaper", args->decel, "deceleration shaper spec ('same': the acceleration shaper, 'estop': unshaped, as --estop)")
                    ->capture_default_str();
  // --estop leaves the deceleration unshaped, so a deceleration shaper with it would be ignored.
  cmd->add_flag("--estop", args->estop, "unshaped deceleration (E-stop)")->excludes(decel);
  cmd->add_option("--csv", args->csv, "write the time series t,v,trolley_x,payload_x,angle to this file");
  cmd->add_flag("--json", args->json, "print one JSON object");
  cmd->callback([args, emit] {
    Scenario sc = args->crane.scenario();
    sc.ramp_time = args->ramp;
    const Mode mode = args->crane.design_mode();
    if (!(sc.ramp_time <= sc.stop_time))
      throw std::invalid_argument(fmt::format("--ramp-time ({} s) must be at most --stop-at ({} s): the ramp ends before "
                                              "the stop-now instant", sc.ramp_time, sc.stop_time));
    sc.accel = for_option("--accel-shaper", [&] { return parse_shaper(args->accel, mode); });
    warn_if_recorded_mode_differs(args->accel, mode, "simulate");
    // `same` and `estop` are rows of the shaper table (registry.hpp ShaperSpecKind).
    const ShaperSpecKind decel_kind = args->estop ? ShaperSpecKind::kEstop : for_option("--decel-shaper", [&] {
      return shaper_registry().kind_of(args->decel);
    });
    if (decel_kind == ShaperSpecKind::kShaper) warn_if_recorded_mode_differs(args->decel, mode, "simulate");
    if (decel_kind == ShaperSpecKind::kEstop) sc.decel.reset();
    else sc.decel = decel_kind == ShaperSpecKind::kSameAsAcceleration ? sc.accel : for_option("--decel-shaper", [&] { return parse_shaper(args->decel, mode); });
    {  // the library's check (metrics.cpp), with the options named
      const Shaper identity({{1.0, 0.0}});
      const VelocityProfile command = VelocityProfile::trapezoid(0.0, sc.crane.max_velocity, sc.ramp_time, sc.stop_time);
      const double end = shape_dual(command, sc.accel.value_or(identity), sc.decel.value_or(identity)).end_time();
      if (!(end < sc.stop_time + sc.settle_time))
        throw std::invalid_argument(fmt::format("--settle ({} s) must outlast the shaped deceleration ({:.6g} s after --stop-at)",
                                                sc.settle_time, end - sc.stop_time));
      // The residual metrics are read after the move ends; a window shorter than two swing periods
      // (a 1e6 m cable swings once in 2000 s, the default window is 80 s) has not seen the swing's
      // amplitude. Said, not extended: the window is what the options asked for (finding E25).
      const double after = sc.stop_time + sc.settle_time - end, period = mode.period();
      if (after < 2 * period)
        std::cerr << fmt::format(
            "inshape simulate: warning: the metrics window after the move ends ({:.6g} s, to --stop-at + --settle) is "
            "{:.3g} swing periods of {:.6g} s, fewer than 2: the residual metrics have not seen a full swing; "
            "give --settle {:.6g} or more\n", after, after / period, period, std::ceil(end - sc.stop_time + 2 * period));
    }
    sc.keep_trajectory = !args->csv.empty();
    {  // the library's bound on output samples (crane.hpp), with the options named; --csv stores them
      const double span = sc.stop_time + sc.settle_time;  // the command starts at 0
      const double samples = span / sc.output_period;
      const double limit = sc.keep_trajectory ? kMaxStoredSamples : kMaxOutputSamples;
      if (samples > limit)
        throw std::invalid_argument(fmt::format(
            "--output-period: {:g} s over --stop-at + --settle = {} s is {:.4g} output samples, at most {:g}{}: use "
            "--output-period >= {:.4g} s", sc.output_period, span, samples, limit,
            sc.keep_trajectory ? " with --csv (they are kept in memory)" : "", span / limit));
    }
    const Metrics m = [&] {
      Progress progress("simulate: simulated time", args->json);
      if (progress.active()) sc.progress = [&](double fraction) { progress.fraction(fraction); };
      return run_scenario(sc);
    }();
    if (!args->csv.empty()) {
      std::string text = "t,v,trolley_x,payload_x,angle\n";
      for (const Sample& s : m.trajectory)
        text += fmt::format("{:.6f},{:.12g},{:.12g},{:.12g},{:.12g}\n", s.t, s.commanded_velocity, s.trolley_x, s.payload_x, s.angle);
      write_output(args->csv, "--csv", text);
    }
    if (args->json) {
      // The metrics, and the crane they are for (finding E26: the JSON did not say).
      nlohmann::json j = metrics_json(m);
      j["crane"] = {{"cable_length_m", sc.crane.cable_length}, {"gravity", sc.crane.gravity},
                    {"frequency_hz", mode.frequency_hz()}, {"damping", sc.crane.damping},
                    {"max_velocity", sc.crane.max_velocity}, {"model", args->crane.model},
                    {"ramp_time_s", sc.ramp_time}, {"stop_at_s", sc.stop_time}, {"settle_s", sc.settle_time}};
      emit({j.dump(2) + "\n"});
      return;
    }
    std::string out = fmt::format("crane L = {} m ({:.4f} Hz), Vmax = {} m/s, ramp {} s, stop-now at {} s, model {}\n",
                                  sc.crane.cable_length, pendulum_mode(sc.crane).frequency_hz(), sc.crane.max_velocity,
                                  sc.ramp_time, sc.stop_time, args->crane.model);
    const nlohmann::json j = metrics_json(m);
    for (const auto& [key, value] : j.items()) out += fmt::format("  {:<26} {:.6f}\n", key, value.get<double>());
    emit({out});
  });
}

}  // namespace inshape::cli
