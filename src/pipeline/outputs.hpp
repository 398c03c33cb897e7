#pragma once
// The files each stage adds to the bundle (docs/report.md lists them).
#include "classify/coast.hpp"
#include "io/output_bundle.hpp"
#include "scene/scene.hpp"
#include "stages/classification.hpp"
#include "stages/georeference.hpp"
#include "stages/meshing.hpp"
#include "stages/scattering.hpp"
#include "stages/texturing.hpp"

#include <optional>

namespace macchia {

void writeGeorefOutputs(io::OutputBundle& bundle, const Scene& scene, const Georeferenced& geo,
                        const classify::Coast& coast);
void writeClassOutputs(io::OutputBundle& bundle, const Georeferenced& geo, const Classification& c);
void writeCoastOutputs(io::OutputBundle& bundle, const Georeferenced& geo,
                       const classify::Coast& coast, const std::optional<Classification>& classes);

void writeTexturingOutputs(io::OutputBundle& bundle, const Georeferenced& geo, const Texturing& t);

// plants.csv's z_m is on `ground` (the drawn surface); elevation_m is the DEM's.
void writeScatterOutputs(io::OutputBundle& bundle, const Scene& scene, const Georeferenced& geo,
                         const classify::Coast& coast, const Scattering& sc,
                         const geo::TerrainSurface& ground);

// terrain.glb, textured with the colour map when there is one.
void writeMeshOutputs(io::OutputBundle& bundle, const Georeferenced& geo, const Meshing& m,
                      const std::optional<Texturing>& texturing);

// The class map PNG with its legend (also `macchia classify`).
void writeClassPreview(const std::string& path, const Classification& c);
// The confusion matrices of c.accuracy (classes_accuracy.png).
void writeAccuracyPreview(const std::string& path, const Classification& c);

} // namespace macchia
