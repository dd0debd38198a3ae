// inshape export --format st: an IEC 61131-3 Structured Text FUNCTION_BLOCK, and the same block in a
// PLCopen TC6 XML project file (imports into CODESYS, TwinCAT, Machine Expert).
//
// Portable subset (tests/python/st_check.py checks every generated file against it): one
// FUNCTION_BLOCK, VAR_INPUT / VAR_OUTPUT / VAR / VAR CONSTANT, types LREAL, BOOL, DWORD, DINT, LINT
// and ARRAY[0..N] OF them, assignments, IF/ELSIF/ELSE, FOR, the standard functions ABS, MAX, MIN,
// LIMIT and the *_TO_* conversions (the hoisting block adds SQRT, EXP, SIN, COS). No pointers, no
// methods, no RETURN, no WHILE/EXIT (every loop has a fixed bound).
//
// The body is src/filter.cpp's update() and stop_from() as in print_c.cpp (with the drive limits):
// the same expressions in the same order. The helpers u_at/p_at/shaped/future_sum are expanded
// inline (functions could not reach the block's arrays without VAR_IN_OUT). One printer serves both
// variants: with a hoisting range (d.hoisting) the same body gets its optional sections (the
// shapers held in variables, the retune on a changed CableLength / Frequency input, the switch in
// flight in shaped / future_sum, next_view in the predicted stop), as print_c.cpp's hoisting C.
#include <algorithm>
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
std::string table_decl(const TapTable& t, const char* w, bool moment = true) {
  return fmt::format("  {0}_AMP : ARRAY[0..{1}] OF LREAL := [{2}];\n  {0}_DELAY : ARRAY[0..{1}] OF DINT := [{3}];\n",
                     w, t.amplitude.size() - 1, reals(t.amplitude), dints(t.delay)) +
         (moment ? fmt::format("  {}_MOMENT : LREAL := {};\n", w, st_real(t.moment)) : std::string());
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


// ---- hoisting (d.hoisting): the shapers live in the block's variables and are re-digitized at run
// time, as print_c.cpp's hoisting variant and src/filter.cpp retune() (switch in flight, held
// retune, next_view). Shaper storage: slot S holds taps SAmp/SDelay[S * MAX_TAPS + J], STaps[S],
// SMoment[S], SAbsSum[S], SMaxDelay[S]. Slots: 0/1 acceleration active/retiring, 2/3 deceleration
// active/retiring, 4/5 the pending retune, 6/7 the digitizer's output before it is accepted.
// The block's retune input starts at the export's value (so an unwired input never retunes).
double hoist_initial(const FilterDescription& d) {
  const HoistRange& hr = d.hoist;
  if (!hr.by_cable_length) return d.frequency_hz;
  return hr.initial > 0 ? hr.initial : hr.gravity / std::pow(2.0 * 3.141592653589793 * d.frequency_hz, 2);
}

struct HPipe {
  const char* p;  // "A" or "D"
  int active, retiring, pending, fresh;
};
constexpr HPipe kHA{"A", 0, 1, 4, 6}, kHD{"D", 2, 3, 5, 7};

std::string tap(const std::string& arr, const std::string& slot, const std::string& j = "J") {
  return fmt::format("{}[{} * MAX_TAPS + {}]", arr, slot, j);
}
// copy shaper slot src to dst (C struct assignment)
std::string h_copy(int src, int dst, const std::string& ind) {
  const std::string a = std::to_string(src), b = std::to_string(dst);
  return fmt::format("{0}FOR J := 0 TO STaps[{1}] - 1 DO\n{0}  {3} := {4};\n{0}  {5} := {6};\n{0}END_FOR;\n"
                     "{0}STaps[{2}] := STaps[{1}];\n{0}SMoment[{2}] := SMoment[{1}];\n{0}SAbsSum[{2}] := SAbsSum[{1}];\n"
                     "{0}SMaxDelay[{2}] := SMaxDelay[{1}];\n",
                     ind, a, b, tap("SAmp", b), tap("SAmp", a), tap("SDelay", b), tap("SDelay", a));
}
// DigitalShaper::finish (print_c.cpp NAME_shaper_finish): ShOk := the gain is 1 within 1e-9.
std::string h_finish(const std::string& slot, const std::string& ind) {
  return fmt::format("{0}Gain := 0.0;\n{0}SMoment[{1}] := 0.0;\n{0}SAbsSum[{1}] := 0.0;\n{0}SMaxDelay[{1}] := 0;\n"
                     "{0}FOR J := 0 TO STaps[{1}] - 1 DO\n{0}  Gain := Gain + {2};\n"
                     "{0}  SMoment[{1}] := SMoment[{1}] + {2} * DINT_TO_LREAL({3});\n"
                     "{0}  SAbsSum[{1}] := SAbsSum[{1}] + ABS({2});\n{0}  IF {3} > SMaxDelay[{1}] THEN\n"
                     "{0}    SMaxDelay[{1}] := {3};\n{0}  END_IF;\n{0}END_FOR;\n{0}ShOk := ABS(Gain - 1.0) <= 1.0E-9;\n",
                     ind, slot, tap("SAmp", slot), tap("SDelay", slot));
}
std::string h_load(int slot, const char* table, std::size_t taps, const std::string& ind) {
  const std::string s = std::to_string(slot);
  return fmt::format("{0}FOR J := 0 TO {1} DO\n{0}  {2} := {3}_AMP[J];\n{0}  {4} := {3}_DELAY[J];\n{0}END_FOR;\n"
                     "{0}STaps[{5}] := {6};\n",
                     ind, taps - 1, tap("SAmp", s), table, tap("SDelay", s), s, taps) +
         h_finish(s, ind);
}
std::string h_identity(int slot, const std::string& ind) {
  const std::string s = std::to_string(slot);
  return fmt::format("{0}{1} := 1.0;\n{0}{2} := 0;\n{0}STaps[{3}] := 1;\n", ind, tap("SAmp", s, "0"), tap("SDelay", s, "0"), s) +
         h_finish(s, ind);
}
std::string h_pipe_reset(const FilterDescription& d, HPipe q, const std::string& ind) {
  return fmt::format("{0}{1}Switching := FALSE;\n{0}{1}SwitchIndex := 0;\n{0}{1}USwitch := 0.0;\n{0}{1}PSwitch := 0.0;\n", ind,
                     q.p) +
         pipe_reset(d, q.p[0] == 'A' ? kAccel : kDecel, ind);
}
// Reach := the longest delay of the pipeline's active and retiring shapers (the switch's end).
std::string h_reach(HPipe q, const std::string& ind) {
  return fmt::format("{}Reach := DINT_TO_LINT(MAX(SMaxDelay[{}], SMaxDelay[{}]));\n", ind, q.retiring, q.active);
}
// start_switch: the retiring shaper finishes the changes made so far, the pending one takes the new.
std::string h_start_switch(const FilterDescription& d, HPipe q, const std::string& ind) {
  return h_copy(q.active, q.retiring, ind) + h_copy(q.pending, q.active, ind) +
         fmt::format("{0}{1}Switching := TRUE;\n{0}{1}SwitchIndex := K;\n{0}{1}USwitch := {1}Level;\n{0}I := K;\n", ind, q.p) +
         p_at(d, q.p[0] == 'A' ? kAccel : kDecel, ind, std::string(q.p) + "PSwitch");
}
// target := y_p[K] (shaped); with a switch in flight, changes up to the switch finish through the
// retiring shaper.
std::string h_shaped(const FilterDescription& d, HPipe q, const std::string& ind, const std::string& target) {
  const Pipe pp = q.p[0] == 'A' ? kAccel : kDecel;
  const std::string a = std::to_string(q.active), r = std::to_string(q.retiring), in2 = ind + "  ", in3 = ind + "    ";
  std::string s = fmt::format("{0}{1} := 0.0;\n{0}IF NOT {2}Switching THEN\n", ind, target, q.p);
  s += fmt::format("{0}FOR J := 0 TO STaps[{1}] - 1 DO\n{0}  I := K - DINT_TO_LINT({2});\n{3}{0}  {4} := {4} + {5} * V;\n"
                   "{0}END_FOR;\n",
                   in2, a, tap("SDelay", a), u_at(d, pp, in3, "V"), target, tap("SAmp", a));
  s += ind + "ELSE\n";
  s += fmt::format("{0}FOR J := 0 TO STaps[{1}] - 1 DO\n{0}  I := K - DINT_TO_LINT({2});\n{0}  IF I >= {3}SwitchIndex THEN\n"
                   "{0}    V := {3}USwitch;\n{0}  ELSE\n{4}{0}  END_IF;\n{0}  {5} := {5} + {6} * V;\n{0}END_FOR;\n",
                   in2, r, tap("SDelay", r), q.p, u_at(d, pp, in3 + "  ", "V"), target, tap("SAmp", r));
  s += fmt::format("{0}FOR J := 0 TO STaps[{1}] - 1 DO\n{0}  I := K - DINT_TO_LINT({2});\n{0}  IF I >= {3}SwitchIndex THEN\n"
                   "{4}{0}    {5} := {5} + {6} * (V - {3}USwitch);\n{0}  END_IF;\n{0}END_FOR;\n",
                   in2, a, tap("SDelay", a), q.p, u_at(d, pp, in3, "V"), target, tap("SAmp", a));
  return s + ind + "END_IF;\n";
}
// NextSw := a retune starts at the next step (switch_starts_next).
std::string h_next(const FilterDescription& d, const std::string& ind) {
  std::string s = fmt::format("{0}NextSw := Pending;\n", ind);
  s += h_reach(kHA, ind) + fmt::format("{0}IF ASwitching AND (K - ASwitchIndex <= Reach) THEN\n{0}  NextSw := FALSE;\n{0}END_IF;\n", ind);
  if (d.dual)
    s += h_reach(kHD, ind) + fmt::format("{0}IF DSwitching AND (K - DSwitchIndex <= Reach) THEN\n{0}  NextSw := FALSE;\n{0}END_IF;\n", ind);
  return s;
}
// The view of pipeline q for the next change (view_of, or next_view when NextSw): VA/VR the slots
// of its active/retiring shaper, VSw/VSi/VU/VP its switch.
std::string h_view(const FilterDescription& d, HPipe q, const std::string& ind) {
  const Pipe pp = q.p[0] == 'A' ? kAccel : kDecel;
  return fmt::format("{0}IF NextSw THEN\n{0}  VA := {2};\n{0}  VR := {3};\n{0}  VSw := TRUE;\n{0}  VSi := K;\n{0}  VU := {1}Level;\n"
                     "{0}  I := K;\n{5}{0}ELSE\n{0}  VA := {3};\n{0}  VR := {4};\n{0}  VSw := {1}Switching;\n{0}  VSi := {1}SwitchIndex;\n"
                     "{0}  VU := {1}USwitch;\n{0}  VP := {1}PSwitch;\n{0}END_IF;\n",
                     ind, q.p, q.pending, q.active, q.retiring, p_at(d, pp, ind + "  ", "VP"));
}
// PW := sum of U[min(i, VSi)] over i in (K - DD, K] (frozen_window).
std::string h_frozen(const FilterDescription& d, Pipe pp, const std::string& ind) {
  return fmt::format("{0}I := K + 1 - DINT_TO_LINT(DD);\n{0}IF I > VSi THEN\n{0}  PW := DINT_TO_LREAL(DD) * VU;\n{0}ELSE\n"
                     "{0}  I := I - 1;\n{1}{0}  PW := (VP - PW) + LINT_TO_LREAL(K - VSi) * VU;\n{0}END_IF;\n",
                     ind, p_at(d, pp, ind + "  ", "PW"));
}
// target := sum_{m > K} (y_p[m] - final) for the view (future_sum).
std::string h_future(const FilterDescription& d, HPipe q, const std::string& ind, const std::string& final_level,
                     const std::string& target) {
  const Pipe pp = q.p[0] == 'A' ? kAccel : kDecel;
  const std::string in2 = ind + "  ", in3 = ind + "    ";
  std::string s = fmt::format("{0}I := K;\n{1}{0}FS := 0.0;\n{0}IF NOT VSw THEN\n", ind, p_at(d, pp, ind, "PK"));
  s += fmt::format("{0}FOR J := 0 TO STaps[VA] - 1 DO\n{0}  I := K - DINT_TO_LINT({1});\n{2}{0}  FS := FS + {3} * (PK - V);\n"
                   "{0}END_FOR;\n{0}{4} := FS - SMoment[VA] * {5};\n",
                   in2, tap("SDelay", "VA"), p_at(d, pp, in3, "V"), tap("SAmp", "VA"), target, final_level);
  s += ind + "ELSE\n";
  s += fmt::format("{0}FOR J := 0 TO STaps[VR] - 1 DO\n{0}  DD := {1};\n{2}{0}  FS := FS + {3} * (PW - DINT_TO_LREAL(DD) * VU);\n"
                   "{0}END_FOR;\n",
                   in2, tap("SDelay", "VR"), h_frozen(d, pp, in3), tap("SAmp", "VR"));
  s += fmt::format("{0}FOR J := 0 TO STaps[VA] - 1 DO\n{0}  DD := {1};\n{0}  I := K - DINT_TO_LINT(DD);\n{2}{3}"
                   "{0}  FS := FS + {4} * (((PK - V) - PW) - DINT_TO_LREAL(DD) * ({5} - VU));\n{0}END_FOR;\n{0}{6} := FS;\n",
                   in2, tap("SDelay", "VA"), p_at(d, pp, in3, "V"), h_frozen(d, pp, in3), tap("SAmp", "VA"), final_level, target);
  return s + ind + "END_IF;\n";
}
// OB := the acceleration lag owed back for direction SG (owed_back with the views).
std::string h_owed_back(const FilterDescription& d, const std::string& ind) {
  return h_next(d, ind) + h_view(d, kHA, ind) +
         fmt::format("{0}IF NextSw THEN\n{0}  DM := SMoment[VA] - SMoment[5];\n{0}ELSE\n{0}  DM := SMoment[VA] - SMoment[2];\n"
                     "{0}END_IF;\n{0}IF NOT (DM > 0.0) THEN\n{0}  OB := 0.0;\n{0}ELSE\n{1}{0}  OB := -SG * FA / DM;\n{0}END_IF;\n",
                     ind, h_future(d, kHA, ind + "  ", "ALevel", "FA"));
}
// Retune to NewF (OperatorFilter::prepare + retune; print_c.cpp NAME_set_frequency and
// NAME_digitize: Shaper::retuned + Shaper::digitized(kSplitKeepMode), the same operations in the
// same order). Ok := accepted (then the retune is pending).
std::string h_retune(const FilterDescription& d) {
  const bool shaped_decel = d.decel_shaper.has_value();
  std::string s = "    Ok := (NewF >= F_MIN) AND (NewF <= F_MAX);\n";
  s += fmt::format("    FOR W := 0 TO {} DO\n      IF Ok THEN\n", shaped_decel ? 1 : 0);
  s += R"(        GB := IMP_BASE[W];
        GN := IMP_COUNT[W];
        GS := 6 + W;
        Factor := F0 / NewF;
        Omega := 2.0 * PI * NewF;
        Root := SQRT(1.0 - DAMPING * DAMPING);
        Wd := Omega * Root;
        Sigma := Omega * DAMPING;
        GM := 0;
        Worst := 0.0;
        IF NOT (NewF > 0.0) OR (TS > (1.0 / NewF) / Root / 4.0) THEN (* Mode::damped_period() / 4 *)
          Ok := FALSE;
        END_IF;
      END_IF;
      IF Ok THEN
        FOR GI := 0 TO GN - 1 DO (* Shaper::time_scaled *)
          GTm[GI] := IMP_T0[GB + GI] * Factor;
        END_FOR;
        Sum := 0.0;
        FOR GI := 0 TO GN - 1 DO
          Sum := Sum + IMP_A0[GB + GI];
        END_FOR;
        Mom := 0.0;
        FOR GI := 0 TO GN - 1 DO
          Mom := Mom + IMP_A0[GB + GI] * GTm[GI];
        END_FOR;
        FOR GI := 0 TO GN - 1 DO
          Posn := GTm[GI] / TS;
          IF NOT ((Posn >= 0.0) AND (Posn <= 1.0E9)) THEN
            Ok := FALSE;
          END_IF;
          IF Ok THEN
            (* floor(Posn) whichever way LREAL_TO_DINT rounds; then C round(): half away from zero *)
            GK := LREAL_TO_DINT(Posn);
            IF DINT_TO_LREAL(GK) > Posn THEN
              GK := GK - 1;
            END_IF;
            Nearest := GK;
            IF Posn - DINT_TO_LREAL(GK) >= 0.5 THEN
              Nearest := GK + 1;
            END_IF;
            IF ABS(Posn - DINT_TO_LREAL(Nearest)) < 1.0E-9 THEN (* exact multiples are not split *)
              GK := Nearest;
              Fr := 0.0;
            ELSE
              Fr := Posn - DINT_TO_LREAL(GK);
            END_IF;
            FOR GP := 0 TO 1 DO
              IF (GP = 0) OR (Fr > 0.0) THEN
                KK := GK + GP;
                IF GP = 0 THEN
                  Part := IMP_A0[GB + GI] * (1.0 - Fr);
                ELSE
                  Part := IMP_A0[GB + GI] * Fr;
                END_IF;
                GC := 0;
                FOR GJ := 0 TO GM - 1 DO
                  IF (GC = GJ) AND (GKey[GJ] < KK) THEN
                    GC := GJ + 1;
                  END_IF;
                END_FOR;
                Found := FALSE;
                IF GC < GM THEN
                  IF GKey[GC] = KK THEN
                    Found := TRUE;
                  END_IF;
                END_IF;
                IF Found THEN
                  GVal[GC] := GVal[GC] + Part;
                ELSE
                  FOR GJ := 0 TO GM - GC - 1 DO
                    GKey[GM - GJ] := GKey[GM - GJ - 1];
                    GVal[GM - GJ] := GVal[GM - GJ - 1];
                  END_FOR;
                  GKey[GC] := KK;
                  GVal[GC] := 0.0 + Part;
                  GM := GM + 1;
                END_IF;
              END_IF;
            END_FOR;
          END_IF;
        END_FOR;
      END_IF;
      IF Ok THEN
        FOR GJ := GM TO 3 DO
          GKey[GJ] := GKey[GJ - 1] + 1;
          GVal[GJ] := 0.0;
        END_FOR;
        IF GM < 4 THEN
          GM := 4;
        END_IF;
        TRef := GTm[GN - 1]; (* Shaper::duration() *)
        Re := 0.0;
        Im := 0.0;
        FOR GI := 0 TO GN - 1 DO (* detail::vibration_vector *)
          G := IMP_A0[GB + GI] * EXP(Sigma * (GTm[GI] - TRef));
          Re := Re + G * COS(Wd * GTm[GI]);
          Im := Im + G * SIN(Wd * GTm[GI]);
        END_FOR;
        GWanted[0] := Sum;
        GWanted[1] := Mom;
        GWanted[2] := Re;
        GWanted[3] := Im;
        FOR GC := 0 TO GM - 1 DO
          Tk := DINT_TO_LREAL(GKey[GC]) * TS;
          G := EXP(Sigma * (Tk - TRef));
          GQ[GC] := 1.0;
          GQ[SLOTS + GC] := Tk;
          GQ[2 * SLOTS + GC] := G * COS(Wd * Tk);
          GQ[3 * SLOTS + GC] := G * SIN(Wd * Tk);
        END_FOR;
        FOR GI := 0 TO 3 DO
          GResid[GI] := GWanted[GI];
          FOR GC := 0 TO GM - 1 DO
            GResid[GI] := GResid[GI] - GQ[GI * SLOTS + GC] * GVal[GC];
          END_FOR;
        END_FOR;
        FOR GC := 0 TO GM - 1 DO
          GSplit[GC] := GVal[GC];
        END_FOR;
        (* Rows R = Rg^T Q^T (Gram-Schmidt, twice for orthogonality); min-norm delta = Q z, Rg^T z = resid *)
        FOR GI := 0 TO 3 DO
          IF Ok THEN
            Norm0 := 0.0;
            Norm := 0.0;
            FOR GC := 0 TO GM - 1 DO
              Norm0 := Norm0 + GQ[GI * SLOTS + GC] * GQ[GI * SLOTS + GC];
            END_FOR;
            FOR GJ := 0 TO 3 DO
              GR[GJ * 4 + GI] := 0.0;
            END_FOR;
            FOR GP := 0 TO 1 DO
              FOR GJ := 0 TO GI - 1 DO
                Dot := 0.0;
                FOR GC := 0 TO GM - 1 DO
                  Dot := Dot + GQ[GJ * SLOTS + GC] * GQ[GI * SLOTS + GC];
                END_FOR;
                FOR GC := 0 TO GM - 1 DO
                  GQ[GI * SLOTS + GC] := GQ[GI * SLOTS + GC] - Dot * GQ[GJ * SLOTS + GC];
                END_FOR;
                GR[GJ * 4 + GI] := GR[GJ * 4 + GI] + Dot;
              END_FOR;
            END_FOR;
            FOR GC := 0 TO GM - 1 DO
              Norm := Norm + GQ[GI * SLOTS + GC] * GQ[GI * SLOTS + GC];
            END_FOR;
            Norm := SQRT(Norm);
            IF NOT (Norm > 1.0E-13 * SQRT(Norm0)) THEN (* rank deficient *)
              Ok := FALSE;
            ELSE
              GR[GI * 4 + GI] := Norm;
              FOR GC := 0 TO GM - 1 DO
                GQ[GI * SLOTS + GC] := GQ[GI * SLOTS + GC] / Norm;
              END_FOR;
            END_IF;
          END_IF;
        END_FOR;
      END_IF;
      IF Ok THEN
        FOR GI := 0 TO 3 DO
          GZ[GI] := GResid[GI];
          FOR GJ := 0 TO GI - 1 DO
            GZ[GI] := GZ[GI] - GR[GJ * 4 + GI] * GZ[GJ];
          END_FOR;
          GZ[GI] := GZ[GI] / GR[GI * 4 + GI];
        END_FOR;
        FOR GC := 0 TO GM - 1 DO
          FOR GI := 0 TO 3 DO
            GVal[GC] := GVal[GC] + GZ[GI] * GQ[GI * SLOTS + GC];
          END_FOR;
        END_FOR;
        (* the constraints after the correction (the C++ check, 1e-9 x (1 + |sum A t|)) *)
        Scale := 1.0 + ABS(Mom);
        FOR GI := 0 TO 3 DO
          Gap := GWanted[GI];
          FOR GC := 0 TO GM - 1 DO
            Tk := DINT_TO_LREAL(GKey[GC]) * TS;
            G := EXP(Sigma * (Tk - TRef));
            IF GI = 0 THEN
              Row := 1.0;
            ELSIF GI = 1 THEN
              Row := Tk;
            ELSIF GI = 2 THEN
              Row := G * COS(Wd * Tk);
            ELSE
              Row := G * SIN(Wd * Tk);
            END_IF;
            Gap := Gap - Row * GVal[GC];
          END_FOR;
          IF ABS(Gap) > Worst THEN
            Worst := ABS(Gap);
          END_IF;
        END_FOR;
        IF NOT (Worst <= 1.0E-9 * Scale) THEN
          Ok := FALSE;
        END_IF;
      END_IF;
      IF Ok THEN (* a positive shaper stays positive, else the plain split (Shaper::digitized) *)
        Positive := TRUE;
        FOR GI := 0 TO GN - 1 DO
          IF NOT (IMP_A0[GB + GI] >= 0.0) THEN
            Positive := FALSE;
          END_IF;
        END_FOR;
        StaysPositive := TRUE;
        FOR GC := 0 TO GM - 1 DO
          IF NOT (GVal[GC] >= 0.0) THEN
            StaysPositive := FALSE;
          END_IF;
        END_FOR;
        IF Positive AND NOT StaysPositive THEN
          FOR GC := 0 TO GM - 1 DO
            GVal[GC] := GSplit[GC];
          END_FOR;
        END_IF;
      END_IF;
      IF Ok THEN (* DigitalShaper::from: the occupied samples, in order *)
        STaps[GS] := 0;
        FOR GC := 0 TO GM - 1 DO
          IF Ok AND ((GKey[GC] = 0) OR (GVal[GC] <> 0.0)) THEN
            IF (STaps[GS] = MAX_TAPS) OR (DINT_TO_LINT(GKey[GC]) > CAPACITY) THEN
              Ok := FALSE;
            ELSE
              SAmp[GS * MAX_TAPS + STaps[GS]] := GVal[GC];
              SDelay[GS * MAX_TAPS + STaps[GS]] := GKey[GC];
              STaps[GS] := STaps[GS] + 1;
            END_IF;
          END_IF;
        END_FOR;
      END_IF;
      IF Ok THEN
)";
  s += h_finish("GS", "        ");
  s += "        Ok := ShOk;\n      END_IF;\n    END_FOR;\n";
  s += "    IF Ok THEN (* hand over: latest wins *)\n";
  s += h_copy(6, 4, "      ");
  if (shaped_decel) s += h_copy(7, 5, "      ");
  s += "      Pending := TRUE;\n      TunedFrequency := NewF;\n    END_IF;\n";
  return s;
}
}  // namespace

