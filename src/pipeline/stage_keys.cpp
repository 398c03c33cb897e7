#include "pipeline/stage_keys.hpp"

#include "cache/hasher.hpp"
#include "geo/raster_source.hpp"
#include "pipeline/code_hash.hpp"
#include "scene/scene_fields.hpp"

#include <array>
#include <optional>
#include <type_traits>
#include <vector>

namespace macchia {

namespace {

using cache::Hasher;

// Bump when the cached format changes. Algorithm changes need no bump: every
// key chains from the georeference key, which holds codeHash().
constexpr std::uint64_t kFormat = 10;

template <class T> struct IsOptional : std::false_type {};
template <class T> struct IsOptional<std::optional<T>> : std::true_type {};

template <class T> void hashValue(Hasher& h, const T& v) {
  if constexpr (std::is_same_v<T, bool>) {
    h.boolean(v);
  } else if constexpr (std::is_enum_v<T>) {
    h.u64(std::uint64_t(std::underlying_type_t<T>(v)));
  } else if constexpr (std::is_floating_point_v<T>) {
    h.f64(double(v));
  } else if constexpr (std::is_integral_v<T>) {
    h.u64(std::uint64_t(v));
  } else if constexpr (std::is_same_v<T, std::string>) {
    h.str(v);
  } else if constexpr (IsOptional<T>::value) {
    h.boolean(v.has_value());
    if (v) hashValue(h, *v);
  } else {
    h.u64(std::size(v)); // std::array, std::vector
    for (const auto& e : v)
      hashValue(h, e);
  }
}

// Every field's path and value, in the order scene_fields.hpp lists them.
class KeyWalker : public scene::FieldWalker<KeyWalker> {
public:
  explicit KeyWalker(Hasher& h)
      : h_(h) {}
  template <class T> void onLeaf(T& value, const scene::Offer&, bool) {
    h_.str(dotted());
    hashValue(h_, value);
  }
  void onFile(std::filesystem::path& p) {
    h_.str(dotted()).file(p);
    // What GDAL reads besides: a VRT's tiles, a world file, a .prj.
    for (const std::string& side : geo::rasterSideFiles(p.string()))
      h_.str(std::filesystem::path(side).filename().string()).file(side);
  }
  template <class T> void onOptional(std::optional<T>& x) {
    h_.str(dotted()).boolean(x.has_value());
  }
  template <class T> void onList(std::vector<T>& xs) { h_.str(dotted()).u64(xs.size()); }

private:
  Hasher& h_;
};

template <class Options>
std::uint64_t keyOf(const char* stage, const Options& options,
                    std::initializer_list<std::uint64_t> upstream) {
  Hasher h;
  h.str(stage).u64(kFormat);
  for (std::uint64_t k : upstream)
    h.u64(k);
  Options copy = options; // the walk takes fields by reference
  KeyWalker w(h);
  fields(w, copy);
  return h.digest();
}

} // namespace

std::uint64_t georeferenceKey(const GeoreferenceOptions& o) {
  return keyOf("georeference", o, {cache::Hasher().str(codeHash()).digest()});
}
std::uint64_t classifyKey(const ClassifyOptions& o, std::uint64_t georeference) {
  return keyOf("classify", o, {georeference});
}
std::uint64_t demKey(const DemOptions& o, std::uint64_t georeference, std::uint64_t classify) {
  return keyOf("dem", o, {georeference, classify});
}
std::uint64_t coastKey(const CoastOptions& o, std::uint64_t georeference, std::uint64_t classify) {
  return keyOf("coast", o, {georeference, classify});
}
std::uint64_t textureKey(const TextureOptions& o, std::uint64_t georeference,
                         std::uint64_t classify, std::uint64_t coast) {
  return keyOf("texture", o, {georeference, classify, coast});
}
std::uint64_t scatterKey(const ScatterOptions& o, std::uint64_t georeference,
                         std::uint64_t classify, std::uint64_t coast) {
  return keyOf("scatter", o, {georeference, classify, coast});
}
std::uint64_t meshKey(const MeshOptions& o, std::uint64_t georeference, std::uint64_t coast) {
  return keyOf("mesh", o, {georeference, coast});
}

StageKeys stageKeys(const Scene& s) {
  StageKeys k;
  k.georeference = georeferenceKey(s.georeference);
  k.classify = classifyKey(s.classify, k.georeference);
  // Every stage after the DEM's holes are resolved reads the resolved DEM: it
  // chains from the dem key (which holds the georeference and classify keys).
  k.dem = demKey(s.dem, k.georeference, k.classify);
  k.coast = coastKey(s.sea, k.dem, k.classify);
  // The sky view reads the final DEM alone, and has no options.
  k.sky = cache::Hasher().str("sky").u64(kFormat).u64(k.dem).digest();
  k.texture = textureKey(s.texturing, k.dem, k.classify, k.coast);
  k.scatter = scatterKey(s.scatter, k.dem, k.classify, k.coast);
  k.mesh = meshKey(s.mesh, k.dem, k.coast);
  return k;
}

} // namespace macchia
