#include "classify/class_weights.hpp"
#include "classify/classifier.hpp"
#include "classify/cleanup.hpp"

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>
#include <random>
#include <set>

using namespace macchia;
using namespace macchia::classify;

namespace {
// An RGB colour with the given HSV (hue degrees, s and v 0..1), through OpenCV.
geo::Rgb8 fromHsv(double h, double s, double v) {
  cv::Mat hsv(1, 1, CV_32FC3, cv::Scalar(h, s, v)), rgb;
  cv::cvtColor(hsv, rgb, cv::COLOR_HSV2RGB);
  const cv::Vec3f c = rgb.at<cv::Vec3f>(0, 0);
  auto b = [](float x) { return std::uint8_t(std::lround(std::clamp(x, 0.f, 1.f) * 255)); };
  return {b(c[0]), b(c[1]), b(c[2])};
}

ClassSet testClasses() {
  ClassSet set;
  set.classes = {
      {"red", Cover::Built, {HsvBox{{340, 20}, {0.5, 1}, {0.3, 1}}}, {255, 0, 0}}, // wraps 0°
      {"sea", Cover::Water, {HsvBox{{190, 250}, {0.3, 1}, {0.1, 0.6}}}, {0, 0, 255}},
      {"green",
       Cover::Shrub,
       {HsvBox{{70, 140}, {0.3, 1}, {0.1, 1}}, HsvBox{{40, 70}, {0.8, 1}, {0.1, 0.3}}},
       {0, 255, 0}},
      {"rest", Cover::Bare, {}, {128, 128, 128}},
  };
  set.fallback = 3;
  return set;
}
} // namespace

TEST(Classifier, knownHsvPatchesClassifyExactlyIncludingHueWrapAtRed) {
  const Classifier c(testClasses());
  struct Probe {
    double h, s, v;
    int expected;
  };
  const Probe probes[] = {
      {350, 0.8, 0.8, 0}, {5, 0.8, 0.8, 0},   {0, 0.9, 0.5, 0},  // red on both sides of 0°
      {330, 0.8, 0.8, 3}, {30, 0.8, 0.8, 3},                     // just outside the wrap
      {220, 0.6, 0.3, 1}, {220, 0.6, 0.8, 3},                    // sea only when dark
      {100, 0.5, 0.5, 2}, {55, 0.9, 0.2, 2},  {55, 0.5, 0.2, 3}, // either green box
      {350, 0.2, 0.8, 3},                                        // red hue, too grey
  };
  for (const Probe& p : probes)
    EXPECT_EQ(int(c.classOf(fromHsv(p.h, p.s, p.v))), p.expected)
        << p.h << " " << p.s << " " << p.v;
}

TEST(Classifier, earlierClassesWinAndNodataIsNeverClassified) {
  ClassSet set = testClasses();
  set.classes.insert(
      set.classes.begin(),
      ClassDef{"any_bright", Cover::Sand, {HsvBox{{0, 360}, {0, 1}, {0.95, 1}}}, {}});
  set.fallback = 4;
  const Classifier c(set);
  EXPECT_EQ(int(c.classOf(fromHsv(5, 0.8, 1.0))), 0);
  geo::Grid<geo::Rgb8> img(geo::GridSpec{4, 1, 0, 1, 1}, fromHsv(100, 0.5, 0.5));
  geo::Grid<std::uint8_t> valid(img.spec(), 1);
  valid(2, 0) = 0;
  const auto m = c.classify(img, &valid, nullptr);
  EXPECT_EQ(int(m(0, 0)), 3);
  EXPECT_EQ(m(2, 0), kNoClass);
  const auto f = classFractions(m, 5);
  EXPECT_DOUBLE_EQ(f[3], 1.0); // nodata is not counted
}

