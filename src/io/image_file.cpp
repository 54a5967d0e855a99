#include "io/image_file.h"

#include <unistd.h>

#include <OpenImageIO/imageio.h>
#include <cstdio>
#include <filesystem>

#include "core/errors.h"

namespace charmix {

void writeImage8(const std::string& path, const Rgb8Image& img) {
  namespace fs = std::filesystem;
  fs::path p(path);
  fs::path tmp = p.parent_path() /
                 ("." + p.stem().string() + ".tmp" + std::to_string(::getpid()) + p.extension().string());
  auto out = OIIO::ImageOutput::create(tmp.string());
  if (!out) throw IoError(path, "no image writer for this extension");
  OIIO::ImageSpec spec(img.width, img.height, 3, OIIO::TypeDesc::UINT8);
  spec.attribute("Software", "charmix");
  if (!out->open(tmp.string(), spec) ||
      !out->write_image(OIIO::TypeDesc::UINT8, img.pixels.data()) || !out->close()) {
    std::string err = out->geterror();
    std::remove(tmp.c_str());
    throw IoError(path, "image write failed: " + err);
  }
  std::error_code ec;
  fs::rename(tmp, p, ec);
  if (ec) {
    std::remove(tmp.c_str());
    throw IoError(path, "cannot move into place: " + ec.message());
  }
}

}  // namespace charmix
