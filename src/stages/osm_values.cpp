#include "stages/osm_values.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>

namespace macchia {

std::string lower(std::string_view s) {
  std::string out(s);
  for (char& c : out)
    c = char(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front())))
    s.remove_prefix(1);
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back())))
    s.remove_suffix(1);
  return s;
}

std::optional<double> leadingNumber(std::string_view s, std::string& rest) {
  std::string n(trim(s));
  std::replace(n.begin(), n.end(), ',', '.');
  char* end = nullptr;
  const double v = std::strtod(n.c_str(), &end);
  if (end == n.c_str() || !std::isfinite(v)) return std::nullopt;
  rest = std::string(trim(std::string_view(n).substr(std::size_t(end - n.c_str()))));
  return v;
}

std::optional<double> metres(const std::string& s) {
  std::string rest;
  const auto v = leadingNumber(s, rest);
  if (!v || *v < 0) return std::nullopt;
  const std::string unit = lower(rest);
  if (unit.empty() || unit == "m" || unit == "metre" || unit == "meter" || unit == "metres")
    return *v;
  if (unit == "ft" || unit == "'" || unit == "feet") return *v * 0.3048;
  return std::nullopt;
}

} // namespace macchia
