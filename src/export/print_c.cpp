// inshape export --format c: NAME.h / NAME.c, C99, fixed-size arrays, no allocation, no library.
//
// The step is not written here: NAME.h carries the state layout of src/core/step/filter_state.h and NAME.c
// the text of src/core/step/filter_step.h and its parts step_*.h, exactly as the native OperatorFilter compiles them (embedded at
// build time, cmake/embed_step.cmake). This printer adds only what a configuration fixes: the
// constants (the isf_config), the digitized shapers as tables (for hoisting, one per point of the
// retune grid), and the API shell (NAME_init, NAME_step, ...). So the C gives the native filter's
// numbers bit for bit with IEEE doubles and no FMA contraction (C99 mode's default in GCC), and a
// change to the step reaches the C without touching this file (tests/test_export_c.cpp runs both).
#include <cmath>
#include <map>
#include <stdexcept>
#include <string_view>
#include <string>

#include <fmt/format.h>

#include "export/cost_model.hpp"
#include "export/printers.hpp"
#include "export/text.hpp"
#include "core/step/native.hpp"

namespace inshape::detail {

namespace {

#include "step_text.inc"

std::string c_bool(bool b) { return b ? "true" : "false"; }

// The C type of the step's isf_real (filter_state.h): float for `export --precision float`.
const char* real_type(const FilterDescription& d) { return d.single_precision ? "float" : "double"; }

// The step's text for a float export: its real literals single precision (0.5 -> 0.5f), so that
// isf_real arithmetic stays in the FPU's float (C promotes float op double-literal to double: a
// soft-float call on a Cortex-M4F). Every literal of the step is exact in float or a tolerance
// (filter_step.h's slacks are defined wider for float), and where it meets a double (the position,
// the prefix sums) it promotes exactly. Comments are left as they are.
std::string float_literals(std::string_view code) {
  std::string out;
  out.reserve(code.size() + code.size() / 50);
  const auto digit = [](char ch) { return ch >= '0' && ch <= '9'; };
  const auto ident = [&](char ch) { return digit(ch) || ch == '_' || std::isalpha(static_cast<unsigned char>(ch)); };
  for (std::size_t i = 0; i < code.size();) {
    if (code.compare(i, 2, "/*") == 0) {
      const std::size_t e = code.find("*/", i + 2);
      const std::size_t end = e == std::string_view::npos ? code.size() : e + 2;
      out.append(code.substr(i, end - i));
      i = end;
    } else if (digit(code[i]) && (i == 0 || !ident(code[i - 1]))) {
      std::size_t j = i;
      while (j < code.size() && digit(code[j])) ++j;
      bool real = false;
      if (j < code.size() && code[j] == '.') {
        real = true;
        for (++j; j < code.size() && digit(code[j]);) ++j;
      }
      if (j < code.size() && (code[j] == 'e' || code[j] == 'E')) {
        real = true;
        ++j;
        if (j < code.size() && (code[j] == '+' || code[j] == '-')) ++j;
        while (j < code.size() && digit(code[j])) ++j;
      }
      out.append(code.substr(i, j - i));
      if (real) out += 'f';
      i = j;
    } else if (ident(code[i])) {
      std::size_t j = i;
      while (j < code.size() && ident(code[j])) ++j;
      out.append(code.substr(i, j - i));
      i = j;
    } else {
      out += code[i++];
    }
  }
  return out;
}

// The largest tap count any shaper of this export has (its state's shaper slots hold that many).
std::size_t max_taps(const FilterDescription& d) {
  std::size_t t = std::max(d.shapers.accel.taps(), d.shapers.decel.taps());
  for (const auto& p : d.hoist_tables) t = std::max({t, p.accel.taps(), p.decel.taps()});
  return t;
}

// A shaper as the step's isf_shaper initializer, its arrays padded to `taps` slots.
std::string c_shaper(const DigitalShaper& ds, std::size_t taps) {
  const step::isf_shaper h = step::to_step(ds);
  std::string amp, delay, sd, ss;
  for (std::size_t j = 0; j < taps; ++j) {
    const bool in = j < static_cast<std::size_t>(h.taps);
    amp += j ? ", " : "";
    amp += c_real(in ? h.amp[j] : 0.0);
    delay += fmt::format("{}{}", j ? ", " : "", in ? h.delay[j] : 0);
    const bool st = j < static_cast<std::size_t>(h.steps);
    sd += fmt::format("{}{}", j ? ", " : "", st ? h.step_delay[j] : 0);
    ss += j ? ", " : "";
    ss += c_real(st ? h.step_sum[j] : 0.0);
  }
  return fmt::format("{{{}, {{{}}}, {{{}}}, {}, {}, {}, {}, {}, {}, {{{}}}, {{{}}}}}", h.taps, amp, delay, c_real(h.moment),
                     c_real(h.abs_sum), c_real(h.pmax), c_real(h.pmin), h.max_delay, h.steps, sd, ss);
}

// The state text for the header: the step's types renamed NAME_isf_* (two exports in one program
// do not clash), their shaper slots and rings sized for this configuration.
std::string header_state(const FilterDescription& d) {
  std::string t = kStepState;
  const std::string real = real_type(d);  // the rings as the C type, which says what they cost
  t = subst(t, {{"ISF_RING(u);", real + " u[@N@_RING];"},
                {"ISF_SUMS(p);", "double p[@N@_RING];"},
                {"ISF_RING(fut);", real + " fut[@N@_GUARD_RING];"},
                {"ISF_BLOCKS(fut_add);", real + " fut_add[@N@_GUARD_BLOCKS];"},
                {"ISF_BLOCKS(fut_lo);", real + " fut_lo[@N@_GUARD_BLOCKS];"},
                {"ISF_BLOCKS(fut_hi);", real + " fut_hi[@N@_GUARD_BLOCKS];"},
                {"typedef ISF_REAL isf_real;", "typedef " + real + " isf_real;"},
                {"ISF_MAX_TAPS", "@N@_MAX_TAPS"},
                {"ISF_FILTER_STATE_H", "@N@_ISF_STATE_H"},
                {"isf_", "@N@_isf_"}});
  // The file's own comment says how it is embedded; the export's header says what it is.
  const std::size_t body = t.find("#ifndef");
  return "/* The state: src/core/step/filter_state.h of inshape, renamed. */\n" + t.substr(body);
}

// sizeof(NAME_state), from the state's own text (filter_state.h) with this export's array sizes and
// the C layout rules of the ABIs that align 8-byte types to 8 (AAPCS on Cortex-M, x86-64): each
// field at a multiple of its alignment, a struct padded to its largest. NAME.c checks it there.
// The text is read by hand, not with <regex>: std::regex put 27 kB of code (15 kB gzipped) into the
// web module, which exports C too (docs/performance.md, "Web module size"). The state is written in
// the step's C subset (filter_state.h says so): `typedef struct NAME { FIELDS } NAME;`, one field
// per statement, `TYPE NAME;`, `TYPE NAME[ISF_MAX_TAPS];`, `ISF_RING(NAME);` or `ISF_BLOCKS(NAME);`.
std::size_t state_bytes(const FilterDescription& d, std::string_view type = "isf_state") {
  const std::size_t ring = d.ring_size, guard_ring = d.guard ? d.ring_size : 1;
  const std::size_t guard_blocks = d.guard ? d.ring_size / d.block : 1, taps = max_taps(d);
  struct Layout {
    std::size_t size = 0, align = 1;
  };
  const std::size_t real = d.single_precision ? 4 : 8;
  std::map<std::string, Layout, std::less<>> types = {{"bool", {1, 1}},    {"int32_t", {4, 4}}, {"uint32_t", {4, 4}},
                                                      {"int64_t", {8, 8}}, {"double", {8, 8}},  {"isf_real", {real, real}}};
  const std::string_view text = kStepState;
  const auto type_of = [&](std::string_view name) -> const Layout& {
    const auto t = types.find(name);
    if (t == types.end()) throw std::logic_error(fmt::format("filter_state.h: unknown field type '{}'", name));
    return t->second;
  };
  const auto trim = [](std::string_view v) {
    const std::size_t a = v.find_first_not_of(" \t\n");
    return a == std::string_view::npos ? std::string_view{} : v.substr(a, v.find_last_not_of(" \t\n") - a + 1);
  };
  constexpr std::string_view kOpen = "typedef struct ";
  for (std::size_t at = text.find(kOpen); at != std::string_view::npos; at = text.find(kOpen, at)) {
    const std::size_t brace = text.find('{', at), close = text.find('}', brace);
    const std::size_t semi = text.find(';', close);
    if (brace == std::string_view::npos || close == std::string_view::npos || semi == std::string_view::npos)
      throw std::logic_error("filter_state.h: an unterminated typedef struct");
    std::string body;  // the fields, comments removed
    for (std::size_t i = brace + 1; i < close;) {
      if (text.compare(i, 2, "/*") == 0) {
        const std::size_t end = text.find("*/", i + 2);
        i = end == std::string_view::npos || end > close ? close : end + 2;
      } else {
        body += text[i++];
      }
    }
    Layout l;
    for (std::size_t i = 0; i < body.size();) {
      std::size_t e = body.find(';', i);
      if (e == std::string::npos) e = body.size();
      const std::string_view f = trim(std::string_view(body).substr(i, e - i));
      i = e + 1;
      if (f.empty()) continue;
      Layout t;
      std::size_t n = 1;
      if (f.starts_with("ISF_SUMS(")) {
        t = type_of("double");
        n = ring;
      } else if (f.starts_with("ISF_RING(") || f.starts_with("ISF_BLOCKS(")) {
        t = type_of("isf_real");
        n = f.starts_with("ISF_BLOCKS(") ? guard_blocks : f == "ISF_RING(fut)" ? guard_ring : ring;
      } else {
        const std::size_t space = f.find(' ');
        if (space == std::string_view::npos) throw std::logic_error(fmt::format("filter_state.h: field '{}'", f));
        t = type_of(f.substr(0, space));
        if (f.ends_with("[ISF_MAX_TAPS]")) n = taps;
      }
      l.size = (l.size + t.align - 1) / t.align * t.align + n * t.size;
      l.align = std::max(l.align, t.align);
    }
    l.size = (l.size + l.align - 1) / l.align * l.align;
    types[std::string(trim(text.substr(close + 1, semi - close - 1)))] = l;
    at = semi;
  }
  return type_of(type).size;
}

// What the state's bytes are (the header's RAM line): the rings, the guard's ring and blocks, the rest.
std::string ram_detail(const FilterDescription& d) {
  const std::size_t ring = d.ring_size, blocks = d.guard ? d.ring_size / d.block : 1;
  const std::size_t guard_ring = d.guard ? d.ring_size : 1, real = d.single_precision ? 4 : 8;
  const std::size_t rings = 2 * ring * (real + 8) + (guard_ring + 3 * blocks) * real;
  const std::string guard = d.guard ? fmt::format(", the guard's {} + {} {}s", d.ring_size, 3 * blocks, real_type(d))
                                    : std::string();
  if (!d.single_precision)
    return fmt::format("the rings 4 x {} doubles{}, the rest {} B", d.ring_size, guard, state_bytes(d) - rings);
  return fmt::format("the rings 2 x {} floats (U) + 2 x {} doubles (prefix sums){}, the rest {} B", d.ring_size,
                     d.ring_size, guard, state_bytes(d) - rings);
}

std::string status_bits(const FilterDescription& d) {
  std::string s = "#define @N@_STATUS_OK 0u\n";
  s += "#define @N@_STATUS_VELOCITY_LIMIT 1u      /* |velocity| above the limit (clamped with clamping) */\n"
       "#define @N@_STATUS_ACCELERATION_LIMIT 2u  /* the change above max acceleration x Ts (clamped with clamping) */\n"
       "#define @N@_STATUS_INVALID_COMMAND 4u     /* NaN/inf command: the previous command was held */\n"
       "#define @N@_STATUS_RETUNE_PENDING 8u      /* a retune waits for the switch in flight to finish */\n";
  if (d.hoisting) s += "#define @N@_STATUS_RETUNE_REJECTED 16u /* set_*: outside the range or NaN; tuning unchanged */\n";
  s += fmt::format("#define @N@_STATUS_COMMAND_OUT_OF_RANGE 64u /* |command| > {:g}: the previous command was held */\n",
                   d.max_command);
  s += "#define @N@_STATUS_PREDICTION_ESTIMATE 128u /* the predicted stop is an estimate (clamping or a hold) */\n"
       "#define @N@_STATUS_DIRECTION_HELD 256u /* the maneuver invariant held the output (docs/operator-input.md) */\n";
  return s;
}

}  // namespace

std::size_t c_shaper_bytes(const FilterDescription& d) { return state_bytes(d, "isf_shaper"); }

std::string print_c_header(const FilterDescription& d) {
  const bool h = d.hoisting;
  const HoistRange& r = d.hoist;
  std::string api;
  if (h && r.by_cable_length)
    api += fmt::format("/* Retune for a cable length [m] in [{:.17g}, {:.17g}] (the hoist moved): the shapers of the nearest\n"
                       " * point of the export's grid ({} points, neighbours within {:g} % in frequency). Returns\n"
                       " * @N@_STATUS_OK, @N@_STATUS_RETUNE_PENDING (applied once the switch in flight ends) or\n"
                       " * @N@_STATUS_RETUNE_REJECTED (outside the range or NaN: the tuning is unchanged). A table copy:\n"
                       " * O(taps), allocation-free; same caller as @N@_step. */\n"
                       "uint32_t @N@_set_cable_length(@N@_state *s, @REAL@ length_m);\n",
                       r.min, r.max, d.hoist_grid.size(), (kHoistGridRatio - 1) * 100);
  if (h && !r.by_cable_length)
    api += fmt::format("/* Retune for a frequency [Hz] in [{:.17g}, {:.17g}]: the shapers of the nearest point of the\n"
                       " * export's grid ({} points, neighbours within {:g} %). Returns as NAME_set_cable_length. */\n"
                       "uint32_t @N@_set_frequency(@N@_state *s, @REAL@ frequency_hz);\n",
                       r.min, r.max, d.hoist_grid.size(), (kHoistGridRatio - 1) * 100);
  if (h && r.by_cable_length)
    api += "/* The same for a frequency [Hz] (the cable length of a pendulum of that frequency). */\n"
           "uint32_t @N@_set_frequency(@N@_state *s, @REAL@ frequency_hz);\n";
  if (h)
    api += "/* The frequency [Hz] of the last accepted retune (of its grid point; the export's at init). */\n"
           "@REAL@ @N@_frequency(const @N@_state *s);\n";
  return subst(R"(/* @N@.h - generated by `inshape export --format c`: an operator filter (input shaper)@KIND@, self-contained C99 (no allocation, no library).
@DESC@ *
 * Call @N@_init once, then @N@_step every Ts with the operator's velocity command; it returns
 * the shaped velocity command for the drive.@USAGE@ Not thread-safe: one state per axis, one caller.
@BUILD@ */
#ifndef @N@_H_INCLUDED
#define @N@_H_INCLUDED

#include <stdbool.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define @N@_RING @R@ /* ring buffer length (a power of two >= capacity + 2) */
#define @N@_GUARD_RING @GR@ /* the maneuver guard's ring (1 when the guard is off) */
#define @N@_GUARD_BLOCKS @GB@ /* its blocks of @BL@ samples (1 when the guard is off) */
/* RAM: sizeof(@N@_state) where 8-byte types align to 8 (Cortex-M AAPCS, x86-64; @N@.c checks it
 * there): @RAMDETAIL@. */
#define @N@_STATE_BYTES @SB@
#define @N@_CAPACITY @CAP@ /* samples: the longest delay a shaper may have */
#define @N@_SAMPLE_PERIOD @TS@ /* Ts [s] */
#define @N@_MAX_TAPS @MT@ /* taps a shaper slot holds */
@COST@/* Status bits (the C++ inshape::Status values). */
@STATUS@
@STATE@
typedef @N@_isf_state @N@_state;

void @N@_init(@N@_state *s);
/* One sample: the shaped velocity. */
@REAL@ @N@_step(@N@_state *s, @REAL@ command);
/* Integral of the shaped velocity since init [command unit x s], through the end of the last step's
 * sample: after the step of t_k, the position at t_k + Ts (inshape shape --position's x on row t_k). */
double @N@_position(const @N@_state *s);
/* Where the position comes to rest if the command is 0 from the next sample on@STOP_NOTE@. It
 * flags @N@_STATUS_PREDICTION_ESTIMATE in @N@_status when the release could not be split within
 * the guard's bound; O(taps x sqrt(ring)) while changes are in flight. */
double @N@_predicted_stop(@N@_state *s);
uint32_t @N@_status(const @N@_state *s);
@API@
#ifdef __cplusplus
}
#endif

#endif /* @N@_H_INCLUDED */
)",
               {{"@KIND@", h ? " with\n * run-time retuning for hoisting" : " for one\n * configuration"},
                {"@USAGE@", h ? " When the cable length changes, call\n"
                                " * @N@_set_cable_length (or @N@_set_frequency) before the next step: changes already made finish\n"
                                " * on their old timing, new ones use the new shapers (bumpless, as inshape's OperatorFilter::retune).\n *"
                              : ""},
                {"@STOP_NOTE@", h ? " (counting a retune\n * set since the last step)" : ""},
                {"@BUILD@",
                 d.single_precision
                     ? " * Single precision (`export --precision float`): velocities, amplitudes and the rings of U and of\n"
                       " * the guard are float, for a single-precision FPU (Cortex-M4F); the position, the prefix sums, the\n"
                       " * levels and the predicted stop are double, so they do not drift (docs/deploy.md, \"Float\": the\n"
                       " * measured difference to inshape's double filter). Build with IEEE floating point and no FMA\n"
                       " * contraction (GCC/Clang: -ffp-contract=off) for the same bits on every target.\n"
                     : " * Build with IEEE doubles and no FMA contraction (GCC/Clang: -ffp-contract=off; C99 mode is GCC's\n"
                       " * default) for the C++ filter's numbers bit for bit.\n"},
                {"@STATE@", header_state(d)},
                {"@API@", api},
                {"@STATUS@", status_bits(d)},
                {"@COST@", cost_header_text(d)},
                {"@DESC@", describe_text(d, " * ")},
                {"@R@", std::to_string(d.ring_size)},
                {"@GR@", std::to_string(d.guard ? d.ring_size : 1)},
                {"@GB@", std::to_string(d.guard ? d.ring_size / d.block : 1)},
                {"@SB@", std::to_string(state_bytes(d))},
                {"@RAMDETAIL@", ram_detail(d)},
                {"@BL@", std::to_string(d.block)},
                {"@CAP@", std::to_string(d.capacity)},
                {"@MT@", std::to_string(max_taps(d))},
                {"@TS@", c_real(d.sample_period)},
                {"@REAL@", real_type(d)},
                {"@N@", d.name}});
}

