// The sample seen from straight above against its own co-registered image:
// the render's colour per 30 m cell next to the image's (CIE76 ΔE, lightness
// correlation), and the light of the morning and the afternoon on slopes.
#include "bundle/camera.hpp"
#include "geo/geotiff.hpp"
#include "geo/horizon.hpp"
#include "io/image_file.hpp"
#include "render/renderer.hpp"
#include "support/test_support.hpp"

#include <array>
#include <cmath>
#include <fstream>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>
#include <tuple>

using namespace macchia;
namespace fs = std::filesystem;

namespace {
const bundle::SceneBundle& sample() {
  static const bundle::SceneBundle b = bundle::openBundle(test::sampleBundle());
  return b;
}

// The camera: over the frame origin, 12 km up, looking down, 30° fov.
bundle::CameraPose nadir() {
  bundle::CameraPose p;
  p.position = {0.0, 0.0, 12000.0};
  p.headingDeg = 0;
  p.pitchDeg = -90;
  p.fovDeg = 30;
  return p;
}

constexpr int kSize = 1024;

// Per land cell of the DEM grid (shore distance > 0) the mean render colour
// over the cell's footprint, in sRGB 0..1; cells the frame does not show are
// left out (NaN).
std::vector<cv::Vec3f> cellColours(const std::vector<std::uint8_t>& rgb) {
  const auto& s = sample();
  const auto& g = s.grid;
  const glm::dmat4 vp =
      bundle::projectionMatrix(nadir(), 1.0, 0.5) * bundle::viewMatrix(s, nadir());
  auto pixel = [&](double x, double y, double z) {
    const glm::dvec4 c = vp * glm::dvec4(x, y, z, 1.0);
    return glm::dvec2((c.x / c.w * 0.5 + 0.5) * kSize, (0.5 - c.y / c.w * 0.5) * kSize);
  };
  std::vector<cv::Vec3f> out(std::size_t(g.width) * g.height, cv::Vec3f(NAN, NAN, NAN));
  for (int r = 0; r < g.height; ++r)
    for (int c = 0; c < g.width; ++c) {
      if (!(s.shoreDistanceM(c, r) > 0)) continue;
      const double x = g.xMinM + (c + 0.5) * g.cellM, y = g.yMaxM - (r + 0.5) * g.cellM;
      const double z = s.elevationM(c, r);
      const glm::dvec2 a = pixel(x - 0.5 * g.cellM, y + 0.5 * g.cellM, z),
                       b = pixel(x + 0.5 * g.cellM, y - 0.5 * g.cellM, z);
      const int x0 = int(std::ceil(std::min(a.x, b.x))), x1 = int(std::floor(std::max(a.x, b.x)));
      const int y0 = int(std::ceil(std::min(a.y, b.y))), y1 = int(std::floor(std::max(a.y, b.y)));
      if (x0 < 0 || y0 < 0 || x1 >= kSize || y1 >= kSize || x1 < x0 || y1 < y0) continue;
      cv::Vec3f sum(0, 0, 0);
      for (int py = y0; py <= y1; ++py)
        for (int px = x0; px <= x1; ++px) {
          const std::uint8_t* p = &rgb[(std::size_t(py) * kSize + px) * 3];
          sum += cv::Vec3f(p[0], p[1], p[2]) / 255.0f;
        }
      out[std::size_t(r) * g.width + c] = sum / float((x1 - x0 + 1) * (y1 - y0 + 1));
    }
  return out;
}

cv::Mat lab(const std::vector<cv::Vec3f>& rgb) {
  cv::Mat m(int(rgb.size()), 1, CV_32FC3, const_cast<cv::Vec3f*>(rgb.data())), out;
  cv::cvtColor(m, out, cv::COLOR_RGB2Lab); // sRGB in, L* 0..100
  return out;
}

struct Agreement {
  double meanDeltaE = 0, lightnessR = 0;
  std::size_t cells = 0;
};

Agreement against(const std::vector<cv::Vec3f>& render, const std::vector<cv::Vec3f>& image) {
  std::vector<cv::Vec3f> a, b;
  for (std::size_t i = 0; i < render.size(); ++i)
    if (!std::isnan(render[i][0]) && !std::isnan(image[i][0])) {
      a.push_back(render[i]);
      b.push_back(image[i]);
    }
  const cv::Mat la = lab(a), lb = lab(b);
  Agreement g;
  g.cells = a.size();
  double sa = 0, sb = 0, saa = 0, sbb = 0, sab = 0;
  for (int i = 0; i < la.rows; ++i) {
    const cv::Vec3f p = la.at<cv::Vec3f>(i), q = lb.at<cv::Vec3f>(i);
    g.meanDeltaE += cv::norm(p - q);
    sa += p[0], sb += q[0], saa += p[0] * p[0], sbb += q[0] * q[0], sab += p[0] * q[0];
  }
  const double n = double(la.rows);
  g.meanDeltaE /= n;

  g.lightnessR = (sab - sa * sb / n) / std::sqrt((saa - sa * sa / n) * (sbb - sb * sb / n));
  return g;
}

// The image on the frame's grid, from image_local.tif: its alpha says where the
// product has data (image_local.png paints the rest magenta, not black).
std::vector<cv::Vec3f> imageColours() {
  const auto& s = sample();
  const auto& g = s.grid;
  const std::string path = (test::sampleBundle() / "image_local.tif").string();
  std::array<geo::Grid<float>, 4> band;
  for (int b = 0; b < 4; ++b)
    band[b] = geo::readLocalGeoTiff(path, s.frame, b + 1);
  EXPECT_EQ(band[0].width(), g.width);
  EXPECT_EQ(band[0].height(), g.height);
  std::vector<cv::Vec3f> out(std::size_t(g.width) * g.height, cv::Vec3f(NAN, NAN, NAN));
  for (int r = 0; r < g.height; ++r)
    for (int c = 0; c < g.width; ++c)
      if (band[3](c, r) > 0)
        out[std::size_t(r) * g.width + c] =
            cv::Vec3f(band[0](c, r), band[1](c, r), band[2](c, r)) / 255.0f;
  return out;
}
} // namespace

