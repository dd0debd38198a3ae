// inshape export --format st: an IEC 61131-3 Structured Text FUNCTION_BLOCK, and the same block in a
// PLCopen TC6 XML project file.
//
// The body is not written here: it is inshape's real-time step (src/core/step/filter_step.h), translated at
// build time by scripts/step_to_st.py (every call expanded inline, the state flattened into block
// variables, loops that never run a single iteration). This printer adds the interface, the
// configuration's constants and shaper tables, and the shell (reset, the hoisting retune from the
// grid tables). Portable subset (tests/python/st_check.py checks every generated file against it): one
// FUNCTION_BLOCK, VAR_INPUT / VAR_OUTPUT / VAR / VAR CONSTANT, types LREAL, BOOL, DWORD, DINT, LINT
// and ARRAY[0..N] OF them, assignments, IF/ELSIF/ELSE, FOR, the standard functions ABS, MAX, MIN,
// LIMIT and the *_TO_* conversions. No pointers, no methods, no RETURN, no WHILE/EXIT, no real
// literal beyond single precision's range (check_st_literals refuses an export that would need one:
// MatIEC rejects it), no loop that depends on a single pass (MatIEC runs `FOR J := a TO a` zero
// times); scripts/plc-check compiles every block with MatIEC.
#include <algorithm>
#include <cctype>
#include <cfloat>
#include <cmath>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include "export/printers.hpp"
#include "export/text.hpp"
#include "core/step/native.hpp"
#include "inshape/error.hpp"

