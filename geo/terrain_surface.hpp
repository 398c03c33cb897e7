#pragma once
// The one answer to "where is the ground here": terrain height, the sea test
// and the normal, over the DEM or over the drawn mesh. Cameras, walks, photo
// comparison, the viewer, the exports and the scatter all ask it, so a plant
// exported to glTF stands where the renderer draws it and a camera never sits
// below the surface it looks at.
#include "geo/grid.hpp"

#include <algorithm>
#include <array>
#include <cstdint>
#include <vector>

namespace macchia::geo {

class TerrainSurface {
public:
  explicit TerrainSurface(double seaLevelM, const Grid<float>* shoreDistanceM = nullptr)
      : seaLevelM_(seaLevelM)
      , shore_(shoreDistanceM) {}
  virtual ~TerrainSurface() = default;
  // The terrain's height at local (x, y), metres above sea level (below it at sea).
  virtual double terrainM(double x, double y) const = 0;
  // Where one stands or grows: the terrain, or the sea surface over water.
  double groundM(double x, double y) const { return std::max(terrainM(x, y), seaLevelM_); }
  // At sea: the shore distance is negative there when the surface has one;
  // otherwise where the terrain lies below sea level.
  bool inSea(double x, double y) const {
    return shore_ ? sampleBilinear(*shore_, x, y) < 0.0 : terrainM(x, y) < seaLevelM_;
  }
  // The unit normal (z up), from central differences over `stepM`.
  std::array<double, 3> normal(double x, double y, double stepM = 1.0) const;
  double seaLevelM() const { return seaLevelM_; }

private:
  double seaLevelM_;
  const Grid<float>* shore_;
};

// Bilinear over the DEM grid (what the pipeline's stages see).
class DemSurface final : public TerrainSurface {
public:
  DemSurface(const Grid<float>& elevationM, double seaLevelM,
             const Grid<float>* shoreDistanceM = nullptr)
      : TerrainSurface(seaLevelM, shoreDistanceM)
      , dem_(elevationM) {}
  double terrainM(double x, double y) const override { return sampleBilinear(dem_, x, y); }

private:
  const Grid<float>& dem_;
};

// Linear over the triangles of a mesh (what the renderer draws: LOD 0 of the
// terrain tiles). Points outside every triangle take the DEM's height.
class MeshSurface final : public TerrainSurface {
public:
  MeshSurface(const Grid<float>& elevationM, double seaLevelM,
              const Grid<float>* shoreDistanceM = nullptr);
  // Adds triangles: `xyz` holds vertexCount positions `stride` floats apart.
  void addTriangles(const float* xyz, std::size_t stride, std::size_t vertexCount,
                    const std::uint32_t* indices, std::size_t indexCount);
  // Builds the point-location index; call once after the last addTriangles.
  void finish();
  double terrainM(double x, double y) const override;
  std::size_t triangleCount() const { return tris_.size(); }

private:
  struct Tri {
    std::array<float, 9> p; // three vertices, x y z each
  };
  const Grid<float>& dem_;
  std::vector<Tri> tris_;
  // A uniform grid of buckets over the DEM's extent, each listing the
  // triangles whose bounding box touches it (CSR: offsets + items).
  GridSpec buckets_;
  std::vector<std::uint32_t> offsets_, items_;
};

} // namespace macchia::geo