// The float export's rounding slacks (filter_step.h; float rounds at 2^-24 where double does at
// 2^-53): the guard's sum of a change's future is a sum over every change in reach (thousands while
// a jitter is in flight at 1 ms), its rounding ~sqrt(changes) x 2^-24 of the speed; the output's
// sum against it; the drive limits against a clamped value computed in float; the acceleration
// limit's change y - last_output rounds at 2^-24 of the velocities (1e-4 of max_acceleration x Ts
// at 1 ms): 4 of those keep a ramp clamped exactly at the limit from flagging.
constexpr const char* kFloatSlacks =
    "/* The step's rounding slacks for float (filter_step.h; <tgmath.h> makes its fabs fabsf on floats). */\n"
    "#define ISF_SLACK_GUARD 1e-5f\n#define ISF_SLACK_OUTPUT 1e-4f\n#define ISF_SLACK_LIMIT 1e-6f\n#define ISF_SLACK_ULPS 2.5e-7f\n"
    "/* The shaped sums centred on the level (filter_step.h, ISF_CENTER). */\n"
    "#define ISF_CENTER(level) ((isf_real)(level))\n\n";

std::string print_c_source(const FilterDescription& d) {
  const std::size_t taps = max_taps(d);
  const DriveLimits& l = d.limits;
  std::string cfg = fmt::format(
      "static const isf_config @N@_cfg = {{\n"
      "    {}, /* ts */\n    {}, /* dual */\n    {}, /* estop */\n    {}, /* balanced */\n    {}, /* guard */\n"
      "    {}, /* max_command */\n    {}, /* capacity */\n    {}, /* ring_mask */\n    {}, /* block */\n"
      "    {}, /* blocks */\n    {}, /* jitter_window */\n"
      "    {}, /* dip_return_fraction */\n    {}, /* reserve */\n    {}, /* limit_velocity */\n"
      "    {}, /* limit_acceleration */\n    {}, /* clamp */\n    {}, /* max_velocity */\n    {} /* max_acceleration */\n}};\n",
      c_real(d.sample_period), c_bool(d.dual), c_bool(d.estop), c_bool(d.policy == ChangePolicy::kBalanced),
      c_bool(d.guard), c_real(d.max_command), d.capacity, d.ring_size - 1, d.block,
      d.ring_size / d.block, d.jitter_window,
      c_real(d.dip_return_fraction), c_real(d.guard_reserve), c_bool(std::isfinite(l.max_velocity)),
      c_bool(std::isfinite(l.max_acceleration)), c_bool(l.clamp),
      c_real(std::isfinite(l.max_velocity) ? l.max_velocity : 0.0),
      c_real(std::isfinite(l.max_acceleration) ? l.max_acceleration : 0.0));
  std::string tables = "static const isf_shaper @N@_accel0 = " + c_shaper(d.shapers.accel, taps) + ";\n" +
                       "static const isf_shaper @N@_decel0 = " + c_shaper(d.shapers.decel, taps) + ";\n";
  std::string shell;
  if (d.hoisting) {
    const std::size_t n = d.hoist_grid.size();
    std::string grid, edge, ga, gd;
    for (std::size_t i = 0; i < n; ++i) {
      grid += i ? ", " : "";
      grid += c_real(d.hoist_grid[i]);
      if (i + 1 < n) {
        edge += i ? ", " : "";
        edge += c_real(std::sqrt(d.hoist_grid[i] * d.hoist_grid[i + 1]));
      }
      ga += i ? ",\n    " : "    ";
      ga += c_shaper(d.hoist_tables[i].accel, taps);
      gd += i ? ",\n    " : "    ";
      gd += c_shaper(d.hoist_tables[i].decel, taps);
    }
    if (n == 1) edge = "0.0";
    tables += fmt::format("#define @N@_GRID {}\nstatic const @REAL@ @N@_grid[{}] = {{{}}};\n"
                          "static const @REAL@ @N@_grid_edge[{}] = {{{}}}; /* geometric midpoints of neighbours */\n"
                          "static const isf_shaper @N@_grid_accel[{}] = {{\n{}}};\n"
                          "static const isf_shaper @N@_grid_decel[{}] = {{\n{}}};\n",
                          n, n, grid, std::max<std::size_t>(1, n - 1), edge, n, ga, n, gd);
    std::string gf;
    for (std::size_t i = 0; i < n; ++i) {
      gf += i ? ", " : "";
      gf += c_real(d.hoist.frequency_of(d.hoist_grid[i]));
    }
    tables += fmt::format("static const @REAL@ @N@_grid_frequency[{}] = {{{}}}; /* [Hz] of each point */\n", n, gf);
    const char* fn = d.hoist.by_cable_length ? "set_cable_length" : "set_frequency";
    const char* arg = d.hoist.by_cable_length ? "length_m" : "frequency_hz";
    shell += fmt::format(R"(
/* The grid point nearest in ratio (the same search as inshape's hoist_grid_index). */
uint32_t @N@_{0}(@N@_state *s, @REAL@ {1}) {{
  int lo = 0, hi = @N@_GRID - 1, it;
  if (!({1} >= @N@_grid[0] && {1} <= @N@_grid[@N@_GRID - 1])) return @N@_STATUS_RETUNE_REJECTED;
  for (it = 0; it < 32; ++it) {{
    if (lo < hi) {{
      const int mid = (lo + hi) / 2;
      if ({1} < @N@_grid_edge[mid]) hi = mid;
      else lo = mid + 1;
    }}
  }}
  s->pending_accel = @N@_grid_accel[lo];
  s->pending_decel = @N@_grid_decel[lo];
  s->pending = true;
  s->tuned = @N@_grid_frequency[lo];
  return s->busy ? @N@_STATUS_RETUNE_PENDING : @N@_STATUS_OK;
}}

@REAL@ @N@_frequency(const @N@_state *s) {{ return s->tuned; }}
)",
                         fn, arg);
    if (d.hoist.by_cable_length)
      shell += fmt::format(R"(
/* A frequency [Hz] as the cable length of the pendulum (L = g / (2 pi f)^2, g = {0}). */
uint32_t @N@_set_frequency(@N@_state *s, @REAL@ frequency_hz) {{
  const @REAL@ w = 2.0@F@ * 3.141592653589793@F@ * frequency_hz;
  if (!(frequency_hz > 0.0@F@)) return @N@_STATUS_RETUNE_REJECTED;
  return @N@_set_cable_length(s, {0}@F@ / (w * w));
}}
)",
                           c_real(d.hoist.gravity));
  }
  return subst(R"C(/* @N@.c - generated by `inshape export --format c` (see @N@.h). The functions below the
 * configuration are src/core/step/filter_step.h and step_*.h of inshape, unchanged@FLOATNOTE@: the step the C++
 * filter runs. */
#include <@MATH@>

#include "@N@.h"

#if defined(__ARM_EABI__) || defined(__x86_64__)
/* @N@_STATE_BYTES is right here (a negative array size otherwise). */
typedef char @N@_state_bytes_check[sizeof(@N@_state) == @N@_STATE_BYTES ? 1 : -1];
#endif

#if defined(__FAST_MATH__) || (defined(__FINITE_MATH_ONLY__) && __FINITE_MATH_ONLY__)
#error "@N@.c needs IEEE floating point: build it without -ffast-math / -ffinite-math-only (they remove the NaN guard and the compensated position sum)"
#endif

typedef @N@_isf_real isf_real;
typedef @N@_isf_shaper isf_shaper;
typedef @N@_isf_pipe isf_pipe;
typedef @N@_isf_config isf_config;
typedef @N@_isf_state isf_state;

@SLACK@/* The configuration. */
@CFG@
/* The digitized shapers (taps, then the step response as steps). */
@TABLES@
@TUNED@
/* ---- src/core/step/filter_step.h, step_rings.h, step_split.h, step_guard.h, step_update.h, step_predict.h ---- */
@STEP@
/* ---- the API ---- */
void @N@_init(@N@_state *s) {
  s->accel.active = @N@_accel0;
  s->decel.active = @N@_decel0;
  s->pending = false;
  isf_reset(s, &@N@_cfg);@INIT_TUNED@
}

@REAL@ @N@_step(@N@_state *s, @REAL@ command) { return isf_step(s, &@N@_cfg, command); }

double @N@_position(const @N@_state *s) { return s->position + s->position_comp; }

double @N@_predicted_stop(@N@_state *s) {
  const double p = isf_predicted_stop(s, &@N@_cfg);
  s->status |= s->prediction_status;
  return p;
}

uint32_t @N@_status(const @N@_state *s) { return s->status; }
@SHELL@)C",
               {{"@CFG@", cfg},
                {"@TABLES@", tables},
                {"@TUNED@", ""},
                {"@INIT_TUNED@", d.hoisting ? "\n  s->tuned = " + c_real(d.frequency_hz) + ";" : ""},
                {"@STEP@", d.single_precision ? float_literals(kStepCode) : std::string(kStepCode)},
                {"@SHELL@", shell},
                {"@MATH@", d.single_precision ? "tgmath.h" : "math.h"},
                {"@FLOATNOTE@", d.single_precision ? " but for their real literals,\n * single precision here (0.5f)" : ""},
                {"@SLACK@", d.single_precision ? kFloatSlacks : ""},
                {"@REAL@", real_type(d)},
                {"@F@", d.single_precision ? "f" : ""},
                {"@N@", d.name}});
}

