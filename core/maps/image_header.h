#pragma once
// What an image file says it is, read from its first bytes before any decoder runs (issue
// 20: a fuzzed map_server image whose bytes looked like DICOM sent OpenCV's GDCM reader to
// allocate 2 GB; any header may claim a size its data cannot fill, and the decoder
// allocates the claimed size first). Only the formats maps and floor plans come in are
// taken — PNG, JPEG, BMP, TIFF and the netpbm family (PBM, PGM, PPM) — and only up to
// kMaxImagePixels. No OpenCV here: the check runs before it.

#include <cstdint>
#include <string>

namespace cairn::maps {

/// 10⁸ pixels: a 10,000 × 10,000 plan, 200 m × 200 m at 2 cm/px.
inline constexpr std::int64_t kMaxImagePixels = 100'000'000;

struct ImageHeader {
  std::string format;  ///< "PNG", "JPEG", "BMP", "PGM", …
  std::int64_t width = 0, height = 0;
};

/// The header of the image at `path`, or an empty format and `*error` saying why it is not
/// taken: unreadable, not one of the formats above, no size in its header, more than
/// kMaxImagePixels, or (netpbm binary) fewer bytes than its size needs. The message names
/// no path; the caller adds it.
ImageHeader readImageHeader(const std::string &path, std::string *error);

}  // namespace cairn::maps
