// inshape/families.hpp - the classic input-shaper families, with damping.
//
// Every function takes the design mode (frequency, damping) and returns a unit-sum Shaper with
// t_1 = 0 and times in seconds. Closed forms are exact for any 0 <= zeta < 1; where the literature
// gives only a curve fit, the fit is the starting point of a Newton solve of the family's defining
// equations when those form a square system (EI, UM-ZV, UM-ZVD, UM-EI, SNA); the multi-hump EI are
// solved by continuation in the damping from their closed forms. Outside a range, or when a solve
// fails: DesignError, never a shaper that misses its conditions.
// The source of each formula is cited where it is implemented (src/core/families/).
#pragma once

#include <span>
#include <string>
#include <string_view>

#include "inshape/export.hpp"
#include "inshape/mode.hpp"
#include "inshape/shaper.hpp"

namespace inshape {

// Zero Vibration (Smith 1957; Singer & Seering 1990): A = [1, K]/(1+K), t = [0, Td/2].
INSHAPE_API Shaper zv(const Mode& mode);
// ZV with `derivatives` zero derivatives of the vibration (ZV-D^n, Singer & Seering 1990):
// A_i = C(n+1, i) K^i / (1+K)^(n+1), t_i = i Td/2. derivatives = 0: ZV, 1: ZVD, 2: ZVDD.
INSHAPE_API Shaper zv_dn(const Mode& mode, int derivatives);
inline Shaper zvd(const Mode& mode) { return zv_dn(mode, 1); }
inline Shaper zvdd(const Mode& mode) { return zv_dn(mode, 2); }
// Modified ZV with impulses 3/8 Td apart (Singhose, Seering & Singer 1996; as used in 3D-printer
// firmware), exact with damping through K' = K^(3/4).
INSHAPE_API Shaper mzv(const Mode& mode);
// Extra Insensitive, 0 < vtol < 1 (Singhose, Seering & Singer 1994): V = vtol at the mode.
INSHAPE_API Shaper ei(const Mode& mode, double vtol = 0.05);
// Two-hump EI (Singhose, Seering & Singer 1994): V = 0 at the mode and at two outer frequencies,
// V = vtol at the two humps between. Damped: solved exactly (families/multi_hump.hpp), zeta <= 0.3.
INSHAPE_API Shaper ei2(const Mode& mode, double vtol = 0.05);
// Three-hump EI: V = vtol at the mode and at two side humps, zero at four frequencies. Damped:
// solved exactly, zeta <= 0.2.
INSHAPE_API Shaper ei3(const Mode& mode, double vtol = 0.05);
// The published V = 5 % curve fits of the two- and three-hump EI (docs/theory.md), for comparison:
// 0 <= zeta <= 0.3 / 0.2; they leave up to 0.36 % (two-hump) and 4.43-5.05 % (three-hump) at the mode.
INSHAPE_API Shaper ei2_fit(const Mode& mode, double vtol = 0.05);
INSHAPE_API Shaper ei3_fit(const Mode& mode, double vtol = 0.05);
// Unity magnitude (Singhose, Singer & Seering 1997): A = [1, -1, 1].
INSHAPE_API Shaper um_zv(const Mode& mode);
// Unity-magnitude ZVD: A = [1, -1, 1, -1, 1].
INSHAPE_API Shaper um_zvd(const Mode& mode);
// Unity-magnitude EI (vtol = 0.05): A = [1, -1, 1, -1, 1].
INSHAPE_API Shaper um_ei(const Mode& mode, double vtol = 0.05);
// Specified Negative Amplitude ZV-type (Singhose et al. 2004): A = [(1+N)/2, -N, (1+N)/2] undamped,
// 0 < negative <= 1 (N = 1 is UM-ZV).
INSHAPE_API Shaper sna(const Mode& mode, double negative);
// Zero Vibration - Zero Overtravel (seed Section IV-A, eq 6 undamped) in closed form: our Table I
// curve fits of the solved shaper (docs/table1.md), 0 <= zeta <= 0.3, checked against the solver
// (named_designs.hpp design_zv_zo) by tests. Throws DesignError outside the fitted range.
INSHAPE_API Shaper zv_zo(const Mode& mode);

// The classic families as a view of the shaper table (registry.hpp, family_registry()): the rows
// that are closed-form families, with their keys as options.
// Parameters of a family chosen by name: the values of its spec keys (vtol, n, negative).
struct FamilyOptions {
  double vtol = 0.05;     // EI-type families
  int n = 2;              // zvdn: the number of zero derivatives
  double negative = 0.5;  // sna
};

struct FamilyInfo {
  std::string_view name;       // as on the command line: "zv", "ei2", ...
  std::string_view title;      // "Zero Vibration"
  std::string_view source;     // literature reference
  double max_damping;          // largest zeta the family supports (exclusive 1 for closed forms)
  bool uses_vtol;              // has the spec key `vtol`
  bool uses_n;                 // `n`
  bool uses_negative;          // `negative`
};

// Every family inshape knows, in the table's order.
INSHAPE_API std::span<const FamilyInfo> families();
// Throws std::invalid_argument for an unknown name (the message lists the known ones).
INSHAPE_API const FamilyInfo& family_info(std::string_view name);
// The family's row of the table built with `options` as its key values.
INSHAPE_API Shaper design_family(std::string_view name, const Mode& mode, const FamilyOptions& options = {});

}  // namespace inshape
