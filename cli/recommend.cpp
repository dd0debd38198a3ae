// `inshape recommend (--input FILE ... | --frequency HZ | --cable-length M[:M2])`: the shortest
// shaper that keeps V <= vtol over the band the mode may be in (recommend.hpp), and a table of
// every candidate.
#include <cmath>

#include <fmt/format.h>

#include "common.hpp"
#include "identify_options.hpp"
#include "inshape/analysis.hpp"
#include "inshape/error.hpp"
#include "inshape/recommend.hpp"
#include "inshape/spec.hpp"
#include "parse.hpp"
#include "subcommands.hpp"

namespace inshape::cli {

namespace {

std::pair<double, double> parse_pair(const std::string& text, const char* option) {
  const std::size_t colon = text.find(':');
  if (colon == std::string::npos) {
    const double v = parse_number(text, option);
    return {v, v};
  }
  return {parse_number(std::string_view(text).substr(0, colon), option),
          parse_number(std::string_view(text).substr(colon + 1), option)};
}

std::vector<std::string> split_candidates(const std::string& text) {
  std::vector<std::string> out;
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = text.find(',', start);
    const std::string item = text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    if (item.empty()) throw std::invalid_argument(fmt::format("--candidates: empty element in '{}'", text));
    out.push_back(item);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return out;
}

}  // namespace

void add_recommend(CLI::App& app, Emit emit) {
  auto* cmd = app.add_subcommand("recommend", "the shortest shaper that keeps V <= vtol over the mode's band");
  struct Args {
    IdentifyArgs id;
    std::optional<double> frequency, uncertainty, max_overtravel;
    std::optional<std::string> cable_length, damping_range;
    double damping = 0.0, gravity = kStandardGravity, vtol = 0.05;
    std::string candidates, plot;
    bool json = false;
  };
  auto args = std::make_shared<Args>();
  args->id.add_to(*cmd, false);
  cmd->add_option("--frequency", args->frequency, "nominal mode frequency [Hz] (instead of --input)")->check(positive());
  cmd->add_option("--cable-length", args->cable_length, "pendulum cable length M, or a hoisting range M1:M2 [m]");
  cmd->add_option("--gravity", args->gravity, "gravity for --cable-length [m/s^2]")->capture_default_str()->check(positive());
  cmd->add_option("--damping", args->damping, "nominal damping (with --frequency / --cable-length)")
      ->capture_default_str()
      ->check(number_in(0, 1, false, true));
  cmd->add_option("--damping-range", args->damping_range, "damping range LO:HI the shaper must cover");
  cmd->add_option("--uncertainty", args->uncertainty,
                  "relative frequency uncertainty: band f(1 +- U) (default 0.1; with --input the CI, widened to U if given)")
      ->check(number_in(0, 1, false, true));
  cmd->add_option("--max-overtravel", args->max_overtravel, "bound on xbar+ (seed eq 2); 0 asks for a Zero Overtravel shaper")
      ->check(number_in(0, INFINITY, false, true));
  cmd->add_option("--vtol", args->vtol, "largest residual vibration allowed over the band")
      ->capture_default_str()
      ->check(number_in(0, 1, true, true));
  cmd->add_option("--candidates", args->candidates, "comma-separated shaper specs (default zv,mzv,zvd,zvdd,ei,ei2,ei3,zv-zo,si,si-zo)");
  cmd->add_option("--plot", args->plot, "write a PNG: each candidate's sensitivity curve over the band");
  cmd->add_flag("--json", args->json, "print one JSON object");
  cmd->callback([args, emit] {
    const int sources = !args->id.inputs.empty() + args->frequency.has_value() + args->cable_length.has_value();
    if (sources != 1) throw std::invalid_argument("recommend: give exactly one of --input FILE..., --frequency HZ, --cable-length M");
    RecommendOptions o;
    std::optional<Identification> id;
    std::string source;
    if (!args->id.inputs.empty()) {
      id = args->id.run();
      o = recommend_options_from(*id, args->uncertainty.value_or(0.0));
      source = fmt::format("identified {} {:.6g} Hz (95 % CI [{:.6g}, {:.6g}])", id->method, o.frequency_hz,
                           id->modes.front().frequency_ci_lo, id->modes.front().frequency_ci_hi);
    } else {
      const double u = args->uncertainty.value_or(0.1);
      if (!(u >= 0 && u < 1)) throw std::invalid_argument(fmt::format("--uncertainty: must be a number in [0, 1), got {}", u));
      if (args->frequency) {
        o.frequency_hz = *args->frequency;
        o.band_lo_hz = o.frequency_hz * (1 - u);
        o.band_hi_hz = o.frequency_hz * (1 + u);
        source = fmt::format("{:.6g} Hz +- {:g} %", o.frequency_hz, 100 * u);
      } else {
        const auto [l1, l2] = parse_pair(*args->cable_length, "--cable-length");
        if (!(l1 > 0 && l2 > 0))
          throw std::invalid_argument(fmt::format("--cable-length: '{}' must be a length M > 0 or a range M1:M2 of lengths > 0 [m]",
                                                  *args->cable_length));
        const Mode short_cable = Mode::from_cable_length(std::min(l1, l2), 0.0, args->gravity);
        const Mode long_cable = Mode::from_cable_length(std::max(l1, l2), 0.0, args->gravity);
        o.band_lo_hz = long_cable.frequency_hz() * (l1 == l2 ? 1 - u : 1.0);
        o.band_hi_hz = short_cable.frequency_hz() * (l1 == l2 ? 1 + u : 1.0);
        o.frequency_hz = Mode::from_cable_length((l1 + l2) / 2, 0.0, args->gravity).frequency_hz();
        source = l1 == l2 ? fmt::format("pendulum L = {:g} m: {:.6g} Hz +- {:g} %", l1, o.frequency_hz, 100 * u)
                          : fmt::format("pendulum L = {:g} .. {:g} m", std::min(l1, l2), std::max(l1, l2));
      }
      o.damping = o.damping_lo = o.damping_hi = args->damping;
    }
    if (args->damping_range) {
      const auto [zlo, zhi] = parse_pair(*args->damping_range, "--damping-range");
      if (!(zlo >= 0 && zlo <= zhi && zhi < 1))
        throw std::invalid_argument(fmt::format("--damping-range: '{}' must be LO:HI with 0 <= LO <= HI < 1", *args->damping_range));
      o.damping_lo = zlo;
      o.damping_hi = zhi;
      o.damping = std::clamp(o.damping, zlo, zhi);
    }
    o.vtol = args->vtol;
    if (args->max_overtravel) o.max_overtravel = *args->max_overtravel;
    if (!args->candidates.empty()) o.candidates = split_candidates(args->candidates);
    for (const std::string& c : o.candidates)  // the names, before any design runs
      if (c.front() != '@' && !shaper_registry().find(c.substr(0, c.find(':'))))
        throw std::invalid_argument(fmt::format("--candidates: '{}' is not a known shaper; known shapers: {}", c.substr(0, c.find(':')),
                                                shaper_registry().names()));
    const Recommendation rec = recommend(o);

    if (!args->plot.empty()) {
      PlotPanel p;
      p.title = fmt::format("Residual vibration over the band (damping {:.3g}), V <= {:g} %", o.damping, 100 * o.vtol);
      p.x_label = "frequency [Hz]";
      p.y_label = "residual vibration V [%]";
      p.band_lo = o.band_lo_hz;
      p.band_hi = o.band_hi_hz;
      p.hline = 100 * o.vtol;
      p.y_max = 500 * o.vtol;  // the interesting part: V up to 5x the tolerance
      const double span = o.band_hi_hz - o.band_lo_hz;
      const double lo = std::max(o.band_lo_hz - span, 0.5 * o.band_lo_hz), hi = o.band_hi_hz + span;
      const double palette[][3] = {{0.12, 0.47, 0.71}, {1.0, 0.5, 0.05}, {0.17, 0.63, 0.17}, {0.84, 0.15, 0.16},
                                   {0.58, 0.4, 0.74},  {0.55, 0.34, 0.29}, {0.89, 0.47, 0.76}, {0.5, 0.5, 0.5},
                                   {0.74, 0.74, 0.13}, {0.09, 0.75, 0.81}};
      int colour = 0;
      for (const CandidateResult& c : rec.candidates) {
        if (!c.shaper) continue;
        const SensitivityCurve curve = frequency_sensitivity(*c.shaper, lo, hi, 400, o.damping);
        std::vector<double> v;
        for (double x : curve.vibration) v.push_back(100 * x);
        const double* rgb = palette[colour++ % 10];
        p.series.push_back({curve.parameter, v, c.spec, rgb[0], rgb[1], rgb[2],
                            &c == &rec.candidates[static_cast<std::size_t>(std::max(rec.best, 0))] && rec.best >= 0 ? 3.0 : 1.3});
      }
      std::vector<PlotPanel> panels{p};
      if (id) {
        std::vector<PlotPanel> more = identification_panels(*id, args->id.signal);
        panels.insert(panels.begin(), more.begin(), more.begin() + 1);
      }
      write_png(args->plot, panels);
    }
    if (rec.best < 0) {
      const CandidateResult* robust = nullptr;
      for (const CandidateResult& c : rec.candidates)
        if (c.shaper && c.meets_overtravel && (!robust || c.worst_vibration < robust->worst_vibration)) robust = &c;
      throw DesignError(robust ? fmt::format("no candidate keeps V <= {:g} % over [{:.6g}, {:.6g}] Hz{}; the most robust, "
                                             "{}, leaves {:.2f} %: raise --vtol or add candidates (e.g. si-zo:insensitivity=I)",
                                             100 * o.vtol, o.band_lo_hz, o.band_hi_hz,
                                             std::isnan(o.max_overtravel) ? "" : " within the overtravel bound", robust->spec,
                                             100 * robust->worst_vibration)
                               : "no candidate could be designed (see --candidates)");
    }
    if (args->json) {
      nlohmann::json cands = nlohmann::json::array();
      for (const CandidateResult& c : rec.candidates) {
        nlohmann::json j{{"candidate", c.candidate}, {"spec", c.spec}, {"ok", c.meets_vtol && c.meets_overtravel}};
        if (c.shaper) {
          j.update({{"duration_s", c.duration_s}, {"worst_vibration", c.worst_vibration}, {"worst_at_hz", c.worst_at_hz},
                    {"worst_at_damping", c.worst_at_damping}, {"normalized_overtravel", c.normalized_overtravel},
                    {"design_frequency_hz", c.design_frequency_hz}, {"design_damping", c.design_damping},
                    {"amplitudes", c.shaper->amplitudes()}, {"times", c.shaper->times()}});
        } else {
          j["error"] = c.error;
        }
        cands.push_back(j);
      }
      nlohmann::json j{{"recommended", rec.candidates[static_cast<std::size_t>(rec.best)].spec},
                       {"line", rec.line},
                       {"band_hz", {o.band_lo_hz, o.band_hi_hz}},
                       {"frequency_hz", o.frequency_hz},
                       {"damping", o.damping},
                       {"damping_range", {o.damping_lo, o.damping_hi}},
                       {"vtol", o.vtol},
                       {"candidates", cands}};
      if (!std::isnan(o.max_overtravel)) j["max_overtravel"] = o.max_overtravel;
      if (id) j["identification"] = identification_json(*id);
      emit({j.dump(2) + "\n"});
      return;
    }
    std::string out = fmt::format("Band [{:.6g}, {:.6g}] Hz from {}; damping [{:.3g}, {:.3g}]; V <= {:g} %{}\n", o.band_lo_hz,
                                  o.band_hi_hz, source, o.damping_lo, o.damping_hi, 100 * o.vtol,
                                  std::isnan(o.max_overtravel) ? "" : fmt::format(", xbar+ <= {:g}", o.max_overtravel));
    out += fmt::format("  {:<52} {:>12} {:>9} {:>10} {:>11}  {}\n", "candidate", "duration [s]", "worst V", "at [Hz]",
                       "overtravel", "ok");
    for (const CandidateResult& c : rec.candidates) {
      if (!c.shaper) {
        out += fmt::format("  {:<52} failed: {}\n", c.spec, c.error);
        continue;
      }
      const double xbar = std::abs(c.normalized_overtravel) < 1e-6 ? 0.0 : c.normalized_overtravel;
      out += fmt::format("  {:<52} {:>12.4g} {:>8.2f}% {:>10.5g} {:>11.4g}  {}\n", c.spec, c.duration_s, 100 * c.worst_vibration,
                         c.worst_at_hz, xbar,
                         c.meets_vtol && c.meets_overtravel ? "yes" : (c.meets_vtol ? "overtravel" : "no"));
    }
    out += rec.line + "\n";
    if (id)
      for (const std::string& w : id->warnings) out += "  warning: " + w + "\n";
    if (!args->plot.empty()) out += "  plot: " + args->plot + "\n";
    emit({out});
  });
}

}  // namespace inshape::cli
