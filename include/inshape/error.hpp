// inshape/error.hpp - how inshape reports problems.
//
// Off the real-time path, bad input throws inshape::InvalidArgument (a std::invalid_argument): the
// field it is about (the library's own name for it, e.g. `sample_period`, `vtol`), the value given
// and what is allowed, as data. Its message is "FIELD: PROBLEM". Each front end (CLI, Python, C API,
// web) renames the field through its one table of names (its option, keyword or struct member), so a
// library message never names one front end's option. A design that cannot be met throws
// inshape::DesignError. The real-time path (filter.hpp) never throws: it returns a Status.
//
// Warnings and notes (Identification::warnings, Recommendation::warnings, ...) are text; where one
// is about an input it names the field in backquotes (`max_smoothing`), and a front end shows it
// through rename_fields with its own table.
#pragma once

#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>

#include "inshape/export.hpp"

namespace inshape {

class INSHAPE_API InvalidArgument : public std::invalid_argument {
 public:
  // `problem`: what is wrong, without the field ("must be a finite number > 0, got -1"); empty: made
  // from `allowed` and `value` as "must be ALLOWED, got VALUE".
  InvalidArgument(std::string field_, std::string value_, std::string allowed_, std::string problem_ = "")
      : std::invalid_argument(message(field_, value_, allowed_, problem_)),
        field(std::move(field_)),
        value(std::move(value_)),
        allowed(std::move(allowed_)),
        problem(problem_.empty() ? "must be " + allowed + ", got " + value : std::move(problem_)) {}

  std::string field;    // the library's name of the input: a FilterConfig member, an option struct's member
  std::string value;    // what was given, as text ("" when the problem is a missing input)
  std::string allowed;  // the allowed range or set, in words ("a finite number > 0", "balanced or paper")
  std::string problem;  // the message without "FIELD: "

  // The message with the field named as a front end calls it ("--sample-time: must be ...").
  std::string renamed(std::string_view name) const { return std::string(name) + ": " + problem; }

 private:
  static std::string message(const std::string& f, const std::string& v, const std::string& a, const std::string& p) {
    return f + ": " + (p.empty() ? "must be " + a + ", got " + v : p);
  }
};

// `text` with each backquoted field name (`max_smoothing`: letters, digits and '_') replaced by
// name_of(field) (a std::string_view; empty: the field itself, without its quotes).
// Other backquoted text stays as it is.
template <class NameOf>
std::string rename_fields(std::string_view text, NameOf&& name_of) {
  std::string out;
  out.reserve(text.size());
  std::size_t i = 0;
  while (i < text.size()) {
    const std::size_t open = text.find('`', i);
    const std::size_t close = open == std::string_view::npos ? open : text.find('`', open + 1);
    if (close == std::string_view::npos) break;
    const std::string_view field = text.substr(open + 1, close - open - 1);
    bool is_field = !field.empty();
    for (const char c : field)
      is_field = is_field && ((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_');
    out.append(text.substr(i, open - i));
    if (is_field) {
      const std::string_view name = name_of(field);
      out.append(name.empty() ? field : name);
      i = close + 1;
    } else {
      out.push_back('`');
      i = open + 1;
    }
  }
  out.append(text.substr(i));
  return out;
}

// A requested design that is well-formed but cannot be delivered (infeasible, solver failed,
// outside the validity range of a published curve fit and no numerical fallback).
class INSHAPE_API DesignError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace inshape
