#pragma once
#include <array>
// The scene file, parsed: everything the pipeline does is decided by this plus its seed.
#include "classify/coast.hpp"
#include "classify/forest.hpp"
#include "classify/haze.hpp"
#include "classify/hsv_classes.hpp"
#include "classify/terrain_classes.hpp"
#include "geo/local_frame.hpp"
#include "geo/raster_source.hpp"
#include "geo/synthetic_terrain.hpp"
#include "geo/utc_time.hpp"
#include "geo/warp.hpp"
#include "scatter/plants.hpp"
#include "texturing/texture.hpp"
#include "weights/factor.hpp"

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace macchia {

struct RasterInput {
  std::vector<std::filesystem::path> paths; // resolved against the scene file's folder
  std::vector<std::string> pathsAsWritten;  // as in the scene (stable across checkouts)
  geo::SourceOptions options;
  std::vector<int> bands;                          // 1-based; DEM: one band, image: R, G, B
  std::optional<std::array<double, 2>> valueRange; // image: source values mapped to 0..255
  geo::Resampling resampling = geo::Resampling::Bilinear;
  // image.extra_bands = { nir = 4, ... }: further bands for the trained
  // classifier, by name (names sorted, as TOML tables are), 1-based.
  std::vector<std::string> extraBandNames;
  std::vector<int> extraBands;
};

// [osm] path: an OpenStreetMap extract (.osm.pbf, .osm, .osm.gz).
struct OsmInput {
  std::filesystem::path path;
  std::string pathAsWritten;
};

struct SyntheticInput {
  double originLat = 0.0, originLon = 0.0;
  int width = 0, height = 0; // cells
  double cellM = 10.0;
  geo::SyntheticTerrainParams params;
};

struct FrameSettings {
  geo::Projection projection = geo::Projection::Enu;
  std::optional<double> cellM;
  std::optional<geo::LonLatBox> extent;
  // Not a scene key: the image resampled onto the DEM grid instead of kept at
  // its own resolution (a build's estimate looks at a coarse copy of the scene).
  bool imageOnDemGrid = false;
};

struct Limits {
  std::size_t maxCells = 50'000'000;        // DEM grid cells of the scene
  std::size_t maxImagePixels = 200'000'000; // co-registered image pixels
};

// A raster parameter (moisture, wind, ...), co-registered onto the DEM grid.
struct CustomRaster {
  std::string name;
  RasterInput input;
};

// Each stage takes its own options and nothing else of the scene: what a stage
// reads is visible in its signature, and its cache key is the hash of exactly
// these fields (scene/scene_fields.hpp lists them once). A value the scene file
// says once but two stages read (the seed, the sea level) is copied into both
// by the reader.

// [dem] implausible: heights beyond +-12000 m (a nodata value the file does
// not declare, read as a height) are an error, or nodata.
enum class Implausible { Error, Nodata };
constexpr double kPlausibleHeightM = 12000.0;

// [dem] / [synthetic], [image], [frame], [[rasters]], [limits].
struct GeoreferenceOptions {
  std::string fileLabel;  // the scene file's name, for messages only
  std::uint64_t seed = 1; // synthetic terrain
  std::optional<RasterInput> dem;
  std::optional<SyntheticInput> synthetic; // exactly one of dem / synthetic
  std::optional<RasterInput> image;
  std::optional<RasterInput> landcover; // [landcover]: read onto the class grid by class
  std::optional<OsmInput> osm;          // [osm]: an OpenStreetMap extract
  FrameSettings frame;
  std::vector<CustomRaster> rasters;
  Limits limits;
  Implausible implausible = Implausible::Error; // [dem] implausible
};

// [dem] nodata_is: what the DEM's nodata (and the grid beyond the DEM's own
// rectangle) becomes: decided per hole (auto), all sea, or all filled land.
enum class NodataIs { Auto, Sea, Fill };

// The DEM after classification: nodata resolved into sea or filled land, and
// the terrain parameters of the result (stages/dem_nodata.hpp).
struct DemOptions {
  std::string fileLabel; // the scene file's name, for messages only
  NodataIs nodataIs = NodataIs::Auto;
  double seaLevelM = 0.5;     // copy of sea.sea_level_m: nodata sea lies 1 m below it
  double coastHeightM = 5.0;  // copy of sea.coast_height_m: an edge hole's rim must be below
  double minImageShare = 0.2; // copy of sea.min_image_share
  double waterShare = 0.5;    // copy of sea.water_share
  bool fuseImage = true;      // copy of sea.fuse_image: the coast follows the image's water edge
  double minAreaM2 = 20000.0; // copy of sea.min_area_m2: smaller image islets are not raised
  // [water]: inland water at its own level (stages/lakes.hpp).
  bool lakes = true;
  double lakeMinAreaM2 =
      1e6;                // a DEM flat; integer DEMs make plateaus of up to ~1 km² on level land
  bool imageLakes = true; // the image's water on flat ground is a lake too
  double imageLakeMinAreaM2 = 50000.0;
  // copy of sea.from: "osm" lets an [osm] extract's coastline ways decide
  // the sea where they cover the coast.
  bool seaFromOsm = false;
};

// [[classes]], [classify].
// [classify] method: the paper's HSV boxes, or a random forest trained on labels.
enum class ClassifyMethod { Hsv, Trained, Landcover, Osm };
// [classify] training_from: the forest's labels from a file of points or
// polygons, or sampled from the land-cover map's interior.
enum class TrainingFrom { Labels, Landcover, Osm };

// [landcover]: a land-cover map's codes to the scene's classes (built-in
// tables, scene/presets/landcover_codes.toml, or the scene's own).
struct LandcoverSettings {
  std::string codes = "corine"; // "corine", "corine-index", "worldcover", "table"
  // Source value -> class index of the scene's classes, sorted by value;
  // any other value is no data.
  std::vector<std::pair<double, int>> classOf;
};

// [osm] land use as classes: each area tag ("landuse=forest", "building") to a
// class index of the scene's (built-in, scene/presets/osm_landuse.toml, or
// the scene's [osm.classes]); sorted by tag.
struct OsmClassSettings {
  std::vector<std::pair<std::string, int>> classOfTag;
  bool overrideImage = false; // [osm] override: tagged areas win over the image's classes
  bool buildings = true;      // [osm] buildings: the extract's buildings stand in the scene
  bool roads = true;          // [osm] roads: its highway lines are drawn as streets and paths
};

struct ClassifySettings {
  ClassifyMethod method = ClassifyMethod::Hsv;
  classify::ClassSet classes; // empty: no classification (no image)
  TrainingFrom trainingFrom = TrainingFrom::Labels;
  std::optional<LandcoverSettings> landcover;
  std::optional<OsmClassSettings> osm;
  // [classify.terrain]: the classes of a scene with neither an image nor a
  // land-cover map, from slope, aspect and height (the preset gives them).
  std::optional<classify::TerrainClassRules> terrain;
  // [classify] training: labelled points / polygons (GeoJSON, GeoPackage);
  // required by "trained", optional with "hsv" (then only measured against).
  std::optional<std::filesystem::path> training;
  std::string trainingAsWritten;
  classify::ForestSettings forest;
  std::uint64_t seed = 1; // copy of scene.seed
  classify::HazeSettings haze;
  int minAreaPx = 4;        // speckle below this many pixels is merged away
  double smoothingM = 60.0; // class weights ramp across borders over this width
  double landAboveM = 5.0;  // copy of sea.coast_height_m: the dark object is searched above it
};
using ClassifyOptions = ClassifySettings;

// [sea].
using CoastOptions = classify::SeaSettings;

struct TextureDef {
  std::string name;
  bool procedural = true;
  texturing::Procedural kind = texturing::Procedural::TerraRossa;
  std::filesystem::path path; // a user texture (PNG/JPEG)
  std::string pathAsWritten;
  double tileM = 4.0;                        // the texture repeats every tile_m metres
  std::array<double, 3> tint{1.0, 1.0, 1.0}; // multiplies the texture's colours
  weights::WeightSpec weights;
};

// [texturing], [[textures]].
struct TexturingSettings {
  std::string fileLabel;       // the scene file's name, for messages only
  std::uint64_t seed = 1;      // copy of scene.seed
  std::optional<double> cellM; // splat texel size; default a third of the DEM cell
  int textureSize = 512;       // procedural texture pixels (a power of two)
  int fallback = 0;            // texture index where no texture has weight
  double imageBlend =
      0.0; // colour map: share of the image's colour (de-lit, see delight) where it has data
  // Divide the acquisition sun's shading out of the image before it colours the
  // terrain (needs [image] acquired); off: the image as it is.
  bool delight = true;
  // Near detail textures scaled to the colour map's colour (1) or as they are (0).
  double detailTint = 1.0;
  std::optional<double> imageAcquiredS; // copy of image.acquired, seconds since 1970 UTC
  // Copy of image.surface_reflectance: the colour map takes the image as it is
  // (the haze correction is for the classes); else the haze-corrected image.
  bool imageSurfaceReflectance = false;
  std::size_t maxImagePixels = Limits{}.maxImagePixels; // copy of limits.max_image_pixels
  std::vector<TextureDef> textures;
};
using TextureOptions = TexturingSettings;

struct SpeciesSpec {
  scatter::SpeciesDef def;
  std::string
      model; // high cover: pine, oak, olive, arbutus, shrub, rock (default from name and kind)
  weights::WeightSpec weights;
  // planted = true: only planted in rows by [[crops]], never scattered (no
  // density_per_ha or weights needed).
  bool planted = false;
};

// [[crops]]: a crops class's plants in rows along each field's long axis
// (scatter/crop_rows.hpp).
struct CropRowSpec {
  std::string className, speciesName;
  int classIndex = -1, species = -1; // into the scene's classes and species
  double rowM = 7.0;                 // between rows
  double spacingM = 6.0;             // along a row
};

// [scatter], [[species]].
struct ScatterSettings {
  std::uint64_t seed = 1;           // copy of scene.seed
  std::optional<double> splatCellM; // copy of texturing.cell_m: the weight grid is the splat grid
  double seaLevelM = 0.5;           // copy of sea.sea_level_m: the surface cover grows on
  double regionM = 128.0;           // render regions (and terrain tiles are whole multiples)
  double grassCellM = 2.0;          // jittered grid cell
  double grassDensity = 1.0;        // scales grass weights (no-grass share below)
  bool survival = true;             // high cover: survival simulation (else collision scatter)
  double attemptsPerPlant = 4.0;
  int survivalIterations = 12;
  double survivalStart = 0.3; // the survival run starts from this share of the density
  // High cover on land the image shows built: this share of its weight is kept
  // (gardens, street trees); on water it keeps none. Applies in the coastal
  // band too, where the other class factors count as 1.
  double gardenShare = 0.1;
  std::size_t maxPlants = 20'000'000;
  std::vector<SpeciesSpec> species;
  std::vector<CropRowSpec> crops;
};
using ScatterOptions = ScatterSettings;

// [town]: buildings where the class map shows built land (stages/town.hpp).
struct TownOptions {
  bool enabled = true;              // with an image that has a built class
  std::uint64_t seed = 1;           // copy of scene.seed
  double streetM = 9;               // street width between blocks
  double blockLengthM = 76;         // along the streets
  double blockDepthM = 42;          // between two parallel streets: two rows of lots back to back
  double lotMinM = 9, lotMaxM = 18; // lot frontages
  double emptyLotShare = 0.12;      // lots left open: yards, gardens, squares
  double districtM = 360;           // each district's street grid takes its own heading
  std::array<double, 6> storeyWeights{0.12, 0.2, 0.22, 0.2, 0.14, 0.12}; // 1..6 storeys
  double storeyM = 3.1;
  double tiledRoofShare = 0.3; // terracotta hip roofs (more on low houses), else flat terraces
  double minOnBuilt = 0.9;     // a footprint's share that must lie on built pixels
  std::size_t maxBuildings = 2'000'000; // refuse a layout that would hold more
};

// [mesh].
struct MeshOptions {
  double errorM = 1.0;       // LOD 0 vertical error bound
  int lods = 4;              // bounds doubling
  double tileM = 1024.0;     // mesh.tile_m, default 8 x scatter.region_m
  bool keepShoreline = true; // shoreline points become vertices
  double seaLevelM = 0.5;    // copy of sea.sea_level_m: shoreline vertices sit at it
};

// [output].
struct OutputSettings {
  bool hillshade = true;
  // [output] scene_glb_meshopt: scene.glb's geometry compressed with
  // EXT_meshopt_compression, a required extension that Blender's, assimp's
  // and Unity's importers do not decode; off by default (the 3D Tiles keep it).
  bool sceneGlbMeshopt = false;
  // [output] scene_glb_plants: "instanced" (every plant, EXT_mesh_gpu_instancing:
  // three.js, Babylon.js, Cesium) or "nodes" (for importers without it, Blender 3.4
  // and assimp among them: at most scene_glb_plant_nodes plants and grass tufts as
  // plain nodes sharing their meshes, the town's boxes as plain meshes).
  bool sceneGlbPlainNodes = false;
  int sceneGlbPlantNodes = 20000;
  double plotWindowM = 300.0; // scatter.plot_window_m: the scatter_*.png window
};

// The moment whose sun lights the scene: [light] datetime, else the image's
// [image] acquired (its light is the one the image holds), else none (the
// renderer's fixed default sun).
struct LightSettings {
  std::optional<geo::UtcTime> imageAcquired;
  // [image] surface_reflectance: the product already has the air taken out
  // (e.g. Landsat Collection Level-2), so its colours are the ground's.
  bool imageSurfaceReflectance = false;
  std::optional<geo::UtcTime> datetime;
  const std::optional<geo::UtcTime>& moment() const { return datetime ? datetime : imageAcquired; }
  // The meteorological range at sea level (how far a dark hill still shows
  // against the sky): the aerosol of the renderer's air, its haze and sky.
  double visibilityKm = 40;
};

struct Scene {
  std::filesystem::path file; // the scene file, as given
  std::filesystem::path dir;  // its folder: relative paths start here
  std::string name;
  std::string preset = "mediterranean"; // [scene] preset (scene/preset.hpp)
  std::uint64_t seed = 1;
  GeoreferenceOptions georeference;
  ClassifyOptions classify;
  DemOptions dem;
  CoastOptions sea;
  TextureOptions texturing;
  ScatterOptions scatter;
  MeshOptions mesh;
  TownOptions town;
  OutputSettings output;
  LightSettings light;
  // [sea] reference_shoreline: a digitised shoreline (GeoJSON lines) the
  // report measures the coast against; changes no output but report.json.
  std::optional<std::filesystem::path> referenceShoreline;
  std::string referenceShorelineAsWritten;
};

// The stream seed of a named object (texture, species): independent of the
// object's position in the file.
std::uint64_t objectSeed(std::uint64_t sceneSeed, const std::string& name, std::uint64_t salt);

// Reads and validates a scene file. Every error is an InputError naming
// `file:line key.path` and what was expected.
Scene loadScene(const std::filesystem::path& file);

} // namespace macchia
