// Shapers as JSON files (shaper_file.hpp).
#include "inshape/error.hpp"
#include "inshape/shaper_file.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <istream>
#include <stdexcept>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "core/detail/from_chars.hpp"
#include "core/detail/json_where.hpp"

namespace inshape {

namespace {
// A bad shaper file is an InvalidArgument whose field is the file's name as the caller gave it (a
// path, "stdin"): the message reads "SOURCE: PROBLEM".
constexpr const char* kShaperFileForm =
    "a shaper file: JSON {\"amplitudes\", \"times\", \"times_unit\"} or CSV lines 'amplitude,time'";

std::vector<double> numbers(const nlohmann::json& j, const char* key, std::string_view source) {
  if (!j.contains(key)) throw InvalidArgument(std::string(source), "", kShaperFileForm, fmt::format("no \"{}\" array", key));
  const nlohmann::json& a = j.at(key);
  if (!a.is_array() || a.empty()) throw InvalidArgument(std::string(source), "", kShaperFileForm, fmt::format("\"{}\" must be a non-empty array of numbers", key));
  if (a.size() > kMaxShaperFileImpulses)
    throw InvalidArgument(std::string(source), "", kShaperFileForm, fmt::format("\"{}\" has {} elements, more than the {} impulses a shaper file may hold (reporting on "
                        "a shaper costs about impulses^2)", key, a.size(), kMaxShaperFileImpulses));
  std::vector<double> out;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (!a[i].is_number()) throw InvalidArgument(std::string(source), "", kShaperFileForm, fmt::format("\"{}\"[{}] is not a number", key, i));
    out.push_back(a[i].get<double>());
  }
  return out;
}
std::string mib(std::size_t bytes) {
  return bytes % (std::size_t{1} << 20) == 0 ? fmt::format("{} MiB", bytes >> 20) : fmt::format("{} bytes", bytes);
}
}  // namespace

std::string read_text_bounded(std::istream& in, std::string_view source, std::string_view what, std::size_t max_bytes) {
  // By chunks, checking the size after each: `ss << in.rdbuf()` would read /dev/zero until the
  // allocation fails, and operator<< turns that bad_alloc into a short read (a misleading
  // "not valid JSON" later).
  std::string text;
  char chunk[1 << 16];
  while (in) {
    in.read(chunk, sizeof chunk);
    const auto got = static_cast<std::size_t>(in.gcount());
    if (text.size() + got > max_bytes)
      throw InvalidArgument(std::string(source), "", kShaperFileForm, fmt::format("larger than {}, not {}", mib(max_bytes), what));
    text.append(chunk, got);
  }
  if (in.bad()) throw InvalidArgument(std::string(source), "", kShaperFileForm, fmt::format("cannot read it (read error)"));
  return text;
}

std::string read_text_file_bounded(const std::string& path, std::string_view source, std::string_view what,
                                   std::size_t max_bytes) {
#ifdef INSHAPE_NO_FILE_SYSTEM
  // The web module has no file system (-sFILESYSTEM=0; web/no_file_system.cpp defines this): opening
  // fails there as it would below, and leaving std::ifstream and std::filesystem out keeps libc++'s
  // streams and locales (about 70 kB of code) out of the module (docs/performance.md, "Web module size").
  (void)path, (void)what, (void)max_bytes;
  throw InvalidArgument(std::string(source), "", kShaperFileForm, "cannot read the file");
#else
  std::error_code ec;
  const std::filesystem::file_status st = std::filesystem::status(path, ec);
  if (!ec && std::filesystem::is_directory(st)) throw InvalidArgument(std::string(source), "", kShaperFileForm, fmt::format("is a directory, not {}", what));
  if (!ec && std::filesystem::is_regular_file(st)) {
    const std::uintmax_t size = std::filesystem::file_size(path, ec);
    if (!ec && size > max_bytes)
      throw InvalidArgument(std::string(source), "", kShaperFileForm, fmt::format("{} bytes, larger than {}, not {}", size, mib(max_bytes), what));
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InvalidArgument(std::string(source), "", kShaperFileForm, fmt::format("cannot read the file"));
  return read_text_bounded(in, source, what, max_bytes);  // FIFOs and devices: bounded while reading
#endif
}

Shaper shaper_from_json(std::string_view text, const Mode& mode, std::string_view source) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::out_of_range& e) {  // a number beyond a double: 1e400
    const std::string where = detail::json_number_overflow(text, e);
    throw InvalidArgument(std::string(source), "", kShaperFileForm,
                          where.empty() ? fmt::format("not valid JSON ({})", e.what()) : fmt::format("not valid JSON: {}", where));
  } catch (const nlohmann::json::parse_error& e) {
    throw InvalidArgument(std::string(source), "", kShaperFileForm, fmt::format("not valid JSON ({})", e.what()));
  }
  if (!j.is_object()) throw InvalidArgument(std::string(source), "", kShaperFileForm, fmt::format("must be a JSON object with \"amplitudes\", \"times\", \"times_unit\""));
  const std::vector<double> a = numbers(j, "amplitudes", source);
  std::vector<double> t = numbers(j, "times", source);
  if (a.size() != t.size())
    throw InvalidArgument(std::string(source), "", kShaperFileForm, fmt::format("{} amplitudes but {} times", a.size(), t.size()));
  if (!j.contains("times_unit") || !j["times_unit"].is_string())
    throw InvalidArgument(std::string(source), "", kShaperFileForm, fmt::format("\"times_unit\" must state the unit of \"times\": \"s\" or \"periods\""));
  const std::string unit = j["times_unit"].get<std::string>();
  if (unit == "periods") {
    for (double& x : t) x *= mode.period();
  } else if (unit != "s") {
    throw InvalidArgument(std::string(source), "", kShaperFileForm, fmt::format("\"times_unit\" must be \"s\" or \"periods\", got \"{}\"", unit));
  }
  try {
    return Shaper(a, t);
  } catch (const std::invalid_argument& e) {
    throw InvalidArgument(std::string(source), "", kShaperFileForm, fmt::format("{}", e.what()));
  }
}

