#include "scene/scene_fields.hpp"

namespace macchia::scene {

std::string factorLabel(const weights::Factor& f) {
  using K = weights::ParamRef::Kind;
  switch (f.param.kind) {
  case K::Elevation:
    return "elevation";
  case K::Slope:
    return "slope";
  case K::Aspect:
    return "aspect";
  case K::ShoreDistance:
    return "shore_distance";
  case K::Class:
    return "class";
  case K::Custom:
    return "custom";
  case K::Spread:
    return "spread";
  }
  return "?";
}

} // namespace macchia::scene