TEST(NadirColour, theSampleFromAboveHasItsImagesColours) {
  // The image's sun; no air between, as the surface-reflectance image shows it.
  render::Lighting light = render::sceneLighting(sample());
  light.aerialPerspective = false;
  const auto img = render::renderOffscreen(sample(), nadir(), kSize, kSize, light);
  const Agreement g = against(cellColours(img.rgb), imageColours());
  std::printf("nadir vs image: mean dE76 %.2f, lightness r %.3f over %zu land cells\n",
              g.meanDeltaE, g.lightnessR, g.cells);
  EXPECT_GT(g.cells, 20000u);
  // Issue 19 asks for 6 and 0.9; before the de-lit albedo this was 10.9 and
  // 0.85. A check written apart (issue 39) gave 6.68 where this gave 3.80: its
  // camera was true nadir, the renderer's was clamped to -89.9°, 21 m north at
  // 12 km. With pitch -90 exact both give 3.78 (docs/benchmarks.md).
  EXPECT_LE(g.meanDeltaE, 6.0);
  EXPECT_GE(g.lightnessR, 0.95);
  // The same in the northern and southern thirds alone (the port and city; the
  // wadis and the beach): the whole-sample figure is not one part's average.
  const auto cells = cellColours(img.rgb);
  const auto image = imageColours();
  const int H = sample().grid.height, W = sample().grid.width;
  for (const auto& [name, r0, r1] :
       {std::tuple{"north", 0, H / 3}, std::tuple{"south", 2 * H / 3, H}}) {
    std::vector<cv::Vec3f> part(cells.size(), cv::Vec3f(NAN, NAN, NAN));
    for (int r = r0; r < r1; ++r)
      for (int c = 0; c < W; ++c)
        part[std::size_t(r) * W + c] = cells[std::size_t(r) * W + c];
    const Agreement b = against(part, image);
    std::printf("  %s third: mean dE76 %.2f, lightness r %.3f over %zu cells\n", name, b.meanDeltaE,
                b.lightnessR, b.cells);
    EXPECT_GT(b.cells, 3000u) << name;
    EXPECT_LE(b.meanDeltaE, 6.0) << name;
    // The city's buildings are drawn since issue 20: from above their walls and
    // roofs, not only the image's colours, make the north (0.969 -> 0.949).
    EXPECT_GE(b.lightnessR, 0.93) << name;
  }
}

