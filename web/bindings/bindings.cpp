// The JavaScript API of the WebAssembly module (docs/web.md, web/inshape.d.ts): embind bindings over
// the library, plain JS numbers/arrays/objects in and out (copied, no views of wasm memory).
//
// Errors: every entry point runs the library inside guarded(), which catches any C++ exception and,
// after the C++ frames are gone, throws a JS Error with the library's message (emscripten 3.1.6 has
// no helper to read an exception's message from JS; an escaping C++ exception would reach JS as an
// opaque WebAssembly.Exception).
#include <cmath>
#include <memory>
#include <numbers>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <emscripten/bind.h>
#include <emscripten/val.h>
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "inshape/analysis.hpp"
#include "inshape/command.hpp"
#include "inshape/crane.hpp"
#include "inshape/crane_stepper.hpp"
#include "inshape/error.hpp"
#include "inshape/families.hpp"
#include "inshape/filter.hpp"
#include "inshape/filter_export.hpp"
#include "inshape/metrics.hpp"
#include "inshape/report_json.hpp"
#include "inshape/spec.hpp"
#include "inshape/version.hpp"

using emscripten::val;
using nlohmann::json;

namespace inshape::web {
namespace {

[[noreturn]] void throw_js(const std::string& message) {
  val::global("Error").new_(val(message)).throw_();
  __builtin_unreachable();
}

// The web front end's one table of names: a library field (InvalidArgument::field, a FilterConfig
// member or an export input) -> the key of the JS object that sets it (web/inshape.d.ts); a field
// without a row is its own key. The filter's options are read through it (filter_config_of).
constexpr std::pair<std::string_view, std::string_view> kWebNames[] = {
    {"sample_period", "sample_time_s"},
    {"accel_shaper", "accel_spec"},
    {"decel_shaper", "decel_spec"},
};

std::string_view web_name(std::string_view field) {
  for (const auto& [f, key] : kWebNames)
    if (f == field) return key;
  return field;
}

template <class F>
auto guarded(F&& f) -> decltype(f()) {
  std::string message;
  try {
    return f();
  } catch (const InvalidArgument& e) {
    message = e.renamed(web_name(e.field));
  } catch (const std::exception& e) {
    message = e.what();
  } catch (...) {
    message = "inshape: unknown C++ exception";
  }
  throw_js(message);
}

[[noreturn]] void bad(const std::string& message) { throw std::invalid_argument(message); }

// typeof (val::isNumber/isString need JS glue that emscripten 3.1.6 does not link).
bool is_a(const val& v, const char* type) { return v.typeOf().as<std::string>() == type; }

bool has(const val& o, const char* key) {
  if (o.isUndefined() || o.isNull()) return false;
  const val v = o[key];
  return !v.isUndefined() && !v.isNull();
}

double number(const val& o, const char* key, const std::string& what) {
  if (!has(o, key)) bad(fmt::format("{}: '{}' is required", what, key));
  const val v = o[key];
  if (!is_a(v, "number")) bad(fmt::format("{}: '{}' must be a number", what, key));
  return v.as<double>();
}
double number_or(const val& o, const char* key, double fallback, const std::string& what) {
  return has(o, key) ? number(o, key, what) : fallback;
}
std::string text(const val& o, const char* key, const std::string& what) {
  if (!has(o, key)) bad(fmt::format("{}: '{}' is required", what, key));
  const val v = o[key];
  if (!is_a(v, "string")) bad(fmt::format("{}: '{}' must be a string", what, key));
  return v.as<std::string>();
}

std::vector<double> numbers(const val& array, const std::string& what) {
  if (!val::global("Array").call<bool>("isArray", array)) bad(fmt::format("{} must be an array of numbers", what));
  // One copy through a Float64Array (element by element through val costs ~1 us each); what is not
  // a number arrives as NaN and is reported as such.
  std::vector<double> out = emscripten::convertJSArrayToNumberVector<double>(array);
  for (std::size_t i = 0; i < out.size(); ++i)
    if (std::isnan(out[i]) && !is_a(array[i], "number")) bad(fmt::format("{}[{}] must be a number", what, i));
  return out;
}

val to_js(const std::vector<double>& v) {
  // A copy out of wasm memory into a plain JS array (no view kept: memory growth would detach it).
  return val::global("Array").call<val>("from", val(emscripten::typed_memory_view(v.size(), v.data())));
}
val to_js(const json& j) { return val::global("JSON").call<val>("parse", val(j.dump())); }

// {frequency_hz} | {period_s} | {cable_length_m, gravity?}, + damping (default 0).
Mode mode_of(const val& m) {
  const std::string what = "mode";
  if (m.isUndefined() || m.isNull() || m.typeOf().as<std::string>() != "object")
    bad("mode must be an object {frequency_hz} | {period_s} | {cable_length_m, gravity?}, + damping");
  const int given = has(m, "frequency_hz") + has(m, "period_s") + has(m, "cable_length_m");
  if (given != 1)
    bad(fmt::format("mode: give exactly one of frequency_hz, period_s, cable_length_m (got {})", given));
  const double zeta = number_or(m, "damping", 0.0, what);
  if (has(m, "frequency_hz")) return Mode(number(m, "frequency_hz", what), zeta);
  if (has(m, "period_s")) return Mode::from_period(number(m, "period_s", what), zeta);
  return Mode::from_cable_length(number(m, "cable_length_m", what), zeta,
                                 number_or(m, "gravity", kStandardGravity, what));
}

class WebShaper;
const Shaper* handle_of(const val& s);

// {amplitudes, times} [s] -> Shaper; a Shaper handle (below); or a spec string designed for `mode`
// where one is given.
Shaper shaper_of(const val& s, const std::string& what, const std::optional<Mode>& mode = std::nullopt) {
  if (const Shaper* h = handle_of(s)) return *h;
  if (is_a(s, "string")) {
    if (!mode) bad(fmt::format("{}: a spec string needs a mode here; give {{amplitudes, times}}", what));
    return parse_shaper(s.as<std::string>(), *mode);
  }
  if (!has(s, "amplitudes") || !has(s, "times")) bad(fmt::format("{} must be {{amplitudes, times}} (times in s)", what));
  const std::vector<double> a = numbers(s["amplitudes"], what + ".amplitudes");
  const std::vector<double> t = numbers(s["times"], what + ".times");
  if (a.size() != t.size())
    bad(fmt::format("{}: {} amplitudes but {} times", what, a.size(), t.size()));
  return Shaper(a, t);
}

bool is_family(const std::string& name) {
  for (const FamilyInfo& f : families())
    if (name == f.name) return true;
  return false;
}

// `inshape design --list --json` as data, with the page's field names.
val vocabulary() {
  return guarded([] {
    json list = json::array();
    for (const ShaperSpecInfo& info : shaper_vocabulary()) {
      json keys = json::array();
      for (const ShaperSpecKey& k : info.keys)
        keys.push_back({{"key", k.name}, {"help", k.summary}, {"name", k.name}, {"summary", k.summary},
                        {"range", describe_range(k)},
                        {"default", k.default_value ? json(*k.default_value) : json(nullptr)}, {"min", k.min},
                        {"max", k.max}, {"min_open", k.min_open}, {"max_open", k.max_open}, {"integer", k.integer},
                        {"flag", k.flag}, {"automatic", k.automatic}});
      list.push_back({{"name", info.name}, {"title", info.summary}, {"kind", is_family(info.name) ? "family" : "design"},
                      {"keys", keys}});
    }
    return to_js(list);
  });
}

// The object `inshape design SPEC --json` prints: the same builder (inshape/report_json.hpp), so the
// node tests' key-by-key comparison checks the wasm designs against the native ones.
val design(std::string spec, val mode_js) {
  return guarded([&] {
    const Mode mode = mode_of(mode_js);
    const ShaperSpecInfo* info = shaper_registry().find(spec.substr(0, spec.find(':')));
    if (!info && (spec.empty() || spec.front() != '@')) shaper_registry().resolve(spec);  // throws, naming the known
    double vtol = 0.05;
    if (info)
      if (const auto v = shaper_registry().resolve(spec).find("vtol")) vtol = *v;
    const ParsedShaper parsed = parse_shaper_detailed(spec, mode);
    const ShaperReport r = report(parsed.shaper, mode, vtol);
    const std::string title = info ? spec_report_title(parsed.name, info->summary, parsed.design ? &*parsed.design : nullptr)
                                   : "shaper read from " + spec.substr(1);
    const std::string text =
        report_json(r, spec_report_fields(spec, parsed.name, title, parsed.design ? &*parsed.design : nullptr), -1);
    return val::global("JSON").call<val>("parse", val(text));
  });
}

// The analysis calls on a C++ Shaper, shared by the module functions (which convert their JS
// shaper argument on every call) and the Shaper handle (converted once).
void check_damping(double damping, const char* what) {
  if (!(damping >= 0 && damping < 1)) bad(fmt::format("{} must be in [0, 1), got {}", what, damping));
}
void check_frequency(double f, const std::string& what) {
  if (!(f > 0) || !std::isfinite(f)) bad(fmt::format("{} must be a finite number > 0, got {}", what, f));
}
val vibration_over(const Shaper& s, const val& frequencies, double damping) {
  const std::vector<double> f = numbers(frequencies, "frequencies_hz");
  for (std::size_t i = 0; i < f.size(); ++i)
    if (!(f[i] > 0) || !std::isfinite(f[i])) check_frequency(f[i], fmt::format("frequencies_hz[{}]", i));  // throws
  check_damping(damping, "damping");
  return to_js(residual_vibration(s, f, damping));
}
double vibration_at(const Shaper& s, double frequency_hz, double damping) {
  check_frequency(frequency_hz, "frequency_hz");
  check_damping(damping, "damping");
  return residual_vibration(s, frequency_hz, damping);  // Hz (analysis.hpp)
}
val vibration_over_damping(const Shaper& s, double frequency_hz, const val& dampings) {
  const Mode m(frequency_hz);  // validates the frequency
  const std::vector<double> z = numbers(dampings, "dampings");
  std::vector<double> out(z.size());
  for (std::size_t i = 0; i < z.size(); ++i) {
    if (!(z[i] >= 0 && z[i] < 1)) bad(fmt::format("dampings[{}] must be in [0, 1), got {}", i, z[i]));
    out[i] = residual_vibration(s, m.frequency_hz(), z[i]);  // Hz (analysis.hpp)
  }
  return to_js(out);
}
double overtravel_of(const Shaper& s, double speed) {
  if (!std::isfinite(speed)) bad(fmt::format("speed_m_s must be a finite number, got {}", speed));
  return s.overtravel(speed);
}

val residual_vibration_js(val shaper, val frequencies, double damping) {
  return guarded([&] { return vibration_over(shaper_of(shaper, "shaper"), frequencies, damping); });
}

val damping_sensitivity_js(val shaper, double frequency_hz, val dampings) {
  return guarded([&] { return vibration_over_damping(shaper_of(shaper, "shaper"), frequency_hz, dampings); });
}

double overtravel_js(val shaper, double speed) {
  return guarded([&] { return overtravel_of(shaper_of(shaper, "shaper"), speed); });
}

// A shaper converted to C++ once (issue 15: converting the JS object costs ~20 us a call, the
// analysis of a few impulses well under 1 us): new Shaper({amplitudes, times}) or new Shaper(spec,
// mode); the methods are the module functions without the shaper argument. JS frees it with delete().
class WebShaper {
 public:
  explicit WebShaper(Shaper s) : shaper_(std::move(s)) {}
  const Shaper& shaper() const { return shaper_; }

