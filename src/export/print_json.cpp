// inshape export --format json: the description itself, for anyone writing their own port.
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
  j["algorithm"] = "inshape OperatorFilter (src/filter.cpp) without retune or drive limits; docs/deploy.md";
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
  // nlohmann writes doubles with the shortest round-trip form: the tables parse back exactly.
  return j.dump(2) + "\n";
}

}  // namespace inshape::detail