std::string print_c_bench(const FilterDescription& d) {
  const TestBench& b = d.bench;
  std::string segs, ks, vs, xs, ss;
  for (const auto& g : b.segments)
    segs += fmt::format("    {{{}, {}, {}}},\n", c_real(g.level), g.samples, g.jitter ? 1 : 0);
  for (std::size_t i = 0; i < b.check_sample.size(); ++i) {
    const char* sep = i ? ", " : "";
    ks += fmt::format("{}{}", sep, b.check_sample[i]);
    vs += sep;
    vs += c_real(b.velocity[i]);
    xs += sep;
    xs += c_real(b.position[i]);
    ss += sep;
    ss += c_real(b.predicted_stop[i]);
  }
  std::string retunes, rvar, rcall;
  if (!b.retunes.empty()) {
    std::string rs, rv;
    for (std::size_t i = 0; i < b.retunes.size(); ++i) {
      rs += fmt::format("{}{}", i ? ", " : "", b.retunes[i].sample);
      if (i) rv += ", ";
      rv += c_real(b.retunes[i].value);
    }
    const std::string n = std::to_string(b.retunes.size());
    retunes = "/* Hoisting: before these samples the bench retunes (" +
              std::string(d.hoist.by_cable_length ? "cable length [m]" : "frequency [Hz]") + "). */\n" +
              "static const long retune_sample[" + n + "] = {" + rs + "};\nstatic const double retune_value[" + n +
              "] = {" + rv + "};\n";
    rvar = ", r = 0";
    rcall = fmt::format("      while (r < {} && retune_sample[r] == k) {}(&s, retune_value[r++]);\n", n,
                        d.name + (d.hoist.by_cable_length ? "_set_cable_length" : "_set_frequency"));
  }
  return subst(R"(/* @N@_test.c - generated by `inshape export --format c`: the test bench of @N@.c. Runs a
 * realistic operator trace (joystick steps, hold with jitter, stop, reverse, jog) and compares the
 * output with inshape's C++ OperatorFilter at @NC@ checkpoints (relative to max(1, |x|), @TOL@@TOLNOTE@).
 * Build and run: cc -std=c99 -O2 @N@.c @N@_test.c -lm -o @N@_test && ./@N@_test */
#include <math.h>
#include <stdio.h>

#include "@N@.h"

struct segment {
  double level;
  long samples;
  int jitter; /* + 0.01 when k % 7 == 3, - 0.01 when k % 11 == 5 */
};
static const struct segment segments[] = {
@SEGS@};
static const long check_sample[@NC@] = {@KS@};
static const double check_velocity[@NC@] = {@VS@};
static const double check_position[@NC@] = {@XS@};
static const double check_stop[@NC@] = {@SS@};
@RETUNES@
static int differs(double got, double want) { return !(fabs(got - want) <= @TOL@ * (fabs(want) > 1.0 ? fabs(want) : 1.0)); }

int main(void) {
  static @N@_state s;
  long k = 0, failures = 0;
  size_t seg, c = 0@RVAR@;
  @N@_init(&s);
  for (seg = 0; seg < sizeof segments / sizeof segments[0]; ++seg) {
    long i;
    for (i = 0; i < segments[seg].samples; ++i, ++k) {
      double u = segments[seg].level, v;
      if (segments[seg].jitter) {
        if (k % 7 == 3) u += 0.01;
        if (k % 11 == 5) u -= 0.01;
      }
@RCALL@      v = @N@_step(&s, u);
      if (c < @NC@ && check_sample[c] == k) {
        if (differs(v, check_velocity[c]) || differs(@N@_position(&s), check_position[c]) ||
            differs(@N@_predicted_stop(&s), check_stop[c])) {
          if (failures < 10)
            printf("sample %ld: velocity %.17g (expected %.17g), position %.17g (%.17g), predicted stop %.17g (%.17g)\n",
                   k, v, check_velocity[c], @N@_position(&s), check_position[c], @N@_predicted_stop(&s), check_stop[c]);
          ++failures;
        }
        ++c;
      }
    }
  }
  if (c != @NC@) {
    printf("@N@_test: only %lu of @NC@ checkpoints reached\n", (unsigned long)c);
    return 1;
  }
  printf("@N@_test: %ld samples, %lu checkpoints, %ld mismatches\n", k, (unsigned long)c, failures);
  return failures ? 1 : 0;
}
)",
               {{"@TOL@", d.single_precision ? "1e-4" : "1e-9"},
                {"@TOLNOTE@", d.single_precision ? ": a float filter against the double one, docs/deploy.md" : ""},
                {"@RETUNES@", retunes}, {"@RVAR@", rvar}, {"@RCALL@", rcall}, {"@SEGS@", segs}, {"@KS@", ks}, {"@VS@", vs}, {"@XS@", xs}, {"@SS@", ss},
                {"@NC@", std::to_string(b.check_sample.size())}, {"@N@", d.name}});
}

}  // namespace inshape::detail
