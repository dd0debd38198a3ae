// `inshape study` (issue 23): virtual operators place a load with each shaper case on the nonlinear
// crane, or `--human FILE...` re-simulates the web page's experiment files; medians with 95 %
// intervals per shaper and paired Wilcoxon signed-rank tests (include/inshape/study.hpp).
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>

#include <fmt/format.h>

#include "common.hpp"
#include "inshape/spec.hpp"
#include "inshape/study.hpp"
#include "plot.hpp"
#include "subcommands.hpp"

namespace inshape::cli {

namespace {
using namespace inshape::study;

std::string cell(const MedianInterval& m) {
  auto f = [](double v) { return std::isnan(v) ? std::string("-") : std::isinf(v) ? std::string("never") : fmt::format("{:.3g}", v); };
  return fmt::format("{} [{}, {}]", f(m.median), f(m.lo), f(m.hi));
}

std::string tables(const StudyResult& r) {
  const auto& names = metric_names();
  std::string out;
  std::string group;
  for (const StudySummary& s : r.summaries) {
    const std::string g = fmt::format("{} | cable {} m", r.human ? "people" : std::string(operator_kind_name(s.kind)),
                                      r.config.cable_lengths.at(s.cable));
    if (g != group) {
      group = g;
      out += fmt::format("\n== {} (n per shaper: {}) ==\n{:<22} {:>7}", g, s.metrics.begin()->second.n, "shaper", "placed");
      for (const std::string& n : names) out += fmt::format(" {:>26}", n);
      out += "\n";
    }
    out += fmt::format("{:<22} {:>6.0f}%", r.config.shapers.at(s.shaper).label, 100 * s.placed_fraction);
    for (const std::string& n : names) out += fmt::format(" {:>26}", cell(s.metrics.at(n)));
    out += "\n";
  }
  out += "\nmedian [95 % interval: distribution-free, order statistics]; time_to_place 'never': not placed\n";
  out += "\nPaired comparisons (Wilcoxon signed-rank; r: matched-pairs rank-biserial, > 0 when a > b)\n";
  out += fmt::format("{:<10} {:>6} {:<20} {:<20} {:<20} {:>5} {:>11} {:>10} {:>6}\n", "model", "cable", "a", "b", "metric", "n",
                     "median a-b", "p", "r");
  for (const StudyComparison& c : r.comparisons) {
    if (c.metric != "overshoot_payload_m" && c.metric != "time_to_place_s" && c.metric != "corrections") continue;
    const WilcoxonResult& t = c.test;
    out += fmt::format("{:<10} {:>6.3g} {:<20} {:<20} {:<20} {:>5} {:>11.4g} {:>10.3g} {:>6.2f}\n",
                       r.human ? "people" : std::string(operator_kind_name(c.kind)), r.config.cable_lengths.at(c.cable),
                       r.config.shapers.at(c.a).label, r.config.shapers.at(c.b).label, c.metric, t.n,
                       t.median_difference, t.p_value, t.n ? t.rank_biserial : 0.0);
  }
  out += "(--json has every metric's comparisons)\n";
  return out;
}

void plot(const std::string& path, const StudyResult& r) {
  const std::pair<const char*, const char*> panels[] = {{"overshoot_payload_m", "payload overshoot [m]"},
                                                        {"time_to_place_s", "time to place [s]"},
                                                        {"corrections", "corrective moves"}};
  std::string legend;
  for (std::size_t i = 0; i < r.config.shapers.size(); ++i)
    legend += fmt::format("{}{}={}", i ? ", " : "", i + 1, r.config.shapers[i].label);
  const double colours[][3] = {{0.12, 0.47, 0.71}, {0.84, 0.15, 0.16}, {0.17, 0.63, 0.17}, {0.58, 0.40, 0.74}, {1.0, 0.5, 0.05}};
  std::vector<PlotPanel> out;
  for (const auto& [metric, title] : panels) {
    PlotPanel p;
    p.title = std::string(title) + " - median per shaper case (" + legend + ")";
    p.x_label = "shaper case";
    p.y_label = title;
    std::map<std::string, PlotSeries> by;
    for (const StudySummary& s : r.summaries) {
      const std::string name = fmt::format("{} {} m", r.human ? "people" : std::string(operator_kind_name(s.kind)),
                                           r.config.cable_lengths.at(s.cable));
      PlotSeries& ser = by[name];
      ser.label = name;
      const double v = s.metrics.at(metric).median;
      if (std::isfinite(v)) ser.x.push_back(double(s.shaper + 1)), ser.y.push_back(v);
    }
    std::size_t i = 0;
    for (auto& [name, ser] : by) {
      const auto& c = colours[i++ % 5];
      ser.r = c[0], ser.g = c[1], ser.b = c[2];
      if (!ser.x.empty()) p.series.push_back(ser);
    }
    out.push_back(p);
  }
  write_png(path, out);
}

std::string slurp_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::invalid_argument(fmt::format("--human: cannot read '{}': {}", path, std::strerror(errno)));
  std::stringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw std::invalid_argument(fmt::format("--human: reading '{}' failed", path));
  return ss.str();
}

std::vector<double> parse_lengths(const std::string& text) {
  std::vector<double> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    std::size_t used = 0;
    double v = 0;
    try {
      v = std::stod(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != item.size() || item.empty() || !(v >= 0.1 && v <= 1000))
      throw std::invalid_argument(fmt::format("--cable-lengths: each must be a number in [0.1, 1000] m, got '{}'", item));
    out.push_back(v);
  }
  if (out.empty()) throw std::invalid_argument("--cable-lengths: give at least one length, e.g. 5 or 2,5,10");
  return out;
}
}  // namespace