namespace inshape::detail {

namespace {

#include "step_st.inc"

// The block's retune input starts at the export's value (so an unwired input never retunes).
double hoist_initial(const FilterDescription& d) {
  const HoistRange& hr = d.hoist;
  if (!hr.by_cable_length) return d.frequency_hz;
  return hr.initial > 0 ? hr.initial : hr.gravity / std::pow(2.0 * 3.141592653589793 * d.frequency_hz, 2);
}

std::string st_bool(bool b) { return b ? "TRUE" : "FALSE"; }

template <class T, class F>
std::string st_list(const std::vector<T>& v, F f) {
  std::string s;
  for (std::size_t i = 0; i < v.size(); ++i) {
    s += i ? ", " : "";
    s += f(v[i]);
  }
  return s;
}

std::size_t st_max_taps(const FilterDescription& d) {
  std::size_t t = std::max(d.shapers.accel.taps(), d.shapers.decel.taps());
  for (const auto& p : d.hoist_tables) t = std::max({t, p.accel.taps(), p.decel.taps()});
  return t;
}

// The fields of a set of shapers (one, or one per grid point) as constant arrays PREFIX_FIELD, each
// shaper's taps in `taps` slots (ARRAY[0..n * taps - 1]; a scalar field ARRAY[0..n - 1]).
std::string st_shapers(const std::string& prefix, const std::vector<DigitalShaper>& ds, std::size_t taps) {
  std::vector<double> amp, ss, moment, abs_sum, pmax, pmin;
  std::vector<long> delay, sd, ntaps, max_delay, steps;
  for (const DigitalShaper& d : ds) {
    const step::isf_shaper h = step::to_step(d);
    for (std::size_t j = 0; j < taps; ++j) {
      const bool in = j < static_cast<std::size_t>(h.taps), st = j < static_cast<std::size_t>(h.steps);
      amp.push_back(in ? h.amp[j] : 0.0);
      delay.push_back(in ? h.delay[j] : 0);
      sd.push_back(st ? h.step_delay[j] : 0);
      ss.push_back(st ? h.step_sum[j] : 0.0);
    }
    ntaps.push_back(h.taps), moment.push_back(h.moment), abs_sum.push_back(h.abs_sum), pmax.push_back(h.pmax);
    pmin.push_back(h.pmin), max_delay.push_back(h.max_delay), steps.push_back(h.steps);
  }
  const auto reals = [](const std::vector<double>& v) { return st_list(v, [](double x) { return st_real(x); }); };
  const auto ints = [](const std::vector<long>& v) { return st_list(v, [](long x) { return std::to_string(x); }); };
  const std::size_t n = ds.size(), nt = n * taps - 1;
  std::string s;
  s += fmt::format("  {}_AMP : ARRAY[0..{}] OF LREAL := [{}];\n", prefix, nt, reals(amp));
  s += fmt::format("  {}_DELAY : ARRAY[0..{}] OF DINT := [{}];\n", prefix, nt, ints(delay));
  s += fmt::format("  {}_STEP_DELAY : ARRAY[0..{}] OF DINT := [{}];\n", prefix, nt, ints(sd));
  s += fmt::format("  {}_STEP_SUM : ARRAY[0..{}] OF LREAL := [{}];\n", prefix, nt, reals(ss));
  for (const auto& [f, v] : {std::pair{"MOMENT", &moment}, {"ABS_SUM", &abs_sum}, {"PMAX", &pmax}, {"PMIN", &pmin}})
    s += fmt::format("  {}_{} : ARRAY[0..{}] OF LREAL := [{}];\n", prefix, f, n - 1, reals(*v));
  for (const auto& [f, v] : {std::pair{"TAPS", &ntaps}, {"MAX_DELAY", &max_delay}, {"STEPS", &steps}})
    s += fmt::format("  {}_{} : ARRAY[0..{}] OF DINT := [{}];\n", prefix, f, n - 1, ints(*v));
  return s;
}

// Copy shaper `index` (an ST expression) of the constant set PREFIX into the state's slot SLOT
// (S_ACCEL_ACTIVE, S_PENDING_DECEL, ...). Loops of MAX_TAPS + 1 > 1 iterations (no single-iteration FOR).
std::string st_load(const std::string& slot, const std::string& prefix, const std::string& index, std::size_t taps,
                    const std::string& ind) {
  std::string s;
  s += fmt::format("{0}FOR SHELL_J := 0 TO {1} DO\n{0}  IF SHELL_J < {1} THEN\n", ind, taps);
  for (const char* f : {"AMP", "DELAY", "STEP_DELAY", "STEP_SUM"})
    s += fmt::format("{0}    {1}_{2}[SHELL_J] := {3}_{2}[{4} * {5} + SHELL_J];\n", ind, slot, f, prefix, index, taps);
  s += fmt::format("{0}  END_IF;\n{0}END_FOR;\n", ind);
  for (const char* f : {"MOMENT", "ABS_SUM", "PMAX", "PMIN", "TAPS", "MAX_DELAY", "STEPS"})
    s += fmt::format("{0}{1}_{2} := {3}_{2}[{4}];\n", ind, slot, f, prefix, index);
  return s;
}

// A REAL literal every compiler reads as its double: 0 or a magnitude in single precision's normal
// range. MatIEC (Beremiz, OpenPLC) parses real literals with strtof and rejects one out of its
// range (a "Data type mismatch"); inside it, the C it generates keeps the literal's text.
bool st_literal_fits(double v) {
  const double a = std::fabs(v);
  return a == 0.0 || (a >= static_cast<double>(FLT_MIN) && a <= static_cast<double>(FLT_MAX));
}

// The real literals of ST text (outside (* comments *) and 'strings'), in order.
std::vector<std::pair<std::string, double>> st_real_literals(const std::string& t) {
  std::vector<std::pair<std::string, double>> out;
  const auto digit = [&](std::size_t i) { return i < t.size() && t[i] >= '0' && t[i] <= '9'; };
  const auto word = [&](std::size_t i) {
    return i < t.size() && (std::isalnum(static_cast<unsigned char>(t[i])) || t[i] == '_' || t[i] == '#');
  };
  std::size_t i = 0;
  while (i < t.size()) {
    if (t.compare(i, 2, "(*") == 0) {
      const std::size_t e = t.find("*)", i + 2);
      i = e == std::string::npos ? t.size() : e + 2;
    } else if (t[i] == '\'') {
      const std::size_t e = t.find('\'', i + 1);
      i = e == std::string::npos ? t.size() : e + 1;
    } else if (digit(i) && (i == 0 || !word(i - 1))) {
      std::size_t j = i;
      while (word(j)) ++j;
      if (t.compare(j, 1, ".") == 0 && digit(j + 1)) {  // a real: digits '.' digits [E [sign] digits]
        ++j;
        while (digit(j)) ++j;
        if (j < t.size() && (t[j] == 'E' || t[j] == 'e')) {
          ++j;
          if (j < t.size() && (t[j] == '+' || t[j] == '-')) ++j;
          while (digit(j)) ++j;
        }
        const std::string lit = t.substr(i, j - i);
        out.emplace_back(lit, std::strtod(lit.c_str(), nullptr));
      }
      i = j;
    } else {
      ++i;
    }
  }
  return out;
}

}  // namespace

void check_st_literals(const FilterDescription& d) {
  const auto check = [](const char* field, double v) {
    if (!st_literal_fits(v))
      throw InvalidArgument(field, fmt::format("{}", v), "0 or a magnitude in [1.17549e-38, 3.40282e+38] in an ST export",
                            fmt::format("must be 0 or a magnitude in [{:g}, {:g}] in a Structured Text export, got {}: "
                                        "the block writes it as a REAL literal, and IEC 61131-3 compilers such as MatIEC "
                                        "(Beremiz, OpenPLC) read real literals in single precision",
                                        static_cast<double>(FLT_MIN), static_cast<double>(FLT_MAX), v));
  };
  // The inputs the block writes as literals, by name; then every literal of the text (the shapers,
  // the bench's vectors: derived values, out of range only for a configuration no crane has).
  // (the limits first: without --max-command the command limit is --max-velocity)
  if (std::isfinite(d.limits.max_velocity)) check("max_velocity", d.limits.max_velocity);
  if (std::isfinite(d.limits.max_acceleration)) check("max_acceleration", d.limits.max_acceleration);
  check("max_command", d.max_command);
  check("sample_period", d.sample_period);
  for (const std::string& text : {print_st(d), print_st_bench(d), print_st_bench(d, true)})
    for (const auto& [lit, v] : st_real_literals(text))
      if (!st_literal_fits(v))
        throw InvalidArgument("format", lit, "a configuration whose Structured Text literals fit single precision",
                              fmt::format("Structured Text export: the generated code needs the value {} (a shaper's or "
                                          "the test bench's), outside single precision's range, which IEC 61131-3 "
                                          "compilers such as MatIEC read real literals in; change the configuration "
                                          "(sample time, mode, limits)", lit));
}

std::string print_st(const FilterDescription& d) {
  const bool hoist = d.hoisting;
  const HoistRange& hr = d.hoist;
  const std::string in_name = hr.by_cable_length ? "CableLength" : "Frequency";
  const double in0 = hoist_initial(d);
  const std::size_t taps = st_max_taps(d);
  const DriveLimits& l = d.limits;
  std::string s;
  s += fmt::format("(* {} - generated by `inshape export --format st`: an operator filter (input shaper), IEC 61131-3\n",
                   d.name);
  s += "   Structured Text, portable subset (LREAL, fixed-size ARRAYs, no pointers, no OOP).\n";
  s += describe_text(d, "   ");
  s += "   Call once every Ts (a cyclic task of exactly that period) with the operator's velocity Command.\n"
       "   Reset = TRUE: back to rest at position 0 (Command ignored while TRUE).\n"
       "   Status bits: 16#4 invalid Command (NaN/inf), 16#40 |Command| out of range (the previous\n"
       "   Command is held instead); 16#1 / 16#2 drive limits; 16#80 the predicted stop is an estimate;\n"
       "   16#100 the maneuver invariant held the output. The body is inshape's real-time step\n"
       "   (src/core/step/filter_step.h), translated: the C++ OperatorFilter's numbers.";
  if (hoist)
    s += fmt::format(
        "\n   Hoisting: {0} [{1}] in [{2}, {3}]; when it differs from the value of the previous cycle\n"
        "   the block takes the shapers of the nearest of its {5} grid points (neighbours within {6} % in\n"
        "   frequency; a table copy, bounded time): changes already made finish on their old timing, new\n"
        "   ones use the new shapers (bumpless). Status 16#8: a retune waits for the switch in flight;\n"
        "   16#10: {0} is out of range (or NaN), the tuning is unchanged (until a valid value arrives).\n"
        "   Reset also returns the tuning to the export's ({4}); the next cycle retunes to {0} if it differs.",
        in_name, hr.by_cable_length ? "m" : "Hz", st_real(hr.min), st_real(hr.max), st_real(in0), d.hoist_grid.size(),
        (kHoistGridRatio - 1) * 100);
  s += " *)\n";
  s += fmt::format("FUNCTION_BLOCK {}\n", d.name);
  s += "VAR_INPUT\n  Command : LREAL; (* velocity command *)\n  Reset : BOOL;\n";
  if (hoist)
    s += fmt::format("  {} : LREAL := {}; (* [{}]: retunes when it changes *)\n", in_name, st_real(in0),
                     hr.by_cable_length ? "m" : "Hz");
  s += "END_VAR\n";
  s += "VAR_OUTPUT\n  Velocity : LREAL; (* shaped velocity command *)\n  Position : LREAL; (* integral of Velocity through the end of this cycle (at t + Ts) *)\n"
       "  PredictedStop : LREAL; (* rest position if Command is 0 from the next cycle *)\n  Status : DWORD;\n";
  if (hoist) s += "  TunedFrequency : LREAL; (* [Hz] of the last accepted retune *)\n";
  s += "END_VAR\nVAR CONSTANT\n";
  s += subst(kStConfig, {{"@CFG_TS@", st_real(d.sample_period)},
                         {"@CFG_DUAL@", st_bool(d.dual)},
                         {"@CFG_ESTOP@", st_bool(d.estop)},
                         {"@CFG_BALANCED@", st_bool(d.policy == ChangePolicy::kBalanced)},
                         {"@CFG_GUARD@", st_bool(d.guard)},
                         {"@CFG_MAX_COMMAND@", st_real(d.max_command)},
                         {"@CFG_CAPACITY@", std::to_string(d.capacity)},
                         {"@CFG_RING_MASK@", std::to_string(d.ring_size - 1)},
                         {"@CFG_BLOCK@", std::to_string(d.block)},
                         {"@CFG_BLOCKS@", std::to_string(d.ring_size / d.block)},
                         {"@CFG_JITTER_WINDOW@", std::to_string(d.jitter_window)},
                         {"@CFG_DIP_RETURN_FRACTION@", st_real(d.dip_return_fraction)},
                         {"@CFG_RESERVE@", st_real(d.guard_reserve)},
                         {"@CFG_LIMIT_VELOCITY@", st_bool(std::isfinite(l.max_velocity))},
                         {"@CFG_LIMIT_ACCELERATION@", st_bool(std::isfinite(l.max_acceleration))},
                         {"@CFG_CLAMP@", st_bool(l.clamp)},
                         {"@CFG_MAX_VELOCITY@", st_real(std::isfinite(l.max_velocity) ? l.max_velocity : 0.0)},
                         {"@CFG_MAX_ACCELERATION@", st_real(std::isfinite(l.max_acceleration) ? l.max_acceleration : 0.0)},
                         {"@CFG_RING@", std::to_string(d.ring_size)}});
  s += "\n";
  s += "  (* the digitized shapers the block starts with *)\n";
  s += st_shapers("ACCEL0", {d.shapers.accel}, taps);
  s += st_shapers("DECEL0", {d.shapers.decel}, taps);
  if (hoist) {
    const std::size_t n = d.hoist_grid.size();
    std::vector<double> edge, freq;
    for (std::size_t i = 0; i + 1 < n; ++i) edge.push_back(std::sqrt(d.hoist_grid[i] * d.hoist_grid[i + 1]));
    if (edge.empty()) edge.push_back(0.0);
    for (double v : d.hoist_grid) freq.push_back(hr.frequency_of(v));
    const auto reals = [](const std::vector<double>& v) { return st_list(v, [](double x) { return st_real(x); }); };
    s += "  (* the retune grid: points, the geometric midpoints of neighbours, their frequencies and shapers *)\n";
    s += fmt::format("  GRID : DINT := {};\n  GRID_VALUE : ARRAY[0..{}] OF LREAL := [{}];\n", n, n - 1, reals(d.hoist_grid));
    s += fmt::format("  GRID_EDGE : ARRAY[0..{}] OF LREAL := [{}];\n", edge.size() - 1, reals(edge));
    s += fmt::format("  GRID_FREQUENCY : ARRAY[0..{}] OF LREAL := [{}];\n", n - 1, reals(freq));
    std::vector<DigitalShaper> ga, gd;
    for (const auto& p : d.hoist_tables) ga.push_back(p.accel), gd.push_back(p.decel);
    s += st_shapers("GRID_ACCEL", ga, taps);
    s += st_shapers("GRID_DECEL", gd, taps);
  }
  s += "END_VAR\nVAR\n  Initialized : BOOL;\n  SHELL_J : DINT;\n";
  if (hoist)
    s += fmt::format("  LastTuning : LREAL := {};\n  RetuneRejected : BOOL;\n  SHELL_LO : DINT;\n  SHELL_HI : DINT;\n"
                     "  SHELL_MID : DINT;\n  SHELL_IT : DINT;\n",
                     st_real(in0));
  s += "  (* the step's state (src/core/step/filter_state.h, flattened) and its functions' locals *)\n";
  s += subst(kStDecls, {{"@RING1@", std::to_string(d.ring_size - 1)},
                        {"@BLOCKS1@", std::to_string(d.ring_size / d.block - 1)},
                        {"@TAPS1@", std::to_string(taps - 1)}});
  s += "\nEND_VAR\n";
  s += "IF Reset OR NOT Initialized THEN\n";
  s += st_load("S_ACCEL_ACTIVE", "ACCEL0", "0", taps, "  ");
  s += st_load("S_DECEL_ACTIVE", "DECEL0", "0", taps, "  ");
  s += "  S_PENDING := FALSE;\n";
  s += kStReset;
  s += "\n";
  if (hoist)
    s += fmt::format("  S_TUNED := {};\n  LastTuning := {};\n  RetuneRejected := FALSE;\n  TunedFrequency := S_TUNED;\n",
                     st_real(d.frequency_hz), st_real(in0));
  s += "  Initialized := TRUE;\nEND_IF;\n";
  s += "IF Reset THEN\n  Velocity := 0.0;\n  Position := 0.0;\n  PredictedStop := 0.0;\n  Status := 0;\nELSE\n";
  if (hoist) {
    s += fmt::format("  IF {0} <> LastTuning THEN\n    LastTuning := {0};\n"
                     "    IF ({0} >= GRID_VALUE[0]) AND ({0} <= GRID_VALUE[GRID - 1]) THEN\n"
                     "      (* the nearest grid point in ratio: a binary search over the midpoints *)\n"
                     "      SHELL_LO := 0;\n      SHELL_HI := GRID - 1;\n"
                     "      FOR SHELL_IT := 0 TO 31 DO\n        IF SHELL_LO < SHELL_HI THEN\n"
                     "          SHELL_MID := (SHELL_LO + SHELL_HI) / 2;\n"
                     "          IF {0} < GRID_EDGE[SHELL_MID] THEN\n            SHELL_HI := SHELL_MID;\n"
                     "          ELSE\n            SHELL_LO := SHELL_MID + 1;\n          END_IF;\n        END_IF;\n"
                     "      END_FOR;\n",
                     in_name);
    s += st_load("S_PENDING_ACCEL", "GRID_ACCEL", "SHELL_LO", taps, "      ");
    s += st_load("S_PENDING_DECEL", "GRID_DECEL", "SHELL_LO", taps, "      ");
    s += "      S_PENDING := TRUE;\n      S_TUNED := GRID_FREQUENCY[SHELL_LO];\n      RetuneRejected := FALSE;\n"
         "    ELSE\n      RetuneRejected := TRUE;\n    END_IF;\n  END_IF;\n";
  }
  s += kStStep;
  s += "\n  Position := S_POSITION + S_POSITION_COMP;\n";
  s += kStPredict;
  s += "\n  Status := S_STATUS OR S_PREDICTION_STATUS;\n";
  if (hoist) s += "  IF RetuneRejected THEN\n    Status := Status OR 16#00000010;\n  END_IF;\n  TunedFrequency := S_TUNED;\n";
  s += "END_IF;\nEND_FUNCTION_BLOCK\n";
  return s;
}

std::string print_st_bench(const FilterDescription& d, bool tcunit) {
  const TestBench& b = d.bench;
  std::string lv, ls, lj, ks, vs, xs, ss;
  for (std::size_t i = 0; i < b.segments.size(); ++i) {
    const char* sep = i ? ", " : "";
    lv += sep;
    lv += st_real(b.segments[i].level);
    ls += fmt::format("{}{}", sep, b.segments[i].samples);
    lj += std::string(sep) + (b.segments[i].jitter ? "TRUE" : "FALSE");
  }
  for (std::size_t i = 0; i < b.check_sample.size(); ++i) {
    const char* sep = i ? ", " : "";
    ks += fmt::format("{}{}", sep, b.check_sample[i]);
    vs += sep;
    vs += st_real(b.velocity[i]);
    xs += sep;
    xs += st_real(b.position[i]);
    ss += sep;
    ss += st_real(b.predicted_stop[i]);
  }
  const std::size_t ns = b.segments.size() - 1, nc = b.check_sample.size() - 1;
  // Hoisting: the bench changes the block's CableLength / Frequency input before these samples.
  std::string rvars, rconsts, rstep, rinput;
  if (!b.retunes.empty()) {
    std::string rs, rv;
    for (std::size_t i = 0; i < b.retunes.size(); ++i) {
      rs += fmt::format("{}{}", i ? ", " : "", b.retunes[i].sample);
      if (i) rv += ", ";
      rv += st_real(b.retunes[i].value);
    }
    const std::string in_name = d.hoist.by_cable_length ? "CableLength" : "Frequency";
    const std::size_t nr = b.retunes.size() - 1;
    rvars = fmt::format("  R : DINT;\n  Hoist : LREAL := {}; (* the block's {} input *)\n", st_real(hoist_initial(d)), in_name);
    rconsts = fmt::format("  RETUNE_SAMPLE : ARRAY[0..{0}] OF LINT := [{1}];\n  RETUNE_VALUE : ARRAY[0..{0}] OF LREAL := [{2}];\n",
                          nr, rs, rv);
    rstep = fmt::format("  IF R <= {0} THEN (* hoisting: a new {1} before this sample *)\n    IF RETUNE_SAMPLE[R] = K THEN\n"
                        "      Hoist := RETUNE_VALUE[R];\n      R := R + 1;\n    END_IF;\n  END_IF;\n",
                        nr, d.hoist.by_cable_length ? "cable length" : "frequency");
    rinput = ", " + in_name + " := Hoist";
  }
  // The two benches drive the same trace through the same constants; only the comparison differs.
  static const std::string kConstants = R"(VAR CONSTANT
  SEG_LEVEL : ARRAY[0..@NS@] OF LREAL := [@LV@];
  SEG_SAMPLES : ARRAY[0..@NS@] OF LINT := [@LS@];
  SEG_JITTER : ARRAY[0..@NS@] OF BOOL := [@LJ@];
  CHECK_SAMPLE : ARRAY[0..@NC@] OF LINT := [@KS@];
  CHECK_VELOCITY : ARRAY[0..@NC@] OF LREAL := [@VS@];
  CHECK_POSITION : ARRAY[0..@NC@] OF LREAL := [@XS@];
  CHECK_STOP : ARRAY[0..@NC@] OF LREAL := [@SS@];
@RCONSTS@END_VAR
)";
  static const std::string kDrive = R"(IF NOT Done THEN
  U := SEG_LEVEL[Seg];
  IF SEG_JITTER[Seg] THEN
    IF K MOD 7 = 3 THEN
      U := U + 0.01;
    END_IF;
    IF K MOD 11 = 5 THEN
      U := U - 0.01;
    END_IF;
  END_IF;
@RSTEP@  Filter(Command := U, Reset := FALSE@RINPUT@);
)";
  static const std::string kAdvance = R"(  K := K + 1;
  InSeg := InSeg + 1;
  IF InSeg >= SEG_SAMPLES[Seg] THEN
    InSeg := 0;
    Seg := Seg + 1;
    IF Seg > @NS@ THEN
      Done := TRUE;
    END_IF;
  END_IF;
)";
  const std::string tcunit_bench = R"((* FB_@N@_Test - generated by `inshape export --format st --st-test tcunit`: the test bench of @N@
   as a TcUnit test suite (https://tcunit.org; OOP extension EXTENDS, so not the portable subset).
   The same trace and golden vectors as the portable PROGRAM @N@_TEST: each PLC cycle feeds one
   sample to @N@ and compares Velocity, Position and PredictedStop with inshape's C++ OperatorFilter
   at the checkpoints (1e-9 relative to max(1, |x|)). TcUnit keeps at most
   GVL_Param_TcUnit.MaxNumberOfAssertsForEachTestSuite (1000) asserts per suite and merges identical
   asserts of consecutive cycles, so the comparison runs in plain ST and the asserts are few: at the
   first failing checkpoint the three AssertEquals_LREAL show expected and actual values and the
   test stops; at the end AssertEquals_DINT(Expected := number of checkpoints, Actual := Passed)
   (on a failure, Actual is the index of the failing checkpoint) and TEST_FINISHED().
   Use: instantiate FB_@N@_Test in the program that calls TcUnit.RUN(). *)
