#include "pipeline/init_scene.hpp"

#include "geo/error.hpp"
#include "geo/osm_extract.hpp"
#include "geo/raster_source.hpp"
#include "stages/georeference.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <deque>
#include <regex>
#include <set>

namespace macchia {

namespace fs = std::filesystem;

namespace {

// The look reads at most this many pixels a side: enough for shares of a
// per cent, cheap on a 100,000-pixel-wide DEM.
constexpr int kLookSide = 1024;

std::string fmt(const char* f, auto... a) {
  char b[512];
  std::snprintf(b, sizeof b, f, a...);
  return b;
}

std::string boxText(const geo::LonLatBox& b) {
  return fmt("lon %.4f..%.4f, lat %.4f..%.4f", b.west, b.east, b.south, b.north);
}

// A TOML basic string.
std::string quoted(const std::string& s) {
  std::string o = "\"";
  for (const char c : s) {
    if (c == '"' || c == '\\')
      o += '\\', o += c;
    else if (std::uint8_t(c) < 0x20 || c == 0x7f)
      o += fmt("\\u%04x", unsigned(std::uint8_t(c)));
    else
      o += c;
  }
  return o + "\"";
}

// A path as the scene writes it: from the scene's folder where it can be.
std::string scenePath(const fs::path& p, const fs::path& dir) {
  std::error_code ec;
  const fs::path abs = fs::absolute(p, ec).lexically_normal();
  const fs::path rel = fs::relative(abs, fs::absolute(dir, ec), ec);
  // Beside or under the scene: relative, so the folder moves whole; far off: absolute.
  int up = 0;
  for (const auto& part : rel)
    up += part == "..";
  return quoted((ec || rel.empty() || up > 2 ? abs : rel).generic_string());
}

std::string upper(std::string s) {
  for (char& c : s)
    c = char(std::toupper(std::uint8_t(c)));
  return s;
}

std::string pixelText(const std::array<double, 2>& px) {
  return std::abs(px[0] - px[1]) < 0.05 * std::max(px[0], px[1])
             ? fmt("%.3g m", 0.5 * (px[0] + px[1]))
             : fmt("%.3g x %.3g m", px[0], px[1]);
}

// A number in its shortest form that keeps 4 significant digits.
std::string num(double v) {
  std::string t = fmt("%.4g", v);
  if (t.find_first_of(".eEn") == std::string::npos) t += ".0";
  return t;
}

struct Sensor {
  const char* name;
  std::vector<const char*> tokens; // in metadata values or the file's name
  std::array<double, 3> nm;        // red, green, blue band centres
};

// Known sensors' true-colour bands (their haze spectra, [classify.haze]).
const std::vector<Sensor>& sensors() {
  static const std::vector<Sensor> s = {
      {"Landsat 8/9 OLI (bands 4, 3, 2)",
       {"LANDSAT_8", "LANDSAT_9", "LANDSAT-8", "LANDSAT-9", "LANDSAT8", "LANDSAT9", "LC08", "LC09",
        "LC8", "LC9", "OLI_TIRS"},
       {655, 562, 482}},
      {"Sentinel-2 MSI (bands 4, 3, 2)",
       {"SENTINEL-2", "SENTINEL2", "S2A_", "S2B_", "S2C_", "S2A", "S2B", "MSIL1C", "MSIL2A"},
       {665, 560, 490}},
      {"Landsat 4/5 TM or 7 ETM+ (bands 3, 2, 1)",
       {"LANDSAT_5", "LANDSAT_7", "LANDSAT_4", "LT05", "LE07", "LT04", "LT5", "LE7"},
       {660, 560, 485}},
  };
  return s;
}

const std::regex& isoWithZone() {
  static const std::regex r(R"(^\d{4}-\d\d-\d\d[T ]\d\d:\d\d(:\d\d(\.\d+)?)?(Z|[+-]\d\d:?\d\d)$)");
  return r;
}

// The acquisition time when the metadata carries it whole (date, time and
// zone): a TIFF's DateTime is when the file was written, and a time with no
// zone could be any of 26 hours.
void findAcquired(const std::vector<std::pair<std::string, std::string>>& md, ImageLook& out) {
  auto get = [&](const std::string& k) -> std::string {
    for (const auto& [key, v] : md)
      if (upper(key) == k) {
        std::string t = v;
        t.erase(std::remove(t.begin(), t.end(), '"'), t.end());
        return t;
      }
    return "";
  };
  auto accept = [&](std::string t, const std::string& from) {
    if (t.size() > 10 && t[10] == ' ') t[10] = 'T';
    // Fractions of a second say nothing the sun needs; the scene takes whole seconds.
    static const std::regex frac(R"((:\d\d)\.\d+)");
    t = std::regex_replace(t, frac, "$1");
    if (!std::regex_match(t, isoWithZone())) return false;
    out.acquired = t;
    out.acquiredWhy = "from the image's " + from;
    return true;
  };
  for (const char* k : {"ACQUISITIONDATETIME", "ACQUISITION_DATETIME", "SENSING_TIME",
                        "DATATAKE_1_DATATAKE_SENSING_START", "PRODUCT_START_TIME"})
    if (const std::string v = get(k); !v.empty() && accept(v, std::string(k) + " metadata")) return;
  const std::string date = get("DATE_ACQUIRED"), time = get("SCENE_CENTER_TIME");
  if (!date.empty() && !time.empty() &&
      accept(date + "T" + time, "DATE_ACQUIRED and SCENE_CENTER_TIME"))
    return;
  // EXIF (aerial photos through GDAL's JPEG driver): "2020:06:05 10:12:00" and its offset.
  const std::string exif = get("EXIF_DATETIMEORIGINAL"), zone = get("EXIF_OFFSETTIMEORIGINAL");
  if (exif.size() >= 19 && !zone.empty()) {
    std::string t = exif.substr(0, 19);
    t[4] = '-', t[7] = '-';
    if (accept(t + zone, "EXIF DateTimeOriginal and OffsetTimeOriginal")) return;
  }
  if (!date.empty())
    out.acquiredWhy = "the metadata gives the date (" + date + ") but not the time of day";
  else if (!exif.empty())
    out.acquiredWhy = "the EXIF time (" + exif + ") has no zone";
  else
    out.acquiredWhy = "the image's metadata carries no acquisition time";
}

ImageLook lookAtImage(const geo::RasterSource& src, const fs::path& path) {
  ImageLook o;
  o.crs = src.crsName();
  o.width = src.width(), o.height = src.height(), o.bands = src.bandCount();
  o.pixelM = src.pixelSizeMeters();
  o.box = src.boundsLonLat();
  o.dataType = src.dataType(1);
  if (o.bands < 3)
    throw InputError("--image " + path.string() + ": " + std::to_string(o.bands) +
                     " band(s); an RGB image needs 3 (red, green, blue)");
  // Bands the file names: red, green, blue where it says so, and the rest
  // for the trained forest.
  for (int b = 1; b <= o.bands; ++b) {
    std::string d = src.bandDescription(b);
    for (char& c : d)
      c = char(std::tolower(std::uint8_t(c)));
    auto has = [&](const char* t) { return d.find(t) != std::string::npos; };
    if (has("nir") || has("near infrared") || has("near-infrared"))
      o.extraBands.push_back({"nir", b});
    else if (has("swir1") || has("swir 1") || has("swir16"))
      o.extraBands.push_back({"swir1", b});
    else if (has("swir2") || has("swir 2") || has("swir22"))
      o.extraBands.push_back({"swir2", b});
    else if (has("red"))
      o.rgb[0] = b;
    else if (has("green"))
      o.rgb[1] = b;
    else if (has("blue"))
      o.rgb[2] = b;
  }
  if (!src.isByte(1)) {
    // Non-8-bit values: the 0.1 and 99.9 percentiles of the three bands.
    std::vector<float> all;
    for (int b : o.rgb) {
      auto [v, w] = src.look(b, 512);
      (void)w;
      for (float x : v)
        if (std::isfinite(x)) all.push_back(x);
    }
    if (all.empty())
      throw InputError("--image " + path.string() + ": no valid pixel in its red, green and blue");
    std::sort(all.begin(), all.end());
    const double lo = all[std::size_t(0.001 * double(all.size() - 1))];
    const double hi = all[std::size_t(0.999 * double(all.size() - 1))];
    if (hi > lo) o.valueRange = std::array<double, 2>{lo, hi};
  }
  const auto md = src.metadata();
  std::string hay = upper(path.filename().string());
  for (const auto& [k, v] : md)
    hay += " " + upper(v);
  for (const Sensor& s : sensors()) {
    for (const char* t : s.tokens)
      if (hay.find(t) != std::string::npos) {
        o.sensor = s.name;
        o.wavelengthsNm = s.nm;
        break;
      }
    if (!o.sensor.empty()) break;
  }
  findAcquired(md, o);
  return o;
}

} // namespace

DemLook lookAtDem(const std::vector<float>& values, int width) {
  DemLook d;
  if (width <= 0 || values.empty() || values.size() % std::size_t(width)) return d;
  const int h = int(values.size() / std::size_t(width));
  std::size_t nodata = 0, zero = 0, below = 0, land = 0;
  double lo = 1e300, hi = -1e300;
  for (const float v : values) {
    if (!std::isfinite(v)) {
      ++nodata;
      continue;
    }
    lo = std::min(lo, double(v)), hi = std::max(hi, double(v));
    if (v == 0.0f) ++zero;
    if (v < -2.0f) ++below;
    if (v > 0.0f) ++land;
  }
  // Nodata reached from the edge through nodata: the sea's, where it is the sea.
  std::vector<std::uint8_t> seen(values.size(), 0);
  std::deque<std::size_t> q;
  auto push = [&](int c, int r) {
    const std::size_t i = std::size_t(r) * std::size_t(width) + std::size_t(c);
    if (!seen[i] && !std::isfinite(values[i])) seen[i] = 1, q.push_back(i);
  };
  for (int c = 0; c < width; ++c)
    push(c, 0), push(c, h - 1);
  for (int r = 0; r < h; ++r)
    push(0, r), push(width - 1, r);
  std::size_t border = 0;
  while (!q.empty()) {
    const std::size_t i = q.front();
    q.pop_front();
    ++border;
    const int c = int(i % std::size_t(width)), r = int(i / std::size_t(width));
    if (c > 0) push(c - 1, r);
    if (c + 1 < width) push(c + 1, r);
    if (r > 0) push(c, r - 1);
    if (r + 1 < h) push(c, r + 1);
  }
  const double n = double(values.size());
  d.nodataShare = double(nodata) / n;
  d.borderNodata = nodata ? double(border) / double(nodata) : 0.0;
  d.zeroShare = double(zero) / n;
  d.belowShare = double(below) / n;
  d.landShare = double(land) / n;
  d.minM = lo <= hi ? lo : 0.0, d.maxM = lo <= hi ? hi : 0.0;
  // Sea at 0 first: SRTM's sea is a flat 0, and its land below sea level (the
  // Jordan valley, the Caspian's shores) is no sea floor.
  if (d.zeroShare >= 0.01)
    d.sea = SeaConvention::AtZero;
  else if (d.belowShare >= 0.02 && d.minM < -10)
    d.sea = SeaConvention::TopoBathymetric;
  else if (d.nodataShare >= 0.01 && d.borderNodata >= 0.5)
    d.sea = SeaConvention::AsNodata;
  return d;
}

std::string guessLandcoverCodes(const std::vector<float>& values, std::string& why) {
  std::set<int> codes;
  for (const float v : values)
    if (std::isfinite(v)) {
      if (v != std::round(v) || std::abs(v) > 1e6f) {
        why = "it holds non-integer values (" + num(v) + "): not a map of class codes";
        return "";
      }
      codes.insert(int(v));
    }
  if (codes.empty()) {
    why = "it holds no value";
    return "";
  }
  static const std::set<int> corine = {111, 112, 121, 122, 123, 124, 131, 132, 133, 141, 142, 211,
                                       212, 213, 221, 222, 223, 231, 241, 242, 243, 244, 311, 312,
                                       313, 321, 322, 323, 324, 331, 332, 333, 334, 335, 411, 412,
                                       421, 422, 423, 511, 512, 521, 522, 523, 999, 990, 995};
  static const std::set<int> worldcover = {0, 10, 20, 30, 40, 50, 60, 70, 80, 90, 95, 100};
  auto within = [&](const std::set<int>& s, std::initializer_list<int> extra = {}) {
    for (const int c : codes)
      if (!s.count(c) && std::find(extra.begin(), extra.end(), c) == extra.end()) return false;
    return true;
  };
  const std::string list =
      fmt("%zu codes from %d to %d", codes.size(), *codes.begin(), *codes.rbegin());
  if (within(corine, {0, 128, 255})) {
    why = list + ": CORINE's three-digit codes";
    return "corine";
  }
  if (*codes.rbegin() <= 255 && *codes.begin() >= 0) {
    bool index = true;
    for (const int c : codes)
      index = index && ((c >= 1 && c <= 44) || c == 48 || c == 49 || c == 50 || c == 128 ||
                        c == 255 || c == 0);
    // WorldCover's codes are multiples of ten (and 95): an index map has the rest.
    if (index && !within(worldcover)) {
      why = list + ": the EEA CORINE raster's index 1..44 (128 outside)";
      return "corine-index";
    }
  }
  if (within(worldcover, {255})) {
    why = list + ": ESA WorldCover's classes";
    return "worldcover";
  }
  why = list + ", which no built-in table (CORINE, its index, WorldCover) holds";
  return "";
}

InitPlan planInit(const InitRequest& rq) {
  geo::initGdal();
  InitPlan plan;
  if (rq.dems.empty()) throw InputError("init: --dem is required (a DEM file, or its tiles)");
  std::vector<std::string> demPaths;
  for (const auto& p : rq.dems)
    demPaths.push_back(p.string());
  geo::SourceOptions demOpt;
  demOpt.what = "--dem";
  const geo::RasterSource dem = geo::RasterSource::mosaic(demPaths, demOpt);
  plan.dem.box = dem.boundsLonLat();
  plan.extent = plan.dem.box;
  double cell = finerSpacing(dem);

  std::optional<geo::RasterSource> image;
  if (rq.image) {
    geo::SourceOptions o;
    o.what = "--image";
    image = geo::RasterSource::open(rq.image->string(), o);
    plan.image = lookAtImage(*image, *rq.image);
    const geo::LonLatBox both = plan.extent.intersect(plan.image->box);
    if (!both.valid())
      throw InputError("init: the DEM and the image do not overlap: the DEM covers " +
                       boxText(plan.dem.box) + ", the image " + boxText(plan.image->box) +
                       " (wrong file, or a CRS the file states wrongly?)");
    plan.extent = both;
    cell = std::min(cell, finerSpacing(*image));
  }
  if (rq.landcover) {
    geo::SourceOptions o;
    o.what = "--landcover";
    const geo::RasterSource lc = geo::RasterSource::open(rq.landcover->string(), o);
    LandcoverLook l;
    l.crs = lc.crsName();
    l.pixelM = lc.pixelSizeMeters();
    l.box = lc.boundsLonLat();
    auto [values, w] = lc.look(1, kLookSide);
    (void)w;
    l.codes = guessLandcoverCodes(values, l.codesWhy);
    if (l.codes.empty())
      throw InputError("--landcover " + rq.landcover->string() + ": " + l.codesWhy +
                       "; give the codes in the scene's [landcover.codes] table (docs/scene.md)");
    const geo::LonLatBox both = plan.extent.intersect(l.box);
    if (!both.valid())
      throw InputError("init: the land-cover map does not overlap the " +
                       std::string(image ? "DEM and the image" : "DEM") + ": they cover " +
                       boxText(plan.extent) + ", the map " + boxText(l.box));
    plan.extent = both;
    plan.landcover = std::move(l);
  }
  std::size_t osmAreas = 0;
  if (rq.osm) {
    const geo::OsmExtract x = geo::readOsmExtract(rq.osm->string(), "--osm");
    osmAreas = x.areas.size();
    const geo::LonLatBox both = plan.extent.intersect(x.bounds);
    if (!both.valid())
      throw InputError("init: the OpenStreetMap extract does not overlap the other inputs: they "
                       "cover " +
                       boxText(plan.extent) + ", the extract " + boxText(x.bounds));
    plan.extent = both;
    // OSM is WGS 84: a raster CRS with no datum gets no shift to it.
    auto datum = [&](const geo::RasterSource& r, const char* what) {
      if (r.crsLacksDatum())
        plan.warnings.push_back(std::string(what) + "'s CRS (" + r.crsName() +
                                ") names no datum: the OpenStreetMap extract will lie apart from "
                                "it by that datum's shift (typically 50-300 m); give its real CRS "
                                "as assign_crs in the scene");
    };
    datum(dem, "the DEM");
    if (image) datum(*image, "the image");
  }
  plan.cellM = roundCell(cell);
  {
    // The DEM's values over the scene's extent only: its other ground (a
    // tile's far side) says nothing about this place's sea.
    const auto gt = dem.geoTransform();
    double c0 = 1e300, c1 = -1e300, r0 = 1e300, r1 = -1e300;
    for (const double lon : {plan.extent.west, plan.extent.east})
      for (const double lat : {plan.extent.south, plan.extent.north}) {
        const auto xy = dem.fromLonLat(lon, lat);
        const double col = (xy[0] - gt[0]) / gt[1], row = (xy[1] - gt[3]) / gt[5];
        c0 = std::min(c0, col), c1 = std::max(c1, col), r0 = std::min(r0, row),
        r1 = std::max(r1, row);
      }
    const int x0 = std::clamp(int(std::floor(c0)), 0, dem.width() - 1);
    const int y0 = std::clamp(int(std::floor(r0)), 0, dem.height() - 1);
    const int x1 = std::clamp(int(std::ceil(c1)), x0 + 1, dem.width());
    const int y1 = std::clamp(int(std::ceil(r1)), y0 + 1, dem.height());
    const double scale = std::min(1.0, double(kLookSide) / std::max(x1 - x0, y1 - y0));
    const geo::RasterSource window = dem.decimatedWindow(
        x0, y0, x1 - x0, y1 - y0, std::max(1, int(std::lround((x1 - x0) * scale))),
        std::max(1, int(std::lround((y1 - y0) * scale))), {1}, true);
    auto [values, w] = window.look(1, kLookSide);
    const geo::LonLatBox box = plan.dem.box;
    plan.dem = lookAtDem(values, w);
    plan.dem.box = box;
    plan.dem.crs = dem.crsName();
    plan.dem.width = dem.width(), plan.dem.height = dem.height();
    plan.dem.pixelM = dem.pixelSizeMeters();
    if (plan.dem.nodataShare >= 1.0)
      throw InputError("--dem " + demPaths[0] + ": every value over the scene's extent " +
                       boxText(plan.extent) + " is nodata");
  }

  // The frame: ENU's tangent plane drifts from the ground with distance (a
  // 0.1 % scale error 90 km out); beyond ~150 km across, UTM holds better.
  const geo::LonLat c = plan.extent.centre();
  const geo::LocalFrame enu = geo::LocalFrame::enu(c.lat, c.lon);
  const geo::LocalXY sw = enu.toLocal(plan.extent.south, plan.extent.west);
  const geo::LocalXY ne = enu.toLocal(plan.extent.north, plan.extent.east);
  const double acrossKm = std::hypot(ne.x - sw.x, ne.y - sw.y) / 1000.0;
  const bool utm = acrossKm > 150.0;

  // The scene, key by key, each with why.
  std::string t;
  auto line = [&](const std::string& key, const std::string& why) {
    // The reason beside a short key, above a long one.
    if (why.empty())
      t += key + "\n";
    else if (key.size() + why.size() > 70)
      t += "# " + why + "\n" + key + "\n";
    else
      t += key + std::string(key.size() < 28 ? 28 - key.size() : 1, ' ') + "# " + why + "\n";
  };
  auto say = [&](const std::string& s) { plan.said.push_back(s); };
  std::string title = rq.name.empty() ? std::string("A new place") : rq.name;
  for (char& ch : title)
    if (std::uint8_t(ch) < 0x20 || ch == 0x7f) ch = ' '; // one comment line
  t += "# " + title +
       ": written by `macchia init` from its inputs alone.\n"
       "# Only what the inputs decide is here; every other key is the \"mediterranean\"\n"
       "# preset's: `macchia scene scene.toml` lists them all and where each comes from.\n";
  t += "\n[scene]\n";
  if (!rq.name.empty()) line("name = " + quoted(rq.name), "");
  line("seed = 1", "every random choice follows from it");

  t += "\n[dem]\n";
  const std::string demWhat = plan.dem.crs + ", " + std::to_string(plan.dem.width) + " x " +
                              std::to_string(plan.dem.height) + ", " + pixelText(plan.dem.pixelM);
  if (rq.dems.size() == 1) {
    line("path = " + scenePath(rq.dems[0], rq.dir), demWhat);
  } else {
    std::string paths = "paths = [";
    for (std::size_t i = 0; i < rq.dems.size(); ++i)
      paths += (i ? ", " : "") + scenePath(rq.dems[i], rq.dir);
    line(paths + "]", demWhat);
  }
  const DemLook& d = plan.dem;
  switch (d.sea) {
  case SeaConvention::AtZero:
    say(fmt("The DEM stores the sea at 0 m (%.0f %% of it): the coast is where the ground "
            "rises above [sea] sea_level_m.",
            100 * d.zeroShare));
    if (d.nodataShare > 0)
      say(fmt("Its %.2f %% nodata are voids: each is filled from its rim, or made sea where its "
              "rim is the shore (nodata_is = \"auto\").",
              100 * d.nodataShare));
    break;
  case SeaConvention::AsNodata:
    if (d.borderNodata >= 0.999) {
      line("nodata_is = \"sea\"", fmt("the sea is stored as nodata (%.0f %% of the DEM, all "
                                      "of it reaching the edge)",
                                      100 * d.nodataShare));
      say(fmt("The DEM stores the sea as nodata (%.0f %% of it, every hole reaching its edge): "
              "nodata_is = \"sea\".",
              100 * d.nodataShare));
    } else {
      say(fmt("The DEM stores the sea as nodata (%.0f %% of it) and has voids inland: each hole "
              "is decided by its rim (nodata_is = \"auto\"); report.json dem.holes says how.",
              100 * d.nodataShare));
    }
    break;
  case SeaConvention::TopoBathymetric:
    say(fmt("The DEM is topo-bathymetric (the sea floor down to %.0f m, %.0f %% below -2 m): the "
            "sea is everything under [sea] sea_level_m.",
            d.minM, 100 * d.belowShare));
    break;
  case SeaConvention::None:
    say(d.landShare > 0.99 ? "The DEM shows no sea (all of it above 0 m): an inland place, or a "
                             "crop inside the coast."
                           : "The DEM's sea convention is unclear (little at 0 m, little nodata): "
                             "look at coast.png first.");
    break;
  }
  say(fmt("The DEM: %s, heights %.0f..%.0f m.", demWhat.c_str(), d.minM, d.maxM));

  if (plan.image) {
    const ImageLook& im = *plan.image;
    t += "\n[image]\n";
    line("path = " + scenePath(*rq.image, rq.dir),
         im.crs + ", " + std::to_string(im.width) + " x " + std::to_string(im.height) + ", " +
             pixelText(im.pixelM) + ", " + std::to_string(im.bands) + " bands of " + im.dataType);
    if (im.rgb != std::array<int, 3>{1, 2, 3})
      line(fmt("bands = [%d, %d, %d]", im.rgb[0], im.rgb[1], im.rgb[2]),
           "the bands the file names red, green and blue");
    if (im.valueRange)
      line("value_range = [" + num((*im.valueRange)[0]) + ", " + num((*im.valueRange)[1]) + "]",
           im.dataType + ": its 0.1 and 99.9 percentiles become 0 and 255");
    if (!im.extraBands.empty()) {
      std::string e = "extra_bands = { ";
      for (std::size_t i = 0; i < im.extraBands.size(); ++i)
        e += (i ? ", " : "") + im.extraBands[i].first + " = " +
             std::to_string(im.extraBands[i].second);
      line(e + " }", "bands the file names, for the trained forest");
    }
    if (im.acquired) {
      line("acquired = " + quoted(*im.acquired), im.acquiredWhy + ": its sun lights the scene");
      say("The image was taken at " + *im.acquired + " (" + im.acquiredWhy + ").");
    } else {
      say("The image's acquisition time is not known (" + im.acquiredWhy +
          "): [image] acquired stays unset, so the light is the preset's and the colour map is "
          "not de-lit; set it when you know it (docs/scene.md \"The sun\").");
    }
    if (im.bands > 3 && im.extraBands.empty())
      say(fmt("The image has %d bands and names none of them: red, green, blue are taken as "
              "bands 1, 2, 3; name others in [image] extra_bands (nir = 4, ...) for the forest.",
              im.bands));
  }
  if (plan.landcover) {
    const LandcoverLook& l = *plan.landcover;
    t += "\n[landcover]\n";
    line("path = " + scenePath(*rq.landcover, rq.dir), l.crs + ", " + pixelText(l.pixelM));
    line("codes = " + quoted(l.codes), l.codesWhy);
  }

  if (rq.osm) {
    t += "\n[osm]\n";
    line("path = " + scenePath(*rq.osm, rq.dir),
         fmt("%zu tagged areas; the frame is its overlap with the rasters", osmAreas));
  }

  // The classification.
  const bool trainFromMap =
      plan.image && plan.landcover &&
      std::min(plan.image->pixelM[0], plan.image->pixelM[1]) <=
          0.5 * std::min(plan.landcover->pixelM[0], plan.landcover->pixelM[1]);
  if (plan.landcover) {
    t += "\n[classify]\n";
    if (trainFromMap) {
      line("method = \"trained\"", "the image is finer than the map:");
      line("training_from = \"landcover\"", "the forest learns the map's classes on it");
      say("The classes come from a random forest trained on the land-cover map's interior "
          "pixels and applied to the image: the map's classes at the image's resolution. "
          "report.json classify.accuracy says how well they agree.");
    } else {
      line("method = \"landcover\"", "the map's classes drive the cover");
      say("The land-cover map's classes drive the cover" +
          std::string(plan.image ? " (the image is not finer than the map; it still colours "
                                   "the terrain and finds the coast)."
                                 : "."));
    }
  } else if (rq.osm && !plan.image) {
    say("The classes come from the extract's land use (method \"osm\"), over the terrain's "
        "zonation by slope, aspect and height where no area is tagged.");
  } else if (plan.image) {
    say("The classes come from the preset's HSV colour rules.");
    plan.warnings.push_back(
        "the preset's HSV colour rules were tuned on one Landsat image of Haifa (42 % of points "
        "right on another coast): look at classes.png, and give a land-cover map (--landcover) "
        "or training labels ([classify] training) for a class map you can trust");
  } else {
    say("No image and no land-cover map: the cover follows height and slope only (no town).");
  }
  if (plan.image && plan.image->wavelengthsNm) {
    t += "\n[classify.haze]\n";
    const auto& w = *plan.image->wavelengthsNm;
    line("wavelengths_nm = [" + num(w[0]) + ", " + num(w[1]) + ", " + num(w[2]) + "]",
         plan.image->sensor);
    say("The image's sensor looks like " + plan.image->sensor +
        ": the haze correction takes its band centres.");
  } else if (plan.image) {
    say("The image's sensor is not known: the haze correction assumes Landsat 8's band centres "
        "(set [classify.haze] wavelengths_nm if you know them).");
  }

  t += "\n[frame]\n";
  if (utm) line("projection = \"utm\"", fmt("%.0f km across: UTM keeps its scale", acrossKm));
  const double demCell = roundCell(finerSpacing(dem));
  line("cell_m = " + num(plan.cellM),
       plan.image && plan.cellM < demCell
           ? fmt("the image's spacing (the DEM's is %.3g m)", demCell)
           : std::string("the DEM's own spacing"));
  say(fmt("The frame: %s, %.1f km across, %s, cells of %s m.", boxText(plan.extent).c_str(),
          acrossKm, utm ? "UTM" : "east-north-up at its centre", num(plan.cellM).c_str()));
  plan.sceneText = std::move(t);
  return plan;
}

} // namespace macchia
