// `inshape shape`: an operator's velocity trace through the real-time operator filter.
//
// The trace streams through: a row is read, the filter updated and a row written, so a 1e8-row
// log runs in constant memory. Breakpoint profiles (a few corners) are shaped on the Ts grid,
// sampled logs one output row per input row (README, `inshape shape`).
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <map>
#include <vector>

#include <fmt/format.h>

#include "common.hpp"
#include "inshape/command.hpp"
#include "inshape/design.hpp"
#include "inshape/families.hpp"
#include "inshape/filter.hpp"
#include "inshape/spec.hpp"
#include "inshape/trace_csv.hpp"
#include "output.hpp"
#include "subcommands.hpp"

namespace inshape::cli {

namespace {

enum class InputKind { kAuto, kBreakpoints, kSamples, kResample };

struct ShapeArgs {
  std::string input, output;
  ModeOptions mode;
  FilterOptions filter;  // as export's (common.hpp), so that shape previews an exported filter
  bool position = false;
  std::string kind_name = "auto", duplicates_name = "error";
  InputKind kind = InputKind::kAuto;
  DuplicateTimes duplicates = DuplicateTimes::kError;
  double spacing_tolerance = 0.1;  // fraction of Ts
  double max_rows = 1e8;           // breakpoints and resample: output rows at most
};

// The largest |t| whose neighbouring doubles are at most Ts / 1000 apart: beyond it the times
// cannot carry the Ts grid (t + Ts rounds to t, or to a time a visible part of a sample off), e.g.
// an epoch in ns or us read as seconds. 2^e is the first binade whose ulp 2^(e-52) exceeds Ts/1000.
double max_time_for(double ts) { return std::ldexp(1.0, static_cast<int>(std::floor(std::log2(ts * 1e-3))) + 53); }

// Rows the reader has already given, replayed before the rest of the input (the auto detection
// looks at the first kWindow rows). Every row's time is checked against the sample time here.
class Rows {
 public:
  static constexpr std::size_t kWindow = 64;
  Rows(TraceCsvReader& reader, double ts, double max_command)
      : reader_(reader), ts_(ts), max_time_(max_time_for(ts)), max_command_(max_command) {
    TraceRow row;
    while (head_.size() < kWindow && read(row)) head_.push_back(row);
  }
  const std::vector<TraceRow>& head() const { return head_; }
  bool next(TraceRow& row) {
    if (i_ < head_.size()) {
      row = head_[i_++];
      return true;
    }
    return read(row);
  }

