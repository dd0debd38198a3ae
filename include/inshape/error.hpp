// inshape/error.hpp - how inshape reports problems.
//
// Off the real-time path, bad input throws std::invalid_argument whose message names the input,
// what was wrong and the allowed range; a design that cannot be met throws inshape::DesignError.
// The real-time path (filter.hpp) never throws: it returns a Status.
#pragma once

#include <stdexcept>
#include <string>

#include "inshape/export.hpp"

namespace inshape {

// A requested design that is well-formed but cannot be delivered (infeasible, solver failed,
// outside the validity range of a published curve fit and no numerical fallback).
class INSHAPE_API DesignError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace inshape
