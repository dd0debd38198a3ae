// The shaper spec registry (registry.hpp): spec-string syntax, key checking, dispatch.
#include "inshape/registry.hpp"

#include <algorithm>
#include "core/detail/from_chars.hpp"
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "inshape/error.hpp"

namespace inshape {

namespace {

// A bad shaper spec is an InvalidArgument about the field `spec` (the argument of parse and build;
// each front end names it as the option or keyword that gave it): the text given, what is allowed
// (the shaper names or the row's keys) and the problem.
[[noreturn]] void invalid(std::string_view value, std::string allowed, const std::string& problem) {
  throw InvalidArgument("spec", std::string(value), std::move(allowed), problem);
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

}  // namespace

bool ShaperSpecKey::accepts(double v) const {
  return std::isfinite(v) && (min_open ? v > min : v >= min) && (max_open ? v < max : v <= max) &&
         (!integer || v == std::floor(v));
}

std::string describe_range(const ShaperSpecKey& k) {
  if (k.flag) return "flag";
  std::string r = fmt::format("{}{:g}, {:g}{}", k.min_open ? "(" : "[", k.min, k.max, k.max_open ? ")" : "]");
  r = (k.integer ? "an integer in " : "in ") + r;
  return k.automatic ? r + " or auto" : r;
}

namespace {
std::string range_text(const ShaperSpecKey& k) { return describe_range(k); }

std::string key_list(const ShaperSpecInfo& info) {
  if (info.keys.empty()) return fmt::format("'{}' takes no keys", info.name);
  std::string out = fmt::format("keys of '{}':", info.name);
  for (const ShaperSpecKey& k : info.keys)
    out += fmt::format(" {} ({}){};", k.name, range_text(k),
                       k.default_value ? fmt::format(" default {:g}", *k.default_value)
                                       : std::string(k.automatic ? " default auto" : " required"));
  out.pop_back();
  return out;
}

double parse_value(std::string_view text, const ShaperSpecInfo& info, const ShaperSpecKey& key) {
  double v = 0.0;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = detail::from_chars_double(text.data(), end, v);
  if (text.empty() || ec != std::errc() || ptr != end || !std::isfinite(v))
    invalid(text, key_list(info), fmt::format("{}: {} must be a number, got '{}' ({})", info.name, key.name, text, key_list(info)));
  return v;
}

}  // namespace

ShaperSpecValues::ShaperSpecValues(const ShaperSpecInfo& info, std::map<std::string, double, std::less<>> values,
                                   std::vector<std::string> given)
    : info_(&info), values_(std::move(values)), given_(std::move(given)) {}

double ShaperSpecValues::get(std::string_view key) const {
  const auto it = values_.find(key);
  if (it != values_.end()) return it->second;
  const bool known = std::any_of(info_->keys.begin(), info_->keys.end(), [&](const ShaperSpecKey& k) { return k.name == key; });
  if (known) invalid(info_->name, key_list(*info_), fmt::format("{}: key '{}' is required ({})", info_->name, key, key_list(*info_)));
  invalid(info_->name, key_list(*info_), fmt::format("{}: has no key '{}' ({})", info_->name, key, key_list(*info_)));
}

std::optional<double> ShaperSpecValues::find(std::string_view key) const {
  const auto it = values_.find(key);
  if (it == values_.end()) return std::nullopt;
  return it->second;
}

bool ShaperSpecValues::given(std::string_view key) const {
  return std::find(given_.begin(), given_.end(), key) != given_.end();
}

void ShaperRegistry::add(ShaperSpecInfo info, Factory factory) {
  bool replaced = false;
  for (std::size_t i = 0; i < infos_.size() && !replaced; ++i)
    if (infos_[i].name == info.name) {
      infos_[i] = std::move(info);
      factories_[i] = std::move(factory);
      replaced = true;
    }
  if (!replaced) {
    infos_.push_back(std::move(info));
    factories_.push_back(std::move(factory));
  }
  shapers_.clear();
  for (const ShaperSpecInfo& row : infos_)
    if (row.kind == ShaperSpecKind::kShaper) shapers_.push_back(row);
}

const ShaperSpecInfo* ShaperRegistry::find(std::string_view name) const {
  for (const ShaperSpecInfo& info : infos_)
    if (info.name == name) return &info;
  return nullptr;
}

std::string ShaperRegistry::names() const {
  std::string out;
  for (const ShaperSpecInfo& info : shapers_) out += (out.empty() ? "" : ", ") + info.name;
  if (file_loader_) out += ", @FILE";
  return out;
}

ShaperSpecValues ShaperRegistry::resolve(std::string_view spec_in) const {
  const std::string_view spec = trim(spec_in);
  const std::size_t colon = spec.find(':');
  const std::string_view name = trim(spec.substr(0, colon));
  if (name.empty()) invalid(spec_in, names(), fmt::format("shaper spec '{}': no name; known shapers: {}", spec_in, names()));
  const ShaperSpecInfo* info = find(name);
  if (!info) invalid(spec_in, names(), fmt::format("unknown shaper '{}'; known shapers: {}", name, names()));
  if (info->kind == ShaperSpecKind::kAlias) {  // the row it names, keys and all
    const ShaperSpecInfo* alias = info;
    info = find(alias->alias_of);
    if (!info) invalid(spec_in, names(), fmt::format("shaper '{}' names '{}', which is not in this registry", name, alias->alias_of));
  }
  std::map<std::string, double, std::less<>> values;
  std::vector<std::string> given;
  if (colon != std::string_view::npos) {
    std::string_view rest = spec.substr(colon + 1);
    if (trim(rest).empty()) invalid(spec_in, key_list(*info), fmt::format("shaper spec '{}': nothing after ':' ({})", spec_in, key_list(*info)));
    while (true) {
      const std::size_t comma = rest.find(',');
      const std::string_view item = trim(rest.substr(0, comma));
      const std::size_t eq = item.find('=');
      const std::string_view key = trim(item.substr(0, eq));
      if (key.empty()) invalid(spec_in, key_list(*info), fmt::format("shaper spec '{}': empty key ({})", spec_in, key_list(*info)));
      const auto k = std::find_if(info->keys.begin(), info->keys.end(), [&](const ShaperSpecKey& x) { return x.name == key; });
      if (k == info->keys.end()) invalid(spec_in, key_list(*info), fmt::format("{}: unknown key '{}' ({})", info->name, key, key_list(*info)));
      if (std::find(given.begin(), given.end(), key) != given.end())
        invalid(spec_in, "each key once", fmt::format("{}: key '{}' given twice", info->name, key));
      given.emplace_back(key);
      const std::string_view text = eq == std::string_view::npos ? std::string_view() : trim(item.substr(eq + 1));
      if (k->automatic && text == "auto") {  // no value: the library chooses
      } else {
        double v = 1.0;
        if (eq == std::string_view::npos) {
          if (!k->flag) invalid(spec_in, key_list(*info), fmt::format("{}: key '{}' needs a value, {}={} ({})", info->name, key, key, "VALUE", key_list(*info)));
        } else {
          v = parse_value(text, *info, *k);
        }
        if (!k->accepts(v)) invalid(spec_in, fmt::format("{} {}", key, range_text(*k)), fmt::format("{}: {} must be {}, got {:g}", info->name, key, range_text(*k), v));
        values[std::string(key)] = v;
      }
      if (comma == std::string_view::npos) break;
      rest = rest.substr(comma + 1);
    }
  }
  for (const ShaperSpecKey& k : info->keys)
    if (!values.count(k.name) && std::find(given.begin(), given.end(), k.name) == given.end()) {
      if (!k.default_value && k.automatic) continue;  // left to the library
      if (!k.default_value) invalid(spec_in, key_list(*info), fmt::format("{}: key '{}' is required, e.g. {}:{}=... ({})", info->name, k.name,
                                                info->name, k.name, key_list(*info)));
      values[k.name] = *k.default_value;
    }
  return ShaperSpecValues(*info, std::move(values), std::move(given));
}

ShaperRegistry::Built ShaperRegistry::build(std::string_view spec_in, const Mode& mode) const {
  const std::string_view spec = trim(spec_in);
  if (!spec.empty() && spec.front() == '@') {
    if (!file_loader_) invalid(spec, names(), fmt::format("shaper spec '{}': this registry reads no files (link inshape::io and use parse_shaper)", spec));
    const std::string path(trim(spec.substr(1)));
    if (path.empty()) invalid(spec, "@FILE", "shaper spec '@': no file name after '@'");
    return {file_loader_(path, mode), {}};
  }
  return build(resolve(spec), mode);
}

ShaperRegistry::Built ShaperRegistry::build(const ShaperSpecValues& values, const Mode& mode) const {
  const ShaperSpecInfo& row = values.info();
  if (row.kind == ShaperSpecKind::kSameAsAcceleration || row.kind == ShaperSpecKind::kEstop)
    invalid(row.name, "a shaper", fmt::format("'{}' is no shaper: it names a deceleration ({}), allowed only where a deceleration shaper "
                        "is asked",
                        row.name, row.summary));
  for (std::size_t i = 0; i < infos_.size(); ++i)
    if (&infos_[i] == &row && factories_[i]) return factories_[i](mode, values);
  invalid(row.name, "a shaper with a factory", fmt::format("shaper '{}' has no factory", row.name));
}

ShaperSpecKind ShaperRegistry::kind_of(std::string_view spec_in) const {
  const std::string_view spec = trim(spec_in);
  if (!spec.empty() && spec.front() == '@') return ShaperSpecKind::kShaper;
  return resolve(spec).info().kind;
}

std::string describe_keys(const ShaperSpecInfo& info) {
  if (info.keys.empty()) return info.name;
  std::string usage = info.name + "[:";
  for (std::size_t i = 0; i < info.keys.size(); ++i) {
    const ShaperSpecKey& k = info.keys[i];
    usage += (i ? "," : "") + (k.flag ? k.name : k.name + "=...");
  }
  return usage + "]";
}

std::string describe_key(const ShaperSpecKey& k) {
  return fmt::format("{}{}{}", k.flag ? "flag" : range_text(k),
                     k.flag ? std::string()
                            : (k.default_value ? fmt::format(", default {:g}", *k.default_value)
                                               : std::string(k.automatic ? ", default auto" : ", required")),
                     "");
}

}  // namespace inshape
