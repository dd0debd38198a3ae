// Design specs from JSON (schema: docs/design-spec.md). Unknown keys, keys that do not apply to the
// options chosen and duplicate keys are errors, so a typo or a leftover never silently drops or
// changes a constraint.
#include <set>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "detail/check.hpp"
#include "detail/json_where.hpp"
#include "inshape/design.hpp"

namespace inshape {

namespace {

using nlohmann::json;

void only_keys(const json& j, const std::set<std::string>& allowed, const std::string& where) {
  for (const auto& [key, value] : j.items())
    if (!allowed.count(key)) {
      std::string list;
      for (const std::string& a : allowed) list += (list.empty() ? "" : ", ") + a;
      detail::invalid(fmt::format("design spec: unknown key '{}' in {} (allowed: {})", key, where, list));
    }
}

double number(const json& j, const std::string& key, const std::string& where) {
  if (!j.contains(key)) detail::invalid(fmt::format("design spec: {} needs '{}'", where, key));
  const json& v = j.at(key);
  if (!v.is_number()) detail::invalid(fmt::format("design spec: {}.{} must be a number", where, key));
  return v.get<double>();
}

double number_or(const json& j, const std::string& key, double fallback, const std::string& where) {
  return j.contains(key) ? number(j, key, where) : fallback;
}

int integer(const json& j, const std::string& key, const std::string& where) {
  const json& v = j.at(key);
  if (!v.is_number_integer()) detail::invalid(fmt::format("design spec: {}.{} must be an integer", where, key));
  const auto i = v.get<long long>();
  if (i < -1000000 || i > 1000000) detail::invalid(fmt::format("design spec: {}.{} is out of range", where, key));
  return static_cast<int>(i);
}

std::string text(const json& j, const std::string& key, const std::string& where) {
  const json& v = j.at(key);
  if (!v.is_string()) detail::invalid(fmt::format("design spec: {}.{} must be a string", where, key));
  return v.get<std::string>();
}

std::pair<double, double> pair_of(const json& j, const std::string& key, const std::string& where) {
  const json& v = j.at(key);
  if (!v.is_array() || v.size() != 2 || !v[0].is_number() || !v[1].is_number())
    detail::invalid(fmt::format("design spec: {}.{} must be [low, high] numbers", where, key));
  return {v[0].get<double>(), v[1].get<double>()};
}

Mode mode_of(const json& m, const std::string& where) {
  const int forms = static_cast<int>(m.contains("frequency_hz")) + static_cast<int>(m.contains("period_s")) +
                    static_cast<int>(m.contains("cable_length_m"));
  if (forms != 1)
    detail::invalid(fmt::format("design spec: {} needs exactly one of frequency_hz, period_s, cable_length_m", where));
  const double zeta = number_or(m, "damping", 0.0, where);
  // Checked here so that a bad damping is named as such, not as the frequency key below.
  detail::require_range(zeta, fmt::format("design spec: {}.damping (damping ratio)", where), 0.0, 1.0, false, true);
  if (m.contains("gravity") && !m.contains("cable_length_m"))
    detail::invalid(fmt::format("design spec: {}.gravity applies to cable_length_m only", where));
  // Mode's own range checks (mode.hpp) come back naming the key they were read from.
  const auto named = [&](const char* key, auto make) {
    try {
      return make();
    } catch (const std::invalid_argument& e) {
      detail::invalid(fmt::format("design spec: {}.{}: {}", where, key, e.what()));
    }
  };
  if (m.contains("frequency_hz")) {
    const double f = number(m, "frequency_hz", where);
    return named("frequency_hz", [&] { return Mode(f, zeta); });
  }
  if (m.contains("period_s")) {
    const double p = number(m, "period_s", where);
    return named("period_s", [&] { return Mode::from_period(p, zeta); });
  }
  const double length = number(m, "cable_length_m", where);
  const double g = number_or(m, "gravity", kStandardGravity, where);
  return named("cable_length_m", [&] { return Mode::from_cable_length(length, zeta, g); });
}

}  // namespace

DesignSpec design_spec_from_json(const std::string& json_text) {
  json j;
  // nlohmann keeps the last of duplicate keys silently; the parser callback sees every key, so a
  // stack of the keys seen per open object catches them.
  std::vector<std::set<std::string>> open;
  std::string duplicate;
  const json::parser_callback_t watch = [&](int, json::parse_event_t event, json& parsed) {
    if (event == json::parse_event_t::object_start) open.emplace_back();
    else if (event == json::parse_event_t::object_end && !open.empty()) open.pop_back();
    else if (event == json::parse_event_t::key && !open.empty() && !open.back().insert(parsed.get<std::string>()).second &&
             duplicate.empty())
      duplicate = parsed.get<std::string>();
    return true;
  };
  try {
    j = json::parse(json_text, watch);
  } catch (const json::exception& e) {  // parse_error, and out_of_range for numbers like 1e999
    const std::string where = detail::json_number_overflow(json_text, e);  // that one named by line and key
    detail::invalid(where.empty() ? fmt::format("design spec: not valid JSON: {}", e.what()) : "design spec: not valid JSON: " + where);
  }
  if (!duplicate.empty()) detail::invalid(fmt::format("design spec: duplicate key '{}' (each key once)", duplicate));
  if (!j.is_object()) detail::invalid("design spec: the top level must be a JSON object");
  only_keys(j, {"modes", "overtravel", "max_overtravel", "amplitudes", "negative_amplitude", "impulses",
                "max_impulses", "improvement", "objective", "max_duration_s", "min_spacing_s",
                "reference_period_s", "starts", "seed", "max_partial_sum", "min_partial_sum", "solver",
                "cluster_window_s"},
            "the spec");
  DesignSpec spec;
  if (!j.contains("modes") || !j["modes"].is_array() || j["modes"].empty())
    detail::invalid("design spec: 'modes' must be a non-empty array of mode objects");
  for (std::size_t i = 0; i < j["modes"].size(); ++i) {
    const json& m = j["modes"][i];
    const std::string where = fmt::format("modes[{}]", i);
    if (!m.is_object()) detail::invalid(fmt::format("design spec: {} must be an object", where));
    only_keys(m, {"frequency_hz", "period_s", "cable_length_m", "gravity", "damping", "constraint", "derivatives",
                  "vtol", "insensitivity", "band_hz", "damping_range"},
              where);
    const Mode mode = mode_of(m, where);
    const std::string kind = m.contains("constraint") ? text(m, "constraint", where) : "zv";
    VibrationConstraint c;
    if (kind == "zv") {
      c = VibrationConstraint::zero_vibration(mode, m.contains("derivatives") ? integer(m, "derivatives", where) : 0);
      if (m.contains("vtol") || m.contains("insensitivity") || m.contains("band_hz"))
        detail::invalid(fmt::format("design spec: {} is a 'zv' constraint; vtol/insensitivity/band_hz belong to 'si'", where));
    } else if (kind == "si") {
      const double vtol = number_or(m, "vtol", 0.05, where);
      if (m.contains("insensitivity") == m.contains("band_hz"))
        detail::invalid(fmt::format("design spec: {} ('si') needs exactly one of insensitivity, band_hz", where));
      if (m.contains("insensitivity")) {
        c = VibrationConstraint::specified_insensitivity(mode, number(m, "insensitivity", where), vtol);
      } else {
        c = VibrationConstraint::specified_insensitivity(mode, 0.1, vtol);
        std::tie(c.band_lo_hz, c.band_hi_hz) = pair_of(m, "band_hz", where);
      }
      if (m.contains("derivatives")) detail::invalid(fmt::format("design spec: {}: derivatives belong to 'zv'", where));
    } else {
      detail::invalid(fmt::format("design spec: {}.constraint must be 'zv' or 'si', got '{}'", where, kind));
    }
    if (m.contains("damping_range")) {
      const auto [lo, hi] = pair_of(m, "damping_range", where);
      c.damping_range = VibrationConstraint::DampingRange{lo, hi};
    }
    spec.constraints.push_back(c);
  }
  if (j.contains("overtravel")) {
    const std::string o = text(j, "overtravel", "the spec");
    if (o == "none") spec.overtravel = OvertravelConstraint::kNone;
    else if (o == "zero") spec.overtravel = OvertravelConstraint::kZero;
    else if (o == "at-most") spec.overtravel = OvertravelConstraint::kAtMost, spec.max_overtravel = number(j, "max_overtravel", "the spec");
    else detail::invalid(fmt::format("design spec: overtravel must be none, zero or at-most, got '{}'", o));
  }
  if (j.contains("max_overtravel") && spec.overtravel != OvertravelConstraint::kAtMost)
    detail::invalid("design spec: max_overtravel needs \"overtravel\": \"at-most\"");
  if (j.contains("negative_amplitude") && !(j.contains("amplitudes") && j["amplitudes"] == "negative"))
    detail::invalid("design spec: negative_amplitude needs \"amplitudes\": \"negative\"");
  if (j.contains("max_duration_s") && !(j.contains("objective") && j["objective"] == "overtravel"))
    detail::invalid("design spec: max_duration_s needs \"objective\": \"overtravel\"");
  if ((j.contains("max_impulses") || j.contains("improvement")) && j.contains("impulses") && j["impulses"] != "auto") {
    detail::invalid(fmt::format("design spec: {} applies to \"impulses\": \"auto\" only (impulses is fixed)",
                                j.contains("max_impulses") ? "max_impulses" : "improvement"));
  }
  if (j.contains("amplitudes")) {
    const std::string a = text(j, "amplitudes", "the spec");
    if (a == "positive") spec.amplitudes = AmplitudeClass::kPositive;
    else if (a == "bounded") spec.amplitudes = AmplitudeClass::kBounded;
    else if (a == "unity") spec.amplitudes = AmplitudeClass::kUnityMagnitude;
    else if (a == "negative") spec.amplitudes = AmplitudeClass::kSpecifiedNegative, spec.negative_amplitude = number(j, "negative_amplitude", "the spec");
    else detail::invalid(fmt::format("design spec: amplitudes must be positive, bounded, unity or negative, got '{}'", a));
  }
  if (j.contains("impulses") && !(j["impulses"].is_string() && j["impulses"] == "auto")) {  // "auto": unset
    if (!j["impulses"].is_number_integer())
      detail::invalid(fmt::format("design spec: \"impulses\" must be an integer in [2, 40] or \"auto\", got {}",
                                  j["impulses"].dump()));
    const long long n = j["impulses"].is_number_unsigned() && j["impulses"].get<unsigned long long>() > 1000000
                            ? 1000001 : j["impulses"].get<long long>();
    if (n < 2 || n > 40)
      detail::invalid(fmt::format("design spec: \"impulses\" must be an integer in [2, 40] or \"auto\", got {}", n));
    spec.impulses = static_cast<int>(n);
  }
  if (j.contains("max_impulses")) spec.max_impulses = integer(j, "max_impulses", "the spec");
  if (j.contains("improvement")) spec.improvement_threshold = number(j, "improvement", "the spec");
  if (j.contains("objective")) {
    const std::string o = text(j, "objective", "the spec");
    if (o == "duration") spec.objective = DesignObjective::kMinimumDuration;
    else if (o == "overtravel") spec.objective = DesignObjective::kMinimumOvertravel, spec.max_duration_s = number(j, "max_duration_s", "the spec");
    else detail::invalid(fmt::format("design spec: objective must be duration or overtravel, got '{}'", o));
  }
  if (j.contains("cluster_window_s")) spec.cluster_window_s = number(j, "cluster_window_s", "the spec");
  if (j.contains("min_spacing_s")) spec.min_spacing_s = number(j, "min_spacing_s", "the spec");
  if (j.contains("reference_period_s")) spec.reference_period_s = number(j, "reference_period_s", "the spec");
  if (j.contains("max_partial_sum")) spec.max_partial_sum = number(j, "max_partial_sum", "the spec");
  if (j.contains("min_partial_sum")) spec.min_partial_sum = number(j, "min_partial_sum", "the spec");
  if (j.contains("starts")) spec.starts = integer(j, "starts", "the spec");
  if (j.contains("seed")) {
    const int s = integer(j, "seed", "the spec");
    if (s < 0) detail::invalid("design spec: seed must be >= 0");
    spec.seed = static_cast<unsigned>(s);
  }
  if (j.contains("solver")) {
    const std::string s = text(j, "solver", "the spec");
    if (s == "auto") spec.solution_maps = true;
    else if (s == "multistart") spec.solution_maps = false;
    else detail::invalid(fmt::format("design spec: solver must be auto or multistart, got '{}'", s));
  }
  return spec;
}

}  // namespace inshape