TEST(Cleanup, speckleBelowTheMinimumAreaTakesItsSurroundingClass) {
  geo::Grid<std::uint8_t> m(geo::GridSpec{20, 20, 0, 20, 1}, 0);
  for (int r = 0; r < 20; ++r)
    for (int c = 10; c < 20; ++c)
      m(c, r) = 1;
  m(3, 3) = 1;             // a 1-pixel speck of 1 inside 0
  m(15, 15) = 0;           // and of 0 inside 1
  m(16, 4) = m(17, 4) = 2; // a 2-pixel patch of 2
  m(0, 19) = kNoClass;     // nodata stays
  for (int r = 8; r < 12; ++r)
    for (int c = 4; c < 7; ++c)
      m(c, r) = 2; // 12 pixels: kept
  const std::size_t changed = removeSpeckle(m, 3, 4);
  EXPECT_EQ(changed, 4u);
  EXPECT_EQ(m(3, 3), 0);
  EXPECT_EQ(m(15, 15), 1);
  EXPECT_EQ(m(16, 4), 1);
  EXPECT_EQ(m(17, 4), 1);
  EXPECT_EQ(m(5, 9), 2);
  EXPECT_EQ(m(0, 19), kNoClass);
}

TEST(ClassWeights, areOneInsideZeroOutsideAndRampAcrossTheBorder) {
  const geo::GridSpec s{200, 10, 0, 100, 10.0}; // 10 m pixels
  geo::Grid<std::uint8_t> m(s, 0);
  for (int r = 0; r < 10; ++r)
    for (int c = 100; c < 200; ++c)
      m(c, r) = 1;
  const ClassWeights w = classWeights(m, 2, 60.0);
  EXPECT_NEAR(w.perClass[1](20, 5), 0.0, 1e-4);
  EXPECT_NEAR(w.perClass[1](180, 5), 1.0, 1e-4);
  // The border lies between columns 99 and 100: weights cross 0.5 there and
  // go from 10 % to 90 % over ~60 m (6 pixels).
  EXPECT_NEAR(0.5 * (w.perClass[1](99, 5) + w.perClass[1](100, 5)), 0.5, 0.02);
  int rampPx = 0;
  for (int c = 0; c < 200; ++c)
    rampPx += (w.perClass[1](c, 5) > 0.1f && w.perClass[1](c, 5) < 0.9f);
  EXPECT_GE(rampPx, 5);
  EXPECT_LE(rampPx, 7);
  for (int c = 0; c < 200; ++c)
    EXPECT_NEAR(w.perClass[0](c, 5) + w.perClass[1](c, 5), 1.0, 1e-5);
}

TEST(ClassWeights, nodataNeitherDilutesNorCountsForAClass) {
  const geo::GridSpec s{60, 1, 0, 1, 10.0};
  geo::Grid<std::uint8_t> m(s, 1);
  for (int c = 30; c < 60; ++c)
    m(c, 0) = kNoClass;
  const ClassWeights w = classWeights(m, 2, 60.0);
  EXPECT_NEAR(w.perClass[1](29, 0), 1.0, 1e-5); // no fading into nodata
  EXPECT_NEAR(w.perClass[1](59, 0), 0.0, 1e-6);
  EXPECT_NEAR(w.coverage(5, 0), 1.0, 1e-4);
  EXPECT_NEAR(w.coverage(59, 0), 0.0, 1e-4);
}