  val residual_vibration(val frequencies, double damping) const {
    return guarded([&] { return vibration_over(shaper_, frequencies, damping); });
  }
  // One frequency, numbers in and out: no array on either side.
  double residual_vibration_at(double frequency_hz, double damping) const {
    return guarded([&] { return vibration_at(shaper_, frequency_hz, damping); });
  }
  val damping_sensitivity(double frequency_hz, val dampings) const {
    return guarded([&] { return vibration_over_damping(shaper_, frequency_hz, dampings); });
  }
  double overtravel(double speed) const {
    return guarded([&] { return overtravel_of(shaper_, speed); });
  }
  val amplitudes() const { return to_js(shaper_.amplitudes()); }
  val times() const { return to_js(shaper_.times()); }
  double duration() const { return shaper_.duration(); }
  unsigned size() const { return static_cast<unsigned>(shaper_.size()); }
  // {amplitudes, times}: the plain object the module functions also take.
  val to_object() const {
    val o = val::object();
    o.set("amplitudes", amplitudes()), o.set("times", times());
    return o;
  }

 private:
  Shaper shaper_;
};

WebShaper* make_shaper(val s) {
  return guarded([&] {
    if (is_a(s, "string")) bad("Shaper: a spec string needs a mode: new Shaper(spec, mode)");
    return new WebShaper(shaper_of(s, "Shaper"));
  });
}
WebShaper* make_shaper_for(val spec, val mode) {
  return guarded([&] {
    if (!is_a(spec, "string")) bad("Shaper(spec, mode): spec must be a shaper spec string, e.g. 'zv' or 'ei:vtol=0.02'");
    return new WebShaper(parse_shaper(spec.as<std::string>(), mode_of(mode)));
  });
}

// The handle behind a JS value, or null when it is none (a plain object, a string).
const Shaper* handle_of(const val& s) {
  if (!is_a(s, "object") || s.isNull()) return nullptr;
  static const val cls = val::module_property("Shaper");
  if (!s.instanceof(cls)) return nullptr;
  return &s.as<WebShaper*>(emscripten::allow_raw_pointers())->shaper();
}

CraneParameters crane_of(const val& o, const std::string& what) {
  CraneParameters c;
  c.cable_length = number_or(o, "cable_length_m", number_or(o, "cable_length", c.cable_length, what), what);
  c.gravity = number_or(o, "gravity", c.gravity, what);
  c.damping = number_or(o, "damping", c.damping, what);
  c.max_velocity = number_or(o, "max_velocity", c.max_velocity, what);
  c.hook_mass = number_or(o, "hook_mass", c.hook_mass, what);
  c.payload_mass = number_or(o, "payload_mass", c.payload_mass, what);
  c.rigging_length = number_or(o, "rigging_length", c.rigging_length, what);
  return c;
}

val samples_js(const std::vector<Sample>& samples) {
  std::vector<double> t, v, x, p, a;
  for (const Sample& s : samples)
    t.push_back(s.t), v.push_back(s.commanded_velocity), x.push_back(s.trolley_x), p.push_back(s.payload_x),
        a.push_back(s.angle);
  val out = val::object();
  out.set("t", to_js(t)), out.set("commanded_velocity", to_js(v)), out.set("trolley_x", to_js(x));
  out.set("payload_x", to_js(p)), out.set("angle", to_js(a));
  return out;
}

// A move of `distance` at max_velocity with ramps of ramp_time (unshaped: a trapezoid whose stop-now
// instant is distance / v), shaped exactly in continuous time, on the nonlinear crane.
val shaped_trapezoid(val shaper, val o) {
  return guarded([&] {
    const std::string what = "shaped_trapezoid";
    const Shaper s = shaper_of(shaper, "shaper");
    const double v = number(o, "max_velocity", what), ramp = number_or(o, "ramp_time", 0.0, what);
    const double distance = number(o, "distance", what);
    if (!(v > 0) || !std::isfinite(v)) bad(fmt::format("{}: max_velocity must be a finite number > 0, got {}", what, v));
    if (!(ramp >= 0) || !std::isfinite(ramp)) bad(fmt::format("{}: ramp_time must be >= 0, got {}", what, ramp));
    const double stop = distance / v;
    if (!(stop >= ramp) || !std::isfinite(stop))
      bad(fmt::format("{}: distance must be at least max_velocity x ramp_time ({} m), got {}", what, v * ramp, distance));
    CraneParameters crane = crane_of(o, what);
    crane.max_velocity = v;
    const VelocityProfile shaped = shape(VelocityProfile::trapezoid(0.0, v, ramp, stop), s);
    SimulationOptions so;
    so.output_period = number_or(o, "dt", 0.01, what);
    so.end_time = number_or(o, "end_time", stop + ramp + s.duration() + 3 * pendulum_mode(crane).period(), what);
    so.relative_tolerance = 1e-8, so.absolute_tolerance = 1e-10;  // plotting accuracy
    if (so.end_time / so.output_period > 2e6) bad(fmt::format("{}: more than 2e6 samples (end_time / dt)", what));
    return samples_js(simulate(crane, CraneModel::kNonlinear, shaped, so));
  });
}

CraneModel model_of(const std::string& name) {
  if (name == "linear") return CraneModel::kLinear;
  if (name == "nonlinear") return CraneModel::kNonlinear;
  if (name == "double_pendulum") return CraneModel::kDoublePendulum;
  bad(fmt::format("scenario: model must be linear, nonlinear or double_pendulum, got '{}'", name));
}

val run_scenario_js(val o) {
  return guarded([&] {
    const std::string what = "scenario";
    Scenario sc;
    sc.crane = crane_of(has(o, "crane") ? o["crane"] : o, what);
    if (has(o, "model")) sc.model = model_of(text(o, "model", what));
    sc.ramp_time = number_or(o, "ramp_time", sc.ramp_time, what);
    sc.stop_time = number_or(o, "stop_time", sc.stop_time, what);
    sc.settle_time = number_or(o, "settle_time", sc.settle_time, what);
    sc.output_period = number_or(o, "output_period", sc.output_period, what);
    sc.keep_trajectory = has(o, "keep_trajectory") && o["keep_trajectory"].as<bool>();
    const Mode mode = pendulum_mode(sc.crane);  // spec strings are designed for the crane's pendulum
    if (has(o, "accel")) sc.accel = shaper_of(o["accel"], "scenario.accel", mode);
    if (has(o, "decel")) sc.decel = shaper_of(o["decel"], "scenario.decel", mode);
    const Metrics m = run_scenario(sc);
    val out = val::object();
    out.set("trolley_overtravel_final", m.trolley_overtravel_final);
    out.set("trolley_overtravel_max", m.trolley_overtravel_max);
    out.set("payload_overshoot_max", m.payload_overshoot_max);
    out.set("payload_offset_final", m.payload_offset_final);
    out.set("residual_amplitude", m.residual_amplitude);
    out.set("max_swing_angle", m.max_swing_angle);
    out.set("command_end_time", m.command_end_time);
    if (sc.keep_trajectory) out.set("trajectory", samples_js(m.trajectory));
    return out;
  });
}

// `estop` and `same` are rows of the shaper table (registry.hpp ShaperSpecKind).
ShaperSpecKind decel_kind(const val& o) {
  if (!has(o, "decel_spec") || !is_a(o["decel_spec"], "string")) return ShaperSpecKind::kShaper;
  return shaper_registry().kind_of(o["decel_spec"].as<std::string>());
}

bool estop_of(const val& o) {
  return (has(o, "estop") && o["estop"].as<bool>()) || decel_kind(o) == ShaperSpecKind::kEstop;
}

bool decel_shaped(const val& o) {
  return has(o, "decel_spec") && !estop_of(o) && decel_kind(o) != ShaperSpecKind::kSameAsAcceleration;
}

// The filter's configuration from a page's object, for OperatorFilter and export_filter alike: every
// field of the library's schema (filter_config.hpp) through kWebNames; the library checks them all.
// `decel_text` gets the deceleration spec ("" when none).
FilterConfig filter_config_of(const val& o, const std::string& what, std::string& accel_text, std::string& decel_text) {
  const Mode mode = mode_of(o["mode"]);
  FilterConfig c;
  c.mode = mode;
  c.sample_period = number(o, "sample_time_s", what);  // required: a page states its control period
  accel_text = text(o, "accel_spec", what);
  c.accel_shaper = parse_shaper(accel_text, mode);
  c.estop = estop_of(o);
  decel_text.clear();
  if (decel_shaped(o)) {
    decel_text = text(o, "decel_spec", what);
    c.decel_shaper = parse_shaper(decel_text, mode);
  }
  if (has(o, "policy")) c.policy = change_policy_from_name(text(o, "policy", what));
  for (const FilterConfigKey& k : filter_config_keys()) {
    if (k.kind != FilterFieldKind::kNumber && k.kind != FilterFieldKind::kFlag) continue;
    if (k.name == "estop" || k.name == "sample_period") continue;  // above (estop: also decel_spec 'estop')
    const std::string key(web_name(k.name));
    if (!has(o, key.c_str())) continue;
    const val v = o[key];
    if (k.kind == FilterFieldKind::kFlag) {
      if (!is_a(v, "boolean")) bad(fmt::format("{}: '{}' must be true or false", what, key));
      set_filter_field(c, k.name, v.as<bool>() ? 1.0 : 0.0);
    } else {
      set_filter_field(c, k.name, number(o, key.c_str(), what));
    }
  }
  return c;
}

// issue 14's exporter, as `inshape export` (cli/export.cpp), returning the files' text.
val export_filter_js(std::string format, val o) {
  return guarded([&] {
    const std::string what = "export_filter";
    const ExportFormat f = export_format_from_name(format);
    std::string accel, decel;
    const FilterConfig config = filter_config_of(o, what, accel, decel);
    const std::string name = has(o, "name") ? text(o, "name", what) : "inshape_filter";
    const auto files = export_filter(describe_filter(config, name, accel, decel), f);
    val list = val::array();
    for (std::size_t i = 0; i < files.size(); ++i) {
      val file = val::object();
      file.set("name", files[i].filename), file.set("text", files[i].contents);
      list.set(i, file);
    }
    val out = val::object();
    out.set("files", list);
    return out;
  });
}

std::string status_text(Status s) { return inshape::status_names(s); }

struct FilterSample {
  double velocity, position, predicted_stop;
  std::string status;
  std::uint32_t status_code;
};

// The operator filter (filter.hpp) for a page: built from spec strings, retuned by spec strings.
class WebFilter {
 public:
  explicit WebFilter(const val& o) {
    const std::string what = "OperatorFilter";
    FilterConfig c = filter_config_of(o, what, accel_, decel_);
    // Room for live retuning (hoisting lengthens the shapers): by default three times the first
    // shapers' duration (a cable up to 9x longer), or what the page asks.
    if (!has(o, "max_shaper_duration_s")) {
      const double longest = c.accel_shaper.duration() + (c.decel_shaper ? c.decel_shaper->duration() : 0.0);
      c.max_shaper_duration_s = 3 * longest + 4 * c.sample_period;
    }
    filter_ = std::make_unique<OperatorFilter>(c);
  }

