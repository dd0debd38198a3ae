// Internal: text helpers of the export printers.
#pragma once

#include <cctype>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include <fmt/format.h>

namespace inshape::detail {

// Replaces every token (in order) in a template; templates use @TOKEN@ so C and ST braces stay literal.
inline std::string subst(std::string text, const std::vector<std::pair<std::string, std::string>>& tokens) {
  for (const auto& [token, value] : tokens) {
    std::string out;
    std::size_t pos = 0, hit;
    while ((hit = text.find(token, pos)) != std::string::npos) {
      out.append(text, pos, hit - pos);
      out += value;
      pos = hit + token.size();
    }
    out.append(text, pos, std::string::npos);
    text = std::move(out);
  }
  return text;
}

inline std::string upper(std::string s) {
  for (char& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return s;
}

// 17 significant digits: parses back to the same double (IEEE round trip).
inline std::string c_real(double v) {
  std::string s = fmt::format("{:.17g}", v);
  if (s.find_first_of(".en") == std::string::npos) s += ".0";
  return s;
}

// IEC 61131-3 real literal: digits '.' digits [E [sign] digits]; the point is mandatory.
inline std::string st_real(double v) {
  std::string s = fmt::format("{:.17g}", v);
  const std::size_t e = s.find('e');
  std::string mant = e == std::string::npos ? s : s.substr(0, e);
  if (mant.find('.') == std::string::npos) mant += ".0";
  return e == std::string::npos ? mant : mant + "E" + s.substr(e + 1);
}

}  // namespace inshape::detail
