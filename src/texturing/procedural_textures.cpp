// Tileable procedural ground textures. Every pattern is periodic on the tile
// (noise lattices and cell grids wrap), so a texture repeats without seams.
#include "geo/noise.hpp"
#include "texturing/texture.hpp"

#include <algorithm>
#include <cmath>

namespace macchia::texturing {

namespace {

using geo::mix64;

double fade(double t) {
  return t * t * t * (t * (t * 6 - 15) + 10);
}

// Gradient noise on a lattice of `period` cells that wraps.
double periodicNoise(std::uint64_t seed, double x, double y, int period) {
  const double fx = std::floor(x), fy = std::floor(y);
  const int ix = int(fx), iy = int(fy);
  const double dx = x - fx, dy = y - fy;
  auto grad = [&](int i, int j, double ox, double oy) {
    const int wi = ((i % period) + period) % period, wj = ((j % period) + period) % period;
    const double a =
        double(mix64(seed ^ mix64(std::uint64_t(wi) * 73856093u + std::uint64_t(wj))) >> 11) *
        (2.0 * M_PI / 9007199254740992.0);
    return std::cos(a) * ox + std::sin(a) * oy;
  };
  const double u = fade(dx), v = fade(dy);
  const double n00 = grad(ix, iy, dx, dy), n10 = grad(ix + 1, iy, dx - 1, dy);
  const double n01 = grad(ix, iy + 1, dx, dy - 1), n11 = grad(ix + 1, iy + 1, dx - 1, dy - 1);
  const double a = n00 + u * (n10 - n00), b = n01 + u * (n11 - n01);
  return 1.41421356 * (a + v * (b - a));
}

// fBm over a tile: u, v in [0, 1), base frequency `f0` (integer, so octaves wrap).
double tileFbm(std::uint64_t seed, double u, double v, int f0, int octaves, double gain = 0.5) {
  double sum = 0, norm = 0, amp = 1;
  int f = f0;
  for (int o = 0; o < octaves; ++o, f *= 2, amp *= gain) {
    sum += amp * periodicNoise(seed + std::uint64_t(o) * 1013, u * f, v * f, f);
    norm += amp;
  }
  return sum / norm;
}

struct Cell {
  double dist1 = 1e9, dist2 = 1e9; // nearest and second-nearest feature distance (cell units)
  std::uint64_t id = 0;            // hash of the nearest feature
};

// Worley (cellular) noise on an n x n grid of cells that wraps.
Cell worley(std::uint64_t seed, double u, double v, int n) {
  const double x = u * n, y = v * n;
  const int cx = int(std::floor(x)), cy = int(std::floor(y));
  Cell out;
  for (int j = -1; j <= 1; ++j)
    for (int i = -1; i <= 1; ++i) {
      const int gx = cx + i, gy = cy + j;
      const int wx = ((gx % n) + n) % n, wy = ((gy % n) + n) % n;
      const std::uint64_t h =
          mix64(seed ^ mix64(std::uint64_t(wx) * 19349663u + std::uint64_t(wy)));
      const double px = gx + double(h & 0xFFFF) / 65536.0,
                   py = gy + double((h >> 16) & 0xFFFF) / 65536.0;
      const double d = std::hypot(px - x, py - y);
      if (d < out.dist1) {
        out.dist2 = out.dist1;
        out.dist1 = d;
        out.id = h;
      } else if (d < out.dist2) {
        out.dist2 = d;
      }
    }
  return out;
}

struct Rgb {
  double r, g, b;
};
Rgb mixc(Rgb a, Rgb b, double t) {
  t = std::clamp(t, 0.0, 1.0);
  return {a.r + (b.r - a.r) * t, a.g + (b.g - a.g) * t, a.b + (b.b - a.b) * t};
}
Rgb scale(Rgb a, double s) {
  return {a.r * s, a.g * s, a.b * s};
}
double smooth(double e0, double e1, double x) {
  const double t = std::clamp((x - e0) / (e1 - e0), 0.0, 1.0);
  return t * t * (3 - 2 * t);
}
double hash01(std::uint64_t h, int k) {
  return double((mix64(h + std::uint64_t(k)) >> 11)) / 9007199254740992.0;
}

Rgb limestone(std::uint64_t s, double u, double v) {
  const double base = tileFbm(s, u, v, 4, 6);
  Rgb c = mixc({168, 162, 148}, {212, 206, 192}, 0.5 + 0.9 * base);
  // Karst cracks: ridges of warped noise, thin and dark.
  const double warp = 0.08 * tileFbm(s + 7, u, v, 3, 3);
  const double ridge = 1.0 - std::abs(tileFbm(s + 11, u + warp, v - warp, 3, 4));
  c = mixc(c, {96, 90, 80}, smooth(0.93, 0.985, ridge) * 0.85);
  // Weathered pits and lichen.
  const Cell pits = worley(s + 13, u, v, 24);
  c = mixc(c, {140, 134, 122}, smooth(0.25, 0.05, pits.dist1) * 0.5);
  const double lichen = tileFbm(s + 17, u, v, 8, 3);
  c = mixc(c, {176, 168, 112}, smooth(0.35, 0.55, lichen) * 0.55);
  return scale(c, 0.92 + 0.16 * tileFbm(s + 19, u, v, 32, 2));
}

Rgb terraRossa(std::uint64_t s, double u, double v) {
  const double base = tileFbm(s, u, v, 4, 6);
  Rgb c = mixc({122, 58, 36}, {170, 86, 52}, 0.5 + 0.9 * base);
  c = mixc(c, {98, 48, 32}, smooth(0.2, 0.5, tileFbm(s + 3, u, v, 6, 4)) * 0.6); // damp patches
  const Cell stones = worley(s + 5, u, v, 20);
  const double stone = smooth(0.32, 0.22, stones.dist1) * (hash01(stones.id, 1) < 0.45 ? 1.0 : 0.0);
  const Rgb stoneCol = mixc({176, 160, 138}, {214, 204, 186}, hash01(stones.id, 2));
  c = mixc(c, scale(stoneCol, 0.8 + 0.3 * (1 - stones.dist1 / 0.32)), stone);
  return scale(c, 0.9 + 0.2 * tileFbm(s + 9, u, v, 64, 2));
}

// Blades as streaks: noise stretched along one direction, bent by a warp.
double streaks(std::uint64_t s, double u, double v, int along, int across) {
  const double bend = 0.05 * tileFbm(s + 1, u, v, 2, 2);
  return periodicNoise(s, (u + bend) * across, v * along, std::max(across, along)) * 0.5 +
         periodicNoise(s + 3, (u + bend) * across * 2, v * along * 2, std::max(across, along) * 2) *
             0.5;
}

Rgb dryGrass(std::uint64_t s, double u, double v) {
  const double str = streaks(s, u, v, 8, 64);
  Rgb c = mixc({150, 124, 70}, {222, 198, 132}, 0.5 + 0.9 * str);
  const double gaps = tileFbm(s + 21, u, v, 5, 4);
  c = mixc(c, {128, 96, 62}, smooth(0.25, 0.5, gaps) * 0.7); // bare soil between tufts
  return scale(c, 0.9 + 0.2 * tileFbm(s + 23, u, v, 16, 3));
}

Rgb greenGrass(std::uint64_t s, double u, double v) {
  const double str = streaks(s, u, v, 8, 72);
  Rgb c = mixc({58, 80, 34}, {132, 152, 70}, 0.5 + 0.9 * str);
  c = mixc(c, {150, 140, 80},
           smooth(0.3, 0.6, tileFbm(s + 31, u, v, 4, 4)) * 0.5); // drying patches
  return scale(c, 0.88 + 0.24 * tileFbm(s + 33, u, v, 16, 3));
}

Rgb beachSand(std::uint64_t s, double u, double v) {
  const double warp = 0.6 * tileFbm(s + 41, u, v, 2, 3);
  const double ripple = std::sin(2 * M_PI * (v * 12 + warp));
  Rgb c =
      mixc({206, 188, 150}, {236, 222, 190}, 0.55 + 0.25 * ripple + 0.5 * tileFbm(s, u, v, 4, 4));
  const double grain = periodicNoise(s + 43, u * 256, v * 256, 256);
  c = scale(c, 0.94 + 0.1 * grain);
  const Cell shells = worley(s + 45, u, v, 40);
  return mixc(c, {244, 238, 226},
              smooth(0.08, 0.02, shells.dist1) * (hash01(shells.id, 3) < 0.3 ? 1 : 0));
}

Rgb pebbles(std::uint64_t s, double u, double v) {
  const Cell c = worley(s, u, v, 14);
  const double edge = c.dist2 - c.dist1; // 0 at the border between two stones
  const Rgb stone = mixc(mixc({128, 124, 118}, {196, 188, 172}, hash01(c.id, 1)), {226, 220, 208},
                         hash01(c.id, 2) < 0.2 ? 0.7 : 0.0);
  // Rounded stones: a dome around each feature point, clipped where two meet,
  // with dark sand and shadow in the gaps.
  const double radius = 0.38 + 0.14 * hash01(c.id, 3);
  const double r = std::min(c.dist1 / radius, 1.0);
  const double dome = std::sqrt(1.0 - r * r) * smooth(0.0, 0.12, edge);
  Rgb col = scale(stone, 0.5 + 0.55 * dome);
  col = scale(col, 0.92 + 0.12 * tileFbm(s + 3, u, v, 32, 2));
  const double inside = smooth(1.0, 0.9, r) * smooth(0.015, 0.06, edge);
  return mixc(scale(Rgb{120, 108, 92}, 0.75 + 0.3 * tileFbm(s + 5, u, v, 64, 2)), col, inside);
}

Rgb maquisLitter(std::uint64_t s, double u, double v) {
  Rgb c = mixc({62, 48, 34}, {104, 82, 56}, 0.5 + 0.9 * tileFbm(s, u, v, 6, 5));
  // Leaves: small oriented ellipses in olive, brown and dry-yellow.
  for (int layer = 0; layer < 3; ++layer) {
    const int n = 28 + 10 * layer;
    const Cell leaf = worley(s + 50 + std::uint64_t(layer), u, v, n);
    const double a = hash01(leaf.id, 4) * M_PI;
    // Distance in an ellipse oriented by a: approximate with the cell metric squeezed.
    const double d = leaf.dist1 * (1.0 + 0.9 * std::abs(std::sin(a + 6.0 * u + 4.0 * v)));
    const Rgb leafCol = hash01(leaf.id, 5) < 0.4    ? Rgb{102, 100, 56}
                        : hash01(leaf.id, 5) < 0.75 ? Rgb{126, 86, 50}
                                                    : Rgb{168, 142, 86};
    c = mixc(c, scale(leafCol, 0.85 + 0.3 * hash01(leaf.id, 6)), smooth(0.34, 0.26, d) * 0.9);
  }
  const double twig = 1.0 - std::abs(tileFbm(s + 60, u, v, 6, 2));
  return mixc(c, {58, 42, 28}, smooth(0.96, 0.99, twig));
}

} // namespace

Texture makeProcedural(Procedural kind, const std::string& name, int size, std::uint64_t seed) {
  Texture t;
  t.name = name;
  t.width = t.height = size;
  t.pixels.resize(std::size_t(size) * size);
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x) {
      const double u = (x + 0.5) / size, v = (y + 0.5) / size;
      Rgb c{};
      switch (kind) {
      case Procedural::Limestone:
        c = limestone(seed, u, v);
        break;
      case Procedural::TerraRossa:
        c = terraRossa(seed, u, v);
        break;
      case Procedural::DryGrass:
        c = dryGrass(seed, u, v);
        break;
      case Procedural::GreenGrass:
        c = greenGrass(seed, u, v);
        break;
      case Procedural::BeachSand:
        c = beachSand(seed, u, v);
        break;
      case Procedural::Pebbles:
        c = pebbles(seed, u, v);
        break;
      case Procedural::MaquisLitter:
        c = maquisLitter(seed, u, v);
        break;
      }
      auto b = [](double val) { return std::uint8_t(std::clamp(std::lround(val), 0l, 255l)); };
      t.pixels[std::size_t(y) * size + x] = {b(c.r), b(c.g), b(c.b)};
    }
  computeMeanColour(t);
  return t;
}

} // namespace macchia::texturing
