#include "gamebots/message.h"

#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>

namespace cairn::gamebots {

namespace {
const std::string kEmpty;
bool isSpace(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; }
}  // namespace

const std::string &Segment::key() const { return words.empty() ? kEmpty : words.front(); }

std::string Segment::value() const {
  std::string out;
  for (std::size_t i = 1; i < words.size(); ++i) {
    if (i > 1) out.push_back(' ');
    out.append(words[i]);
  }
  return out;
}

std::optional<std::string> Segment::field(std::string_view name) const {
  for (std::size_t i = 0; i + 1 < words.size(); i += 2)
    if (words[i] == name) return words[i + 1];
  return std::nullopt;
}

const Segment *Message::find(std::string_view key) const {
  for (const Segment &s : segments)
    if (s.key() == key) return &s;
  return nullptr;
}

std::optional<std::string> Message::value(std::string_view key) const {
  const Segment *s = find(key);
  if (!s) return std::nullopt;
  return s->value();
}

std::vector<const Segment *> Message::all(std::string_view key) const {
  std::vector<const Segment *> out;
  for (const Segment &s : segments)
    if (s.key() == key) out.push_back(&s);
  return out;
}

Message &Message::add(std::string key, std::string value) {
  Segment s;
  s.words.push_back(std::move(key));
  if (!value.empty()) s.words.push_back(std::move(value));
  segments.push_back(std::move(s));
  return *this;
}

Message &Message::addWords(std::vector<std::string> words) {
  segments.push_back(Segment{std::move(words)});
  return *this;
}

ParseResult parseMessage(std::string_view line) {
  ParseResult r;
  auto fail = [&](std::size_t column, const std::string &why) {
    r.error = "column " + std::to_string(column + 1) + ": " + why;
    r.message = {};
    return r;
  };
  while (!line.empty() && isSpace(line.back())) line.remove_suffix(1);
  std::size_t i = 0;
  while (i < line.size() && isSpace(line[i])) ++i;
  if (i == line.size()) return fail(0, "empty message");
  const std::size_t typeStart = i;
  while (i < line.size() && !isSpace(line[i]) && line[i] != '{' && line[i] != '}') ++i;
  r.message.type.assign(line.substr(typeStart, i - typeStart));
  if (r.message.type.empty()) return fail(typeStart, "expected a message type (INIT, DRIVE, …) before the first '{'");
  for (char c : r.message.type)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_')
      return fail(typeStart, "'" + r.message.type + "' is not a message type");
  for (;;) {
    while (i < line.size() && isSpace(line[i])) ++i;
    if (i == line.size()) break;
    if (line[i] != '{') return fail(i, std::string("expected '{' but found '") + line[i] + "'");
    const std::size_t open = i++;
    Segment seg;
    std::string word;
    bool closed = false;
    for (; i < line.size(); ++i) {
      const char c = line[i];
      if (c == '}') {
        closed = true;
        ++i;
        break;
      }
      if (c == '{') return fail(i, "'{' inside a segment (a '}' is missing)");
      if (isSpace(c)) {
        if (!word.empty()) seg.words.push_back(std::move(word)), word.clear();
      } else {
        word.push_back(c);
      }
    }
    if (!closed) return fail(open, "segment not closed: '}' missing");
    if (!word.empty()) seg.words.push_back(std::move(word));
    if (seg.words.empty()) return fail(open, "empty segment '{}'");
    r.message.segments.push_back(std::move(seg));
  }
  return r;
}

std::string formatMessage(const Message &message) {
  std::string out = message.type;
  for (const Segment &s : message.segments) {
    out.append(" {");
    for (std::size_t i = 0; i < s.words.size(); ++i) {
      if (i) out.push_back(' ');
      out.append(s.words[i]);
    }
    out.push_back('}');
  }
  out.append("\r\n");
  return out;
}

std::optional<double> parseNumber(std::string_view text) {
  while (!text.empty() && isSpace(text.front())) text.remove_prefix(1);
  while (!text.empty() && isSpace(text.back())) text.remove_suffix(1);
  if (!text.empty() && text.front() == '+') text.remove_prefix(1);
  if (text.empty()) return std::nullopt;
  double v = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec != std::errc() || end != text.data() + text.size() || !std::isfinite(v) || std::fabs(v) > kMaxNumber)
    return std::nullopt;
  return v;
}

std::optional<std::vector<double>> parseNumbers(std::string_view text, std::size_t expected) {
  std::vector<double> out;
  std::size_t start = 0;
  for (std::size_t i = 0; i <= text.size(); ++i) {
    if (i == text.size() || text[i] == ',') {
      const auto v = parseNumber(text.substr(start, i - start));
      if (!v) return std::nullopt;
      out.push_back(*v);
      start = i + 1;
    }
  }
  if (out.empty() || (expected && out.size() != expected)) return std::nullopt;
  return out;
}

std::optional<bool> parseBool(std::string_view text) {
  std::string t;
  for (char c : text) t.push_back(static_cast<char>(std::tolower(static_cast<unsigned char>(c))));
  if (t == "true" || t == "1") return true;
  if (t == "false" || t == "0") return false;
  return std::nullopt;
}

std::string formatNumber(double value, int decimals) {
  if (!std::isfinite(value)) value = 0.0;
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, value);
  std::string s(buf);
  if (s == "-0" || (s.size() > 1 && s[0] == '-' && s.find_first_not_of("-0.") == std::string::npos)) s.erase(0, 1);
  return s;
}

std::string formatNumbers(const std::vector<double> &values, int decimals) {
  std::string out;
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (i) out.push_back(',');
    out.append(formatNumber(values[i], decimals));
  }
  return out;
}

std::vector<std::string> LineSplitter::feed(std::string_view bytes) {
  std::vector<std::string> lines;
  for (char c : bytes) {
    if (c == '\n') {
      if (skipping_) {
        skipping_ = false;
      } else {
        if (!partial_.empty() && partial_.back() == '\r') partial_.pop_back();
        lines.push_back(std::move(partial_));
      }
      partial_.clear();
      continue;
    }
    if (skipping_) continue;
    if (partial_.size() >= maxLine_) {
      partial_.clear();
      skipping_ = true;
      ++overlong_;
      continue;
    }
    partial_.push_back(c);
  }
  return lines;
}

}  // namespace cairn::gamebots
