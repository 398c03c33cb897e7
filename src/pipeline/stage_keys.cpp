#include "pipeline/stage_keys.hpp"

#include "cache/hasher.hpp"
#include "pipeline/code_hash.hpp"

namespace macchia {

namespace {

using cache::Hasher;

// Bump when the cached format changes. Algorithm changes need no bump: every
// key chains from the georeference key, which holds codeHash().
constexpr std::uint64_t kFormat = 4;

void raster(Hasher& h, const RasterInput& r) {
  h.u64(r.paths.size());
  for (const auto& p : r.paths)
    h.file(p);
  h.boolean(r.options.crs.has_value()).str(r.options.crs.value_or(""));
  h.boolean(r.options.boundsLonLat.has_value());
  if (r.options.boundsLonLat) {
    const auto& b = *r.options.boundsLonLat;
    h.f64(b.west).f64(b.south).f64(b.east).f64(b.north);
  }
  h.boolean(r.options.nodata.has_value()).f64(r.options.nodata.value_or(0));
  h.u64(r.bands.size());
  for (int b : r.bands)
    h.u64(std::uint64_t(b));
  h.boolean(r.valueRange.has_value());
  if (r.valueRange) h.f64((*r.valueRange)[0]).f64((*r.valueRange)[1]);
  h.u64(std::uint64_t(r.resampling));
}

void range(Hasher& h, const classify::Range& r) {
  h.f64(r.lo).f64(r.hi);
}

void factor(Hasher& h, const weights::Factor& f) {
  h.str(f.param.key()).f64(f.min).f64(f.max);
  h.u64(std::uint64_t(f.curve.kind)).f64(f.curve.rampLow).f64(f.curve.rampHigh);
  h.u64(f.curve.points.size());
  for (const auto& [t, w] : f.curve.points)
    h.f64(t).f64(w);
}

} // namespace

StageKeys stageKeys(const Scene& s) {
  StageKeys k;
  {
    Hasher h;
    h.str("georeference").u64(kFormat).str(codeHash());
    h.boolean(s.dem.has_value());
    if (s.dem) raster(h, *s.dem);
    h.boolean(s.synthetic.has_value());
    if (s.synthetic) {
      const auto& y = *s.synthetic;
      h.f64(y.originLat)
          .f64(y.originLon)
          .u64(std::uint64_t(y.width))
          .u64(std::uint64_t(y.height))
          .f64(y.cellM);
      h.f64(y.params.fbm.scaleM)
          .u64(std::uint64_t(y.params.fbm.octaves))
          .f64(y.params.fbm.persistence);
      h.f64(y.params.fbm.lacunarity)
          .f64(y.params.minM)
          .f64(y.params.maxM)
          .f64(y.params.islandFalloff);
      h.u64(s.seed);
    }
    h.boolean(s.image.has_value());
    if (s.image) raster(h, *s.image);
    h.u64(std::uint64_t(s.frame.projection))
        .boolean(s.frame.cellM.has_value())
        .f64(s.frame.cellM.value_or(0));
    h.boolean(s.frame.extent.has_value());
    if (s.frame.extent)
      h.f64(s.frame.extent->west)
          .f64(s.frame.extent->south)
          .f64(s.frame.extent->east)
          .f64(s.frame.extent->north);
    h.u64(s.rasters.size());
    for (const auto& r : s.rasters) {
      h.str(r.name);
      raster(h, r.input);
    }
    k.georeference = h.digest();
  }
  {
    Hasher h;
    h.str("classify").u64(kFormat).u64(k.georeference);
    const auto& c = s.classify;
    h.u64(c.classes.classes.size()).u64(std::uint64_t(c.classes.fallback));
    for (const auto& d : c.classes.classes) {
      h.str(d.name).u64(std::uint64_t(d.cover)).bytes(d.colour.data(), 3).u64(d.boxes.size());
      for (const auto& b : d.boxes) {
        range(h, b.hue);
        range(h, b.sat);
        range(h, b.val);
      }
    }
    h.boolean(c.haze.enabled)
        .f64(c.haze.darkPercentile)
        .f64(c.haze.scatteringExponent)
        .f64(c.haze.strength);
    for (double w : c.haze.wavelengthsNm)
      h.f64(w);
    h.u64(std::uint64_t(c.minAreaPx)).f64(c.smoothingM);
    h.f64(s.sea.coastHeightM); // the land mask of the dark-object search
    k.classify = h.digest();
  }
  {
    Hasher h;
    h.str("coast").u64(kFormat).u64(k.georeference).u64(k.classify);
    const auto& z = s.sea;
    h.f64(z.seaLevelM)
        .f64(z.coastHeightM)
        .f64(z.coastBlendM)
        .f64(z.minAreaM2)
        .f64(z.minImageShare)
        .f64(z.waterShare);
    k.coast = h.digest();
  }
  {
    Hasher h;
    h.str("texture").u64(kFormat).u64(k.georeference).u64(k.classify).u64(k.coast).u64(s.seed);
    const auto& t = s.texturing;
    h.boolean(t.cellM.has_value()).f64(t.cellM.value_or(0)).u64(std::uint64_t(t.textureSize));
    h.u64(std::uint64_t(t.fallback)).f64(t.imageBlend).u64(t.textures.size());
    for (const auto& d : t.textures) {
      h.str(d.name)
          .boolean(d.procedural)
          .u64(std::uint64_t(d.kind))
          .f64(d.tileM)
          .str(d.pathAsWritten);
      if (!d.procedural) h.file(d.path);
      h.u64(d.weights.factors.size());
      for (const auto& f : d.weights.factors)
        factor(h, f);
    }
    h.u64(s.limits.maxImagePixels);
    k.texture = h.digest();
  }
  {
    Hasher h;
    h.str("scatter").u64(kFormat).u64(k.georeference).u64(k.classify).u64(k.coast).u64(s.seed);
    const auto& t = s.texturing; // the weight grid is the splat grid
    h.boolean(t.cellM.has_value()).f64(t.cellM.value_or(0));
    const auto& c = s.scatter;
    h.f64(c.regionM)
        .f64(c.grassCellM)
        .f64(c.grassDensity)
        .boolean(c.survival)
        .f64(c.attemptsPerPlant);
    h.u64(std::uint64_t(c.survivalIterations)).f64(c.survivalStart).u64(c.maxPlants);
    h.u64(s.species.size());
    for (const auto& sp : s.species) {
      const auto& d = sp.def;
      h.str(d.name)
          .u64(std::uint64_t(d.kind))
          .f64(d.radiusM)
          .f64(d.heightMinM)
          .f64(d.heightMaxM)
          .str(sp.model);
      h.f64(d.densityPerHa).f64(d.seedRadiusM).u64(std::uint64_t(d.seedsPerIteration));
      h.u64(std::uint64_t(d.maturityAge)).u64(std::uint64_t(d.maxAge)).f64(d.growth);
      h.u64(sp.weights.factors.size());
      for (const auto& f : sp.weights.factors)
        factor(h, f);
    }
    k.scatter = h.digest();
  }
  {
    Hasher h;
    h.str("mesh").u64(kFormat).u64(k.georeference).u64(k.coast);
    const auto& m = s.mesh;
    h.f64(m.errorM)
        .u64(std::uint64_t(m.lods))
        .f64(m.tileM.value_or(8.0 * s.scatter.regionM))
        .boolean(m.keepShoreline);
    h.f64(s.sea.seaLevelM);
    k.mesh = h.digest();
  }
  return k;
}

} // namespace macchia
