#pragma once
// A de-lit albedo from an image of the place: the image holds the light of its
// acquisition moment, so draping it and shading it again doubles the shading.
// Dividing out that sun's shading on the DEM (texturing/light_model.hpp, as
// the renderer draws it) leaves the ground's own colour; the renderer's light
// then puts back the shading of whatever moment the scene is seen at.
#include "geo/grid.hpp"
#include "geo/rgb_image.hpp"

#include <cmath>
#include <optional>

namespace macchia::texturing {

struct DeLitAlbedo {
  geo::Grid<geo::Rgb8> albedo; // sRGB-encoded, on the image grid; 0,0,0 where the image has none
  geo::Grid<std::uint8_t> valid;
  // Lightness (Rec. 709 luma of linear light) against the acquisition
  // hillshade (the direct-sun term), over valid land: before and after.
  double imageHillshadeR = 0, albedoHillshadeR = 0;
  // The albedo's correlation within land cover classes (pooled over the
  // classes, each about its own means): what the lighting left, apart from
  // where each cover grows (towns and fields on the flat, sunlit ground,
  // woods on shaded slopes). NaN without classes.
  double albedoHillshadeRWithinClass = std::nan("");
};

// `image`: the haze-corrected image (sRGB) on `elevationM`'s grid; `land`:
// where it counts (1); sun: towards the acquisition sun (azimuth, elevation);
// its shadows come from the DEM (geo/horizon.hpp); `skyOpen` is the DEM's
// sky-view factor (geo::skyView of elevationM: the build's `sky` stage).
DeLitAlbedo deLight(const geo::Grid<geo::Rgb8>& image, const geo::Grid<std::uint8_t>& imageValid,
                    const geo::Grid<float>& elevationM, const geo::Grid<std::uint8_t>& skyOpen,
                    const geo::Grid<std::uint8_t>& land, double sunAzimuthDeg,
                    double sunElevationDeg, const geo::Grid<std::uint8_t>* classes = nullptr);

} // namespace macchia::texturing
