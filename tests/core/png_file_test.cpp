// io::encodePng (libpng, filters chosen in parallel) must give exactly the
// bytes OpenImageIO's PNG writer gives, which it replaced: every channel
// count, noise and smooth pictures (all five filters win somewhere), single
// rows and columns, and a real map from the sample bundle.
#include "geo/error.hpp"
#include "io/image_file.hpp"
#include "io/png_file.hpp"
#include "support/test_support.hpp"

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>
#include <random>

using namespace macchia;

namespace {
std::vector<std::uint8_t> oiioPng(int w, int h, int channels, const std::uint8_t* pixels) {
  std::vector<unsigned char> bytes;
  OIIO::Filesystem::IOVecOutput proxy(bytes);
  auto out = OIIO::ImageOutput::create("png");
  OIIO::ImageSpec spec(w, h, channels, OIIO::TypeDesc::UINT8);
  spec.attribute("oiio:UnassociatedAlpha", 1);
  EXPECT_TRUE(out && out->set_ioproxy(&proxy) && out->open("memory.png", spec) &&
              out->write_image(OIIO::TypeDesc::UINT8, pixels) && out->close());
  return {bytes.begin(), bytes.end()};
}

// Noise, ramps, flat patches and curved gradients: each filter wins somewhere.
std::vector<std::uint8_t> picture(int w, int h, int channels, int kind, std::mt19937& rng) {
  std::vector<std::uint8_t> p(std::size_t(w) * h * channels);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int c = 0; c < channels; ++c) {
        std::uint8_t& v = p[(std::size_t(y) * w + x) * channels + c];
        switch (kind) {
        case 0:
          v = std::uint8_t(rng());
          break; // noise
        case 1:
          v = std::uint8_t(x * 3 + y * 5 + c * 40);
          break; // ramps
        case 2:
          v = std::uint8_t(((x / 7 + y / 5) % 3) * 90 + c);
          break; // flat patches
        default:
          v = std::uint8_t((x * x + y * 3) / (c + 1) + (rng() % 3));
          break;
        }
      }
  return p;
}
} // namespace

TEST(PngFile, encodesTheBytesOpenImageIoWrites) {
  std::mt19937 rng(3);
  int cases = 0;
  for (int channels : {1, 2, 3, 4})
    for (auto [w, h] : {std::pair{97, 61}, {1, 40}, {40, 1}, {1, 1}, {300, 9}})
      for (int kind = 0; kind < 4; ++kind) {
        SCOPED_TRACE(std::to_string(channels) + " ch " + std::to_string(w) + "x" +
                     std::to_string(h) + " kind " + std::to_string(kind));
        const auto p = picture(w, h, channels, kind, rng);
        EXPECT_EQ(io::encodePng(w, h, channels, p.data()), oiioPng(w, h, channels, p.data()));
        ++cases;
      }
  EXPECT_EQ(cases, 80);
  // Real maps: the sample bundle's class map, colour map and a splat map.
  for (const char* name : {"classes.png", "colormap.png", "splat_0.png", "hillshade.png"}) {
    SCOPED_TRACE(name);
    const io::Image8 img = io::readImage8((test::sampleBundle() / name).string());
    EXPECT_EQ(io::encodePng(img.width, img.height, img.channels, img.pixels.data()),
              oiioPng(img.width, img.height, img.channels, img.pixels.data()));
  }
}

TEST(PngFile, refusesImpossibleSizes) {
  const std::uint8_t px[4] = {};
  EXPECT_THROW(io::encodePng(0, 1, 3, px), OutputError);
  EXPECT_THROW(io::encodePng(1, 1, 5, px), OutputError);
}

// A merged island's maps past a GPU's largest texture are shrunk by a whole
// factor: each block's mean, the last partial blocks too, the channels apart.
TEST(PngFile, shrinkImageAveragesEachBlock) {
  io::Image8 img{5, 3, 2, std::vector<std::uint8_t>(5 * 3 * 2)};
  for (int y = 0; y < 3; ++y)
    for (int x = 0; x < 5; ++x) {
      img.at(x, y)[0] = std::uint8_t(x < 2 && y < 2 ? 100 : 20); // the first block: 100
      img.at(x, y)[1] = 200;
    }
  const io::Image8 s = io::shrinkImage(img, 2);
  ASSERT_EQ(s.width, 3);
  ASSERT_EQ(s.height, 2);
  ASSERT_EQ(s.channels, 2);
  EXPECT_EQ(s.at(0, 0)[0], 100);
  EXPECT_EQ(s.at(1, 0)[0], 20);
  EXPECT_EQ(s.at(2, 1)[0], 20); // a partial block (1 x 1)
  for (int y = 0; y < 2; ++y)
    for (int x = 0; x < 3; ++x)
      EXPECT_EQ(s.at(x, y)[1], 200);
  EXPECT_EQ(io::shrinkImage(img, 1).pixels, img.pixels);
}
