#include "models/plant_models.hpp"

#include "geo/noise.hpp"
#include "models/species_params.hpp"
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
  PlantMesh finish() {
    mesh.uvs.assign(mesh.positions.size(), {0.0f, 0.0f});
    mesh.materials.assign(mesh.positions.size(), Material::Plain);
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

// A rock at one LOD, detail 2 (finest) .. 0: limestone, a flattened rough
// polyhedron half in the ground.
PlantMesh rock(const scatter::SpeciesDef& s, double h, double r, int detail, std::uint64_t seed) {
  Builder b;
  const float H = float(h), R = float(r);
  b.blob({0, 0, 0.35f * H}, {1.0f * R, 0.8f * R, 0.65f * H}, detail, colourOf(s, {168, 164, 152}),
         seed, 0.35f, true);
  return b.finish();
}

// Scales a grown plant to `heightM` tall with a crown of `crownM`: z to the
// top, x and y so the outline seen from above has the area of a disc of the
// crown's radius (what the canopy cover counts). The same factors for every
// LOD, taken from the finest.
struct Fit {
  float xy = 1, z = 1;
};
Fit fitOf(const PlantMesh& finest, double heightM, double crownM) {
  float top = 1e-6f;
  std::vector<cv::Point2f> xy;
  for (const auto& p : finest.positions) {
    top = std::max(top, p[2]);
    xy.emplace_back(p[0], p[1]);
  }
  std::vector<cv::Point2f> hull;
  if (xy.size() >= 3) cv::convexHull(xy, hull);
  const double area = hull.size() >= 3 ? cv::contourArea(hull) : 0.0;
  Fit f;
  f.z = float(heightM / top);
  f.xy = area > 1e-12 ? float(std::sqrt(M_PI * crownM * crownM / area)) : f.z;
  return f;
}
void apply(PlantMesh& m, Fit f) {
  for (auto& p : m.positions)
    p = {p[0] * f.xy, p[1] * f.xy, p[2] * f.z};
  for (auto& n : m.normals) // normals take the inverse transpose
    n = norm({n[0] / f.xy, n[1] / f.xy, n[2] / f.z});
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
  static const char* kNames[kArchetypes] = {"pine", "oak",     "olive",  "arbutus", "shrub",
                                            "rock", "cypress", "mastic", "myrtle",  "garrigue"};
  return kNames[int(a)];
}

bool archetypeFromName(const std::string& name, Archetype& out) {
  for (int i = 0; i < kArchetypes; ++i)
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
  if (contains(s.name, "cupressus") || contains(s.name, "cypress")) return Archetype::Cypress;
  if (contains(s.name, "pistacia") || contains(s.name, "mastic")) return Archetype::Mastic;
  if (contains(s.name, "myrtus") || contains(s.name, "myrtle")) return Archetype::Myrtle;
  for (const char* g : {"cistus", "thymus", "thymbra", "sarcopoterium", "phlomis", "salvia",
                        "rosmarinus", "calicotome", "genista", "garrigue"})
    if (contains(s.name, g)) return Archetype::Garrigue;
  return s.kind == scatter::SpeciesKind::Tree ? Archetype::Oak : Archetype::Shrub;
}

PlantModel makePlantModel(const scatter::SpeciesDef& s, Archetype a, std::uint64_t seed,
                          int variant) {
  PlantModel m;
  m.species = s.name;
  m.archetype = a;
  m.heightM = 0.5 * (s.heightMinM + s.heightMaxM);
  m.radiusM = s.crownMean(); // drawn at the crown, not the collision disc
  const std::uint64_t vseed = geo::mix64(seed + 0x9E3779B97F4A7C15ull * std::uint64_t(variant));
  if (a == Archetype::Rock) {
    for (int detail = 2; detail >= 0; --detail)
      m.lods.push_back(rock(s, m.heightM, m.radiusM, detail, vseed));
    return m;
  }
  const SpeciesLook look = speciesLook(a);
  const std::array<std::uint8_t, 3> tint = s.colour == std::array<std::uint8_t, 3>{0, 0, 0}
                                               ? std::array<std::uint8_t, 3>{255, 255, 255}
                                               : s.colour;
  for (int detail = 2; detail >= 0; --detail)
    m.lods.push_back(growWeberPenn(look.tree, vseed, detail, tint));
  const Fit fit = fitOf(m.lods[0], m.heightM, m.radiusM);
  for (auto& lod : m.lods)
    apply(lod, fit);
  return m;
}

PlantTextures makePlantTextures(Archetype a, std::uint64_t seed) {
  if (a == Archetype::Rock) return {};
  const SpeciesLook look = speciesLook(a);
  return {makeBarkTexture(look.texture, seed), makeLeafTexture(look.texture, seed + 1)};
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
