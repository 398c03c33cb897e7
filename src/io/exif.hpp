#pragma once
// The camera a photo's EXIF describes (OpenImageIO reads it).
#include <optional>
#include <string>

namespace macchia::io {

struct PhotoExif {
  int width = 0, height = 0;
  std::optional<double> lat, lon, altM; // GPS; altitude above sea level
  std::optional<double> headingDeg;     // GPSImgDirection
  bool headingMagnetic = false;         // GPSImgDirectionRef = "M"
  std::optional<double> focal35mm;      // Exif:FocalLengthIn35mmFilm
  std::optional<double> focalMm;        // Exif:FocalLength
  std::string dateTimeOriginal;         // "YYYY:MM:DD HH:MM:SS", local to the camera
  std::string offsetTimeOriginal;       // its zone, "+02:00" (EXIF 2.31)
};

PhotoExif readExif(const std::string& path);

// Writes a JPEG with GPS and lens tags (tests make "photos" with it).
void writeJpegWithExif(const std::string& path, int width, int height, const unsigned char* rgb,
                       const PhotoExif& exif);

} // namespace macchia::io
