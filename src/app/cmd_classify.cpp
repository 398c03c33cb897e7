// `macchia classify IMAGE --scene SCENE -o classes.png`: try class rules on an
// image without the rest of the pipeline.
#include "app/commands.hpp"
#include "geo/error.hpp"
#include "geo/raster_source.hpp"
#include "geo/rgb_image.hpp"
#include "pipeline/class_previews.hpp"
#include "pipeline/report.hpp"
#include "scene/scene.hpp"
#include "stages/classification.hpp"

#include <cstdio>
#include <nlohmann/json.hpp>

namespace macchia::app {

void addClassifyCommand(CLI::App& app, int& exitCode) {
  auto* cmd = app.add_subcommand(
      "classify", "Classify an image with a scene's class rules (haze correction, clean-up) and "
                  "write the class map with its legend; prints the share of each class");
  auto image = std::make_shared<std::string>();
  auto scenePath = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  auto noHaze = std::make_shared<bool>(false);
  auto json = std::make_shared<bool>(false);
  cmd->add_option("IMAGE", *image, "An RGB raster (any GDAL format; no georeferencing needed)")
      ->required();
  cmd->add_option("--scene", *scenePath, "Scene file whose [[classes]] and [classify] to use")
      ->required();
  cmd->add_option("-o,--output", *out, "Class map PNG with legend")->required();
  cmd->add_flag("--no-haze", *noHaze, "Skip the haze correction");
  cmd->add_flag("--json", *json, "Print the class shares as JSON");
  auto training = std::make_shared<std::string>();
  auto accuracyPng = std::make_shared<std::string>();
  cmd->add_option("--training", *training,
                  "Labelled points / polygons (GeoJSON, GeoPackage; property 'class'): trains "
                  "the forest (method = \"trained\") or measures the HSV rules, and prints "
                  "the accuracy; the image must be georeferenced");
  cmd->add_option("--accuracy-png", *accuracyPng,
                  "With labels: write the confusion matrices here (classes_accuracy.png)");
  cmd->callback([=, &exitCode] {
    // Both pictures are PNG: another name would get PNG bytes.
    auto png = [](const std::string& path, const char* option) {
      const std::string ext = std::filesystem::path(path).extension().string();
      if (ext != ".png" && ext != ".PNG")
        throw InputError(std::string("classify ") + option + ": " + path +
                         " must be a .png file name");
    };
    png(*out, "-o");
    if (!accuracyPng->empty()) png(*accuracyPng, "--accuracy-png");
    const Scene scene = loadScene(*scenePath);
    if (scene.classify.classes.classes.empty())
      throw InputError(*scenePath + ": no [[classes]] to classify with");
    ClassifySettings settings = scene.classify;
    if (*noHaze) settings.haze.enabled = false;
    if (!training->empty()) {
      settings.training = std::filesystem::path(*training);
      settings.trainingAsWritten = *training;
    }
    if (!accuracyPng->empty() && !settings.training)
      throw InputError("classify: --accuracy-png needs labels (--training or classify.training)");
    geo::SourceOptions o;
    o.what = "classify";
    // Plain pictures are fine here unless labels must fall on them.
    if (!settings.training) o.boundsLonLat = geo::LonLatBox{0, 0, 1, 1};
    const geo::RasterSource src = geo::RasterSource::open(*image, o);
    const std::vector<int> bands =
        scene.georeference.image ? scene.georeference.image->bands : std::vector<int>{1, 2, 3};
    for (int b : bands)
      if (b > src.bandCount())
        throw InputError("classify: expected an RGB image with at least 3 bands, but " + *image +
                         " has " + std::to_string(src.bandCount()));
    if (!src.isByte(bands[0]) &&
        !(scene.georeference.image && scene.georeference.image->valueRange))
      throw InputError("classify: " + *image + " is " + src.dataType(bands[0]) +
                       "; give image.value_range in the scene");
    const auto range = scene.georeference.image && scene.georeference.image->valueRange
                           ? *scene.georeference.image->valueRange
                           : std::array<double, 2>{0.0, 255.0};
    const geo::RgbImage img = geo::readNativeRgb(src, bands, range[0], range[1]);
    ClassifyContext context;
    context.weights = false;   // nothing here outputs them
    context.corrected = false; // nor the corrected image
    std::vector<std::pair<std::string, geo::Grid<float>>> extra;
    if (settings.training) {
      // The native grid's units are pixels (readNativeBands): labels map
      // through the image's own CRS and geotransform; blocks stay metres.
      const auto gt = src.geoTransform();
      const double h = src.height();
      context.toGrid = [&src, gt, h](const geo::LonLat& p) {
        const auto xy = src.fromLonLat(p.lon, p.lat);
        return geo::LocalXY{(xy[0] - gt[0]) / gt[1], h - (xy[1] - gt[3]) / gt[5]};
      };
      const double mpp = src.pixelSizeMeters()[0];
      if (!(mpp > 0)) throw InputError("classify: " + *image + " has no usable pixel size");
      settings.forest.blockM /= mpp;
      if (scene.georeference.image) {
        const auto& in = *scene.georeference.image;
        const auto extraGrids = geo::readNativeBands(src, in.extraBands);
        for (std::size_t i = 0; i < extraGrids.size(); ++i)
          extra.emplace_back(in.extraBandNames[i], extraGrids[i]);
        context.bands = &extra;
      }
    }
    Classification c = classifyRgb(settings, img.rgb, img.valid, nullptr, context);
    c.accuracy.blockM = scene.classify.forest.blockM;
    writeClassPreview(*out, c);
    if (!accuracyPng->empty()) writeAccuracyPreview(*accuracyPng, c);
    nlohmann::ordered_json j = nlohmann::ordered_json::object();
    for (std::size_t k = 0; k < c.classes.classes.size(); ++k)
      j[c.classes.classes[k].name] = c.fractions[k];
    if (*json) {
      if (c.accuracy.present()) {
        nlohmann::ordered_json all = {{"classes", j},
                                      {"accuracy", accuracyReport(c.accuracy, c.classes)}};
        j = std::move(all);
      }
      std::printf("%s\n", j.dump(2).c_str());
    } else {
      std::printf("%s: %zu valid pixels, haze removed R %.1f G %.1f B %.1f\n", image->c_str(),
                  img.validPixels, c.haze.haze[0], c.haze.haze[1], c.haze.haze[2]);
      for (std::size_t k = 0; k < c.classes.classes.size(); ++k)
        std::printf("  %-22s %-6s %6.2f %%\n", c.classes.classes[k].name.c_str(),
                    std::string(classify::coverName(c.classes.classes[k].cover)).c_str(),
                    100.0 * c.fractions[k]);
      if (c.accuracy.present()) {
        const auto cover = classify::coverConfusion(c.accuracy, c.classes);
        std::printf("accuracy (%s, %lld labelled pixels): %.1f %% of classes, %.1f %% of cover "
                    "types\n",
                    c.accuracy.method == "spatial_cv" ? "spatial cross-validation"
                                                      : "map vs labels",
                    static_cast<long long>(c.accuracy.samples()), 100.0 * c.accuracy.overall(),
                    100.0 * classify::overallOf(cover, classify::kCoverCount));
      }
      std::printf("wrote %s\n", out->c_str());
    }
    exitCode = 0;
  });
}

} // namespace macchia::app