 private:
  bool read(TraceRow& row) {
    if (!reader_.next(row)) return false;
    if (!(std::abs(row.time) < max_time_))
      throw std::invalid_argument(fmt::format(
          "{}:{}: time {} is too large for the sample time {} s: doubles near it are {:.3g} s apart, more than "
          "Ts/1000, so the Ts grid cannot be represented; allowed |t| < {:.6g} s (give times in seconds, or "
          "subtract the first time)",
          reader_.source(), row.line, row.time, ts_, std::nextafter(std::abs(row.time), INFINITY) - std::abs(row.time),
          max_time_));
    // The filter rejects such a command (Status::kCommandOutOfRange) and holds the previous one:
    // all zeros out for 1e200 in. An input file holding it is an error, as NaN is.
    if (!(std::abs(row.velocity) <= max_command_))
      throw std::invalid_argument(fmt::format(
          "{}:{}: velocity {} is beyond the filter's command range: allowed |v| <= {:g} (inshape::kCommandBound)",
          reader_.source(), row.line, row.velocity, max_command_));
    return true;
  }
  TraceCsvReader& reader_;
  double ts_, max_time_, max_command_;
  std::vector<TraceRow> head_;
  std::size_t i_ = 0;
};

void note(const std::string& text) { std::cerr << "inshape shape: note: " << text << "\n"; }

// --input-kind auto: one filter sample per row when the rows are Ts apart; a zero-order-hold
// resampling when they are evenly spaced at another period (a log from another controller: a PLC
// running at Ts sees the latest command at each tick); breakpoints otherwise. At least 16 evenly
// spaced rows are needed to call them a log at another rate, so that a short profile with
// evenly spaced corners (0,0 / 1,1 / 2,1 / 3,0) is still interpolated as the profile it is.
InputKind detect(const std::vector<TraceRow>& head, const ShapeArgs& a, const std::string& source) {
  if (head.size() < 2) return InputKind::kBreakpoints;
  const double ts = a.filter.sample_time, tol = a.spacing_tolerance;
  bool at_ts = true, even = true;
  const double mean = (head.back().time - head.front().time) / static_cast<double>(head.size() - 1);
  for (std::size_t i = 1; i < head.size(); ++i) {
    const double dt = head[i].time - head[i - 1].time;
    at_ts = at_ts && std::abs(dt - ts) <= tol * ts;
    even = even && std::abs(dt - mean) <= tol * mean;
  }
  if (at_ts) return InputKind::kSamples;
  if (even && head.size() >= 16) {
    note(fmt::format("{}: rows are evenly spaced at {:.6g} s, not the sample time {} s: resampled by zero-order "
                     "hold on the {} s grid (--input-kind samples|breakpoints|resample to choose)",
                     source, mean, ts, ts));
    return InputKind::kResample;
  }
  if (head.size() >= 16)
    note(fmt::format("{}: rows are not evenly spaced at the sample time {} s: read as breakpoints, linear between "
                     "rows, shaped every {} s (--input-kind to choose)", source, ts, ts));
  return InputKind::kBreakpoints;
}

struct Writer {
  OutputFile& out;
  bool position;
  void row(double t, const FilterOutput& o) {
    // Shortest round-trip formatting: every digit the double has, so epoch times survive.
    if (position) fmt::format_to(std::back_inserter(out.buffer()), "{},{},{}\n", t, o.velocity, o.position);
    else fmt::format_to(std::back_inserter(out.buffer()), "{},{}\n", t, o.velocity);
    out.flush_if_full();
  }
};

// The grid t0 + k Ts, printed as a reader expects: when 1/Ts is a whole rate (100 Hz, 1 kHz) and
// t0 a whole number of samples (0, or an epoch time in ms at 1 kHz), as (n0 + k) / rate, which IEEE
// division rounds to the double nearest the decimal time, so that sample 1999 at 0.01 s prints as
// 19.99, not 19.990000000000002. The two forms differ by an ulp at most.
class Grid {
 public:
  Grid(double t0, double ts) : t0_(t0), ts_(ts), rate_(std::round(1.0 / ts)) {
    if (!(rate_ >= 1.0 && std::abs(1.0 / ts - rate_) <= 1e-9 * rate_)) rate_ = 0.0;
    if (rate_ > 0.0) {
      const double n = t0 * rate_;
      n0_ = std::round(n);
      whole_ = std::abs(n - n0_) <= 4e-16 * std::abs(n) + 1e-9;
    }
  }
  double at(double k) const {
    if (rate_ > 0.0) return whole_ ? (n0_ + k) / rate_ : t0_ + k / rate_;
    return t0_ + k * ts_;
  }

