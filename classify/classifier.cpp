#include "classify/classifier.hpp"

#include "classify/classifier_simd.hpp"
#include "geo/cpu_features.hpp"

#include <algorithm>
#include <cassert>
#include <cstring>
#include <opencv2/imgproc.hpp>
#include <optional>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

namespace macchia::classify {

bool HsvBox::contains(double h, double s, double v) const {
  const bool hueOk = hue.lo <= hue.hi ? (h >= hue.lo && h <= hue.hi) : (h >= hue.lo || h <= hue.hi);
  return hueOk && s >= sat.lo && s <= sat.hi && v >= val.lo && v <= val.hi;
}

Classifier::Classifier(const ClassSet& classes)
    : classes_(classes) {
  std::vector<std::uint8_t> lut(std::size_t(1) << 24);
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
      const std::uint32_t key = keyPart(0, std::uint32_t(r)) | keyPart(1, std::uint32_t(i >> 8)) |
                                keyPart(2, std::uint32_t(i & 255));
      lut[(key & 0xFFFF) << kCubeBits | key >> 16] = cls;
    }
  });
  // One row per class for its uniform cubes, one per mixed cube.
  constexpr std::size_t kRow = std::size_t(1) << kCubeBits, kCubes = (std::size_t(1) << 24) / kRow;
  top_.resize(kCubes);
  std::array<int, 256> classRow;
  classRow.fill(-1);
  for (std::size_t k = 0; k < kCubes; ++k) {
    const std::uint8_t* cube = lut.data() + k * kRow;
    const bool uniform =
        std::all_of(cube + 1, cube + kRow, [&](std::uint8_t v) { return v == cube[0]; });
    int& shared = classRow[cube[0]];
    if (uniform && shared >= 0) {
      top_[k] = std::uint16_t(shared);
      continue;
    }
    const std::size_t row = leaves_.size() / kRow;
    if (uniform) shared = int(row);
    top_[k] = std::uint16_t(row);
    leaves_.insert(leaves_.end(), cube, cube + kRow);
  }
}

geo::Grid<std::uint8_t> Classifier::classify(const geo::Grid<geo::Rgb8>& rgb,
                                             const geo::Grid<std::uint8_t>* valid,
                                             const HazeCorrection* haze) const {
  geo::Grid<std::uint8_t> out(rgb.spec());
  classifyInto(rgb, valid, haze, out);
  return out;
}

namespace {

// The per-channel amount a haze table subtracts, where it is a saturating
// subtraction (table[v] = max(v - k, 0)): the form the AVX2 kernel applies.
std::optional<std::array<std::uint8_t, 3>> saturatingSubtraction(const HazeCorrection* haze) {
  std::array<std::uint8_t, 3> k{0, 0, 0};
  if (!haze) return k;
  for (int ch = 0; ch < 3; ++ch) {
    const auto& t = haze->table[std::size_t(ch)];
    k[std::size_t(ch)] = std::uint8_t(255 - t[255]);
    for (int v = 0; v < 256; ++v)
      if (t[std::size_t(v)] != std::max(v - k[std::size_t(ch)], 0)) return std::nullopt;
  }
  return k;
}

} // namespace

bool Classifier::simdAvailable() {
  return geo::cpuHasAvx2();
}

void Classifier::classifyInto(const geo::Grid<geo::Rgb8>& rgb, const geo::Grid<std::uint8_t>* valid,
                              const HazeCorrection* haze, geo::Grid<std::uint8_t>& out,
                              Kernel kernel) const {
  assert(out.spec() == rgb.spec());
  // The haze correction folded into the key: one 256-entry table per channel
  // (3 KB, always in L1) gives each channel's key part.
  std::array<std::uint32_t, 3 * 256> partOf;
  for (int ch = 0; ch < 3; ++ch)
    for (int v = 0; v < 256; ++v)
      partOf[std::size_t(ch * 256 + v)] =
          keyPart(ch, haze ? std::uint32_t(haze->table[ch][v]) : std::uint32_t(v));
  const auto subtract =
      kernel == Kernel::best && geo::cpuHasAvx2() ? saturatingSubtraction(haze) : std::nullopt;
  const std::uint16_t* __restrict top = top_.data();
  const std::uint8_t* __restrict leaves = leaves_.data();
  const std::uint32_t* __restrict t = partOf.data();
  const int w = rgb.width();
  tbb::parallel_for(
      tbb::blocked_range<int>(0, rgb.height(), 16), [&](const tbb::blocked_range<int>& rows) {
        // Locals, and eight classes stored at once: stores through a byte pointer
        // would otherwise make the compiler reload every table pointer per pixel.
        const std::uint16_t* __restrict tp = top;
        const std::uint8_t* __restrict lv = leaves;
        const std::uint32_t* __restrict ct = t;
        auto find = [tp, lv, ct](std::uint32_t r, std::uint32_t g, std::uint32_t b) {
          const std::uint32_t key = ct[r] | ct[256 + g] | ct[512 + b];
          return lv[(std::uint32_t(tp[key & 0xFFFF]) << kCubeBits) | key >> 16];
        };
        auto cls = [find](std::uint64_t v, int at) {
          const auto byte = [v](int k) { return std::uint32_t(v >> (8 * k)) & 0xFF; };
          return std::uint64_t(find(byte(at), byte(at + 1), byte(at + 2)));
        };
        for (int r = rows.begin(); r < rows.end(); ++r) {
          const auto* in = reinterpret_cast<const std::uint8_t*>(rgb.row(r));
          std::uint8_t* dst = out.row(r);
          int c = subtract ? detail::classifyRowAvx2(in, w, *subtract, tp, lv, dst) : 0;
          in += 3 * c;
          // Eight pixels from three 64-bit loads (little endian): 24 bytes as
          // a, b, d; pixels 2 and 5 straddle two words.
          for (; c + 8 <= w; c += 8, in += 24) {
            std::uint64_t a, b, d;
            std::memcpy(&a, in, 8);
            std::memcpy(&b, in + 8, 8);
            std::memcpy(&d, in + 16, 8);
            const std::uint64_t ab = a >> 48 | b << 16, bd = b >> 56 | d << 8;
            const std::uint64_t eight = cls(a, 0) | cls(a, 3) << 8 | cls(ab, 0) << 16 |
                                        cls(b, 1) << 24 | cls(b, 4) << 32 | cls(bd, 0) << 40 |
                                        cls(d, 2) << 48 | cls(d, 5) << 56;
            std::memcpy(dst + c, &eight, 8);
          }
          for (; c < w; ++c, in += 3)
            dst[c] = find(in[0], in[1], in[2]);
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
