#include "maps/text_numbers.h"

#include <charconv>
#include <cmath>

namespace cairn::maps::text {

std::string formatNumber(double value) {
  if (value == 0.0) return "0";  // never "-0"
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, value);
  return std::string(buf, r.ptr);
}

std::string_view trimmed(std::string_view s) {
  const auto blank = [](char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; };
  while (!s.empty() && blank(s.front())) s.remove_prefix(1);
  while (!s.empty() && blank(s.back())) s.remove_suffix(1);
  return s;
}

std::optional<double> parseNumber(std::string_view token) {
  token = trimmed(token);
  if (!token.empty() && token.front() == '+') token.remove_prefix(1);
  if (token.empty()) return std::nullopt;
  double v = 0.0;
  const auto r = std::from_chars(token.data(), token.data() + token.size(), v);
  if (r.ec != std::errc() || r.ptr != token.data() + token.size() || !std::isfinite(v)) return std::nullopt;
  return v;
}

std::optional<long long> parseInteger(std::string_view token) {
  token = trimmed(token);
  if (!token.empty() && token.front() == '+') token.remove_prefix(1);
  if (token.empty()) return std::nullopt;
  long long v = 0;
  const auto r = std::from_chars(token.data(), token.data() + token.size(), v);
  if (r.ec != std::errc() || r.ptr != token.data() + token.size()) return std::nullopt;
  return v;
}

std::optional<std::vector<double>> parseNumberList(std::string_view text, char separator, std::size_t count) {
  std::vector<double> out;
  std::size_t start = 0;
  while (true) {
    const std::size_t end = text.find(separator, start);
    const auto v = parseNumber(text.substr(start, end == std::string_view::npos ? std::string_view::npos : end - start));
    if (!v) return std::nullopt;
    out.push_back(*v);
    if (end == std::string_view::npos) break;
    start = end + 1;
  }
  if (out.size() != count) return std::nullopt;
  return out;
}

}  // namespace cairn::maps::text
