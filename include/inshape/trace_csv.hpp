// inshape/trace_csv.hpp - a streaming reader for operator traces (CSV "t,v", one row per line), and
// the whole-trace reader on top of it. Part of inshape::io.
//
// Operator logs from a crane PLC run to 1e8 rows and more, so the reader holds one line at a time:
// next() yields the rows in order, each with its line number, in constant memory. The format:
//   - a header whose first two columns are named t and v; further columns (e.g. the x that
//     `inshape shape --position` writes) are allowed and ignored, and every data row must then
//     have as many values as the header has columns;
//   - a UTF-8 byte order mark before the header, lines starting with '#' (comments), blank lines,
//     CRLF line ends and spaces or tabs around values are accepted;
//   - times strictly increasing; a repeated time follows the DuplicateTimes policy.
// Errors throw std::invalid_argument as "source:line: problem", quoting the input with every byte
// that is not printable ASCII escaped (\xNN), so a binary file cannot garble the terminal.
#pragma once

#include <cstddef>
#include <istream>
#include <stdexcept>
#include <string>
#include <string_view>

#include "inshape/command.hpp"
#include "inshape/export.hpp"

namespace inshape {

// What a row whose time equals the previous row's does.
enum class DuplicateTimes {
  kError,     // an error naming both lines (the default: a logger that repeats a time is suspect)
  kKeepLast,  // the later row replaces the earlier one (e.g. a corrected value)
  kDrop,      // the later row is ignored
  // Both rows are kept, a step: the first ends what comes before the time, the second starts what
  // follows (VelocityProfile's jump; breakpoint traces write a step this way). A third row at the
  // same time is an error.
  kStep,
};

// Thrown for a repeated time under DuplicateTimes::kError, so callers can add how to accept it.
struct INSHAPE_API DuplicateTimeError : std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};

struct TraceRow {
  double time = 0.0;      // [s]
  double velocity = 0.0;  // [m/s] (or any unit per second)
  std::size_t line = 0;   // 1-based line of the input it came from
};

class INSHAPE_API TraceCsvReader {
 public:
  // Reads the header at once (throws on a missing or malformed one). `source` names the input in
  // messages. `in` must outlive the reader.
  TraceCsvReader(std::istream& in, std::string source, DuplicateTimes duplicates = DuplicateTimes::kError);

  // The next row, times strictly increasing; false at the end of the input. Throws
  // std::invalid_argument on a malformed row or a time that does not increase.
  bool next(TraceRow& row);

  const std::string& source() const { return source_; }
  std::size_t columns() const { return columns_; }
  // Rows that repeated a time and were merged away (kKeepLast, kDrop).
  std::size_t duplicates() const { return duplicates_; }
  // Longest line accepted [bytes]: a file without line ends is rejected, not read into memory.
  static constexpr std::size_t kMaxLine = 65536;

 private:
  bool read_line(std::string_view& line);  // the next line that is not blank or a comment
  bool read_raw(TraceRow& row);            // the next data row, no ordering checks

  std::istream& in_;
  std::string source_;
  DuplicateTimes policy_;
  std::string buffer_;
  std::size_t line_ = 0, columns_ = 0, duplicates_ = 0;
  TraceRow pending_;
  bool has_pending_ = false;
  bool pending_is_step_ = false;  // kStep: pending_ repeats the time of the row given before it
};

// `text` for an error message: printable ASCII kept, every other byte as \xNN (\t, \r, \n as
// such); cut to `max_bytes` of input with "..." when longer.
INSHAPE_API std::string escape_for_message(std::string_view text, std::size_t max_bytes = 60);

// Reads a whole operator trace (the format above: header "t,v[,...]", one "time,velocity[,...]"
// row per line, times strictly increasing). Errors name the line number and the problem. `source`
// names the input in messages. For long logs read row by row with TraceCsvReader instead.
INSHAPE_API VelocityProfile read_velocity_csv(std::istream& in, const std::string& source,
                                              DuplicateTimes duplicates = DuplicateTimes::kError);

}  // namespace inshape
