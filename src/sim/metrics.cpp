#include "inshape/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <exception>
#include <mutex>
#include <thread>

#include <fmt/format.h>

#include "crane_detail.hpp"
#include "core/detail/check.hpp"
#include "inshape/command.hpp"

namespace inshape {

Metrics run_scenario(const Scenario& sc) {
  detail::require_range(sc.ramp_time, "ramp_time", 0.0, 1e6, false, false, "s");
  detail::require_positive(sc.stop_time, "stop_time", "s");
  detail::require_positive(sc.settle_time, "settle_time", "s");
  if (!(sc.stop_time >= sc.ramp_time))
    detail::invalid("stop_time", detail::value_text(sc.stop_time), fmt::format(">= ramp_time = {} s", sc.ramp_time),
                    fmt::format("the scenario's stop-now time ({} s) must come after the ramp ({} s)", sc.stop_time, sc.ramp_time));
  const VelocityProfile command = VelocityProfile::trapezoid(0.0, sc.crane.max_velocity, sc.ramp_time, sc.stop_time);
  const Shaper identity({{1.0, 0.0}});
  const VelocityProfile shaped = shape_dual(command, sc.accel.value_or(identity), sc.decel.value_or(identity));
  const double x_stop = shaped.position(sc.stop_time);
  Metrics m{};
  m.command_end_time = shaped.end_time();
  SimulationOptions opt;
  opt.output_period = sc.output_period;
  opt.end_time = sc.stop_time + sc.settle_time;
  opt.cable_length_profile = sc.cable_length_profile;
  if (m.command_end_time >= opt.end_time)
    detail::invalid("settle_time", detail::value_text(sc.settle_time),
                    fmt::format("> {} s (the shaped command ends at {} s)", m.command_end_time - sc.stop_time, m.command_end_time),
                    fmt::format("the scenario's settle time must outlast the shaped command (ends at {} s)", m.command_end_time));
  const crane_detail::Extremes e = crane_detail::scan(sc.crane, sc.model, shaped, opt, sc.stop_time, m.command_end_time,
                                                      sc.keep_trajectory ? &m.trajectory : nullptr, sc.progress);
  m.trolley_overtravel_max = e.after_stop_trolley_max - x_stop;
  m.payload_overshoot_max = e.after_stop_payload_max - x_stop;
  m.residual_amplitude = e.residual_max;
  m.max_swing_angle = std::asin(std::min(1.0, e.sin_angle_max));
  m.trolley_overtravel_final = e.last_trolley - x_stop;
  m.payload_offset_final = e.last_payload - x_stop;
  return m;
}

std::vector<SweepRow> sweep(const Scenario& base, const std::vector<double>& ramp_times,
                            const std::vector<SweepCase>& cases,
                            const std::function<void(std::size_t, std::size_t)>& progress) {
  std::vector<SweepRow> rows;
  std::mutex progress_mutex;
  std::size_t done = 0;
  for (double ramp : ramp_times)
    for (const SweepCase& c : cases) rows.push_back({ramp, c.name, Metrics{}});
  // The runs are independent: spread them over the cores (each thread takes every n-th row).
#if defined(__EMSCRIPTEN__) && !defined(__EMSCRIPTEN_PTHREADS__)
  // WebAssembly without threads (the module is built without -pthread: it breaks wasm exceptions
  // in emscripten 3.1.6): one worker, this thread.
  std::vector<std::exception_ptr> errors(1);
#else
  std::vector<std::exception_ptr> errors(std::max(1u, std::thread::hardware_concurrency()));
#endif
  auto work = [&](std::size_t id, std::size_t stride) {
    try {
      for (std::size_t i = id; i < rows.size(); i += stride) {
        Scenario sc = base;
        sc.ramp_time = rows[i].ramp_time;
        const SweepCase& c = cases[i % cases.size()];
        sc.accel = c.accel;
        sc.decel = c.decel;
        sc.keep_trajectory = false;
        sc.progress = nullptr;  // runs are on worker threads; the sweep reports whole runs below
        rows[i].metrics = run_scenario(sc);
        if (progress) {
          const std::lock_guard<std::mutex> lock(progress_mutex);
          progress(++done, rows.size());
        }
      }
    } catch (...) {
      errors[id] = std::current_exception();
    }
  };
  const std::size_t threads = std::min(errors.size(), rows.size());
  std::vector<std::thread> pool;
  for (std::size_t id = 1; id < threads; ++id) pool.emplace_back(work, id, threads);
  work(0, std::max<std::size_t>(threads, 1));
  for (std::thread& th : pool) th.join();
  for (const std::exception_ptr& e : errors)
    if (e) std::rethrow_exception(e);
  return rows;
}

}  // namespace inshape