// The speckle pass labels all classes in one sweep over runs: its patches must
// be OpenCV's 8-connected components of each class, on a map with patches of
// every size, diagonal contacts and nodata.
TEST(Speckle, findsExactlyOpenCvsSmallComponentsOfEachClass) {
  const int w = 331, h = 277, classes = 4, minArea = 23;
  geo::Grid<std::uint8_t> m(geo::GridSpec{w, h, 0, double(h), 1.0}, 0);
  std::uint32_t state = 12345;
  auto next = [&state] { return state = state * 1664525u + 1013904223u; };
  for (int r = 0; r < h; ++r)
    for (int c = 0; c < w; ++c) {
      // Smooth bands of classes with noise: patches from 1 pixel to thousands.
      const int base = ((c / 17 + r / 13) + (c * r / 97) % 3) % classes;
      const std::uint32_t n = next() >> 24;
      m(c, r) = std::uint8_t(n < 40 ? (base + 1 + n % 3) % classes : base);
      if (n > 250) m(c, r) = kNoClass;
    }
  // The reference: OpenCV's components, class by class.
  cv::Mat cls(h, w, CV_8U, m.values().data());
  cv::Mat small(h, w, CV_8U, cv::Scalar(0)), labels, stats, centroids, mask;
  std::size_t expected = 0;
  for (int k = 0; k < classes; ++k) {
    cv::compare(cls, cv::Scalar(k), mask, cv::CMP_EQ);
    cv::connectedComponentsWithStats(mask, labels, stats, centroids, 8, CV_32S);
    for (int r = 0; r < h; ++r)
      for (int c = 0; c < w; ++c) {
        const int l = labels.at<int>(r, c);
        if (l > 0 && stats.at<int>(l, cv::CC_STAT_AREA) < minArea)
          small.at<std::uint8_t>(r, c) = 1, ++expected;
      }
  }
  ASSERT_GT(expected, 1000u);
  const geo::Grid<std::uint8_t> before = m;
  EXPECT_EQ(removeSpeckle(m, classes, minArea), expected);
  std::size_t keptChanged = 0, nodataFilled = 0;
  for (int r = 0; r < h; ++r)
    for (int c = 0; c < w; ++c) {
      if (!small.at<std::uint8_t>(r, c)) keptChanged += m(c, r) != before(c, r);
      nodataFilled += before(c, r) != kNoClass && m(c, r) == kNoClass;
    }
  EXPECT_EQ(keptChanged, 0u);
  EXPECT_EQ(nodataFilled, 0u);
}

// The two-level colour table must give every colour the class its HSV rules
// give: checked against the rules evaluated directly (OpenCV's float HSV) on
// random colours, the rules' edges and every grey, and the image path
// against classOf on random pixels (every byte position of the 8-pixel loop).
TEST(Classifier, twoLevelTableMatchesTheRulesForEveryKindOfColour) {
  ClassSet set;
  auto cls = [](const char* name, HsvBox box) {
    ClassDef c;
    c.name = name;
    c.boxes = {box};
    return c;
  };
  set.classes = {cls("water", {{170, 260}, {0.2, 1.0}, {0.0, 0.3}}),
                 cls("shadow", {{0, 360}, {0.0, 1.0}, {0.0, 0.12}}),
                 cls("red wrap", {{340, 20}, {0.3, 1.0}, {0.2, 1.0}}),
                 cls("thin", {{38, 55}, {0.35, 0.55}, {0.82, 1.0}}),
                 cls("pale", {{0, 360}, {0.0, 0.3}, {0.55, 1.0}}),
                 cls("rest", {{0, 0}, {2, 2}, {2, 2}})}; // matches nothing: the fallback
  set.fallback = 5;
  const Classifier c(set);
  auto direct = [&](std::uint8_t r, std::uint8_t g, std::uint8_t b) {
    cv::Mat px(1, 1, CV_32FC3, cv::Scalar(r / 255.f, g / 255.f, b / 255.f)), hsv;
    cv::cvtColor(px, hsv, cv::COLOR_RGB2HSV);
    const auto v = hsv.at<cv::Vec3f>(0, 0);
    for (std::size_t k = 0; k < set.classes.size(); ++k)
      for (const HsvBox& box : set.classes[k].boxes)
        if (box.contains(v[0], v[1], v[2])) return std::uint8_t(k);
    return std::uint8_t(set.fallback);
  };
  std::mt19937 rng(7);
  std::size_t wrong = 0, checked = 0;
  auto check = [&](std::uint8_t r, std::uint8_t g, std::uint8_t b) {
    wrong += c.classOf({r, g, b}) != direct(r, g, b);
    ++checked;
  };
  for (int i = 0; i < 200000; ++i)
    check(std::uint8_t(rng()), std::uint8_t(rng()), std::uint8_t(rng()));
  for (int v = 0; v < 256; ++v) // greys, and a walk along one cube edge per channel
    check(std::uint8_t(v), std::uint8_t(v), std::uint8_t(v)), check(std::uint8_t(v), 7, 200),
        check(31, std::uint8_t(v), 96), check(250, 128, std::uint8_t(v));
  EXPECT_EQ(wrong, 0u) << "of " << checked;
  const int w = 1003, h = 37; // not a multiple of 8: the tail loop too
  geo::Grid<geo::Rgb8> img(geo::GridSpec{w, h, 0, double(h), 1.0});
  for (auto& p : img.values())
    p = {std::uint8_t(rng()), std::uint8_t(rng()), std::uint8_t(rng())};
  const auto map = c.classify(img, nullptr, nullptr);
  std::size_t differ = 0;
  std::set<int> seen;
  for (std::size_t i = 0; i < map.values().size(); ++i) {
    differ += map.values()[i] != c.classOf(img.values()[i]);
    seen.insert(map.values()[i]);
  }
  EXPECT_EQ(differ, 0u);
  EXPECT_EQ(seen.size(), 6u); // every class and the fallback occur
}

