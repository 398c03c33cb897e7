#include "texturing/albedo.hpp"

#include "geo/colour_space.hpp"
#include "geo/horizon.hpp"
#include "texturing/light_model.hpp"

#include <array>
#include <cmath>
#include <stdexcept>
#include <tbb/parallel_for.h>

namespace macchia::texturing {

namespace {
// Pearson's r over the pairs; 0 when either side is constant.
double correlation(const std::vector<double>& a, const std::vector<double>& b) {
  const double n = double(a.size());
  double sa = 0, sb = 0, saa = 0, sbb = 0, sab = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    sa += a[i], sb += b[i], saa += a[i] * a[i], sbb += b[i] * b[i], sab += a[i] * b[i];
  }
  const double va = saa - sa * sa / n, vb = sbb - sb * sb / n;
  return va > 0 && vb > 0 ? (sab - sa * sb / n) / std::sqrt(va * vb) : 0.0;
}
double luma(const Rgb& c) {
  return 0.2126 * c[0] + 0.7152 * c[1] + 0.0722 * c[2];
}
} // namespace

DeLitAlbedo deLight(const geo::Grid<geo::Rgb8>& image, const geo::Grid<std::uint8_t>& imageValid,
                    const geo::Grid<float>& z, const geo::Grid<std::uint8_t>& sky,
                    const geo::Grid<std::uint8_t>& land, double sunAzimuthDeg,
                    double sunElevationDeg, const geo::Grid<std::uint8_t>* classes) {
  const double az = sunAzimuthDeg * M_PI / 180, e = sunElevationDeg * M_PI / 180;
  const std::array<double, 3> sun{std::sin(az) * std::cos(e), std::cos(az) * std::cos(e),
                                  std::sin(e)};
  const geo::Grid<std::uint8_t> seen = geo::sunVisibility(z, sunAzimuthDeg, sunElevationDeg);
  const SunAndSky light = lightAt(sunElevationDeg);
  const double exposure = exposureAt(sunElevationDeg);
  const geo::GridSpec& g = z.spec();
  if (image.width() != g.width || image.height() != g.height || land.width() != g.width ||
      land.height() != g.height || imageValid.width() != g.width ||
      imageValid.height() != g.height || sky.width() != g.width || sky.height() != g.height)
    throw std::invalid_argument(
        "deLight: the image, its mask, the sky view and the land are not on the DEM grid");
  DeLitAlbedo out;
  out.albedo = geo::Grid<geo::Rgb8>(g, geo::Rgb8{0, 0, 0});
  out.valid = geo::Grid<std::uint8_t>(g, 0);
  geo::Grid<float> direct(g, 0.0f);
  const int W = g.width, H = g.height;
  tbb::parallel_for(0, H, [&](int r) {
    for (int c = 0; c < W; ++c) {
      if (!imageValid(c, r)) continue;
      // The normal from central differences (one-sided at the edges); rows run south.
      const int cl = std::max(0, c - 1), cr = std::min(W - 1, c + 1);
      const int rn = std::max(0, r - 1), rs = std::min(H - 1, r + 1);
      const double dzdx = (z(cr, r) - z(cl, r)) / ((cr - cl) * g.cellM);
      const double dzdy = (z(c, rn) - z(c, rs)) / ((rs - rn) * g.cellM);
      const double len = std::sqrt(dzdx * dzdx + dzdy * dzdy + 1.0);
      const std::array<double, 3> n{-dzdx / len, -dzdy / len, 1.0 / len};
      const double vis = seen(c, r) / 255.0;
      const Rgb s = shading(light, n, sun, vis, sky(c, r) / 255.0);
      direct(c, r) = float(std::max(0.0, n[0] * sun[0] + n[1] * sun[1] + n[2] * sun[2]) * vis);
      const geo::Rgb8 px = image(c, r);
      const std::uint8_t v[3] = {px.r, px.g, px.b};
      std::uint8_t a[3];
      for (int k = 0; k < 3; ++k) {
        // The radiance the renderer would have to show for this display value.
        const double radiance = inverseToneMap(geo::srgb8ToLinear(v[k]), exposure);
        a[k] = geo::linearToSrgb8(std::min(1.0, radiance / std::max(s[std::size_t(k)], 1e-3)));
      }
      out.albedo(c, r) = {a[0], a[1], a[2]};
      out.valid(c, r) = 1;
    }
  });
  std::vector<double> hill, before, after;
  std::vector<std::uint8_t> cls;
  for (int r = 0; r < H; ++r)
    for (int c = 0; c < W; ++c) {
      if (!out.valid(c, r) || !land(c, r)) continue;
      if (classes) cls.push_back((*classes)(c, r));
      const geo::Rgb8 i = image(c, r), a = out.albedo(c, r);
      hill.push_back(direct(c, r));
      before.push_back(
          luma({geo::srgb8ToLinear(i.r), geo::srgb8ToLinear(i.g), geo::srgb8ToLinear(i.b)}));
      after.push_back(
          luma({geo::srgb8ToLinear(a.r), geo::srgb8ToLinear(a.g), geo::srgb8ToLinear(a.b)}));
    }
  out.imageHillshadeR = correlation(before, hill);
  out.albedoHillshadeR = correlation(after, hill);
  if (classes) {
    std::array<double, 256> n{}, sa{}, sh{};
    for (std::size_t i = 0; i < cls.size(); ++i)
      n[cls[i]] += 1, sa[cls[i]] += after[i], sh[cls[i]] += hill[i];
    for (std::size_t i = 0; i < cls.size(); ++i)
      after[i] -= sa[cls[i]] / n[cls[i]], hill[i] -= sh[cls[i]] / n[cls[i]];
    out.albedoHillshadeRWithinClass = correlation(after, hill);
  }
  return out;
}

} // namespace macchia::texturing
