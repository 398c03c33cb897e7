#pragma once
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace macchia::classify {

// The fixed list of cover types a class maps to; later stages refer to these
// (a texture "on shrub", a species "on trees or shrub").
// Crops: fields, orchards, olive groves and vineyards (their plants in rows).
enum class Cover : std::uint8_t { Water, Sand, Bare, Rock, Grass, Shrub, Trees, Built, Crops };
inline constexpr int kCoverCount = 9;

std::string_view coverName(Cover c);
std::optional<Cover> coverFromName(std::string_view name);
std::vector<std::string> coverNames();
// Legend colour when a class gives none.
std::array<std::uint8_t, 3> defaultCoverColour(Cover c);

} // namespace macchia::classify
