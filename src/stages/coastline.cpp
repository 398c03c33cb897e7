#include "stages/coastline.hpp"

namespace macchia {

classify::Coast reconstructCoastline(const CoastOptions& options, const Georeferenced& geo,
                                     const std::optional<Classification>& classes) {
  std::optional<classify::ImageWater> water;
  // Classes seen on the ground (an image, a land-cover map) say where water
  // is; the terrain's own zonation cannot.
  if (classes && !classes->fromTerrain) {
    classify::ImageWater w;
    w.classMap = &classes->classMap;
    for (const auto& c : classes->classes.classes)
      w.isWater.push_back(c.cover == classify::Cover::Water);
    water = w;
  }
  classify::LakeCells lakes;
  if (!geo.lakes.ids.empty()) {
    lakes.ids = &geo.lakes.ids;
    for (const Lake& l : geo.lakes.lakes)
      lakes.levelsM.push_back(l.levelM);
  }
  return classify::reconstructCoast(geo.elevationM, water, options,
                                    geo.demSea.empty() ? nullptr : &geo.demSea, lakes);
}

} // namespace macchia
