#include "pipeline/build.hpp"

#include <chrono>
#include <nlohmann/json.hpp>

#include "geo/geotiff.hpp"
#include "geo/hillshade.hpp"
#include "io/image_file.hpp"
#include "io/output_bundle.hpp"
#include "pipeline/previews.hpp"
#include "pipeline/report.hpp"
#include "stages/georeference.hpp"

namespace macchia {

namespace {

class StageTimer {
public:
  StageTimer(std::vector<StageRun>& runs, std::string name) : runs_(runs), name_(std::move(name)) {}
  ~StageTimer() {
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    runs_.push_back({name_, s, false});
  }

private:
  std::vector<StageRun>& runs_;
  std::string name_;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

} // namespace

BuildResult buildScene(const Scene& scene, const std::filesystem::path& dir,
                       const BuildOptions& options) {
  BuildResult result;
  result.dir = dir;
  auto progressOf = [&](const std::string& stage) -> ProgressFn {
    if (!options.progress) return {};
    return [&options, stage](double f) { options.progress(stage, f); };
  };

  // Validation before any work: inputs open, overlap, limits.
  Georeferencer georeferencer(scene);
  io::OutputBundle bundle(dir);

  Georeferenced geo;
  {
    StageTimer t(result.stages, "georeference");
    geo = georeferencer.run(progressOf("georeference"));
  }

  {
    StageTimer t(result.stages, "write");
    geo::GeoTiffOptions demOpts;
    demOpts.description = "Macchia DEM in the local frame, metres above sea level";
    geo::writeGeoTiff(bundle.path("dem_local.tif"), {&geo.elevationM}, geo.frame, demOpts);
    geo::GeoTiffOptions slopeOpts;
    slopeOpts.description = "Macchia slope, degrees";
    geo::writeGeoTiff(bundle.path("slope.tif"), {&geo.terrain.slopeDeg}, geo.frame, slopeOpts);
    geo::GeoTiffOptions aspectOpts;
    aspectOpts.description = "Macchia aspect, degrees clockwise from grid north (NaN: flat)";
    aspectOpts.nodata = std::numeric_limits<double>::quiet_NaN();
    geo::writeGeoTiff(bundle.path("aspect.tif"), {&geo.terrain.aspectDeg}, geo.frame, aspectOpts);
    if (geo.image) {
      geo::Grid<std::uint8_t> r(geo.image->rgb.spec()), g(r.spec()), b(r.spec()), a(r.spec());
      for (std::size_t i = 0; i < r.values().size(); ++i) {
        const geo::Rgb8 v = geo.image->rgb.values()[i];
        r.values()[i] = v.r, g.values()[i] = v.g, b.values()[i] = v.b;
        a.values()[i] = geo.image->valid.values()[i] ? 255 : 0;
      }
      geo::GeoTiffOptions imgOpts;
      imgOpts.alpha = true;
      geo::writeGeoTiff(bundle.path("image_local.tif"), {&r, &g, &b, &a}, geo.frame, imgOpts);
      io::writeImage(bundle.path("image_local.png"), rgbImage(geo.image->rgb, &geo.image->valid));
    }
    if (scene.output.hillshade)
      io::writeImage(bundle.path("hillshade.png"),
                     reliefPreview(geo.elevationM, geo::hillshade(geo.elevationM), 0.0));
  }

  nlohmann::ordered_json report = georefReport(scene, geo);
  report["stages"] = stagesReport(result.stages);
  io::writeFileAtomic(bundle.path("report.json"), report.dump(2) + "\n");
  bundle.commit();
  result.files = bundle.files();
  return result;
}

} // namespace macchia
