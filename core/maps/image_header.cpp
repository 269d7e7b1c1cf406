#include "maps/image_header.h"

#include <cctype>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <vector>

namespace cairn::maps {

namespace {

/// Enough for any header of these formats (a JPEG's frame header may follow large EXIF
/// and thumbnail segments).
constexpr std::size_t kPrefixBytes = 1 << 20;

std::uint32_t be16(const std::vector<unsigned char> &b, std::size_t at) { return std::uint32_t(b[at]) << 8 | b[at + 1]; }
std::uint32_t be32(const std::vector<unsigned char> &b, std::size_t at) { return be16(b, at) << 16 | be16(b, at + 2); }
std::int64_t le32(const std::vector<unsigned char> &b, std::size_t at) {
  return std::int32_t(std::uint32_t(b[at]) | std::uint32_t(b[at + 1]) << 8 | std::uint32_t(b[at + 2]) << 16 |
                      std::uint32_t(b[at + 3]) << 24);
}

ImageHeader fail(std::string *error, const std::string &why) {
  if (error) *error = why;
  return {};
}

/// netpbm: "P5 <width> <height> <maxval>" with whitespace and # comments between; `at` is
/// left after the last token's single whitespace byte (where a binary raster starts).
bool netpbmNumber(const std::vector<unsigned char> &b, std::size_t &at, std::int64_t &value) {
  while (at < b.size()) {
    if (b[at] == '#') {
      while (at < b.size() && b[at] != '\n' && b[at] != '\r') ++at;
    } else if (std::isspace(b[at])) {
      ++at;
    } else {
      break;
    }
  }
  if (at >= b.size() || !std::isdigit(b[at])) return false;
  value = 0;
  while (at < b.size() && std::isdigit(b[at])) {
    value = value * 10 + (b[at++] - '0');
    if (value > 1'000'000'000) value = 1'000'000'000;  // beyond any limit; no overflow
  }
  return true;
}

ImageHeader netpbm(const std::vector<unsigned char> &b, std::uintmax_t fileSize, std::string *error) {
  const char kind = char(b[1]);
  ImageHeader h;
  h.format = kind == '1' || kind == '4' ? "PBM" : (kind == '2' || kind == '5' ? "PGM" : "PPM");
  std::size_t at = 2;
  std::int64_t maxval = 1;
  if (!netpbmNumber(b, at, h.width) || !netpbmNumber(b, at, h.height) ||
      (kind != '1' && kind != '4' && !netpbmNumber(b, at, maxval)))
    return fail(error, h.format + " header without a width, height and maximum value");
  ++at;  // the one whitespace byte before the raster
  if (maxval < 1 || maxval > 65535) return fail(error, h.format + " maximum value " + std::to_string(maxval) + " is not 1-65535");
  if (h.width < 1 || h.height < 1 || h.width > kMaxImagePixels || h.height > kMaxImagePixels ||
      h.width * h.height > kMaxImagePixels)
    return h;  // judged by the caller
  const std::int64_t channels = kind == '3' || kind == '6' ? 3 : 1, bytes = maxval > 255 ? 2 : 1;
  const std::int64_t pixels = h.width * h.height;
  // The raster's least size: binary packed bits, binary samples, or one character a sample.
  const std::int64_t need = kind == '4'   ? (h.width + 7) / 8 * h.height
                            : kind >= '5' ? pixels * channels * bytes
                                          : pixels * channels;
  if (std::int64_t(fileSize) - std::int64_t(at) < need)
    return fail(error, h.format + " of " + std::to_string(h.width) + " x " + std::to_string(h.height) + " needs " +
                           std::to_string(need) + " bytes of pixels, the file holds " +
                           std::to_string(std::int64_t(fileSize) - std::int64_t(at)));
  return h;
}

/// TIFF: the first IFD's ImageWidth (256) and ImageLength (257), SHORT or LONG.
ImageHeader tiff(const std::vector<unsigned char> &b, std::string *error) {
  const bool little = b[0] == 'I';
  auto u16 = [&](std::size_t at) { return little ? std::uint32_t(b[at] | b[at + 1] << 8) : be16(b, at); };
  auto u32 = [&](std::size_t at) { return little ? std::uint32_t(u16(at) | u16(at + 2) << 16) : be32(b, at); };
  const std::size_t ifd = u32(4);
  if (ifd + 2 > b.size()) return fail(error, "TIFF whose first directory lies beyond its first bytes");
  ImageHeader h{"TIFF", 0, 0};
  const std::size_t entries = u16(ifd);
  for (std::size_t k = 0; k < entries && ifd + 2 + 12 * (k + 1) <= b.size(); ++k) {
    const std::size_t e = ifd + 2 + 12 * k;
    const std::uint32_t tag = u16(e), type = u16(e + 2);
    const std::int64_t value = type == 3 ? u16(e + 8) : (type == 4 ? u32(e + 8) : 0);
    if (tag == 256) h.width = value;
    if (tag == 257) h.height = value;
  }
  return h;
}

ImageHeader jpeg(const std::vector<unsigned char> &b, std::string *error) {
  std::size_t at = 2;
  while (at + 4 <= b.size()) {
    if (b[at] != 0xFF) return fail(error, "JPEG with a broken marker before its frame header");
    const unsigned char marker = b[at + 1];
    if (marker == 0xFF) {  // fill byte
      ++at;
      continue;
    }
    if (marker == 0x01 || (marker >= 0xD0 && marker <= 0xD7)) {  // no length
      at += 2;
      continue;
    }
    if (marker == 0xD9 || marker == 0xDA) break;  // end of image or scan data before a frame header
    const std::uint32_t length = be16(b, at + 2);
    if (length < 2) return fail(error, "JPEG segment of length " + std::to_string(length));
    const bool frame = marker >= 0xC0 && marker <= 0xCF && marker != 0xC4 && marker != 0xC8 && marker != 0xCC;
    if (frame) {
      if (at + 9 > b.size()) break;
      ImageHeader h{"JPEG", be16(b, at + 7), be16(b, at + 5)};
      return h;
    }
    at += 2 + length;
  }
  return fail(error, "JPEG without a frame header (no size) in its first " + std::to_string(kPrefixBytes) + " bytes");
}

}  // namespace

ImageHeader readImageHeader(const std::string &path, std::string *error) {
  std::error_code ec;
  const std::uintmax_t fileSize = std::filesystem::file_size(path, ec);
  if (ec) return fail(error, "cannot read: " + ec.message());
  std::ifstream in(path, std::ios::binary);
  if (!in) return fail(error, "cannot open");
  std::vector<unsigned char> b(std::size_t(std::min<std::uintmax_t>(fileSize, kPrefixBytes)));
  in.read(reinterpret_cast<char *>(b.data()), std::streamsize(b.size()));
  b.resize(std::size_t(in.gcount()));

  ImageHeader h;
  static const unsigned char png[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  if (b.size() >= 24 && std::memcmp(b.data(), png, 8) == 0 && std::memcmp(b.data() + 12, "IHDR", 4) == 0) {
    h = {"PNG", be32(b, 16), be32(b, 20)};
  } else if (b.size() >= 3 && b[0] == 0xFF && b[1] == 0xD8 && b[2] == 0xFF) {
    h = jpeg(b, error);
  } else if (b.size() >= 26 && b[0] == 'B' && b[1] == 'M') {
    const std::int64_t dib = le32(b, 14);
    if (dib == 12)
      h = {"BMP", std::int64_t(b[18] | b[19] << 8), std::int64_t(b[20] | b[21] << 8)};
    else if (dib >= 40)
      h = {"BMP", le32(b, 18), le32(b, 22) < 0 ? -le32(b, 22) : le32(b, 22)};
    else
      return fail(error, "BMP with an unknown header of " + std::to_string(dib) + " bytes");
  } else if (b.size() >= 8 && ((b[0] == 'I' && b[1] == 'I' && b[2] == 42 && b[3] == 0) ||
                               (b[0] == 'M' && b[1] == 'M' && b[2] == 0 && b[3] == 42))) {
    h = tiff(b, error);
  } else if (b.size() >= 3 && b[0] == 'P' && b[1] >= '1' && b[1] <= '6' && std::isspace(b[2])) {
    h = netpbm(b, fileSize, error);
  } else {
    return fail(error, "not a PNG, JPEG, BMP, TIFF, PGM, PPM or PBM image (by its first bytes)");
  }
  if (h.format.empty()) return h;  // the format's own reader said why
  if (h.width < 1 || h.height < 1)
    return fail(error, h.format + " of " + std::to_string(h.width) + " x " + std::to_string(h.height) + " pixels");
  if (h.width > kMaxImagePixels || h.height > kMaxImagePixels || h.width * h.height > kMaxImagePixels)
    return fail(error, h.format + " of " + std::to_string(h.width) + " x " + std::to_string(h.height) + " pixels: more than " +
                           std::to_string(kMaxImagePixels) + " pixels");
  return h;
}

}  // namespace cairn::maps
