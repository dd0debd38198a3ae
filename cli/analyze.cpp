// `inshape analyze --amplitudes ... --times ...`: the report for any shaper typed in.
#include <fmt/format.h>

#include "common.hpp"
#include "parse.hpp"
#include "subcommands.hpp"

namespace inshape::cli {

void add_analyze(CLI::App& app, std::function<void(Output)> emit) {
  auto* cmd = app.add_subcommand("analyze", "report on a shaper given by its impulses");
  struct Args {
    std::string amplitudes, times, curve;
    ModeOptions mode;
    double vtol = 0.05;
    bool json = false;
  };
  auto args = std::make_shared<Args>();
  cmd->add_option("--amplitudes", args->amplitudes, "impulse amplitudes A1,A2,...")->required();
  cmd->add_option("--times", args->times, "impulse times T1,T2,... [s], T1 = 0, non-decreasing")->required();
  args->mode.add_to(*cmd);
  cmd->add_option("--vtol", args->vtol, "vibration tolerance for I(Vtol), 0 < V < 1")->capture_default_str();
  cmd->add_option("--curve", args->curve, "also the sensitivity curve over LO:HI:N frequencies [Hz]");
  cmd->add_flag("--json", args->json, "print one JSON object");
  cmd->callback([args, emit] {
    const std::vector<double> a = parse_list(args->amplitudes, "--amplitudes");
    const std::vector<double> t = parse_list(args->times, "--times");
    const Shaper shaper(a, t);
    const Mode mode = args->mode.mode();
    const ShaperReport r = report(shaper, mode, args->vtol);
    std::optional<SensitivityCurve> curve;
    if (!args->curve.empty()) {
      const Range range = parse_range(args->curve, "--curve");
      curve = frequency_sensitivity(shaper, range.lo, range.hi, range.points, mode.damping());
    }
    if (args->json) {
      nlohmann::json j = report_json(r);
      j["family"] = "custom";
      if (curve) j["curve"] = {{"frequency_hz", curve->parameter}, {"vibration", curve->vibration}};
      emit({j.dump(2) + "\n"});
      return;
    }
    std::string out = report_text(r, "custom shaper");
    if (curve) {
      out += fmt::format("  {:>14}  {:>12}\n", "frequency [Hz]", "V");
      for (std::size_t i = 0; i < curve->parameter.size(); ++i)
        out += fmt::format("  {:>14.6g}  {:>12.6e}\n", curve->parameter[i], curve->vibration[i]);
    }
    emit({out});
  });
}

}  // namespace inshape::cli
