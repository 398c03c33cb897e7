#include "models/plant_models.hpp"

#include "geo/noise.hpp"
#include "scatter/random.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <opencv2/imgproc.hpp>

namespace macchia::models {

namespace {

using Vec = std::array<float, 3>;
using Col = std::array<std::uint8_t, 3>;

Vec add(Vec a, Vec b) {
  return {a[0] + b[0], a[1] + b[1], a[2] + b[2]};
}
Vec sub(Vec a, Vec b) {
  return {a[0] - b[0], a[1] - b[1], a[2] - b[2]};
}
Vec mul(Vec a, float s) {
  return {a[0] * s, a[1] * s, a[2] * s};
}
Vec cross(Vec a, Vec b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
Vec norm(Vec a) {
  const float l = std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
  return l > 0 ? mul(a, 1.0f / l) : Vec{0, 0, 1};
}
Col shade(Col c, double k) {
  auto f = [k](std::uint8_t v) { return std::uint8_t(std::clamp(std::lround(v * k), 0l, 255l)); };
  return {f(c[0]), f(c[1]), f(c[2])};
}

// An icosphere of `subdiv` levels: unit radius.
void icosphere(int subdiv, std::vector<Vec>& v, std::vector<std::array<std::uint32_t, 3>>& f) {
  const float t = (1.0f + std::sqrt(5.0f)) / 2.0f;
  v = {{-1, t, 0},  {1, t, 0},  {-1, -t, 0}, {1, -t, 0}, {0, -1, t},  {0, 1, t},
       {0, -1, -t}, {0, 1, -t}, {t, 0, -1},  {t, 0, 1},  {-t, 0, -1}, {-t, 0, 1}};
  for (auto& p : v)
    p = norm(p);
  f = {{0, 11, 5},  {0, 5, 1},  {0, 1, 7},  {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
       {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
       {3, 8, 9},   {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
  for (int s = 0; s < subdiv; ++s) {
    std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> mid;
    auto m = [&](std::uint32_t a, std::uint32_t b) {
      const auto key = std::minmax(a, b);
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      v.push_back(norm(mul(add(v[a], v[b]), 0.5f)));
      return mid[key] = std::uint32_t(v.size() - 1);
    };
    std::vector<std::array<std::uint32_t, 3>> g;
    for (const auto& tri : f) {
      const auto a = m(tri[0], tri[1]), b = m(tri[1], tri[2]), c = m(tri[2], tri[0]);
      g.push_back({tri[0], a, c});
      g.push_back({tri[1], b, a});
      g.push_back({tri[2], c, b});
      g.push_back({a, b, c});
    }
    f = std::move(g);
  }
}

struct Builder {
  PlantMesh mesh;
  // A blob: an icosphere squashed to (rx, ry, rz) at centre c, displaced by noise,
  // coloured with a light top and a darker underside.
  void blob(Vec c, Vec r, int subdiv, Col col, std::uint64_t seed, float rough,
            bool flatBottom = false) {
    std::vector<Vec> v;
    std::vector<std::array<std::uint32_t, 3>> f;
    icosphere(subdiv, v, f);
    const auto base = std::uint32_t(mesh.positions.size());
    for (const Vec& u : v) {
      const double n = geo::gradientNoise(seed, u[0] * 2.1 + 3.0, u[1] * 2.1 + u[2] * 1.7);
      const float k = float(1.0 + rough * n);
      Vec p{c[0] + u[0] * r[0] * k, c[1] + u[1] * r[1] * k, c[2] + u[2] * r[2] * k};
      if (flatBottom) p[2] = std::max(p[2], c[2] - 0.15f * r[2]);
      mesh.positions.push_back(p);
      mesh.colours.push_back(shade(col, 0.72 + 0.34 * (0.5 + 0.5 * u[2]) + 0.12 * n));
    }
    for (const auto& t : f)
      mesh.indices.insert(mesh.indices.end(), {base + t[0], base + t[1], base + t[2]});
  }
  // A tapered cylinder from a to b (radii r0 -> r1) with `sides` sides.
  void trunk(Vec a, Vec b, float r0, float r1, int sides, Col col) {
    const Vec axis = norm(sub(b, a));
    const Vec side =
        norm(std::abs(axis[2]) < 0.9f ? cross(axis, Vec{0, 0, 1}) : cross(axis, Vec{1, 0, 0}));
    const Vec other = cross(axis, side);
    const auto base = std::uint32_t(mesh.positions.size());
    for (int i = 0; i < sides; ++i) {
      const float ang = 2.0f * float(M_PI) * float(i) / float(sides);
      const Vec d = add(mul(side, std::cos(ang)), mul(other, std::sin(ang)));
      mesh.positions.push_back(add(a, mul(d, r0)));
      mesh.positions.push_back(add(b, mul(d, r1)));
      mesh.colours.push_back(shade(col, 0.8 + 0.2 * std::cos(ang)));
      mesh.colours.push_back(shade(col, 0.9 + 0.2 * std::cos(ang)));
    }
    for (int i = 0; i < sides; ++i) {
      const std::uint32_t j = std::uint32_t((i + 1) % sides);
      const std::uint32_t a0 = base + 2 * std::uint32_t(i), a1 = a0 + 1, b0 = base + 2 * j,
                          b1 = b0 + 1;
      mesh.indices.insert(mesh.indices.end(), {a0, b0, b1, a0, b1, a1});
    }
  }
  PlantMesh finish() {
    // Flat-ish normals per vertex from the faces around it (low-poly look, smooth enough).
    mesh.normals.assign(mesh.positions.size(), {0, 0, 0});
    for (std::size_t t = 0; t < mesh.indices.size(); t += 3) {
      const auto& a = mesh.positions[mesh.indices[t]];
      const auto& b = mesh.positions[mesh.indices[t + 1]];
      const auto& c = mesh.positions[mesh.indices[t + 2]];
      const Vec n = cross(sub(b, a), sub(c, a));
      for (int k = 0; k < 3; ++k)
        mesh.normals[mesh.indices[t + std::size_t(k)]] =
            add(mesh.normals[mesh.indices[t + std::size_t(k)]], n);
    }
    for (auto& n : mesh.normals)
      n = norm(n);
    return std::move(mesh);
  }
};

// Foliage keeps its natural colour; the species' (plot) colour only tints it a
// little, so species stay apart without turning the maquis red or lime.
Col colourOf(const scatter::SpeciesDef& s, Col natural) {
  if (s.colour == std::array<std::uint8_t, 3>{0, 0, 0}) return natural;
  Col out;
  for (int k = 0; k < 3; ++k)
    out[std::size_t(k)] =
        std::uint8_t(0.85 * natural[std::size_t(k)] + 0.15 * s.colour[std::size_t(k)]);
  return out;
}

// One LOD: detail 2 (finest) .. 0 (coarsest mesh).
PlantMesh build(Archetype a, const scatter::SpeciesDef& s, double h, double r, int detail,
                std::uint64_t seed) {
  Builder b;
  const int sub = detail;           // icosphere level of crowns
  const int sides = 3 + 2 * detail; // trunk sides
  const float H = float(h), R = float(r);
  scatter::Pcg32 rng(seed, 7); // the same lobes at every LOD
  const Col bark{92, 72, 54};
  switch (a) {
  case Archetype::Pine: { // Aleppo pine: a tall, slightly leaning trunk and an umbrella crown of
                          // flat lobes
    const Vec top{0.08f * R, 0.05f * R, 0.72f * H};
    b.trunk({0, 0, 0}, top, 0.09f * R, 0.05f * R, sides, bark);
    const Col c = colourOf(s, {44, 72, 40});
    const int lobes = 3 + detail * 2;
    for (int i = 0; i < lobes; ++i) {
      const double ang = 2 * M_PI * (i + rng.uniform() * 0.5) / lobes,
                   d = 0.55 * R * std::sqrt(rng.uniform());
      // Drawn one statement at a time: argument order is unspecified, and the
      // models must not depend on the compiler.
      const double k = rng.uniform(0.85, 1.1), dz = rng.uniform(-0.04, 0.05);
      b.blob({top[0] + float(d * std::cos(ang)), top[1] + float(d * std::sin(ang)),
              0.80f * H + float(dz * H)},
             {0.52f * R, 0.52f * R, 0.11f * H}, sub, shade(c, k), seed + std::uint64_t(i), 0.25f);
    }
    b.blob({top[0], top[1], 0.86f * H}, {0.62f * R, 0.62f * R, 0.12f * H}, sub, c, seed + 99, 0.2f);
    break;
  }
  case Archetype::Oak: { // holm oak: a short trunk, a dense rounded crown
    b.trunk({0, 0, 0}, {0, 0, 0.35f * H}, 0.10f * R, 0.07f * R, sides, bark);
    const Col c = colourOf(s, {52, 76, 44});
    b.blob({0, 0, 0.62f * H}, {0.95f * R, 0.95f * R, 0.40f * H}, sub + 1, c, seed, 0.22f);
    if (detail > 0)
      for (int i = 0; i < 2 + detail; ++i) {
        const double ang = rng.uniform(0, 2 * M_PI);
        const double k = rng.uniform(0.9, 1.1);
        b.blob({float(0.45 * R * std::cos(ang)), float(0.45 * R * std::sin(ang)), float(0.55 * H)},
               {0.5f * R, 0.5f * R, 0.28f * H}, sub, shade(c, k), seed + 10 + std::uint64_t(i),
               0.25f);
      }
    break;
  }
  case Archetype::Olive: { // olive: a gnarled trunk, an open grey-green crown in lobes
    b.trunk({0, 0, 0}, {0.10f * R, 0.0f, 0.22f * H}, 0.16f * R, 0.12f * R, sides, {110, 98, 82});
    b.trunk({0.10f * R, 0.0f, 0.22f * H}, {-0.05f * R, 0.08f * R, 0.45f * H}, 0.12f * R, 0.07f * R,
            sides, {110, 98, 82});
    const Col c = colourOf(s, {128, 140, 104});
    const int lobes = 2 + detail * 2;
    for (int i = 0; i < lobes; ++i) {
      const double ang = 2 * M_PI * (i + rng.uniform() * 0.6) / lobes;
      const double k = rng.uniform(0.88, 1.1), dz = rng.uniform(-0.06, 0.08);
      b.blob({float(0.45 * R * std::cos(ang)), float(0.45 * R * std::sin(ang)),
              float((0.62 + dz) * H)},
             {0.55f * R, 0.55f * R, 0.30f * H}, sub, shade(c, k), seed + std::uint64_t(i), 0.3f);
    }
    break;
  }
  case Archetype::Arbutus: { // strawberry tree: a tall shrub mound on short stems, lobed
    b.trunk({0, 0, 0}, {0, 0, 0.3f * H}, 0.07f * R, 0.05f * R, sides, {120, 60, 44});
    const Col c = colourOf(s, {58, 82, 42});
    const int lobes = 2 + detail * 2;
    for (int i = 0; i < lobes; ++i) {
      const double ang = 2 * M_PI * (i + rng.uniform() * 0.5) / lobes;
      const double k = rng.uniform(0.85, 1.1), dz = rng.uniform(0, 0.15);
      b.blob({float(0.35 * R * std::cos(ang)), float(0.35 * R * std::sin(ang)),
              float((0.55 + dz) * H)},
             {0.62f * R, 0.62f * R, 0.38f * H}, sub, shade({62, 86, 44}, k),
             seed + std::uint64_t(i), 0.3f);
    }
    b.blob({0, 0, 0.6f * H}, {0.8f * R, 0.8f * R, 0.42f * H}, sub, c, seed + 77, 0.28f);
    break;
  }
  case Archetype::Shrub: { // maquis mound: a low dense dome sitting on the ground
    const Col c = colourOf(s, {66, 84, 42});
    b.blob({0, 0, 0.42f * H}, {1.0f * R, 1.0f * R, 0.58f * H}, sub + (detail > 0 ? 1 : 0), c, seed,
           0.3f, true);
    for (int i = 0; i < detail * 2; ++i) {
      const double ang = rng.uniform(0, 2 * M_PI);
      const double k = rng.uniform(0.85, 1.15);
      b.blob({float(0.5 * R * std::cos(ang)), float(0.5 * R * std::sin(ang)), float(0.35 * H)},
             {0.5f * R, 0.5f * R, 0.4f * H}, sub, shade(c, k), seed + 5 + std::uint64_t(i), 0.3f,
             true);
    }
    break;
  }
  case Archetype::Rock: { // limestone: a flattened, rough polyhedron half in the ground
    const Col c = colourOf(s, {168, 164, 152});
    b.blob({0, 0, 0.35f * H}, {1.0f * R, 0.8f * R, 0.65f * H}, std::max(0, detail - 0) + 0, c, seed,
           0.35f, true);
    break;
  }
  }
  return b.finish();
}

bool contains(const std::string& s, const char* k) {
  std::string l = s;
  std::transform(l.begin(), l.end(), l.begin(),
                 [](unsigned char ch) { return char(std::tolower(ch)); });
  return l.find(k) != std::string::npos;
}

} // namespace

std::uint64_t modelSeed(const std::string& name) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (unsigned char c : name)
    h = (h ^ c) * 0x100000001b3ull;
  return geo::mix64(h);
}

const char* archetypeName(Archetype a) {
  static const char* kNames[] = {"pine", "oak", "olive", "arbutus", "shrub", "rock"};
  return kNames[int(a)];
}

bool archetypeFromName(const std::string& name, Archetype& out) {
  for (int i = 0; i < 6; ++i)
    if (name == archetypeName(Archetype(i))) {
      out = Archetype(i);
      return true;
    }
  return false;
}

Archetype archetypeOf(const std::string& model, const scatter::SpeciesDef& s) {
  Archetype a;
  if (!model.empty() && archetypeFromName(model, a)) return a;
  if (s.kind == scatter::SpeciesKind::Rock) return Archetype::Rock;
  if (contains(s.name, "pinus") || contains(s.name, "pine")) return Archetype::Pine;
  if (contains(s.name, "quercus") || contains(s.name, "oak")) return Archetype::Oak;
  if (contains(s.name, "olea") || contains(s.name, "olive")) return Archetype::Olive;
  if (contains(s.name, "arbutus")) return Archetype::Arbutus;
  return s.kind == scatter::SpeciesKind::Tree ? Archetype::Oak : Archetype::Shrub;
}

PlantModel makePlantModel(const scatter::SpeciesDef& s, Archetype a, std::uint64_t seed) {
  PlantModel m;
  m.species = s.name;
  m.archetype = a;
  m.heightM = 0.5 * (s.heightMinM + s.heightMaxM);
  m.radiusM = s.crownMean(); // drawn at the crown, not the collision disc
  for (int detail = 2; detail >= 0; --detail)
    m.lods.push_back(build(a, s, m.heightM, m.radiusM, detail, seed));
  return m;
}

std::vector<std::array<float, 2>> crownOutline(const PlantModel& model) {
  std::vector<cv::Point2f> xy;
  for (const auto& p : model.lods.at(0).positions)
    xy.emplace_back(float(p[0] / model.radiusM), float(p[1] / model.radiusM));
  std::vector<cv::Point2f> hull;
  if (xy.size() >= 3) cv::convexHull(xy, hull, /*clockwise=*/false);
  std::vector<std::array<float, 2>> out;
  for (const auto& p : hull)
    out.push_back({p.x, p.y});
  return out;
}

io::Image8 makeGrassTexture(const scatter::SpeciesDef& s, std::uint64_t seed, int w, int h) {
  io::Image8 img{w, h, 4, std::vector<std::uint8_t>(std::size_t(w) * h * 4, 0)};
  scatter::Pcg32 rng(seed, 3);
  // Blades in natural greens and straws (golden for the oat grass); the
  // species' colour tints them a little and colours the flower heads.
  const bool golden = contains(s.name, "trisetum") || contains(s.name, "avena");
  const Col natural = golden                       ? Col{176, 156, 84}
                      : contains(s.name, "urtica") ? Col{62, 96, 46}
                                                   : Col{104, 128, 58};
  const Col base = colourOf(s, natural);
  const bool flowers =
      contains(s.name, "melilot") || contains(s.name, "eupatorium") || contains(s.name, "lactuca");
  const Col flower = contains(s.name, "melilot")      ? Col{240, 214, 60}
                     : contains(s.name, "eupatorium") ? Col{200, 140, 178}
                                                      : Col{232, 222, 130};
  const bool leafy = contains(s.name, "urtica") || contains(s.name, "conyza");
  auto plot = [&](int x, int y, Col c) {
    if (x < 0 || y < 0 || x >= w || y >= h) return;
    std::uint8_t* p = img.at(x, y);
    p[0] = c[0], p[1] = c[1], p[2] = c[2], p[3] = 255;
  };
  const int blades = leafy ? 10 : 22;
  for (int b = 0; b < blades; ++b) {
    // A blade from the bottom, curving, thinner towards its tip; image row 0 is the top.
    double x = rng.uniform(0.12, 0.88) * w, lean = rng.uniform(-0.35, 0.35),
           curve = rng.uniform(-0.25, 0.25);
    const double len = rng.uniform(0.55, 1.0) * h;
    const double width = leafy ? rng.uniform(2.5, 4.5) : rng.uniform(1.2, 2.2);
    const Col c = shade(base, rng.uniform(0.7, 1.15));
    for (int i = 0; i < int(len); ++i) {
      const double t = i / len;
      const double cx = x + (lean + curve * t) * t * len * 0.35;
      const int y = h - 1 - i;
      const double half = std::max(0.5, width * (1 - 0.85 * t));
      for (int dx = int(std::floor(cx - half)); dx <= int(std::ceil(cx + half)); ++dx)
        plot(dx, y, shade(c, 0.8 + 0.35 * t));
    }
    if (flowers && rng.uniform() < 0.55) {
      const double tx = x + (lean + curve) * len * 0.35;
      const int ty = h - 1 - int(len);
      for (int dy = -4; dy <= 4; ++dy)
        for (int dx = -3; dx <= 3; ++dx)
          if (dx * dx + dy * dy / 2 <= 8 && rng.uniform() < 0.8)
            plot(int(tx) + dx, ty + dy, shade(flower, rng.uniform(0.85, 1.1)));
    }
  }
  return img;
}

} // namespace macchia::models
