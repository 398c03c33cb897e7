#include "support/gltf_check.hpp"

#include <cstdio>
#include <gtest/gtest.h>

namespace macchia::test {

nlohmann::json validateGltf(const std::filesystem::path& file) {
  const std::filesystem::path script =
      std::filesystem::path(MACCHIA_SOURCE_DIR) / "tools/gltf-validator/validate.mjs";
  const std::filesystem::path module = std::filesystem::path(MACCHIA_SOURCE_DIR) /
                                       "tools/gltf-validator/node_modules/gltf-validator";
  if (!std::filesystem::exists(module)) {
    ADD_FAILURE() << "the Khronos glTF validator is not installed: run scripts/install-deps";
    return {{"errors", -1}};
  }
  const std::string cmd = "node '" + script.string() + "' '" + file.string() + "' 2>&1";
  FILE* p = ::popen(cmd.c_str(), "r");
  std::string out;
  char buf[4096];
  std::size_t n = 0;
  while (p && (n = std::fread(buf, 1, sizeof buf, p)) > 0)
    out.append(buf, n);
  if (p) ::pclose(p);
  try {
    return nlohmann::json::parse(out);
  } catch (const std::exception&) {
    ADD_FAILURE() << "glTF validator output: " << out;
    return {{"errors", -1}};
  }
}

} // namespace macchia::test
