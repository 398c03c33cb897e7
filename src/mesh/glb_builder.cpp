#include "mesh/glb_builder.hpp"

#include "geo/error.hpp"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <meshoptimizer.h>

namespace macchia::mesh {

int GlbBuilder::compressedView(const std::vector<unsigned char>& encoded, std::size_t bytes,
                               std::size_t stride, std::size_t count, const char* mode,
                               int target) {
  while (bin_.size() % 4)
    bin_.push_back(0);
  const std::size_t offset = bin_.size();
  bin_.insert(bin_.end(), encoded.begin(), encoded.end());
  json v = {{"buffer", 1}, {"byteOffset", fallbackBytes_}, {"byteLength", bytes}};
  // byteStride belongs to vertex-attribute views only; the extension always has it.
  if (target == kArrayBuffer) v["byteStride"] = stride;
  if (target) v["target"] = target;
  v["extensions"] = {{"EXT_meshopt_compression",
                      {{"buffer", 0},
                       {"byteOffset", offset},
                       {"byteLength", encoded.size()},
                       {"byteStride", stride},
                       {"mode", mode},
                       {"count", count}}}};
  fallbackBytes_ += (bytes + 3) / 4 * 4;
  return addView(v);
}

int GlbBuilder::attributeView(const void* data, std::size_t count, std::size_t stride, int target) {
  // The extension's attribute mode takes strides that are multiples of 4, up to 256.
  if (!meshopt || count == 0 || stride % 4 || stride > 256)
    return view(data, count * stride, target);
  meshopt_encodeVertexVersion(0); // the version EXT_meshopt_compression specifies
  std::vector<unsigned char> enc(meshopt_encodeVertexBufferBound(count, stride));
  enc.resize(meshopt_encodeVertexBuffer(enc.data(), enc.size(), data, count, stride));
  return compressedView(enc, count * stride, stride, count, "ATTRIBUTES", target);
}

int GlbBuilder::indexView(const std::uint32_t* data, std::size_t count, std::size_t vertices) {
  if (!meshopt || count == 0 || count % 3) return view(data, count * 4, kElementArrayBuffer);
  meshopt_encodeIndexVersion(1);
  std::vector<unsigned char> enc(meshopt_encodeIndexBufferBound(count, vertices));
  enc.resize(meshopt_encodeIndexBuffer(enc.data(), enc.size(), data, count));
  return compressedView(enc, count * 4, 4, count, "TRIANGLES", kElementArrayBuffer);
}

void GlbBuilder::write(const std::string& path, json& root) {
  writeStreamed(path, root, nullptr);
}

void GlbBuilder::writeStreamed(const std::string& path, json& root,
                               const std::function<void(std::ostream&)>& stream) {
  while (bin_.size() % 4)
    bin_.push_back(0);
  const std::size_t binBytes = bin_.size() + deferredBytes_;
  if (textLists) {
    root["accessors"] = "@macchia:accessors@";
    root["bufferViews"] = "@macchia:bufferViews@";
    spliceList("@macchia:accessors@", accessorText_.take());
    spliceList("@macchia:bufferViews@", viewText_.take());
  } else {
    root["accessors"] = std::move(accessors_); // written once: no copy of a large list
    root["bufferViews"] = std::move(views_);
  }
  root["buffers"] = {{{"byteLength", binBytes}}};
  for (const auto& e : externalBuffers)
    root["buffers"].push_back(e);
  if (fallbackBytes_) {
    // The decoded views' home: no data, only its size.
    root["buffers"].push_back(
        {{"byteLength", fallbackBytes_},
         {"extensions", {{"EXT_meshopt_compression", {{"fallback", true}}}}}});
    for (const char* list : {"extensionsUsed", "extensionsRequired"}) {
      if (!root.contains(list)) root[list] = json::array();
      root[list].push_back("EXT_meshopt_compression");
    }
  }
  // The JSON chunk in pieces: the root's text around each marked list, and
  // the lists' own texts (on a large terrain, tens of MB each).
  const std::string text = root.dump();
  struct Piece {
    std::size_t at, length; // the quoted mark in `text`
    std::string* list;
  };
  std::vector<Piece> pieces;
  std::size_t jsonBytes = text.size();
  for (auto& [mark, list] : splices_) {
    const std::string quoted = "\"" + mark + "\"";
    const std::size_t at = text.find(quoted);
    if (at == std::string::npos) throw OutputError("output: " + path + ": no list marked " + mark);
    pieces.push_back({at, quoted.size(), &list});
    jsonBytes += list.size() - quoted.size();
  }
  std::sort(pieces.begin(), pieces.end(),
            [](const Piece& a, const Piece& b) { return a.at < b.at; });
  const std::size_t padding = (4 - jsonBytes % 4) % 4;
  jsonBytes += padding;
  const std::uint32_t total = 12 + 8 + std::uint32_t(jsonBytes) + 8 + std::uint32_t(binBytes);
  std::ofstream f(path, std::ios::binary);
  auto u32 = [&](std::uint32_t v) { f.write(reinterpret_cast<const char*>(&v), 4); };
  u32(0x46546C67); // "glTF"
  u32(2);
  u32(total);
  u32(std::uint32_t(jsonBytes));
  u32(0x4E4F534A); // "JSON"
  std::size_t from = 0;
  for (const Piece& p : pieces) {
    f.write(text.data() + from, std::streamsize(p.at - from));
    f.write(p.list->data(), std::streamsize(p.list->size()));
    *p.list = std::string();
    from = p.at + p.length;
  }
  f.write(text.data() + from, std::streamsize(text.size() - from));
  f.write("   ", std::streamsize(padding));
  u32(std::uint32_t(binBytes));
  u32(0x004E4942); // "BIN\0"
  f.write(bin_.data(), std::streamsize(bin_.size()));
  const std::streamoff start = f.tellp();
  if (stream) stream(f);
  if (f && std::size_t(f.tellp() - start) != deferredBytes_)
    throw OutputError("output: " + path + ": streamed " + std::to_string(f.tellp() - start) +
                      " bytes of mesh data, " + std::to_string(deferredBytes_) + " reserved");
  f.close(); // a full disk often shows only when the last buffer is flushed
  if (!f) throw OutputError("output: cannot write " + path + " (" + std::strerror(errno) + ")");
}

} // namespace macchia::mesh
