#include "io/png_file.hpp"

#include "geo/error.hpp"
#include "geo/files.hpp"

#include <algorithm>
#include <csetjmp>
#include <cstdio>
#include <png.h>
#include <tbb/parallel_for.h>
#include <zlib.h>

namespace macchia::io {

namespace {
// libpng's "minimum sum of absolute differences" choice for one row
// (pngwutil.c, png_write_find_filter): bytes >= 128 count as negative, None
// is the first candidate and a later filter wins only with a smaller sum.
int chooseFilter(const std::uint8_t* row, const std::uint8_t* prev, std::size_t n, int bpp) {
  // A byte's cost: itself below 128, else its distance to 256.
  auto cost = [](std::uint8_t v) -> std::uint32_t {
    return std::min<std::uint32_t>(v, std::uint8_t(-v));
  };
  std::uint64_t none = 0, sub = 0, up = 0, avg = 0, paeth = 0;
  const std::size_t lead = std::min(n, std::size_t(bpp)); // no left neighbour
  for (std::size_t i = 0; i < lead; ++i) {
    none += cost(row[i]), sub += cost(row[i]);
    up += cost(std::uint8_t(row[i] - prev[i])), avg += cost(std::uint8_t(row[i] - prev[i] / 2));
    paeth += cost(std::uint8_t(row[i] - prev[i]));
  }
  // Branch-free, so the compiler vectorises it; per 16 K bytes into 32 bits.
  for (std::size_t i0 = lead; i0 < n; i0 += 16384) {
    std::uint32_t sNone = 0, sSub = 0, sUp = 0, sAvg = 0, sPaeth = 0;
    const std::size_t i1 = std::min(n, i0 + 16384);
    for (std::size_t i = i0; i < i1; ++i) {
      const int x = row[i], a = row[i - bpp], b = prev[i], c = prev[i - bpp];
      const int p = b - c, q = a - c;
      const int pa = p < 0 ? -p : p, pb = q < 0 ? -q : q, pc = p + q < 0 ? -(p + q) : p + q;
      const int predictor = (pa <= pb && pa <= pc) ? a : (pb <= pc) ? b : c;
      sNone += cost(std::uint8_t(x));
      sSub += cost(std::uint8_t(x - a));
      sUp += cost(std::uint8_t(x - b));
      sAvg += cost(std::uint8_t(x - ((a + b) >> 1)));
      sPaeth += cost(std::uint8_t(x - predictor));
    }
    none += sNone, sub += sSub, up += sUp, avg += sAvg, paeth += sPaeth;
  }
  int best = PNG_FILTER_NONE;
  std::uint64_t mins = none;
  if (sub < mins) mins = sub, best = PNG_FILTER_SUB;
  if (up < mins) mins = up, best = PNG_FILTER_UP;
  if (avg < mins) mins = avg, best = PNG_FILTER_AVG;
  if (paeth < mins) best = PNG_FILTER_PAETH;
  return best;
}

struct Writer {
  png_structp png = nullptr;
  png_infop info = nullptr;
  std::vector<std::uint8_t> bytes;
  char message[256] = "";
  ~Writer() {
    if (png) png_destroy_write_struct(&png, info ? &info : nullptr);
  }
};

void onError(png_structp png, png_const_charp msg) {
  auto* w = static_cast<Writer*>(png_get_error_ptr(png));
  std::snprintf(w->message, sizeof w->message, "%s", msg);
  std::longjmp(png_jmpbuf(png), 1);
}
void onWarning(png_structp, png_const_charp) {}
void onWrite(png_structp png, png_bytep data, size_t n) {
  auto* w = static_cast<Writer*>(png_get_io_ptr(png));
  w->bytes.insert(w->bytes.end(), data, data + n);
}
void onFlush(png_structp) {}

// Everything libpng does, with only plain data alive across its longjmp.
bool encode(Writer& w, int width, int height, int channels, const std::uint8_t* pixels,
            const std::uint8_t* filters) {
  if (setjmp(png_jmpbuf(w.png))) return false;
  static constexpr int kType[5] = {0, PNG_COLOR_TYPE_GRAY, PNG_COLOR_TYPE_GRAY_ALPHA,
                                   PNG_COLOR_TYPE_RGB, PNG_COLOR_TYPE_RGB_ALPHA};
  png_set_write_fn(w.png, &w, onWrite, onFlush);
  png_set_IHDR(w.png, w.info, png_uint_32(width), png_uint_32(height), 8, kType[channels],
               PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_set_oFFs(w.png, w.info, 0, 0, PNG_OFFSET_PIXEL);
  png_set_compression_level(w.png, 6);
  png_set_compression_strategy(w.png, Z_DEFAULT_STRATEGY); // libpng would pick Z_FILTERED
  png_write_info(w.png, w.info);
  const std::size_t stride = std::size_t(width) * std::size_t(channels);
  for (int r = 0; r < height; ++r) {
    // Row 0 with every filter allowed, so libpng keeps the buffers the
    // others need; after it each row gets the filter libpng would choose.
    if (filters && r > 0) png_set_filter(w.png, PNG_FILTER_TYPE_BASE, filters[r]);
    png_write_row(w.png, pixels + std::size_t(r) * stride);
  }
  png_write_end(w.png, nullptr);
  return true;
}
} // namespace

std::vector<std::uint8_t> encodePng(int width, int height, int channels,
                                    const std::uint8_t* pixels) {
  if (width < 1 || height < 1 || channels < 1 || channels > 4)
    throw OutputError("output: cannot encode a " + std::to_string(width) + " x " +
                      std::to_string(height) + " PNG of " + std::to_string(channels) + " channels");
  const std::size_t stride = std::size_t(width) * std::size_t(channels);
  // A single row or column: libpng drops the filters that need the other
  // dimension, so it chooses itself.
  std::vector<std::uint8_t> filters;
  if (width > 1 && height > 1) {
    filters.resize(std::size_t(height));
    tbb::parallel_for(1, height, [&](int r) {
      filters[std::size_t(r)] =
          std::uint8_t(chooseFilter(pixels + std::size_t(r) * stride,
                                    pixels + std::size_t(r - 1) * stride, stride, channels));
    });
  }
  Writer w;
  w.png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &w, onError, onWarning);
  if (w.png) w.info = png_create_info_struct(w.png);
  if (!w.png || !w.info) throw OutputError("output: cannot encode a PNG (out of memory)");
  if (!encode(w, width, height, channels, pixels, filters.empty() ? nullptr : filters.data()))
    throw OutputError(std::string("output: cannot encode a PNG (") + w.message + ")");
  return std::move(w.bytes);
}

void writePng(const std::string& path, int width, int height, int channels,
              const std::uint8_t* pixels) {
  const std::vector<std::uint8_t> bytes = encodePng(width, height, channels, pixels);
  geo::writeWholeFile(path, bytes.data(), bytes.size());
}

} // namespace macchia::io
