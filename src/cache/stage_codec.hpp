#pragma once
// Stage results to and from the stage cache's bytes.
#include "classify/coast.hpp"
#include "scene/scene.hpp"
#include "stages/classification.hpp"
#include "stages/georeference.hpp"
#include "stages/meshing.hpp"
#include "stages/scattering.hpp"
#include "stages/sky_view.hpp"
#include "stages/texturing.hpp"

#include <vector>

namespace macchia::cache {

std::vector<char> encode(const Georeferenced& g);
Georeferenced decodeGeoreferenced(const std::vector<char>& bytes);

std::vector<char> encode(const Classification& c);
// The class set is the scene's own (it is part of the key).
Classification decodeClassification(const std::vector<char>& bytes, const ClassifyOptions& options);

std::vector<char> encode(const classify::Coast& c);
classify::Coast decodeCoast(const std::vector<char>& bytes);

std::vector<char> encode(const SkyView& s);
SkyView decodeSkyView(const std::vector<char>& bytes);

std::vector<char> encode(const Scattering& s);
Scattering decodeScattering(const std::vector<char>& bytes);

std::vector<char> encode(const Meshing& m);
Meshing decodeMeshing(const std::vector<char>& bytes);

std::vector<char> encode(const Texturing& t);
Texturing decodeTexturing(const std::vector<char>& bytes);

} // namespace macchia::cache
