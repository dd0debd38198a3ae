// Where in a JSON text its parse failed, as a user reads it: the line and the key path
// ("amplitudes[1]", "modes[0].frequency_hz"). nlohmann's own exceptions name neither for a number
// beyond a double (`1e400`: out_of_range.406 "number overflow"), so a file with one would be
// reported without the file or the field (issue 27). Header only: used by the shaper-file reader
// (inshape::io) and the design-spec reader.
#pragma once

#include <algorithm>
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

namespace inshape::detail {

struct JsonWhere {
  std::size_t line = 0;  // 1-based
  std::string path;      // "" at the top level
  std::string token;     // the text nlohmann stopped at (e.g. "1e400")
};

// A SAX pass that only keeps the path to the value being read; stops at the first error.
class JsonPathTracker : public nlohmann::json_sax<nlohmann::json> {
 public:
  explicit JsonPathTracker(JsonWhere& where, std::string_view text) : where_(where), text_(text) {}
  bool null() override { return value(); }
  bool boolean(bool) override { return value(); }
  bool number_integer(number_integer_t) override { return value(); }
  bool number_unsigned(number_unsigned_t) override { return value(); }
  bool number_float(number_float_t, const string_t&) override { return value(); }
  bool string(string_t&) override { return value(); }
  bool binary(binary_t&) override { return value(); }
  bool start_object(std::size_t) override {
    stack_.push_back({true, 0, {}});
    return true;
  }
  bool key(string_t& k) override {
    stack_.back().key = k;
    return true;
  }
  bool end_object() override {
    stack_.pop_back();
    return value();
  }
  bool start_array(std::size_t) override {
    stack_.push_back({false, 0, {}});
    return true;
  }
  bool end_array() override {
    stack_.pop_back();
    return value();
  }
  bool parse_error(std::size_t position, const std::string& last_token, const nlohmann::detail::exception&) override {
    std::string path;
    for (const Level& l : stack_) {
      if (l.object) path += (path.empty() ? "" : ".") + l.key;
      else path += fmt::format("[{}]", l.index);
    }
    const std::size_t end = std::min(position, text_.size());
    where_.line = 1 + static_cast<std::size_t>(std::count(text_.begin(), text_.begin() + static_cast<std::ptrdiff_t>(end), '\n'));
    where_.path = path;
    where_.token = last_token;
    return false;
  }

 private:
  struct Level {
    bool object;
    std::size_t index;  // arrays: the element being read
    std::string key;    // objects: the key being read
  };
  bool value() {
    if (!stack_.empty() && !stack_.back().object) ++stack_.back().index;
    return true;
  }
  JsonWhere& where_;
  std::string_view text_;
  std::vector<Level> stack_;
};

inline JsonWhere json_error_where(std::string_view text) {
  JsonWhere where;
  JsonPathTracker tracker(where, text);
  nlohmann::json::sax_parse(text.begin(), text.end(), &tracker);
  return where;
}

// "line 3, "amplitudes"[1]: number 1e400 is beyond a double's range (|x| <= 1.8e308)" when
// `e` is nlohmann's number overflow; otherwise "" (the caller keeps nlohmann's own message, which
// gives the line and column for syntax errors).
inline std::string json_number_overflow(std::string_view text, const nlohmann::json::exception& e) {
  if (e.id != 406) return {};
  const JsonWhere w = json_error_where(text);
  return fmt::format("line {}, {}: number {} is beyond the range of a double (|x| <= 1.8e308)", w.line,
                     w.path.empty() ? std::string("the top level") : "key " + w.path, w.token);
}

}  // namespace inshape::detail
