#pragma once
// A JSON file a command of ours wrote, read back (plan.json, report.json, a
// task's record): a regular file of at most 1 GiB, parsed, or an InputError
// naming the file.
#include "geo/error.hpp"
#include "geo/files.hpp"

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

namespace macchia::io {

inline nlohmann::ordered_json readJsonFile(const std::filesystem::path& p, const char* what) {
  const std::string text = geo::readRegularFile(p.string(), 1u << 30, what);
  try {
    return nlohmann::ordered_json::parse(text);
  } catch (const std::exception& e) {
    throw InputError(p.string() + ": not JSON (" + e.what() + ")");
  }
}

} // namespace macchia::io
