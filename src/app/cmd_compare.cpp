// `macchia compare SCENE_OR_DIR PHOTO -o DIR`: the scene from where a photo was taken.
#include "app/cli_options.hpp"
#include "app/commands.hpp"
#include "app/photo_compare.hpp"
#include "app/scene_or_bundle.hpp"
#include "geo/files.hpp"

#include <cstdio>
#include <nlohmann/json.hpp>

namespace macchia::app {

void addCompareCommand(CLI::App& app, int& exitCode) {
  auto* cmd = app.add_subcommand(
      "compare", "Render the view of a geotagged photo (camera from its EXIF, refined by "
                 "matching skylines) beside it and blended with it");
  auto input = std::make_shared<std::string>();
  auto photo = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  auto o = std::make_shared<bundle::CompareOptions>();
  auto sensor = std::make_shared<double>();
  auto noRefine = std::make_shared<bool>(false);
  cmd->add_option("SCENE_OR_DIR", *input, "A scene file (.toml) or a bundle built by macchia build")
      ->required();
  cmd->add_option("PHOTO", *photo, "The photo (JPEG or any image OpenImageIO reads)")->required();
  cmd->add_option("-o,--output", *out, "Output folder")->required();
  bundle::CameraRequest defaults;
  defaults.pitchDeg = 0;
  auto camera =
      std::make_shared<CameraOptions>(cmd, "compare", defaults, "(default: the EXIF GPS position)");
  auto* oSensor = cmd->add_option("--sensor-width", *sensor,
                                  "Sensor width, mm: with the EXIF focal length gives the field "
                                  "of view when there is no 35 mm equivalent");
  cmd->add_option("--declination", o->declinationDeg,
                  "Magnetic declination, degrees east: added to a magnetic GPSImgDirection");
  cmd->add_option("--search-heading", o->searchHeadingDeg,
                  "Skyline refinement: heading search per step, +- degrees");
  cmd->add_option("--search-pitch", o->searchPitchDeg,
                  "Skyline refinement: pitch search per step, +- degrees");
  cmd->add_option("--max-width", o->maxWidth, "Outputs at most this wide (0: the photo's width)");
  cmd->add_flag("--no-refine", *noRefine, "Keep the EXIF camera as it is");
  auto force = std::make_shared<bool>(false);
  cmd->add_flag("--force", *force,
                "Replace the output folder even when it is not a Macchia comparison");
  cmd->callback([=, &exitCode] {
    bundle::CompareOptions opt = *o;
    camera->applyTo(opt);
    if (*oSensor) opt.sensorWidthMm = *sensor;
    if (*noRefine) opt.iterations = 0;
    // The photo is checked before the (slow) bundle is loaded.
    geo::requireRegularFile(*photo, "compare: photo");
    const bundle::SceneBundle bundle = bundle::openBundle(bundleFor(*input));
    const app::CompareResult r = app::comparePhoto(bundle, *photo, opt, *out, *force);
    std::printf("camera: heading %.2f -> %.2f deg, pitch %.2f -> %.2f deg; skyline error %.2f -> "
                "%.2f px (%dx%d)\n",
                r.exifPose.headingDeg, r.refinedPose.headingDeg, r.exifPose.pitchDeg,
                r.refinedPose.pitchDeg, r.skylineBeforePx, r.skylineAfterPx, r.width, r.height);
    for (const auto& n : r.notes)
      std::printf("note: %s\n", n.c_str());
    std::printf("wrote %s/{render,side_by_side,blend}.png and compare.json\n", out->c_str());
    exitCode = 0;
  });
}

} // namespace macchia::app
