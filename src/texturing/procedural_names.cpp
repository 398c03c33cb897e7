// The procedural textures' names (scene files name them), apart from their
// generators so reading a scene links no image library.
#include "texturing/texture.hpp"

namespace macchia::texturing {

std::vector<std::string> proceduralNames() {
  return {"limestone",  "terra_rossa", "dry_grass",    "green_grass",
          "beach_sand", "pebbles",     "maquis_litter"};
}

bool proceduralFromName(const std::string& name, Procedural& out) {
  const auto names = proceduralNames();
  for (std::size_t i = 0; i < names.size(); ++i)
    if (names[i] == name) {
      out = Procedural(i);
      return true;
    }
  return false;
}

} // namespace macchia::texturing
