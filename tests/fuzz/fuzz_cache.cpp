// The stage-cache decoder: any bytes as a cached stage result decode or fail
// with an exception the cache treats as a miss, never a crash or a huge allocation.
#include "cache/stage_codec.hpp"
#include "scene/scene.hpp"

#include <cstdint>
#include <new>
#include <stdexcept>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const std::vector<char> bytes(data + 1, data + size);
  using namespace macchia;
  try {
    switch (data[0] % 6) {
    case 0:
      (void)cache::decodeGeoreferenced(bytes);
      break;
    case 1:
      (void)cache::decodeClassification(bytes, ClassifyOptions{});
      break;
    case 2:
      (void)cache::decodeCoast(bytes);
      break;
    case 3:
      (void)cache::decodeScattering(bytes);
      break;
    case 4:
      (void)cache::decodeMeshing(bytes);
      break;
    default:
      (void)cache::decodeTexturing(bytes);
      break;
    }
  } catch (const std::bad_alloc&) {
    throw; // a size field must never reach the allocator unchecked
  } catch (const std::length_error&) {
    throw;
  } catch (const std::exception&) {
    // a miss
  }
  return 0;
}
