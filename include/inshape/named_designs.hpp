// inshape/named_designs.hpp - the numerical designs by name (ZV-ZO, SI-ZO, reduced overtravel, SI,
// UM-SI, SNA), each one spec of the designer (designer.hpp), and their registry entries.
#pragma once

#include <optional>

#include "inshape/designer.hpp"
#include "inshape/export.hpp"
#include "inshape/registry.hpp"

namespace inshape {

// ZV-ZO (seed Section IV-A): ZV at the mode, xbar+ = 0, -1 <= A_i <= 1, shortest. Solved.
INSHAPE_API DesignResult design_zv_zo(const Mode& mode);
// `n`: the impulse count (the spec key `n`), std::nullopt lets the designer choose
// (DesignSpec::impulses); an explicit count outside [2, 40] throws std::invalid_argument.
// SI-ZO (Section IV-B): V <= vtol over insensitivity I around the mode, xbar+ = 0, bounded.
INSHAPE_API DesignResult design_si_zo(const Mode& mode, double insensitivity, double vtol = 0.05,
                                     std::optional<int> n = std::nullopt);
// Reduced overtravel (Vaughan & Singhose 2011): ZV with xbar+ <= max_overtravel, bounded; three
// impulses by default, the structure of ZV-ZO (std::nullopt: automatic).
INSHAPE_API DesignResult design_reduced_overtravel(const Mode& mode, double max_overtravel, std::optional<int> n = 3);
// Specified Insensitivity (Singhose, Seering & Singer 1996), positive impulses.
INSHAPE_API DesignResult design_si(const Mode& mode, double insensitivity, double vtol = 0.05,
                                     std::optional<int> n = std::nullopt);
// Unity-magnitude SI.
INSHAPE_API DesignResult design_um_si(const Mode& mode, double insensitivity, double vtol = 0.05,
                                     std::optional<int> n = std::nullopt);
// Specified negative amplitude ZV (Singhose et al. 2004), solved (compare families.hpp sna()).
INSHAPE_API DesignResult design_sna(const Mode& mode, double negative, std::optional<int> n = 3);


// The designs above as spec entries (zv-zo, si-zo, ro, si, um-si) in `registry`; replaces core's
// fit-only `zv-zo` entry. See registry.hpp for how the layers share one vocabulary.
INSHAPE_API void register_designs(ShaperRegistry& registry);

}  // namespace inshape
