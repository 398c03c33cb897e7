#include "models/plant_textures.hpp"

#include "scatter/random.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

namespace macchia::models {

namespace {

constexpr int kN = kPlantTextureSize;

cv::Scalar rgba(std::array<std::uint8_t, 3> c, double k, double a = 255) {
  auto f = [k](std::uint8_t v) { return std::clamp(v * k, 0.0, 255.0); };
  return {f(c[0]), f(c[1]), f(c[2]), a};
}

std::array<std::uint8_t, 3> mix(std::array<std::uint8_t, 3> a, std::array<std::uint8_t, 3> b,
                                double t) {
  std::array<std::uint8_t, 3> o;
  for (int k = 0; k < 3; ++k)
    o[std::size_t(k)] =
        std::uint8_t(std::lround(a[std::size_t(k)] + (b[std::size_t(k)] - a[std::size_t(k)]) * t));
  return o;
}

io::Image8 toImage(const cv::Mat& m) {
  io::Image8 img{m.cols, m.rows, 4, {}};
  img.pixels.assign(m.datastart, m.dataend);
  return img;
}

// One leaf: an ellipse from `at` along `angle` (radians, image axes), with a
// paler midrib.
void leaf(cv::Mat& m, cv::Point2d at, double angle, double len, double wid, cv::Scalar c) {
  const cv::Point2d dir(std::cos(angle), std::sin(angle));
  const cv::Point2d mid = at + dir * (0.5 * len);
  cv::ellipse(m,
              cv::RotatedRect(mid, cv::Size2f(float(len), float(wid)), float(angle * 180 / M_PI)),
              c, cv::FILLED, cv::LINE_AA);
  const cv::Scalar rib(std::min(255.0, c[0] * 1.25 + 8), std::min(255.0, c[1] * 1.2 + 8),
                       std::min(255.0, c[2] * 1.2 + 6), 255);
  if (len >= 10) cv::line(m, at, at + dir * (0.85 * len), rib, 1, cv::LINE_AA);
}

// The twig up the card, gently curved, and points along it.
std::vector<cv::Point2d> twig(scatter::Pcg32& rng, double bend) {
  std::vector<cv::Point2d> pts;
  const double lean = rng.uniform(-0.12, 0.12);
  for (int i = 0; i <= 16; ++i) {
    const double t = i / 16.0;
    pts.emplace_back(kN * (0.5 + (lean + bend * (t - 0.5) * (t - 0.5)) * t),
                     (kN - 1) * (1.0 - 0.92 * t));
  }
  return pts;
}

void drawTwig(cv::Mat& m, const std::vector<cv::Point2d>& pts, cv::Scalar c, int width) {
  for (std::size_t i = 1; i < pts.size(); ++i)
    cv::line(m, pts[i - 1], pts[i], c,
             std::max(1, width - int(i * std::size_t(width) / pts.size())), cv::LINE_AA);
}

cv::Point2d along(const std::vector<cv::Point2d>& pts, double t) {
  const double f = std::clamp(t, 0.0, 1.0) * double(pts.size() - 1);
  const auto i = std::min(pts.size() - 2, std::size_t(f));
  return pts[i] + (pts[i + 1] - pts[i]) * (f - double(i));
}

double upAngle(const std::vector<cv::Point2d>& pts, double t) {
  const cv::Point2d d = along(pts, std::min(1.0, t + 0.05)) - along(pts, std::max(0.0, t - 0.05));
  return std::atan2(d.y, d.x);
}

// Smooth noise that tiles: seeded white noise repeated 3 x 3, blurred
// (sigmas in pixels across and along), the middle tile kept; scaled to a
// standard deviation of 0.5 (about [-1, 1]).
cv::Mat periodicNoise(std::uint64_t seed, double sigmaX, double sigmaY) {
  scatter::Pcg32 rng(seed, 29);
  cv::Mat white(kN, kN, CV_32F);
  for (int y = 0; y < kN; ++y)
    for (int x = 0; x < kN; ++x)
      white.at<float>(y, x) = float(rng.uniform(-1, 1));
  cv::Mat big, blurred;
  cv::repeat(white, 3, 3, big);
  cv::GaussianBlur(big, blurred, cv::Size(0, 0), sigmaX, sigmaY, cv::BORDER_REFLECT);
  cv::Mat out = blurred(cv::Rect(kN, kN, kN, kN)).clone();
  cv::Scalar mean, sd;
  cv::meanStdDev(out, mean, sd);
  out = (out - mean[0]) * (0.5 / std::max(1e-9, sd[0]));
  return out;
}

} // namespace

io::Image8 makeLeafTexture(const TextureStyle& s, std::uint64_t seed) {
  // Transparent pixels carry the leaf colour, so filtering and antialiased
  // edges never bleed black into the foliage.
  cv::Mat m(kN, kN, CV_8UC4, rgba(s.leafColour, 1.0, 0));
  scatter::Pcg32 rng(seed, 21);
  const cv::Scalar bark = rgba(s.barkColour, 0.8);
  auto leafColour = [&] {
    const double t = rng.uniform(), k = rng.uniform(0.82, 1.12);
    return rgba(mix(s.leafColour, s.leafColour2, t), k);
  };
  const double L = s.leafLengthPx, W = s.leafWidthPx;
  switch (s.leaf) {
  case LeafStyle::Needles: { // pine: tufts of long needles along a twig
    const auto pts = twig(rng, rng.uniform(-0.3, 0.3));
    drawTwig(m, pts, bark, 3);
    for (int tuft = 0; tuft < 9; ++tuft) {
      const double t = 0.2 + 0.8 * (tuft + rng.uniform(0, 0.6)) / 9.0;
      const cv::Point2d at = along(pts, t);
      const double up = upAngle(pts, t);
      for (int k = 0; k < 34; ++k) {
        const double a = up + rng.uniform(-1.4, 1.4) * (0.6 + 0.4 * (1 - t));
        const double len = L * rng.uniform(0.7, 1.2);
        cv::line(m, at, at + cv::Point2d(std::cos(a), std::sin(a)) * len, leafColour(), 1,
                 cv::LINE_AA);
      }
    }
    break;
  }
  case LeafStyle::Scales: { // cypress: flat sprays of scale-leaved twiglets
    const auto pts = twig(rng, 0.0);
    for (int i = 0; i < 9; ++i) {
      const double t = 0.15 + 0.85 * i / 9.0;
      const cv::Point2d at = along(pts, t);
      const double up = upAngle(pts, t);
      for (int side = -1; side <= 1; side += 2) {
        const double a = up + side * rng.uniform(0.35, 0.7);
        const double len = L * (1.2 - 0.6 * t) * rng.uniform(0.8, 1.2);
        const cv::Point2d end = at + cv::Point2d(std::cos(a), std::sin(a)) * len;
        cv::line(m, at, end, leafColour(), int(std::lround(W)), cv::LINE_AA);
        const cv::Point2d mid = at + (end - at) * 0.55;
        const double b = a + side * 0.5;
        cv::line(m, mid, mid + cv::Point2d(std::cos(b), std::sin(b)) * (0.5 * len), leafColour(),
                 std::max(1, int(std::lround(W * 0.7))), cv::LINE_AA);
      }
    }
    drawTwig(m, pts, leafColour(), int(std::lround(W)) + 1);
    break;
  }
  case LeafStyle::Pinnate: { // mastic: compound leaves, paired leaflets on a rachis
    const auto pts = twig(rng, rng.uniform(-0.4, 0.4));
    drawTwig(m, pts, bark, 2);
    for (int i = 0; i < 6; ++i) {
      const double t = 0.2 + 0.8 * (i + 0.5) / 6.0;
      const cv::Point2d at = along(pts, t);
      const double a = upAngle(pts, t) + (i % 2 ? 1 : -1) * rng.uniform(0.5, 0.9);
      const cv::Point2d dir(std::cos(a), std::sin(a));
      const double rachis = 5.2 * L * rng.uniform(0.8, 1.1);
      cv::line(m, at, at + dir * rachis, rgba(s.leafColour, 0.8), 1, cv::LINE_AA);
      for (int p = 0; p < 5; ++p) {
        const cv::Point2d on = at + dir * (rachis * (0.2 + 0.8 * p / 4.5));
        for (int side = -1; side <= 1; side += 2)
          leaf(m, on, a + side * 1.1, L, W, leafColour());
      }
    }
    break;
  }
  case LeafStyle::Broad:
  case LeafStyle::Narrow:
  case LeafStyle::Small: { // simple leaves, alternate or opposite along twiglets
    const auto pts = twig(rng, rng.uniform(-0.4, 0.4));
    drawTwig(m, pts, bark, 3);
    const int sprigs = 5;
    std::vector<std::vector<cv::Point2d>> stems{pts};
    for (int k = 0; k < sprigs; ++k) { // side twiglets
      const double t = 0.2 + 0.7 * (k + rng.uniform(0.2, 0.8)) / sprigs;
      const cv::Point2d at = along(pts, t);
      const double a = upAngle(pts, t) + (k % 2 ? 1 : -1) * rng.uniform(0.6, 1.0);
      std::vector<cv::Point2d> sprig;
      const double len = kN * rng.uniform(0.34, 0.48);
      for (int i = 0; i <= 8; ++i)
        sprig.push_back(at + cv::Point2d(std::cos(a), std::sin(a)) * (len * i / 8.0));
      drawTwig(m, sprig, bark, 2);
      stems.push_back(sprig);
    }
    const int perStem = int(std::lround(std::clamp(kN * 0.9 / L, 6.0, 14.0)));
    for (const auto& st : stems)
      for (int i = 0; i < perStem; ++i) {
        const double t = 0.15 + 0.85 * (i + rng.uniform(0.0, 0.5)) / perStem;
        const double a = upAngle(st, t) + (i % 2 ? 1 : -1) * rng.uniform(0.55, 1.0) *
                                              (s.leaf == LeafStyle::Narrow ? 0.7 : 1.0);
        // One draw a statement: the order of a call's arguments is unspecified,
        // and the textures must not depend on the compiler.
        const double len = L * rng.uniform(0.8, 1.15);
        const double wid = W * rng.uniform(0.85, 1.15);
        const cv::Scalar colour = leafColour();
        leaf(m, along(st, t), a, len, wid, colour);
      }
    break;
  }
  }
  if (s.dots[3] > 0) { // fruit or flowers, where the leaves are
    std::vector<cv::Point> opaque;
    for (int y = 0; y < kN; y += 3)
      for (int x = 0; x < kN; x += 3)
        if (m.at<cv::Vec4b>(y, x)[3] > 200 && y < kN * 3 / 4) opaque.emplace_back(x, y);
    const int n = opaque.empty() ? 0 : 2 + int(rng.next() % 3u);
    for (int k = 0; k < n; ++k) {
      const cv::Point at = opaque[rng.next() % std::uint32_t(opaque.size())];
      const double r = rng.uniform(2.0, 3.5);
      cv::circle(m, at, int(std::lround(r)),
                 cv::Scalar(s.dots[0], s.dots[1], s.dots[2], 255) * rng.uniform(0.85, 1.05),
                 cv::FILLED, cv::LINE_AA);
    }
  }
  return toImage(m);
}

io::Image8 makeBarkTexture(const TextureStyle& s, std::uint64_t seed) {
  // Two noise fields per style: the bark's broad variation and its cracks,
  // stretched along the stem where the bark is fissured or stringy.
  cv::Mat broad, crack;
  switch (s.bark) {
  case BarkStyle::Plates:
    broad = periodicNoise(seed, 7, 5), crack = periodicNoise(seed + 1, 5, 4);
    break;
  case BarkStyle::Fissured:
    broad = periodicNoise(seed, 6, 6), crack = periodicNoise(seed + 1, 3, 12);
    break;
  case BarkStyle::Smooth:
    broad = periodicNoise(seed, 10, 8), crack = periodicNoise(seed + 1, 2, 2);
    break;
  case BarkStyle::Fibrous:
    broad = periodicNoise(seed, 2, 18), crack = periodicNoise(seed + 1, 1.5, 10);
    break;
  }
  cv::Mat m(kN, kN, CV_8UC4);
  for (int y = 0; y < kN; ++y)
    for (int x = 0; x < kN; ++x) {
      const double b = broad.at<float>(y, x), c = 1.0 - std::abs(crack.at<float>(y, x));
      double k = 1.0;
      switch (s.bark) {
      case BarkStyle::Plates: // pine: reddish plates between dark fissures
        k = 0.95 + 0.18 * b - 0.55 * std::pow(std::clamp((c - 0.8) / 0.2, 0.0, 1.0), 1.5);
        break;
      case BarkStyle::Fissured: // oak, olive: long vertical fissures
        k = 0.98 + 0.1 * b - 0.5 * std::pow(std::clamp((c - 0.75) / 0.25, 0.0, 1.0), 1.3);
        break;
      case BarkStyle::Smooth: // strawberry tree: smooth, peeling in patches
        k = 0.95 + (b > 0.25 ? 0.18 : 0.0) + 0.05 * crack.at<float>(y, x);
        break;
      case BarkStyle::Fibrous: // cypress: thin stringy strips
        k = 0.92 + 0.2 * b - 0.2 * std::pow(std::abs(crack.at<float>(y, x)), 0.5);
        break;
      }
      const cv::Scalar col = rgba(s.barkColour, std::clamp(k, 0.3, 1.4));
      m.at<cv::Vec4b>(y, x) = cv::Vec4b(cv::saturate_cast<std::uint8_t>(col[0]),
                                        cv::saturate_cast<std::uint8_t>(col[1]),
                                        cv::saturate_cast<std::uint8_t>(col[2]), 255);
    }
  return toImage(m);
}

} // namespace macchia::models
