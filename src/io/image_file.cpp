#include "io/image_file.h"

#include <png.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "core/errors.h"
#include "core/version.h"
#include "io/file_bytes.h"

// libpng rather than OpenImageIO here: OpenImageIO drags some 250 shared libraries into
// every process that links it, a third of a second of start-up for a tool that writes
// one small PNG.
namespace charmix {

void writeImage8(const std::string& path, const Rgb8Image& img) {
  if (std::filesystem::path(path).extension() != ".png")
    throw IoError(path, "only .png images are written here");
  AtomicFile out(path);
  FILE* f = std::fopen(out.tempPath().c_str(), "wb");
  if (!f) throw IoError(path, "cannot create");
  // libpng's own handlers print to stderr; the message goes into the one error line instead.
  std::string failure;
  auto onError = [](png_structp p, png_const_charp msg) {
    *static_cast<std::string*>(png_get_error_ptr(p)) = msg;
    png_longjmp(p, 1);
  };
  auto onWarning = [](png_structp, png_const_charp) {};
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &failure, onError, onWarning);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  bool ok = png && info;
  if (ok && setjmp(png_jmpbuf(png))) ok = false;
  if (ok) {
    png_init_io(png, f);
    png_set_IHDR(png, info, img.width, img.height, 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
                 PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    // Marks the file as charmix's (kPngSoftwareText), so a re-run may replace it.
    std::string software = std::string("charmix ") + kVersion;
    png_text text{};
    text.compression = PNG_TEXT_COMPRESSION_NONE;
    text.key = const_cast<char*>("Software");
    text.text = software.data();
    png_set_text(png, info, &text, 1);
    png_write_info(png, info);
    for (int y = 0; y < img.height; ++y)
      png_write_row(png, const_cast<png_bytep>(&img.pixels[size_t(y) * img.width * 3]));
    png_write_end(png, nullptr);
  }
  png_destroy_write_struct(png ? &png : nullptr, info ? &info : nullptr);
  const int writeErr = errno;
  if (std::fclose(f) != 0 && failure.empty()) failure = std::strerror(errno);
  if (!ok || !failure.empty())
    throw IoError(path, "PNG write failed: " + (failure.empty() ? std::string(std::strerror(writeErr)) : failure));
  out.commit();
}

}  // namespace charmix
