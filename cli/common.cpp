#include "common.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>

#include <filesystem>

#include <fmt/format.h>

#include "parse.hpp"
#include "inshape/digital_shaper.hpp"
#include "inshape/shaper_file.hpp"

namespace inshape::cli {

static std::string range_words(double lo, double hi, bool lo_open, bool hi_open) {
  if (std::isinf(hi) && std::isinf(lo)) return "a finite number";
  if (std::isinf(hi)) return fmt::format("a finite number {} {:g}", lo_open ? ">" : ">=", lo);
  if (std::isinf(lo)) return fmt::format("a finite number {} {:g}", hi_open ? "<" : "<=", hi);
  return fmt::format("a number in {}{:g}, {:g}{}", lo_open ? "(" : "[", lo, hi, hi_open ? ")" : "]");
}

// A CLI11 check that parses the text as a number and accepts it when `ok`; otherwise the message
// "must be <words>, got <text>" (CLI11 prefixes the option's name).
template <typename Ok>
static CLI::Validator number_check(std::string words, Ok ok) {
  return CLI::Validator(
      [=](std::string& text) -> std::string {
        double v = 0.0;
        try {
          v = parse_number(text, "value");
        } catch (const std::invalid_argument&) {
          return fmt::format("must be {}, got '{}'", words, text);
        }
        return ok(v) ? std::string() : fmt::format("must be {}, got {}", words, text);
      },
      words);
}

CLI::Validator number_in(double lo, double hi, bool lo_open, bool hi_open) {
  return number_check(range_words(lo, hi, lo_open, hi_open),
                      [=](double v) { return (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi); });
}

CLI::Validator integer_in(long long lo, long long hi) {
  return number_check(fmt::format("an integer in [{}, {}]", lo, hi), [=](double v) {
    return v == std::floor(v) && v >= static_cast<double>(lo) && v <= static_cast<double>(hi);
  });
}

void check_filter_shapers(const FilterConfig& config) {
  const auto check = [&](const Shaper& s, const char* option) {
    for_option(option, [&] {
      try {
        return DigitalShaper::from(s, config.sample_period, config.mode);
      } catch (const std::invalid_argument& e) {
        const std::string what = e.what();
        if (what.find("taps") == std::string::npos) throw;
        throw std::invalid_argument(what + " (the real-time filter's limit; an impulse between samples takes two "
                                           "taps, so at most about 32 impulses: e.g. zvdn with a lower n)");
      }
    });
  };
  check(config.accel_shaper, "--accel-shaper");
  if (config.decel_shaper) check(*config.decel_shaper, "--decel-shaper");
}

void ModeOptions::add_to(CLI::App& app) {
  // positive() first keeps its message for 0, negatives and NaN; then the range Mode accepts.
  auto* f = app.add_option("--frequency", frequency_hz, frequency_help)
                ->check(positive())
                ->check(number_in(kMinFrequencyHz, kMaxFrequencyHz));
  auto* p = app.add_option("--period", period_s, "undamped period [s]")
                ->check(positive())
                ->check(number_in(1.0 / kMaxFrequencyHz, 1.0 / kMinFrequencyHz));
  auto* l = app.add_option("--cable-length", cable_length_m, "pendulum cable length [m]: f = sqrt(g/L)/(2 pi)")
                ->check(positive());
  f->excludes(p)->excludes(l);
  p->excludes(l);
  app.add_option("--damping", damping, "damping ratio, 0 <= zeta < 1")->capture_default_str()->check(number_in(0, 1, false, true));
  app.add_option("--gravity", gravity, "gravity for --cable-length [m/s^2]")->capture_default_str()->needs(l)->check(positive());
}

Mode ModeOptions::mode() const {
  if (cable_length_m) return for_option("--cable-length", [&] { return Mode::from_cable_length(*cable_length_m, damping, gravity); });
  if (period_s) return Mode::from_period(*period_s, damping);
  return Mode(frequency_hz.value_or(1.0), damping);
}

void warn_if_recorded_mode_differs(const std::string& spec, const Mode& mode, const std::string& command) {
  if (spec.empty() || spec[0] != '@') return;
  // Only a regular file is opened a second time: a FIFO was consumed by the shaper's own read.
  std::error_code ec;
  if (!std::filesystem::is_regular_file(spec.substr(1), ec)) return;
  const std::optional<RecordedMode> file = recorded_mode(spec.substr(1));
  if (!file || !file->times_in_seconds) return;
  if (std::abs(file->mode.frequency_hz() / mode.frequency_hz() - 1.0) <= 1e-3) return;
  std::cerr << fmt::format("inshape {}: warning: {} was designed for {:.6g} Hz (its frequency_hz), used here at {:.6g} Hz; "
                           "its times are in seconds and do not retune: design it for this mode, or give the mode "
                           "the file records\n", command, spec, file->mode.frequency_hz(), mode.frequency_hz());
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

// "I(5 %)  width  [lo, hi] Hz", or, when V at the mode itself is above the tolerance, that there is
// no such band (the width is 0 and its edges would be meaningless).
static std::string insensitivity_line(const Insensitivity& i, double v_at_design) {
  const std::string label = fmt::format("I({:g} %)", 100 * i.vtol);
  if (!(i.width > 0) && v_at_design > i.vtol)
    return fmt::format("  {:<23}none: V at the mode ({:.4g} %) is above {:g} %\n", label, 100 * v_at_design, 100 * i.vtol);
  return fmt::format("  {:<23}{:.6f}  [{:.6g}, {:.6g}] Hz{}\n", label, i.width, i.lower_hz, i.upper_hz, capped(i));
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
  out += insensitivity_line(r.insensitivity_5pct, r.residual_vibration_at_design);
  if (r.insensitivity.vtol != 0.05) out += insensitivity_line(r.insensitivity, r.residual_vibration_at_design);
  out += fmt::format("  partial sums           max {:.6g}, min {:.6g}\n", no_negative_zero(r.max_partial_sum, 12),
                     no_negative_zero(r.min_partial_sum, 12));
  return out;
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

void Progress::show(const std::string& text, bool final) {
  if (!active_) return;
  const double now = std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
  if (!final && now - last_ < 0.1) return;
  last_ = now;
  std::fprintf(stderr, "\r\033[K%s: %s", label_.c_str(), text.c_str());  // \033[K: a shorter line leaves no tail
  std::fflush(stderr);
  shown_ = true;
}

void Progress::operator()(std::size_t done, std::size_t total) {
  if (active_) show(fmt::format("{}/{}", done, total), done >= total);
}

void Progress::fraction(double f) {
  if (active_) show(fmt::format("{:.0f} %", 100 * std::clamp(f, 0.0, 1.0)), f >= 1.0);
}

}  // namespace inshape::cli
