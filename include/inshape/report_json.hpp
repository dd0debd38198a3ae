// inshape/report_json.hpp - a shaper's report as the JSON object `inshape design --json` and
// `inshape analyze --json` print and the web module's design() returns (one builder for all three,
// so their keys cannot drift apart). Part of inshape::io.
//
// The object: frequency_hz, damping, period_s, amplitudes, times [s], impulses, duration,
// duration_periods, sum, normalized_overtravel (seed eq 2), residual_vibration_at_design,
// max/min_partial_sum, insensitivity and insensitivity_5pct ({vtol, width, lower_hz, upper_hz,
// upper_capped}); then the fields below that are set; for a numerical design also n, bands,
// certification, solver, solve_time_s and impulse_table (designer.hpp DesignResult).
#pragma once

#include <optional>
#include <string>

#include "inshape/analysis.hpp"
#include "inshape/designer.hpp"
#include "inshape/export.hpp"

namespace inshape {

struct ReportJsonFields {
  std::optional<std::string> family;      // "family": a spec's name, "multi", "custom"
  std::optional<std::string> title;       // "title"
  std::optional<std::string> spec;        // "spec": the spec string as designed
  std::optional<std::string> source;      // "source": where the shaper comes from (a paper, the fit)
  std::optional<std::string> times_unit;  // "times_unit": "s" makes the object a shaper file (shaper_file.hpp)
  const DesignResult* design = nullptr;   // the designer's record (not owned)
  const SensitivityCurve* curve = nullptr;  // "curve": {frequency_hz, vibration} (not owned)
  // Replaces the report's normalized_overtravel (design multi: the spec's reference period).
  std::optional<double> normalized_overtravel;
};

// indent < 0: one line; otherwise pretty-printed with that many spaces (the CLI uses 2).
// Keys are sorted (one order for every caller). No trailing newline.
INSHAPE_API std::string report_json(const ShaperReport& report, const ReportJsonFields& fields = {}, int indent = 2);

// The fields `inshape design SPEC --json` adds for a shaper spec (spec.hpp) that parsed to `name`
// (ParsedShaper::name): family = name, title (the registry's summary of the name, or "shaper read
// from FILE" for @FILE: the caller's, as the registry is the umbrella's), spec, times_unit "s",
// source = the family's paper, or "Table I fit (docs/table1.md)" for the zv-zo fit, and design.
// The title of a spec's report: the registry's summary of the name, except for zv-zo without a
// design (its `fit` flag), which is the closed-form Table I fit, not the solver the summary describes.
// One function for the CLI and the web module, so their reports agree.
INSHAPE_API std::string spec_report_title(const std::string& name, const std::string& summary, const DesignResult* design);

INSHAPE_API ReportJsonFields spec_report_fields(const std::string& spec, const std::string& name, const std::string& title,
                                                const DesignResult* design);

}  // namespace inshape
