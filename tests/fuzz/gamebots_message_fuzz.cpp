// Arbitrary bytes in arbitrary chunks through LineSplitter, every line through
// parseMessage; what parses must format and parse back to the same message, and every
// number read from it must be finite and within kMaxNumber (issue 20: a Location of 1e9
// hung the server further down).
#include "fuzz/gamebots_message_fuzz.h"

#include "gamebots/message.h"

#include <cmath>
#include <cstdlib>
#include <string>
#include <string_view>

using namespace cairn::gamebots;

namespace {

void check(bool ok) {
  if (!ok) std::abort();
}

void checkLine(const std::string &line) {
  const ParseResult r = parseMessage(line);
  if (!r.ok()) {
    check(r.error.rfind("column ", 0) == 0);  // errors name the column
    check(r.message.type.empty() && r.message.segments.empty());
    return;
  }
  const Message &m = r.message;
  check(!m.type.empty());
  const std::string text = formatMessage(m);
  check(text.size() >= 2 && text.compare(text.size() - 2, 2, "\r\n") == 0);
  const ParseResult again = parseMessage(text);
  check(again.ok() && again.message.type == m.type && again.message.segments.size() == m.segments.size());
  for (std::size_t i = 0; i < m.segments.size(); ++i) {
    const Segment &s = m.segments[i];
    check(!s.words.empty() && again.message.segments[i].words == s.words);
    check(m.find(s.key()) != nullptr);
    for (const auto &list : {parseNumbers(s.value()), parseNumbers(s.value(), 3)})
      if (list)
        for (double v : *list) {
          check(std::isfinite(v) && std::fabs(v) <= kMaxNumber);
          check(parseNumber(formatNumber(v, 3)).has_value());  // what the server prints, it reads back
        }
    for (std::size_t w = 0; w < s.words.size(); ++w) {
      if (const auto v = parseNumber(s.words[w])) check(std::isfinite(*v) && std::fabs(*v) <= kMaxNumber);
      parseBool(s.words[w]);
      s.field(s.words[w]);
    }
  }
}

}  // namespace

int cairnFuzzGamebotsMessage(const uint8_t *data, size_t size) {
  constexpr std::size_t kMaxLine = 4096;  // small, so overlong lines are explored too
  LineSplitter lines(kMaxLine);
  const std::size_t chunk = 1 + size % 61;  // split points vary with the input
  const char *bytes = reinterpret_cast<const char *>(data);
  for (std::size_t pos = 0; pos < size; pos += chunk)
    for (const std::string &line : lines.feed(std::string_view(bytes + pos, std::min(chunk, size - pos)))) {
      check(line.size() <= kMaxLine && line.find('\n') == std::string::npos);
      checkLine(line);
    }
  // A whole input as one line, as the server's ERR path sees a line without a newline.
  if (size <= kMaxLine) checkLine(std::string(bytes, size));
  return 0;
}
