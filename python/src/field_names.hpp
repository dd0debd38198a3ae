// The Python front end's one table of names: a library field (InvalidArgument::field: a FilterConfig
// member, an option struct's member) -> the keyword argument that sets it. Both native modules
// (_inshape, _identify) report an InvalidArgument as a ValueError under the keyword through it
// (tests/python/test_field_names.py checks a bad value of each OperatorFilter keyword).
#pragma once

#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <pybind11/pybind11.h>

#include "inshape/error.hpp"

namespace inshape::python {

// A field without a row is its own keyword (identity is the default).
inline constexpr std::pair<std::string_view, std::string_view> kKeywords[] = {
    {"accel_shaper", "accel"},
    {"decel_shaper", "decel"},
    {"jitter_window_s", "jitter_window"},
    {"max_shaper_duration_s", "max_shaper_duration"},
    // DesignSpec::impulses: the named designs' keyword is the spec grammar's n
    {"impulses", "n"},
    // identify and recommend (_identify)
    {"band", "band_lo, band_hi"},
};

inline std::string_view keyword_for(std::string_view field) {
  for (const auto& [f, keyword] : kKeywords)
    if (f == field) return keyword;
  return {};
}

inline std::string python_message(const InvalidArgument& e) {
  const std::string_view keyword = keyword_for(e.field);
  return keyword.empty() ? std::string(e.what()) : e.renamed(keyword);
}

// A library warning or note with each `field` it names shown as its keyword (error.hpp rename_fields).
inline std::string python_text(std::string_view text) { return rename_fields(text, keyword_for); }
inline std::vector<std::string> python_texts(const std::vector<std::string>& texts) {
  std::vector<std::string> out;
  for (const std::string& t : texts) out.push_back(python_text(t));
  return out;
}

// An InvalidArgument escaping a binding becomes a ValueError naming the keyword.
inline void register_field_names() {
  pybind11::register_local_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InvalidArgument& e) {
      PyErr_SetString(PyExc_ValueError, python_message(e).c_str());
    }
  });
}

}  // namespace inshape::python
