#include "io/png_heightmap.hpp"

#include "geo/error.hpp"

#include <csetjmp>
#include <cstdio>
#include <filesystem>
#include <png.h>

namespace macchia::io {

namespace {
// libpng reports errors by longjmp: only this plain state lives across it,
// and the message is turned into an exception once libpng has returned.
struct Reader {
  png_structp png = nullptr;
  png_infop info = nullptr;
  std::FILE* file = nullptr;
  char message[256] = "";
  ~Reader() {
    if (png) png_destroy_read_struct(&png, info ? &info : nullptr, nullptr);
    if (file) std::fclose(file);
  }
};

void onError(png_structp png, png_const_charp msg) {
  auto* r = static_cast<Reader*>(png_get_error_ptr(png));
  std::snprintf(r->message, sizeof r->message, "%s", msg);
  std::longjmp(png_jmpbuf(png), 1);
}
void onWarning(png_structp, png_const_charp) {}

void open(Reader& r, const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (!fs::exists(st)) throw InputError("heightmap: file not found: " + path);
  if (!fs::is_regular_file(st))
    throw InputError("heightmap: " + path + " is not a regular file (a folder, FIFO or device)");
  r.file = std::fopen(path.c_str(), "rb");
  if (!r.file) throw InputError("heightmap: cannot open " + path);
  png_byte sig[8];
  if (std::fread(sig, 1, 8, r.file) != 8 || png_sig_cmp(sig, 0, 8) != 0)
    throw InputError("heightmap: " + path + " is not a PNG (bad signature)");
  r.png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &r, onError, onWarning);
  if (r.png) r.info = png_create_info_struct(r.png);
  if (!r.png || !r.info) throw InputError("heightmap: cannot read " + path + " (out of memory)");
}

// The header, with the transforms that give 8- or 16-bit samples (palette to
// RGB, low bit depths to 8, 16-bit to host order). False on a libpng error.
bool readHeader(Reader& r, png_uint_32& width, png_uint_32& height) {
  if (setjmp(png_jmpbuf(r.png))) return false;
  png_init_io(r.png, r.file);
  png_set_sig_bytes(r.png, 8);
  png_read_info(r.png, r.info);
  width = png_get_image_width(r.png, r.info);
  height = png_get_image_height(r.png, r.info);
  png_set_expand(r.png);
  if (png_get_bit_depth(r.png, r.info) == 16) png_set_swap(r.png);
  png_set_interlace_handling(r.png);
  png_read_update_info(r.png, r.info);
  return true;
}

bool readRows(Reader& r, png_bytepp rows) {
  if (setjmp(png_jmpbuf(r.png))) return false;
  png_read_image(r.png, rows);
  return true;
}

std::string failure(const Reader& r, const std::string& path) {
  return "heightmap: cannot decode " + path + " (" + r.message + ")";
}
} // namespace

PngHeightmap readPngHeightmap(const std::string& path, double maxValues) {
  Reader r;
  open(r, path);
  png_uint_32 w = 0, h = 0;
  if (!readHeader(r, w, h)) throw InputError(failure(r, path));
  if (double(w) * h > maxValues)
    throw InputError("heightmap: " + path + " is " + std::to_string(w) + " x " + std::to_string(h) +
                     " samples, over the limit of " + std::to_string(std::uint64_t(maxValues)));
  const int channels = png_get_channels(r.png, r.info);
  const int depth = png_get_bit_depth(r.png, r.info);
  const std::size_t rowBytes = png_get_rowbytes(r.png, r.info);
  PngHeightmap out{int(w), int(h), std::vector<std::uint16_t>(std::size_t(w) * h)};
  // 16-bit grey decodes straight into the result; anything else into a buffer.
  const bool direct = channels == 1 && depth == 16;
  std::vector<png_byte> buffer(direct ? 0 : rowBytes * h);
  std::vector<png_bytep> rows(h);
  for (png_uint_32 y = 0; y < h; ++y)
    rows[y] = direct ? reinterpret_cast<png_bytep>(out.values.data() + std::size_t(y) * w)
                     : buffer.data() + y * rowBytes;
  if (!readRows(r, rows.data())) throw InputError(failure(r, path));
  if (direct) return out;
  for (png_uint_32 y = 0; y < h; ++y) {
    const png_bytep row = rows[y];
    std::uint16_t* dst = out.values.data() + std::size_t(y) * w;
    if (depth == 16) {
      const auto* src = reinterpret_cast<const std::uint16_t*>(row);
      for (png_uint_32 x = 0; x < w; ++x)
        dst[x] = src[std::size_t(x) * channels];
    } else {
      for (png_uint_32 x = 0; x < w; ++x)
        dst[x] = std::uint16_t(row[std::size_t(x) * channels] * 257);
    }
  }
  return out;
}

} // namespace macchia::io
