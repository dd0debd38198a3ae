// The Python front end's one table of names: a library field (InvalidArgument::field: a FilterConfig
// member, an option struct's member) -> the keyword argument that sets it. Both native modules
// (_inshape, _identify) report an InvalidArgument as a ValueError under the keyword through it
// (tests/python/test_field_names.py checks a bad value of each OperatorFilter keyword).
#pragma once

#include <string_view>
#include <utility>

#include <pybind11/pybind11.h>

#include "inshape/error.hpp"

namespace inshape::python {

// Every FilterConfig field (filter_config.hpp filter_config_keys()) has a row.
inline constexpr std::pair<std::string_view, std::string_view> kKeywords[] = {
    {"sample_period", "sample_period"},
    {"mode", "mode"},
    {"accel_shaper", "accel"},
    {"decel_shaper", "decel"},
    {"estop", "estop"},
    {"policy", "policy"},
    {"jitter_window_s", "jitter_window"},
    {"dip_return_fraction", "dip_return_fraction"},
    {"guard", "guard"},
    {"guard_reserve", "guard_reserve"},
    {"predict", "predict"},
    {"max_shaper_duration_s", "max_shaper_duration"},
    {"max_command", "max_command"},
    {"max_velocity", "max_velocity"},
    {"max_acceleration", "max_acceleration"},
    {"clamp", "clamp"},
    // identify and recommend (_identify)
    {"band", "band_lo, band_hi"},
    {"vtol", "vtol"},
    {"max_overtravel", "max_overtravel"},
    {"candidates", "candidates"},
    {"shapers", "shapers"},
    {"design_dampings", "design_dampings"},
    {"max_smoothing", "max_smoothing"},
    {"modes", "modes"},
    {"input_exponent", "input_exponent"},
    {"segment", "segment"},
    {"method", "method"},
};

inline std::string python_message(const InvalidArgument& e) {
  for (const auto& [field, keyword] : kKeywords)
    if (e.field == field) return e.renamed(keyword);
  return e.what();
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
