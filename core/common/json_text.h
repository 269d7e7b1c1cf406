#pragma once
// JSON text pieces shared by the writers that emit JSON by hand (reports, JSON-lines
// decoding) — hand-written because they stream large outputs without building a DOM.

#include <cstdio>
#include <string>
#include <string_view>

namespace cairn {

/// Appends `s` as a quoted JSON string: quotes, backslashes and control characters escaped.
inline void appendJsonString(std::string &out, std::string_view s) {
  out += '"';
  for (const char c : s) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04x", static_cast<unsigned>(static_cast<unsigned char>(c)));
          out += buf;
        } else {
          out += c;
        }
    }
  }
  out += '"';
}

/// `s` as a quoted JSON string.
inline std::string jsonQuoted(std::string_view s) {
  std::string out;
  out.reserve(s.size() + 2);
  appendJsonString(out, s);
  return out;
}

}  // namespace cairn
