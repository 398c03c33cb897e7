#include "io/exif.hpp"

#include "geo/error.hpp"
#include "geo/files.hpp"

#include <OpenImageIO/imageio.h>
#include <cmath>
#include <filesystem>

namespace macchia::io {

namespace {
std::optional<double> degrees(const OIIO::ImageSpec& s, const char* name, const char* ref,
                              char negative) {
  const OIIO::ParamValue* p = s.find_attribute(name);
  if (!p || p->type().basetype != OIIO::TypeDesc::FLOAT ||
      p->type().numelements() * p->type().aggregate < 3)
    return std::nullopt;
  const float* v = static_cast<const float*>(p->data());
  double d = v[0] + v[1] / 60.0 + v[2] / 3600.0;
  const std::string r = s.get_string_attribute(ref);
  if (!r.empty() && r[0] == negative) d = -d;
  return d;
}
std::optional<double> number(const OIIO::ImageSpec& s, const char* name) {
  const OIIO::ParamValue* p = s.find_attribute(name);
  if (!p) return std::nullopt;
  return double(s.get_float_attribute(name));
}
void dms(OIIO::ImageSpec& s, const char* name, double value) {
  value = std::abs(value);
  const float d = float(std::floor(value)), m = float(std::floor((value - d) * 60.0));
  const float sec = float(((value - d) * 60.0 - m) * 60.0);
  const float v[3] = {d, m, sec};
  s.attribute(name, OIIO::TypeDesc(OIIO::TypeDesc::FLOAT, 3), v);
}
} // namespace

PhotoExif readExif(const std::string& path) {
  geo::requireRegularFile(path, "compare: photo"); // /dev/zero or a FIFO would hang the reader
  auto in = OIIO::ImageInput::open(path);
  if (!in) throw InputError("compare: cannot read " + path + " (" + OIIO::geterror() + ")");
  const OIIO::ImageSpec& s = in->spec();
  PhotoExif e;
  e.width = s.width;
  e.height = s.height;
  if (e.width < 8 || e.height < 8 || e.width > 100000 || e.height > 100000)
    throw InputError("compare: " + path + " is " + std::to_string(e.width) + " x " +
                     std::to_string(e.height) + " pixels; expected 8..100000 on each side");
  // EXIF comes from strangers: a tag out of its range (a rational x/0, a
  // latitude of 1000) is a clear error naming it, never a camera at infinity.
  auto check = [&](const char* tag, std::optional<double> v, double lo, double hi,
                   const char* unit) {
    if (v && !(std::isfinite(*v) && *v >= lo && *v <= hi))
      throw InputError("compare: " + path + " EXIF " + tag + ": expected " + shownNumber(lo) +
                       ".." + shownNumber(hi) + " " + unit + ", got " + shownNumber(*v) +
                       " (give the value as a flag instead)");
    return v;
  };
  e.lat =
      check("GPSLatitude", degrees(s, "GPS:Latitude", "GPS:LatitudeRef", 'S'), -90, 90, "degrees");
  e.lon = check("GPSLongitude", degrees(s, "GPS:Longitude", "GPS:LongitudeRef", 'W'), -180, 180,
                "degrees");
  if (auto a = number(s, "GPS:Altitude"))
    e.altM = check("GPSAltitude", s.get_int_attribute("GPS:AltitudeRef", 0) == 1 ? -*a : *a, -500,
                   9000, "m");
  e.headingDeg = check("GPSImgDirection", number(s, "GPS:ImgDirection"), 0, 360, "degrees");
  e.headingMagnetic = s.get_string_attribute("GPS:ImgDirectionRef") == "M";
  if (auto f = number(s, "Exif:FocalLengthIn35mmFilm"); f && *f != 0)
    e.focal35mm = check("FocalLengthIn35mmFilm", f, 1, 5000, "mm");
  if (auto f = number(s, "Exif:FocalLength"); f && *f != 0)
    e.focalMm = check("FocalLength", f, 0.1, 5000, "mm");
  // Strings from strangers: only their length is trusted here; geo::exifTime
  // parses them and refuses what is not a moment.
  e.dateTimeOriginal = s.get_string_attribute("Exif:DateTimeOriginal").substr(0, 64);
  e.offsetTimeOriginal = s.get_string_attribute("Exif:OffsetTimeOriginal").substr(0, 16);
  if (e.offsetTimeOriginal.empty())
    e.offsetTimeOriginal = s.get_string_attribute("Exif:OffsetTime").substr(0, 16);
  return e;
}

void writeJpegWithExif(const std::string& path, int width, int height, const unsigned char* rgb,
                       const PhotoExif& e) {
  OIIO::ImageSpec spec(width, height, 3, OIIO::TypeDesc::UINT8);
  if (e.lat) {
    dms(spec, "GPS:Latitude", *e.lat);
    spec.attribute("GPS:LatitudeRef", *e.lat < 0 ? "S" : "N");
  }
  if (e.lon) {
    dms(spec, "GPS:Longitude", *e.lon);
    spec.attribute("GPS:LongitudeRef", *e.lon < 0 ? "W" : "E");
  }
  if (e.altM) {
    spec.attribute("GPS:Altitude", float(std::abs(*e.altM)));
    spec.attribute("GPS:AltitudeRef", int(*e.altM < 0 ? 1 : 0));
  }
  if (e.headingDeg) {
    spec.attribute("GPS:ImgDirection", float(*e.headingDeg));
    spec.attribute("GPS:ImgDirectionRef", e.headingMagnetic ? "M" : "T");
  }
  if (e.focal35mm) spec.attribute("Exif:FocalLengthIn35mmFilm", int(std::lround(*e.focal35mm)));
  if (e.focalMm) spec.attribute("Exif:FocalLength", float(*e.focalMm));
  if (!e.dateTimeOriginal.empty()) spec.attribute("Exif:DateTimeOriginal", e.dateTimeOriginal);
  if (!e.offsetTimeOriginal.empty())
    spec.attribute("Exif:OffsetTimeOriginal", e.offsetTimeOriginal);
  spec.attribute("CompressionQuality", 95);
  auto out = OIIO::ImageOutput::create(path);
  if (!out || !out->open(path, spec) || !out->write_image(OIIO::TypeDesc::UINT8, rgb) ||
      !out->close())
    throw InputError("output: cannot write " + path);
}

} // namespace macchia::io