// The AVX2 kernel (where the CPU has it) must give the portable kernel's
// classes for every row width (its 8-pixel blocks and the tails after them)
// and every haze table: saturating subtractions it applies itself, any other
// table falls back to the portable path.
TEST(Classifier, simdKernelGivesThePortableClassesForEveryWidthAndHaze) {
  const Classifier c(testClasses());
  std::mt19937 rng(11);
  std::vector<HazeCorrection> hazes(4, identityHaze());
  const std::array<std::array<int, 3>, 3> subtract{{{0, 0, 0}, {9, 17, 40}, {255, 1, 128}}};
  for (int k = 0; k < 3; ++k)
    for (int ch = 0; ch < 3; ++ch)
      for (int v = 0; v < 256; ++v)
        hazes[std::size_t(k)].table[std::size_t(ch)][std::size_t(v)] =
            std::uint8_t(std::max(v - subtract[std::size_t(k)][std::size_t(ch)], 0));
  for (int v = 0; v < 256; ++v) // a stretch, not a subtraction
    for (auto& t : hazes[3].table)
      t[std::size_t(v)] = std::uint8_t(std::min(255, v * 5 / 4));
  std::size_t differ = 0, pixels = 0;
  for (int w : {1, 2, 7, 8, 9, 10, 11, 17, 18, 19, 26, 33, 1003})
    for (const HazeCorrection& haze : hazes) {
      geo::Grid<geo::Rgb8> img(geo::GridSpec{w, 5, 0, 5.0, 1.0});
      for (auto& p : img.values())
        p = {std::uint8_t(rng()), std::uint8_t(rng()), std::uint8_t(rng())};
      geo::Grid<std::uint8_t> best(img.spec()), portable(img.spec());
      c.classifyInto(img, nullptr, &haze, best, Classifier::Kernel::best);
      c.classifyInto(img, nullptr, &haze, portable, Classifier::Kernel::portable);
      for (std::size_t i = 0; i < img.values().size(); ++i) {
        const geo::Rgb8 p = img.values()[i];
        const std::uint8_t expected =
            c.classOf({haze.table[0][p.r], haze.table[1][p.g], haze.table[2][p.b]});
        differ += best.values()[i] != expected || portable.values()[i] != expected;
        ++pixels;
      }
    }
  EXPECT_EQ(differ, 0u) << "of " << pixels << " pixels; AVX2 kernel "
                        << (Classifier::simdAvailable() ? "used" : "absent");
}
