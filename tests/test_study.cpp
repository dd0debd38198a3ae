// The placement study (issue 23): metric definitions on hand-made traces, closed forms on the
// simulated crane, the statistics against hand-computed and scipy values, determinism, and the
// `inshape study` command (--json schema, --human round trip, bad input).
#include <cmath>
#include <fstream>
#include <limits>
#include <numbers>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_run.hpp"
#include "inshape/study.hpp"

namespace {
using namespace inshape;
using namespace inshape::study;
using inshape_test::contains;
using inshape_test::run_cli;

// A hand-made trace, Ts = 0.5 s, start 0, target 1, samples k = 0..8 (u[k] = 0 from k = 6): two
// moves (corrections 1), placed at k = 5.
struct Hand {
  std::vector<double> u = {1, 1, 0, 0, -1, 0};
  std::vector<double> x = {0, 0.5, 1.1, 1.2, 1.1, 1.0, 1.0, 1.0, 1.0};
  std::vector<double> p = {0, 0.3, 1.0, 1.3, 1.15, 1.02, 0.99, 1.0, 1.0};
};

TEST(StudyMetrics, HandMadeTraceHasKnownAnswers) {
  Hand h;
  const TrialMetrics m = metrics_from_samples(h.u, h.x, h.p, 0.5, 0.0, 1.0, 0.05, 0.05);
  ASSERT_TRUE(m.time_to_place_s.has_value());
  EXPECT_DOUBLE_EQ(*m.time_to_place_s, 2.5);  // k = 5: x, p, sway all in from there on
  EXPECT_NEAR(m.overshoot_trolley_m, 0.2, 1e-12);
  EXPECT_NEAR(m.overshoot_payload_m, 0.3, 1e-12);
  EXPECT_EQ(m.corrections, 1);
  EXPECT_NEAR(m.residual_sway_m, 0.02, 1e-12);  // k >= 9 - 4: |1.02 - 1.0| (k = 4's 0.05 is older)
  EXPECT_NEAR(m.distance_driven_m, 1.4, 1e-12);
  EXPECT_NEAR(m.final_error_m, 0.0, 1e-12);
}

TEST(StudyMetrics, PlacementWaitsForTheLastCommand) {
  Hand h;
  h.x[4] = 1.03, h.p[4] = 1.04;  // in the band at k = 4, but u[4] = -1 is applied from t_4
  const TrialMetrics m = metrics_from_samples(h.u, h.x, h.p, 0.5, 0.0, 1.0, 0.05, 0.05);
  EXPECT_DOUBLE_EQ(*m.time_to_place_s, 2.5);
  h.u[4] = 0;  // now a single move, and k = 4 counts
  const TrialMetrics m2 = metrics_from_samples(h.u, h.x, h.p, 0.5, 0.0, 1.0, 0.05, 0.05);
  EXPECT_DOUBLE_EQ(*m2.time_to_place_s, 2.0);
  EXPECT_EQ(m2.corrections, 0);
}

TEST(StudyMetrics, NeverPlacedAndMirrored) {
  Hand h;
  h.p.back() = 1.2;  // the payload ends out of the band
  EXPECT_FALSE(metrics_from_samples(h.u, h.x, h.p, 0.5, 0.0, 1.0, 0.05, 0.05).time_to_place_s.has_value());
  Hand g;
  for (auto* v : {&g.u, &g.x, &g.p})
    for (double& e : *v) e = -e;
  const TrialMetrics m = metrics_from_samples(g.u, g.x, g.p, 0.5, 0.0, -1.0, 0.05, 0.05);  // s = -1
  EXPECT_NEAR(m.overshoot_trolley_m, 0.2, 1e-12);
  EXPECT_NEAR(m.overshoot_payload_m, 0.3, 1e-12);
  EXPECT_DOUBLE_EQ(*m.time_to_place_s, 2.5);
  EXPECT_NEAR(m.final_error_m, 0.0, 1e-12);
}

TEST(StudyMetrics, RejectsTooFewSamples) {
  Hand h;
  h.x.resize(5), h.p.resize(5);  // fewer samples than commands
  EXPECT_THROW(metrics_from_samples(h.u, h.x, h.p, 0.5, 0.0, 1.0, 0.05, 0.05), std::invalid_argument);
}

TrialSetup setup_for(const std::string& label) {
  TrialSetup s;
  s.crane.cable_length = 5.0;
  s.crane.max_velocity = 0.35;
  s.shaper = shaper_case_from_text(label);
  s.start = 0.0, s.target = 2.0;
  return s;
}

// Closed forms on the simulated crane: unshaped, the trolley integrates the command; with ZV/ZV-ZO
// a release stops where the trolley was (zero overtravel), so it ends short of the command's
// integral by the acceleration's lag V M1(ZV) = V T/4 = V (pi/2) sqrt(L/g) (seed Section IV-A).
TEST(StudyTrial, ClosedFormsOfAReleasedMove) {
  const double v = 0.3;
  const std::size_t n = 8000;  // 8 s at full speed
  std::vector<double> u(n, v);
  const TrialMetrics un = trial_metrics(setup_for("unshaped"), u);
  EXPECT_NEAR(un.distance_driven_m, v * (8.0 - 0.001), 1e-9);  // from sample 0, after the first step
  EXPECT_EQ(un.corrections, 0);
  const TrialMetrics zo = trial_metrics(setup_for("ZV/ZV-ZO"), u);
  const double lag = v * std::numbers::pi / 2 * std::sqrt(5.0 / kStandardGravity);  // ZV: 1/2 at T/2
  EXPECT_NEAR(zo.final_error_m + 2.0, v * 8.0 - lag, 2e-3);
  EXPECT_LT(zo.residual_sway_m, 5e-3);
  // ZV on both changes: the release carries the trolley the lag further, to the integral.
  const TrialMetrics zv = trial_metrics(setup_for("ZV"), u);
  EXPECT_NEAR(zv.final_error_m + 2.0, v * 8.0, 2e-3);
}

TEST(StudyTrial, ResimulatingARecordedRunGivesItsMetrics) {
  for (OperatorKind kind : {OperatorKind::kRelease, OperatorKind::kCreep, OperatorKind::kCorrector, OperatorKind::kCrossover})
    for (const std::string label : {"unshaped", "ZV/ZV-ZO", "EI/SI-ZO paper"}) {
      TrialSetup s = setup_for(label);
      const FilterConfig c = trial_filter_config(s);
      const VirtualTrial t = run_virtual_trial(s, c, random_operator(kind, 7, 3, 0.35));
      const TrialMetrics m = trial_metrics(s, t.command);
      SCOPED_TRACE(std::string(operator_kind_name(kind)) + " " + label);
      EXPECT_EQ(m.time_to_place_s, t.metrics.time_to_place_s);
      EXPECT_EQ(m.overshoot_payload_m, t.metrics.overshoot_payload_m);
      EXPECT_EQ(m.distance_driven_m, t.metrics.distance_driven_m);
      EXPECT_EQ(m.corrections, t.metrics.corrections);
      EXPECT_EQ(m.final_error_m, t.metrics.final_error_m);
    }
}

TEST(StudyOperators, ReleaseStopsAfterTheReactionTime) {
  // A noiseless releasing operator watching the trolley of an unshaped crane: it sees the target
  // reached reaction_time late, so the trolley overshoots by speed x reaction time (to one sample).
  OperatorTraits op;
  op.kind = OperatorKind::kRelease, op.noise_m = 0, op.watches_payload = false, op.reaction_time_s = 0.3;
  op.speed_mps = 0.3;
  TrialSetup s = setup_for("unshaped");
  const VirtualTrial t = run_virtual_trial(s, trial_filter_config(s), op);
  EXPECT_NEAR(t.metrics.overshoot_trolley_m, 0.3 * 0.3, 0.3 * 0.002 + 1e-9);
  EXPECT_EQ(t.metrics.corrections, 0);
}

TEST(StudyOperators, DrawsAreInTheirRangesAndReproducible) {
  for (std::uint64_t i = 0; i < 200; ++i) {
    const OperatorTraits a = random_operator(OperatorKind::kCreep, 5, i, 0.35);
    const OperatorTraits b = random_operator(OperatorKind::kCreep, 5, i, 0.35);
    EXPECT_EQ(a.reaction_time_s, b.reaction_time_s);
    EXPECT_EQ(a.noise_seed, b.noise_seed);
    EXPECT_GE(a.reaction_time_s, 0.15);
    EXPECT_LT(a.reaction_time_s, 0.4);
    EXPECT_GE(a.speed_mps, 0.6 * 0.35);
    EXPECT_LE(a.speed_mps, 0.35);
    EXPECT_LT(a.noise_m, 0.02);
  }
  EXPECT_NE(random_operator(OperatorKind::kCreep, 5, 1, 0.35).reaction_time_s,
            random_operator(OperatorKind::kCreep, 6, 1, 0.35).reaction_time_s);
}

TEST(StudyStats, WilcoxonExactHandComputed) {
  // d = 1, 2, 3, -4, 5: W+ = 11, W- = 4; 7 of the 32 sign patterns have W+ <= 4, p = 2 x 7/32.
  const std::vector<double> a = {1, 2, 3, -4, 5}, zero(5, 0.0);
  const WilcoxonResult r = wilcoxon_signed_rank(a, zero);
  EXPECT_EQ(r.n, 5u);
  EXPECT_DOUBLE_EQ(r.w_plus, 11);
  EXPECT_DOUBLE_EQ(r.w_minus, 4);
  EXPECT_DOUBLE_EQ(r.statistic, 4);
  EXPECT_TRUE(r.exact);
  EXPECT_DOUBLE_EQ(r.p_value, 0.4375);
  EXPECT_NEAR(r.rank_biserial, 7.0 / 15.0, 1e-15);
  const std::vector<double> pos = {1, 2, 3, 4, 5, 6}, z6(6, 0.0);
  const WilcoxonResult all = wilcoxon_signed_rank(pos, z6);
  EXPECT_DOUBLE_EQ(all.p_value, 2.0 / 64.0);
  EXPECT_DOUBLE_EQ(all.rank_biserial, 1.0);
}

TEST(StudyStats, WilcoxonNormalApproximationMatchesScipy) {
  // Values from scipy.stats.wilcoxon 1.10.1 (zero_method "wilcox", no continuity correction).
  const std::vector<double> d = {1, 1, 2, -2, 3, 3, 3, -4, 5, 6, 0, 7, -7};
  const WilcoxonResult r = wilcoxon_signed_rank(d, std::vector<double>(d.size(), 0.0));
  EXPECT_EQ(r.n, 12u);
  EXPECT_FALSE(r.exact);
  EXPECT_DOUBLE_EQ(r.statistic, 23.0);
  EXPECT_NEAR(r.p_value, 0.20819790206915545, 1e-12);
  const std::vector<double> e = {2.3, -2.3, 0.7, -0.3, -0.2, 0.1, -1.7, 0.1, -0.6, 3.6, 0.5, -0.1, 0.0, -0.4, -0.8,
                                 -0.1, 0.8, 0.1, 1.3, 0.1, 0.3, 1.8, 0.8, -0.2, 0.1, 0.8, 2.2, 0.0, 0.1, 1.3,
                                 -0.6, 0.0, 1.2, 0.9, 0.4, 1.0, -2.5, 1.3, -0.7, -1.4, 0.6, 1.0, -0.1, -0.8, 0.3,
                                 0.2, 1.7, 1.0, 0.5, 1.4, 0.1, -0.6, 0.9, 0.9, 0.1, -0.5, 0.5, -2.2, 1.0, 0.8};
  const WilcoxonResult s = wilcoxon_signed_rank(e, std::vector<double>(e.size(), 0.0));
  EXPECT_DOUBLE_EQ(s.statistic, 530.0);
  EXPECT_NEAR(s.p_value, 0.01834338557904841, 1e-12);
}

TEST(StudyStats, InfiniteDifferencesRankHighest) {
  const double inf = std::numeric_limits<double>::infinity();
  const std::vector<double> a = {inf, 2, inf, 5, 1, 7}, b = {1, 1, inf, 1, 2, 1};
  const WilcoxonResult r = wilcoxon_signed_rank(a, b);
  EXPECT_EQ(r.n, 5u);  // inf - inf is a tie
  EXPECT_DOUBLE_EQ(r.w_minus, 1.5);  // |1 - 2| ties with |2 - 1|: rank 1.5
}

TEST(StudyStats, MedianIntervalFromOrderStatistics) {
  std::vector<double> v;
  for (int i = 10; i >= 1; --i) v.push_back(i);
  // n = 10: P(B <= 1) = 11/1024 <= 0.025 < P(B <= 2) = 56/1024, so l = 2: [x(2), x(9)].
  const MedianInterval m = median_interval(v);
  EXPECT_DOUBLE_EQ(m.median, 5.5);
  EXPECT_DOUBLE_EQ(m.lo, 2);
  EXPECT_DOUBLE_EQ(m.hi, 9);
  const MedianInterval small = median_interval({1, 2, 3, 4, 5});
  EXPECT_TRUE(std::isnan(small.lo));
  EXPECT_DOUBLE_EQ(small.median, 3);
}

StudyConfig small_config() {
  StudyConfig c;
  c.operators = 4;
  c.kinds = {OperatorKind::kRelease, OperatorKind::kCorrector};
  c.shapers = {shaper_case_from_text("unshaped"), shaper_case_from_text("ZV"), shaper_case_from_text("ZV/ZV-ZO")};
  c.min_distance = 1.0, c.max_distance = 2.0;
  return c;
}

TEST(Study, DeterministicForASeedWhateverTheThreads) {
  StudyConfig c = small_config();
  c.threads = 1;
  const StudyResult a = run_study(c);
  c.threads = 2;
  const StudyResult b = run_study(c);
  ASSERT_EQ(a.runs.size(), 2u * 4u * 3u);
  ASSERT_EQ(a.runs.size(), b.runs.size());
  for (std::size_t i = 0; i < a.runs.size(); ++i) {
    EXPECT_EQ(a.runs[i].metrics.overshoot_payload_m, b.runs[i].metrics.overshoot_payload_m);
    EXPECT_EQ(a.runs[i].metrics.time_to_place_s, b.runs[i].metrics.time_to_place_s);
    EXPECT_EQ(a.runs[i].distance, b.runs[i].distance);
  }
  // The same operator and target for every shaper (the pairing).
  EXPECT_EQ(a.runs[0].distance, a.runs[1].distance);
  EXPECT_EQ(a.summaries.size(), 2u * 3u);
  c.seed = 2;
  EXPECT_NE(run_study(c).runs[0].distance, a.runs[0].distance);
}

TEST(Study, RejectsBadConfigsNamingTheField) {
  StudyConfig c = small_config();
  c.operators = 0;
  try {
    run_study(c);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_TRUE(contains(e.what(), "operators"));
  }
  c = small_config();
  c.cable_lengths = {-1};
  EXPECT_THROW(run_study(c), std::invalid_argument);
  EXPECT_THROW(shaper_case_from_text("zv@fast"), std::invalid_argument);
  EXPECT_THROW(operator_kind_from_name("sleepy"), std::invalid_argument);
}

// ---- the command ----

TEST(StudyCli, JsonSchema) {
  const auto r = run_cli("study --operators 3 --models release,creep --shapers unshaped,zv,zv/zv-zo@paper --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err, "");  // no progress in a pipe
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["format"], "inshape-study");
  EXPECT_EQ(j["population"], "virtual");
  EXPECT_EQ(j["runs"], 3 * 2 * 3);
  ASSERT_EQ(j["summaries"].size(), 2u * 3u);
  const auto& s = j["summaries"][0];
  EXPECT_EQ(s["model"], "release");
  EXPECT_EQ(s["shaper"], "unshaped");
  EXPECT_EQ(s["n"], 3);
  for (const std::string& name : metric_names()) {
    ASSERT_TRUE(s["metrics"].contains(name)) << name;
    EXPECT_TRUE(s["metrics"][name].contains("median"));
    EXPECT_TRUE(s["metrics"][name]["lo"].is_null());  // n = 3 < 6: no 95 % interval
  }
  EXPECT_EQ(j["config"]["shapers"][2]["policy"], "paper");
  ASSERT_FALSE(j["comparisons"].empty());
  const auto& c = j["comparisons"][0];
  for (const char* key : {"a", "b", "metric", "n", "p_value", "rank_biserial", "median_difference"})
    EXPECT_TRUE(c.contains(key)) << key;
}

std::string temp(const std::string& name) { return testing::TempDir() + "inshape_study_" + name; }

// Experiment files written from library runs (as the page writes them), read back by --human.
std::vector<std::string> write_experiments(const std::string& prefix) {
  std::vector<std::string> paths;
  for (int person = 0; person < 3; ++person) {
    ExperimentFile f;
    f.person = "P" + std::to_string(person);
    f.created = "2026-12-24T20:00:00Z";
    f.setup.crane.cable_length = 5.0, f.setup.crane.max_velocity = 0.35;
    f.setup.sample_time = 0.001;
    int trial = 0;
    for (const std::string label : {"unshaped", "ZV", "ZV/ZV-ZO"})
      for (int rep = 0; rep < 2; ++rep) {
        ExperimentTrial t;
        t.trial = ++trial;
        t.practice = rep == 0 && label == std::string("unshaped");
        t.shaper = shaper_case_from_text(label);
        t.shaper.label = label;
        if (t.shaper.label == std::string("ZV")) t.shaper.decel = "zv";  // as the web page writes it: zv / zv
        t.start = 0.0, t.target = 1.5 + 0.5 * rep;
        TrialSetup s = f.setup;
        s.shaper = t.shaper, s.start = t.start, s.target = t.target;
        const VirtualTrial v = run_virtual_trial(
            s, trial_filter_config(s), random_operator(OperatorKind::kCorrector, 11, std::uint64_t(person * 10 + rep), 0.35));
        t.command = v.command;
        t.metrics = v.metrics;
        f.trials.push_back(t);
      }
    paths.push_back(temp(prefix + "_person" + std::to_string(person) + ".json"));
    std::ofstream(paths.back()) << experiment_json(f);
  }
  return paths;
}

TEST(StudyCli, HumanRoundTripRecomputesTheStoredMetrics) {
  const auto paths = write_experiments("roundtrip");
  const auto r = run_cli("study --json --human " + paths[0] + " " + paths[1] + " " + paths[2]);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err, "");  // no warning: recomputed = stored
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["population"], "human");
  EXPECT_EQ(j["people"].size(), 3u);
  EXPECT_EQ(j["trials"], 18);
  EXPECT_EQ(j["practice_trials"], 3);
  EXPECT_TRUE(j["mismatches"].empty());
  ASSERT_EQ(j["summaries"].size(), 3u);
  EXPECT_EQ(j["summaries"][0]["n"], 3);  // three people
  bool paired = false;
  for (const auto& c : j["comparisons"]) paired |= c["a"] == "ZV/ZV-ZO" && c["b"] == "ZV" && c["n"].get<int>() >= 0;
  EXPECT_TRUE(paired);
  const auto text = run_cli("study --human " + paths[0] + " " + paths[1] + " " + paths[2]);
  ASSERT_EQ(text.exit_code, 0) << text.err;
  EXPECT_TRUE(contains(text.out, "3 people")) << text.out;
  EXPECT_TRUE(contains(text.out, "Wilcoxon"));
}

