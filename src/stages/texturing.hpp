#pragma once
// Stage 4: weights (Eq. 1) -> splat maps and the colour map (PIPELINE.md §4-5).
#include "classify/coast.hpp"
#include "scene/scene.hpp"
#include "stages/classification.hpp"
#include "stages/georeference.hpp"
#include "stages/sky_view.hpp"
#include "texturing/splat.hpp"
#include "texturing/texture.hpp"
#include "weights/parameters.hpp"

#include <optional>
#include <vector>

namespace macchia {

struct Texturing {
  std::vector<texturing::Texture> textures; // in scene order
  texturing::SplatMaps splat;
  // The image de-lit with its acquisition sun (texturing.delight, [image]
  // acquired): what the colour map leans to. Absent otherwise.
  struct DeLit {
    double sunAzimuthDeg = 0, sunElevationDeg = 0;
    double imageHillshadeR = 0, albedoHillshadeR = 0, albedoHillshadeRWithinClass = 0;
    geo::Grid<geo::Rgb8> albedo; // on the image (DEM) grid; black where the image has none
  };
  std::optional<DeLit> delit;
};

// The parameter rasters every weight reads, from the earlier stages.
weights::ParameterInputs parameterInputs(const Georeferenced& geo,
                                         const std::optional<Classification>& classes,
                                         const classify::Coast& coast);

// The splat grid: the DEM grid's extent at texturing.cell_m (default: a third of the DEM cell).
geo::GridSpec splatGrid(std::optional<double> cellM, const geo::GridSpec& dem);

// The image de-lit with its acquisition sun, when the scene asks for it (the
// sun at the grid's centre; its shadows reach 6 km): nullopt otherwise.
std::optional<Texturing::DeLit> deLitImage(const TextureOptions& options, const Georeferenced& geo,
                                           const std::optional<Classification>& classes,
                                           const classify::Coast& coast, const SkyView& sky);

// The texels of `texels` (a grid of them) that cover `dem`'s extent: an
// island's texels over a tile's cells.
geo::GridSpec texelsOver(const geo::GridSpec& texels, const geo::GridSpec& dem);

// nullopt when the scene declares no textures. A tile of a tiled build gives
// `delit` (the island's, cut to geo's DEM grid) instead of deLitImage's own,
// and `splatOn`, the maps' grid (its core's splatGrid), inside geo's extent.
std::optional<Texturing> textureTerrain(const TextureOptions& options, const Georeferenced& geo,
                                        const std::optional<Classification>& classes,
                                        const classify::Coast& coast, const SkyView& sky,
                                        const std::optional<Texturing::DeLit>* delit = nullptr,
                                        const geo::GridSpec* splatOn = nullptr);

} // namespace macchia
