#pragma once
// A small GLB (binary glTF 2.0) writer: one buffer, 4-byte aligned views.
#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <ostream>
#include <string>
#include <vector>

namespace macchia::mesh {

inline constexpr int kFloat = 5126, kUint32 = 5125;
inline constexpr int kArrayBuffer = 34962, kElementArrayBuffer = 34963;

// A JSON array built as text, one element at a time (no object kept).
class JsonListText {
public:
  void add(const std::string& element) {
    text_ += text_.size() > 1 ? "," : "";
    text_ += element;
  }
  // The array's text; the list is empty afterwards.
  std::string take() {
    std::string out = std::move(text_);
    out += ']';
    text_ = "[";
    return out;
  }
  int push(const std::string& element) {
    add(element);
    return int(count_++);
  }

private:
  std::string text_ = "[";
  std::size_t count_ = 0;
};

class GlbBuilder {
public:
  using json = nlohmann::ordered_json;
  // Compress vertex attributes, instance attributes and triangle indices with
  // meshoptimizer (EXT_meshopt_compression, lossless: no filters). Their
  // bufferViews then live in a fallback buffer with no data (buffer 1), and the
  // extension is required: a viewer decodes them (three.js' MeshoptDecoder).
  bool meshopt = false;
  // Buffers after the binary chunk (buffer 0), e.g. {"uri": ..., "byteLength": ...}
  // shared by several files; not with `meshopt`.
  json externalBuffers = json::array();
  // Room for this many bytes of binary chunk, so large meshes are not copied
  // again each time it grows.
  void reserve(std::size_t bytes) { bin_.reserve(bytes); }
  // Appends bytes to the binary chunk (4-byte aligned) and returns a bufferView index.
  int view(const void* data, std::size_t bytes, int target) {
    while (bin_.size() % 4)
      bin_.push_back(0);
    const std::size_t offset = bin_.size();
    bin_.insert(bin_.end(), static_cast<const char*>(data), static_cast<const char*>(data) + bytes);
    json v = {{"buffer", 0}, {"byteOffset", offset}, {"byteLength", bytes}};
    if (target) v["target"] = target;
    return addView(v);
  }
  // A view whose bytes are streamed at write time (writeStreamed), after
  // every view() and in the order reserved: a large mesh is never held twice.
  // `bytes` must be a multiple of 4 (so no padding falls between them).
  int deferredView(std::size_t bytes, int target) {
    const std::size_t offset = (bin_.size() + 3) / 4 * 4 + deferredBytes_;
    deferredBytes_ += bytes;
    json v = {{"buffer", 0}, {"byteOffset", offset}, {"byteLength", bytes}};
    if (target) v["target"] = target;
    return addView(v);
  }
  // Like view(), for `count` elements of `stride` bytes (vertex or instance
  // attributes) or, with `indices`, uint32 triangle indices: compressed when
  // `meshopt` is set.
  int attributeView(const void* data, std::size_t count, std::size_t stride, int target);
  int indexView(const std::uint32_t* data, std::size_t count, std::size_t vertices);
  int accessor(int view, int componentType, std::size_t count, const char* type, json min = nullptr,
               json max = nullptr) {
    json a = {
        {"bufferView", view}, {"componentType", componentType}, {"count", count}, {"type", type}};
    if (!min.is_null()) a["min"] = min, a["max"] = max;
    if (textLists) return accessorText_.push(a.dump());
    accessors_.push_back(a);
    return int(accessors_.size() - 1);
  }
  // Keep views and accessors as their JSON text, not as objects (a terrain
  // of 80,000 meshes held ~0.5 GB of them); views() and accessors() are then
  // empty. The file's bytes are the same.
  bool textLists = false;
  // A list of the root given as text: `root[key]` must hold the string
  // `mark`, which the written JSON then shows as `text` (a JSON array); the
  // pieces are written one after the other, never joined into one string.
  void spliceList(std::string mark, std::string text) {
    splices_.emplace_back(std::move(mark), std::move(text));
  }
  json& views() { return views_; }
  json& accessors() { return accessors_; }
  std::vector<char>& bin() { return bin_; }
  // Sets buffers/bufferViews/accessors on root (moved there: once per builder)
  // and writes the GLB file.
  void write(const std::string& path, json& root);
  // The same with deferred views: `stream` writes their bytes, in order, to
  // the file after the stored ones (a count that differs is an OutputError).
  void writeStreamed(const std::string& path, json& root,
                     const std::function<void(std::ostream&)>& stream);

private:
  int compressedView(const std::vector<unsigned char>& encoded, std::size_t bytes,
                     std::size_t stride, std::size_t count, const char* mode, int target);
  std::vector<char> bin_;
  std::size_t fallbackBytes_ = 0; // the uncompressed size of the compressed views
  std::size_t deferredBytes_ = 0; // streamed after bin_ by writeStreamed
  int addView(json& v) {
    if (textLists) return viewText_.push(v.dump());
    views_.push_back(std::move(v));
    return int(views_.size() - 1);
  }
  JsonListText accessorText_, viewText_;
  std::vector<std::pair<std::string, std::string>> splices_;
  json views_ = json::array(), accessors_ = json::array();
};

} // namespace macchia::mesh
