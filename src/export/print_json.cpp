// inshape export --format json: the description itself, for anyone writing their own port.
#include <cmath>

#include <nlohmann/json.hpp>

#include "export/printers.hpp"

namespace inshape::detail {

std::string print_json(const FilterDescription& d) {
  auto table = [](const TapTable& t) {
    return nlohmann::json{{"amplitude", t.amplitude}, {"delay_samples", t.delay}, {"moment_samples", t.moment}};
  };
  nlohmann::json j;
  j["format"] = "inshape-filter-export";
  j["version"] = 1;
  j["name"] = d.name;
  j["algorithm"] = d.hoisting ? "inshape OperatorFilter (src/core/filter.cpp) with retune over a hoisting range; docs/deploy.md"
                              : "inshape OperatorFilter (src/core/filter.cpp) without retune; docs/deploy.md";
  j["sample_period_s"] = d.sample_period;
  j["mode"] = {{"frequency_hz", d.frequency_hz}, {"damping", d.damping}};
  j["kind"] = d.estop ? "estop" : (d.dual ? "dual" : "single");
  j["policy"] = d.policy == ChangePolicy::kBalanced ? "balanced" : "paper";
  j["jitter_window_samples"] = d.jitter_window;
  j["dip_return_fraction"] = d.dip_return_fraction;
  j["max_command"] = d.max_command;
  j["capacity_samples"] = d.capacity;
  j["ring_size"] = d.ring_size;
  j["accel"] = table(d.accel);
  j["accel"]["shaper"] = d.accel_label;
  if (d.dual) {
    j["decel"] = table(d.decel);
    j["decel"]["shaper"] = d.estop ? "none (E-stop)" : d.decel_label;
  }
  auto limit = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); };
  j["limits"] = {{"max_velocity", limit(d.limits.max_velocity)},
                 {"max_acceleration", limit(d.limits.max_acceleration)},
                 {"clamp", d.limits.clamp}};
  if (d.hoisting) {
    auto impulses = [](const Shaper& s) { return nlohmann::json{{"amplitude", s.amplitudes()}, {"time_s", s.times()}}; };
    nlohmann::json h;
    h["range_kind"] = d.hoist.by_cable_length ? "cable_length_m" : "frequency_hz";
    h["min"] = d.hoist.min;
    h["max"] = d.hoist.max;
    if (d.hoist.by_cable_length) h["gravity"] = d.hoist.gravity;
    h["frequency_min_hz"] = d.hoist.frequency_min();
    h["frequency_max_hz"] = d.hoist.frequency_max();
    h["rule"] = "times scale by frequency_hz / f (Shaper::retuned), then digitized with kSplitKeepMode for Mode(f, damping)";
    h["accel_impulses"] = impulses(d.accel_shaper);
    if (d.decel_shaper) h["decel_impulses"] = impulses(*d.decel_shaper);
    j["hoisting"] = h;
  }
  // nlohmann writes doubles with the shortest round-trip form: the tables parse back exactly.
  return j.dump(2) + "\n";
}

}  // namespace inshape::detail
