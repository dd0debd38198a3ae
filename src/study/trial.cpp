// One placement trial: shaper cases, the filter and crane, the metrics (study.hpp).
#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <fmt/format.h>

#include "inshape/error.hpp"
#include "inshape/spec.hpp"
#include "inshape/study.hpp"

namespace inshape::study {

std::vector<ShaperCase> default_shaper_cases() {
  // EI / SI-ZO as the web page's preset: SI-ZO with EI's insensitivity 0.4 (V <= 5 % over +-20 %,
  // seed Section IV-B), so the two shapers of a move tolerate the same frequency error.
  const std::string sizo = "si-zo:insensitivity=0.4";
  return {{"unshaped", "none", "none", ChangePolicy::kBalanced},
          {"ZV", "zv", "same", ChangePolicy::kBalanced},
          {"ZVD", "zvd", "same", ChangePolicy::kBalanced},
          {"EI", "ei", "same", ChangePolicy::kBalanced},
          {"ZV/ZV-ZO", "zv", "zv-zo", ChangePolicy::kBalanced},
          {"EI/SI-ZO", "ei", sizo, ChangePolicy::kBalanced},
          {"ZV/ZV-ZO paper", "zv", "zv-zo", ChangePolicy::kPaper},
          {"EI/SI-ZO paper", "ei", sizo, ChangePolicy::kPaper}};
}

namespace {
std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}
}  // namespace

ShaperCase shaper_case_from_text(const std::string& text) {
  const std::string want = lower(text);
  for (const ShaperCase& c : default_shaper_cases())
    if (lower(c.label) == want) return c;
  if (text.empty()) throw InvalidArgument("text", "", "ACCEL[/DECEL][@paper|@balanced]", "empty shaper case");
  ShaperCase c;
  c.label = text;
  std::string body = text;
  if (const auto at = body.rfind('@'); at != std::string::npos) {
    const std::string policy = lower(body.substr(at + 1));
    if (policy == "paper") c.policy = ChangePolicy::kPaper;
    else if (policy == "balanced") c.policy = ChangePolicy::kBalanced;
    else
      throw InvalidArgument("text", text, "ACCEL[/DECEL][@paper|@balanced]",
                            fmt::format("shaper case '{}': policy must be @paper or @balanced, got '@{}'", text, policy));
    body = body.substr(0, at);
  }
  const auto slash = body.find('/');
  c.accel = body.substr(0, slash);
  c.decel = slash == std::string::npos ? "same" : body.substr(slash + 1);
  if (c.accel.empty() || c.decel.empty())
    throw InvalidArgument("text", text, "ACCEL[/DECEL][@paper|@balanced]",
                          fmt::format("shaper case '{}': give ACCEL[/DECEL][@paper|@balanced], e.g. zv/zv-zo", text));
  if (c.accel == "unshaped") c.accel = "none";
  if (c.decel == "unshaped") c.decel = "none";
  return c;
}

const std::vector<std::string>& metric_names() {
  static const std::vector<std::string> names = {"time_to_place_s",   "overshoot_trolley_m", "overshoot_payload_m",
                                                 "corrections",       "residual_sway_m",     "distance_driven_m",
                                                 "final_error_m"};
  return names;
}

double metric_value(const TrialMetrics& m, std::string_view name) {
  if (name == "time_to_place_s") return m.time_to_place_s ? *m.time_to_place_s : std::numeric_limits<double>::infinity();
  if (name == "overshoot_trolley_m") return m.overshoot_trolley_m;
  if (name == "overshoot_payload_m") return m.overshoot_payload_m;
  if (name == "corrections") return m.corrections;
  if (name == "residual_sway_m") return m.residual_sway_m;
  if (name == "distance_driven_m") return m.distance_driven_m;
  if (name == "final_error_m") return m.final_error_m;
  throw InvalidArgument("metric", std::string(name), "a metric_names() entry", fmt::format("unknown metric '{}'", name));
}

FilterConfig trial_filter_config(const TrialSetup& setup) {
  const auto& cr = setup.crane;
  if (!(cr.cable_length > 0) || !std::isfinite(cr.cable_length))
    throw InvalidArgument("cable_length", fmt::format("{}", cr.cable_length), "a finite number > 0 [m]");
  if (!(cr.damping >= 0 && cr.damping < 1)) throw InvalidArgument("damping", fmt::format("{}", cr.damping), "in [0, 1)");
  if (!(setup.sample_time > 0 && setup.sample_time <= 0.1))
    throw InvalidArgument("sample_time", fmt::format("{}", setup.sample_time), "in (0, 0.1] s");
  const Mode mode = Mode::from_cable_length(cr.cable_length, cr.damping, cr.gravity);
  auto shaper = [&](const std::string& spec, const char* which) {
    try {
      return parse_shaper(spec == "none" ? "unshaped" : spec, mode);
    } catch (const std::invalid_argument& e) {
      throw InvalidArgument(which, spec, "a shaper spec", fmt::format("shaper case '{}': {}", setup.shaper.label, e.what()));
    }
  };
  FilterConfig c;
  c.sample_period = setup.sample_time;
  c.mode = mode;
  c.policy = setup.shaper.policy;
  c.predict = false;  // the study reads no predicted stop; it does not change the output
  c.accel_shaper = shaper(setup.shaper.accel, "accel");
  const std::string& d = setup.shaper.decel;
  if (d == "same") {
    // single mode
  } else if (d == "none") {
    c.estop = setup.shaper.accel != "none";  // an unshaped stop after a shaped start
  } else {
    c.decel_shaper = shaper(d, "decel");
  }
  return c;
}

