// The full vocabulary (spec.hpp, inshape::spec): core's families, inshape::design's named designs and
// inshape::io's file loader in one registry.
#include "inshape/spec.hpp"

#include <cmath>

#include <fmt/format.h>

#include "inshape/error.hpp"
#include "inshape/families.hpp"
#include "inshape/named_designs.hpp"
#include "inshape/shaper_file.hpp"

namespace inshape {

const ShaperRegistry& shaper_registry() {
  // Built once, on first use (thread-safe static); explicit calls, not static registration
  // objects, so a static link cannot silently drop a layer's entries.
  static const ShaperRegistry registry = [] {
    ShaperRegistry r;
    register_families(r);
    register_designs(r);
    r.set_file_loader(&load_shaper_file);
    return r;
  }();
  return registry;
}

Shaper parse_shaper(std::string_view spec, const Mode& mode) { return shaper_registry().parse(spec, mode); }

const std::vector<ShaperSpecInfo>& shaper_vocabulary() { return shaper_registry().vocabulary(); }

ParsedShaper parse_shaper_detailed(std::string_view spec, const Mode& mode) {
  ShaperRegistry::Built b = shaper_registry().build(spec, mode);
  ParsedShaper out{std::move(b.shaper), {}, {}};
  std::string_view s = spec;
  while (!s.empty() && s.front() == ' ') s.remove_prefix(1);
  out.name = (!s.empty() && s.front() == '@') ? "@FILE" : std::string(shaper_registry().resolve(s).info().name);
  if (const auto* d = std::any_cast<DesignResult>(&b.detail)) out.design = *d;
  return out;
}

std::vector<std::string> split_shaper_list(std::string_view list) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = list.find(',', start);
    std::string piece(list.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start));
    while (!piece.empty() && piece.front() == ' ') piece.erase(piece.begin());
    while (!piece.empty() && piece.back() == ' ') piece.pop_back();
    if (piece.empty())
      throw InvalidArgument("list", std::string(list), "comma-separated shaper specs", fmt::format("shaper list '{}': empty entry", list));
    const bool continues = piece.find('=') != std::string::npos && piece.find(':') == std::string::npos &&
                           piece.front() != '@';
    if (continues) {
      if (out.empty())
        throw InvalidArgument("list", std::string(list), "comma-separated shaper specs",
                              fmt::format("shaper list '{}': '{}' has no shaper name before it", list, piece));
      out.back() += (out.back().find(':') == std::string::npos ? ":" : ",") + piece;
    } else {
      out.push_back(piece);
    }
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return out;
}

SweepCase sweep_case(std::string_view spec, const Mode& mode) {
  SweepCase c{std::string(spec), std::nullopt, std::nullopt};
  if (spec == "unshaped") return c;
  const ShaperSpecKind kind = shaper_registry().kind_of(spec);
  if (kind == ShaperSpecKind::kEstop) {  // the table's `estop` row: ZV accelerating, an unshaped stop
    c.accel = zv(mode);
    return c;
  }
  if (kind == ShaperSpecKind::kSameAsAcceleration)
    throw InvalidArgument("spec", "same", "a shaper spec, estop or unshaped",
                          "sweep case 'same': a sweep case names both shapers; give a shaper spec (it shapes "
                          "both changes), estop or unshaped");
  const Shaper s = parse_shaper(spec, mode);
  if (std::abs(s.normalized_overtravel(mode.period())) <= 1e-9) {
    c.accel = zv(mode);
    c.decel = s;
  } else {
    c.accel = c.decel = s;
  }
  return c;
}

}  // namespace inshape