std::string print_st(const FilterDescription& d) {
  const bool balanced = d.dual && d.policy == ChangePolicy::kBalanced;
  const bool hoist = d.hoisting, shaped_decel = d.decel_shaper.has_value();
  const HoistRange& hr = d.hoist;
  // The retune input: CableLength [m] or Frequency [Hz], starting at the export's value.
  const std::string in_name = hr.by_cable_length ? "CableLength" : "Frequency";
  const double in0 = hoist_initial(d);
  std::string s;
  s += fmt::format("(* {} - generated by `inshape export --format st`: an operator filter (input shaper), IEC 61131-3\n",
                   d.name);
  s += "   Structured Text, portable subset (LREAL, fixed-size ARRAYs, no pointers, no OOP).\n";
  s += describe_text(d, "   ");
  s += "   Call once every Ts (a cyclic task of exactly that period) with the operator's velocity Command.\n"
       "   Reset = TRUE: back to rest at position 0 (Command ignored while TRUE).\n"
       "   Status bits: 16#4 invalid Command (NaN/inf), 16#40 |Command| out of range; the previous\n"
       "   Command is held instead. Same algorithm as inshape's C++ OperatorFilter (no retune). *)\n";
  if (hoist) {
    // The fixed block's last line says "no retune": the hoisting block says what its retune does.
    s.resize(s.size() - std::string(" (no retune). *)\n").size());
    s += fmt::format(
        " with retune().\n"
        "   Hoisting: {0} [{1}] in [{2}, {3}]; when it differs from the value of the previous cycle\n"
        "   the shapers are re-digitized for it before this cycle's sample (allocation-free, bounded time):\n"
        "   changes already made finish on their old timing, new ones use the new shapers (bumpless).\n"
        "   Status 16#8: a retune waits for the switch in flight; 16#10: {0} is out of range (or NaN) or\n"
        "   cannot be digitized, the tuning is unchanged (until a valid value arrives). Reset also returns\n"
        "   the tuning to the export's ({4}); the next cycle retunes to {0} if it differs. *)\n",
        in_name, hr.by_cable_length ? "m" : "Hz", st_real(hr.min), st_real(hr.max), st_real(in0));
  }
  s += fmt::format("FUNCTION_BLOCK {}\n", d.name);
  s += "VAR_INPUT\n  Command : LREAL; (* velocity command *)\n  Reset : BOOL;\n";
  if (hoist)
    s += fmt::format("  {} : LREAL := {}; (* [{}]: retunes when it changes *)\n", in_name, st_real(in0),
                     hr.by_cable_length ? "m" : "Hz");
  s += "END_VAR\n";
  s += "VAR_OUTPUT\n  Velocity : LREAL; (* shaped velocity command *)\n  Position : LREAL; (* integral of Velocity *)\n"
       "  PredictedStop : LREAL; (* rest position if Command is 0 from the next cycle *)\n  Status : DWORD;\n";
  if (hoist) s += "  TunedFrequency : LREAL; (* [Hz] of the last accepted retune *)\n";
  s += "END_VAR\n";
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
  if (lim.clamp && !hoist)
    s += fmt::format("  CLAMP_GAIN : LREAL := {}; (* max sum |A| of the shapers *)\n", st_real(d.clamp_gain));
  if (!hoist) {
    s += table_decl(d.accel, "ACCEL");
    if (d.dual) s += table_decl(d.decel, "DECEL");
  } else {
    std::size_t nmax = d.accel_shaper.size();
    if (shaped_decel) nmax = std::max(nmax, d.decel_shaper->size());
    s += "  MAX_TAPS : DINT := 64;\n";
    s += fmt::format("  SLOTS : DINT := {}; (* samples a digitized shaper can occupy: 2 per impulse + 4 *)\n", 2 * nmax + 4);
    s += fmt::format("  F0 : LREAL := {}; (* [Hz]: the mode the shapers below were designed for *)\n", st_real(d.frequency_hz));
    s += fmt::format("  DAMPING : LREAL := {};\n  F_MIN : LREAL := {};\n  F_MAX : LREAL := {};\n  PI : LREAL := 3.141592653589793;\n",
                     st_real(d.damping), st_real(hr.frequency_min()), st_real(hr.frequency_max()));
    if (hr.by_cable_length)
      s += fmt::format("  GRAVITY : LREAL := {};\n  LENGTH_MIN : LREAL := {};\n  LENGTH_MAX : LREAL := {};\n",
                       st_real(hr.gravity), st_real(hr.min), st_real(hr.max));
    // The continuous shapers at F0, one after the other (Shaper::retuned scales their times by F0 / f).
    std::vector<double> a0, t0;
    for (std::size_t i = 0; i < d.accel_shaper.size(); ++i) a0.push_back(d.accel_shaper[i].amplitude), t0.push_back(d.accel_shaper[i].time);
    if (shaped_decel)
      for (std::size_t i = 0; i < d.decel_shaper->size(); ++i)
        a0.push_back((*d.decel_shaper)[i].amplitude), t0.push_back((*d.decel_shaper)[i].time);
    const std::size_t na = d.accel_shaper.size(), nw = shaped_decel ? 1 : 0;
    s += "  (* the continuous shapers at F0: acceleration, then deceleration *)\n";
    s += fmt::format("  IMP_A0 : ARRAY[0..{0}] OF LREAL := [{1}];\n  IMP_T0 : ARRAY[0..{0}] OF LREAL := [{2}]; (* [s] *)\n",
                     a0.size() - 1, reals(a0), reals(t0));
    s += fmt::format("  IMP_BASE : ARRAY[0..{0}] OF DINT := [{1}];\n  IMP_COUNT : ARRAY[0..{0}] OF DINT := [{2}];\n", nw,
                     shaped_decel ? fmt::format("0, {}", na) : "0",
                     shaped_decel ? fmt::format("{}, {}", na, d.decel_shaper->size()) : std::to_string(na));
    s += "  (* the tables at F0, digitized by the C++ library at export (DigitalShaper::from) *)\n";
    s += table_decl(d.accel, "ACCEL", false);
    if (shaped_decel) s += table_decl(d.decel, "DECEL", false);
  }
  s += "END_VAR\nVAR\n";
  s += pipe_vars(d, kAccel);
  if (d.dual) s += pipe_vars(d, kDecel);
  s += "  K : LINT := -1; (* sample index *)\n  Steady : LINT; (* samples since the command last changed *)\n"
       "  LastCommand : LREAL;\n  Pos : LREAL;\n  PosComp : LREAL; (* Neumaier compensation *)\n"
       "  Peak : LREAL;\n  Excess : LREAL;\n  EA : LREAL;\n  EHeld : LREAL;\n  ETo : LREAL;\n  ZeroSign : LREAL; (* direction of the move that last reached 0 *)\n"
       "  ZeroSince : LINT; (* the sample it reached 0 *)\n  Resume : BOOL;\n"
       "  (* temporaries *)\n  Cmd : LREAL;\n  Prev : LREAL;\n  DAccel : LREAL;\n  DDecel : LREAL;\n  Shrink : LREAL;\n"
       "  Grow : LREAL;\n  Ideal : LREAL;\n  Y : LREAL;\n  YD : LREAL;\n  StepX : LREAL;\n  T : LREAL;\n  V : LREAL;\n"
       "  PK : LREAL;\n  FS : LREAL;\n  FA : LREAL;\n  FD : LREAL;\n  DM : LREAL;\n  OB : LREAL;\n  SG : LREAL;\n"
       "  Back : LREAL;\n  FromV : LREAL;\n  Above : LREAL;\n  Below : LREAL;\n  YoungDip : LREAL;\n  Dip : LREAL;\n"
       "  Future : LREAL;\n  ToAccel : LREAL;\n  ToDecel : LREAL;\n  Settled : BOOL;\n  I : LINT;\n  J : DINT;\n"
       "  St : DWORD;\n";
  if (vlim || alim) s += "  LastOutput : LREAL;\n";
  if (lim.clamp) s += "  LastClamp : LINT := -4611686018427387904; (* sample of the last clamping *)\n  PredStatus : DWORD;\n";
  if (hoist) {
    std::size_t nmax = d.accel_shaper.size();
    if (shaped_decel) nmax = std::max(nmax, d.decel_shaper->size());
    const std::size_t slots = 2 * nmax + 4;
    s += "  (* shapers on the sample grid: slot S at S * MAX_TAPS; 0/1 acceleration active/retiring,\n"
         "     2/3 deceleration active/retiring, 4/5 pending retune, 6/7 digitizer output *)\n"
         "  SAmp : ARRAY[0..511] OF LREAL;\n  SDelay : ARRAY[0..511] OF DINT;\n  STaps : ARRAY[0..7] OF DINT;\n"
         "  SMoment : ARRAY[0..7] OF LREAL; (* sum A d [samples] *)\n  SAbsSum : ARRAY[0..7] OF LREAL;\n"
         "  SMaxDelay : ARRAY[0..7] OF DINT;\n";
    s += "  ASwitching : BOOL; (* a switch in flight: the retiring shaper finishes the older changes *)\n"
         "  ASwitchIndex : LINT;\n  AUSwitch : LREAL;\n  APSwitch : LREAL;\n";
    if (d.dual) s += "  DSwitching : BOOL;\n  DSwitchIndex : LINT;\n  DUSwitch : LREAL;\n  DPSwitch : LREAL;\n";
    s += fmt::format("  Loaded : BOOL;\n  Pending : BOOL; (* a retune waits *)\n  Requested : LREAL := {}; (* {} of the last cycle *)\n"
                     "  Rejected : BOOL;\n",
                     st_real(in0), in_name);
    s += "  NextSw : BOOL;\n  VA : DINT;\n  VR : DINT;\n  VSw : BOOL;\n  VSi : LINT;\n  VU : LREAL;\n  VP : LREAL;\n  PW : LREAL;\n"
         "  DD : DINT;\n  Reach : LINT;\n  MA : LREAL;\n  MD : LREAL;\n  Gain : LREAL;\n  ShOk : BOOL;\n  Ok : BOOL;\n"
         "  Found : BOOL;\n  NewF : LREAL;\n  Positive : BOOL;\n  StaysPositive : BOOL;\n";
    s += "  (* the digitizer's temporaries *)\n  W : DINT;\n  GB : DINT;\n  GN : DINT;\n  GS : DINT;\n  GM : DINT;\n  GI : DINT;\n"
         "  GJ : DINT;\n  GC : DINT;\n  GP : DINT;\n  GK : DINT;\n  Nearest : DINT;\n  KK : DINT;\n"
         "  Factor : LREAL;\n  Omega : LREAL;\n  Root : LREAL;\n  Wd : LREAL;\n  Sigma : LREAL;\n  Worst : LREAL;\n  Sum : LREAL;\n"
         "  Mom : LREAL;\n  Posn : LREAL;\n  Fr : LREAL;\n  Part : LREAL;\n  TRef : LREAL;\n  Re : LREAL;\n  Im : LREAL;\n"
         "  G : LREAL;\n  Tk : LREAL;\n  Norm0 : LREAL;\n  Norm : LREAL;\n  Dot : LREAL;\n  Scale : LREAL;\n  Gap : LREAL;\n"
         "  Row : LREAL;\n";
    s += fmt::format("  GTm : ARRAY[0..{0}] OF LREAL;\n  GKey : ARRAY[0..{0}] OF DINT;\n  GVal : ARRAY[0..{0}] OF LREAL;\n  GSplit : ARRAY[0..{0}] OF LREAL;\n"
                     "  GQ : ARRAY[0..{1}] OF LREAL;\n  GR : ARRAY[0..15] OF LREAL;\n  GWanted : ARRAY[0..3] OF LREAL;\n"
                     "  GResid : ARRAY[0..3] OF LREAL;\n  GZ : ARRAY[0..3] OF LREAL;\n",
                     slots - 1, 4 * slots - 1);
  }
  s += "END_VAR\n\n";

  std::string b;  // the body
  if (hoist) {
    // NAME_init's shapers (the first call, and Reset).
    b += "IF Reset OR NOT Loaded THEN (* the shapers at F0 *)\n";
    b += h_load(0, "ACCEL", d.accel.amplitude.size(), "  ") + h_copy(0, 1, "  ") + h_copy(0, 4, "  ");
    if (d.dual) b += (shaped_decel ? h_load(2, "DECEL", d.decel.amplitude.size(), "  ") : h_identity(2, "  ")) +
                     h_copy(2, 3, "  ") + h_copy(2, 5, "  ");
    b += h_pipe_reset(d, kHA, "  ");
    if (d.dual) b += h_pipe_reset(d, kHD, "  ");
    b += fmt::format("  Pending := FALSE;\n  Requested := {};\n  Rejected := FALSE;\n  TunedFrequency := F0;\n  Loaded := TRUE;\n"
                     "END_IF;\n",
                     st_real(in0));
  }
  b += "IF Reset THEN\n";
  b += pipe_reset(d, kAccel, "  ");
  if (d.dual) b += pipe_reset(d, kDecel, "  ");
  b += "  K := -1;\n  Steady := 0;\n  LastCommand := 0.0;\n  Pos := 0.0;\n  PosComp := 0.0;\n  Peak := 0.0;\n"
       "  Excess := 0.0;\n  ZeroSign := 0.0;\n  ZeroSince := 0;\n  Velocity := 0.0;\n  Position := 0.0;\n  PredictedStop := 0.0;\n  Status := 0;\n";
  if (vlim || alim) b += "  LastOutput := 0.0;\n";
  if (lim.clamp) b += "  LastClamp := -4611686018427387904;\n  PredStatus := 0;\n";
  b += "ELSE\n";
  if (hoist) {
    // NAME_set_cable_length / NAME_set_frequency, called before this cycle's step.
    b += fmt::format("  IF {0} <> Requested THEN (* retune (NaN never equals: retried, rejected) *)\n"
                     "    Requested := {0};\n    Rejected := TRUE;\n", in_name);
    if (hr.by_cable_length) {
      b += "    IF (CableLength >= LENGTH_MIN) AND (CableLength <= LENGTH_MAX) THEN (* Mode::from_cable_length *)\n"
           "    NewF := SQRT(GRAVITY / CableLength) / (2.0 * PI);\n";
      b += h_retune(d);
      b += "    Rejected := NOT Ok;\n    END_IF;\n";
    } else {
      b += "    NewF := Frequency;\n";
      b += h_retune(d);
      b += "    Rejected := NOT Ok;\n";
    }
    b += "  END_IF;\n";
  }
  b += "  St := 0;\n  Cmd := Command;\n"
       "  IF (Cmd <> Cmd) OR (ABS(Cmd) > 1.7976931348623157E308) THEN (* NaN or infinite *)\n"
       "    St := St OR 16#00000004;\n    Cmd := LastCommand;\n"
       "  ELSIF ABS(Cmd) > MAX_COMMAND THEN\n    St := St OR 16#00000040;\n    Cmd := LastCommand;\n  END_IF;\n";
  if (hoist) {
    b += "  (* switches in flight end once no tap can still see the frozen history *)\n";
    b += h_reach(kHA, "  ") + "  IF ASwitching AND (K - ASwitchIndex > Reach) THEN\n    ASwitching := FALSE;\n  END_IF;\n";
    if (d.dual)
      b += h_reach(kHD, "  ") + "  IF DSwitching AND (K - DSwitchIndex > Reach) THEN\n    DSwitching := FALSE;\n  END_IF;\n";
    b += std::string("  IF Pending THEN\n    IF ASwitching") + (d.dual ? " OR DSwitching" : "") +
         " THEN\n      St := St OR 16#00000008;\n    ELSE\n";
    b += h_start_switch(d, kHA, "      ");
    if (d.dual) b += h_start_switch(d, kHD, "      ");
    b += "      Pending := FALSE;\n      Steady := 0;\n    END_IF;\n  END_IF;\n";
  }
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
      b += hoist ? h_owed_back(d, "    ") : owed_back(d, "    ");
      b += "    Back := LIMIT(0.0, MAX(Excess, OB), ABS(Shrink));\n    Excess := MAX(0.0, Excess - Back);\n"
           "    DAccel := DAccel - SG * Back;\n    DDecel := DDecel + (Shrink + SG * Back);\n  END_IF;\n";
      // a move back from 0 within the jitter window, the same way, resumes (src/filter.cpp)
      b += "  Resume := FALSE;\n  IF Prev * Cmd < 0.0 THEN\n    Excess := 0.0;\n    Peak := 0.0;\n    ZeroSign := 0.0;\n"
           "  ELSIF Cmd = 0.0 THEN\n    IF Prev <> 0.0 THEN\n      ZeroSince := K;\n";
      b += sign("      ", "Prev");
      b += "      ZeroSign := SG;\n    END_IF;\n  ELSIF Prev = 0.0 THEN\n";
      b += sign("    ", "Cmd");
      b += "    Resume := (SG = ZeroSign) AND (K - ZeroSince <= JITTER_WINDOW);\n    IF NOT Resume THEN\n"
           "      Excess := 0.0;\n      Peak := 0.0;\n    END_IF;\n    ZeroSign := 0.0;\n  END_IF;\n";
      b += "  IF Grow <> 0.0 THEN\n";
      b += sign("    ", "Cmd");
      b += "    FromV := ABS(Cmd) - ABS(Grow);\n    Above := MAX(0.0, ABS(Cmd) - MAX(FromV, Peak));\n"
           "    Below := ABS(Grow) - Above;\n    Back := 0.0;\n    IF (Below > 0.0) AND NOT Resume THEN\n"
           "      I := K - JITTER_WINDOW;\n";
      b += u_at(d, kDecel, "      ", "V");
      b += "      YoungDip := SG * (V - DLevel);\n      Dip := Excess + Peak - FromV;\n"
           "      Back := LIMIT(0.0, MIN(MIN(YoungDip, Dip), DIP_RETURN_FRACTION * Peak), Below);\n"
           "    END_IF;\n    IF Below > 0.0 THEN\n      Excess := Excess + (Below - Back);\n    END_IF;\n"
           "    DAccel := DAccel + SG * (ABS(Grow) - Back);\n    DDecel := DDecel + SG * Back;\n  END_IF;\n"
           "  Peak := MAX(Peak, ABS(Cmd));\n";
    }
  }
  b += "  LastCommand := Cmd;\n  K := K + 1;\n  IF Cmd = Prev THEN\n    Steady := Steady + 1;\n  ELSE\n    Steady := 0;\n"
       "  END_IF;\n";
  b += !hoist ? "  Settled := Steady > CAPACITY;\n"
              : std::string("  Settled := (Steady > CAPACITY) AND NOT ASwitching") + (d.dual ? " AND NOT DSwitching" : "") + ";\n";
  b += "  IF Settled THEN (* re-anchor: exact output, no drift *)\n"
       "    ALevel := Cmd;\n    AAnchor := K + 1;\n    AAnchorLevel := ALevel;\n";
  if (d.dual) b += "    DLevel := 0.0;\n    DAnchor := K + 1;\n    DAnchorLevel := DLevel;\n";
  b += "  ELSE\n";
  if (d.estop) {
    // src/filter.cpp update(): an E-stop fall drops the acceleration in flight.
    b += "    IF (Prev * Cmd < 0.0) OR (ABS(Cmd) < ABS(Prev)) THEN (* E-stop: drop the acceleration in flight *)\n";
    b += pipe_write(d, kAccel, "      ");
    b += hoist ? h_shaped(d, kHA, "      ", "EA") : shaped(d, kAccel, "      ", "EA");
    if (hoist) b += "      ASwitching := FALSE;\n";
    b += "      AAnchor := K;\n      AAnchorLevel := EA;\n";
    b += sign("      ", "Prev");
    b += "      EHeld := EA + DLevel;\n      IF Prev * Cmd < 0.0 THEN\n        ETo := 0.0;\n      ELSE\n        ETo := Cmd;\n"
         "      END_IF;\n      IF SG * ETo <= SG * EHeld THEN\n        DLevel := ETo - EA;\n        ALevel := EA + (Cmd - ETo);\n"
         "      ELSE\n        ALevel := Cmd - DLevel;\n      END_IF;\n";
    if (balanced) b += "      Excess := 0.0;\n";
    b += "      DAccel := 0.0;\n      DDecel := 0.0;\n    END_IF;\n";
  }
  b += "    ALevel := ALevel + DAccel;\n";
  if (d.dual) b += "    DLevel := DLevel + DDecel;\n";
  b += pipe_write(d, kAccel, "    ");
  if (d.dual) b += pipe_write(d, kDecel, "    ");
  b += "  END_IF;\n  IF Settled THEN\n    Ideal := Cmd;\n  ELSE\n";
  b += hoist ? h_shaped(d, kHA, "    ", "Y") : shaped(d, kAccel, "    ", "Y");
  if (d.dual) {
    b += hoist ? h_shaped(d, kHD, "    ", "YD") : shaped(d, kDecel, "    ", "YD");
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
    // Hoisting: the gain of the active shapers (the single-mode deceleration is the identity tap).
    const std::string gain = !hoist ? "CLAMP_GAIN" : d.dual ? "MAX(SAbsSum[0], SAbsSum[2])" : "MAX(SAbsSum[0], 1.0)";
    std::string cond = "(K - LastClamp <= CAPACITY + 1)";
    if (alim) cond += " OR (ABS(Cmd) * " + gain + " > MAX_ACCELERATION * TS)";
    if (vlim) cond += " OR (ABS(Ideal) + ABS(Cmd) * " + gain + " > MAX_VELOCITY)";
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
  if (hoist) {
    // stop_from with a retune that starts at the next step counted (next_view).
    b += h_next(d, "  ") + h_view(d, kHA, "  ") + "  MA := SMoment[VA];\n" + h_future(d, kHA, "  ", "ALevel", "FA") +
         "  Future := FA;\n  ToAccel := -Cmd;\n  ToDecel := 0.0;\n";
    if (d.dual) {
      b += h_view(d, kHD, "  ") + "  MD := SMoment[VA];\n" + h_future(d, kHD, "  ", "DLevel", "FD") + "  Future := Future + FD;\n";
      if (balanced) {
        b += "  IF Cmd <> 0.0 THEN\n    DM := MA - MD;\n";
        b += sign("    ", "Cmd");
        b += "    IF DM > 0.0 THEN\n      OB := -SG * FA / DM;\n    ELSE\n      OB := 0.0;\n    END_IF;\n"
             "    Back := LIMIT(0.0, MAX(Excess, OB), ABS(Cmd));\n  ELSE\n    Back := 0.0;\n  END_IF;\n";
      } else {
        b += "  Back := 0.0;\n";
      }
      b += sign("  ", "Cmd");
      b += "  ToAccel := -SG * Back;\n  ToDecel := -Cmd - ToAccel;\n  Future := Future - (MA * ToAccel + MD * ToDecel);\n";
    } else {
      b += "  Future := Future - (MA * ToAccel + 0.0);\n";
    }
    b += "  IF Rejected THEN\n    St := St OR 16#00000010;\n  END_IF;\n";
  } else {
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
  }
  if (d.estop) b += "  IF Cmd <> 0.0 THEN (* E-stop: a release stops at once *)\n    Future := 0.0;\n  END_IF;\n";
  b += "  Velocity := Y;\n  Position := Pos + PosComp;\n  PredictedStop := Pos + PosComp + TS * Future;\n"
       "  Status := St;\nEND_IF;\n";
  s += b;
  s += "END_FUNCTION_BLOCK\n";
  return s;
}

// PROGRAM NAME_TEST: one bench sample per cycle (no long loop to trip a PLC watchdog); Done is set
// at the end, Failures counts checkpoints off by more than 1e-9 (relative to max(1, |x|)).
// With tcunit: the same trace and vectors as FUNCTION_BLOCK FB_NAME_Test EXTENDS TcUnit.FB_TestSuite
// (print_st_tcunit_bench below).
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
