#include "mesh/meshopt_glb.hpp"

#include "geo/error.hpp"

#include <cstdint>
#include <cstring>
#include <meshoptimizer.h>
#include <nlohmann/json.hpp>

namespace macchia::mesh {

std::vector<char> decodeMeshoptGlb(const std::vector<char>& glb, const std::string& what) {
  using json = nlohmann::ordered_json;
  auto u32 = [&](std::size_t at) {
    if (at + 4 > glb.size()) throw InputError(what + ": truncated GLB");
    std::uint32_t v;
    std::memcpy(&v, glb.data() + at, 4);
    return std::size_t(v);
  };
  if (u32(0) != 0x46546C67 || u32(4) != 2) throw InputError(what + ": not a glTF 2.0 GLB");
  const std::size_t jsonLen = u32(12);
  if (u32(16) != 0x4E4F534A || 20 + jsonLen > glb.size())
    throw InputError(what + ": GLB without its JSON chunk");
  json root;
  try {
    root = json::parse(glb.begin() + 20, glb.begin() + std::ptrdiff_t(20 + jsonLen));
  } catch (const json::exception& e) {
    throw InputError(what + ": its JSON does not parse (" + e.what() + ")");
  }
  const std::size_t binAt = 20 + jsonLen;
  std::size_t binLen = 0;
  if (binAt + 8 <= glb.size()) {
    binLen = u32(binAt);
    if (u32(binAt + 4) != 0x004E4942 || binAt + 8 + binLen > glb.size())
      throw InputError(what + ": broken BIN chunk");
  }
  const char* bin = glb.data() + binAt + 8;

  std::vector<char> out;
  try {
    for (auto& v : root.at("bufferViews")) {
      while (out.size() % 4)
        out.push_back(0);
      const std::size_t at = out.size();
      if (v.contains("extensions") && v["extensions"].contains("EXT_meshopt_compression")) {
        const json& e = v["extensions"]["EXT_meshopt_compression"];
        const std::size_t off = e.at("byteOffset").get<std::size_t>(),
                          len = e.at("byteLength").get<std::size_t>(),
                          stride = e.at("byteStride").get<std::size_t>(),
                          count = e.at("count").get<std::size_t>();
        const std::string mode = e.at("mode");
        if (e.value("buffer", 0) != 0 || off + len > binLen || stride == 0 || stride > 256 ||
            count > (std::size_t(1) << 31) / stride)
          throw InputError(what + ": a compressed view lies outside the BIN chunk");
        out.resize(at + count * stride);
        const auto* src = reinterpret_cast<const unsigned char*>(bin + off);
        const int rc = mode == "ATTRIBUTES"
                           ? meshopt_decodeVertexBuffer(out.data() + at, count, stride, src, len)
                       : mode == "TRIANGLES"
                           ? meshopt_decodeIndexBuffer(out.data() + at, count, stride, src, len)
                           : meshopt_decodeIndexSequence(out.data() + at, count, stride, src, len);
        if (rc != 0) throw InputError(what + ": a " + mode + " view does not decode");
        v.erase("extensions");
        v["byteLength"] = count * stride;
      } else {
        const std::size_t off = v.value("byteOffset", std::size_t(0)),
                          len = v.at("byteLength").get<std::size_t>();
        if (v.value("buffer", 0) != 0 || off + len > binLen)
          throw InputError(what + ": a view lies outside the BIN chunk");
        out.insert(out.end(), bin + off, bin + off + len);
      }
      v["buffer"] = 0;
      v["byteOffset"] = at;
    }
  } catch (const json::exception& e) {
    throw InputError(what + ": a bufferView lacks a key (" + e.what() + ")");
  }
  while (out.size() % 4)
    out.push_back(0);
  root["buffers"] = json::array({{{"byteLength", out.size()}}});
  for (const char* list : {"extensionsUsed", "extensionsRequired"}) {
    if (!root.contains(list)) continue;
    json kept = json::array();
    for (const auto& x : root[list])
      if (x != "EXT_meshopt_compression") kept.push_back(x);
    if (kept.empty())
      root.erase(list);
    else
      root[list] = kept;
  }
  std::string text = root.dump();
  while (text.size() % 4)
    text.push_back(' ');
  std::vector<char> twin;
  auto put = [&](std::uint32_t v) {
    const char* p = reinterpret_cast<const char*>(&v);
    twin.insert(twin.end(), p, p + 4);
  };
  put(0x46546C67);
  put(2);
  put(std::uint32_t(12 + 8 + text.size() + 8 + out.size()));
  put(std::uint32_t(text.size()));
  put(0x4E4F534A);
  twin.insert(twin.end(), text.begin(), text.end());
  put(std::uint32_t(out.size()));
  put(0x004E4942);
  twin.insert(twin.end(), out.begin(), out.end());
  return twin;
}

} // namespace macchia::mesh
