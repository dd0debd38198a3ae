// The virtual-operator study and its summaries (study.hpp).
#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <mutex>
#include <stdexcept>
#include <thread>

#include <fmt/format.h>

#include "inshape/error.hpp"
#include "inshape/study.hpp"

namespace inshape::study {

namespace {
void check(const StudyConfig& c) {
  // StudyConfig's members are the fields.
  const auto bad = [](const char* field, const std::string& value, const std::string& allowed) {
    throw InvalidArgument(field, value, allowed);
  };
  const auto text = [](double v) { return fmt::format("{}", v); };
  if (c.operators < 1 || c.operators > 1000000) bad("operators", std::to_string(c.operators), "in [1, 1000000]");
  if (c.targets < 1 || c.targets > 1000) bad("targets", std::to_string(c.targets), "in [1, 1000]");
  if (c.kinds.empty()) bad("kinds", "none", "at least one operator model");
  if (c.shapers.empty()) bad("shapers", "none", "at least one shaper case");
  if (c.cable_lengths.empty()) bad("cable_lengths", "none", "at least one cable length");
  for (double l : c.cable_lengths)
    if (!(l >= 0.1 && l <= 1000)) bad("cable_lengths", text(l), "each in [0.1, 1000] m");
  if (!(c.max_speed > 0 && c.max_speed <= 10)) bad("max_speed", text(c.max_speed), "in (0, 10] m/s");
  if (!(c.tolerance > 0 && c.tolerance <= 10)) bad("tolerance", text(c.tolerance), "in (0, 10] m");
  if (!(c.settle_sway > 0 && c.settle_sway <= 10)) bad("settle_sway", text(c.settle_sway), "in (0, 10] m");
  if (!(c.min_distance > 0 && c.max_distance >= c.min_distance && c.max_distance <= 1000))
    bad("max_distance", fmt::format("[{}, {}]", c.min_distance, c.max_distance), "0 < min_distance <= max_distance <= 1000 m");
  if (!(c.max_time_s > 0 && c.max_time_s <= 3600)) bad("max_time_s", text(c.max_time_s), "in (0, 3600] s");
}
}  // namespace

StudyResult run_study(const StudyConfig& config, const std::function<void(std::size_t, std::size_t)>& progress) {
  check(config);
  const std::size_t nk = config.kinds.size(), no = std::size_t(config.operators), nt = std::size_t(config.targets),
                    nc = config.cable_lengths.size(), ns = config.shapers.size();
  // Filters are designed once per cable and case (an SI-ZO design is a numerical optimization).
  std::vector<TrialSetup> setups(nc * ns);
  std::vector<FilterConfig> filters(nc * ns);
  for (std::size_t c = 0; c < nc; ++c)
    for (std::size_t s = 0; s < ns; ++s) {
      TrialSetup& t = setups[c * ns + s];
      t.crane.cable_length = config.cable_lengths[c];
      t.crane.damping = config.damping;
      t.crane.max_velocity = config.max_speed;
      t.sample_time = config.sample_time;
      t.shaper = config.shapers[s];
      t.tolerance = config.tolerance, t.settle_sway = config.settle_sway;
      filters[c * ns + s] = trial_filter_config(t);
    }
  StudyResult result;
  result.config = config;
  const std::size_t total = nk * no * nt * nc * ns;
  result.runs.resize(total);
  std::atomic<std::size_t> next{0}, done{0};
  std::exception_ptr error;
  std::mutex error_mutex;
  auto work = [&](bool report) {
    for (;;) {
      const std::size_t i = next.fetch_add(1);
      if (i >= total) return;
      try {
        std::size_t r = i;
        const std::size_t s = r % ns; r /= ns;
        const std::size_t c = r % nc; r /= nc;
        const std::size_t tg = r % nt; r /= nt;
        const std::size_t op = r % no; r /= no;
        const std::size_t k = r;
        OperatorTraits traits = random_operator(config.kinds[k], config.seed, op, config.max_speed);
        // The target and the noise differ per target and cable but not per shaper: the pairs of
        // the comparisons are the same person on the same task.
        Random tr(traits.noise_seed ^ (0xA24BAED4963EE407ull * (tg + 1)));
        const double distance = tr.uniform(config.min_distance, config.max_distance);
        traits.noise_seed ^= 0x9FB21C651E98DF25ull * (tg + 1) + 0xD6E8FEB86659FD93ull * (c + 1);
        TrialSetup setup = setups[c * ns + s];
        setup.start = 0.0, setup.target = distance;
        StudyRun& run = result.runs[i];
        run.kind = config.kinds[k], run.op = int(op), run.target_index = int(tg), run.cable = c, run.shaper = s;
        run.distance = distance;
        run.metrics = run_virtual_trial(setup, filters[c * ns + s], traits, config.max_time_s).metrics;
      } catch (...) {
        std::lock_guard<std::mutex> lock(error_mutex);
        if (!error) error = std::current_exception();
        next.store(total);
      }
      const std::size_t d = done.fetch_add(1) + 1;
      if (report && progress) progress(d, total);
    }
  };
  unsigned threads = config.threads ? config.threads : std::max(1u, std::thread::hardware_concurrency());
  threads = static_cast<unsigned>(std::min<std::size_t>(threads, std::max<std::size_t>(total, 1)));
  std::vector<std::thread> pool;
  for (unsigned t = 1; t < threads; ++t) pool.emplace_back(work, false);
  work(true);
  for (auto& t : pool) t.join();
  if (error) std::rethrow_exception(error);
  summarize(result, nc, config.shapers);
  return result;
}

void summarize(StudyResult& result, std::size_t n_cables, const std::vector<ShaperCase>& shapers) {
  result.summaries.clear(), result.comparisons.clear();
  std::vector<OperatorKind> kinds;
  for (const StudyRun& r : result.runs)
    if (std::find(kinds.begin(), kinds.end(), r.kind) == kinds.end()) kinds.push_back(r.kind);
  const auto& names = metric_names();
  // Pairs: every case against the first; a dual-mode case against its acceleration shaper alone;
  // a paper-policy case against its balanced twin.
  std::vector<std::pair<std::size_t, std::size_t>> pairs;
  for (std::size_t i = 1; i < shapers.size(); ++i) pairs.emplace_back(i, 0);
  // A case whose decel is its accel (the web page's "ZV": zv / zv) shapes like the single-mode one.
  auto single = [](const ShaperCase& c) { return c.decel == "same" || c.decel == c.accel; };
  for (std::size_t i = 0; i < shapers.size(); ++i) {
    const ShaperCase& a = shapers[i];
    if (single(a) || a.decel == "none") continue;
    for (std::size_t j = 0; j < shapers.size(); ++j) {
      const ShaperCase& b = shapers[j];
      if (j != 0 && b.accel == a.accel && single(b) && a.policy == ChangePolicy::kBalanced) pairs.emplace_back(i, j);
      if (a.policy == ChangePolicy::kPaper && b.policy == ChangePolicy::kBalanced && b.accel == a.accel &&
          b.decel == a.decel)
        pairs.emplace_back(i, j);
    }
  }
  for (OperatorKind kind : kinds)
    for (std::size_t c = 0; c < n_cables; ++c) {
      // runs of this kind and cable, by shaper, keyed by (op, target)
      std::vector<std::map<std::pair<int, int>, const TrialMetrics*>> by(shapers.size());
      for (const StudyRun& r : result.runs)
        if (r.kind == kind && r.cable == c && r.shaper < shapers.size()) by[r.shaper][{r.op, r.target_index}] = &r.metrics;
      for (std::size_t s = 0; s < shapers.size(); ++s) {
        if (by[s].empty()) continue;
        StudySummary sum;
        sum.kind = kind, sum.cable = c, sum.shaper = s;
        std::size_t placed = 0;
        for (const auto& [key, m] : by[s]) placed += m->time_to_place_s.has_value();
        sum.placed_fraction = double(placed) / double(by[s].size());
        for (const std::string& name : names) {
          std::vector<double> v;
          for (const auto& [key, m] : by[s]) v.push_back(metric_value(*m, name));
          sum.metrics[name] = median_interval(std::move(v));
        }
        result.summaries.push_back(std::move(sum));
      }
      for (const auto& [a, b] : pairs)
        for (const std::string& name : names) {
          std::vector<double> va, vb;
          for (const auto& [key, m] : by[a])
            if (auto it = by[b].find(key); it != by[b].end())
              va.push_back(metric_value(*m, name)), vb.push_back(metric_value(*it->second, name));
          if (va.empty()) continue;
          StudyComparison cmp;
          cmp.kind = kind, cmp.cable = c, cmp.a = a, cmp.b = b, cmp.metric = name;
          cmp.test = wilcoxon_signed_rank(va, vb);
          result.comparisons.push_back(std::move(cmp));
        }
    }
}

}  // namespace inshape::study
