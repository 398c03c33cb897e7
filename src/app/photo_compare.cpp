#include "app/photo_compare.hpp"

#include "bundle/camera_clearance.hpp"
#include "classify/sky.hpp"
#include "geo/error.hpp"
#include "io/exif.hpp"
#include "io/image_file.hpp"
#include "io/output_bundle.hpp"
#include "render/gl_context.hpp"
#include "render/gl_util.hpp"
#include "render/renderer.hpp"

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>

namespace macchia::app {

using namespace bundle;
using namespace render;

namespace {

geo::Grid<geo::Rgb8> toGrid(int w, int h, const std::uint8_t* rgb) {
  geo::Grid<geo::Rgb8> g(geo::GridSpec{w, h, 0, double(h), 1});
  std::memcpy(g.values().data(), rgb, std::size_t(w) * h * 3);
  return g;
}

// The photo at the working size (OpenImageIO's resize), RGB.
io::Image8 loadPhoto(const std::string& path, int w, int h) {
  OIIO::ImageBuf in(path);
  if (!in.read(0, 0, true, OIIO::TypeDesc::UINT8)) throw InputError("compare: cannot read " + path);
  OIIO::ImageBuf rgb = OIIO::ImageBufAlgo::channels(in, 3, {0, 1, 2});
  OIIO::ImageBuf out = OIIO::ImageBufAlgo::resize(rgb, "", 0.0f, OIIO::ROI(0, w, 0, h, 0, 1, 0, 3));
  io::Image8 img{w, h, 3, std::vector<std::uint8_t>(std::size_t(w) * h * 3)};
  out.get_pixels(OIIO::ROI(0, w, 0, h, 0, 1, 0, 3), OIIO::TypeDesc::UINT8, img.pixels.data());
  return img;
}

} // namespace

CompareResult comparePhoto(const SceneBundle& scene, const std::string& photo,
                           const CompareOptions& o, const std::string& outDir, bool force) {
  const io::PhotoExif exif = io::readExif(photo);
  CompareResult res;
  const CameraRequest req = cameraFromExif(scene, exif, o, photo, res.notes);
  res.exifPose = resolveCamera(scene, req);
  // A photo is taken in the open: an eye in a modelled bush is the model's doing.
  const bundle::Clearance clear = bundle::clearOfPlants(scene, res.exifPose.position);
  if (!clear.note.empty()) {
    res.exifPose.position = clear.position;
    res.notes.push_back(clear.note);
  }

  // Refine at a working size; the outputs are at the photo's size.
  const int outW = o.maxWidth > 0 ? std::min(exif.width, o.maxWidth) : exif.width;
  const int outH = std::max(8, int(std::lround(double(exif.height) * outW / exif.width)));
  const int w = std::min(outW, o.refineWidth),
            h = std::max(8, int(std::lround(double(exif.height) * w / exif.width)));
  const io::Image8 photoSmall = loadPhoto(photo, w, h);
  const std::vector<int> photoSky = classify::skyline(toGrid(w, h, photoSmall.pixels.data()));

  // The light of the moment the photo was taken, when its EXIF says it whole.
  std::optional<Lighting> light;
  if (!exif.dateTimeOriginal.empty()) {
    if (const auto t = geo::exifTime(exif.dateTimeOriginal, exif.offsetTimeOriginal)) {
      light = lightingAt(scene, *t);
      res.notes.push_back("sun of " + t->iso() + " (EXIF DateTimeOriginal " +
                          exif.dateTimeOriginal + " " + exif.offsetTimeOriginal + ")");
    } else {
      res.notes.push_back("EXIF DateTimeOriginal \"" + exif.dateTimeOriginal +
                          "\" without a usable OffsetTimeOriginal: the scene's own sun");
    }
  }
  res.sunAzimuthDeg = (light ? *light : sceneLighting(scene)).sunAzimuthDeg;
  res.sunElevationDeg = (light ? *light : sceneLighting(scene)).sunElevationDeg;
  OffscreenContext ctx;
  Renderer renderer(scene, light);
  auto renderAt = [&](const CameraPose& p, int rw, int rh) {
    RenderTarget target(rw, rh, 4);
    target.bind();
    renderer.draw(p, rw, rh);
    return target.readRgb();
  };
  // The render's skyline is exact: where its depth buffer holds geometry.
  auto skylineAt = [&](const CameraPose& p) {
    RenderTarget target(w, h, 4);
    target.bind();
    renderer.draw(p, w, h);
    return classify::skylineFromDepth(target.readDepth(), w, h, kSkyDepth);
  };
  CameraPose pose = res.exifPose;
  const double vfov = verticalFovRad(pose, double(w) / h) * 180 / M_PI;
  const int maxDx = int(std::ceil(o.searchHeadingDeg / pose.fovDeg * w)),
            maxDy = int(std::ceil(o.searchPitchDeg / vfov * h));
  std::vector<int> renderSky = skylineAt(pose);
  const auto first = classify::fitSkyline(photoSky, renderSky, h, 0, 0);
  res.skylineBeforePx = res.skylineAfterPx = first.unshiftedPx;
  res.skylineColumns = first.columns;
  for (int it = 0; it < o.iterations; ++it) {
    const auto fit = classify::fitSkyline(photoSky, renderSky, h, maxDx, maxDy);
    if (!std::isfinite(fit.errorPx)) {
      res.notes.push_back(
          "too little skyline in common (under a quarter of the columns) to refine the camera");
      break;
    }
    if (std::abs(fit.dx) < 1e-9 && std::abs(fit.dy) < 1e-9) break;
    // Photo content right of the render's: the photo looked further left; lower: it looked further
    // up.
    CameraPose next = pose;
    next.headingDeg -= fit.dx * pose.fovDeg / w;
    next.pitchDeg += fit.dy * vfov / h;
    std::vector<int> nextSky = skylineAt(next);
    const auto check = classify::fitSkyline(photoSky, nextSky, h, 0, 0);
    if (!(check.unshiftedPx < res.skylineAfterPx)) break; // no better: keep what we have
    pose = next;
    renderSky = std::move(nextSky);
    res.skylineAfterPx = check.unshiftedPx;
    res.skylineColumns = check.columns;
    ++res.iterationsUsed;
  }
  res.refinedPose = pose;
  res.width = outW, res.height = outH;
  const std::vector<std::uint8_t> rgb = renderAt(pose, outW, outH);
  const io::Image8 photoImg = loadPhoto(photo, outW, outH);
  const int W = outW, H = outH;

  io::OutputBundle bundle(outDir, "compare", force);
  io::writeImage(bundle.path("render.png"), W, H, 3, rgb.data());
  io::Image8 side{2 * W, H, 3, std::vector<std::uint8_t>(std::size_t(2 * W) * H * 3)},
      blend{W, H, 3, rgb};
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x)
      for (int c = 0; c < 3; ++c) {
        const std::size_t i = (std::size_t(y) * W + x) * 3 + std::size_t(c);
        side.at(x, y)[c] = photoImg.pixels[i];
        side.at(x + W, y)[c] = rgb[i];
        blend.pixels[i] = std::uint8_t((int(photoImg.pixels[i]) + int(rgb[i]) + 1) / 2);
      }
  io::writeImage(bundle.path("side_by_side.png"), side);
  io::writeImage(bundle.path("blend.png"), blend);
  auto poseJson = [&](const CameraPose& p) {
    const geo::LonLat ll = scene.frame.toLonLat(p.position.x, p.position.y);
    return nlohmann::ordered_json{{"lat", ll.lat},           {"lon", ll.lon},
                                  {"alt_m", p.position.z},   {"heading_deg", p.headingDeg},
                                  {"pitch_deg", p.pitchDeg}, {"fov_deg", p.fovDeg}};
  };
  nlohmann::ordered_json j = {
      {"photo", photo},
      {"size", {W, H}},
      {"refine_size", {w, h}},
      {"camera_exif", poseJson(res.exifPose)},
      {"camera_refined", poseJson(res.refinedPose)},
      {"skyline_error_px", {{"before", res.skylineBeforePx}, {"after", res.skylineAfterPx}}},
      {"skyline_columns", res.skylineColumns},
      {"refine_iterations", res.iterationsUsed},
      {"sun", {{"azimuth_deg", res.sunAzimuthDeg}, {"elevation_deg", res.sunElevationDeg}}},
      {"notes", res.notes}};
  io::writeFileAtomic(bundle.path("compare.json"), j.dump(2) + "\n");
  bundle.commit();
  return res;
}

} // namespace macchia::app
