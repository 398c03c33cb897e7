#include "mesh/glb_builder.hpp"

#include "geo/error.hpp"

#include <cerrno>
#include <cstring>
#include <fstream>

namespace macchia::mesh {

void GlbBuilder::write(const std::string& path, json& root) {
  while (bin_.size() % 4)
    bin_.push_back(0);
  root["accessors"] = accessors_;
  root["bufferViews"] = views_;
  root["buffers"] = {{{"byteLength", bin_.size()}}};
  std::string text = root.dump();
  while (text.size() % 4)
    text.push_back(' ');
  const std::uint32_t total = 12 + 8 + std::uint32_t(text.size()) + 8 + std::uint32_t(bin_.size());
  std::ofstream f(path, std::ios::binary);
  auto u32 = [&](std::uint32_t v) { f.write(reinterpret_cast<const char*>(&v), 4); };
  u32(0x46546C67); // "glTF"
  u32(2);
  u32(total);
  u32(std::uint32_t(text.size()));
  u32(0x4E4F534A); // "JSON"
  f.write(text.data(), std::streamsize(text.size()));
  u32(std::uint32_t(bin_.size()));
  u32(0x004E4942); // "BIN\0"
  f.write(bin_.data(), std::streamsize(bin_.size()));
  f.close(); // a full disk often shows only when the last buffer is flushed
  if (!f) throw OutputError("output: cannot write " + path + " (" + std::strerror(errno) + ")");
}

} // namespace macchia::mesh
