// The study's JSON report and the human experiment files (study.hpp).
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>
#include <tuple>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "inshape/error.hpp"
#include "inshape/study.hpp"

namespace inshape::study {

namespace {
using json = nlohmann::json;

json number_or_null(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

std::string policy_name(ChangePolicy p) { return p == ChangePolicy::kPaper ? "paper" : "balanced"; }

json interval_json(const MedianInterval& m) {
  return {{"median", number_or_null(m.median)}, {"lo", number_or_null(m.lo)}, {"hi", number_or_null(m.hi)}, {"n", m.n}};
}

json metrics_json(const TrialMetrics& m) {
  json j;
  j["time_to_place_s"] = m.time_to_place_s ? json(*m.time_to_place_s) : json(nullptr);
  j["overshoot_trolley_m"] = m.overshoot_trolley_m;
  j["overshoot_payload_m"] = m.overshoot_payload_m;
  j["corrections"] = m.corrections;
  j["residual_sway_m"] = m.residual_sway_m;
  j["distance_driven_m"] = m.distance_driven_m;
  j["final_error_m"] = m.final_error_m;
  return j;
}

std::string group_name(const StudyResult& r, OperatorKind k) {
  return r.human ? "human" : std::string(operator_kind_name(k));
}
}  // namespace

std::string study_json(const StudyResult& r, double elapsed_s) {
  const StudyConfig& c = r.config;
  json cfg;
  if (!r.human) {
    cfg["operators"] = c.operators, cfg["targets"] = c.targets, cfg["seed"] = c.seed;
    cfg["models"] = json::array();
    for (OperatorKind k : c.kinds) cfg["models"].push_back(operator_kind_name(k));
    cfg["damping"] = c.damping, cfg["max_speed_mps"] = c.max_speed, cfg["sample_time_s"] = c.sample_time;
    cfg["tolerance_m"] = c.tolerance, cfg["settle_sway_m"] = c.settle_sway;
    cfg["target_distance_m"] = {c.min_distance, c.max_distance};
  }
  cfg["cable_lengths_m"] = c.cable_lengths;
  cfg["shapers"] = json::array();
  for (const ShaperCase& s : c.shapers)
    cfg["shapers"].push_back({{"label", s.label}, {"accel", s.accel}, {"decel", s.decel}, {"policy", policy_name(s.policy)}});
  json out = {{"format", "inshape-study"},
              {"version", 1},
              {"population", r.human ? "human" : "virtual"},
              {"config", cfg},
              {"interval", "median with a distribution-free 95 % order-statistic interval (binomial ranks)"},
              {"test", "Wilcoxon signed-rank, paired by operator and target (people: per-person medians); "
                       "effect size: matched-pairs rank-biserial correlation, positive when a > b"},
              {"runs", r.runs.size()},
              {"elapsed_s", elapsed_s}};
  json sums = json::array();
  for (const StudySummary& s : r.summaries) {
    json m;
    for (const auto& [name, mi] : s.metrics) m[name] = interval_json(mi);
    sums.push_back({{"model", group_name(r, s.kind)},
                    {"cable_length_m", c.cable_lengths.at(s.cable)},
                    {"shaper", c.shapers.at(s.shaper).label},
                    {"n", s.metrics.begin()->second.n},
                    {"placed_fraction", s.placed_fraction},
                    {"metrics", m}});
  }
  out["summaries"] = sums;
  json cmps = json::array();
  for (const StudyComparison& x : r.comparisons) {
    const WilcoxonResult& t = x.test;
    cmps.push_back({{"model", group_name(r, x.kind)},
                    {"cable_length_m", c.cable_lengths.at(x.cable)},
                    {"a", c.shapers.at(x.a).label},
                    {"b", c.shapers.at(x.b).label},
                    {"metric", x.metric},
                    {"n", t.n},
                    {"median_difference", number_or_null(t.median_difference)},
                    {"w_plus", t.w_plus},
                    {"w_minus", t.w_minus},
                    {"statistic", t.statistic},
                    {"p_value", t.p_value},
                    {"exact", t.exact},
                    {"rank_biserial", t.n ? json(t.rank_biserial) : json(nullptr)}});
  }
  out["comparisons"] = cmps;
  return out.dump(2) + "\n";
}

// ---- experiment files ----

namespace {
struct Where {
  const std::string& file;
  int trial;  // 0: the file's header
  [[noreturn]] void fail(const std::string& field, const std::string& what) const {
    // The field is the key's place in the file ("run.json: trial 3: command"): the message as before.
    if (trial > 0) throw InvalidArgument(fmt::format("{}: trial {}: {}", file, trial, field), "", "an experiment file", what);
    throw InvalidArgument(fmt::format("{}: {}", file, field), "", "an experiment file", what);
  }
  const json& at(const json& o, const std::string& key, const std::string& field) const {
    if (!o.is_object() || !o.contains(key)) fail(field, "missing");
    return o.at(key);
  }
  double number(const json& o, const std::string& key, const std::string& field, double lo, double hi,
                bool lo_open = false) const {
    const json& v = at(o, key, field);
    if (!v.is_number()) fail(field, fmt::format("must be a number, got {}", v.dump()));
    const double x = v.get<double>();
    if (!std::isfinite(x) || x < lo || x > hi || (lo_open && x == lo))
      fail(field, fmt::format("must be a number in {}{}, {}], got {}", lo_open ? "(" : "[", lo, hi, v.dump()));
    return x;
  }
  std::string text(const json& o, const std::string& key, const std::string& field) const {
    const json& v = at(o, key, field);
    if (!v.is_string()) fail(field, fmt::format("must be a string, got {}", v.dump()));
    return v.get<std::string>();
  }
};
}  // namespace

ExperimentFile parse_experiment(std::string_view text, const std::string& name) {
  ExperimentFile f;
  f.name = name;
  json j;
  try {
    j = json::parse(text);
  } catch (const json::parse_error& e) {
    throw InvalidArgument(name, "", "an experiment file (JSON)", fmt::format("not valid JSON: {}", e.what()));
  }
  const Where w{name, 0};
  if (!j.is_object()) w.fail("the file", "must be a JSON object");
  if (w.text(j, "format", "format") != "inshape-experiment")
    w.fail("format", fmt::format("must be \"inshape-experiment\", got {}", j["format"].dump()));
  if (const json& v = w.at(j, "version", "version"); !v.is_number_integer() || v.get<long long>() != 1)
    w.fail("version", fmt::format("must be 1 (the only version this inshape reads), got {}", v.dump()));
  f.person = w.text(j, "person", "person");
  if (f.person.empty()) w.fail("person", "must be a non-empty id");
  if (j.contains("created")) f.created = w.text(j, "created", "created");
  const json& crane = w.at(j, "crane", "crane");
  f.setup.crane.cable_length = w.number(crane, "cable_length_m", "crane.cable_length_m", 0.1, 1000);
  f.setup.crane.damping = w.number(crane, "damping_ratio", "crane.damping_ratio", 0, 0.999);
  f.setup.crane.max_velocity = w.number(crane, "max_speed_mps", "crane.max_speed_mps", 0, 100, true);
  const json& filter = w.at(j, "filter", "filter");
  f.setup.sample_time = w.number(filter, "sample_time_s", "filter.sample_time_s", 0, 0.1, true);
  const std::string policy = w.text(filter, "policy", "filter.policy");
  if (policy == "balanced") f.setup.shaper.policy = ChangePolicy::kBalanced;
  else if (policy == "paper") f.setup.shaper.policy = ChangePolicy::kPaper;
  else w.fail("filter.policy", fmt::format("must be \"balanced\" or \"paper\", got \"{}\"", policy));
  f.setup.tolerance = w.number(j, "tolerance_m", "tolerance_m", 0, 10, true);
  f.setup.settle_sway = w.number(j, "settle_sway_m", "settle_sway_m", 0, 10, true);
  const json& trials = w.at(j, "trials", "trials");
  if (!trials.is_array()) w.fail("trials", "must be an array");
  for (std::size_t i = 0; i < trials.size(); ++i) {
    const json& t = trials[i];
    int number = static_cast<int>(i) + 1;
    if (t.is_object() && t.contains("trial") && t["trial"].is_number_integer()) number = t["trial"].get<int>();
    const Where tw{name, number};
    if (!t.is_object()) tw.fail("trial", "must be an object");
    const json& nj = tw.at(t, "trial", "trial");
    if (!nj.is_number_integer() || nj.get<long long>() < 1)
      Where{name, 0}.fail(fmt::format("trials[{}].trial", i), fmt::format("must be an integer >= 1, got {}", nj.dump()));
    ExperimentTrial tr;
    tr.trial = number;
    const json& pr = tw.at(t, "practice", "practice");
    if (!pr.is_boolean()) tw.fail("practice", fmt::format("must be true or false, got {}", pr.dump()));
    tr.practice = pr.get<bool>();
    const json& sh = tw.at(t, "shaper", "shaper");
    tr.shaper.label = tw.text(sh, "label", "shaper.label");
    tr.shaper.accel = tw.text(sh, "accel", "shaper.accel");
    tr.shaper.decel = tw.text(sh, "decel", "shaper.decel");
    tr.shaper.policy = f.setup.shaper.policy;
    if (tr.shaper.label.empty()) tw.fail("shaper.label", "must be non-empty");
    if (tr.shaper.accel.empty() || tr.shaper.accel == "same") tw.fail("shaper.accel", "must be a spec string or \"none\"");
    if (tr.shaper.decel.empty()) tw.fail("shaper.decel", "must be a spec string, \"same\" or \"none\"");
    tr.start = tw.number(t, "start_m", "start_m", -1e6, 1e6);
    tr.target = tw.number(t, "target_m", "target_m", -1e6, 1e6);
    const json& cmd = tw.at(t, "command", "command");
    if (!cmd.is_array()) tw.fail("command", "must be an array of velocities [m/s]");
    tr.command.reserve(cmd.size());
    for (std::size_t k = 0; k < cmd.size(); ++k) {
      if (!cmd[k].is_number() || !std::isfinite(cmd[k].get<double>()))
        tw.fail(fmt::format("command[{}]", k), fmt::format("must be a finite number, got {}", cmd[k].dump()));
      const double v = cmd[k].get<double>();
      if (std::abs(v) > 100) tw.fail(fmt::format("command[{}]", k), fmt::format("must be in [-100, 100] m/s, got {}", v));
      tr.command.push_back(v);
    }
    const json& m = tw.at(t, "metrics", "metrics");
    if (!m.is_object()) tw.fail("metrics", "must be an object");
    auto num = [&](const std::string& key) {
      const json& v = tw.at(m, key, "metrics." + key);
      if (!v.is_number()) tw.fail("metrics." + key, fmt::format("must be a number, got {}", v.dump()));
      return v.get<double>();
    };
    const json& ttp = tw.at(m, "time_to_place_s", "metrics.time_to_place_s");
    if (ttp.is_null()) tr.metrics.time_to_place_s.reset();
    else if (ttp.is_number()) tr.metrics.time_to_place_s = ttp.get<double>();
    else tw.fail("metrics.time_to_place_s", fmt::format("must be a number or null, got {}", ttp.dump()));
    tr.metrics.overshoot_trolley_m = num("overshoot_trolley_m");
    tr.metrics.overshoot_payload_m = num("overshoot_payload_m");
    tr.metrics.corrections = num("corrections");
    tr.metrics.residual_sway_m = num("residual_sway_m");
    tr.metrics.distance_driven_m = num("distance_driven_m");
    tr.metrics.final_error_m = num("final_error_m");
    f.trials.push_back(std::move(tr));
  }
  return f;
}

std::string experiment_json(const ExperimentFile& f) {
  json j = {{"format", "inshape-experiment"},
            {"version", 1},
            {"person", f.person},
            {"created", f.created},
            {"crane",
             {{"cable_length_m", f.setup.crane.cable_length},
              {"damping_ratio", f.setup.crane.damping},
              {"max_speed_mps", f.setup.crane.max_velocity}}},
            {"filter", {{"sample_time_s", f.setup.sample_time}, {"policy", policy_name(f.setup.shaper.policy)}}},
            {"tolerance_m", f.setup.tolerance},
            {"settle_sway_m", f.setup.settle_sway}};
  json trials = json::array();
  for (const ExperimentTrial& t : f.trials)
    trials.push_back({{"trial", t.trial},
                      {"practice", t.practice},
                      {"shaper", {{"label", t.shaper.label}, {"accel", t.shaper.accel}, {"decel", t.shaper.decel}}},
                      {"start_m", t.start},
                      {"target_m", t.target},
                      {"command", t.command},
                      {"metrics", metrics_json(t.metrics)}});
  j["trials"] = trials;
  return j.dump(1) + "\n";
}

namespace {
bool differ(std::optional<double> a, std::optional<double> b) {
  if (a.has_value() != b.has_value()) return true;
  if (!a) return false;
  return std::abs(*a - *b) > 1e-6 * std::max(std::abs(*a), std::abs(*b)) + 1e-12;
}
}  // namespace

HumanStudy analyze_experiments(const std::vector<ExperimentFile>& files) {
  HumanStudy h;
  std::map<std::string, std::size_t> person_index, shaper_index;
  std::map<double, std::size_t> cable_index;
  std::vector<double> cables;
  // person x cable x shaper -> that person's trials' metrics
  std::map<std::tuple<std::size_t, std::size_t, std::size_t>, std::vector<TrialMetrics>> cells;
  std::map<std::string, std::pair<std::string, int>> label_seen;  // label -> file, trial of first use
  for (const ExperimentFile& f : files) {
    if (!person_index.count(f.person)) person_index[f.person] = h.people.size(), h.people.push_back(f.person);
    const std::size_t person = person_index[f.person];
    const double L = f.setup.crane.cable_length;
    if (!cable_index.count(L)) cable_index[L] = cables.size(), cables.push_back(L);
    std::map<std::string, FilterConfig> configs;  // one design per shaper case and file
    for (const ExperimentTrial& t : f.trials) {
      TrialSetup setup = f.setup;
      setup.shaper = t.shaper;
      setup.start = t.start, setup.target = t.target;
      const std::string key = t.shaper.accel + "\n" + t.shaper.decel;
      if (!configs.count(key)) {
        try {
          configs.emplace(key, trial_filter_config(setup));
        } catch (const std::invalid_argument& e) {
          throw InvalidArgument(fmt::format("{}: trial {}: shaper", f.name, t.trial), "", "a shaper case", e.what());
        }
      }
      const TrialMetrics m = trial_metrics(setup, configs.at(key), t.command);
      ++h.trials;
      for (const std::string& name : metric_names()) {
        auto opt = [&](const TrialMetrics& x) -> std::optional<double> {
          if (name == "time_to_place_s") return x.time_to_place_s;
          return metric_value(x, name);
        };
        if (differ(opt(t.metrics), opt(m))) h.mismatches.push_back({f.name, t.trial, name, opt(t.metrics), opt(m)});
      }
      if (t.practice) {
        ++h.practice_trials;
        continue;
      }
      auto it = shaper_index.find(t.shaper.label);
      if (it == shaper_index.end()) {
        it = shaper_index.emplace(t.shaper.label, h.shapers.size()).first;
        h.shapers.push_back(t.shaper);
        label_seen[t.shaper.label] = {f.name, t.trial};
      } else {
        const ShaperCase& s = h.shapers[it->second];
        if (s.accel != t.shaper.accel || s.decel != t.shaper.decel || s.policy != t.shaper.policy) {
          const auto& [file0, trial0] = label_seen[t.shaper.label];
          throw InvalidArgument(fmt::format("{}: trial {}: shaper.label", f.name, t.trial), t.shaper.label,
                                "one shaper case per label", fmt::format(
              "'{}' names {}/{} ({}) here but {}/{} ({}) in {} trial {}",
              t.shaper.label, t.shaper.accel, t.shaper.decel, t.shaper.policy == ChangePolicy::kPaper ? "paper" : "balanced",
              s.accel, s.decel, s.policy == ChangePolicy::kPaper ? "paper" : "balanced", file0, trial0));
        }
      }
      cells[{person, cable_index[L], it->second}].push_back(m);
    }
  }
  // Per person and shaper: the median of each metric over that person's trials.
  for (const auto& [key, list] : cells) {
    const auto& [person, cable, shaper] = key;
    StudyRun run;
    run.kind = OperatorKind::kRelease;  // unused for people
    run.op = static_cast<int>(person), run.target_index = 0, run.cable = cable, run.shaper = shaper;
    for (const std::string& name : metric_names()) {
      std::vector<double> v;
      for (const TrialMetrics& m : list) v.push_back(metric_value(m, name));
      const double med = median_interval(v).median;
      if (name == "time_to_place_s") {
        if (std::isfinite(med)) run.metrics.time_to_place_s = med;
      } else if (name == "overshoot_trolley_m") run.metrics.overshoot_trolley_m = med;
      else if (name == "overshoot_payload_m") run.metrics.overshoot_payload_m = med;
      else if (name == "corrections") run.metrics.corrections = med;
      else if (name == "residual_sway_m") run.metrics.residual_sway_m = med;
      else if (name == "distance_driven_m") run.metrics.distance_driven_m = med;
      else if (name == "final_error_m") run.metrics.final_error_m = med;
    }
    h.result.runs.push_back(run);
  }
  h.result.human = true;
  h.result.config.cable_lengths = cables;
  h.result.config.shapers = h.shapers;
  h.result.config.operators = static_cast<int>(h.people.size());
  summarize(h.result, cables.size(), h.shapers);
  return h;
}

}  // namespace inshape::study