  // A value_object (below): one conversion per call instead of five property sets.
  FilterSample update(double command) {
    FilterOutput out;
    Status s = Status::kOk;
    if (estopped_) {
      out.position = estop_position_, out.predicted_stop = estop_position_;
    } else {
      s = filter_->update(command, out);
    }
    last_position_ = out.position;
    return {out.velocity, out.position, out.predicted_stop, estopped_ ? std::string("estop") : status_text(s),
            static_cast<std::uint32_t>(s)};
  }

  val retune(const val& o) {
    return guarded([&] {
      const std::string what = "OperatorFilter.retune";
      const Mode mode = mode_of(o["mode"]);
      if (has(o, "accel_spec")) accel_ = text(o, "accel_spec", what);
      if (has(o, "decel_spec")) decel_ = text(o, "decel_spec", what);
      const Shaper accel = parse_shaper(accel_, mode);
      std::optional<Shaper> decel;
      if (!decel_.empty()) decel = parse_shaper(decel_, mode);
      const Status s = filter_->retune(filter_->prepare(accel, decel, mode));
      if (has(s, Status::kRetuneRejected))
        bad(fmt::format("{}: the new shapers do not fit the filter's capacity ({} samples; give max_shaper_duration_s "
                        "at construction)", what, filter_->capacity_samples()));
      val r = val::object();
      r.set("status", status_text(s)), r.set("status_code", static_cast<std::uint32_t>(s));
      return r;
    });
  }

