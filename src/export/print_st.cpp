// inshape export --format st: an IEC 61131-3 Structured Text FUNCTION_BLOCK, and the same block in a
// PLCopen TC6 XML project file (imports into CODESYS, TwinCAT, Machine Expert).
//
// Portable subset (tests/python/st_check.py checks every generated file against it): one
// FUNCTION_BLOCK, VAR_INPUT / VAR_OUTPUT / VAR / VAR CONSTANT, types LREAL, BOOL, DWORD, DINT, LINT
// and ARRAY[0..N] OF them, assignments, IF/ELSIF/ELSE, FOR, the standard functions ABS, MAX, MIN,
// LIMIT and the *_TO_* conversions. No pointers, no methods, no RETURN.
//
// The body is src/filter.cpp's update() and stop_from() as in print_c.cpp (no retune; with the drive
// limits): the same expressions in the same order. The helpers u_at/p_at/shaped/future_sum are
// expanded inline (functions could not reach the block's arrays without VAR_IN_OUT).
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include "export/printers.hpp"
#include "export/text.hpp"

namespace inshape::detail {

namespace {

struct Pipe {
  const char* p;  // prefix: "A" (acceleration) or "D" (deceleration)
  const char* tables;  // "ACCEL" or "DECEL"
};
constexpr Pipe kAccel{"A", "ACCEL"}, kDecel{"D", "DECEL"};

std::string ring_index(const FilterDescription& d) { return fmt::format("LINT_TO_DINT(I MOD {})", d.ring_size); }

// V := U[I] of the pipeline (src/filter.cpp u_at); I is set by the caller.
std::string u_at(const FilterDescription& d, Pipe q, const std::string& ind, const std::string& target) {
  return fmt::format("{0}IF I < {1}Anchor THEN\n{0}  {2} := {1}AnchorLevel;\n{0}ELSE\n{0}  {2} := {1}U[{3}];\n{0}END_IF;\n",
                     ind, q.p, target, ring_index(d));
}
// V := P[I] (p_at).
std::string p_at(const FilterDescription& d, Pipe q, const std::string& ind, const std::string& target) {
  return fmt::format("{0}IF I < {1}Anchor THEN\n{0}  {2} := LINT_TO_LREAL(I - {1}Anchor + 1) * {1}AnchorLevel;\n"
                     "{0}ELSE\n{0}  {2} := {1}P[{3}];\n{0}END_IF;\n",
                     ind, q.p, target, ring_index(d));
}
std::size_t taps(const FilterDescription& d, Pipe q) {
  return q.p[0] == 'A' ? d.accel.amplitude.size() : d.decel.amplitude.size();
}
// target := sum_j AMP[j] U[K - DELAY[j]] (shaped).
std::string shaped(const FilterDescription& d, Pipe q, const std::string& ind, const std::string& target) {
  return fmt::format("{0}{2} := 0.0;\n{0}FOR J := 0 TO {3} DO\n{0}  I := K - DINT_TO_LINT({1}_DELAY[J]);\n{4}"
                     "{0}  {2} := {2} + {1}_AMP[J] * V;\n{0}END_FOR;\n",
                     ind, q.tables, target, taps(d, q) - 1, u_at(d, q, ind + "  ", "V"));
}
// target := sum_{m > K} (y[m] - final) (future_sum).
std::string future_sum(const FilterDescription& d, Pipe q, const std::string& ind, const std::string& final_level,
                       const std::string& target) {
  return fmt::format("{0}I := K;\n{5}{0}FS := 0.0;\n{0}FOR J := 0 TO {3} DO\n{0}  I := K - DINT_TO_LINT({1}_DELAY[J]);\n"
                     "{4}{0}  FS := FS + {1}_AMP[J] * (PK - V);\n{0}END_FOR;\n{0}{2} := FS - {1}_MOMENT * {6};\n",
                     ind, q.tables, target, taps(d, q) - 1, p_at(d, q, ind + "  ", "V"), p_at(d, q, ind, "PK"), final_level);
}
// OB := the acceleration lag still owed back, for direction SG (owed_back).
std::string owed_back(const FilterDescription& d, const std::string& ind) {
  return fmt::format("{0}DM := ACCEL_MOMENT - DECEL_MOMENT;\n{0}IF NOT (DM > 0.0) THEN\n{0}  OB := 0.0;\n{0}ELSE\n{1}"
                     "{0}  OB := -SG * FA / DM;\n{0}END_IF;\n",
                     ind, future_sum(d, kAccel, ind + "  ", "ALevel", "FA"));
}
std::string sign(const std::string& ind, const std::string& x) {
  return fmt::format("{0}IF {1} > 0.0 THEN\n{0}  SG := 1.0;\n{0}ELSIF {1} < 0.0 THEN\n{0}  SG := -1.0;\n{0}ELSE\n"
                     "{0}  SG := 0.0;\n{0}END_IF;\n",
                     ind, x);
}

std::string reals(const std::vector<double>& v) {
  std::string s;
  for (std::size_t i = 0; i < v.size(); ++i) {
    s += i ? ", " : "";
    s += st_real(v[i]);
  }
  return s;
}
std::string dints(const std::vector<std::uint32_t>& v) {
  std::string s;
  for (std::size_t i = 0; i < v.size(); ++i) s += fmt::format("{}{}", i ? ", " : "", v[i]);
  return s;
}
std::string table_decl(const TapTable& t, const char* w) {
  return fmt::format("  {0}_AMP : ARRAY[0..{1}] OF LREAL := [{2}];\n  {0}_DELAY : ARRAY[0..{1}] OF DINT := [{3}];\n"
                     "  {0}_MOMENT : LREAL := {4};\n",
                     w, t.amplitude.size() - 1, reals(t.amplitude), dints(t.delay), st_real(t.moment));
}
std::string pipe_vars(const FilterDescription& d, Pipe q) {
  return fmt::format("  {0}U : ARRAY[0..{1}] OF LREAL; (* ring: accumulated changes U *)\n"
                     "  {0}P : ARRAY[0..{1}] OF LREAL; (* ring: prefix sums of U *)\n"
                     "  {0}Level : LREAL;\n  {0}Anchor : LINT;\n  {0}AnchorLevel : LREAL;\n",
                     q.p, d.ring_size - 1);
}
std::string pipe_reset(const FilterDescription& d, Pipe q, const std::string& ind) {
  return fmt::format("{0}{1}Level := 0.0;\n{0}{1}Anchor := 0;\n{0}{1}AnchorLevel := 0.0;\n{0}FOR J := 0 TO {2} DO\n"
                     "{0}  {1}U[J] := 0.0;\n{0}  {1}P[J] := 0.0;\n{0}END_FOR;\n",
                     ind, q.p, d.ring_size - 1);
}
std::string pipe_write(const FilterDescription& d, Pipe q, const std::string& ind) {
  return fmt::format("{0}I := K - 1;\n{2}{0}I := K;\n{0}{1}U[{3}] := {1}Level;\n{0}{1}P[{3}] := V + {1}Level;\n", ind,
                     q.p, p_at(d, q, ind, "V"), ring_index(d));
}

}  // namespace

std::string print_st(const FilterDescription& d) {
  const bool balanced = d.dual && d.policy == ChangePolicy::kBalanced;
  std::string s;
  s += fmt::format("(* {} - generated by `inshape export --format st`: an operator filter (input shaper), IEC 61131-3\n",
                   d.name);
  s += "   Structured Text, portable subset (LREAL, fixed-size ARRAYs, no pointers, no OOP).\n";
  s += describe_text(d, "   ");
  s += "   Call once every Ts (a cyclic task of exactly that period) with the operator's velocity Command.\n"
       "   Reset = TRUE: back to rest at position 0 (Command ignored while TRUE).\n"
       "   Status bits: 16#4 invalid Command (NaN/inf), 16#40 |Command| out of range; the previous\n"
       "   Command is held instead. Same algorithm as inshape's C++ OperatorFilter (no retune). *)\n";
  s += fmt::format("FUNCTION_BLOCK {}\n", d.name);
  s += "VAR_INPUT\n  Command : LREAL; (* velocity command *)\n  Reset : BOOL;\nEND_VAR\n";
  s += "VAR_OUTPUT\n  Velocity : LREAL; (* shaped velocity command *)\n  Position : LREAL; (* integral of Velocity *)\n"
       "  PredictedStop : LREAL; (* rest position if Command is 0 from the next cycle *)\n  Status : DWORD;\nEND_VAR\n";
  s += "VAR CONSTANT\n";
  s += fmt::format("  TS : LREAL := {}; (* sample period [s] *)\n", st_real(d.sample_period));
  s += fmt::format("  CAPACITY : LINT := {};\n", d.capacity);
  s += fmt::format("  MAX_COMMAND : LREAL := {};\n", st_real(d.max_command));
  if (balanced) {
    s += fmt::format("  JITTER_WINDOW : LINT := {};\n", d.jitter_window);
    s += fmt::format("  DIP_RETURN_FRACTION : LREAL := {};\n", st_real(d.dip_return_fraction));
  }
  const DriveLimits& lim = d.limits;
  const bool vlim = std::isfinite(lim.max_velocity), alim = std::isfinite(lim.max_acceleration);
  if (vlim) s += fmt::format("  MAX_VELOCITY : LREAL := {};\n", st_real(lim.max_velocity));
  if (alim) s += fmt::format("  MAX_ACCELERATION : LREAL := {}; (* per s: at most MAX_ACCELERATION * TS per cycle *)\n",
                             st_real(lim.max_acceleration));
  if (lim.clamp) s += fmt::format("  CLAMP_GAIN : LREAL := {}; (* max sum |A| of the shapers *)\n", st_real(d.clamp_gain));
  s += table_decl(d.accel, "ACCEL");
  if (d.dual) s += table_decl(d.decel, "DECEL");
  s += "END_VAR\nVAR\n";
  s += pipe_vars(d, kAccel);
  if (d.dual) s += pipe_vars(d, kDecel);
  s += "  K : LINT := -1; (* sample index *)\n  Steady : LINT; (* samples since the command last changed *)\n"
       "  LastCommand : LREAL;\n  Pos : LREAL;\n  PosComp : LREAL; (* Neumaier compensation *)\n"
       "  Peak : LREAL;\n  Excess : LREAL;\n"
       "  (* temporaries *)\n  Cmd : LREAL;\n  Prev : LREAL;\n  DAccel : LREAL;\n  DDecel : LREAL;\n  Shrink : LREAL;\n"
       "  Grow : LREAL;\n  Ideal : LREAL;\n  Y : LREAL;\n  YD : LREAL;\n  StepX : LREAL;\n  T : LREAL;\n  V : LREAL;\n"
       "  PK : LREAL;\n  FS : LREAL;\n  FA : LREAL;\n  FD : LREAL;\n  DM : LREAL;\n  OB : LREAL;\n  SG : LREAL;\n"
       "  Back : LREAL;\n  FromV : LREAL;\n  Above : LREAL;\n  Below : LREAL;\n  YoungDip : LREAL;\n  Dip : LREAL;\n"
       "  Future : LREAL;\n  ToAccel : LREAL;\n  ToDecel : LREAL;\n  Settled : BOOL;\n  I : LINT;\n  J : DINT;\n"
       "  St : DWORD;\n";
  if (vlim || alim) s += "  LastOutput : LREAL;\n";
  if (lim.clamp) s += "  LastClamp : LINT := -4611686018427387904; (* sample of the last clamping *)\n  PredStatus : DWORD;\n";
  s += "END_VAR\n\n";

  std::string b;  // the body
  b += "IF Reset THEN\n";
  b += pipe_reset(d, kAccel, "  ");
  if (d.dual) b += pipe_reset(d, kDecel, "  ");
  b += "  K := -1;\n  Steady := 0;\n  LastCommand := 0.0;\n  Pos := 0.0;\n  PosComp := 0.0;\n  Peak := 0.0;\n"
       "  Excess := 0.0;\n  Velocity := 0.0;\n  Position := 0.0;\n  PredictedStop := 0.0;\n  Status := 0;\n";
  if (vlim || alim) b += "  LastOutput := 0.0;\n";
  if (lim.clamp) b += "  LastClamp := -4611686018427387904;\n  PredStatus := 0;\n";
  b += "ELSE\n";
  b += "  St := 0;\n  Cmd := Command;\n"
       "  IF (Cmd <> Cmd) OR (ABS(Cmd) > 1.7976931348623157E308) THEN (* NaN or infinite *)\n"
       "    St := St OR 16#00000004;\n    Cmd := LastCommand;\n"
       "  ELSIF ABS(Cmd) > MAX_COMMAND THEN\n    St := St OR 16#00000040;\n    Cmd := LastCommand;\n  END_IF;\n";
  b += "  Prev := LastCommand;\n  DAccel := 0.0;\n  DDecel := 0.0;\n";
  if (!d.dual) {
    b += "  DAccel := Cmd - Prev;\n";
  } else {
    b += "  Shrink := 0.0;\n  Grow := 0.0;\n  IF Prev * Cmd < 0.0 THEN\n    Shrink := -Prev;\n    Grow := Cmd;\n"
         "  ELSIF ABS(Cmd) >= ABS(Prev) THEN\n    Grow := Cmd - Prev;\n  ELSE\n    Shrink := Cmd - Prev;\n  END_IF;\n";
    if (!balanced) {
      b += "  DAccel := Grow;\n  DDecel := Shrink;\n";
    } else {
      // split_balanced
      b += "  (* balanced policy: src/filter.cpp split_balanced *)\n";
      b += "  IF Shrink <> 0.0 THEN\n";
      b += sign("    ", "Prev");
      b += owed_back(d, "    ");
      b += "    Back := LIMIT(0.0, MAX(Excess, OB), ABS(Shrink));\n    Excess := MAX(0.0, Excess - Back);\n"
           "    DAccel := DAccel - SG * Back;\n    DDecel := DDecel + (Shrink + SG * Back);\n  END_IF;\n";
      b += "  IF Prev * Cmd <= 0.0 THEN\n    Excess := 0.0;\n    Peak := 0.0;\n  END_IF;\n";
      b += "  IF Grow <> 0.0 THEN\n";
      b += sign("    ", "Cmd");
      b += "    FromV := ABS(Cmd) - ABS(Grow);\n    Above := MAX(0.0, ABS(Cmd) - MAX(FromV, Peak));\n"
           "    Below := ABS(Grow) - Above;\n    Back := 0.0;\n    IF Below > 0.0 THEN\n"
           "      I := K - JITTER_WINDOW;\n";
      b += u_at(d, kDecel, "      ", "V");
      b += "      YoungDip := SG * (V - DLevel);\n      Dip := Excess + Peak - FromV;\n"
           "      Back := LIMIT(0.0, MIN(MIN(YoungDip, Dip), DIP_RETURN_FRACTION * Peak), Below);\n"
           "      Excess := Excess + (Below - Back);\n    END_IF;\n"
           "    DAccel := DAccel + SG * (ABS(Grow) - Back);\n    DDecel := DDecel + SG * Back;\n  END_IF;\n"
           "  Peak := MAX(Peak, ABS(Cmd));\n";
    }
  }
  b += "  LastCommand := Cmd;\n  K := K + 1;\n  IF Cmd = Prev THEN\n    Steady := Steady + 1;\n  ELSE\n    Steady := 0;\n"
       "  END_IF;\n  Settled := Steady > CAPACITY;\n  IF Settled THEN (* re-anchor: exact output, no drift *)\n"
       "    ALevel := Cmd;\n    AAnchor := K + 1;\n    AAnchorLevel := ALevel;\n";
  if (d.dual) b += "    DLevel := 0.0;\n    DAnchor := K + 1;\n    DAnchorLevel := DLevel;\n";
  b += "  ELSE\n    ALevel := ALevel + DAccel;\n";
  if (d.dual) b += "    DLevel := DLevel + DDecel;\n";
  b += pipe_write(d, kAccel, "    ");
  if (d.dual) b += pipe_write(d, kDecel, "    ");
  b += "  END_IF;\n  IF Settled THEN\n    Ideal := Cmd;\n  ELSE\n";
  b += shaped(d, kAccel, "    ", "Y");
  if (d.dual) {
    b += shaped(d, kDecel, "    ", "YD");
    b += "    Ideal := Y + YD;\n";
  } else {
    b += "    Ideal := Y + 0.0;\n";
  }
  b += "  END_IF;\n  Y := Ideal;\n";
  // src/filter.cpp update(): the drive limits (copysign written out: the difference is nonzero here).
  if (alim) {
    b += "  IF ABS(Y - LastOutput) > (MAX_ACCELERATION * TS) * (1.0 + 1.0E-12) THEN\n    St := St OR 16#00000002;\n";
    if (lim.clamp)
      b += "    IF Y - LastOutput > 0.0 THEN\n      Y := LastOutput + MAX_ACCELERATION * TS;\n    ELSE\n"
           "      Y := LastOutput - MAX_ACCELERATION * TS;\n    END_IF;\n";
    b += "  END_IF;\n";
  }
  if (vlim) {
    b += "  IF ABS(Y) > MAX_VELOCITY * (1.0 + 1.0E-12) THEN\n    St := St OR 16#00000001;\n";
    if (lim.clamp) b += "    IF Y > 0.0 THEN\n      Y := MAX_VELOCITY;\n    ELSE\n      Y := -MAX_VELOCITY;\n    END_IF;\n";
    b += "  END_IF;\n";
  }
  if (lim.clamp) {
    b += "  IF Y <> Ideal THEN\n    LastClamp := K;\n  END_IF;\n";
    // update_prediction_status; a term with an unset (infinite) limit is always FALSE and left out.
    std::string cond = "(K - LastClamp <= CAPACITY + 1)";
    if (alim) cond += " OR (ABS(Cmd) * CLAMP_GAIN > MAX_ACCELERATION * TS)";
    if (vlim) cond += " OR (ABS(Ideal) + ABS(Cmd) * CLAMP_GAIN > MAX_VELOCITY)";
    b += "  PredStatus := 0;\n  IF " + cond + " THEN\n    PredStatus := 16#00000080;\n  END_IF;\n"
         "  St := St OR PredStatus;\n";
  }
  if (vlim || alim) b += "  LastOutput := Y;\n";
  b += ""
       "  (* Neumaier-compensated position *)\n  StepX := TS * Y;\n  T := Pos + StepX;\n"
       "  IF ABS(Pos) >= ABS(StepX) THEN\n    PosComp := PosComp + ((Pos - T) + StepX);\n  ELSE\n"
       "    PosComp := PosComp + ((StepX - T) + Pos);\n  END_IF;\n  Pos := T;\n";
  // stop_from(LastCommand)
  b += "  (* predicted stop: src/filter.cpp stop_from *)\n";
  b += future_sum(d, kAccel, "  ", "ALevel", "Future");
  b += "  ToAccel := -Cmd;\n  ToDecel := 0.0;\n";
  if (d.dual) {
    b += future_sum(d, kDecel, "  ", "DLevel", "FD");
    b += "  Future := Future + FD;\n";
    if (balanced) {
      b += "  IF Cmd <> 0.0 THEN\n";
      b += sign("    ", "Cmd");
      b += owed_back(d, "    ");
      b += "    Back := LIMIT(0.0, MAX(Excess, OB), ABS(Cmd));\n  ELSE\n    Back := 0.0;\n  END_IF;\n";
    } else {
      b += "  Back := 0.0;\n";
    }
    b += sign("  ", "Cmd");
    b += "  ToAccel := -SG * Back;\n  ToDecel := -Cmd - ToAccel;\n"
         "  Future := Future - (ACCEL_MOMENT * ToAccel + DECEL_MOMENT * ToDecel);\n";
  } else {
    b += "  Future := Future - (ACCEL_MOMENT * ToAccel + 0.0);\n";
  }
  b += "  Velocity := Y;\n  Position := Pos + PosComp;\n  PredictedStop := Pos + PosComp + TS * Future;\n"
       "  Status := St;\nEND_IF;\n";
  s += b;
  s += "END_FUNCTION_BLOCK\n";
  return s;
}

// PROGRAM NAME_TEST: one bench sample per cycle (no long loop to trip a PLC watchdog); Done is set
// at the end, Failures counts checkpoints off by more than 1e-9 (relative to max(1, |x|)).
std::string print_st_bench(const FilterDescription& d) {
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
  return subst(R"((* @N@_TEST - generated by `inshape export --format st`: the test bench of @N@. Call it from a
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
END_VAR
VAR CONSTANT
  SEG_LEVEL : ARRAY[0..@NS@] OF LREAL := [@LV@];
  SEG_SAMPLES : ARRAY[0..@NS@] OF LINT := [@LS@];
  SEG_JITTER : ARRAY[0..@NS@] OF BOOL := [@LJ@];
  CHECK_SAMPLE : ARRAY[0..@NC@] OF LINT := [@KS@];
  CHECK_VELOCITY : ARRAY[0..@NC@] OF LREAL := [@VS@];
  CHECK_POSITION : ARRAY[0..@NC@] OF LREAL := [@XS@];
  CHECK_STOP : ARRAY[0..@NC@] OF LREAL := [@SS@];
END_VAR

IF NOT Done THEN
  U := SEG_LEVEL[Seg];
  IF SEG_JITTER[Seg] THEN
    IF K MOD 7 = 3 THEN
      U := U + 0.01;
    END_IF;
    IF K MOD 11 = 5 THEN
      U := U - 0.01;
    END_IF;
  END_IF;
  Filter(Command := U, Reset := FALSE);
  IF Check <= @NC@ THEN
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
  K := K + 1;
  InSeg := InSeg + 1;
  IF InSeg >= SEG_SAMPLES[Seg] THEN
    InSeg := 0;
    Seg := Seg + 1;
    IF Seg > @NS@ THEN
      Done := TRUE;
    END_IF;
  END_IF;
END_IF;
END_PROGRAM
)",
               {{"@LV@", lv}, {"@LS@", ls}, {"@LJ@", lj}, {"@KS@", ks}, {"@VS@", vs}, {"@XS@", xs}, {"@SS@", ss},
                {"@NS@", std::to_string(ns)}, {"@NC@", std::to_string(nc)}, {"@SAMPLES@", std::to_string(b.samples)},
                {"@N@", d.name}});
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
  x += "<project xmlns=\"http://www.plcopen.org/xml/tc6_0201\">\n";
  x += "  <fileHeader companyName=\"inshape\" productName=\"inshape export\" productVersion=\"0.1.0\" "
       "creationDateTime=\"1970-01-01T00:00:00\" />\n";
  x += fmt::format("  <contentHeader name=\"{}\">\n    <coordinateInfo>\n      <fbd><scaling x=\"1\" y=\"1\" /></fbd>\n"
                   "      <ld><scaling x=\"1\" y=\"1\" /></ld>\n      <sfc><scaling x=\"1\" y=\"1\" /></sfc>\n"
                   "    </coordinateInfo>\n  </contentHeader>\n",
                   d.name);
  x += "  <types>\n    <dataTypes />\n    <pous>\n";
  x += fmt::format("      <pou name=\"{}\" pouType=\"functionBlock\">\n        <interface>\n", d.name);
  x += vars;
  x += "        </interface>\n        <body>\n          <ST>\n            <xhtml xmlns=\"http://www.w3.org/1999/xhtml\">";
  x += xml_escape(body);
  x += "</xhtml>\n          </ST>\n        </body>\n      </pou>\n    </pous>\n  </types>\n";
  x += "  <instances>\n    <configurations />\n  </instances>\n</project>\n";
  return x;
}

}  // namespace inshape::detail
