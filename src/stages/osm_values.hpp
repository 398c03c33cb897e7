#pragma once
// OpenStreetMap's tag values as the stages read them: lengths with their
// units, plain numbers, lower-cased keywords.
#include <optional>
#include <string>
#include <string_view>

namespace macchia {

std::string lower(std::string_view s);
std::string_view trim(std::string_view s);
// A number at the start of `s` ("12", "12.5", "12,5"), and what follows it.
std::optional<double> leadingNumber(std::string_view s, std::string& rest);
// Lengths: metres ("12", "12 m", "12.5m"), feet ("40 ft", "40'"); none below 0.
std::optional<double> metres(const std::string& s);

} // namespace macchia
