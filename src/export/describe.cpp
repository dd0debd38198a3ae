// The one description of a configured operator filter that every export printer reads.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <set>
#include <stdexcept>

#include <fmt/format.h>

#include "export/printers.hpp"
#include "inshape/filter_export.hpp"
#include "inshape/filter.hpp"

namespace inshape {

namespace {

TapTable taps_of(const DigitalShaper& s) {
  TapTable t;
  for (std::size_t i = 0; i < s.taps(); ++i) {
    t.amplitude.push_back(s.amplitude(i));
    t.delay.push_back(s.delay(i));
  }
  t.moment = s.moment();  // the value the C++ filter uses, bit for bit
  return t;
}

void check_name(std::string_view name) {
  bool ok = !name.empty() && name.size() <= 40 && std::isalpha(static_cast<unsigned char>(name[0]));
  for (char c : name) ok = ok && (std::isalnum(static_cast<unsigned char>(c)) || c == '_');
  // ST identifiers may not contain "__" or end with "_" (IEC 61131-3 6.1.2).
  ok = ok && name.find("__") == std::string_view::npos && name.back() != '_';
  if (!ok)
    throw std::invalid_argument(fmt::format("--name: '{}' is not usable as a C and Structured Text identifier "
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
  std::string text = detail::print_st(probe) + detail::print_st_bench(probe);
  std::set<std::string> used = {"WHILE", "REPEAT", "UNTIL", "CASE", "EXIT", "RETURN", "FUNCTION", "TYPE", "STRUCT",
                                "METHOD", "INTERFACE", "PROPERTY", "THIS", "SUPER", "REAL", "INT", "SINT", "UINT",
                                "UDINT", "ULINT", "WORD", "BYTE", "LWORD", "STRING", "TIME", "POINTER", "REFERENCE"};
  std::string word;
  bool comment = false;
  for (std::size_t i = 0; i <= text.size(); ++i) {
    const char c = i < text.size() ? text[i] : ' ';
    if (!comment && c == '(' && i + 1 < text.size() && text[i + 1] == '*') comment = true;
    if (comment) {
      if (c == ')' && i > 0 && text[i - 1] == '*') comment = false;
      continue;
    }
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
    throw std::invalid_argument(fmt::format("--name: '{}' is a Structured Text keyword or a name the generated block "
                                            "uses (ST ignores case); choose another, e.g. '{}_Filter'",
                                            d.name, d.name));
}

TestBench make_bench(const FilterConfig& config, const FilterDescription& d) {
  const auto c = static_cast<std::int64_t>(d.capacity);
  const std::int64_t step = std::max<std::int64_t>(1, c / 8);
  TestBench b;
  b.segments = {{0.0, 5, false},   {0.25, step, false}, {0.5, step, false},   {0.75, step, false},
                {1.0, 2 * c, true}, {0.0, c + 10, false}, {-0.6, c, true},     {0.6, c, false},
                {0.0, c / 2 + 1, false}, {0.3, std::max<std::int64_t>(2, c / 10), false}, {0.0, c + 10, false}};
  OperatorFilter f(config);
  for (const auto& s : b.segments) b.samples += s.samples;
  const std::int64_t every = std::max<std::int64_t>(1, (b.samples + 399) / 400);
  FilterOutput o;
  std::int64_t k = 0;
  for (const auto& s : b.segments)
    for (std::int64_t i = 0; i < s.samples; ++i, ++k) {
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
  if (config.limits.clamp || std::isfinite(config.limits.max_velocity) || std::isfinite(config.limits.max_acceleration))
    throw std::invalid_argument("export: drive limits are not exported (the drive clamps); leave them unset");
  const OperatorFilter filter(config);  // validates exactly as the library does
  const OperatorFilter::Prepared p = filter.prepare(config.accel_shaper, config.decel_shaper, config.mode);
  FilterDescription d;
  d.name = std::string(name);
  d.sample_period = config.sample_period;
  d.frequency_hz = config.mode.frequency_hz();
  d.damping = config.mode.damping();
  d.dual = filter.dual();
  d.estop = config.estop;
  d.policy = config.policy;
  d.capacity = filter.capacity_samples();
  // As OperatorFilter's constructor: the window in samples, at most the capacity; the ring a power
  // of two >= capacity + 2.
  d.jitter_window = std::min<std::int64_t>(static_cast<std::int64_t>(std::llround(config.jitter_window_s / config.sample_period)),
                                           static_cast<std::int64_t>(d.capacity));
  d.ring_size = 1;
  while (d.ring_size < d.capacity + 2) d.ring_size *= 2;
  // Each pipeline keeps two rings of doubles; beyond 2^20 entries (32 MiB for a dual filter) no
  // controller has the memory, and the ST index conversion would no longer be portable.
  if (d.ring_size > (std::size_t(1) << 20))
    throw std::invalid_argument(fmt::format("--sample-time: the shapers span {} samples of {:g} s, a ring of {} entries; "
                                            "exported filters allow at most 1048576 (use a longer sample time)",
                                            d.capacity, d.sample_period, d.ring_size));
  d.dip_return_fraction = config.dip_return_fraction;
  d.max_command = config.max_command;
  d.accel = taps_of(p.accel);
  if (d.dual) d.decel = taps_of(p.decel);
  d.accel_label = std::string(accel_label);
  d.decel_label = std::string(decel_label);
  d.bench = make_bench(config, d);
  check_not_reserved(d);
  return d;
}

ExportFormat export_format_from_name(std::string_view name) {
  if (name == "c") return ExportFormat::kC;
  if (name == "st") return ExportFormat::kStructuredText;
  if (name == "json") return ExportFormat::kJson;
  throw std::invalid_argument(fmt::format("--format: '{}' is not one of c, st, json", name));
}

std::vector<ExportedFile> export_filter(const FilterDescription& d, ExportFormat format) {
  switch (format) {
    case ExportFormat::kC:
      return {{d.name + ".h", detail::print_c_header(d)},
              {d.name + ".c", detail::print_c_source(d)},
              {d.name + "_test.c", detail::print_c_bench(d)}};
    case ExportFormat::kStructuredText:
      return {{d.name + ".st", detail::print_st(d)},
              {d.name + ".xml", detail::print_plcopen_xml(d)},
              {d.name + "_test.st", detail::print_st_bench(d)}};
    case ExportFormat::kJson:
      return {{d.name + ".json", detail::print_json(d)}};
  }
  throw std::invalid_argument("export: unknown format");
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