// The same view as a user asks for it (macchia render over the frame origin,
// --pitch -90): the same pixels, so the same figure.
TEST(NadirColour, theRenderCommandGivesTheSameNadirView) {
  const auto& s = sample();
  const fs::path dir = test::freshDir("nadir_cli");
  const std::string png = (dir / "nadir.png").string();
  const auto o = s.frame.toLonLat(0.0, 0.0);
  auto deg = [](double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%.9f", v);
    return std::string(b);
  };
  const auto r =
      test::runMacchia({"render", test::sampleBundle().string(), "--lat", deg(o.lat), "--lon",
                        deg(o.lon), "--alt", "12000", "--pitch", "-90", "--heading", "0", "--fov",
                        "30", "--size", "1024x1024", "--no-air", "-o", png});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const io::Image8 cli = io::readImage8(png);
  ASSERT_EQ(cli.width, kSize);
  ASSERT_EQ(cli.channels, 3);
  render::Lighting light = render::sceneLighting(s);
  light.aerialPerspective = false;
  const auto api = render::renderOffscreen(s, nadir(), kSize, kSize, light);
  const Agreement a = against(cellColours(api.rgb), imageColours()),
                  b = against(cellColours(cli.pixels), imageColours());
  std::printf("nadir dE76: renderer %.2f, macchia render %.2f\n", a.meanDeltaE, b.meanDeltaE);
  EXPECT_NEAR(a.meanDeltaE, b.meanDeltaE, 0.5);
  EXPECT_LE(b.meanDeltaE, 6.0);
}

TEST(NadirColour, theDeLitAlbedoHoldsLittleOfTheAcquisitionShading) {
  const auto report = nlohmann::json::parse(std::ifstream(test::sampleBundle() / "report.json"));
  const auto& a = report.at("splat").at("albedo");
  EXPECT_GT(a.at("image_hillshade_r").get<double>(), 0.25); // the image holds its sun
  EXPECT_LT(a.at("albedo_hillshade_r").get<double>(), 0.23);
  EXPECT_LT(a.at("albedo_hillshade_r").get<double>(),
            a.at("image_hillshade_r").get<double>() - 0.05);
  // Within each land cover class the lighting is gone; what is left overall is
  // where the covers grow (towns and fields on the flat, sunlit ground).
  EXPECT_LT(std::abs(a.at("albedo_hillshade_r_within_class").get<double>()), 0.05);
}

