// Design specs from JSON (schema: docs/design-spec.md). Unknown keys, keys that do not apply to the
// options chosen and duplicate keys are errors, so a typo or a leftover never silently drops or
// changes a constraint. An error is an InvalidArgument whose field is the key's path in the spec
// ("modes[0].damping", "n"; "design_spec" for the document as a whole).
#include <set>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "core/detail/check.hpp"
#include "core/detail/json_where.hpp"
#include "inshape/design.hpp"
#include "inshape/design_spec_json.hpp"
#include "inshape/error.hpp"

namespace inshape {

namespace {

using nlohmann::json;

// The keys of one concept are the spec grammar's (registry.hpp): `n` is the impulse count (si-zo:n=5)
// at the top level and the number of zero derivatives (zvdn:n=2) in a mode. Files written before
// that say "impulses" and "derivatives": still read, with a warning.
constexpr const char* kImpulsesOld = "impulses";
constexpr const char* kDerivativesOld = "derivatives";

[[noreturn]] void bad(const std::string& field, const std::string& value, const std::string& allowed,
                      const std::string& problem = "") {
  throw InvalidArgument(field, value, allowed, problem);
}
std::string path(const std::string& where, const std::string& key) {
  return where == "the spec" ? key : where + "." + key;
}

// j[key] under its new name or its old one (renamed in place, with a warning); both: an error.
void take_alias(json& j, const char* key, const char* old, const std::string& where, std::vector<std::string>* warnings) {
  if (!j.is_object() || !j.contains(old)) return;
  if (j.contains(key))
    bad(path(where, old), j[old].dump(), fmt::format("\"{}\" alone", key),
        fmt::format("is the old name of \"{}\", given too: give \"{}\" alone", key, key));
  if (warnings)
    warnings->push_back(fmt::format("design spec: {}: \"{}\" is the old name of \"{}\" (the spec grammar's key): read as "
                                    "\"{}\"; write \"{}\"", where, old, key, key, key));
  j[key] = std::move(j[old]);
  j.erase(old);
}

void only_keys(const json& j, const std::set<std::string>& allowed, const std::string& where) {
  for (const auto& [key, value] : j.items())
    if (!allowed.count(key)) {
      std::string list;
      for (const std::string& a : allowed) list += (list.empty() ? "" : ", ") + a;
      bad(path(where, key), key, list, fmt::format("unknown key '{}' in {} (allowed: {})", key, where, list));
    }
}

double number(const json& j, const std::string& key, const std::string& where) {
  if (!j.contains(key)) bad(path(where, key), "", "a number", fmt::format("{} needs '{}'", where, key));
  const json& v = j.at(key);
  if (!v.is_number()) bad(path(where, key), v.dump(), "a number");
  return v.get<double>();
}

double number_or(const json& j, const std::string& key, double fallback, const std::string& where) {
  return j.contains(key) ? number(j, key, where) : fallback;
}

int integer(const json& j, const std::string& key, const std::string& where) {
  const json& v = j.at(key);
  if (!v.is_number_integer()) bad(path(where, key), v.dump(), "an integer");
  const auto i = v.is_number_unsigned() && v.get<unsigned long long>() > 1000000 ? 1000001 : v.get<long long>();
  if (i < -1000000 || i > 1000000) bad(path(where, key), v.dump(), "an integer in [-1000000, 1000000]");
  return static_cast<int>(i);
}

std::string text(const json& j, const std::string& key, const std::string& where) {
  const json& v = j.at(key);
  if (!v.is_string()) bad(path(where, key), v.dump(), "a string");
  return v.get<std::string>();
}

std::pair<double, double> pair_of(const json& j, const std::string& key, const std::string& where) {
  const json& v = j.at(key);
  if (!v.is_array() || v.size() != 2 || !v[0].is_number() || !v[1].is_number())
    bad(path(where, key), v.dump(), "[low, high] numbers");
  return {v[0].get<double>(), v[1].get<double>()};
}

Mode mode_of(const json& m, const std::string& where) {
  const int forms = static_cast<int>(m.contains("frequency_hz")) + static_cast<int>(m.contains("period_s")) +
                    static_cast<int>(m.contains("cable_length_m"));
  if (forms != 1)
    bad(where, fmt::format("{} of them", forms), "exactly one of frequency_hz, period_s, cable_length_m",
        "needs exactly one of frequency_hz, period_s, cable_length_m");
  const double zeta = number_or(m, "damping", 0.0, where);
  // Checked here so that a bad damping is named as such, not as the frequency key below.
  detail::require_range(zeta, path(where, "damping"), 0.0, 1.0, false, true);
  if (m.contains("gravity") && !m.contains("cable_length_m"))
    bad(path(where, "gravity"), m["gravity"].dump(), "with cable_length_m only", "applies to cable_length_m only");
  // Mode's own range checks (mode.hpp) come back naming the key they were read from.
  const auto named = [&](const char* key, auto make) {
    try {
      return make();
    } catch (const InvalidArgument& e) {
      bad(path(where, key), e.value, e.allowed, e.problem);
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

DesignSpec design_spec_from_json(const std::string& json_text, std::vector<std::string>* warnings) {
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
    bad("design_spec", "", "JSON text", where.empty() ? fmt::format("not valid JSON: {}", e.what()) : "not valid JSON: " + where);
  }
  if (!duplicate.empty()) bad(duplicate, "", "each key once", fmt::format("duplicate key '{}' (each key once)", duplicate));
  if (!j.is_object()) bad("design_spec", j.type_name(), "a JSON object", "the top level must be a JSON object");
  take_alias(j, "n", kImpulsesOld, "the spec", warnings);
  only_keys(j, {"modes", "overtravel", "max_overtravel", "amplitudes", "negative_amplitude", "n",
                "max_impulses", "improvement", "objective", "max_duration_s", "min_spacing_s",
                "reference_period_s", "starts", "seed", "max_partial_sum", "min_partial_sum", "solver",
                "cluster_window_s"},
            "the spec");
  DesignSpec spec;
  if (!j.contains("modes") || !j["modes"].is_array() || j["modes"].empty())
    bad("modes", j.contains("modes") ? j["modes"].dump() : "", "a non-empty array of mode objects",
        "'modes' must be a non-empty array of mode objects");
  for (std::size_t i = 0; i < j["modes"].size(); ++i) {
    json& m = j["modes"][i];
    const std::string where = fmt::format("modes[{}]", i);
    if (!m.is_object()) bad(where, m.dump(), "an object");
    take_alias(m, "n", kDerivativesOld, where, warnings);
    only_keys(m, {"frequency_hz", "period_s", "cable_length_m", "gravity", "damping", "constraint", "n",
                  "vtol", "insensitivity", "band_hz", "damping_range"},
              where);
    const Mode mode = mode_of(m, where);
    const std::string kind = m.contains("constraint") ? text(m, "constraint", where) : "zv";
    VibrationConstraint c;
    if (kind == "zv") {
      c = VibrationConstraint::zero_vibration(mode, m.contains("n") ? integer(m, "n", where) : 0);
      if (m.contains("vtol") || m.contains("insensitivity") || m.contains("band_hz"))
        bad(where, "zv", "vtol/insensitivity/band_hz with 'si' only",
            "is a 'zv' constraint; vtol/insensitivity/band_hz belong to 'si'");
    } else if (kind == "si") {
      const double vtol = number_or(m, "vtol", 0.05, where);
      if (m.contains("insensitivity") == m.contains("band_hz"))
        bad(where, "si", "exactly one of insensitivity, band_hz", "('si') needs exactly one of insensitivity, band_hz");
      if (m.contains("insensitivity")) {
        c = VibrationConstraint::specified_insensitivity(mode, number(m, "insensitivity", where), vtol);
      } else {
        c = VibrationConstraint::specified_insensitivity(mode, 0.1, vtol);
        std::tie(c.band_lo_hz, c.band_hi_hz) = pair_of(m, "band_hz", where);
      }
      if (m.contains("n")) bad(path(where, "n"), m["n"].dump(), "with 'zv' only", "n (zero derivatives) belongs to 'zv'");
    } else {
      bad(path(where, "constraint"), kind, "'zv' or 'si'", fmt::format("must be 'zv' or 'si', got '{}'", kind));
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
    else bad("overtravel", o, "none, zero or at-most", fmt::format("must be none, zero or at-most, got '{}'", o));
  }
  if (j.contains("max_overtravel") && spec.overtravel != OvertravelConstraint::kAtMost)
    bad("max_overtravel", j["max_overtravel"].dump(), "with \"overtravel\": \"at-most\"", "max_overtravel needs \"overtravel\": \"at-most\"");
  if (j.contains("negative_amplitude") && !(j.contains("amplitudes") && j["amplitudes"] == "negative"))
    bad("negative_amplitude", j["negative_amplitude"].dump(), "with \"amplitudes\": \"negative\"",
        "negative_amplitude needs \"amplitudes\": \"negative\"");
  if (j.contains("max_duration_s") && !(j.contains("objective") && j["objective"] == "overtravel"))
    bad("max_duration_s", j["max_duration_s"].dump(), "with \"objective\": \"overtravel\"",
        "max_duration_s needs \"objective\": \"overtravel\"");
  if ((j.contains("max_impulses") || j.contains("improvement")) && j.contains("n") && j["n"] != "auto") {
    const char* key = j.contains("max_impulses") ? "max_impulses" : "improvement";
    bad(key, j[key].dump(), "with \"n\": \"auto\"", fmt::format("{} applies to \"n\": \"auto\" only (n is fixed)", key));
  }
  if (j.contains("amplitudes")) {
    const std::string a = text(j, "amplitudes", "the spec");
    if (a == "positive") spec.amplitudes = AmplitudeClass::kPositive;
    else if (a == "bounded") spec.amplitudes = AmplitudeClass::kBounded;
    else if (a == "unity") spec.amplitudes = AmplitudeClass::kUnityMagnitude;
    else if (a == "negative") spec.amplitudes = AmplitudeClass::kSpecifiedNegative, spec.negative_amplitude = number(j, "negative_amplitude", "the spec");
    else bad("amplitudes", a, "positive, bounded, unity or negative",
             fmt::format("amplitudes must be positive, bounded, unity or negative, got '{}'", a));
  }
  if (j.contains("n") && !(j["n"].is_string() && j["n"] == "auto")) {  // "auto": unset
    const json& v = j["n"];
    const long long n = !v.is_number_integer() ? 0
                        : v.is_number_unsigned() && v.get<unsigned long long>() > 1000000 ? 1000001 : v.get<long long>();
    if (!v.is_number_integer() || n < 2 || n > 40)
      bad("n", v.dump(), "an integer in [2, 40] or \"auto\"");
    spec.impulses = static_cast<int>(n);
  }
  if (j.contains("max_impulses")) spec.max_impulses = integer(j, "max_impulses", "the spec");
  if (j.contains("improvement")) spec.improvement_threshold = number(j, "improvement", "the spec");
  if (j.contains("objective")) {
    const std::string o = text(j, "objective", "the spec");
    if (o == "duration") spec.objective = DesignObjective::kMinimumDuration;
    else if (o == "overtravel") spec.objective = DesignObjective::kMinimumOvertravel, spec.max_duration_s = number(j, "max_duration_s", "the spec");
    else bad("objective", o, "duration or overtravel", fmt::format("must be duration or overtravel, got '{}'", o));
  }
  if (j.contains("cluster_window_s")) spec.cluster_window_s = number(j, "cluster_window_s", "the spec");
  if (j.contains("min_spacing_s")) spec.min_spacing_s = number(j, "min_spacing_s", "the spec");
  if (j.contains("reference_period_s")) spec.reference_period_s = number(j, "reference_period_s", "the spec");
  if (j.contains("max_partial_sum")) spec.max_partial_sum = number(j, "max_partial_sum", "the spec");
  if (j.contains("min_partial_sum")) spec.min_partial_sum = number(j, "min_partial_sum", "the spec");
  if (j.contains("starts")) spec.starts = integer(j, "starts", "the spec");
  if (j.contains("seed")) {
    const int s = integer(j, "seed", "the spec");
    if (s < 0) bad("seed", std::to_string(s), "an integer >= 0");
    spec.seed = static_cast<unsigned>(s);
  }
  if (j.contains("solver")) {
    const std::string s = text(j, "solver", "the spec");
    if (s == "auto") spec.solution_maps = true;
    else if (s == "multistart") spec.solution_maps = false;
    else bad("solver", s, "auto or multistart", fmt::format("must be auto or multistart, got '{}'", s));
  }
  return spec;
}

}  // namespace inshape
