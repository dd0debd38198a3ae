// Shapers as JSON files (shaper_file.hpp).
#include "inshape/shaper_file.hpp"

#include <fstream>
#include <sstream>
#include <stdexcept>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

namespace inshape {

namespace {
[[noreturn]] void invalid(const std::string& message) { throw std::invalid_argument(message); }

std::vector<double> numbers(const nlohmann::json& j, const char* key, std::string_view source) {
  if (!j.contains(key)) invalid(fmt::format("{}: no \"{}\" array", source, key));
  const nlohmann::json& a = j.at(key);
  if (!a.is_array() || a.empty()) invalid(fmt::format("{}: \"{}\" must be a non-empty array of numbers", source, key));
  std::vector<double> out;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (!a[i].is_number()) invalid(fmt::format("{}: \"{}\"[{}] is not a number", source, key, i));
    out.push_back(a[i].get<double>());
  }
  return out;
}
}  // namespace

Shaper shaper_from_json(std::string_view text, const Mode& mode, std::string_view source) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    invalid(fmt::format("{}: not valid JSON ({})", source, e.what()));
  }
  if (!j.is_object()) invalid(fmt::format("{}: must be a JSON object with \"amplitudes\", \"times\", \"times_unit\"", source));
  const std::vector<double> a = numbers(j, "amplitudes", source);
  std::vector<double> t = numbers(j, "times", source);
  if (a.size() != t.size())
    invalid(fmt::format("{}: {} amplitudes but {} times", source, a.size(), t.size()));
  if (!j.contains("times_unit") || !j["times_unit"].is_string())
    invalid(fmt::format("{}: \"times_unit\" must state the unit of \"times\": \"s\" or \"periods\"", source));
  const std::string unit = j["times_unit"].get<std::string>();
  if (unit == "periods") {
    for (double& x : t) x *= mode.period();
  } else if (unit != "s") {
    invalid(fmt::format("{}: \"times_unit\" must be \"s\" or \"periods\", got \"{}\"", source, unit));
  }
  try {
    return Shaper(a, t);
  } catch (const std::invalid_argument& e) {
    invalid(fmt::format("{}: {}", source, e.what()));
  }
}

Shaper load_shaper_file(const std::string& path, const Mode& mode) {
  std::ifstream in(path, std::ios::binary);
  if (!in) invalid(fmt::format("@{}: cannot read the file", path));
  std::stringstream ss;
  ss << in.rdbuf();
  return shaper_from_json(ss.str(), mode, "@" + path);
}

std::string shaper_to_json(const Shaper& shaper) {
  return nlohmann::json{{"amplitudes", shaper.amplitudes()}, {"times", shaper.times()}, {"times_unit", "s"}}.dump(2);
}

}  // namespace inshape
