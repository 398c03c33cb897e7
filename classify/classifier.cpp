#include "classify/classifier.hpp"

#include <cassert>
#include <cstring>
#include <opencv2/imgproc.hpp>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

namespace macchia::classify {

bool HsvBox::contains(double h, double s, double v) const {
  const bool hueOk = hue.lo <= hue.hi ? (h >= hue.lo && h <= hue.hi) : (h >= hue.lo || h <= hue.hi);
  return hueOk && s >= sat.lo && s <= sat.hi && v >= val.lo && v <= val.hi;
}

Classifier::Classifier(const ClassSet& classes)
    : classes_(classes)
    , lut_(std::size_t(1) << 24) {
  // One row of 65536 colours per red value: 768 KB of floats at a time.
  tbb::parallel_for(0, 256, [&](int r) {
    cv::Mat rgb(1, 65536, CV_32FC3), hsv;
    auto* p = rgb.ptr<cv::Vec3f>(0);
    for (int g = 0; g < 256; ++g)
      for (int b = 0; b < 256; ++b)
        p[g * 256 + b] = cv::Vec3f(r / 255.f, g / 255.f, b / 255.f);
    cv::cvtColor(rgb, hsv, cv::COLOR_RGB2HSV); // H 0..360, S and V 0..1 for float input
    const auto* q = hsv.ptr<cv::Vec3f>(0);
    for (int i = 0; i < 65536; ++i) {
      std::uint8_t cls = std::uint8_t(classes_.fallback);
      for (std::size_t k = 0; k < classes_.classes.size(); ++k) {
        bool hit = false;
        for (const HsvBox& box : classes_.classes[k].boxes)
          if (box.contains(q[i][0], q[i][1], q[i][2])) {
            hit = true;
            break;
          }
        if (hit) {
          cls = std::uint8_t(k);
          break;
        }
      }
      lut_[index(std::uint32_t(r), std::uint32_t(i >> 8), std::uint32_t(i & 255))] = cls;
    }
  });
}

geo::Grid<std::uint8_t> Classifier::classify(const geo::Grid<geo::Rgb8>& rgb,
                                             const geo::Grid<std::uint8_t>* valid,
                                             const HazeCorrection* haze) const {
  geo::Grid<std::uint8_t> out(rgb.spec());
  classifyInto(rgb, valid, haze, out);
  return out;
}

void Classifier::classifyInto(const geo::Grid<geo::Rgb8>& rgb, const geo::Grid<std::uint8_t>* valid,
                              const HazeCorrection* haze, geo::Grid<std::uint8_t>& out) const {
  assert(out.spec() == rgb.spec());
  // The haze correction folded into the table index: red and green (adjacent
  // bytes) index one 64 K table, blue a small one.
  std::vector<std::uint32_t> rg(65536);
  std::array<std::uint32_t, 256> bl;
  auto t = [haze](int ch, int v) {
    return haze ? std::uint32_t(haze->table[ch][v]) : std::uint32_t(v);
  };
  for (int g = 0; g < 256; ++g)
    for (int r = 0; r < 256; ++r)
      rg[std::size_t(g) << 8 | r] = spread(t(0, r)) << 2 | spread(t(1, g)) << 1;
  for (int v = 0; v < 256; ++v)
    bl[v] = spread(t(2, v));
  const int w = rgb.width();
  const std::uint8_t* lut = lut_.data();
  const std::uint32_t* rgt = rg.data();
  tbb::parallel_for(tbb::blocked_range<int>(0, rgb.height(), 16),
                    [&](const tbb::blocked_range<int>& rows) {
                      for (int r = rows.begin(); r < rows.end(); ++r) {
                        const auto* in = reinterpret_cast<const std::uint8_t*>(rgb.row(r));
                        std::uint8_t* dst = out.row(r);
                        int c = 0;
                        // Eight pixels from three 64-bit loads (little endian), so each pixel
                        // costs its three table lookups and little else.
                        for (; c + 8 <= w; c += 8, in += 24) {
                          std::uint64_t a, b, d;
                          std::memcpy(&a, in, 8);
                          std::memcpy(&b, in + 8, 8);
                          std::memcpy(&d, in + 16, 8);
                          auto px = [&](int k, std::uint32_t redGreen, std::uint32_t blue) {
                            dst[c + k] = lut[rgt[redGreen] | bl[blue]];
                          };
                          px(0, std::uint32_t(a & 0xFFFF), std::uint32_t(a >> 16) & 0xFF);
                          px(1, std::uint32_t(a >> 24) & 0xFFFF, std::uint32_t(a >> 40) & 0xFF);
                          px(2, std::uint32_t(a >> 48), std::uint32_t(b) & 0xFF);
                          px(3, std::uint32_t(b >> 8) & 0xFFFF, std::uint32_t(b >> 24) & 0xFF);
                          px(4, std::uint32_t(b >> 32) & 0xFFFF, std::uint32_t(b >> 48) & 0xFF);
                          px(5, std::uint32_t(b >> 56) | (std::uint32_t(d) & 0xFF) << 8,
                             std::uint32_t(d >> 8) & 0xFF);
                          px(6, std::uint32_t(d >> 16) & 0xFFFF, std::uint32_t(d >> 32) & 0xFF);
                          px(7, std::uint32_t(d >> 40) & 0xFFFF, std::uint32_t(d >> 56));
                        }
                        for (; c < w; ++c, in += 3) {
                          std::uint16_t redGreen;
                          std::memcpy(&redGreen, in, 2); // little endian: red low, green high
                          dst[c] = lut[rgt[redGreen] | bl[in[2]]];
                        }
                        if (valid) {
                          const std::uint8_t* ok = valid->row(r);
                          for (int k = 0; k < w; ++k)
                            if (!ok[k]) dst[k] = kNoClass;
                        }
                      }
                    });
}

std::vector<double> classFractions(const geo::Grid<std::uint8_t>& classMap, int classCount) {
  std::vector<std::size_t> n(std::size_t(classCount), 0);
  std::size_t total = 0;
  for (std::uint8_t v : classMap.values())
    if (v != kNoClass) ++n[v], ++total;
  std::vector<double> f(std::size_t(classCount), 0.0);
  for (int k = 0; k < classCount; ++k)
    f[k] = total ? double(n[k]) / double(total) : 0.0;
  return f;
}

} // namespace macchia::classify
