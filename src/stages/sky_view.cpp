#include "stages/sky_view.hpp"

#include "geo/horizon.hpp"

namespace macchia {

SkyView computeSkyView(const Georeferenced& geo) {
  return {geo::skyView(geo.elevationM)};
}

} // namespace macchia