  // E-stop: the drive brakes at once, the output is 0 and the position held until reset().
  void estop() {
    estopped_ = true;
    estop_position_ = last_position_;
  }
  void reset() {
    filter_->reset();
    estopped_ = false;
    last_position_ = 0.0;
  }
  double predicted_stop() { return estopped_ ? estop_position_ : filter_->predicted_stop(); }
  double sample_time_s() const { return filter_->sample_period(); }
  unsigned capacity_samples() const { return static_cast<unsigned>(filter_->capacity_samples()); }

 private:
  std::unique_ptr<OperatorFilter> filter_;
  std::string accel_, decel_;
  bool estopped_ = false;
  double estop_position_ = 0.0, last_position_ = 0.0;
};

WebFilter* make_filter(val o) {
  return guarded([&] { return new WebFilter(o); });
}

// The real-time nonlinear crane (crane_stepper.hpp).
class WebCrane {
 public:
  explicit WebCrane(const val& o) : stepper_(crane_of(o, "Crane"), options(o)) {}

  sim::CraneState step(double v, double dt) {
    return guarded([&] { return stepper_.step(v, dt); });
  }
  void hoist(double rate) {
    guarded([&] { stepper_.set_hoist_rate(rate); });
  }
  void set_cable_length(double l) {
    guarded([&] { stepper_.set_cable_length(l); });
  }
  sim::CraneState state() const { return stepper_.state(); }
  void reset() { stepper_.reset(); }

