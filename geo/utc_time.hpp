#pragma once
// Moments in UTC from the texts users give: ISO 8601 in scenes and flags, EXIF
// DateTimeOriginal (+ OffsetTimeOriginal) in photos.
#include <cstdint>
#include <optional>
#include <string>

namespace macchia::geo {

struct UtcTime {
  std::int64_t unixSeconds = 0; // seconds since 1970-01-01T00:00:00Z
  std::string iso() const;      // "YYYY-MM-DDTHH:MM:SSZ"
  double julianDay() const { return double(unixSeconds) / 86400.0 + 2440587.5; }
};

// "YYYY-MM-DDTHH:MM[:SS[.fff]]" followed by "Z" or "+HH:MM" / "-HH:MM" (a
// space may stand for the T). A time without a zone is refused: a sun placed
// hours off is worse than an error. Years 1900..2200. Throws InputError naming
// `what` and the form expected.
UtcTime parseIsoTime(const std::string& text, const std::string& what);

// EXIF "YYYY:MM:DD HH:MM:SS" with its offset tag ("+02:00"). Without an
// offset the time is local to an unknown zone: nullopt, and the caller says so.
std::optional<UtcTime> exifTime(const std::string& dateTimeOriginal,
                                const std::string& offsetTimeOriginal);

} // namespace macchia::geo
