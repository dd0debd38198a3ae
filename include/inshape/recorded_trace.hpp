// inshape/recorded_trace.hpp - a recorded time series (CSV, Klipper accelerometer files) and its sampling, as identification reads it (inshape::identify).
#pragma once

#include <cstddef>
#include <iosfwd>
#include <string>
#include <vector>

#include "inshape/error.hpp"

namespace inshape {

// ---------------------------------------------------------------------------------------------
// Recorded traces
// ---------------------------------------------------------------------------------------------

// One record: a time column and one or more signal columns, all the same length.
struct Trace {
  std::string source;                        // file name (for messages)
  std::vector<double> time;                  // [s], strictly increasing
  std::vector<std::string> names;            // signal column names, e.g. "accel_x"
  std::vector<std::vector<double>> columns;  // columns[c][i] is signal c at time[i]
  std::size_t skipped_rows = 0;              // bad rows dropped under skip_bad_rows
  bool klipper = false;                      // header was Klipper's "#time,accel_x,accel_y,accel_z" (or
                                             // its 2020-21 form, "##drops=0,..." lines before it)
};

struct TraceReadOptions {
  // Drop rows that are not numbers (NaN, text, missing fields) and rows whose time does not
  // increase, counting them in Trace::skipped_rows, instead of failing on the first one.
  bool skip_bad_rows = false;
};

// A data row that is not all numbers (text, NaN, a missing field) or whose time does not increase:
// the rows TraceReadOptions::skip_bad_rows drops. Its own type so that each front end can say how
// to drop them in its own terms (the CLI's --skip-bad-rows, Python's skip_bad_rows=True); the
// library names no option. Its field is the file's name as the caller gave it (the message reads
// "SOURCE: line N: PROBLEM").
struct BadTraceRowError : InvalidArgument {
  using InvalidArgument::InvalidArgument;
};

// CSV with a header; '##' lines before it (Klipper's 2020-21 raw files start "##drops=0,overflows=0,..."
// before "#time,...") are skipped. Klipper's processed files (a "freq,psd_x,..."
// header) are refused with a message naming that format (read them with read_klipper_psd). The
// first column is time ("t", "time", or Klipper's "#time"), the others are
// signals. Comment lines starting with '#' after the header and blank lines are ignored. Throws
// std::invalid_argument naming `source`, the line number and the problem for a bad header, a row
// that is not all numbers, a NaN, or a time that does not increase (a repeated timestamp), unless
// skip_bad_rows (BadTraceRowError); a header naming a column twice; and when fewer than 16 rows
// remain.
Trace read_trace_csv(std::istream& in, const std::string& source, const TraceReadOptions& options = {});
Trace read_trace_file(const std::string& path, const TraceReadOptions& options = {});

// Sampling of a time column: its rate and how uneven it is.
struct Sampling {
  double sample_rate_hz;     // uniform: 1 / the least-squares slope of time vs index; else count / span
  double max_deviation;      // max |dt - median| / median
  bool uniform;              // max_deviation <= 1 %
};
Sampling sampling(const std::vector<double>& time);

// The signal on a uniform grid t0 + k/rate covering [time.front(), time.back()] (linear
// interpolation). Used when the sampling is uneven; the fit itself runs on the recorded times.
std::vector<double> resample_uniform(const std::vector<double>& time, const std::vector<double>& x,
                                     double rate_hz);

}  // namespace inshape
