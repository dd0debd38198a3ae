#include "inshape/trace_csv.hpp"
#include "inshape/error.hpp"

#include "core/detail/from_chars.hpp"
#include <cmath>
#include <vector>

#include <fmt/format.h>

namespace inshape {

std::string escape_for_message(std::string_view text, std::size_t max_bytes) {
  std::string out;
  const std::size_t n = std::min(text.size(), max_bytes);
  for (std::size_t i = 0; i < n; ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c == '\t') out += "\\t";
    else if (c == '\r') out += "\\r";
    else if (c == '\n') out += "\\n";
    else if (c == '\\') out += "\\\\";
    else if (c >= 0x20 && c < 0x7f) out += static_cast<char>(c);
    else out += fmt::format("\\x{:02x}", c);
  }
  if (text.size() > max_bytes) out += "...";
  return out;
}

namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

// The first two comma-separated fields of `line`, trimmed; returns the number of fields.
std::size_t split2(std::string_view line, std::string_view& first, std::string_view& second) {
  std::size_t count = 1;
  std::size_t a = line.find(',');
  first = trim(line.substr(0, a));
  second = {};
  if (a == std::string_view::npos) return count;
  ++count;
  std::size_t b = line.find(',', a + 1);
  second = trim(line.substr(a + 1, b == std::string_view::npos ? std::string_view::npos : b - a - 1));
  while (b != std::string_view::npos) {
    ++count;
    b = line.find(',', b + 1);
  }
  return count;
}

}  // namespace

TraceCsvReader::TraceCsvReader(std::istream& in, std::string source, DuplicateTimes duplicates)
    : in_(in), source_(std::move(source)), policy_(duplicates), buffer_(kMaxLine + 1, '\0') {
  std::string_view header;
  if (!read_line(header))
    throw InvalidArgument(std::string(source_), "", "a CSV trace: a header t,v and rows of numbers", fmt::format("empty input; expected a header line 't,v'"));
  std::string_view t, v;
  columns_ = split2(header, t, v);
  if (columns_ < 2 || t != "t" || v != "v") {
    // The two mistakes an exported spreadsheet makes most: UTF-16 text and ';' separators.
    const bool utf16 = header.substr(0, 2) == "\xFF\xFE" || header.substr(0, 2) == "\xFE\xFF";
    const char* hint = utf16 ? " (UTF-16 text? save it as UTF-8)"
                       : header.find(';') != std::string_view::npos ? " (the separator is ',', not ';')" : "";
    throw InvalidArgument(fmt::format("{}:{}", source_, line_), "", "a CSV trace: a header t,v and rows of numbers", fmt::format("expected the header 't,v' (further columns allowed), got '{}'{}", escape_for_message(header), hint));
  }
}

bool TraceCsvReader::read_line(std::string_view& line) {
  while (in_) {
    in_.getline(buffer_.data(), static_cast<std::streamsize>(buffer_.size()));
    const auto got = static_cast<std::size_t>(in_.gcount());
    if (got == 0 && !in_) return false;  // end of input (or a read error, same to us)
    ++line_;
    if (in_.fail() && !in_.eof())  // buffer full before the line end
      throw InvalidArgument(fmt::format("{}:{}", source_, line_), "", "a CSV trace: a header t,v and rows of numbers", fmt::format("line longer than {} bytes (not a CSV trace?), starting '{}'", kMaxLine, escape_for_message(buffer_)));
    std::string_view s(buffer_.data(), in_.eof() ? got : got - 1);  // without the '\n'
    if (line_ == 1 && s.substr(0, 3) == "\xEF\xBB\xBF") s.remove_prefix(3);  // UTF-8 byte order mark
    const std::string_view content = trim(s);
    if (content.empty() || content.front() == '#') continue;
    if (!s.empty() && s.back() == '\r') s.remove_suffix(1);  // CRLF
    line = s;
    return true;
  }
  return false;
}

bool TraceCsvReader::read_raw(TraceRow& row) {
  std::string_view s;
  if (!read_line(s)) return false;
  std::string_view fields[2];
  const std::size_t count = split2(s, fields[0], fields[1]);
  if (count != columns_)
    throw InvalidArgument(fmt::format("{}:{}", source_, line_), "", "a CSV trace: a header t,v and rows of numbers", fmt::format("expected {} values as in the header, got {}: '{}'",
                                            columns_, count, escape_for_message(s)));
  double values[2];
  for (int k = 0; k < 2; ++k) {
    const char* b = fields[k].data();
    const char* e = b + fields[k].size();
    if (b != e && *b == '+') ++b;
    const auto [ptr, ec] = detail::from_chars_double(b, e, values[k]);
    if (fields[k].empty() || ec != std::errc() || ptr != e || !std::isfinite(values[k]))
      throw InvalidArgument(fmt::format("{}:{}", source_, line_), "", "a CSV trace: a header t,v and rows of numbers", fmt::format("{} '{}' is not a finite number",
                                              k == 0 ? "time" : "velocity", escape_for_message(fields[k])));
  }
  row = {values[0], values[1], line_};
  return true;
}

bool TraceCsvReader::next(TraceRow& out) {
  // One row of look-ahead: under kKeepLast a row is final only once a later time has been seen.
  TraceRow row;
  while (read_raw(row)) {
    if (!has_pending_) {
      pending_ = row, has_pending_ = true;
      continue;
    }
    if (row.time > pending_.time) {
      out = pending_;
      pending_ = row;
      pending_is_step_ = false;
      return true;
    }
    if (row.time == pending_.time && policy_ == DuplicateTimes::kStep) {
      if (pending_is_step_)
        throw InvalidArgument(fmt::format("{}:{}", source_, row.line), "", "a CSV trace: a header t,v and rows of numbers", fmt::format("a third row at time {} (lines {} and before): a step is two rows "
                                                "at one time, the value before and the value after",
                                                row.time, pending_.line));
      out = pending_;
      pending_ = row;
      pending_is_step_ = true;
      return true;
    }
    if (row.time == pending_.time) {
      switch (policy_) {
        case DuplicateTimes::kError:
          throw DuplicateTimeError(fmt::format("{}:{}: duplicate time {} (line {} has the same time)", source_, row.line,
                                               row.time, pending_.line));
        case DuplicateTimes::kKeepLast:
          pending_ = row;
          break;
        case DuplicateTimes::kDrop:
        case DuplicateTimes::kStep:  // handled above
          break;
      }
      ++duplicates_;
      continue;
    }
    throw InvalidArgument(fmt::format("{}:{}", source_, row.line), "", "a CSV trace: a header t,v and rows of numbers", fmt::format("time {} must be greater than the previous time {} (line {})", row.time, pending_.time, pending_.line));
  }
  if (!has_pending_) return false;
  out = pending_;
  has_pending_ = false;
  return true;
}

VelocityProfile read_velocity_csv(std::istream& in, const std::string& source, DuplicateTimes duplicates) {
  TraceCsvReader reader(in, source, duplicates);
  std::vector<VelocityPoint> points;
  TraceRow row;
  while (reader.next(row)) points.push_back({row.time, row.velocity});
  if (points.empty()) throw InvalidArgument(std::string(source), "", "a CSV trace: a header t,v and rows of numbers", fmt::format("no data rows after the header"));
  return VelocityProfile(std::move(points));
}

}  // namespace inshape
