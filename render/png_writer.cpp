#include "render/png_writer.hpp"

#include <png.h>

#include <csetjmp>
#include <cstdio>
#include <vector>

#include "core/error.hpp"
#include "io/atomic_file.hpp"
#include "render/render_error.hpp"

namespace sightline::render {
namespace {

struct PngSink {
  std::string bytes;
  bool failed = false;
  char message[256] = {};
};

void append_bytes(png_structp png, png_bytep data, png_size_t length) {
  auto* sink = static_cast<PngSink*>(png_get_io_ptr(png));
  try {
    sink->bytes.append(reinterpret_cast<const char*>(data), length);
  } catch (...) {
    // No C++ exception may cross libpng's C frames: report through libpng's own error path.
    png_error(png, "out of memory");
  }
}

void flush_nothing(png_structp) {}

void on_png_error(png_structp png, png_const_charp message) {
  auto* sink = static_cast<PngSink*>(png_get_error_ptr(png));
  sink->failed = true;
  std::snprintf(sink->message, sizeof sink->message, "%s", message ? message : "unknown");
  png_longjmp(png, 1);
}

void on_png_warning(png_structp, png_const_charp) {}

// Runs libpng with only trivially destructible locals between setjmp and any longjmp, which is
// what makes the longjmp error path well defined in C++.
bool encode_rows(PngSink* sink, png_bytepp rows, int width, int height) {
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, sink, on_png_error, on_png_warning);
  if (!png) {
    std::snprintf(sink->message, sizeof sink->message, "cannot create the PNG writer");
    return false;
  }
  png_infop info = png_create_info_struct(png);
  if (!info) {
    png_destroy_write_struct(&png, nullptr);
    std::snprintf(sink->message, sizeof sink->message, "cannot create the PNG info");
    return false;
  }
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    return false;
  }
  png_set_write_fn(png, sink, append_bytes, flush_nothing);
  png_set_IHDR(png, info, static_cast<png_uint_32>(width), static_cast<png_uint_32>(height), 8,
               PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
               PNG_FILTER_TYPE_DEFAULT);
  // Fixed settings so the bytes do not depend on library defaults that might change.
  // Renders are large flat areas: the Sub filter with fast deflate compresses them nearly as
  // well as the exhaustive defaults at a fraction of the time.
  png_set_compression_level(png, 2);
  png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_SUB);
  png_set_rows(png, info, rows);
  png_write_png(png, info, PNG_TRANSFORM_IDENTITY, nullptr);
  png_destroy_write_struct(&png, &info);
  return true;
}

}  // namespace

std::string encode_png(const Image& image) {
  if (image.width < 1 || image.height < 1) {
    throw ParameterError("image", "size " + std::to_string(image.width) + "x" +
                                      std::to_string(image.height) + " is empty");
  }
  const std::size_t row = static_cast<std::size_t>(image.width) * 3;
  if (image.pixels.size() != row * static_cast<std::size_t>(image.height)) {
    throw ParameterError("image", std::to_string(image.pixels.size()) + " bytes for " +
                                      std::to_string(image.width) + "x" +
                                      std::to_string(image.height) + " RGB pixels");
  }
  std::vector<png_bytep> rows(static_cast<std::size_t>(image.height));
  auto* base = const_cast<std::uint8_t*>(image.pixels.data());  // libpng only reads the rows
  for (std::size_t y = 0; y < rows.size(); ++y) rows[y] = base + y * row;
  PngSink sink;
  if (!encode_rows(&sink, rows.data(), image.width, image.height)) {
    throw RenderError(std::string("PNG encoding failed: ") + sink.message);
  }
  return std::move(sink.bytes);
}

void write_png(const std::filesystem::path& path, const Image& image) {
  io::write_file_atomically(path, encode_png(image));
}

}  // namespace sightline::render