Shaper load_shaper_file(const std::string& path, const Mode& mode) {
  return shaper_from_json(read_text_file_bounded(path, "@" + path), mode, "@" + path);
}

Shaper shaper_from_csv(std::string_view text, std::string_view source) {
  if (text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);  // UTF-8 byte-order mark
  std::vector<double> a, t;
  std::size_t line_no = 0;
  bool seen_data = false;
  const auto trim = [](std::string_view v) {
    while (!v.empty() && (v.front() == ' ' || v.front() == '\t')) v.remove_prefix(1);
    while (!v.empty() && (v.back() == ' ' || v.back() == '\t' || v.back() == '\r')) v.remove_suffix(1);
    return v;
  };
  const auto number = [&](std::string_view field, const char* what) {
    const std::string f(trim(field));
    // from_chars_double, not std::stod: stod throws on an underflow (1e-400), a finite number.
    const char* b = f.data() + (!f.empty() && f[0] == '+' ? 1 : 0);
    double v = 0.0;
    const auto [ptr, ec] = detail::from_chars_double(b, f.data() + f.size(), v);
    if (f.empty() || ec != std::errc() || ptr != f.data() + f.size() || !std::isfinite(v))
      throw InvalidArgument(std::string(source), "", kShaperFileForm, fmt::format("line {}: {} must be a finite number, got '{}'", line_no, what, f));
    return v;
  };
  while (!text.empty()) {
    const std::size_t end = text.find('\n');
    std::string_view line = trim(text.substr(0, end));
    text = end == std::string_view::npos ? std::string_view{} : text.substr(end + 1);
    ++line_no;
    if (line.empty() || line.front() == '#') continue;
    const std::size_t comma = line.find(',');
    if (comma == std::string_view::npos || line.find(',', comma + 1) != std::string_view::npos)
      throw InvalidArgument(std::string(source), "", kShaperFileForm, fmt::format("line {}: expected two fields 'amplitude,time', got '{}'", line_no, line));
    if (!seen_data && trim(line.substr(0, comma)) == "amplitude" && trim(line.substr(comma + 1)) == "time") {
      seen_data = true;  // the header
      continue;
    }
    seen_data = true;
    if (a.size() == kMaxShaperFileImpulses)
      throw InvalidArgument(std::string(source), "", kShaperFileForm, fmt::format("line {}: more than the {} impulses a shaper file may hold (reporting on a shaper costs "
                          "about impulses^2)", line_no, kMaxShaperFileImpulses));
    a.push_back(number(line.substr(0, comma), "the amplitude"));
    t.push_back(number(line.substr(comma + 1), "the time"));
  }
  if (a.empty()) throw InvalidArgument(std::string(source), "", kShaperFileForm, fmt::format("no impulses (expected lines 'amplitude,time')"));
  try {
    return Shaper(a, t);
  } catch (const std::invalid_argument& e) {
    throw InvalidArgument(std::string(source), "", kShaperFileForm, fmt::format("{}", e.what()));
  }
}

// Read once: the path may be a FIFO or a pipe, which cannot be read twice.
std::string read_shaper_file_text(const std::string& path) { return read_text_file_bounded(path, path); }

Shaper shaper_from_text(std::string_view text, const Mode& mode, std::string_view source) {
  const std::size_t first = text.find_first_not_of(" \t\r\n", text.rfind("\xEF\xBB\xBF", 0) == 0 ? 3 : 0);
  if (first == std::string::npos)
    throw InvalidArgument(std::string(source), "", kShaperFileForm, fmt::format("the file is empty (expected shaper JSON as shaper_to_json writes it, or CSV lines 'amplitude,time')"));
  if (text[first] == '{') return shaper_from_json(text, mode, source);
  return shaper_from_csv(text, source);
}

Shaper read_shaper_file(const std::string& path, const Mode& mode) {
  return shaper_from_text(read_shaper_file_text(path), mode, path);
}

std::optional<RecordedMode> recorded_mode_from_text(std::string_view text) {
  const nlohmann::json j = nlohmann::json::parse(text.begin(), text.end(), nullptr, false);
  if (!j.is_object() || !j.contains("frequency_hz") || !j["frequency_hz"].is_number()) return std::nullopt;
  const double f = j["frequency_hz"].get<double>();
  const double zeta = j.contains("damping") && j["damping"].is_number() ? j["damping"].get<double>() : 0.0;
  try {
    return RecordedMode{Mode(f, zeta), !(j.contains("times_unit") && j["times_unit"] == "periods")};
  } catch (const std::invalid_argument&) {
    return std::nullopt;  // a recorded mode out of range: the shaper itself may still be read
  }
}

std::optional<RecordedMode> recorded_mode(const std::string& path) {
  try {
    return recorded_mode_from_text(read_text_file_bounded(path, path));
  } catch (const std::invalid_argument&) {
    return std::nullopt;  // unreadable or too large: the shaper's own read reports it
  }
}

std::string shaper_to_json(const Shaper& shaper) {
  return nlohmann::json{{"amplitudes", shaper.amplitudes()}, {"times", shaper.times()}, {"times_unit", "s"}}.dump(2);
}

}  // namespace inshape
