#include "classify/cover.hpp"

namespace macchia::classify {

namespace {
struct Info {
  std::string_view name;
  std::array<std::uint8_t, 3> colour;
};
constexpr Info kCovers[kCoverCount] = {
    {"water", {30, 80, 160}},  {"sand", {230, 210, 150}}, {"bare", {190, 140, 100}},
    {"rock", {170, 170, 160}}, {"grass", {190, 200, 90}}, {"shrub", {90, 130, 50}},
    {"trees", {30, 90, 40}},   {"built", {200, 60, 60}},  {"crops", {200, 170, 60}}};
} // namespace

std::string_view coverName(Cover c) {
  return kCovers[int(c)].name;
}

std::optional<Cover> coverFromName(std::string_view name) {
  for (int i = 0; i < kCoverCount; ++i)
    if (kCovers[i].name == name) return Cover(i);
  return std::nullopt;
}

std::vector<std::string> coverNames() {
  std::vector<std::string> out;
  for (const Info& i : kCovers)
    out.emplace_back(i.name);
  return out;
}

std::array<std::uint8_t, 3> defaultCoverColour(Cover c) {
  return kCovers[int(c)].colour;
}

} // namespace macchia::classify
