// Reading recorded traces (CSV) and handling their sampling.
#include "inshape/error.hpp"
#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <istream>
#include <stdexcept>

#include <fmt/format.h>

#include "core/detail/from_chars.hpp"
#include "inshape/identify.hpp"
#include "inshape/trace_csv.hpp"

namespace inshape {

namespace {

std::string_view trim(std::string_view s) {
  std::size_t a = 0, b = s.size();
  while (a < b && std::isspace(static_cast<unsigned char>(s[a]))) ++a;
  while (b > a && std::isspace(static_cast<unsigned char>(s[b - 1]))) --b;
  return s.substr(a, b - a);
}

// Fields of a CSV line as views into it (no allocation per field: Klipper files have ~10^6 rows).
void split(std::string_view line, std::vector<std::string_view>& out) {
  out.clear();
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = line.find(',', start);
    out.push_back(trim(line.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start)));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
}

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// The whole field must be a number; NaN and infinities are reported as such.
bool parse_number(std::string_view field, double& value, std::string& problem) {
  if (field.empty()) {
    problem = "is empty";
    return false;
  }
  const char* first = field.data() + (field[0] == '+' ? 1 : 0);
  const auto [end, ec] = detail::from_chars_double(first, field.data() + field.size(), value);  // 1e-400: 0
  if (ec != std::errc() || end != field.data() + field.size()) {
    problem = fmt::format("is not a number ('{}')", field);
    return false;
  }
  if (!std::isfinite(value)) {
    problem = fmt::format("is not finite ('{}')", field);
    return false;
  }
  return true;
}

// One line without its '\n', at most TraceCsvReader::kMaxLine bytes (shape's reader has the same
// bound): std::getline would read a file without line ends (/dev/zero, a binary file) whole into
// memory. False at the end of the input with nothing read, as getline.
bool read_line(std::istream& in, std::string& line, std::size_t line_no, const std::string& source) {
  line.clear();
  std::streambuf* sb = in.rdbuf();
  if (!in.good() || sb == nullptr) return false;
  for (;;) {
    const int c = sb->sbumpc();
    if (c == std::char_traits<char>::eof()) {
      in.setstate(std::ios::eofbit);
      return !line.empty();
    }
    if (c == '\n') return true;
    if (line.size() == TraceCsvReader::kMaxLine)
      throw InvalidArgument(std::string(source), "", "a CSV time series with a header (e.g. t,x)", fmt::format("line {}: longer than {} bytes (not a CSV trace?), starting '{}'",
                                              line_no, TraceCsvReader::kMaxLine, escape_for_message(line)));
    line.push_back(static_cast<char>(c));
  }
}

}  // namespace

