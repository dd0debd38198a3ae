// `inshape identify --input FILE ...`: modes (frequency, damping, 95 % CIs) from recorded data, and
// the pendulum estimate from a cable length.
#include <algorithm>
#include <fstream>
#include <iostream>
#include <sstream>
#include <cmath>

#include <fmt/format.h>

#include "common.hpp"
#include "identify_options.hpp"
#include "parse.hpp"
#include "subcommands.hpp"

namespace inshape::cli {

bool on_axis(const std::string& name, const std::string& axis) {
  if (axis == "all") return true;
  return name == axis || (name.size() > axis.size() && name.compare(name.size() - axis.size(), axis.size(), axis) == 0 &&
                          (name[name.size() - axis.size() - 1] == '_' || name.size() == axis.size() + 1));
}

const std::string& stdin_text() {
  static const std::string text = [] {
    std::string out;
    char buf[65536];
    while (std::cin.read(buf, sizeof buf) || std::cin.gcount() > 0) {
      out.append(buf, static_cast<std::size_t>(std::cin.gcount()));
      if (out.size() > (std::size_t{1} << 30)) throw std::invalid_argument("--input -: standard input is larger than 1 GiB");
    }
    return out;
  }();
  return text;
}

namespace {

std::string header_of(const std::string& path) {
  if (path == "-") {
    std::istringstream in(stdin_text());
    return first_header_line(in);
  }
  std::ifstream in(path);
  if (!in) return {};
  return first_header_line(in);
}

}  // namespace

void IdentifyArgs::add_to(CLI::App& app, bool inputs_required) {
  auto* in = app.add_option("--input", inputs, "CSV file(s) with a header; first column time (t, time or Klipper's #time); '-': stdin");
  if (inputs_required) in->required();
  app.add_option("--signal", signal, "what the columns are: angle, position or acceleration (labels only; auto: acceleration for Klipper files, else angle)")
      ->check(CLI::IsMember({"auto", "angle", "position", "acceleration"}))->capture_default_str();
  app.add_option("--axis", axis, "columns to use: x, y, z (matches 'x', 'accel_x', ...) or all")
      ->check(CLI::IsMember({"x", "y", "z", "all"}))->capture_default_str();
  app.add_option("--modes", modes, "modes per axis, 1..8")->capture_default_str()->check(integer_in(1, 8));
  app.add_option("--band", band, "search band LO:HI [Hz]");
  app.add_option("--method", method, "auto, free-decay or spectrum")
      ->capture_default_str()
      ->check(CLI::IsMember({"auto", "free-decay", "spectrum"}));
  app.add_option("--start", start_time, "free decay: fit from this time [s] (default: the largest deviation)")
      ->check(number_in(-INFINITY, INFINITY));
  app.add_option("--segment", segment, "spectrum: Welch segment length [samples] (default: Klipper files about 1 Hz bins, others 16 bins for the strongest component)")
      ->check(integer_in(0, 100000000));
  app.add_option("--input-exponent", input_exponent,
                 "spectrum: the excitation PSD grows as f^E (default 2 for Klipper files, else 0)")
      ->check(number_in(-INFINITY, INFINITY));
  app.add_flag("--skip-bad-rows", skip_bad_rows, "drop rows that are not numbers or whose time does not increase");
}

Identification IdentifyArgs::run() const { return run(read()); }

Identification IdentifyArgs::run(const std::vector<Trace>& traces) const { return identify(traces, options()); }

IdentifyOptions IdentifyArgs::options() const {
  IdentifyOptions o;
  o.method = parse_identify_method(method);
  o.modes = modes;
  if (!band.empty()) {
    const std::size_t colon = band.find(':');
    if (colon == std::string::npos || band.find(':', colon + 1) != std::string::npos)
      throw std::invalid_argument(fmt::format("--band: '{}' is not LO:HI", band));
    o.band_lo_hz = parse_number(std::string_view(band).substr(0, colon), "--band LO");
    o.band_hi_hz = parse_number(std::string_view(band).substr(colon + 1), "--band HI");
    if (!(o.band_lo_hz >= 0 && o.band_hi_hz > o.band_lo_hz))
      throw std::invalid_argument(fmt::format("--band: {} Hz must have 0 <= LO < HI", band));
  }
  if (start_time) o.start_time = *start_time;
  o.segment = segment;
  if (input_exponent) o.input_exponent = *input_exponent;
  return o;
}

std::vector<KlipperPsd> IdentifyArgs::read_psd_files() const {
  std::vector<KlipperPsd> out;
  std::size_t psd = 0;
  for (const std::string& path : inputs) psd += is_klipper_psd_header(header_of(path));
  if (psd == 0) return out;
  if (psd != inputs.size())
    throw std::invalid_argument("--input: Klipper's processed PSD files (freq,psd_x,...) cannot be mixed with time series; "
                                "give the PSD files alone, or the raw files alone");
  for (const std::string& path : inputs)
    out.push_back(for_option("--input", [&] {
      if (path == "-") {
        std::istringstream in(stdin_text());
        return read_klipper_psd(in, "stdin");
      }
      return read_klipper_psd_file(path);
    }));
  return out;
}

std::string IdentifyArgs::signal_for(const Identification& id) const {
  if (signal != "auto") return signal;
  return id.klipper ? "acceleration" : "angle";
}

std::vector<Trace> IdentifyArgs::read() const {
  (void)options();  // the options' errors (--band) before the files are read, as before
  TraceReadOptions ro;
  ro.skip_bad_rows = skip_bad_rows;
  std::vector<Trace> traces;
  if (std::count(inputs.begin(), inputs.end(), "-") > 1)
    throw std::invalid_argument("--input: '-' (stdin) given twice: standard input can be read once");
  for (const std::string& path : inputs) {
    // '-' is standard input, as for analyze --input and shape --input (finding E21).
    Trace t = for_option("--input", [&] {
      try {
        if (path == "-") {
          std::istringstream in(stdin_text());
          return read_trace_csv(in, "stdin", ro);
        }
        return read_trace_file(path, ro);
      } catch (const BadTraceRowError& e) {
        throw std::invalid_argument(std::string(e.what()) + " (--skip-bad-rows drops such rows)");
      } catch (const std::invalid_argument& e) {
        // The library names the format; the CLI adds its command for it.
        bool psd = false;
        try {
          psd = path != "-" && is_klipper_psd_header(header_of(path));
        } catch (const std::exception&) {  // a file without line ends: the reader's own error stands
        }
        if (psd) throw std::invalid_argument(fmt::format("{} (`inshape recommend --input {}` does)", e.what(), path));
        throw;
      }
    });
    Trace kept = t;
    kept.names.clear();
    kept.columns.clear();
    for (std::size_t c = 0; c < t.names.size(); ++c)
      if (on_axis(t.names[c], axis)) kept.names.push_back(t.names[c]), kept.columns.push_back(t.columns[c]);
    if (kept.names.empty()) {
      std::string names;
      for (const std::string& n : t.names) names += (names.empty() ? "" : ", ") + n;
      throw std::invalid_argument(fmt::format("--axis {}: '{}' has no such column (it has {})", axis, path, names));
    }
    traces.push_back(std::move(kept));
  }
  return traces;
}

nlohmann::json identification_json(const Identification& id) {
  nlohmann::json modes = nlohmann::json::array();
  for (const IdentifiedMode& m : id.modes)
    modes.push_back({{"frequency_hz", m.frequency_hz},
                     {"damping", m.damping},
                     {"frequency_hz_ci", {m.frequency_ci_lo, m.frequency_ci_hi}},
                     {"damping_ci", {m.damping_ci_lo, m.damping_ci_hi}},
                     {"amplitude", m.amplitude},
                     {"axis", m.axis}});
  return {{"modes", modes}, {"method", id.method}, {"samples", id.samples}, {"rows", id.rows}, {"sample_rate_hz", id.sample_rate_hz},
          {"warnings", cli_texts(id.warnings)}, {"details", cli_text(id.details)}, {"excitation", excitation_name(id.excitation)}, {"klipper", id.klipper}};
}

std::string identification_text(const Identification& id) {
  // Rows as the file has them; the fitted samples only when they differ (several axes, or a free
  // decay fitted from its start): "645 samples" for a file of 400 rows read as a row count misleads.
  std::string out = fmt::format("identify: {}, {} rows at {:.6g} Hz", id.method, id.rows, id.sample_rate_hz);
  if (id.klipper && id.excitation != Excitation::kUnknown) out += fmt::format(", record read as a {}", excitation_name(id.excitation));
  if (id.samples != id.rows)
    out += fmt::format(" ({} samples fitted{})", id.samples,
                       id.curves.size() > 1 ? fmt::format(", summed over {} axes", id.curves.size()) : "");
  out += "\n";
  out += fmt::format("  {:<10} {:>14}  {:<22} {:>9}  {:<20} {:>11}\n", "axis", "frequency [Hz]", "95 % CI", "damping",
                     "95 % CI", id.method == "spectrum" ? "peak PSD" : "amplitude");
  for (const IdentifiedMode& m : id.modes) {
    const std::string fci = fmt::format("[{:.6g}, {:.6g}]", m.frequency_ci_lo, m.frequency_ci_hi);
    const std::string zci = fmt::format("[{:.3g}, {:.3g}]", m.damping_ci_lo, m.damping_ci_hi);
    out += fmt::format("  {:<10} {:>14.6g}  {:<22} {:>9.4g}  {:<20} {:>11.4g}\n", m.axis, m.frequency_hz, fci, m.damping,
                       zci, m.amplitude);
  }
  out += "  method: " + cli_text(id.details) + "\n";
  for (const std::string& w : id.warnings) out += "  warning: " + cli_text(w) + "\n";
  return out;
}

std::vector<PlotPanel> identification_panels(const Identification& id, const std::string& signal) {
  std::vector<PlotPanel> panels;
  for (const Identification::Curve& c : id.curves) {
    PlotPanel p;
    if (id.method == "free-decay") {
      p.title = fmt::format("{}: free decay and the fitted damped sinusoids", c.axis);
      p.x_label = "time [s]";
      p.y_label = signal;
      p.series.push_back({c.x, c.data, "data", 0.55, 0.55, 0.55, 1.0});
      std::string label = "fit";
      for (const IdentifiedMode& m : id.modes)
        if (m.axis == c.axis) label += fmt::format(" {:.4g} Hz z={:.3g}", m.frequency_hz, m.damping);
      p.series.push_back({c.x, c.model, label, 0.85, 0.1, 0.1, 1.5});
    } else {
      p.title = fmt::format("{}: Welch PSD, peaks marked", c.axis);
      p.x_label = "frequency [Hz]";
      p.y_label = signal == "acceleration" ? "PSD [(mm/s^2)^2/Hz] (log10)" : fmt::format("PSD [{}^2/Hz] (log10)", signal == "angle" ? "rad" : "unit");
      p.log_y = true;
      std::vector<double> f, d;
      for (std::size_t i = 1; i < c.x.size(); ++i) f.push_back(c.x[i]), d.push_back(c.data[i]);
      p.series.push_back({f, d, "PSD", 0.1, 0.3, 0.8, 1.5});
      for (const IdentifiedMode& m : id.modes)
        if (m.axis == c.axis) p.markers.push_back(m.frequency_hz);
    }
    panels.push_back(std::move(p));
  }
  return panels;
}

void add_identify(CLI::App& app, Emit emit) {
  auto* cmd = app.add_subcommand("identify", "modes (frequency, damping, 95 % CIs) from recorded data");
  struct Args {
    IdentifyArgs id;
    std::optional<double> cable_length;
    double gravity = kStandardGravity;
    std::string plot;
    bool json = false;
  };
  auto args = std::make_shared<Args>();
  args->id.add_to(*cmd, false);
  cmd->add_option("--cable-length", args->cable_length, "pendulum estimate f = sqrt(g/L)/(2 pi) [m], shown beside the data")
      ->check(positive());
  cmd->add_option("--gravity", args->gravity, "gravity for --cable-length [m/s^2]")->capture_default_str()->check(positive());
  cmd->add_option("--plot", args->plot, "write a PNG: the signal and fit, or the PSD with the peaks");
  cmd->add_flag("--json", args->json, "print one JSON object");
  cmd->callback([args, emit] {
    if (args->id.inputs.empty() && !args->cable_length)
      throw std::invalid_argument("identify: give --input FILE (one or more) or --cable-length M");
    std::optional<Mode> pendulum;
    if (args->cable_length) pendulum = Mode::from_cable_length(*args->cable_length, 0.0, args->gravity);
    std::optional<Identification> id;
    if (!args->id.inputs.empty()) id = args->id.run();
    if (!args->plot.empty()) {
      if (!id) throw std::invalid_argument("--plot: needs --input data");
      write_png(args->plot, identification_panels(*id, args->id.signal_for(*id)));
    }
    if (args->json) {
      nlohmann::json j = id ? identification_json(*id) : nlohmann::json{{"modes", nlohmann::json::array()}, {"method", "pendulum"}};
      j["signal"] = id ? args->id.signal_for(*id) : args->id.signal;
      if (pendulum)
        j["pendulum"] = {{"cable_length_m", *args->cable_length}, {"gravity", args->gravity},
                         {"frequency_hz", pendulum->frequency_hz()}, {"period_s", pendulum->period()}};
      emit({j.dump(2) + "\n"});
      return;
    }
    std::string out = id ? identification_text(*id) : std::string();
    if (pendulum) {
      out += fmt::format("  pendulum estimate (L = {:g} m): {:.6g} Hz, period {:.6g} s", *args->cable_length,
                         pendulum->frequency_hz(), pendulum->period());
      if (id && !id->modes.empty())
        out += fmt::format("; measured {:.6g} Hz ({:+.2f} %)", id->modes.front().frequency_hz,
                           100 * (id->modes.front().frequency_hz / pendulum->frequency_hz() - 1));
      out += "\n";
    }
    if (!args->plot.empty()) out += "  plot: " + args->plot + "\n";
    emit({out});
  });
}

}  // namespace inshape::cli
