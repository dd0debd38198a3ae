// The one description of a configured operator filter that every export printer reads.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <set>
#include <stdexcept>

#include <fmt/format.h>

#include "export/printers.hpp"
#include "core/step/sizes.hpp"
#include "inshape/error.hpp"
#include "inshape/filter_export.hpp"
#include "inshape/filter.hpp"

namespace inshape {

namespace {

FilterDescription describe(const FilterConfig& given, const HoistRange* range, std::string_view name,
                           std::string_view accel_label, std::string_view decel_label);

TapTable taps_of(const DigitalShaper& s) {
  TapTable t;
  for (std::size_t i = 0; i < s.taps(); ++i) {
    t.amplitude.push_back(s.amplitude(i));
    t.delay.push_back(s.delay(i));
  }
  t.moment = s.moment();  // the value the C++ filter uses, bit for bit
  t.abs_sum = s.abs_sum();
  return t;
}

void check_name(std::string_view name) {
  bool ok = !name.empty() && name.size() <= 40 && std::isalpha(static_cast<unsigned char>(name[0]));
  for (char c : name) ok = ok && (std::isalnum(static_cast<unsigned char>(c)) || c == '_');
  // ST identifiers may not contain "__" or end with "_" (IEC 61131-3 6.1.2).
  ok = ok && name.find("__") == std::string_view::npos && name.back() != '_';
  if (!ok)
    throw InvalidArgument("name", std::string(name), "a C and Structured Text identifier",
                          fmt::format("'{}' is not usable as a C and Structured Text identifier "
                                      "(1 to 40 letters, digits and single '_', starting with a letter, "
                                      "not ending with '_')",
                                      name));
}

// ST is case-insensitive and the block's name shares the namespace of its keywords and of the
// names the generated code uses (its variables, the bench's instance): refuse a clash, found by
// printing the block for a probe name and collecting every identifier in it.
void check_not_reserved(const FilterDescription& d) {
  FilterDescription probe = d;
  probe.name = "Probe9";
  std::string text = detail::print_st(probe) + detail::print_st_bench(probe) + detail::print_st_bench(probe, true);
  std::set<std::string> used = {"WHILE", "REPEAT", "UNTIL", "CASE", "EXIT", "RETURN", "FUNCTION", "TYPE", "STRUCT",
                                "METHOD", "INTERFACE", "PROPERTY", "THIS", "SUPER", "REAL", "INT", "SINT", "UINT",
                                "UDINT", "ULINT", "WORD", "BYTE", "LWORD", "STRING", "TIME", "POINTER", "REFERENCE",
                                // standard functions (IEC 61131-3 Tables 22-36) the block does not call
                                "ADD", "SUB", "MUL", "DIV", "EXPT", "MOVE", "LN", "LOG", "TAN", "ASIN", "ACOS", "ATAN",
                                "TRUNC", "SHL", "SHR", "ROL", "ROR", "SEL", "MUX", "GT", "GE", "EQ", "LE", "LT", "NE", "LEN", "LEFT",
                                "RIGHT", "MID",
                                "CONCAT", "INSERT", "DELETE", "REPLACE", "FIND"};
  std::string word;
  bool comment = false, quoted = false;  // (* comments *) and 'string literals' (TcUnit messages) hold no names
  for (std::size_t i = 0; i <= text.size(); ++i) {
    const char c = i < text.size() ? text[i] : ' ';
    if (!comment && !quoted && c == '(' && i + 1 < text.size() && text[i + 1] == '*') comment = true;
    if (comment) {
      if (c == ')' && i > 0 && text[i - 1] == '*') comment = false;
      continue;
    }
    if (c == '\'') quoted = !quoted;
    if (quoted || c == '\'') continue;
    if (std::isalnum(static_cast<unsigned char>(c)) || c == '_') {
      word += static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
    } else {
      if (!word.empty() && !std::isdigit(static_cast<unsigned char>(word[0]))) used.insert(word);
      word.clear();
    }
  }
  std::string upper_name;
  for (char c : d.name) upper_name += static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  if (used.count(upper_name))
    throw InvalidArgument("name", d.name, "a name the generated block does not use",
                          fmt::format("'{}' is a Structured Text keyword or a name the generated block "
                                      "uses (ST ignores case); choose another, e.g. '{}_Filter'",
                                      d.name, d.name));
}

// `filter`: the described filter, fresh; the bench runs a copy of it (its shapers digitized once).
TestBench make_bench(const OperatorFilter& filter, const FilterDescription& d) {
  const auto c = static_cast<std::int64_t>(d.capacity);
  const std::int64_t step = std::max<std::int64_t>(1, c / 8);
  TestBench b;
  b.segments = {{0.0, 5, false},   {0.25, step, false}, {0.5, step, false},   {0.75, step, false},
                {1.0, 2 * c, true}, {0.0, c + 10, false}, {-0.6, c, true},     {0.6, c, false},
                {0.0, c / 2 + 1, false}, {0.3, std::max<std::int64_t>(2, c / 10), false}, {0.0, c + 10, false}};
  OperatorFilter f = filter;
  for (const auto& s : b.segments) b.samples += s.samples;
  if (d.hoisting) {
    // Hoisting segment: retune while accelerating, while holding with jitter, while reversing and
    // during the jog (bumpless switches with changes in flight), and once more at rest.
    const HoistRange& r = d.hoist;
    const double mid = 0.5 * (r.min + r.max);
    std::int64_t start[12] = {0};
    for (std::size_t i = 0; i < b.segments.size(); ++i) start[i + 1] = start[i] + b.segments[i].samples;
    b.retunes = {{start[2] + 1, mid},      {start[4] + c / 3, r.max}, {start[6] + 2, r.min},
                 {start[7] + c / 4, mid}, {start[9], r.max},         {start[10] + c / 2, r.min}};
  }
  const std::int64_t every = std::max<std::int64_t>(1, (b.samples + 399) / 400);
  FilterOutput o;
  std::int64_t k = 0;
  std::size_t next_retune = 0;
  for (const auto& s : b.segments)
    for (std::int64_t i = 0; i < s.samples; ++i, ++k) {
      while (next_retune < b.retunes.size() && b.retunes[next_retune].sample == k)
        f.retune(d.hoist_tables[hoist_grid_index(d.hoist_grid, b.retunes[next_retune++].value)]);
      f.update(bench_command(s, k), o);
      if (k % every == every - 1 || k + 1 == b.samples) {
        b.check_sample.push_back(k);
        b.velocity.push_back(o.velocity);
        b.position.push_back(o.position);
        b.predicted_stop.push_back(o.predicted_stop);
      }
    }
  return b;
}

}  // namespace

double bench_command(const BenchSegment& seg, std::int64_t k) {
  double u = seg.level;
  if (seg.jitter) {
    if (k % 7 == 3) u += 0.01;
    if (k % 11 == 5) u -= 0.01;
  }
  return u;
}

FilterDescription describe_filter(const FilterConfig& config, std::string_view name, std::string_view accel_label,
                                  std::string_view decel_label) {
  check_name(name);
  if (config.max_shaper_duration_s != 0.0)
    throw InvalidArgument("max_shaper_duration_s", fmt::format("{}", config.max_shaper_duration_s), "0 in an export",
                          "an export's retune capacity is set by the hoisting range (describe_hoisting_filter)");
  return describe(config, nullptr, name, accel_label, decel_label);
}

FilterDescription describe_hoisting_filter(const FilterConfig& config, const HoistRange& range, std::string_view name,
                                           std::string_view accel_label, std::string_view decel_label) {
  check_name(name);
  if (config.max_shaper_duration_s != 0.0)
    throw InvalidArgument("max_shaper_duration_s", fmt::format("{}", config.max_shaper_duration_s), "0 in an export",
                          "the retune capacity is set by the hoisting range; leave it 0");
  return describe(config, &range, name, accel_label, decel_label);
}

std::vector<double> hoist_grid(const HoistRange& range) {
  // In cable length the frequency goes as L^-1/2: the same frequency ratio is its square.
  const double ratio = range.by_cable_length ? kHoistGridRatio * kHoistGridRatio : kHoistGridRatio;
  const std::size_t n =
      range.max > range.min ? static_cast<std::size_t>(std::ceil(std::log(range.max / range.min) / std::log(ratio))) + 1 : 1;
  std::vector<double> g;
  for (std::size_t i = 0; i < n; ++i)
    g.push_back(i + 1 == n ? range.max : range.min * std::pow(range.max / range.min, static_cast<double>(i) / static_cast<double>(n - 1)));
  return g;
}

std::size_t hoist_grid_index(const std::vector<double>& grid, double value) {
  // The exported code's search (src/export/print_c.cpp, print_st.cpp): over the midpoints
  // sqrt(g[i] g[i+1]), the first one above the value.
  std::size_t lo = 0, hi = grid.size() - 1;
  for (int it = 0; it < 32; ++it)
    if (lo < hi) {
      const std::size_t mid = (lo + hi) / 2;
      if (value < std::sqrt(grid[mid] * grid[mid + 1])) hi = mid;
      else lo = mid + 1;
    }
  return lo;
}

double HoistRange::frequency_of(double value) const {
  return by_cable_length ? Mode::from_cable_length(value, 0.0, gravity).frequency_hz() : value;
}
double HoistRange::frequency_min() const { return frequency_of(by_cable_length ? max : min); }
double HoistRange::frequency_max() const { return frequency_of(by_cable_length ? min : max); }

FilterConfig hoisting_config(const FilterConfig& config, const HoistRange& range) {
  const char* field = range.by_cable_length ? "cable_length_range" : "frequency_range";
  const std::string given = fmt::format("{}:{}", range.min, range.max);
  if (!(range.min > 0) || !(range.max >= range.min) || !std::isfinite(range.max))
    throw InvalidArgument(field, given, "0 < MIN <= MAX (finite)",
                          fmt::format("needs 0 < MIN <= MAX (finite), got {}", given));
  if (!config.mode) validate_filter_config(config);  // names the missing mode
  const double f0 = config.mode->frequency_hz();
  const double lo = range.frequency_min(), hi = range.frequency_max();
  if (!(f0 >= lo * (1 - 1e-12) && f0 <= hi * (1 + 1e-12)))
    throw InvalidArgument(field, given, "a range holding the export's mode",
                          fmt::format("the export's mode ({:.6g} Hz) must lie in the range ({:.6g} to {:.6g} Hz)", f0,
                                      lo, hi));
  FilterConfig c = config;
  double longest = config.accel_shaper.duration();
  if (config.decel_shaper) longest = std::max(longest, config.decel_shaper->duration());
  c.max_shaper_duration_s = longest * (f0 / lo);  // Shaper::retuned scales the times by f0 / f
  return c;
}

OperatorFilter::Prepared hoisting_prepare(const OperatorFilter& filter, const FilterConfig& config, double frequency_hz) {
  if (!config.mode) validate_filter_config(config);  // names the missing mode
  const double f0 = config.mode->frequency_hz();
  std::optional<Shaper> decel;
  if (config.decel_shaper) decel = config.decel_shaper->retuned(f0, frequency_hz);
  return filter.prepare(config.accel_shaper.retuned(f0, frequency_hz), decel, config.mode->with_frequency(frequency_hz));
}

namespace {

FilterDescription describe(const FilterConfig& given, const HoistRange* range, std::string_view name,
                           std::string_view accel_label, std::string_view decel_label) {
  const FilterConfig config = range ? hoisting_config(given, *range) : given;
  // Validates exactly as the library does, digitizing each shaper once; the ring bound
  // (OperatorFilter::kMaxRingEntries) is the export's too (an InvalidArgument naming sample_period).
  const OperatorFilter filter(config);
  const OperatorFilter::Prepared& p = filter.initial_shapers();
  FilterDescription d;
  d.name = std::string(name);
  d.sample_period = config.sample_period;
  d.frequency_hz = config.mode->frequency_hz();
  d.damping = config.mode->damping();
  d.dual = filter.dual();
  d.estop = config.estop;
  d.policy = config.policy;
  d.capacity = filter.capacity_samples();
  // As OperatorFilter's constructor: the window in samples, at most the capacity; the rings as
  // src/core/step/sizes.hpp sizes them.
  d.jitter_window = std::min<std::int64_t>(static_cast<std::int64_t>(std::llround(config.jitter_window_s / config.sample_period)),
                                           static_cast<std::int64_t>(d.capacity));
  d.ring_size = step::ring_for(d.capacity, OperatorFilter::kMaxRingEntries);
  d.block = step::block_for(d.ring_size);
  // Each pipeline keeps two rings of doubles; beyond 2^20 entries (32 MiB for a dual filter) no
  // controller has the memory, and the ST index conversion would no longer be portable.
  if (d.ring_size > OperatorFilter::kMaxRingEntries)
    throw InvalidArgument("sample_period", fmt::format("{}", d.sample_period), "a ring of at most 1048576 entries",
                          fmt::format("the shapers span {} samples of {:g} s, a ring of {} entries; exported filters "
                                      "allow at most 1048576 (use a longer sample period)",
                                      d.capacity, d.sample_period, d.ring_size));
  d.dip_return_fraction = config.dip_return_fraction;
  d.max_command = command_limit(config);  // as the native filter resolves it
  d.accel = taps_of(p.accel);
  if (d.dual) d.decel = taps_of(p.decel);
  // The C++ filter's bound on the gain to a change (update_prediction_status): both pipelines'
  // sum |A|, the single-mode deceleration pipeline holding the identity tap.
  d.clamp_gain = std::max(p.accel.abs_sum(), p.decel.abs_sum());
  d.accel_label = std::string(accel_label);
  d.decel_label = std::string(decel_label);
  d.limits = config.limits;
  d.accel_shaper = config.accel_shaper;
  d.decel_shaper = config.decel_shaper;
  if (range) {
    d.hoisting = true;
    d.hoist = *range;
    // Every length of the range must digitize (a sample period too coarse for the fastest mode
    // fails here, at export, not on the controller); the ends and a grid between them.
    for (int i = 0; i <= 16; ++i) {
      const double f = d.hoist.frequency_min() + (d.hoist.frequency_max() - d.hoist.frequency_min()) * i / 16.0;
      try {
        const auto q = hoisting_prepare(filter, config, f);
        if (std::max(q.accel.max_delay(), q.decel.max_delay()) > d.capacity)
          throw InvalidArgument("max_shaper_duration_s", fmt::format("{} samples", d.capacity), "a capacity the shapers fit",
                                "the shapers exceed the capacity");
      } catch (const std::invalid_argument& e) {
        throw InvalidArgument(range->by_cable_length ? "cable_length_range" : "frequency_range",
                              fmt::format("{}:{}", range->min, range->max), "a range every mode of which digitizes",
                              fmt::format("at {:.6g} Hz the shapers cannot be digitized: {}", f, e.what()));
      }
    }
  }
  d.guard = d.dual && !d.estop && d.policy == ChangePolicy::kBalanced && config.guard;
  d.guard_reserve = config.guard_reserve;
  d.shapers = p;
  if (d.hoisting) {
    d.hoist_grid = hoist_grid(d.hoist);
    for (double v : d.hoist_grid) d.hoist_tables.push_back(hoisting_prepare(filter, config, d.hoist.frequency_of(v)));
  }
  d.bench = make_bench(filter, d);
  check_not_reserved(d);
  return d;
}

}  // namespace

ExportFormat export_format_from_name(std::string_view name) {
  if (name == "c") return ExportFormat::kC;
  if (name == "st") return ExportFormat::kStructuredText;
  if (name == "json") return ExportFormat::kJson;
  throw InvalidArgument("format", std::string(name), "c, st or json", fmt::format("'{}' is not one of c, st, json", name));
}

StTestBench st_test_bench_from_name(std::string_view name) {
  if (name == "portable") return StTestBench::kPortable;
  if (name == "tcunit") return StTestBench::kTcUnit;
  throw InvalidArgument("st_test", std::string(name), "portable or tcunit",
                        fmt::format("'{}' is not one of portable, tcunit", name));
}

std::vector<ExportedFile> export_filter(const FilterDescription& d, ExportFormat format, StTestBench st_bench) {
  // The float variant is the C export's (a single-precision FPU); ST and JSON are double only.
  if (d.single_precision && format != ExportFormat::kC)
    throw InvalidArgument("single_precision", "true", "false with the ST and JSON exports",
                          "float precision is for the C export only (ST and JSON are double)");
  switch (format) {
    case ExportFormat::kC:
      return {{d.name + ".h", detail::print_c_header(d)},
              {d.name + ".c", detail::print_c_source(d)},
              {d.name + "_test.c", detail::print_c_bench(d)}};
    case ExportFormat::kStructuredText:
      detail::check_st_literals(d);
      return {{d.name + ".st", detail::print_st(d)},
              {d.name + ".xml", detail::print_plcopen_xml(d)},
              st_bench == StTestBench::kTcUnit ? ExportedFile{"FB_" + d.name + "_Test.st", detail::print_st_bench(d, true)}
                                               : ExportedFile{d.name + "_test.st", detail::print_st_bench(d)}};
    case ExportFormat::kJson:
      return {{d.name + ".json", detail::print_json(d)}};
  }
  throw InvalidArgument("format", std::to_string(static_cast<int>(format)), "c, st or json", "export: unknown format");
}

}  // namespace inshape