Trace read_trace_csv(std::istream& in, const std::string& source, const TraceReadOptions& options) {
  Trace trace;
  trace.source = source;
  std::string line;
  std::size_t line_no = 0;
  std::size_t time_line = 0;  // line of the last accepted row
  bool have_header = false, any_text = false;
  std::size_t preamble = 0;  // '##' lines before the header
  std::size_t width = 0;
  std::vector<std::string_view> fields;
  std::vector<double> row;
  while (read_line(in, line, line_no + 1, source)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line_no == 1 && line.rfind("\xEF\xBB\xBF", 0) == 0) line.erase(0, 3);  // UTF-8 byte order mark (Excel)
    const std::string_view t = trim(line);
    if (t.empty()) continue;
    any_text = true;
    if (!have_header && t.rfind("##", 0) == 0) {  // Klipper 2020-21: "##drops=0,overflows=0,..." before "#time,..."
      ++preamble;
      continue;
    }
    if (!have_header && is_klipper_psd_header(t))
      throw InvalidArgument(std::string(source), "", "a CSV time series with a header (e.g. t,x)", fmt::format("line {}: this is Klipper's processed PSD file ('{}...': resonances_*.csv from TEST_RESONANCES or "
          "calibration_data_*.csv from SHAPER_CALIBRATE), not a time series: read it with read_klipper_psd "
          "to score shapers over its PSD (a recommendation); identification needs the raw accelerometer data "
          "('#time,accel_x,accel_y,accel_z')", line_no, escape_for_message(std::string(t.substr(0, 40)))));
    if (!have_header) {
      std::vector<std::string_view> views;
      split(t, views);
      std::vector<std::string> names(views.begin(), views.end());
      const std::string first = lower(names[0]);
      if (first != "t" && first != "time" && first != "#time" && first != "# time")
        throw InvalidArgument(std::string(source), "", "a CSV time series with a header (e.g. t,x)", fmt::format("line {}: the header's first column must be the time ('t', 'time' or Klipper's '#time'), got '{}'{}", line_no, escape_for_message(names[0]),
            first == "freq" ? " (a frequency column: a spectrum? Klipper's processed files start 'freq,psd_x,...')" : ""));
      if (names.size() < 2)
        throw InvalidArgument(std::string(source), "", "a CSV time series with a header (e.g. t,x)", fmt::format("line {}: the header names no signal column after '{}'",
                                                line_no, names[0]));
      trace.klipper = first[0] == '#' || preamble > 0;
      for (std::size_t c = 1; c < names.size(); ++c) {
        if (names[c].empty())
          throw InvalidArgument(std::string(source), "", "a CSV time series with a header (e.g. t,x)", fmt::format("line {}: header column {} has no name", line_no, c + 1));
        // A repeated name (a spreadsheet's copied column): per-axis results are keyed by name, so
        // the two columns would be mixed (CLI) or one silently dropped (Python's dict).
        for (std::size_t d = 1; d < c; ++d)
          if (names[d] == names[c])
            throw InvalidArgument(std::string(source), "", "a CSV time series with a header (e.g. t,x)", fmt::format("line {}: column '{}' appears twice (columns {} and {})",
                                                    line_no, names[c], d + 1, c + 1));
        trace.names.push_back(names[c]);
      }
      width = names.size();
      trace.columns.assign(width - 1, {});
      row.resize(width);
      have_header = true;
      continue;
    }
    if (t[0] == '#') continue;  // comments (Klipper writes none after the header, others do)
    split(t, fields);
    std::string problem;
    if (fields.size() != width) {
      problem = fmt::format("has {} fields, the header has {}", fields.size(), width);
    } else {
      for (std::size_t c = 0; c < width && problem.empty(); ++c) {
        std::string p;
        if (!parse_number(fields[c], row[c], p))
          problem = fmt::format("column '{}' {}", c == 0 ? std::string("time") : trace.names[c - 1], p);
      }
      if (problem.empty() && !trace.time.empty() && !(row[0] > trace.time.back())) {
        problem = fmt::format("time {} does not increase (line {} has {}){}", fields[0], time_line,
                              trace.time.back(), row[0] == trace.time.back() ? ": repeated timestamp" : "");
        // Doubles coarser than a microsecond there: the times (an epoch in ms, us or ns read as
        // seconds) cannot resolve the spacing, whatever the logger wrote.
        const double ulp = std::nextafter(std::abs(row[0]), INFINITY) - std::abs(row[0]);
        if (ulp > 1e-6)
          problem += fmt::format("; doubles near {} are {:.3g} s apart, too coarse for sample times (give times in "
                                 "seconds, or subtract the first time)", row[0], ulp);
      }
    }
    if (!problem.empty()) {
      if (options.skip_bad_rows) {
        ++trace.skipped_rows;
        continue;
      }
      throw BadTraceRowError(std::string(source), "", "rows of finite numbers with increasing times",
                             fmt::format("line {}: {}", line_no, problem));
    }
    trace.time.push_back(row[0]);
    for (std::size_t c = 1; c < width; ++c) trace.columns[c - 1].push_back(row[c]);
    time_line = line_no;
  }
  if (!have_header)
    throw InvalidArgument(std::string(source), "", "a CSV time series with a header (e.g. t,x)", fmt::format("{}no header line (expected e.g. 't,x')", any_text ? "" : "the file is empty: "));
  if (trace.time.size() < 16)
    throw InvalidArgument(std::string(source), "", "a CSV time series with a header (e.g. t,x)", fmt::format("{} data rows, at least 16 are needed", trace.time.size()));
  // Times too large for their spacing (an epoch in ns or us read as seconds, or a large offset):
  // the doubles near them are coarser than 1/1000 of the mean sample spacing, so the rate and
  // every frequency would carry that quantization.
  const double spacing = (trace.time.back() - trace.time.front()) / static_cast<double>(trace.time.size() - 1);
  const double largest = std::max(std::abs(trace.time.front()), std::abs(trace.time.back()));
  const double ulp = std::nextafter(largest, INFINITY) - largest;
  if (!(ulp <= 1e-3 * spacing)) {
    const double allowed = std::ldexp(1.0, static_cast<int>(std::floor(std::log2(1e-3 * spacing))) + 53);
    throw InvalidArgument(std::string(source), "", "a CSV time series with a header (e.g. t,x)", fmt::format("times near {} are too large for their {:.4g} s spacing: doubles there are {:.3g} s apart, more than "
        "1/1000 of it; allowed |t| < {:.6g} s (give times in seconds, or subtract the first time)", largest, spacing, ulp, allowed));
  }
  return trace;
}

