// `inshape recommend` for a printer: Klipper's shapers scored over the measured PSD (recommend_psd,
// Klipper's shaper_calibrate.py metric), the [input_shaper] lines, and a Klipper-like graph.
#include <algorithm>
#include <cmath>
#include <regex>

#include <fmt/format.h>

#include "common.hpp"
#include "identify_options.hpp"
#include "inshape/recommend.hpp"
#include "plot.hpp"

namespace inshape::cli {

std::string klipper_axis_from_name(const std::string& path) {
  static const std::regex re(R"((resonances|calibration_data|raw_data)_([xy])(_|\.|$))", std::regex::icase);
  std::smatch m;
  const std::string base = path.substr(path.find_last_of('/') == std::string::npos ? 0 : path.find_last_of('/') + 1);
  if (std::regex_search(base, m, re)) return std::string(1, static_cast<char>(std::tolower(static_cast<unsigned char>(m[2].str()[0]))));
  return {};
}

namespace {

nlohmann::json candidate_json(const PsdCandidate& c) {
  return {{"shaper", c.shaper},       {"frequency_hz", c.frequency_hz}, {"damping_ratio", c.damping_ratio},
          {"vibration", c.vibration}, {"smoothing", c.smoothing},       {"max_accel", c.max_accel}};
}

// Klipper's advice is max_accel rounded to 100; floored here, so the advice never exceeds the bound.
double accel_advice(double a) { return std::floor(a / 100.0) * 100.0; }

void printer_plot(const std::string& path, const KlipperPsd& psd, const PsdRecommendation& rec, const std::string& what) {
  const double palette[][3] = {{0.12, 0.47, 0.71}, {1.0, 0.5, 0.05}, {0.17, 0.63, 0.17}, {0.84, 0.15, 0.16},
                               {0.58, 0.4, 0.74},  {0.55, 0.34, 0.29}, {0.89, 0.47, 0.76}, {0.5, 0.5, 0.5}};
  // Panel 1 (Klipper's graph): the PSD per axis and their sum, as scored (normalized to frequency),
  // and what remains after the recommended shaper.
  PlotPanel p;
  (void)what;
  p.title = fmt::format("PSD per axis, their sum, and after {} at {:.1f} Hz (dashed: Klipper's threshold, max / 20)", rec.chosen.shaper,
                        rec.chosen.frequency_hz);
  p.hline = *std::max_element(rec.psd.psd.begin(), rec.psd.psd.end()) / 20.0;
  p.x_label = "frequency [Hz]";
  p.y_label = "PSD / (f + 0.1) [(mm/s^2)^2/Hz^2]";
  const ScoredPsd sx = klipper_scored_psd(psd.frequency_hz, psd.psd_x, psd.normalized);
  const ScoredPsd sy = klipper_scored_psd(psd.frequency_hz, psd.psd_y, psd.normalized);
  const ScoredPsd sz = klipper_scored_psd(psd.frequency_hz, psd.psd_z, psd.normalized);
  p.series.push_back({sx.frequency_hz, sx.psd, "X", 0.84, 0.15, 0.16, 1.0});
  p.series.push_back({sy.frequency_hz, sy.psd, "Y", 0.17, 0.63, 0.17, 1.0});
  p.series.push_back({sz.frequency_hz, sz.psd, "Z", 0.12, 0.47, 0.71, 1.0});
  p.series.push_back({rec.psd.frequency_hz, rec.psd.psd, "scored (sum)", 0.45, 0.1, 0.6, 2.0});
  const std::vector<double> v = rec.response(rec.chosen);
  std::vector<double> after(v.size());
  for (std::size_t k = 0; k < v.size(); ++k) after[k] = v[k] * rec.psd.psd[k];
  p.series.push_back({rec.psd.frequency_hz, after,
                      fmt::format("after {} {:.1f} Hz: {:.1f} % left", rec.chosen.shaper, rec.chosen.frequency_hz, 100 * rec.chosen.vibration),
                      0.0, 0.0, 0.0, 2.5});
  p.markers.push_back(rec.chosen.frequency_hz);
  // Panel 2: every candidate's response (the worst over the test dampings), legend with vibration,
  // smoothing and max accel; Klipper's pick named.
  PlotPanel q;
  q.title = "Each shaper's v(f), worst of damping 0.075..0.15 (vibrations, smoothing, max_accel)";
  q.x_label = "frequency [Hz]";
  q.y_label = "residual vibration v(f)";
  q.y_max = 1.05;
  int colour = 0;
  for (const PsdCandidate& c : rec.best_per_shaper) {
    const double* rgb = palette[colour++ % 8];
    const bool chosen = c.shaper == rec.chosen.shaper && c.frequency_hz == rec.chosen.frequency_hz;
    q.series.push_back({rec.psd.frequency_hz, rec.response(c),
                        fmt::format("{}{} {:.1f}: {:.1f} %, {:.3f}, {:.0f}", chosen ? "* " : "", c.shaper, c.frequency_hz,
                                    100 * c.vibration, c.smoothing, accel_advice(c.max_accel)),
                        rgb[0], rgb[1], rgb[2], chosen ? 3.0 : 1.2});
  }
  const PsdCandidate& k = rec.klipper_pick;
  q.series.push_back({rec.psd.frequency_hz, rec.response(k),
                      fmt::format("Klipper: {} {:.1f}: {:.1f} %, {:.3f}", k.shaper, k.frequency_hz, 100 * k.vibration, k.smoothing),
                      0.3, 0.3, 0.3, 1.0});
  // Panel 3: the trade-off, the Pareto front (smoothing, vibration), Klipper's pick and the choice.
  PlotPanel r;
  r.title = "Pareto front (every shaper, frequency, damping_ratio) near Klipper's pick";
  r.x_label = "smoothing (Klipper's, at 5000 mm/s^2)";
  r.y_label = "remaining vibrations [%]";
  std::vector<double> xs, ys;
  for (const PsdCandidate& c : rec.front)  // around Klipper's pick: 0.6x .. 1.4x its smoothing
    if (c.smoothing >= 0.6 * k.smoothing && c.smoothing <= 1.4 * k.smoothing) xs.push_back(c.smoothing), ys.push_back(100 * c.vibration);
  r.series.push_back({xs, ys, "front", 0.12, 0.47, 0.71, 1.5});
  r.markers = {k.smoothing, rec.chosen.smoothing};
  r.hline = 100 * k.vibration;
  r.series.push_back({{k.smoothing, k.smoothing}, {0.0, 100 * k.vibration}, "Klipper's pick (dashed: its vibrations)", 0.3, 0.3, 0.3, 1.0});
  r.series.push_back({{rec.chosen.smoothing, rec.chosen.smoothing}, {0.0, 100 * rec.chosen.vibration}, "recommended", 0, 0, 0, 3.0});
  write_png(path, {p, q, r});
}

}  // namespace

std::string printer_recommendation(const KlipperPsd& psd, const std::string& what, const std::optional<Identification>& id,
                                   const PrinterRecommendArgs& args, nlohmann::json* json) {
  PsdRecommendOptions o;
  if (!args.candidates.empty()) o.shapers = o.klipper_shapers = args.candidates;
  o.max_smoothing = args.max_smoothing;
  o.scv = args.scv;
  // Design dampings searched: Klipper's default 0.1 and, from a raw record, the identified damping
  // of the strongest mode (then the lines carry damping_ratio_x).
  std::string damping_note;
  if (id && !id->modes.empty()) {
    const IdentifiedMode* m = &id->modes.front();
    for (const IdentifiedMode& x : id->modes)
      if (x.amplitude > m->amplitude) m = &x;
    const double z = std::round(m->damping * 1000) / 1000;
    if (z >= 0.01 && z <= 0.3 && std::abs(z - 0.1) > 1e-9) {
      o.design_dampings.push_back(z);
      damping_note = fmt::format(" and the identified {:.3g}", z);
    }
  }
  const ScoredPsd scored = klipper_scored_psd(psd.frequency_hz, psd.psd_xyz, psd.normalized);
  const PsdRecommendation rec = recommend_psd(scored, o);
  const std::string axis = args.axis_name.empty() ? "x" : args.axis_name;
  const PsdCandidate& c = rec.chosen;
  const PsdCandidate& k = rec.klipper_pick;
  std::string cfg = fmt::format("[input_shaper]\nshaper_type_{}: {}\nshaper_freq_{}: {:.1f}\n", axis, c.shaper, axis, c.frequency_hz);
  if (std::abs(c.damping_ratio - 0.1) > 1e-9) cfg += fmt::format("damping_ratio_{}: {:.3f}\n", axis, c.damping_ratio);
  std::string advice = fmt::format("[printer] max_accel <= {:.0f} mm/s^2 (smoothing 0.12 there; Klipper's TARGET_SMOOTHING)",
                                   accel_advice(c.max_accel));
  if (!args.plot.empty()) printer_plot(args.plot, psd, rec, what);
  if (json) {
    nlohmann::json shapers = nlohmann::json::array(), klipper = nlohmann::json::array(), front = nlohmann::json::array();
    for (const PsdCandidate& x : rec.best_per_shaper) shapers.push_back(candidate_json(x));
    for (const PsdCandidate& x : rec.klipper_per_shaper) klipper.push_back(candidate_json(x));
    for (const PsdCandidate& x : rec.front) front.push_back(candidate_json(x));
    *json = {{"target", "printer"},
             {"source", what},
             {"format", psd.format},
             {"axis", axis},
             {"axis_known", !args.axis_name.empty()},
             {"recommended", candidate_json(c)},
             {"klipper_pick", candidate_json(k)},
             {"dominates_klipper", rec.dominates_klipper},
             {"shapers", shapers},
             {"klipper_per_shaper", klipper},
             {"pareto_front", front},
             {"design_dampings", o.design_dampings},
             {"test_dampings", o.test_dampings},
             {"scv", o.scv},
             {"config", cfg},
             {"max_accel_advice", accel_advice(c.max_accel)},
             {"warnings", cli_texts(rec.warnings)}};
    if (args.max_smoothing > 0) (*json)["max_smoothing"] = args.max_smoothing;
    if (id) (*json)["identification"] = identification_json(*id);
    return {};
  }
  std::string out = fmt::format(
      "recommend: printer; {} ({:.4g}..{:.4g} Hz, {} bins); scored as Klipper's shaper_calibrate.py: remaining vibrations over the "
      "PSD (normalized to frequency), worst of damping 0.075/0.1/0.15; smoothing at 5000 mm/s^2, scv {:g}; shapers designed at "
      "damping_ratio 0.1{}\n",
      what, rec.psd.frequency_hz.front(), rec.psd.frequency_hz.back(), rec.psd.frequency_hz.size(), o.scv, damping_note);
  if (id) {
    for (const IdentifiedMode& m : id->modes)
      out += fmt::format("  identified {:<8} {:.5g} Hz (95 % CI [{:.5g}, {:.5g}]), damping {:.3g} [{:.3g}, {:.3g}], peak PSD {:.3g}\n", m.axis,
                         m.frequency_hz, m.frequency_ci_lo, m.frequency_ci_hi, m.damping, m.damping_ci_lo, m.damping_ci_hi, m.amplitude);
  }
  out += fmt::format("  {:<10} {:>9} {:>8} {:>11} {:>10} {:>10}   {}\n", "shaper", "freq [Hz]", "damping", "vibrations", "smoothing",
                     "max_accel", "Klipper's fit of this shaper");
  for (const PsdCandidate& x : rec.best_per_shaper) {
    std::string kfit;
    for (const PsdCandidate& y : rec.klipper_per_shaper)
      if (y.shaper == x.shaper)
        kfit = fmt::format("{:.1f} Hz, {:.2f} %, {:.3f}", y.frequency_hz, 100 * y.vibration, y.smoothing);
    out += fmt::format("  {:<10} {:>9.1f} {:>8.3g} {:>10.2f}% {:>10.3f} {:>10.0f}   {}\n", x.shaper, x.frequency_hz, x.damping_ratio,
                       100 * x.vibration, x.smoothing, accel_advice(x.max_accel), kfit);
  }
  out += fmt::format("Klipper's choice: {} at {:.1f} Hz: vibrations {:.2f} %, smoothing {:.3f}, max_accel <= {:.0f} mm/s^2\n", k.shaper,
                     k.frequency_hz, 100 * k.vibration, k.smoothing, accel_advice(k.max_accel));
  out += fmt::format("Recommended: {} at {:.1f} Hz{}: vibrations {:.2f} %, smoothing {:.3f}, max_accel <= {:.0f} mm/s^2{}\n", c.shaper,
                     c.frequency_hz, std::abs(c.damping_ratio - 0.1) > 1e-9 ? fmt::format(" (damping_ratio {:.3g})", c.damping_ratio) : "",
                     100 * c.vibration, c.smoothing, accel_advice(c.max_accel),
                     rec.dominates_klipper ? " (no worse than Klipper's choice in vibrations and in smoothing)" : "");
  out += "\nPaste into printer.cfg" +
         std::string(args.axis_name.empty() ? " (the file name does not say which axis: shown for x)" : "") + ":\n" + cfg +
         "# " + advice + "\n";
  for (const std::string& w : rec.warnings) out += "  warning: " + cli_text(w) + "\n";
  if (id)
    for (const std::string& w : id->warnings) out += "  warning: " + cli_text(w) + "\n";
  if (!args.plot.empty()) out += "  plot: " + args.plot + "\n";
  return out;
}

}  // namespace inshape::cli
