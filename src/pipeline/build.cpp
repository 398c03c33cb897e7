#include "pipeline/build.hpp"

#include "io/output_bundle.hpp"
#include "pipeline/outputs.hpp"
#include "pipeline/report.hpp"
#include "stages/classification.hpp"
#include "stages/coastline.hpp"
#include "stages/georeference.hpp"

#include <chrono>
#include <nlohmann/json.hpp>

namespace macchia {

namespace {

class StageTimer {
public:
  StageTimer(std::vector<StageRun>& runs, std::string name)
      : runs_(runs)
      , name_(std::move(name)) {}
  ~StageTimer() {
    const double s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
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
  std::optional<Classification> classes;
  if (geo.image) {
    StageTimer t(result.stages, "classify");
    classes = classifyImage(scene, geo);
  }
  classify::Coast coast;
  {
    StageTimer t(result.stages, "coast");
    coast = reconstructCoastline(scene, geo, classes);
  }

  {
    StageTimer t(result.stages, "write");
    writeGeorefOutputs(bundle, scene, geo, coast);
    if (classes) writeClassOutputs(bundle, geo, *classes);
    writeCoastOutputs(bundle, geo, coast, classes);
  }

  nlohmann::ordered_json report = georefReport(scene, geo);
  if (classes) {
    report["classes"] = classesReport(*classes);
    report["haze"] = hazeReport(scene, *classes);
  }
  report["coast"] = coastReport(scene, coast);
  report["stages"] = stagesReport(result.stages);
  io::writeFileAtomic(bundle.path("report.json"), report.dump(2) + "\n");
  bundle.commit();
  result.files = bundle.files();
  return result;
}

} // namespace macchia
