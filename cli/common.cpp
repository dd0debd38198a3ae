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
#include "inshape/shaper_file.hpp"
#include "inshape/spec.hpp"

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

// The one table (common.hpp option_for). The filter's fields first, in FilterConfig's order: every
// field of filter_config_keys() but `predict` (shape prints no predicted stop and an export's code
// always predicts) and `max_shaper_duration_s` (no retune in shape; an export sizes it from
// --cable-length-range / --frequency-range), tests/test_cli_errors.cpp checks that.
const std::vector<std::pair<std::string_view, std::string_view>>& option_table() {
  static const std::vector<std::pair<std::string_view, std::string_view>> table = {
      {"sample_period", "--sample-time"},
      {"mode", "--frequency"},
      {"accel_shaper", "--accel-shaper"},
      {"decel_shaper", "--decel-shaper"},
      {"estop", "--estop"},
      {"policy", "--policy"},
      {"jitter_window_s", "--jitter-window"},
      {"dip_return_fraction", "--dip-return-fraction"},
      {"guard", "--no-guard"},
      {"guard_reserve", "--guard-reserve"},
      {"max_command", "--max-command"},
      {"max_velocity", "--max-velocity"},
      {"max_acceleration", "--max-acceleration"},
      {"clamp", "--clamp"},
      // export (filter_export.hpp)
      {"name", "--name"},
      {"format", "--format"},
      {"st_test", "--st-test"},
      {"cable_length_range", "--cable-length-range"},
      {"frequency_range", "--frequency-range"},
      // identify and recommend (identify.hpp, recommend.hpp)
      {"vtol", "--vtol"},
      {"max_overtravel", "--max-overtravel"},
      {"candidates", "--candidates"},
      {"shapers", "--candidates"},
      {"max_smoothing", "--max-smoothing"},
      {"modes", "--modes"},
      {"band", "--band"},
      {"input_exponent", "--input-exponent"},
      {"segment", "--segment"},
      {"method", "--method"},
      {"start_time", "--start"},
  };
  return table;
}

const char* option_for(std::string_view field) {
  for (const auto& [f, option] : option_table())
    if (f == field) return option.data();
  return nullptr;
}

std::string cli_text(std::string_view text) {
  return rename_fields(text, [](std::string_view field) {
    const char* option = option_for(field);
    return option ? std::string_view(option) : std::string_view();
  });
}

std::vector<std::string> cli_texts(const std::vector<std::string>& texts) {
  std::vector<std::string> out;
  out.reserve(texts.size());
  for (const std::string& t : texts) out.push_back(cli_text(t));
  return out;
}

std::string cli_message(const std::invalid_argument& e) {
  if (const auto* ia = dynamic_cast<const InvalidArgument*>(&e))
    if (const char* option = option_for(ia->field)) return ia->renamed(option);
  return e.what();
}

// A number (the library checks its range): the message names the option (CLI11 prefixes it).
static CLI::Validator a_number() {
  return number_check("a number", [](double) { return true; });
}

void FilterOptions::add_to(CLI::App& app, bool accel_required) {
  app.add_option("--sample-time", sample_time, "filter sample period Ts [s] (the controller's cycle time)")
      ->required()
      ->check(a_number());
  auto* a = app.add_option("--accel-shaper", accel,
                           "shaper spec for accelerating changes (inshape design --list), e.g. zv, ei:vtol=0.02, "
                           "unshaped");
  if (accel_required) a->required();
  else a->capture_default_str();
  auto* decel_option = app.add_option("--decel-shaper", decel,
                               "shaper for decelerating changes (dual mode); 'same' shapes everything with the "
                               "acceleration shaper")
                    ->capture_default_str();
  // --estop leaves the deceleration unshaped, so a deceleration shaper with it would be ignored.
  app.add_flag("--estop", estop, "dual mode with an unshaped deceleration (E-stop)")->excludes(decel_option);
  app.add_option("--policy", policy,
                 "which shaper each change goes through in dual mode: balanced (safe on jittery, quantized and short "
                 "commands; docs/operator-input.md) or paper (seed IV-A literally: |v| grows -> acceleration shaper)")
      ->capture_default_str();
  app.add_option("--jitter-window", jitter_window,
                 "balanced: a dip younger than this [s] is undone through the shaper it went through")
      ->capture_default_str()
      ->check(a_number());
  app.add_option("--dip-return-fraction", dip_return_fraction, "balanced policy: dip return fraction 0..1")
      ->capture_default_str()
      ->check(a_number());
  app.add_flag("--no-guard", no_guard,
               "balanced: drop the maneuver invariant (no reversal after a stop; docs/operator-input.md), only to "
               "measure what it costs");
  app.add_option("--guard-reserve", guard_reserve,
                 "balanced: on a slow-down the committed output stays above this fraction of the new command")
      ->capture_default_str()
      ->check(a_number());
  app.add_option("--max-velocity", max_velocity, "drive limit on |velocity| (flagged; clamped with --clamp)")
      ->check(a_number());
  app.add_option("--max-acceleration", max_acceleration, "drive limit on |change| / Ts (flagged; clamped with --clamp)")
      ->check(a_number());
  app.add_flag("--clamp", clamp, "clamp the output to --max-velocity / --max-acceleration");
  app.add_option("--max-command", max_command,
                 "|command| above this is rejected (previous held, a status note); 0 (default): "
                 "--max-velocity when given, else 1e12")
      ->check(a_number());
}

FilterConfig FilterOptions::config(const Mode& mode, const std::string& command) const {
  FilterConfig c;
  c.sample_period = sample_time;
  c.mode = mode;
  c.accel_shaper = for_option("--accel-shaper", [&] { return parse_shaper(accel, mode); });
  warn_if_recorded_mode_differs(accel, mode, command);
  // `same` and `estop` are rows of the shaper table (registry.hpp ShaperSpecKind).
  const ShaperSpecKind decel_kind =
      estop ? ShaperSpecKind::kEstop : for_option("--decel-shaper", [&] { return shaper_registry().kind_of(decel); });
  if (decel_kind == ShaperSpecKind::kEstop) {
    c.estop = true;
  } else if (decel_kind == ShaperSpecKind::kShaper) {
    c.decel_shaper = for_option("--decel-shaper", [&] { return parse_shaper(decel, mode); });
    warn_if_recorded_mode_differs(decel, mode, command);
  }
  c.policy = change_policy_from_name(policy);
  c.jitter_window_s = jitter_window;
  c.dip_return_fraction = dip_return_fraction;
  c.guard = !no_guard;
  c.guard_reserve = guard_reserve;
  // Without --max-command the library's default (0) applies: the limit is --max-velocity when given,
  // else the numeric bound (inshape::command_limit; issue 22): a command beyond it is held and
  // flagged COMMAND_OUT_OF_RANGE (status 64); shape and every export read this one configuration.
  c.max_command = max_command;
  c.limits.max_velocity = max_velocity;
  c.limits.max_acceleration = max_acceleration;
  c.limits.clamp = clamp;
  return c;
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

Mode ModeOptions::required_mode(const std::string& command, const std::string& purpose) const {
  if (!frequency_hz && !period_s && !cable_length_m)
    throw std::invalid_argument(fmt::format("{}: the mode {} is required: --frequency HZ, --period S or --cable-length M "
                                            "(the crane's pendulum)", command, purpose));
  return mode();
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