// Slopes facing the sun are brighter: east-facing ones in the morning, west-facing
// ones in the afternoon (the sample's aspect raster, over land cells seen).
TEST(NadirColour, morningLightsEastFacingSlopesAndAfternoonWestFacingOnes) {
  const auto& s = sample();
  const geo::Grid<float> aspect =
      geo::readLocalGeoTiff((test::sampleBundle() / "aspect.tif").string(), s.frame);
  const geo::Grid<float> slope =
      geo::readLocalGeoTiff((test::sampleBundle() / "slope.tif").string(), s.frame);
  auto meanLuma = [&](const geo::UtcTime& t, double fromDeg, double toDeg) {
    const auto img = render::renderOffscreen(s, nadir(), kSize, kSize, render::lightingAt(s, t));
    const auto cells = cellColours(img.rgb);
    double sum = 0;
    std::size_t n = 0;
    for (int r = 0; r < s.grid.height; ++r)
      for (int c = 0; c < s.grid.width; ++c) {
        const cv::Vec3f v = cells[std::size_t(r) * s.grid.width + c];
        const double a = aspect(c, r);
        if (std::isnan(v[0]) || !(slope(c, r) > 12) || !(a >= fromDeg && a < toDeg)) continue;
        sum += 0.2126 * v[0] + 0.7152 * v[1] + 0.0722 * v[2];
        ++n;
      }
    EXPECT_GT(n, 300u);
    return sum / double(n);
  };
  const geo::UtcTime morning = geo::parseIsoTime("2020-06-05T07:30+03:00", "t"),
                     afternoon = geo::parseIsoTime("2020-06-05T17:30+03:00", "t");
  const double eastAm = meanLuma(morning, 45, 135), westAm = meanLuma(morning, 225, 315);
  const double eastPm = meanLuma(afternoon, 45, 135), westPm = meanLuma(afternoon, 225, 315);
  std::printf("morning east %.3f west %.3f | afternoon east %.3f west %.3f\n", eastAm, westAm,
              eastPm, westPm);
  EXPECT_GT(eastAm, westAm * 1.1);
  EXPECT_GT(westPm, eastPm * 1.1);
}

// At a low sun, slopes that face it but lie in the terrain's cast shadow are
// drawn darker than slopes that face it in the open.
TEST(NadirColour, aLowSunCastsTheRidgesShadowsIntoTheValleys) {
  const auto& s = sample();
  const geo::UtcTime evening = geo::parseIsoTime("2020-06-05T18:50+03:00", "t");
  const render::Lighting light = render::lightingAt(s, evening);
  ASSERT_LT(light.sunElevationDeg, 12);
  ASSERT_GT(light.sunElevationDeg, 2);
  const geo::Grid<std::uint8_t> seen =
      geo::sunVisibility(s.elevationM, light.sunAzimuthDeg, light.sunElevationDeg);
  const auto cells = cellColours(render::renderOffscreen(s, nadir(), kSize, kSize, light).rgb);
  const double a = glm::radians(light.sunAzimuthDeg), e = glm::radians(light.sunElevationDeg);
  const glm::dvec3 sun(std::sin(a) * std::cos(e), std::cos(a) * std::cos(e), std::sin(e));
  const auto& g = s.grid;
  double lit = 0, shaded = 0;
  std::size_t nLit = 0, nShaded = 0;
  for (int r = 1; r + 1 < g.height; ++r)
    for (int c = 1; c + 1 < g.width; ++c) {
      const cv::Vec3f v = cells[std::size_t(r) * g.width + c];
      if (std::isnan(v[0])) continue;
      const double dzdx = (s.elevationM(c + 1, r) - s.elevationM(c - 1, r)) / (2 * g.cellM);
      const double dzdy = (s.elevationM(c, r - 1) - s.elevationM(c, r + 1)) / (2 * g.cellM);
      const glm::dvec3 n = glm::normalize(glm::dvec3(-dzdx, -dzdy, 1.0));
      if (glm::dot(n, sun) < 0.15) continue; // facing the sun only
      const double y = 0.2126 * v[0] + 0.7152 * v[1] + 0.0722 * v[2];
      if (seen(c, r) == 0) shaded += y, ++nShaded;
      if (seen(c, r) == 255) lit += y, ++nLit;
    }
  ASSERT_GT(nShaded, 100u);
  ASSERT_GT(nLit, 1000u);
  std::printf("facing the sun at %.1f°: lit %.3f (%zu cells), in cast shadow %.3f (%zu)\n",
              light.sunElevationDeg, lit / nLit, nLit, shaded / nShaded, nShaded);
  // Without cast shadows both would be alike (both face the sun).
  EXPECT_LT(shaded / nShaded, 0.8 * lit / nLit);
}
