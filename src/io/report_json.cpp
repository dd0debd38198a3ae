// The one JSON form of a shaper report (report_json.hpp): `inshape design/analyze --json` and the
// web module's design() build it here, so the node tests' key-by-key comparison of the two is a
// check of the designs, not of two copies of this code.
#include "inshape/report_json.hpp"

#include <nlohmann/json.hpp>

#include "inshape/families.hpp"

namespace inshape {

namespace {

using nlohmann::json;

json insensitivity_json(const Insensitivity& i) {
  return {{"vtol", i.vtol}, {"width", i.width}, {"lower_hz", i.lower_hz}, {"upper_hz", i.upper_hz},
          {"upper_capped", i.upper_capped}};
}

json design_json(const DesignResult& d) {
  json bands = json::array();
  for (const BandReport& b : d.bands)
    bands.push_back({{"frequency_lo_hz", b.frequency_lo_hz}, {"frequency_hi_hz", b.frequency_hi_hz},
                     {"damping_lo", b.damping_lo}, {"damping_hi", b.damping_hi}, {"vtol", b.vtol},
                     {"max_vibration", b.max_vibration}});
  json table = json::array();
  for (const ImpulseCountRow& row : d.impulse_table)
    table.push_back({{"impulses", row.impulses}, {"feasible", row.feasible},
                     {"duration", row.feasible ? json(row.duration_s) : json(nullptr)}});
  // Certified: the designer returns only shapers whose worst constraint is within its tolerance
  // (designer.hpp), i.e. max_constraint_violation <= 1.
  return {{"n", d.impulses},
          {"bands", bands},
          {"certification", {{"certified", d.max_constraint_violation <= 1.0},
                             {"max_constraint_violation", d.max_constraint_violation},
                             {"vibration_at_modes", d.vibration_at_modes},
                             {"reference_period_s", d.reference_period_s}}},
          {"solver", {{"algorithm", d.algorithm}, {"status", d.solver_status}, {"starts", d.starts_run},
                      {"certified_starts", d.certified_starts}, {"exchange_rounds", d.exchange_rounds},
                      {"evaluations", d.evaluations}, {"path", d.solver_path}}},
          {"solve_time_s", d.solve_time_s},
          {"impulse_table", table}};
}

bool is_family(const std::string& name) {
  for (const FamilyInfo& f : families())
    if (name == f.name) return true;
  return false;
}

}  // namespace

std::string report_json(const ShaperReport& r, const ReportJsonFields& fields, int indent) {
  json j = {{"frequency_hz", r.design.frequency_hz()},
            {"damping", r.design.damping()},
            {"period_s", r.design.period()},
            {"amplitudes", r.shaper.amplitudes()},
            {"times", r.shaper.times()},
            {"impulses", r.shaper.size()},
            {"duration", r.duration_s},
            {"duration_periods", r.duration_periods},
            {"sum", r.sum},
            {"normalized_overtravel", r.normalized_overtravel},
            {"residual_vibration_at_design", r.residual_vibration_at_design},
            {"max_partial_sum", r.max_partial_sum},
            {"min_partial_sum", r.min_partial_sum},
            {"insensitivity", insensitivity_json(r.insensitivity)},
            {"insensitivity_5pct", insensitivity_json(r.insensitivity_5pct)}};
  if (fields.family) j["family"] = *fields.family;
  if (fields.title) j["title"] = *fields.title;
  if (fields.spec) j["spec"] = *fields.spec;
  if (fields.times_unit) j["times_unit"] = *fields.times_unit;
  if (fields.source) j["source"] = *fields.source;
  if (fields.design) j.update(design_json(*fields.design));
  if (fields.normalized_overtravel) j["normalized_overtravel"] = *fields.normalized_overtravel;
  if (fields.curve) j["curve"] = {{"frequency_hz", fields.curve->parameter}, {"vibration", fields.curve->vibration}};
  return j.dump(indent);
}

std::string spec_report_title(const std::string& name, const std::string& summary, const DesignResult* design) {
  if (name == "zv-zo" && !design) return "Zero Vibration - Zero Overtravel (seed Section IV-A), closed-form Table I fit";
  return summary;
}

ReportJsonFields spec_report_fields(const std::string& spec, const std::string& name, const std::string& title,
                                    const DesignResult* design) {
  ReportJsonFields f;
  f.family.emplace(name), f.title.emplace(title), f.spec.emplace(spec), f.times_unit.emplace(1, 's');
  f.design = design;
  if (!design && name == "zv-zo") f.source.emplace("Table I fit (docs/table1.md)");
  else if (is_family(name)) f.source.emplace(family_info(name).source);
  return f;
}

}  // namespace inshape