FUNCTION_BLOCK FB_@N@_Test EXTENDS TcUnit.FB_TestSuite
VAR
  Filter : @N@;
  Done : BOOL;
  Passed : DINT;
  FirstFailure : LINT := -1;
  K : LINT;
  Seg : DINT;
  InSeg : LINT;
  Check : DINT;
  U : LREAL;
  TolV : LREAL;
  TolX : LREAL;
  TolS : LREAL;
@RVARS@END_VAR
)" + kConstants + R"(
TEST('@N@_MatchesInshape');
)" + kDrive +
                                   R"(  IF Check <= @NC@ THEN
    IF CHECK_SAMPLE[Check] = K THEN
      TolV := 1.0E-9 * MAX(1.0, ABS(CHECK_VELOCITY[Check]));
      TolX := 1.0E-9 * MAX(1.0, ABS(CHECK_POSITION[Check]));
      TolS := 1.0E-9 * MAX(1.0, ABS(CHECK_STOP[Check]));
      IF (ABS(Filter.Velocity - CHECK_VELOCITY[Check]) > TolV) OR (ABS(Filter.Position - CHECK_POSITION[Check]) > TolX)
          OR (ABS(Filter.PredictedStop - CHECK_STOP[Check]) > TolS) THEN
        FirstFailure := K;
        AssertEquals_LREAL(Expected := CHECK_VELOCITY[Check], Actual := Filter.Velocity, Delta := TolV,
                           Message := 'Velocity at the first failing checkpoint (its sample number: FirstFailure)');
        AssertEquals_LREAL(Expected := CHECK_POSITION[Check], Actual := Filter.Position, Delta := TolX,
                           Message := 'Position at the first failing checkpoint (its sample number: FirstFailure)');
        AssertEquals_LREAL(Expected := CHECK_STOP[Check], Actual := Filter.PredictedStop, Delta := TolS,
                           Message := 'PredictedStop at the first failing checkpoint (its sample number: FirstFailure)');
        Done := TRUE;
      ELSE
        Passed := Passed + 1;
        Check := Check + 1;
      END_IF;
    END_IF;
  END_IF;
)" + kAdvance + R"(  IF Done THEN
    AssertEquals_DINT(Expected := @NCHECK@, Actual := Passed,
                      Message := 'checkpoints within 1E-9 of inshape (on a failure: the failing one)');
    TEST_FINISHED();
  END_IF;
END_IF;
END_FUNCTION_BLOCK
)";
  const std::string portable_bench = R"((* @N@_TEST - generated by `inshape export --format st`: the test bench of @N@. Call it from a
   cyclic task; each cycle feeds one sample of a realistic operator trace (joystick steps, hold with
   jitter, stop, reverse, jog) to @N@ and compares the outputs with inshape's C++ OperatorFilter at
   the checkpoints. Done = TRUE after @SAMPLES@ cycles; pass when Failures = 0. *)