 private:
  static sim::CraneStepper::Options options(const val& o) {
    sim::CraneStepper::Options opt;
    opt.max_step = number_or(o, "max_step", opt.max_step, "Crane");
    opt.min_cable_length = number_or(o, "min_cable_length_m", opt.min_cable_length, "Crane");
    opt.max_cable_length = number_or(o, "max_cable_length_m", opt.max_cable_length, "Crane");
    return opt;
  }
  sim::CraneStepper stepper_;
};

WebCrane* make_crane(val o) {
  return guarded([&] { return new WebCrane(o); });
}

}  // namespace
}  // namespace inshape::web

EMSCRIPTEN_BINDINGS(inshape) {
  using namespace emscripten;
  using namespace inshape::web;
  constant("version", std::string(inshape::kVersion));
  function("vocabulary", &vocabulary);
  function("design", &design);
  function("residual_vibration", &residual_vibration_js);
  function("damping_sensitivity", &damping_sensitivity_js);
  function("overtravel", &overtravel_js);
  class_<WebShaper>("Shaper")
      .constructor(&make_shaper, allow_raw_pointers())
      .constructor(&make_shaper_for, allow_raw_pointers())
      .function("residual_vibration", &WebShaper::residual_vibration)
      .function("residual_vibration_at", &WebShaper::residual_vibration_at)
      .function("damping_sensitivity", &WebShaper::damping_sensitivity)
      .function("overtravel", &WebShaper::overtravel)
      .function("amplitudes", &WebShaper::amplitudes)
      .function("times", &WebShaper::times)
      .function("duration", &WebShaper::duration)
      .function("size", &WebShaper::size)
      .function("to_object", &WebShaper::to_object);
  function("shaped_trapezoid", &shaped_trapezoid);
  function("run_scenario", &run_scenario_js);
  function("export_filter", &export_filter_js);
  value_object<FilterSample>("FilterSample")
      .field("velocity", &FilterSample::velocity)
      .field("position", &FilterSample::position)
      .field("predicted_stop", &FilterSample::predicted_stop)
      .field("status", &FilterSample::status)
      .field("status_code", &FilterSample::status_code);
  value_object<inshape::sim::CraneState>("CraneState")
      .field("t", &inshape::sim::CraneState::t)
      .field("trolley_x", &inshape::sim::CraneState::trolley_x)
      .field("trolley_v", &inshape::sim::CraneState::trolley_v)
      .field("payload_x", &inshape::sim::CraneState::payload_x)
      .field("payload_y", &inshape::sim::CraneState::payload_y)
      .field("angle", &inshape::sim::CraneState::angle)
      .field("angular_velocity", &inshape::sim::CraneState::angular_velocity)
      .field("cable_length_m", &inshape::sim::CraneState::cable_length)
      .field("hoist_rate", &inshape::sim::CraneState::hoist_rate);
  class_<WebFilter>("OperatorFilter")
      .constructor(&make_filter, allow_raw_pointers())
      .function("update", &WebFilter::update)
      .function("retune", &WebFilter::retune)
      .function("estop", &WebFilter::estop)
      .function("reset", &WebFilter::reset)
      .function("predicted_stop", &WebFilter::predicted_stop)
      .function("sample_time_s", &WebFilter::sample_time_s)
      .function("capacity_samples", &WebFilter::capacity_samples);
  class_<WebCrane>("Crane")
      .constructor(&make_crane, allow_raw_pointers())
      .function("step", &WebCrane::step)
      .function("hoist", &WebCrane::hoist)
      .function("set_cable_length", &WebCrane::set_cable_length)
      .function("state", &WebCrane::state)
      .function("reset", &WebCrane::reset);
}
