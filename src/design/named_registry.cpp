// The numerical designs as entries of the shaper vocabulary (named_designs.hpp, registry.hpp).
#include <stdexcept>

#include <fmt/format.h>

#include "inshape/error.hpp"
#include "inshape/families.hpp"
#include "inshape/named_designs.hpp"

namespace inshape {

namespace {

ShaperRegistry::Built built(DesignResult r) {
  Shaper s = r.shaper;
  return {std::move(s), std::move(r)};
}

const ShaperSpecKey kInsensitivity{"insensitivity", "band width / frequency over which V <= vtol", 0.0, 2.0,
                                   std::nullopt, false, true, true};
const ShaperSpecKey kVtol{"vtol", "vibration tolerance over the band (fraction)", 0.0, 1.0, 0.05, false, true, true};
// The impulse count: unset or `auto` lets the designer choose (the fewest impulses within its
// improvement threshold of the shortest found, up to 15); `default_n` unset makes that the default.
ShaperSpecKey impulses(std::optional<double> default_n) {
  ShaperSpecKey k{"n", "number of impulses (auto: the fewest, up to 15, within 5 % of the shortest found; a given n costs about n^4: n=16 takes seconds, n=40 minutes)", 2, 40, default_n, true};
  k.automatic = true;
  return k;
}

// The band may be asked over a damping range too (the designer's damping-range constraint,
// designer.hpp VibrationConstraint::damping_range): `recommend` sizes SI, SI-ZO and UM-SI to a
// band and the damping's confidence interval, and its spec says so in these keys.
ShaperSpecKey damping_end(const char* name, const char* summary) {
  ShaperSpecKey k{name, summary, 0.0, 1.0, std::nullopt, false, false, true};
  k.automatic = true;  // unset: the mode's damping alone
  return k;
}
const ShaperSpecKey kDampingLo = damping_end("damping_lo", "V <= vtol also for every damping ratio in [damping_lo, damping_hi] (with damping_hi; unset: at the mode's damping)");
const ShaperSpecKey kDampingHi = damping_end("damping_hi", "the high end of that damping range (with damping_lo)");

// SI-ZO, SI and UM-SI: V <= vtol over the band I (and the damping range, if given), the named
// designs' overtravel rule and amplitude class (named_designs.hpp). Without a damping range this is
// design_si_zo / design_si / design_um_si.
DesignResult insensitive(const Mode& mode, const ShaperSpecValues& v, OvertravelConstraint overtravel,
                         AmplitudeClass amplitudes) {
  VibrationConstraint c = VibrationConstraint::specified_insensitivity(mode, v.get("insensitivity"), v.get("vtol"));
  const std::optional<double> lo = v.find("damping_lo"), hi = v.find("damping_hi");
  if (lo.has_value() != hi.has_value())
    throw InvalidArgument("spec", v.info().name, "damping_lo and damping_hi together",
                          fmt::format("{}: damping_lo and damping_hi go together (the damping range [lo, hi]), "
                                      "got only {}", v.info().name, lo ? "damping_lo" : "damping_hi"));
  if (lo) c.damping_range = VibrationConstraint::DampingRange{*lo, *hi};
  DesignSpec spec;
  spec.constraints = {c};
  spec.overtravel = overtravel;
  spec.amplitudes = amplitudes;
  spec.impulses = v.find_int("n");
  return design(spec);
}

}  // namespace

void register_designs(ShaperRegistry& registry) {
  registry.add(shaper_row("zv-zo", "Zero Vibration - Zero Overtravel (seed Section IV-A), solved and certified",
                {{"fit", "the closed-form Table I fit (docs/table1.md) instead of the solver, zeta <= 0.3", 0, 1, 0,
                  true, false, false, true}}),
               [](const Mode& mode, const ShaperSpecValues& v) {
                 if (v.get("fit") == 1.0) return ShaperRegistry::Built{zv_zo(mode), {}};
                 return built(design_zv_zo(mode));
               });
  registry.add(shaper_row("si-zo", "Specified Insensitivity - Zero Overtravel (seed Section IV-B), solved and certified",
                          {kInsensitivity, kVtol, impulses(std::nullopt), kDampingLo, kDampingHi}),
               [](const Mode& mode, const ShaperSpecValues& v) {
                 return built(insensitive(mode, v, OvertravelConstraint::kZero, AmplitudeClass::kBounded));
               });
  registry.add(shaper_row("ro", "ZV with reduced overtravel xbar+ <= max_overtravel (Vaughan & Singhose 2011), solved",
                {{"max_overtravel", "largest normalized overtravel xbar+ (seed eq 3; ZV: 0.25, ZV-ZO: 0)", 0.0, 10.0,
                  std::nullopt},
                 impulses(3)}),
               [](const Mode& mode, const ShaperSpecValues& v) {
                 return built(design_reduced_overtravel(mode, v.get("max_overtravel"), v.find_int("n")));
               });
  registry.add(shaper_row("si", "Specified Insensitivity, positive impulses (Singhose, Seering & Singer 1996), solved",
                          {kInsensitivity, kVtol, impulses(std::nullopt), kDampingLo, kDampingHi}),
               [](const Mode& mode, const ShaperSpecValues& v) {
                 return built(insensitive(mode, v, OvertravelConstraint::kNone, AmplitudeClass::kPositive));
               });
  registry.add(shaper_row("um-si", "Unity-magnitude Specified Insensitivity, solved",
                          {kInsensitivity, kVtol, impulses(std::nullopt), kDampingLo, kDampingHi}),
               [](const Mode& mode, const ShaperSpecValues& v) {
                 return built(insensitive(mode, v, OvertravelConstraint::kNone, AmplitudeClass::kUnityMagnitude));
               });
}

}  // namespace inshape
