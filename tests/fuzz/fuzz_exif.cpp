// A photo's EXIF: any bytes as a JPEG (or TIFF) -> the camera tags, or a clear error.
#include "fuzz_support.hpp"
#include "io/exif.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const auto p =
      macchia::fuzz::writeScratch(data[0] & 1 ? "photo.tif" : "photo.jpg", data + 1, size - 1);
  macchia::fuzz::expectCleanAnswer([&] { (void)macchia::io::readExif(p.string()); });
  return 0;
}
