// `inshape shape`: an operator's velocity trace through the real-time operator filter.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include <fmt/format.h>

#include "common.hpp"
#include "inshape/command.hpp"
#include "inshape/spec.hpp"
#include "inshape/filter.hpp"
#include "subcommands.hpp"

namespace inshape::cli {

void write_atomically(const std::string& path, const std::string& text) {
  if (path == "-") {
    std::fwrite(text.data(), 1, text.size(), stdout);
    return;
  }
  // Write a temporary file beside the target, then rename: never a half-written output.
  const std::string tmp = path + ".tmp-inshape";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw std::invalid_argument(fmt::format("--output: cannot write '{}'", path));
    out << text;
    out.flush();
    if (!out) {
      std::filesystem::remove(tmp);
      throw std::runtime_error(fmt::format("--output: writing '{}' failed", path));
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::filesystem::remove(tmp);
    throw std::invalid_argument(fmt::format("--output: cannot write '{}': {}", path, ec.message()));
  }
}

void add_shape(CLI::App& app, Emit emit) {
  auto* cmd = app.add_subcommand("shape", "shape an operator's velocity trace (CSV t,v) with the real-time filter");
  struct Args {
    std::string input, output;
    double sample_time = 0.0;
    ModeOptions mode;
    std::string accel = "zv", decel = "zv-zo";
    bool estop = false, position = false;
    double vtol = 0.05;
  };
  auto args = std::make_shared<Args>();
  cmd->add_option("--input", args->input, "velocity trace CSV with header t,v ('-': stdin)")->required();
  cmd->add_option("--output", args->output, "shaped CSV t,v[,x] ('-': stdout)")->required();
  cmd->add_option("--sample-time", args->sample_time, "filter sample period Ts [s]")->required();
  args->mode.add_to(*cmd);
  cmd->add_option("--accel-shaper", args->accel, "shaper spec for accelerating changes (inshape design --list)")
      ->capture_default_str();
  cmd->add_option("--decel-shaper", args->decel, "shaper for decelerating changes; 'same' shapes everything with the "
                                                 "acceleration shaper")->capture_default_str();
  cmd->add_flag("--estop", args->estop, "leave the deceleration unshaped (E-stop)");
  cmd->add_flag("--position", args->position, "also write the position column x");
  cmd->add_option("--vtol", args->vtol, "vibration tolerance for EI-type shapers")->capture_default_str();
  cmd->callback([args, emit] {
    if (!(args->sample_time > 0) || !std::isfinite(args->sample_time))
      throw std::invalid_argument(fmt::format("--sample-time must be a finite number > 0, got {}", args->sample_time));
    const Mode mode = args->mode.mode();
    VelocityProfile trace = [&] {
      if (args->input == "-") return read_velocity_csv(std::cin, "stdin");
      std::ifstream in(args->input);
      if (!in) throw std::invalid_argument(fmt::format("--input: cannot read '{}'", args->input));
      return read_velocity_csv(in, args->input);
    }();
    FilterConfig config;
    config.sample_period = args->sample_time;
    config.mode = mode;
    config.accel_shaper = parse_shaper(args->accel, mode);
    if (args->estop) {
      config.estop = true;
    } else if (args->decel != "same") {
      config.decel_shaper = parse_shaper(args->decel, mode);
    }
    OperatorFilter filter(config);
    const double ts = args->sample_time;
    const double t0 = trace.start_time();
    const double tail = config.accel_shaper.duration() + (config.decel_shaper ? config.decel_shaper->duration() : 0.0);
    const double samples = std::ceil((trace.end_time() - t0 + tail) / ts) + 2;
    if (samples > 1e8) throw std::invalid_argument(fmt::format("--sample-time {} s gives {} samples; at most 1e8", ts, samples));
    std::vector<FilterOutput> out(static_cast<std::size_t>(samples));
    for (std::size_t k = 0; k < out.size(); ++k) filter.update(trace.velocity(t0 + static_cast<double>(k) * ts), out[k]);

    std::string text = args->position ? "t,v,x\n" : "t,v\n";
    auto row = [&](double t) {
      const auto k = std::min(out.size() - 1, static_cast<std::size_t>(std::floor((t - t0) / ts + 1e-9)));
      text += args->position ? fmt::format("{:.9g},{:.12g},{:.12g}\n", t, out[k].velocity, out[k].position)
                             : fmt::format("{:.9g},{:.12g}\n", t, out[k].velocity);
    };
    for (const VelocityPoint& p : trace.points()) row(p.time);
    // The shaped command outlasts the trace's last change by up to the shapers' duration: if the
    // trace ends before that, continue on the Ts grid until it has.
    double last_change = t0;
    const auto& pts = trace.points();
    for (std::size_t i = 1; i < pts.size(); ++i)
      if (pts[i].velocity != pts[i - 1].velocity) last_change = pts[i].time;
    for (double t = trace.end_time() + ts; t <= last_change + tail + ts; t += ts) row(t);
    write_atomically(args->output, text);
    emit({});
  });
}

}  // namespace inshape::cli
