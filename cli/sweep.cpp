// `inshape sweep`: the paper's Fig. 7 / Fig. 9 tables over ramp time and shaper.
#include <chrono>

#include <fmt/format.h>

#include "common.hpp"
#include "crane_options.hpp"
#include "inshape/spec.hpp"
#include "parse.hpp"
#include "subcommands.hpp"

namespace inshape::cli {

nlohmann::json metrics_json(const Metrics& m);  // simulate.cpp

void add_sweep(CLI::App& app, Emit emit) {
  auto* cmd = app.add_subcommand("sweep", "overtravel and overshoot against ramp time for several shapers (Figs. 7, 9)");
  struct Args {
    CraneOptions crane;
    std::string ramps = "0:3:31", shapers = "unshaped,estop,zv,ei,zv-zo";
    bool json = false;
  };
  auto args = std::make_shared<Args>();
  args->crane.add_to(*cmd);
  cmd->add_option("--ramp-times", args->ramps, "LO:HI:N ramp times [s]")->capture_default_str();
  cmd->add_option("--shapers", args->shapers, "comma-separated cases: unshaped, estop or shaper specs (ZO shapers on the deceleration, ZV accelerating)")->capture_default_str();
  cmd->add_flag("--json", args->json, "print one JSON object");
  cmd->callback([args, emit] {
    const Range r = parse_range(args->ramps, "--ramp-times");
    if (r.lo < 0) throw std::invalid_argument(fmt::format("--ramp-times: ramp times must be >= 0, got {}", r.lo));
    std::vector<double> ramps;
    for (int i = 0; i < r.points; ++i) ramps.push_back(r.lo + (r.hi - r.lo) * i / (r.points - 1));
    Scenario base = args->crane.scenario();
    const Mode mode = args->crane.design_mode();
    std::vector<SweepCase> cases;
    if (!(r.hi <= base.stop_time))
      throw std::invalid_argument(fmt::format("--ramp-times: the longest ramp ({} s) must be at most --stop-at ({} s)", r.hi,
                                              base.stop_time));
    for_option("--shapers", [&] {
      for (const std::string& spec : split_shaper_list(args->shapers)) cases.push_back(sweep_case(spec, mode));
      return 0;
    });
    const auto t0 = std::chrono::steady_clock::now();
    std::vector<SweepRow> rows;
    {
      Progress progress("sweep: runs", args->json);
      rows = sweep(base, ramps, cases, [&](std::size_t done, std::size_t total) { progress(done, total); });
    }
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (args->json) {
      nlohmann::json j = {{"rows", nlohmann::json::array()}, {"elapsed_s", elapsed}};
      for (const SweepRow& row : rows) {
        nlohmann::json item = metrics_json(row.metrics);
        item["ramp_time"] = row.ramp_time;
        item["shaper"] = row.shaper;
        j["rows"].push_back(item);
      }
      emit({j.dump(2) + "\n"});
      return;
    }
    std::string out = "ramp_time,shaper,trolley_overtravel_final,trolley_overtravel_max,payload_overshoot_max,"
                      "payload_offset_final,residual_amplitude,max_swing_angle\n";
    for (const SweepRow& row : rows) {
      const Metrics& m = row.metrics;
      out += fmt::format("{:.6g},{},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g}\n", row.ramp_time, row.shaper,
                         m.trolley_overtravel_final, m.trolley_overtravel_max, m.payload_overshoot_max,
                         m.payload_offset_final, m.residual_amplitude, m.max_swing_angle);
    }
    emit({out});
  });
}

}  // namespace inshape::cli