TrialMetrics metrics_from_samples(std::span<const double> u, std::span<const double> x, std::span<const double> p,
                                  double ts, double start, double target, double tol, double sway) {
  if (x.size() != p.size() || x.empty() || x.size() < u.size())
    throw InvalidArgument("x", fmt::format("{} and {} samples of x and p", x.size(), p.size()),
                          fmt::format("M >= {} samples of x and p each (M >= 1)", u.size()),
                          fmt::format("metrics: need M >= commands samples of x and p (M >= 1), got {} and {} for {} commands",
                                      x.size(), p.size(), u.size()));
  const std::size_t m = x.size();
  const double s = target >= start ? 1.0 : -1.0;
  TrialMetrics r;
  // Placement: scan backwards for the longest tail in which every condition holds, the command
  // of the sample included (u[k] is applied from t_k on).
  auto cmd = [&](std::size_t k) { return k < u.size() ? u[k] : 0.0; };
  std::optional<std::size_t> placed;
  for (std::size_t k = m; k-- > 0;) {
    const bool ok = std::abs(p[k] - target) <= tol && std::abs(x[k] - target) <= tol && std::abs(p[k] - x[k]) <= sway &&
                    std::abs(cmd(k)) <= 1e-9;
    if (!ok) break;
    placed = k;
  }
  if (placed) r.time_to_place_s = static_cast<double>(*placed) * ts;
  double ot = 0, op = 0;
  for (std::size_t k = 0; k < m; ++k) ot = std::max(ot, s * (x[k] - target)), op = std::max(op, s * (p[k] - target));
  r.overshoot_trolley_m = ot, r.overshoot_payload_m = op;
  int moves = 0;
  bool moving = false;
  for (double v : u) {
    const bool now = std::abs(v) > 1e-9;
    if (now && !moving) ++moves;
    moving = now;
  }
  r.corrections = std::max(0, moves - 1);  // an int into the double
  const auto tail = static_cast<std::size_t>(std::lround(2.0 / ts));
  double rs = 0;
  for (std::size_t k = m > tail ? m - tail : 0; k < m; ++k) rs = std::max(rs, std::abs(p[k] - x[k]));
  r.residual_sway_m = rs;
  double dist = 0;
  for (std::size_t k = 0; k + 1 < m; ++k) dist += std::abs(x[k + 1] - x[k]);
  r.distance_driven_m = dist;
  r.final_error_m = s * (p[m - 1] - target);
  return r;
}

namespace {
sim::CraneStepper make_crane(const TrialSetup& setup) {
  CraneParameters c = setup.crane;
  return sim::CraneStepper(c);
}
}  // namespace

TrialSimulator::TrialSimulator(const TrialSetup& setup) : TrialSimulator(setup, trial_filter_config(setup)) {}
TrialSimulator::TrialSimulator(const TrialSetup& setup, const FilterConfig& config)
    : filter_(config), crane_(make_crane(setup)), ts_(setup.sample_time), start_(setup.start) {}

void TrialSimulator::step(double command) {
  filter_.update(command, out_);
  crane_.step(out_.velocity, ts_);
}

namespace {
std::size_t tail_samples(double ts) { return static_cast<std::size_t>(std::lround(kTailSeconds / ts)); }

void check_command(std::span<const double> command) {
  for (std::size_t i = 0; i < command.size(); ++i)
    if (!std::isfinite(command[i]))
      throw InvalidArgument(fmt::format("command[{}]", i), fmt::format("{}", command[i]), "a finite number");
}
}  // namespace

TrialMetrics trial_metrics(const TrialSetup& setup, std::span<const double> command) {
  return trial_metrics(setup, trial_filter_config(setup), command);
}

TrialMetrics trial_metrics(const TrialSetup& setup, const FilterConfig& config, std::span<const double> command) {
  check_command(command);
  TrialSimulator sim(setup, config);
  const std::size_t m = command.size() + tail_samples(setup.sample_time);
  std::vector<double> x(m), p(m);
  for (std::size_t k = 0; k < m; ++k) {
    sim.step(k < command.size() ? command[k] : 0.0);
    x[k] = sim.trolley(), p[k] = sim.payload();
  }
  return metrics_from_samples(command, x, p, setup.sample_time, setup.start, setup.target, setup.tolerance,
                              setup.settle_sway);
}

VirtualTrial run_virtual_trial(const TrialSetup& setup, const FilterConfig& config, const OperatorTraits& op,
                               double max_time_s) {
  TrialSimulator sim(setup, config);
  VirtualOperator person(op, setup.start, setup.target, setup.sample_time, setup.tolerance, setup.settle_sway);
  const auto max_n = static_cast<std::size_t>(std::lround(max_time_s / setup.sample_time));
  VirtualTrial out;
  // The trajectory is kept per thread: a fresh 1 MB a run cost a tenth of the study in page faults.
  thread_local std::vector<double> x, p;
  x.clear(), p.clear();
  out.command.reserve(max_n);
  // The operator sees the crane as it is at the start of each sample and sets that sample's command.
  while (out.command.size() < max_n) {
    const double u = person.update(sim.trolley(), sim.payload());
    if (person.done()) break;
    out.command.push_back(u);
    sim.step(u);
    x.push_back(sim.trolley()), p.push_back(sim.payload());
  }
  for (std::size_t k = 0, n = tail_samples(setup.sample_time); k < n; ++k) {
    sim.step(0.0);
    x.push_back(sim.trolley()), p.push_back(sim.payload());
  }
  out.metrics = metrics_from_samples(out.command, x, p, setup.sample_time, setup.start, setup.target,
                                     setup.tolerance, setup.settle_sway);
  return out;
}

}  // namespace inshape::study
