// inshape/registry.hpp - the shaper vocabulary: names, their keys and ranges, and the factories
// that turn a shaper spec string `NAME[:key=value,...]` into a Shaper.
//
// One table (in the spirit of Klipper's shaper_defs) that the CLI, Python and the library share.
// The registry itself is core (standard library only); each library layer adds its own entries:
//   - inshape::core    register_families(): the classic families and the ZV-ZO fit (families.hpp)
//   - inshape::design  register_designs():  the numerical designs (named_designs.hpp); it replaces
//                      core's `zv-zo` entry (fit only) by one that also solves
//   - inshape::io      the `@FILE` loader (shaper_file.hpp)
// and spec.hpp (inshape::spec, in the umbrella) assembles all three into shaper_registry(). A
// controller linking only inshape::core uses family_registry(): the same strings, minus the solver.
#pragma once

#include <any>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "inshape/export.hpp"
#include "inshape/mode.hpp"
#include "inshape/shaper.hpp"

namespace inshape {

// One key of a spec entry, e.g. `vtol` of `ei`. A value must lie in [min, max] (an end is strict
// when min_open / max_open) and be a whole number when `integer`. Without a default the key is
// required. A `flag` key may be written without `=value` (it then means 1), e.g. `zv-zo:fit`.
// An `automatic` key may also be left to the library: `KEY=auto`, or leaving out a key that has no
// default, gives no value (ShaperSpecValues::find() is empty), e.g. the impulse count `n` of the
// numerical designs (si-zo: automatic unless given; ro: 3 unless given, `n=auto` for automatic).
struct INSHAPE_API ShaperSpecKey {
  std::string name;
  std::string summary;
  double min, max;
  std::optional<double> default_value;
  bool integer = false;
  bool min_open = false, max_open = false;
  bool flag = false;
  bool automatic = false;

  bool accepts(double value) const;  // in range (and whole when integer)
};

// What a row of the table names. Besides the shapers, a spec can name another row (Klipper's
// `2hump_ei` is inshape's `ei2`) or, where a deceleration shaper is asked, a deceleration that is no
// shaper of its own: `same` (the acceleration shaper decelerates too: one mode) and `estop` (the
// deceleration is left unshaped: the E-stop of seed Section V).
enum class ShaperSpecKind { kShaper, kAlias, kSameAsAcceleration, kEstop };

struct ShaperSpecInfo {
  std::string name;     // "ei", "si-zo", ...
  std::string summary;  // one line: what it is and its source
  std::vector<ShaperSpecKey> keys;
  ShaperSpecKind kind = ShaperSpecKind::kShaper;
  std::string alias_of;  // kAlias: the row it names
  // A closed-form family (families.hpp): its title and source, the largest damping it supports,
  // and its rank among the designer's closed-form starts (designer.hpp; unset: not a start).
  struct Family {
    std::string title, source;
    double max_damping;
    std::optional<int> start_rank;
    bool start_with_spec_vtol = false;  // a start with the spec's vtol, not the row's default
  };
  std::optional<Family> family;
};

// A shaper row with its keys (the other fields at their defaults).
inline ShaperSpecInfo shaper_row(std::string name, std::string summary, std::vector<ShaperSpecKey> keys = {}) {
  ShaperSpecInfo row;
  row.name = std::move(name);
  row.summary = std::move(summary);
  row.keys = std::move(keys);
  return row;
}

// The key values of one spec, checked against its entry (defaults filled in).
class INSHAPE_API ShaperSpecValues {
 public:
  ShaperSpecValues(const ShaperSpecInfo& info, std::map<std::string, double, std::less<>> values,
                   std::vector<std::string> given);
  const ShaperSpecInfo& info() const { return *info_; }
  // The value of a key of the entry (its default when not given); throws std::invalid_argument for
  // a key the entry does not have or a required key not given.
  double get(std::string_view key) const;
  int get_int(std::string_view key) const { return static_cast<int>(get(key)); }
  // The value, the default when not given, or nothing (an `automatic` key left to the library).
  std::optional<double> find(std::string_view key) const;
  std::optional<int> find_int(std::string_view key) const {
    const std::optional<double> v = find(key);
    return v ? std::optional<int>(static_cast<int>(*v)) : std::nullopt;
  }
  bool given(std::string_view key) const;  // written in the spec (not a default)

 private:
  const ShaperSpecInfo* info_;
  std::map<std::string, double, std::less<>> values_;
  std::vector<std::string> given_;
};

class INSHAPE_API ShaperRegistry {
 public:
  // What a factory returns: the shaper and, for numerical designs, their certificate
  // (a DesignResult, see spec.hpp parse_shaper_detailed).
  struct Built {
    Shaper shaper;
    std::any detail;
  };
  using Factory = std::function<Built(const Mode&, const ShaperSpecValues&)>;
  using FileLoader = std::function<Shaper(const std::string& path, const Mode&)>;

  // Adds an entry; an entry of the same name is replaced in place (keeps the listing order).
  void add(ShaperSpecInfo info, Factory factory);
  void set_file_loader(FileLoader loader) { file_loader_ = std::move(loader); }

  // Every row, in listing order: shapers, aliases, `same` and `estop`.
  const std::vector<ShaperSpecInfo>& rows() const { return infos_; }
  // The shaper rows only (what a listing of shapers shows; no aliases, no deceleration choices).
  const std::vector<ShaperSpecInfo>& vocabulary() const { return shapers_; }
  const ShaperSpecInfo* find(std::string_view name) const;  // nullptr when unknown

  // What `spec` names: kShaper for a shaper (an alias is resolved, `@FILE` is a shaper), or
  // kSameAsAcceleration / kEstop. Unknown names throw as resolve() does.
  ShaperSpecKind kind_of(std::string_view spec) const;

  // The syntax and the keys of `spec` (not `@FILE`): unknown names and keys, missing values,
  // duplicate keys and out-of-range values throw std::invalid_argument listing what is allowed.
  ShaperSpecValues resolve(std::string_view spec) const;
  // The shaper `spec` names at `mode`; `@FILE` goes to the file loader.
  Built build(std::string_view spec, const Mode& mode) const;
  Shaper parse(std::string_view spec, const Mode& mode) const { return build(spec, mode).shaper; }
  // The row's factory on values already resolved (values.info() must be a row of this registry).
  Built build(const ShaperSpecValues& values, const Mode& mode) const;

  // "zv, zvd, ..." for error messages.
  std::string names() const;

 private:
  std::vector<ShaperSpecInfo> infos_;
  std::vector<ShaperSpecInfo> shapers_;  // the kShaper rows of infos_, in order
  std::vector<Factory> factories_;
  FileLoader file_loader_;
};

// The usage of an entry, "si-zo[:insensitivity=...,vtol=...,n=...]", and of one key,
// "in (0, 1), default 0.05", for listings.
INSHAPE_API std::string describe_keys(const ShaperSpecInfo& info);
INSHAPE_API std::string describe_key(const ShaperSpecKey& key);
// Just the range: "in (0, 1)", "an integer in [2, 40]", "an integer in [2, 40] or auto", "flag".
INSHAPE_API std::string describe_range(const ShaperSpecKey& key);

// Core: the classic families, `unshaped`, `zv-zo:fit` (the Table I closed form), Klipper's names
// of the multi-hump EI (`2hump_ei`, `3hump_ei`), and the deceleration choices `same` and `estop`.
INSHAPE_API void register_families(ShaperRegistry& registry);
// A registry with register_families() only (no solver, no files).
INSHAPE_API const ShaperRegistry& family_registry();

}  // namespace inshape
