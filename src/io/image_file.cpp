#include "io/image_file.hpp"

#include "geo/error.hpp"
#include "geo/files.hpp"
#include "io/png_file.hpp"

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>
#include <filesystem>
#include <opencv2/imgproc.hpp>

namespace macchia::io {

void writeImage(const std::string& path, int width, int height, int channels,
                const std::uint8_t* pixels) {
  // PNGs are encoded in memory and written with every write() checked (a full
  // disk must not leave a truncated PNG behind a successful build).
  if (path.size() >= 4 && path.compare(path.size() - 4, 4, ".png") == 0) {
    writePng(path, width, height, channels, pixels);
    return;
  }
  auto out = OIIO::ImageOutput::create(path);
  if (!out) throw InputError("output: no image writer for " + path + " (" + OIIO::geterror() + ")");
  OIIO::ImageSpec spec(width, height, channels, OIIO::TypeDesc::UINT8);
  // Our 4-channel images are data (splat weights) or straight alpha: OIIO must
  // not un-premultiply them on the way out.
  spec.attribute("oiio:UnassociatedAlpha", 1);
  // No timestamps or software tags: identical pixels give identical files.
  if (!out->open(path, spec) || !out->write_image(OIIO::TypeDesc::UINT8, pixels) || !out->close())
    throw OutputError("output: cannot write " + path + " (" + out->geterror() + ")");
}

void writeImage(const std::string& path, const Image8& image) {
  writeImage(path, image.width, image.height, image.channels, image.pixels.data());
}

std::vector<std::uint8_t> encodePng(const Image8& image) {
  return encodePng(image.width, image.height, image.channels, image.pixels.data());
}

namespace {
std::unique_ptr<OIIO::ImageInput> openInput(const std::string& path) {
  geo::requireRegularFile(path, "image");
  // Keep 4-channel pixels as stored (no premultiplication by alpha).
  OIIO::ImageSpec config;
  config.attribute("oiio:UnassociatedAlpha", 1);
  auto in = OIIO::ImageInput::open(path, &config);
  if (!in) throw InputError("image: cannot read " + path + " (" + OIIO::geterror() + ")");
  return in;
}
} // namespace

namespace {
// Pixels at most: a header claiming more is refused before any allocation.
constexpr double kMaxPixels = double(1u << 30);
void checkPixels(const OIIO::ImageSpec& spec, const std::string& path) {
  if (double(spec.width) * spec.height * std::max(1, spec.nchannels) > kMaxPixels)
    throw InputError("image: " + path + " claims " + std::to_string(spec.width) + " x " +
                     std::to_string(spec.height) + " pixels, over the limit of 2^30 values");
}
} // namespace

ImageSize imageSize(const std::string& path) {
  auto in = openInput(path);
  return {in->spec().width, in->spec().height};
}

Image8 readImage8(const std::string& path) {
  auto in = openInput(path);
  const OIIO::ImageSpec& spec = in->spec();
  checkPixels(spec, path);
  Image8 img{spec.width, spec.height, spec.nchannels, {}};
  img.pixels.resize(std::size_t(spec.width) * spec.height * spec.nchannels);
  if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::UINT8, img.pixels.data()))
    throw InputError("image: cannot decode " + path + " (" + in->geterror() + ")");
  return img;
}

Image16 readImage16(const std::string& path) {
  auto in = openInput(path);
  const OIIO::ImageSpec& spec = in->spec();
  if (spec.format != OIIO::TypeDesc::UINT16 && spec.format != OIIO::TypeDesc::UINT8)
    throw InputError("image: " + path + " is " + std::string(spec.format.c_str()) +
                     ", expected 8- or 16-bit integer pixels");
  checkPixels(spec, path);
  Image16 img{spec.width, spec.height, spec.nchannels, {}};
  img.pixels.resize(std::size_t(spec.width) * spec.height * spec.nchannels);
  if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::UINT16, img.pixels.data()))
    throw InputError("image: cannot decode " + path + " (" + in->geterror() + ")");
  return img;
}

Image8 shrinkImage(const Image8& image, int factor) {
  if (factor <= 1 || image.pixels.empty()) return image;
  const cv::Mat in(image.height, image.width, CV_8UC(image.channels),
                   const_cast<std::uint8_t*>(image.pixels.data()));
  const int w = (image.width + factor - 1) / factor, h = (image.height + factor - 1) / factor;
  // Padded to whole blocks (the edge pixels repeated): area resampling by a
  // whole factor is each block's mean.
  cv::Mat padded, out;
  cv::copyMakeBorder(in, padded, 0, h * factor - image.height, 0, w * factor - image.width,
                     cv::BORDER_REPLICATE);
  cv::resize(padded, out, cv::Size(w, h), 0, 0, cv::INTER_AREA);
  Image8 o{w, h, image.channels, {}};
  o.pixels.assign(out.data, out.data + std::size_t(w) * h * image.channels);
  return o;
}

} // namespace macchia::io
