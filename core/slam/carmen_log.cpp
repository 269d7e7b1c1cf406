#include "slam/carmen_log.h"

#if CAIRN_HAVE_ZLIB
#include <zlib.h>
#else
#include <cstdio>
#endif

#include <charconv>
#include <cmath>
#include <cstring>
#include <numbers>

namespace cairn::slam {

namespace {

// Splits on blanks without allocating per token.
struct Tokens {
  std::vector<std::string_view> items;
  void split(std::string_view line) {
    items.clear();
    size_t i = 0;
    while (i < line.size()) {
      while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
      const size_t b = i;
      while (i < line.size() && line[i] != ' ' && line[i] != '\t' && line[i] != '\r') ++i;
      if (i > b) items.push_back(line.substr(b, i - b));
    }
  }
};

bool toDouble(std::string_view s, double &v) {
  // std::from_chars for double is in GCC 12's libstdc++.
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  return r.ec == std::errc() && r.ptr == s.data() + s.size();
}

bool toInt(std::string_view s, int &v) {
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  return r.ec == std::errc() && r.ptr == s.data() + s.size();
}

}  // namespace

void carmenBeamGeometry(int beams, double &angleMin, double &angleStep) {
  angleMin = -std::numbers::pi / 2;
  angleStep = beams > 1 ? (beams % 2 == 1 ? std::numbers::pi / (beams - 1) : std::numbers::pi / beams) : 0.0;
}

namespace {

// A FLASER line: n ranges, then x y θ odom_x odom_y odom_θ timestamp. Lines that cannot
// be used are counted in log.skipped by reason. The first scan fixes the beam count (and
// the beam geometry).
void readFlaser(const std::vector<std::string_view> &items, CarmenLog &log, int &beams) {
  int n = 0;
  if (items.size() < 2 || !toInt(items[1], n) || n <= 0 || items.size() < static_cast<size_t>(n) + 2 + 7) {
    ++log.skipped["FLASER line too short or bad beam count"];
    return;
  }
  if (beams >= 0 && n != beams) {
    ++log.skipped["FLASER beam count differs from the first scan"];
    return;
  }
  CarmenScan s;
  s.ranges.resize(static_cast<size_t>(n));
  bool ok = true;
  for (int i = 0; i < n && ok; ++i) ok = toDouble(items[static_cast<size_t>(2 + i)], s.ranges[static_cast<size_t>(i)]);
  const size_t p = static_cast<size_t>(2 + n);
  double v[7];
  for (int k = 0; k < 7 && ok; ++k) ok = toDouble(items[p + static_cast<size_t>(k)], v[k]);
  if (!ok || !std::isfinite(v[0]) || !std::isfinite(v[1]) || !std::isfinite(v[2]) || !std::isfinite(v[6])) {
    ++log.skipped["FLASER number not readable"];
    return;
  }
  if (!log.scans.empty() && v[6] < log.scans.back().time) {
    ++log.skipped["FLASER timestamp goes backwards"];
    return;
  }
  s.pose = {v[0], v[1], v[2]};
  s.odometry = {v[3], v[4], v[5]};
  s.time = v[6];
  if (beams < 0) {
    beams = n;
    carmenBeamGeometry(n, log.angleMin, log.angleStep);
  }
  log.scans.push_back(std::move(s));
}

// One message (non-empty, not a comment): PARAM into log.params, ODOM and the other
// messages only counted, FLASER a scan.
void readMessage(const std::vector<std::string_view> &items, CarmenLog &log, int &beams) {
  const std::string_view type = items[0];
  if (type == "PARAM") {
    if (items.size() >= 3) log.params[std::string(items[1])] = std::string(items[2]);
  } else if (type == "ODOM") {
    ++log.odometryMessages;
  } else if (type != "FLASER") {
    ++log.otherMessages;
  } else {
    readFlaser(items, log, beams);
  }
}

}  // namespace

std::optional<std::string> loadCarmenLog(const std::string &path, CarmenLog &log) {
  log = {};
#if !CAIRN_HAVE_ZLIB
  // Without zlib: plain text only, through the same three calls.
  using gzFile = std::FILE *;
  if (path.ends_with(".gz")) return path + " is gzip-compressed but Cairn was built without zlib: gunzip it first";
  auto gzopen = [](const char *p, const char *m) { return std::fopen(p, m); };
  auto gzbuffer = [](gzFile, int) {};
  auto gzgets = [](gzFile h, char *b, int n) { return std::fgets(b, n, h); };
  auto gzeof = [](gzFile h) { return std::feof(h); };
  auto gzerror = [](gzFile, int *c) {
    *c = 1;
    return "read error";
  };
  auto gzclose = [](gzFile h) { return std::fclose(h); };
  constexpr int Z_OK = 0;
#endif
  gzFile f = gzopen(path.c_str(), "rb");  // zlib reads plain files too
  if (!f) return "cannot open " + path + ": " + std::strerror(errno);
  gzbuffer(f, 1 << 17);
  std::string line;
  std::vector<char> buf(1 << 16);
  Tokens tok;
  int beams = -1;
  bool eof = false;
  while (!eof) {
    line.clear();
    // Read one line of any length.
    for (;;) {
      if (!gzgets(f, buf.data(), static_cast<int>(buf.size()))) {
        eof = true;
        break;
      }
      const size_t len = std::strlen(buf.data());
      line.append(buf.data(), len);
      if (len > 0 && buf[len - 1] == '\n') break;
    }
    if (line.empty()) continue;
    if (!line.empty() && line.back() == '\n') line.pop_back();
    tok.split(line);
    if (tok.items.empty() || tok.items[0].starts_with("#")) continue;
    readMessage(tok.items, log, beams);
  }
  const bool readError = gzeof(f) == 0;
  int code = 0;
  const std::string gzMessage = readError ? gzerror(f, &code) : "";
  gzclose(f);
  if (readError && code != Z_OK) return "error reading " + path + ": " + gzMessage;
  if (log.scans.empty()) return path + " holds no FLASER scans";
  return std::nullopt;
}

}  // namespace cairn::slam
