#include "common.hpp"

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>

#include <fmt/format.h>

#include "inshape/shaper_file.hpp"

namespace inshape::cli {

void ModeOptions::add_to(CLI::App& app) {
  auto* f = app.add_option("--frequency", frequency_hz, "mode frequency [Hz] (default 1, times then read in periods)");
  auto* p = app.add_option("--period", period_s, "undamped period [s]");
  auto* l = app.add_option("--cable-length", cable_length_m, "pendulum cable length [m]: f = sqrt(g/L)/(2 pi)");
  f->excludes(p)->excludes(l);
  p->excludes(l);
  app.add_option("--damping", damping, "damping ratio, 0 <= zeta < 1")->capture_default_str();
  app.add_option("--gravity", gravity, "gravity for --cable-length [m/s^2]")->capture_default_str()->needs(l);
}

Mode ModeOptions::mode() const {
  if (cable_length_m) return Mode::from_cable_length(*cable_length_m, damping, gravity);
  if (period_s) return Mode::from_period(*period_s, damping);
  return Mode(frequency_hz.value_or(1.0), damping);
}

void warn_if_recorded_mode_differs(const std::string& spec, const Mode& mode, const std::string& command) {
  if (spec.empty() || spec[0] != '@') return;
  const std::optional<RecordedMode> file = recorded_mode(spec.substr(1));
  if (!file || !file->times_in_seconds) return;
  if (std::abs(file->mode.frequency_hz() / mode.frequency_hz() - 1.0) <= 1e-3) return;
  std::cerr << fmt::format("inshape {}: warning: {} was designed for {:.6g} Hz (its frequency_hz), used here at {:.6g} Hz; "
                           "its times are in seconds and do not retune: design it for this mode, or give the mode "
                           "the file records\n", command, spec, file->mode.frequency_hz(), mode.frequency_hz());
}

static nlohmann::json insensitivity_json(const Insensitivity& i) {
  return {{"vtol", i.vtol}, {"width", i.width}, {"lower_hz", i.lower_hz}, {"upper_hz", i.upper_hz},
          {"upper_capped", i.upper_capped}};
}

nlohmann::json report_json(const ShaperReport& r) {
  return {{"frequency_hz", r.design.frequency_hz()},
          {"damping", r.design.damping()},
          {"period_s", r.design.period()},
          {"amplitudes", r.shaper.amplitudes()},
          {"times", r.shaper.times()},
          {"impulses", r.shaper.size()},
          {"duration", r.duration_s},
          {"duration_periods", r.duration_periods},
          {"sum", r.sum},
          {"normalized_overtravel", r.normalized_overtravel},
          {"residual_vibration_at_design", r.residual_vibration_at_design},
          {"max_partial_sum", r.max_partial_sum},
          {"min_partial_sum", r.min_partial_sum},
          {"insensitivity", insensitivity_json(r.insensitivity)},
          {"insensitivity_5pct", insensitivity_json(r.insensitivity_5pct)}};
}

// A figure printed to fixed decimals: what rounds to zero prints as 0 of that precision, never
// "-0.000000" (the overtravel of a ZO shaper is +-1e-17).
static double no_negative_zero(double x, double decimals) {
  return std::abs(x) < 0.5 * std::pow(10.0, -decimals) ? 0.0 : x;
}

// Impulse times to 10 decimals, unless that would hide them (a 1 MHz mode's shaper lasts 5e-7 s):
// then 10 significant digits.
static std::string time_text(double t) {
  if (t == 0.0 || (std::abs(t) >= 1e-3 && std::abs(t) < 1e7)) return fmt::format("{:>14.10f}", t);
  return fmt::format("{:>14.10g}", t);
}

// An insensitivity whose upper edge is the search limit (10x the mode) is a lower bound: said so.
static std::string capped(const Insensitivity& i) {
  return i.upper_capped ? "  (capped: V <= vtol up to the search limit, 10x the mode; I is at least this)" : "";
}

std::string report_text(const ShaperReport& r, const std::string& title) {
  std::string out = fmt::format("{}: mode {:.6g} Hz (period {:.6g} s), damping {:g}\n", title,
                                r.design.frequency_hz(), r.design.period(), r.design.damping());
  out += fmt::format("  {:>3}  {:>14}  {:>14}  {:>10}\n", "i", "amplitude", "time [s]", "t/tau");
  for (std::size_t i = 0; i < r.shaper.size(); ++i)
    out += fmt::format("  {:>3}  {:>14.10f}  {}  {:>10.6f}\n", i + 1, no_negative_zero(r.shaper[i].amplitude, 10),
                       time_text(r.shaper[i].time), r.shaper[i].time / r.design.period());
  out += fmt::format("  duration               {:.6g} s = {:.6f} periods\n", r.duration_s, r.duration_periods);
  out += fmt::format("  sum of amplitudes      {:.12g}\n", no_negative_zero(r.sum, 12));
  out += fmt::format("  overtravel xbar+       {:.6f} (seed eq 2)\n", no_negative_zero(r.normalized_overtravel, 6));
  out += fmt::format("  V at design            {:.3e} ({:.4f} %)\n", r.residual_vibration_at_design,
                     100 * r.residual_vibration_at_design);
  out += fmt::format("  I(5 %)                 {:.6f}  [{:.6g}, {:.6g}] Hz{}\n", r.insensitivity_5pct.width,
                     r.insensitivity_5pct.lower_hz, r.insensitivity_5pct.upper_hz, capped(r.insensitivity_5pct));
  if (r.insensitivity.vtol != 0.05)
    out += fmt::format("  I({:g} %)               {:.6f}  [{:.6g}, {:.6g}] Hz{}\n", 100 * r.insensitivity.vtol,
                       r.insensitivity.width, r.insensitivity.lower_hz, r.insensitivity.upper_hz, capped(r.insensitivity));
  out += fmt::format("  partial sums           max {:.6g}, min {:.6g}\n", no_negative_zero(r.max_partial_sum, 12),
                     no_negative_zero(r.min_partial_sum, 12));
  return out;
}

nlohmann::json curve_json(const SensitivityCurve& curve) {
  return {{"frequency_hz", curve.parameter}, {"vibration", curve.vibration}};
}

std::string curve_text(const SensitivityCurve& curve) {
  std::string out = fmt::format("  {:>14}  {:>12}\n", "frequency [Hz]", "V");
  for (std::size_t i = 0; i < curve.parameter.size(); ++i)
    out += fmt::format("  {:>14.6g}  {:>12.6e}\n", curve.parameter[i], curve.vibration[i]);
  return out;
}

Progress::Progress(std::string label, bool json)
    : label_(std::move(label)), active_(!json && isatty(STDOUT_FILENO) && isatty(STDERR_FILENO)) {}

Progress::~Progress() {
  if (shown_) std::fputs("\r\033[K", stderr);  // erase the line: the results follow on stdout
}

void Progress::operator()(std::size_t done, std::size_t total) {
  if (!active_) return;
  const double now = std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
  if (done < total && now - last_ < 0.1) return;
  last_ = now;
  std::fprintf(stderr, "\r%s: %zu/%zu", label_.c_str(), done, total);
  std::fflush(stderr);
  shown_ = true;
}

}  // namespace inshape::cli