PROGRAM @N@_TEST
VAR
  Filter : @N@;
  Done : BOOL;
  Failures : DINT;
  FirstFailure : LINT := -1;
  K : LINT;
  Seg : DINT;
  InSeg : LINT;
  Check : DINT;
  U : LREAL;
  Tol : LREAL;
@RVARS@END_VAR
)" + kConstants + R"(
)" + kDrive +
                                     R"(  IF Check <= @NC@ THEN
    IF CHECK_SAMPLE[Check] = K THEN
      Tol := 1.0E-9 * MAX(1.0, ABS(CHECK_VELOCITY[Check]));
      IF ABS(Filter.Velocity - CHECK_VELOCITY[Check]) > Tol THEN
        Failures := Failures + 1;
      END_IF;
      Tol := 1.0E-9 * MAX(1.0, ABS(CHECK_POSITION[Check]));
      IF ABS(Filter.Position - CHECK_POSITION[Check]) > Tol THEN
        Failures := Failures + 1;
      END_IF;
      Tol := 1.0E-9 * MAX(1.0, ABS(CHECK_STOP[Check]));
      IF ABS(Filter.PredictedStop - CHECK_STOP[Check]) > Tol THEN
        Failures := Failures + 1;
      END_IF;
      IF (Failures > 0) AND (FirstFailure < 0) THEN
        FirstFailure := K;
      END_IF;
      Check := Check + 1;
    END_IF;
  END_IF;
)" + kAdvance + R"(END_IF;
END_PROGRAM
)";
  return subst(tcunit ? tcunit_bench : portable_bench,
               {{"@RVARS@", rvars}, {"@RCONSTS@", rconsts}, {"@RSTEP@", rstep}, {"@RINPUT@", rinput}, {"@LV@", lv}, {"@LS@", ls}, {"@LJ@", lj}, {"@KS@", ks}, {"@VS@", vs}, {"@XS@", xs}, {"@SS@", ss},
                {"@NS@", std::to_string(ns)}, {"@NC@", std::to_string(nc)}, {"@SAMPLES@", std::to_string(b.samples)},
                {"@N@", d.name}, {"@NCHECK@", std::to_string(nc + 1)}});
}

