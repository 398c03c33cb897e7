// Crops in rows (issue 37): a fixture's almond orchard, vineyard and olive
// grove (OpenStreetMap land use) planted in rows along each field's long
// axis at the preset's spacings, and nothing else of high cover on them.
#include "support/test_support.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <sstream>

using namespace macchia;
namespace fs = std::filesystem;

namespace {

struct Row {
  std::string species;
  double x = 0, y = 0; // metres east and north of the fixture's origin (32.8 N, 34.99 E)
};

std::vector<Row> readPlants(const fs::path& csv) {
  std::ifstream f(csv);
  std::string line;
  std::getline(f, line);
  EXPECT_EQ(line.rfind("species,kind,x_m,y_m,z_m,lon,lat,", 0), 0u) << line;
  const double kLat = 32.8, kLon = 34.99, m = 111320.0;
  std::vector<Row> out;
  while (std::getline(f, line)) {
    std::array<std::string, 7> v;
    std::stringstream ss(line);
    for (auto& s : v)
      std::getline(ss, s, ',');
    if (v[1] == "grass") continue;
    out.push_back({v[0], (std::stod(v[5]) - kLon) * m * std::cos(kLat * M_PI / 180),
                   (std::stod(v[6]) - kLat) * m});
  }
  return out;
}

// Inside the fixture's rectangle (centre, length, depth, degrees from east)
// shrunk by `inset` metres; `a`, `b`: along and across it.
bool inside(const Row& p, double cx, double cy, double len, double depth, double deg, double inset,
            double* a = nullptr, double* b = nullptr) {
  const double t = deg * M_PI / 180, ux = std::cos(t), uy = std::sin(t);
  const double da = (p.x - cx) * ux + (p.y - cy) * uy, db = -(p.x - cx) * uy + (p.y - cy) * ux;
  if (a) *a = da;
  if (b) *b = db;
  return std::abs(da) < 0.5 * len - inset && std::abs(db) < 0.5 * depth - inset;
}

// The field's plants of `species`: the angle of their rows' axis (degrees;
// the positions' principal axis, or the field's own side for a square one,
// whose grid has no longer axis), the median spacing between rows and along them.
struct Rows {
  double angleDeg = 0, rowM = 0, alongM = 0;
  std::size_t rows = 0, plants = 0;
};
Rows rowsOf(const std::vector<Row>& all, const std::string& species, double cx, double cy,
            double len, double depth, double deg) {
  std::vector<Row> p;
  for (const Row& r : all)
    if (r.species == species && inside(r, cx, cy, len, depth, deg, 0.0)) p.push_back(r);
  Rows out;
  out.plants = p.size();
  if (p.size() < 10) return out;
  // The principal axis of the positions.
  double mx = 0, my = 0;
  for (const Row& r : p)
    mx += r.x / double(p.size()), my += r.y / double(p.size());
  double sxx = 0, syy = 0, sxy = 0;
  for (const Row& r : p)
    sxx += (r.x - mx) * (r.x - mx), syy += (r.y - my) * (r.y - my), sxy += (r.x - mx) * (r.y - my);
  const double theta = len > depth ? 0.5 * std::atan2(2 * sxy, sxx - syy) : deg * M_PI / 180.0;
  out.angleDeg = theta * 180 / M_PI;
  // Rows: the positions across the axis, in clusters.
  std::vector<std::pair<double, double>> ab; // across, along
  for (const Row& r : p)
    ab.push_back({-(r.x - mx) * std::sin(theta) + (r.y - my) * std::cos(theta),
                  (r.x - mx) * std::cos(theta) + (r.y - my) * std::sin(theta)});
  std::sort(ab.begin(), ab.end());
  std::vector<std::vector<double>> rows{{ab[0].second}};
  std::vector<double> centres{ab[0].first};
  for (std::size_t i = 1; i < ab.size(); ++i) {
    if (ab[i].first - ab[i - 1].first > 0.3) rows.emplace_back(), centres.push_back(ab[i].first);
    rows.back().push_back(ab[i].second);
  }
  out.rows = rows.size();
  std::vector<double> gaps, along;
  for (std::size_t i = 1; i < centres.size(); ++i)
    gaps.push_back(centres[i] - centres[i - 1]);
  for (auto& r : rows) {
    std::sort(r.begin(), r.end());
    for (std::size_t i = 1; i < r.size(); ++i)
      along.push_back(r[i] - r[i - 1]);
  }
  auto median = [](std::vector<double> v) {
    if (v.empty()) return 0.0;
    std::nth_element(v.begin(), v.begin() + std::ptrdiff_t(v.size() / 2), v.end());
    return v[v.size() / 2];
  };
  out.rowM = median(gaps), out.alongM = median(along);
  return out;
}

} // namespace

TEST(Crops, aFixturesOrchardVineyardAndGroveStandInRowsAlongTheirLongAxis) {
  const fs::path dir = test::freshDir("crops_fixture");
  test::writeFile(dir / "s.toml", "[dem]\npath = \"" +
                                      (test::sampleDir() / "dem_srtm3_wgs84.tif").string() +
                                      "\"\n[osm]\npath = \"" +
                                      (test::sourceDir() / "tests/data/osm/crops.osm").string() +
                                      "\"\n[frame]\ncell_m = 10\n");
  const auto r = test::runMacchia({"build", (dir / "s.toml").string(), "-o", (dir / "out").string(),
                                   "-q", "--inventory", "csv"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const auto plants = readPlants(dir / "out/plants.csv");
  const struct {
    const char* species;
    double cx, cy, len, depth, deg, rowM, alongM;
  } fields[] = {{"Prunus dulcis", 0, 0, 240, 90, 30, 6.0, 5.0},
                {"Vitis vinifera", 0, -200, 150, 60, -20, 2.5, 1.2},
                {"Olea europaea", 220, -180, 120, 120, 10, 7.0, 7.0}};
  for (const auto& f : fields) {
    const Rows got = rowsOf(plants, f.species, f.cx, f.cy, f.len, f.depth, f.deg);
    std::printf("%s: %zu plants in %zu rows at %.1f deg, rows %.2f m apart, %.2f m along\n",
                f.species, got.plants, got.rows, got.angleDeg, got.rowM, got.alongM);
    EXPECT_GT(got.rows, 5u) << f.species;
    EXPECT_NEAR(got.angleDeg, f.deg, 3.0) << f.species;
    EXPECT_NEAR(got.rowM, f.rowM, 0.1 * f.rowM) << f.species;
    EXPECT_NEAR(got.alongM, f.alongM, 0.1 * f.alongM) << f.species;
    // Nothing but the crop's own high cover inside the field.
    std::size_t others = 0;
    for (const Row& p : plants)
      others += p.species != f.species && inside(p, f.cx, f.cy, f.len, f.depth, f.deg, 12.0);
    EXPECT_EQ(others, 0u) << f.species;
  }
  const auto j = nlohmann::json::parse(test::readFile(dir / "out/report.json"));
  EXPECT_EQ(j["classify"]["method"], "osm");
  EXPECT_GT(j["classes"]["field"].get<double>(), 0.01);
  EXPECT_EQ(j["scatter"]["crops"]["classes"]["orchard"]["fields"], 1);
}