 private:
  double t0_, ts_, rate_, n0_ = 0.0;
  bool whole_ = false;
};

// Shapes the rows into `out`, one row at a time (constant memory). After the input's last row the
// held command runs on until the filter reports settled (OperatorFilter::settled()), so the last row
// is the settled command: exactly the last velocity, and the position where the shaped move ends.
Status run(Rows& rows, InputKind kind, const ShapeArgs& a, OperatorFilter& filter, Writer& w,
           const std::string& source) {
  const double ts = a.filter.sample_time;
  Status status = Status::kOk;
  FilterOutput o;
  TraceRow first;
  if (!rows.next(first)) throw std::invalid_argument(fmt::format("{}: no data rows after the header", source));
  if (kind == InputKind::kSamples) {
    TraceRow prev = first, row;
    status |= filter.update(first.velocity, o);
    w.row(first.time, o);
    while (rows.next(row)) {
      const double dt = row.time - prev.time;
      if (std::abs(dt - ts) > a.spacing_tolerance * ts)
        throw std::invalid_argument(fmt::format(
            "{}:{}: row is {:.6g} s after the previous one (line {}), not the sample time {} s (+-{} %); for a log with "
            "gaps or jitter use --input-kind breakpoints (linear between rows) or resample (zero-order hold)",
            source, row.line, dt, prev.line, ts, 100 * a.spacing_tolerance));
      status |= filter.update(row.velocity, o);
      w.row(row.time, o);
      prev = row;
    }
    // The tail on the Ts grid after the last row; at most the shapers' longest delay + 1 samples.
    const Grid tail(prev.time, ts);
    for (double j = 1; !filter.settled(); ++j) {
      status |= filter.update(prev.velocity, o);
      w.row(tail.at(j), o);
    }
    return status;
  }
  // Breakpoints (linear between rows) or zero-order hold, on the grid t0 + k Ts. The grid's rows are
  // counted before they are written: a gap of a day at 1 kHz is an error, not 86 million rows.
  TraceRow lo = first, hi;
  bool more = rows.next(hi);
  const Grid grid(first.time, ts);
  const auto check_rows = [&](const TraceRow& row) {
    const double n = std::floor((row.time - first.time) / ts) + 1;
    if (n > a.max_rows)
      throw std::invalid_argument(fmt::format(
          "{}:{}: time {} is {:.6g} s after the first row (line {}): {:.4g} rows at the sample time {} s, more than "
          "--max-rows {:.0f}", source, row.line, row.time, row.time - first.time, first.line, n, ts, a.max_rows));
  };
  if (more) check_rows(hi);
  // The tail ends once the filter has settled on the *last row's* command: settled() describes the
  // samples already shaped, so it may be true (the previous row held long) on the grid point where
  // the last row first takes effect; breaking there would drop the last row (a final stop).
  bool last_row_applied = false;
  for (double k = 0;; ++k) {
    const double t = grid.at(k);
    while (more && hi.time <= t) {
      lo = hi;
      more = rows.next(hi);
      if (more) check_rows(hi);
    }
    if (last_row_applied && t > lo.time && filter.settled()) break;
    double v = lo.velocity;
    if (more && kind == InputKind::kBreakpoints)
      v = lo.velocity + (hi.velocity - lo.velocity) * (t - lo.time) / (hi.time - lo.time);
    status |= filter.update(v, o);
    w.row(t, o);
    last_row_applied = !more;
  }
  return status;
}

}  // namespace

void add_shape(CLI::App& app, Emit emit) {
  auto* cmd = app.add_subcommand("shape", "shape an operator's velocity trace (CSV t,v) with the real-time filter (the mode is required)");
  auto args = std::make_shared<ShapeArgs>();
  cmd->add_option("--input", args->input, "velocity trace CSV with header t,v[,...] ('-': stdin)")->required();
  cmd->add_option("--output", args->output, "shaped CSV t,v[,x] ('-': stdout)")->required();
  // shape has no default mode (the callback requires one): its help says so, not "default 1".
  args->mode.frequency_help = "mode frequency [Hz] (the mode is required: --frequency, --period or --cable-length)";
  args->mode.add_to(*cmd);
  args->filter.add_to(*cmd, false);
  cmd->add_flag("--position", args->position, "also write the position column x");
  cmd->add_option("--input-kind", args->kind_name,
                  "auto: samples when the rows are Ts apart, resample when evenly spaced at another period, else "
                  "breakpoints; breakpoints: linear between rows, shaped every Ts; samples: one filter sample per "
                  "row; resample: zero-order hold on the Ts grid")
      ->check(CLI::IsMember({"auto", "breakpoints", "samples", "resample"}))
      ->capture_default_str();
  cmd->add_option("--on-duplicate", args->duplicates_name,
                  "a row repeating the previous time: error, keep-last (it replaces the earlier row), drop (it is "
                  "ignored) or step (breakpoints: the two rows are the values before and after a jump)")
      ->check(CLI::IsMember({"error", "keep-last", "drop", "step"}))
      ->capture_default_str();
  cmd->add_option("--spacing-tolerance", args->spacing_tolerance,
                  "how far row spacing may stray from Ts and still count as one sample, as a fraction of Ts")
      ->capture_default_str()
      ->check(number_in(0.0, 0.5, true, true));
  cmd->add_option("--max-rows", args->max_rows,
                  "breakpoints and resample: the most output rows the Ts grid may have (a guard against a time "
                  "column in the wrong unit); samples give one row per input row")
      ->check(number_in(1.0, 1e12))
      ->capture_default_str();
  cmd->callback([args, emit] {
    const std::map<std::string, InputKind> kinds = {{"auto", InputKind::kAuto},
                                                    {"breakpoints", InputKind::kBreakpoints},
                                                    {"samples", InputKind::kSamples},
                                                    {"resample", InputKind::kResample}};
    const std::map<std::string, DuplicateTimes> dups = {
        {"error", DuplicateTimes::kError}, {"keep-last", DuplicateTimes::kKeepLast}, {"drop", DuplicateTimes::kDrop},
        {"step", DuplicateTimes::kStep}};
    args->kind = kinds.at(args->kind_name);
    args->duplicates = dups.at(args->duplicates_name);
    const ShapeArgs& a = *args;
    if (!(a.spacing_tolerance > 0 && a.spacing_tolerance < 0.5))
      throw std::invalid_argument(fmt::format("--spacing-tolerance must be in (0, 0.5), got {}", a.spacing_tolerance));
    const Mode mode = a.mode.required_mode("shape", "to shape for");
    FilterConfig config = a.filter.config(mode, "shape");
    // shape prints no predicted stop: skip it (while changes are in flight it costs O(capacity) a
    // sample: the guard asks how a release would split).
    config.predict = false;
    OperatorFilter filter(config);  // validates every field once, digitizes each shaper once

    std::ifstream file;
    const std::string source = a.input == "-" ? "stdin" : a.input;
    if (a.input == "-") {
      file.open("/dev/stdin", std::ios::binary);  // a filebuf: far faster than std::cin's stdio sync
    } else {
      std::error_code ec;
      if (std::filesystem::is_directory(a.input, ec))
        throw std::invalid_argument(fmt::format("--input: cannot read '{}': is a directory", a.input));
      file.open(a.input, std::ios::binary);
      if (!file) throw std::invalid_argument(fmt::format("--input: cannot read '{}'", a.input));
    }
    std::istream& in = file.is_open() ? static_cast<std::istream&>(file) : std::cin;
    for_option("--input", [&] {  // errors in the input file name the option (--output's name theirs)
    try {
      TraceCsvReader reader(in, source, a.duplicates);
      // The numeric bound (inshape::kCommandBound), not the command limit: a command above a smaller
      // --max-command is the filter's to hold (Status::kCommandOutOfRange), as in an export.
      Rows rows(reader, a.filter.sample_time, kCommandBound);
      if (rows.head().empty()) throw std::invalid_argument(fmt::format("{}: no data rows after the header", source));
      const InputKind kind = a.kind == InputKind::kAuto ? detect(rows.head(), a, source) : a.kind;
      // Input errors found above leave the output untouched; from here rows stream out (to a
      // regular file through a temporary renamed at the end, so an error still leaves nothing).
      OutputFile out(a.output, "--output");
      out.write(a.position ? "t,v,x\n" : "t,v\n");
      Writer w{out, a.position};
      const Status status = run(rows, kind, a, filter, w, source);
      if (!file.is_open() ? std::cin.bad() : file.bad())
        throw std::runtime_error(fmt::format("--input: reading '{}' failed", source));
      out.commit();
      if (reader.duplicates() > 0)
        note(fmt::format("{}: {} row(s) repeating a time {}", source, reader.duplicates(),
                         a.duplicates == DuplicateTimes::kKeepLast ? "replaced the earlier row" : "dropped"));
      if (status != Status::kOk)
        note(fmt::format("the filter raised status flags {} ({:#x}, inshape/status.hpp) on some samples",
                         status_names(status), static_cast<std::uint32_t>(status)));
    } catch (const DuplicateTimeError& e) {
      throw std::invalid_argument(fmt::format("{}; --on-duplicate keep-last or drop accepts repeated times, step reads the two rows as a jump (breakpoints)", e.what()));
    }
    return 0;
    });
    emit({});
  });
}

}  // namespace inshape::cli