namespace inshape::detail {

std::string describe_text(const FilterDescription& d, const char* p) {
  const char* policy = d.policy == ChangePolicy::kBalanced ? "balanced (default)" : "paper (seed Section IV-A)";
  std::string s;
  s += fmt::format("{}Mode: {:.12g} Hz, damping {:.6g}; sample period Ts = {:.12g} s.\n", p, d.frequency_hz, d.damping,
                   d.sample_period);
  s += fmt::format("{}Acceleration shaper: {} ({} taps, longest delay {} samples).\n", p,
                   d.accel_label.empty() ? "impulses" : d.accel_label, d.accel.amplitude.size(),
                   d.accel.delay.empty() ? 0u : *std::max_element(d.accel.delay.begin(), d.accel.delay.end()));
  if (d.estop)
    s += fmt::format("{}Deceleration: unshaped (E-stop); change policy {}.\n", p, policy);
  else if (d.dual)
    s += fmt::format("{}Deceleration shaper: {} ({} taps); change policy {}.\n", p,
                     d.decel_label.empty() ? "impulses" : d.decel_label, d.decel.amplitude.size(), policy);
  else
    s += fmt::format("{}Single mode: every change goes through the acceleration shaper.\n", p);
  if (d.dual && d.policy == ChangePolicy::kBalanced)
    s += fmt::format("{}Jitter window {} samples, dip return fraction {:.6g}.\n", p, d.jitter_window, d.dip_return_fraction);
  s += fmt::format("{}Capacity {} samples, ring {} samples.\n", p, d.capacity, d.ring_size);
  return s;
}

}  // namespace inshape::detail