void add_study(CLI::App& app, Emit emit) {
  auto* cmd = app.add_subcommand("study", "virtual operators (or people: --human) place a load with each shaper case (issue 23)");
  struct Args {
    int operators = 50, targets = 1;
    std::string shapers, models = "release,creep,corrector,crossover", cables = "5", plot;
    double damping = 0.0, max_speed = 0.35, tolerance = 0.05, settle_sway = 0.05;
    std::uint64_t seed = 1;
    unsigned threads = 0;
    bool json = false;
    std::vector<std::string> human;
  };
  auto args = std::make_shared<Args>();
  cmd->add_option("--operators", args->operators, "virtual operators per operator model (4 models x 50: 200 per shaper case)")
      ->check(integer_in(1, 1000000))->capture_default_str();
  cmd->add_option("--targets", args->targets, "targets per operator")->check(integer_in(1, 1000))->capture_default_str();
  cmd->add_option("--shapers", args->shapers,
                  "comma-separated shaper cases: labels (unshaped, ZV, ZVD, EI, ZV/ZV-ZO, EI/SI-ZO, \"ZV/ZV-ZO paper\", "
                  "\"EI/SI-ZO paper\"; the default is all of them) or ACCEL[/DECEL][@paper|@balanced] with spec strings");
  cmd->add_option("--models", args->models, "operator models: release, creep, corrector, crossover")->capture_default_str();
  cmd->add_option("--cable-lengths", args->cables, "comma-separated cable lengths [m]")->capture_default_str();
  cmd->add_option("--damping", args->damping, "damping ratio of the swing")->check(number_in(0, 1, false, true))->capture_default_str();
  cmd->add_option("--max-speed", args->max_speed, "the crane's Vmax [m/s]")->check(number_in(0, 10, true, false))->capture_default_str();
  cmd->add_option("--tolerance", args->tolerance, "placement tolerance [m]")->check(number_in(0, 10, true, false))->capture_default_str();
  cmd->add_option("--settle-sway", args->settle_sway, "largest sway counted as settled [m]")
      ->check(number_in(0, 10, true, false))->capture_default_str();
  cmd->add_option("--seed", args->seed, "random seed (the same seed gives the same study)")->capture_default_str();
  cmd->add_option("--threads", args->threads, "worker threads (0: one per core)")->check(integer_in(0, 256))->capture_default_str();
  cmd->add_flag("--json", args->json, "print one JSON object");
  cmd->add_option("--plot", args->plot, "write a PNG of the medians per shaper case");
  cmd->add_option("--human", args->human, "experiment files from the web page's experiment mode: re-simulate and analyse")
      ->expected(1, -1);
  cmd->callback([args, emit] {
    const auto t0 = std::chrono::steady_clock::now();
    std::vector<ShaperCase> shapers;
    if (!args->shapers.empty())
      for_option("--shapers", [&] {
        for (const std::string& item : split_shaper_list(args->shapers)) shapers.push_back(shaper_case_from_text(item));
        return 0;
      });
    StudyResult result;
    std::string warnings, head;
    nlohmann::json extra;
    if (!args->human.empty()) {
      if (!args->shapers.empty()) throw std::invalid_argument("--shapers: not with --human (the files name their shapers)");
      std::vector<ExperimentFile> files;
      for (const std::string& path : args->human) files.push_back(parse_experiment(slurp_file(path), path));
      HumanStudy h = analyze_experiments(files);
      for (const MetricMismatch& m : h.mismatches) {
        auto f = [](const std::optional<double>& v) { return v ? fmt::format("{:.10g}", *v) : std::string("null"); };
        warnings += fmt::format("inshape: warning: {}: trial {}: {}: the page has {}, the library recomputes {}\n", m.file,
                                m.trial, m.metric, f(m.page), f(m.recomputed));
      }
      head = fmt::format("human study: {} file(s), {} people, {} trials ({} practice, not analysed), {} metric(s) differ "
                         "from the page's by more than 1e-6 relative\n",
                         files.size(), h.people.size(), h.trials, h.practice_trials, h.mismatches.size());
      extra["files"] = args->human;
      extra["people"] = h.people;
      extra["trials"] = h.trials, extra["practice_trials"] = h.practice_trials;
      extra["mismatches"] = nlohmann::json::array();
      for (const MetricMismatch& m : h.mismatches) {
        auto f = [](const std::optional<double>& v) { return v ? nlohmann::json(*v) : nlohmann::json(nullptr); };
        extra["mismatches"].push_back(
            {{"file", m.file}, {"trial", m.trial}, {"metric", m.metric}, {"page", f(m.page)}, {"recomputed", f(m.recomputed)}});
      }
      result = std::move(h.result);
    } else {
      StudyConfig c;
      c.operators = args->operators, c.targets = args->targets;
      c.kinds.clear();
      for_option("--models", [&] {
        std::stringstream ss(args->models);
        std::string item;
        while (std::getline(ss, item, ',')) c.kinds.push_back(operator_kind_from_name(item));
        if (c.kinds.empty()) throw std::invalid_argument("give at least one model");
        return 0;
      });
      if (!shapers.empty()) c.shapers = shapers;
      c.cable_lengths = parse_lengths(args->cables);
      c.damping = args->damping, c.max_speed = args->max_speed, c.tolerance = args->tolerance;
      c.settle_sway = args->settle_sway, c.seed = args->seed, c.threads = args->threads;
      Progress progress("study: runs", args->json);
      result = for_option("--shapers", [&] {
        return run_study(c, [&](std::size_t done, std::size_t total) { progress(done, total); });
      });
      head = fmt::format("virtual study: {} operators per model x {} target(s) x {} shaper cases x {} cable length(s), "
                         "seed {}, {} runs\n",
                         c.operators, c.targets, c.shapers.size(), c.cable_lengths.size(), c.seed, result.runs.size());
    }
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (!args->plot.empty()) plot(args->plot, result);
    // Warnings go to stderr before the output (which main() prints only on success).
    std::cerr << warnings;
    if (args->json) {
      nlohmann::json j = nlohmann::json::parse(study_json(result, elapsed));
      for (auto it = extra.begin(); extra.is_object() && it != extra.end(); ++it) j[it.key()] = it.value();
      emit({j.dump(2) + "\n"});
      return;
    }
    emit({head + tables(result) + fmt::format("elapsed {:.2f} s\n", elapsed)});
  });
}

}  // namespace inshape::cli