namespace {
std::string xml_escape(const std::string& in) {
  std::string out;
  for (char c : in) {
    if (c == '&') out += "&amp;";
    else if (c == '<') out += "&lt;";
    else if (c == '>') out += "&gt;";
    else out += c;
  }
  return out;
}
}  // namespace

// PLCopen TC6 XML 2.01 of the same block: the interface and the locals/constants (with their
// initial values) as <interface> variables, the body as ST text. Read from print_st's declarations,
// so the two files cannot disagree.
std::string print_plcopen_xml(const FilterDescription& d) {
  const std::string st = print_st(d);
  const std::size_t body_start = st.rfind("END_VAR\n") + 8;
  const std::size_t body_end = st.rfind("END_FUNCTION_BLOCK");
  const std::string body = st.substr(body_start, body_end - body_start);

  auto type_xml = [](const std::string& type) {
    // "LREAL" or "ARRAY[0..N] OF LREAL"
    if (type.rfind("ARRAY[", 0) == 0) {
      const std::size_t dots = type.find(".."), close = type.find(']'), of = type.find(" OF ");
      return fmt::format("<array><dimension lower=\"{}\" upper=\"{}\" /><baseType><{} /></baseType></array>",
                         type.substr(6, dots - 6), type.substr(dots + 2, close - dots - 2), type.substr(of + 4));
    }
    return fmt::format("<{} />", type);
  };
  auto value_xml = [](std::string init) {
    if (init.empty()) return std::string();
    if (init.front() == '[') {
      std::string v = "<initialValue><arrayValue>";
      init = init.substr(1, init.size() - 2);
      std::size_t pos = 0;
      while (pos <= init.size()) {
        std::size_t comma = init.find(", ", pos);
        if (comma == std::string::npos) comma = init.size();
        v += fmt::format("<value><simpleValue value=\"{}\" /></value>", init.substr(pos, comma - pos));
        pos = comma + 2;
      }
      return v + "</arrayValue></initialValue>";
    }
    return fmt::format("<initialValue><simpleValue value=\"{}\" /></initialValue>", init);
  };
  // Sections of the ST declaration text, in order.
  std::string vars, open_tag;
  std::size_t pos = st.find("VAR_INPUT\n");
  while (pos < body_start) {
    const std::size_t eol = st.find('\n', pos);
    std::string line = st.substr(pos, eol - pos);
    pos = eol + 1;
    static const std::vector<std::pair<std::string, std::string>> sections = {
        {"VAR_INPUT", "<inputVars>"}, {"VAR_OUTPUT", "<outputVars>"}, {"VAR CONSTANT", "<localVars constant=\"true\">"},
        {"VAR", "<localVars>"}};
    bool section = false;
    for (const auto& [kw, tag] : sections)
      if (line == kw) {
        vars += "          " + tag + "\n";
        open_tag = tag.substr(1, tag.find_first_of(" >") - 1);
        section = true;
        break;
      }
    if (section) continue;
    if (line == "END_VAR") {
      vars += "          </" + open_tag + ">\n";
      continue;
    }
    const std::size_t colon = line.find(" : ");
    if (colon == std::string::npos) continue;  // comments
    const std::string name = line.substr(line.find_first_not_of(' '), colon - line.find_first_not_of(' '));
    std::string rest = line.substr(colon + 3);
    rest = rest.substr(0, rest.find(';'));
    const std::size_t assign = rest.find(" := ");
    const std::string type = assign == std::string::npos ? rest : rest.substr(0, assign);
    const std::string init = assign == std::string::npos ? "" : rest.substr(assign + 4);
    vars += fmt::format("            <variable name=\"{}\"><type>{}</type>{}</variable>\n", name, type_xml(type),
                        value_xml(init));
  }
  std::string x;
  x += "<?xml version=\"1.0\" encoding=\"utf-8\"?>\n";
  // Beremiz / OpenPLC Editor read an ST body only as <xhtml:p><![CDATA[...]]></xhtml:p>; CODESYS
  // writes (and reads) <xhtml xmlns=...>text</xhtml>. Both validate against TC6 2.01 (xhtml content).
  x += d.plcopen_codesys ? "<project xmlns=\"http://www.plcopen.org/xml/tc6_0201\">\n"
                         : "<project xmlns=\"http://www.plcopen.org/xml/tc6_0201\" xmlns:xhtml=\"http://www.w3.org/1999/xhtml\">\n";
  x += "  <fileHeader companyName=\"inshape\" productName=\"inshape export\" productVersion=\"0.1.0\" "
       "creationDateTime=\"1970-01-01T00:00:00\" />\n";
  x += fmt::format("  <contentHeader name=\"{}\">\n    <coordinateInfo>\n      <fbd><scaling x=\"1\" y=\"1\" /></fbd>\n"
                   "      <ld><scaling x=\"1\" y=\"1\" /></ld>\n      <sfc><scaling x=\"1\" y=\"1\" /></sfc>\n"
                   "    </coordinateInfo>\n  </contentHeader>\n",
                   d.name);
  x += "  <types>\n    <dataTypes />\n    <pous>\n";
  x += fmt::format("      <pou name=\"{}\" pouType=\"functionBlock\">\n        <interface>\n", d.name);
  x += vars;
  x += "        </interface>\n        <body>\n          <ST>\n";
  if (d.plcopen_codesys) {
    x += "            <xhtml xmlns=\"http://www.w3.org/1999/xhtml\">";
    x += xml_escape(body);
    x += "</xhtml>\n";
  } else {
    x += "            <xhtml:p><![CDATA[";  // the body holds no "]]>"
    x += body;
    x += "]]></xhtml:p>\n";
  }
  x += "          </ST>\n        </body>\n      </pou>\n    </pous>\n  </types>\n";
  x += "  <instances>\n    <configurations />\n  </instances>\n</project>\n";
  return x;
}

}  // namespace inshape::detail
