// The numerical designs as entries of the shaper vocabulary (named_designs.hpp, registry.hpp).
#include <stdexcept>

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

}  // namespace

void register_designs(ShaperRegistry& registry) {
  registry.add({"zv-zo", "Zero Vibration - Zero Overtravel (seed Section IV-A), solved and certified",
                {{"fit", "the closed-form Table I fit (docs/table1.md) instead of the solver, zeta <= 0.3", 0, 1, 0,
                  true, false, false, true}}},
               [](const Mode& mode, const ShaperSpecValues& v) {
                 if (v.get("fit") == 1.0) return ShaperRegistry::Built{zv_zo(mode), {}};
                 return built(design_zv_zo(mode));
               });
  registry.add({"si-zo", "Specified Insensitivity - Zero Overtravel (seed Section IV-B), solved and certified",
                {kInsensitivity, kVtol, impulses(std::nullopt)}},
               [](const Mode& mode, const ShaperSpecValues& v) {
                 return built(design_si_zo(mode, v.get("insensitivity"), v.get("vtol"), v.find_int("n")));
               });
  registry.add({"ro", "ZV with reduced overtravel xbar+ <= max_overtravel (Vaughan & Singhose 2011), solved",
                {{"max_overtravel", "largest normalized overtravel xbar+ (seed eq 3; ZV: 0.25, ZV-ZO: 0)", 0.0, 10.0,
                  std::nullopt},
                 impulses(3)}},
               [](const Mode& mode, const ShaperSpecValues& v) {
                 return built(design_reduced_overtravel(mode, v.get("max_overtravel"), v.find_int("n")));
               });
  registry.add({"si", "Specified Insensitivity, positive impulses (Singhose, Seering & Singer 1996), solved",
                {kInsensitivity, kVtol, impulses(std::nullopt)}},
               [](const Mode& mode, const ShaperSpecValues& v) {
                 return built(design_si(mode, v.get("insensitivity"), v.get("vtol"), v.find_int("n")));
               });
  registry.add({"um-si", "Unity-magnitude Specified Insensitivity, solved", {kInsensitivity, kVtol, impulses(std::nullopt)}},
               [](const Mode& mode, const ShaperSpecValues& v) {
                 return built(design_um_si(mode, v.get("insensitivity"), v.get("vtol"), v.find_int("n")));
               });
}

}  // namespace inshape
