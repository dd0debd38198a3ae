// inshape/spec.hpp - shaper spec strings: one vocabulary for the library, the CLI and Python.
//
//   NAME[:key=value,...]   a family or a numerical design, e.g. `zv`, `ei:vtol=0.02`, `zvdn:n=4`,
//                          `sna:negative=0.5`, `si-zo:insensitivity=0.4,vtol=0.03,n=6`, `zv-zo:fit`
//   @FILE                  a shaper saved by `inshape design ... --json` (or any JSON object with
//                          "amplitudes", "times" and "times_unit": "s" | "periods")
//
// The vocabulary is the registry of registry.hpp with the families (core), the numerical designs
// (inshape::design) and the file loader (inshape::io) in it; this header is inshape::spec's (in
// the umbrella inshape::inshape too). `inshape design --list` prints it.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "inshape/designer.hpp"
#include "inshape/export.hpp"
#include "inshape/metrics.hpp"
#include "inshape/registry.hpp"

namespace inshape {

// The shaper `spec` names, designed for `mode`. Throws std::invalid_argument for bad input (the
// message lists the allowed names, or the entry's keys with their ranges), DesignError when a
// numerical design cannot be met.
INSHAPE_API Shaper parse_shaper(std::string_view spec, const Mode& mode);

// Every name with its keys, in listing order (families first, then the designs).
INSHAPE_API const std::vector<ShaperSpecInfo>& shaper_vocabulary();

// The registry behind parse_shaper (families + designs + @FILE).
INSHAPE_API const ShaperRegistry& shaper_registry();

// parse_shaper with what it knows about the result: the entry's name ("@FILE" for files) and,
// for numerical designs, the certified DesignResult.
struct ParsedShaper {
  Shaper shaper;
  std::string name;
  std::optional<DesignResult> design;
};
INSHAPE_API ParsedShaper parse_shaper_detailed(std::string_view spec, const Mode& mode);

// A comma-separated list of specs, where commas also separate the keys of one spec:
// "zv,si-zo:insensitivity=0.3,vtol=0.03,ei" -> {"zv", "si-zo:insensitivity=0.3,vtol=0.03", "ei"}.
// A piece with '=' and no ':' continues the spec before it ("ei,vtol=0.1" is "ei:vtol=0.1").
// Empty pieces are errors.
INSHAPE_API std::vector<std::string> split_shaper_list(std::string_view list);

// A sweep case from a spec, applied as in the paper: "unshaped" shapes nothing; "estop" shapes
// the acceleration with ZV and stops unshaped; a zero-overtravel shaper (|xbar+| <= 1e-9, e.g.
// zv-zo, si-zo, or such a @FILE) shapes the deceleration, with ZV on the acceleration (seed
// Section V); any other shaper shapes both. The case is named by the spec as written.
INSHAPE_API SweepCase sweep_case(std::string_view spec, const Mode& mode);

}  // namespace inshape