Trace read_trace_file(const std::string& path, const TraceReadOptions& options) {
  std::ifstream in(path);
  if (!in) throw InvalidArgument(path, "", "a readable file", fmt::format("cannot read '{}'", path));
  return read_trace_csv(in, path, options);
}

Sampling sampling(const std::vector<double>& time) {
  if (time.size() < 2) throw InvalidArgument("time", std::to_string(time.size()), "at least two samples", "sampling: at least two samples are needed");
  std::vector<double> dt(time.size() - 1);
  for (std::size_t i = 0; i + 1 < time.size(); ++i) dt[i] = time[i + 1] - time[i];
  std::vector<double> sorted = dt;
  std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(sorted.size() / 2), sorted.end());
  const double median = sorted[sorted.size() / 2];
  double dev = 0.0;
  for (double d : dt) dev = std::max(dev, std::abs(d - median) / median);
  // Timestamps rounded to a few decimals (Klipper writes %.6f) or jittered bias the median interval:
  // a 3200 Hz log's 312.5 us reads as 312 or 313 us, and the median 313 us gave 3194.89 Hz (-0.16 %,
  // finding E24). Uniform stamps (every interval within 1 % of the median): the least-squares slope
  // of time against sample index, which averages the rounding of every stamp (its error falls as
  // n^-1.5); uneven ones: the mean interval, span / count.
  const double n = static_cast<double>(time.size());
  if (dev <= 0.01) {
    const double kbar = (n - 1) / 2;
    double tbar = 0.0;
    for (double t : time) tbar += t - time.front();  // relative to the first stamp: epoch times keep their digits
    tbar /= n;
    double sxy = 0.0, sxx = 0.0;
    for (std::size_t k = 0; k < time.size(); ++k) {
      const double dk = static_cast<double>(k) - kbar;
      sxy += dk * (time[k] - time.front() - tbar);
      sxx += dk * dk;
    }
    return {sxx / sxy, dev, true};
  }
  const double mean = (time.back() - time.front()) / static_cast<double>(dt.size());
  return {1.0 / mean, dev, false};
}

std::vector<double> resample_uniform(const std::vector<double>& time, const std::vector<double>& x, double rate_hz) {
  if (time.size() != x.size() || time.size() < 2)
    throw InvalidArgument("x", std::to_string(x.size()), fmt::format("{} samples, as time (>= 2)", time.size()),
                          "resample_uniform: time and x must have the same length >= 2");
  if (!(rate_hz > 0.0) || !std::isfinite(rate_hz))
    throw InvalidArgument("rate_hz", fmt::format("{}", rate_hz), "a finite number > 0 [Hz]");
  const double span = time.back() - time.front();
  const std::size_t n = static_cast<std::size_t>(std::floor(span * rate_hz + 1e-9)) + 1;
  std::vector<double> out(n);
  std::size_t j = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const double tk = time.front() + static_cast<double>(k) / rate_hz;
    while (j + 2 < time.size() && time[j + 1] < tk) ++j;
    const double u = std::clamp((tk - time[j]) / (time[j + 1] - time[j]), 0.0, 1.0);
    out[k] = x[j] + u * (x[j + 1] - x[j]);
  }
  return out;
}

IdentifyMethod parse_identify_method(std::string_view name) {
  if (name == "auto") return IdentifyMethod::kAuto;
  if (name == "free-decay") return IdentifyMethod::kFreeDecay;
  if (name == "spectrum") return IdentifyMethod::kSpectrum;
  throw InvalidArgument("method", std::string(name), "auto, free-decay or spectrum",
                        fmt::format("'{}' is not one of auto, free-decay, spectrum", name));
}

}  // namespace inshape
