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
    std::string candidates, plot, target = "auto";
    double max_smoothing = 0.0, scv = 5.0;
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
                  "relative frequency spread: band f(1 +- U) (default 0.1; with --input the CI widened to +-U, default 0.05)")
      ->check(number_in(0, 1, false, true));
  cmd->add_option("--max-overtravel", args->max_overtravel, "bound on xbar+ (seed eq 2); 0 asks for a Zero Overtravel shaper")
      ->check(number_in(0, INFINITY, false, true));
  cmd->add_option("--vtol", args->vtol, "largest residual vibration allowed over the band")
      ->capture_default_str()
      ->check(number_in(0, 1, true, true));
  cmd->add_option("--candidates", args->candidates, "comma-separated shaper specs (default zv,mzv,zvd,zvdd,ei,ei2,ei3,zv-zo,si,si-zo)");
  cmd->add_option("--plot", args->plot, "write a PNG: each candidate's sensitivity curve over the band");
  cmd->add_option("--target", args->target,
                  "printer (Klipper's shapers scored over the measured PSD; default for Klipper files), crane (the band; default "
                  "otherwise, e.g. --cable-length), or auto")
      ->check(CLI::IsMember({"auto", "printer", "crane"}))
      ->capture_default_str();
  cmd->add_option("--max-smoothing", args->max_smoothing, "printer: bound on Klipper's smoothing (as its --max_smoothing)")
      ->check(number_in(0, INFINITY, false, true));
  cmd->add_option("--scv", args->scv, "printer: square corner velocity [mm/s] for the smoothing")
      ->capture_default_str()
      ->check(number_in(0, INFINITY, true, true));
  cmd->add_flag("--json", args->json, "print one JSON object");
  cmd->callback([args, emit] {
    const int sources = !args->id.inputs.empty() + args->frequency.has_value() + args->cable_length.has_value();
    if (sources != 1) throw std::invalid_argument("recommend: give exactly one of --input FILE..., --frequency HZ, --cable-length M");
    if (args->target == "printer" && args->id.inputs.empty())
      throw std::invalid_argument("--target printer: needs --input (a Klipper file: raw, resonances_* or calibration_data_*)");
    RecommendOptions o;
    std::optional<Identification> id;
    std::string source;
    if (!args->id.inputs.empty()) {
      // Printers: Klipper files (processed PSD or raw accelerometer records), scored over the PSD.
      const std::vector<KlipperPsd> psds = args->id.read_psd_files();
      std::vector<Trace> traces;
      if (psds.empty()) traces = args->id.read();
      const bool klipper = !psds.empty() || traces.front().klipper;
      if (!psds.empty() && args->target == "crane")
        throw std::invalid_argument("--target crane: Klipper's processed PSD files are a printer's; give the crane's time series");
      if (args->target == "printer" || (args->target == "auto" && klipper && !args->max_overtravel)) {
        PrinterRecommendArgs pa;
        pa.max_smoothing = args->max_smoothing;
        pa.scv = args->scv;
        pa.plot = args->plot;
        pa.json = args->json;
        if (!args->candidates.empty()) pa.candidates = split_candidates(args->candidates);
        pa.axis_name = klipper_axis_from_name(args->id.inputs.front());
        if (pa.axis_name.empty() && (args->id.axis == "x" || args->id.axis == "y")) pa.axis_name = args->id.axis;
        KlipperPsd psd;
        std::string what;
        if (!psds.empty()) {
          psd = psds.front();
          for (std::size_t i = 1; i < psds.size(); ++i) {  // several files: averaged (Klipper's join)
            if (psds[i].frequency_hz != psd.frequency_hz)
              throw std::invalid_argument(fmt::format("--input: '{}' has other frequency bins than '{}'", psds[i].source, psd.source));
            for (std::size_t b = 0; b < psd.psd_xyz.size(); ++b) {
              const double n = static_cast<double>(i);
              psd.psd_x[b] = (psd.psd_x[b] * n + psds[i].psd_x[b]) / (n + 1);
              psd.psd_y[b] = (psd.psd_y[b] * n + psds[i].psd_y[b]) / (n + 1);
              psd.psd_z[b] = (psd.psd_z[b] * n + psds[i].psd_z[b]) / (n + 1);
              psd.psd_xyz[b] = (psd.psd_xyz[b] * n + psds[i].psd_xyz[b]) / (n + 1);
            }
          }
          // The axes asked for: psd_xyz for all (Klipper's psd_sum), else that axis' column.
          if (args->id.axis != "all")
            psd.psd_xyz = args->id.axis == "x" ? psd.psd_x : args->id.axis == "y" ? psd.psd_y : psd.psd_z;
          what = fmt::format("Klipper {} file '{}'{} ({}{})", psd.format == "resonances" ? "resonances (TEST_RESONANCES)" : "calibration_data (SHAPER_CALIBRATE)",
                             psd.source, psds.size() > 1 ? fmt::format(" and {} more, averaged", psds.size() - 1) : "",
                             args->id.axis == "all" ? "psd_xyz" : "psd_" + args->id.axis,
                             psd.normalized ? ", already normalized" : "");
          if (!psd.shaper_names.empty()) {
            what += "; its own shapers:";
            for (std::size_t i = 0; i < psd.shaper_names.size(); ++i)
              what += fmt::format(" {}({:.1f})", psd.shaper_names[i], psd.shaper_frequencies_hz[i]);
          }
        } else {
          psd = klipper_psd(traces);
          try {
            id = args->id.run(traces);
          } catch (const std::exception& e) {
            id.reset();  // the PSD scoring does not need the modes; say why they are missing
            what += fmt::format(" (no modes identified: {})", e.what());
          }
          std::string axes;
          for (const std::string& n : traces.front().names) axes += (axes.empty() ? "" : "+") + n;
          what = fmt::format("Klipper raw accelerometer file '{}'{}{} (Klipper's PSD of {}){}", traces.front().source,
                             traces.size() > 1 ? fmt::format(" and {} more", traces.size() - 1) : "",
                             id && id->excitation != Excitation::kUnknown ? fmt::format(", a {}", excitation_name(id->excitation)) : "",
                             axes, what);
        }
        nlohmann::json j;
        std::string text = printer_recommendation(psd, what, id, pa, args->json ? &j : nullptr);
        std::vector<std::string> unused;
        if (args->uncertainty) unused.push_back("--uncertainty");
        if (args->damping_range) unused.push_back("--damping-range");
        if (args->vtol != 0.05) unused.push_back("--vtol");
        if (!unused.empty()) {
          std::string names;
          for (const std::string& u : unused) names += (names.empty() ? "" : ", ") + u;
          const std::string note = fmt::format("{} apply to the band recommendation (--target crane), not to a printer's PSD scoring: ignored", names);
          if (args->json) j["warnings"].push_back(note);
          else text += "  note: " + note + "\n";
        }
        emit({args->json ? j.dump(2) + "\n" : text});
        return;
      }
      id = args->id.run(traces);
      o = recommend_options_from(*id, args->uncertainty.value_or(kDefaultSpread));
      source = fmt::format("identified {} {:.6g} Hz{} (95 % CI [{:.6g}, {:.6g}]) +- {:g} % spread{}", id->method, o.frequency_hz,
                           o.mode_axis.empty() ? "" : " on " + o.mode_axis, o.mode_ci_lo_hz, o.mode_ci_hi_hz, 100 * o.spread,
                           args->uncertainty ? "" : " (the default: what a real machine's mode moves by; --uncertainty to change)");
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
    for (std::string& c : o.candidates) {  // Klipper's names as aliases
      if (c == "2hump_ei" || c.rfind("2hump_ei:", 0) == 0) c = "ei2" + c.substr(8);
      if (c == "3hump_ei" || c.rfind("3hump_ei:", 0) == 0) c = "ei3" + c.substr(8);
    }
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
        std::vector<PlotPanel> more = identification_panels(*id, args->id.signal_for(*id));
        // The panel of the axis the band was built on (the strongest mode's), above its V(f).
        std::size_t at = 0;
        for (std::size_t i = 0; i < id->curves.size() && i < more.size(); ++i)
          if (id->curves[i].axis == o.mode_axis) at = i;
        if (!more.empty()) panels.insert(panels.begin(), more[at]);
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
      nlohmann::json j{{"target", args->cable_length || args->max_overtravel || args->target == "crane" ? "crane" : "band"},
                       {"recommended", rec.candidates[static_cast<std::size_t>(rec.best)].spec},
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
    const bool crane = args->cable_length || args->max_overtravel || args->target == "crane";
    std::string out = crane ? fmt::format("recommend: crane{}{}: every candidate (ZO shapers included) over the band\n",
                                          args->cable_length ? fmt::format(", cable length {} m", *args->cable_length) : "",
                                          args->max_overtravel ? fmt::format(", --max-overtravel {:g}", *args->max_overtravel) : "")
                            : std::string();
    out += fmt::format("Band [{:.6g}, {:.6g}] Hz from {}; damping [{:.3g}, {:.3g}]; V <= {:g} %{}\n", o.band_lo_hz,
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
      for (const std::string& w : id->warnings) out += "  warning: " + cli_text(w) + "\n";
    if (!args->plot.empty()) out += "  plot: " + args->plot + "\n";
    emit({out});
  });
}

}  // namespace inshape::cli