TEST(StudyCli, HumanWarnsWhereThePageDiffers) {
  const auto paths = write_experiments("warns");
  auto j = nlohmann::json::parse(inshape_test::slurp(paths[1]));
  j["trials"][3]["metrics"]["overshoot_payload_m"] = j["trials"][3]["metrics"]["overshoot_payload_m"].get<double>() + 0.01;
  std::ofstream(paths[1]) << j.dump();
  const auto r = run_cli("study --human " + paths[1]);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(contains(r.err, paths[1] + ": trial 4: overshoot_payload_m: the page has")) << r.err;
  EXPECT_TRUE(contains(r.out, "1 metric(s) differ"));
}

TEST(StudyCli, BadInputNamesFileTrialAndField) {
  const auto paths = write_experiments("bad");
  auto j = nlohmann::json::parse(inshape_test::slurp(paths[0]));
  j["trials"][2].erase("target_m");
  const std::string bad = temp("bad.json");
  std::ofstream(bad) << j.dump();
  auto r = run_cli("study --human " + bad);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(contains(r.err, bad + ": trial 3: target_m: missing")) << r.err;
  EXPECT_EQ(r.out, "");
  j = nlohmann::json::parse(inshape_test::slurp(paths[0]));
  j["trials"][1]["command"][5] = "fast";
  std::ofstream(bad) << j.dump();
  r = run_cli("study --human " + bad);
  EXPECT_TRUE(contains(r.err, "trial 2: command[5]: must be a finite number")) << r.err;
  j = nlohmann::json::parse(inshape_test::slurp(paths[0]));
  j["version"] = 2;
  std::ofstream(bad) << j.dump();
  r = run_cli("study --human " + bad);
  EXPECT_TRUE(contains(r.err, "version: must be 1")) << r.err;
  j = nlohmann::json::parse(inshape_test::slurp(paths[0]));
  j["trials"][0]["shaper"]["decel"] = "zz-top";
  std::ofstream(bad) << j.dump();
  r = run_cli("study --human " + bad);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(contains(r.err, "trial 1: shaper:")) << r.err;
  r = run_cli("study --human " + temp("missing.json"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(contains(r.err, "--human: cannot read")) << r.err;
  r = run_cli("study --operators 2 --cable-lengths 5,0");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(contains(r.err, "--cable-lengths")) << r.err;
  r = run_cli("study --operators 2 --shapers zv,warp");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(contains(r.err, "--shapers")) << r.err;
  r = run_cli("study --operators 0");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(contains(r.err, "--operators")) << r.err;
  r = run_cli("study --operators 2 --models release,sleepy");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(contains(r.err, "--models: unknown operator model 'sleepy'")) << r.err;
}

}  // namespace
